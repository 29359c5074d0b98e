// The page's words (src/camruler/server/web/page_words.js) without a browser: every error code the
// server sends and every note of the command line's that names an option comes out in the page's
// own words, naming its controls. Needs node only. Registered as the CTest test
// camruler_web_page_words; run by hand with `node web-tests/page_words.test.mjs`.
// The server texts below are copied from the library's sources: when one changes there, this test
// says which page text to update. Exit codes: 0 passed, 1 failed.
import fs from 'node:fs';
import path from 'node:path';
import vm from 'node:vm';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const source = path.join(here, '..', 'src', 'camruler', 'server', 'web', 'page_words.js');
const sandbox = { window: {} };
vm.runInNewContext(fs.readFileSync(source, 'utf8'), sandbox, { filename: source });
const words = sandbox.window.camrulerPageWords;

const CLI_WORDS = /--[a-z]|below the gate|@POSITION|disc:\d|object_height_mm|give X,Y|\bbbox method\b/;
let failed = 0, passed = 0;
function check(name, ok, detail = '') {
  if (ok) passed++; else failed++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${detail ? ` (${detail})` : ''}`);
}

// Notes as the library writes them.
const notes = [
  ['objects flagged has_height look three-dimensional: their size is the silhouette footprint, too large; give --object-height MM to correct it', /More options → Height/],
  ['measured on the photo decoded at half size (over 8 megapixels); full resolution (--full-resolution) uses every pixel', /More options → Full resolution/],
  ['disc reference: scale only, no perspective correction; hold the camera square to the table', /^Coin reference: scale only/],
  ['bbox method (the A4 paper): axis-aligned boxes and per-axis scale factors; valid only for a sheet square to the image, seen from above', /^Bounding boxes method/],
  ["the sheet's corners were given by the user, not found in the photo", /outline you set/],
  ['3 discs of clearly different sizes were found: the leftmost was taken as the reference (disc:24.26@POSITION chooses another)', /leftmost was taken as the reference\.$/],
];
for (const [note, expected] of notes) {
  const out = words.note(note);
  check(`note “${note.slice(0, 50)}…” in the page's words`, expected.test(out) && !CLI_WORDS.test(out), out);
}

// Failures, by code, as the server sends them.
const failures = [
  [{ code: 'no_reference', message: 'no a4 sheet found' }, {}, /^No sheet found in the photo\.$/],
  [{ code: 'no_reference', message: 'no disc (coin) found: ...' }, { coin: true }, /^No coin found/],
  [{ code: 'no_reference', message: 'no disc lies at 10,10; say which one is the reference with disc:24.26@POSITION: left (1,2)' }, { coin: true, clickedCoin: true }, /where you clicked/],
  [{ code: 'low_confidence', message: 'the sheet was found only with confidence 0.48, below the gate: photograph it flatter' }, { candidate: true, confidence: 0.48 }, /dashed outline may not be the sheet \(confidence 0\.48\)/],
  [{ code: 'low_confidence', message: 'the sheet was found only with confidence 0.00, below the gate' }, { candidate: false }, /^No sheet found/],
  [{ code: 'low_confidence', message: 'the disc found is not round enough (confidence below the gate)' }, { coin: true }, /coin found is not round enough/],
  [{ code: 'multiple_references', message: 'two or more reference sheets found: leave exactly one in the photo' }, {}, /Two or more sheets/],
  [{ code: 'partial_reference', message: 'the sheet is cut off by the edge of the photo' }, {}, /cut off by the edge/],
  [{ code: 'ambiguous_reference', message: '2 discs of similar size were found; say which one is the reference with disc:24.26@POSITION: left, right, or @X,Y' }, { coin: true }, /Several coins/],
  [{ code: 'invalid_box', message: 'box 1 (2000,10 50x50 px) lies outside the photo (1600x1200 px): give X,Y,W,H inside it' }, {}, /^The box you drew lies outside the photo/],
  [{ code: 'invalid_box', message: 'box 2 (10,10 50x50 px) has no object that stands out inside it: draw it around one object' }, {}, /^The box you drew has no object that stands out inside it\.$/],
  [{ code: 'bad_field', field: 'object_height_mm', message: "The field 'object_height_mm' is out of range" }, {}, /^More options → Height/],
  [{ code: 'bad_field', field: 'method', message: "The field 'method' must be plane or bbox." }, {}, /^More options → Method/],
  [{ code: 'bad_field', field: 'reference', message: "The field 'reference' is not a reference" }, {}, /^Reference:/],
  [{ code: 'no_model', message: 'No detection model is loaded; start the server with --model FILE or use detector=none.' }, {}, /no detector model/],
  [{ code: 'empty_upload', message: 'The uploaded file is empty; choose a photo.' }, { fileName: 'a.jpg' }, /^“a\.jpg” is empty\.$/],
  [{ code: 'unsupported_media_type', message: 'not an image' }, { fileName: 'a.jpg' }, /not a photo that can be measured/],
  [{ code: 'truncated_image', message: 'the JPEG file is truncated' }, { fileName: 'a.jpg' }, /cut short/],
  [{ code: 'image_too_large', message: 'over 100 megapixels' }, { fileName: 'a.jpg' }, /too many pixels/],
  [{ code: 'payload_too_large', message: 'The upload is over 50 MB' }, { fileName: 'a.jpg', status: 413, maxMb: 50 }, /over the server’s upload limit of 50 MB/],
  [{ code: 'busy', message: 'busy' }, {}, /busy/],
  [{ code: 'request_timeout', message: 'timeout' }, {}, /too long/],
  [{ code: 'internal_error', message: 'internal' }, {}, /server failed/],
];
for (const [error, context, expected] of failures) {
  const out = words.failure(error, context);
  const all = `${out.text} ${out.hint}`;
  check(`${error.code}${error.field ? ` (${error.field})` : ''} in the page's words`,
        expected.test(out.text) && out.hint.length > 0 && !CLI_WORDS.test(all), all);
}

console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
