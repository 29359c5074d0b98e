// Browser test of the camruler web app: real headless Chromium (Debian's package) driven by the
// pinned playwright-core. Registered as the CTest test camruler_web_app_browser
// (src/camruler/server/CMakeLists.txt); run by hand with
//   node web-tests/web_app.test.mjs --camruler build/camruler --out build/test-output/web
// It generates scenes with known ground truth (camruler synth), starts `camruler serve` on a
// free port and uses the page as a person would, on a desktop (1366x900, mouse and keyboard) and
// on a phone (390x844, touch): it uploads photos, checks the outlines, labels and table against
// the truth, measures a known distance (the sheet's short side) with the ruler by clicks, taps
// and drags, changes units, removes and restores objects, boxes an object, downloads every
// format, refuses files that are no photo, checks that every message names the page's own
// controls, boxes an object beside the sheet, clicks (taps) the coin that is the reference among
// several, measures the real photos of ../shared when it is there (checks that need it are
// reported as skipped otherwise), saves screenshots (with --docs-img DIR, also the two views of
// docs/WEB_APP.md), and stops the server with SIGTERM (exit 0).
// The checks are tagged with the item of the web app's issue they cover: [1] ... [11].
// Exit codes: 0 passed, 1 failed, 77 skipped (what is missing is printed).
import { spawn, spawnSync, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { SIGNATURE as PNG_SIGNATURE, chunk as pngChunk, writePalettePng } from './png_palette.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
const camruler = path.resolve(args.camruler || path.join(here, '..', 'build', 'camruler'));
const chromiumPath = args.chromium || '/usr/bin/chromium';
const outDir = path.resolve(args.out || path.join(here, '..', 'build', 'test-output', 'web'));
const sharedDir = path.resolve(args.shared || path.join(here, '..', '..', 'shared'));
// --docs-img DIR: also write the desktop and phone views of the generated scene's result there,
// in fewer bytes (docs/img: the screenshots in docs/WEB_APP.md).
const docsImgDir = args['docs-img'] ? path.resolve(args['docs-img']) : null;

function skip(why) {
  console.log(`skipped: ${why}`);
  process.exit(77);
}
if (!fs.existsSync(camruler)) skip(`no camruler program at ${camruler}; build it first`);
if (!fs.existsSync(chromiumPath)) skip(`no Chromium at ${chromiumPath}; install it with scripts/setup.sh (Debian package chromium)`);
let chromium;
try {
  ({ chromium } = await import(path.join(here, 'node_modules', 'playwright-core', 'index.mjs')));
} catch (e) {
  skip('playwright-core is not installed in web-tests/node_modules; run scripts/web-test-setup.sh');
}

const results = [];
function check(name, ok, detail = '') {
  results.push({ name, ok });
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${detail ? ` (${detail})` : ''}`);
}
const skipped = [];
function skipCheck(name, why) {
  skipped.push(name);
  console.log(`skip ${name} (${why})`);
}

// A plain grey PNG made here: a photo without any sheet.
function greyPng(width, height) {
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0); ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; ihdr[9] = 2;  // 8-bit RGB
  const row = Buffer.alloc(1 + width * 3, 120); row[0] = 0;
  const raw = Buffer.concat(Array.from({ length: height }, () => row));
  return Buffer.concat([PNG_SIGNATURE, pngChunk('IHDR', ihdr), pngChunk('IDAT', zlib.deflateSync(raw)), pngChunk('IEND', Buffer.alloc(0))]);
}

function startServer() {
  return new Promise((resolve, reject) => {
    const child = spawn(camruler, ['serve', '--port', '0', '--quiet'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => reject(new Error(`camruler serve printed no URL: ${out}`)), 30000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/open (http:\/\/\S+\/)/);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1] }); }
    });
    child.stderr.on('data', (d) => process.stderr.write(`[serve] ${d}`));
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`camruler serve exited (${code}): ${out}`)); });
  });
}

// ---------- what the page shows, read as a person sees it ----------

// Words of the command line that must never reach the page (its controls have other names).
const CLI_WORDS = /--[a-z]|below the gate|@POSITION|disc:\d|object_height_mm|give X,Y/;
const cliWordsSeen = [];
async function recordCliWords(page, when) {
  const text = await page.evaluate(() => ['message', 'notes', 'status', 'ruler-result', 'tooltip', 'details']
    .map((id) => document.getElementById(id))
    .filter((n) => n && !n.hidden)
    .map((n) => n.textContent).join(' | '));
  const m = text.match(CLI_WORDS);
  if (m) cliWordsSeen.push(`${when}: “${m[0]}” in ${text}`);
}

async function waitForResult(page, timeout = 120000) {
  await page.waitForSelector('#status[data-state="done"], #status[data-state="error"]', { timeout });
  return page.locator('#status').getAttribute('data-state');
}
async function upload(page, file, when) {
  await page.setInputFiles('#file-input', file);
  const state = await waitForResult(page);
  await recordCliWords(page, when);
  return state;
}

// Label boxes on screen: pairs that overlap and labels that leave the photo.
async function labelLayout(page) {
  return page.evaluate(() => {
    const photo = document.getElementById('photo').getBoundingClientRect();
    const boxes = [...document.querySelectorAll('#overlay text.object-label')].map((t) => ({ id: t.dataset.id, r: t.getBoundingClientRect() }));
    const overlaps = [], outside = [];
    for (let i = 0; i < boxes.length; i++) {
      const a = boxes[i].r;
      if (a.left < photo.left - 1 || a.top < photo.top - 1 || a.right > photo.right + 1 || a.bottom > photo.bottom + 1) outside.push(boxes[i].id);
      for (let j = i + 1; j < boxes.length; j++) {
        const b = boxes[j].r;
        if (Math.min(a.right, b.right) - Math.max(a.left, b.left) > 0.5 && Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 0.5) {
          overlaps.push(`#${boxes[i].id}/#${boxes[j].id}`);
        }
      }
    }
    return { count: boxes.length, overlaps, outside };
  });
}

// Whether a number box shows its whole value beside the spinner: its text area against the
// value's width in its own font.
async function inputShowsValue(page, id) {
  return page.evaluate((id) => {
    const input = document.getElementById(id);
    const cs = getComputedStyle(input);
    const ctx = document.createElement('canvas').getContext('2d');
    ctx.font = `${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
    const text = ctx.measureText(input.value).width;
    const room = input.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight) - 18;  // spinner
    return { ok: room >= text, text: Math.round(text), room: Math.round(room), width: input.getBoundingClientRect().width };
  }, id);
}

async function tableRows(page) {
  return page.$$eval('#objects-table tbody tr', (trs) => trs.map((tr) => {
    const cell = (f) => tr.querySelector(`[data-field="${f}"]`);
    const v = (f) => Number(cell(f).dataset.value);
    return { id: Number(tr.dataset.id), center: tr.dataset.centerPx.split(',').map(Number),
             length: v('length'), width: v('width'), uncertainty: v('uncertainty'),
             lengthText: cell('length').textContent, widthText: cell('width').textContent,
             label: cell('label').textContent, labelShown: getComputedStyle(cell('label')).display !== 'none' };
  }));
}

async function pageRefusesFile(page, file, name, what) {
  await page.setInputFiles('#file-input', file);
  // The checks below say what stayed when the page never says "error".
  await page.waitForSelector('#status[data-state="error"]', { timeout: 15000 }).catch(() => {});
  await recordCliWords(page, what);
  const seen = await page.evaluate(() => ({
    photoShown: !document.getElementById('photo').hidden,
    outlines: document.querySelectorAll('#overlay polygon').length,
    table: !document.getElementById('objects-table').hidden,
    fileName: document.getElementById('file-name').textContent,
    message: document.getElementById('message').hidden ? '' : document.getElementById('message-text').textContent,
    downloads: [...document.querySelectorAll('.downloads button')].some((b) => !b.disabled),
  }));
  check(`[7] ${what}: the previous photo, outlines and table are gone and the page says why`,
        !seen.photoShown && seen.outlines === 0 && !seen.table && seen.fileName === name && seen.message.length > 5 && !seen.downloads,
        JSON.stringify(seen));
}

// A drag on a touch screen (Playwright taps but does not drag with touch): the browser's own
// touch input, so touch-action and pointer capture apply as on a phone.
async function touchDrag(page, from, to, steps = 8) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: from[0], y: from[1] }] });
  for (let i = 1; i <= steps; i++) {
    const t = i / steps;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: from[0] + t * (to[0] - from[0]), y: from[1] + t * (to[1] - from[1]) }] });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

async function photoToScreen(page, imageSize) {
  await page.locator('#photo').scrollIntoViewIfNeeded();
  const box = await page.locator('#photo').boundingBox();
  return (p) => [box.x + (p[0] * box.width) / imageSize[0], box.y + (p[1] * box.height) / imageSize[1]];
}
const rulerMm = async (page) => Number(await page.locator('#ruler-result').getAttribute('data-mm'));

// The 3x3 homography (row-major) that maps the four points `from` onto the four points `to`.
function homography(from, to) {
  const a = [], b = [];
  for (let i = 0; i < 4; i++) {
    const [x, y] = from[i], [u, v] = to[i];
    a.push([x, y, 1, 0, 0, 0, -u * x, -u * y]); b.push(u);
    a.push([0, 0, 0, x, y, 1, -v * x, -v * y]); b.push(v);
  }
  for (let c = 0; c < 8; c++) {  // Gauss-Jordan with partial pivoting
    let p = c;
    for (let r = c + 1; r < 8; r++) if (Math.abs(a[r][c]) > Math.abs(a[p][c])) p = r;
    [a[c], a[p]] = [a[p], a[c]]; [b[c], b[p]] = [b[p], b[c]];
    for (let r = 0; r < 8; r++) {
      if (r === c) continue;
      const f = a[r][c] / a[c][c];
      for (let k = c; k < 8; k++) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  const h = b.map((v, i) => v / a[i][i]);
  return (p) => { const w = h[6] * p[0] + h[7] * p[1] + 1; return [(h[0] * p[0] + h[1] * p[1] + h[2]) / w, (h[3] * p[0] + h[4] * p[1] + h[5]) / w]; };
}

// A generated scene with one more object: a red oval (an ellipse of length x width mm, a flat
// sole, say) lying on the table beside the sheet, drawn into the photo through the sheet's true
// homography (the renderer puts every object on the sheet, so the test draws this one itself, in
// the browser's canvas). The first side of the sheet with room for it, 25 mm from its edge,
// inside the photo. (An oval, not a card: the sheet finder can take a rectangle on the table for
// a second sheet seen in perspective, which is its matter, not the page's.)
async function photoWithOvalBeside(browser, photoFile, truth, sheetMm, size, outFile) {
  const [w, h] = truth.image_size;
  const [sw, sl] = sheetMm;
  const imageFromSheet = homography([[0, 0], [sw, 0], [sw, sl], [0, sl]], truth.sheets[0].corners_in_image);
  const gap = 25, margin = 0.06 * Math.min(w, h);
  const [a, b] = [size[0] / 2, size[1] / 2];
  const oval = (cx, cy) => Array.from({ length: 96 }, (_, i) => [cx + a * Math.cos((i * Math.PI) / 48), cy + b * Math.sin((i * Math.PI) / 48)]);
  const places = [oval(-gap - a, sl / 2), oval(sw + gap + a, sl / 2), oval(sw / 2, -gap - b), oval(sw / 2, sl + gap + b)];
  const outline = places.map((q) => q.map(imageFromSheet))
    .find((q) => q.every(([x, y]) => x > margin && x < w - margin && y > margin && y < h - margin));
  if (!outline) return null;
  const page = await browser.newPage();
  const jpeg = await page.evaluate(async ({ src, outline }) => {
    const img = new Image();
    img.src = src;
    await img.decode();
    const canvas = document.createElement('canvas');
    canvas.width = img.naturalWidth; canvas.height = img.naturalHeight;
    const ctx = canvas.getContext('2d');
    ctx.drawImage(img, 0, 0);
    ctx.filter = 'blur(0.7px)';  // the renderer's optics soften every edge too
    ctx.fillStyle = 'rgb(196, 52, 44)';
    ctx.beginPath();
    outline.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.closePath();
    ctx.fill();
    return canvas.toDataURL('image/jpeg', 0.92).split(',')[1];
  }, { src: `data:image/jpeg;base64,${fs.readFileSync(photoFile).toString('base64')}`, outline });
  await page.close();
  fs.writeFileSync(outFile, Buffer.from(jpeg, 'base64'));
  const center = outline.reduce((c, p) => [c[0] + p[0] / outline.length, c[1] + p[1] / outline.length], [0, 0]);
  return { outline, center, length: Math.max(...size), width: Math.min(...size) };
}

// Box mode: a drag from `from` to `to` (screen px) by mouse or, on a touch screen, by finger.
async function dragBox(page, from, to, touch) {
  await page.locator('#box-button').scrollIntoViewIfNeeded();
  if (touch) await page.tap('#box-button'); else await page.click('#box-button');
  if (touch) return touchDrag(page, from, to);
  await page.mouse.move(...from);
  await page.mouse.down();
  await page.mouse.move((from[0] + to[0]) / 2, (from[1] + to[1]) / 2, { steps: 4 });
  await page.mouse.move(...to, { steps: 4 });
  await page.mouse.up();
}

// [11] An oval on the table beside the sheet: left out of the automatic outlines (it is off the
// sheet), then measured from a box dragged around it, as the user sees it in the table.
async function checkBoxBesideSheet(page, beside, truth, screen, touch) {
  await upload(page, beside.file, `${screen} oval beside the sheet`);
  const before = await tableRows(page);
  const nearOval = (r) => Math.hypot(r.center[0] - beside.center[0], r.center[1] - beside.center[1]) < 20;
  const toScreen = await photoToScreen(page, truth.image_size);
  const pts = beside.outline.map(toScreen);
  const pad = 14;  // screen px around the oval
  const from = [Math.min(...pts.map((p) => p[0])) - pad, Math.min(...pts.map((p) => p[1])) - pad];
  const to = [Math.max(...pts.map((p) => p[0])) + pad, Math.max(...pts.map((p) => p[1])) + pad];
  await dragBox(page, from, to, touch);
  const state = await waitForResult(page);
  await page.waitForSelector('#objects-table tbody tr[data-source="box"]', { timeout: 30000 }).catch(() => {});
  await recordCliWords(page, `${screen} box beside the sheet`);
  const after = await tableRows(page);
  const boxed = after.filter(nearOval);
  const source = boxed.length ? await page.locator(`#objects-table tbody tr[data-id="${boxed[0].id}"]`).getAttribute('data-source') : null;
  const label = boxed.length ? await page.locator(`#overlay text.object-label[data-id="${boxed[0].id}"]`).textContent().catch(() => '') : '';
  const tol = (x) => Math.max(2.0, 0.03 * x);
  check(`[11] ${screen}: a box ${touch ? 'drawn by touch' : 'dragged'} around an oval beside the sheet measures it (${beside.length} x ${beside.width} mm)`,
        before.length === truth.objects.length && !before.some(nearOval) && state === 'done' && boxed.length === 1 && source === 'box' &&
          Math.abs(boxed[0].length - beside.length) <= tol(beside.length) && Math.abs(boxed[0].width - beside.width) <= tol(beside.width) &&
          after.length === before.length + 1 && label.startsWith(`#${boxed[0].id}`) && label.includes(`${boxed[0].lengthText} × ${boxed[0].widthText}`),
        `${before.length} rows before (${before.some(nearOval) ? 'the oval among them' : 'not the oval'}), ${after.length} after, ` +
          (boxed.length ? `#${boxed[0].id} from ${source}: ${boxed[0].length} x ${boxed[0].width} mm, label "${label}"` : `no row at the oval, ${state}`));
}

// [11] Several coins of about one size: the page asks which is the reference, the user clicks
// (taps) one, and the result takes that coin as the reference: its outline is the reference's,
// it leaves the table and the other coins are measured against it.
async function checkClickCoin(page, coinsPhoto, coinsTruth, coin, screen, touch) {
  await page.selectOption('#reference', 'disc');
  await page.fill('#disc-d', String(Number(coin.metrics.length_mm.toFixed(2))));
  const state = await upload(page, coinsPhoto, `${screen} several coins`);
  const message = await page.locator('#message-text').textContent();
  const hint = await page.locator('#message-hint').textContent();
  const choices = await page.locator('#overlay circle.disc-choice').count();
  const discs = coinsTruth.objects.filter((o) => o.kind === 'disc');
  check(`[11] ${screen}: several similar coins: the page asks to click the coin that is the reference and circles each one`,
        state === 'error' && /^Several coins were found/.test(message) && /Click the coin/.test(hint) && choices === discs.length,
        `${state}: ${message} / ${hint}, ${choices} circles for ${discs.length} coins`);
  const toScreen = await photoToScreen(page, coinsTruth.image_size);
  const at = toScreen(coin.center_in_image);
  if (touch) await page.touchscreen.tap(...at); else await page.mouse.click(...at);
  // A tap's click comes after the tap returns: wait for the page to leave the question first.
  await page.waitForFunction(() => document.getElementById('status').dataset.state !== 'error', null, { timeout: 10000 }).catch(() => {});
  const after = await waitForResult(page);
  await recordCliWords(page, `${screen} clicked coin`);
  const seen = await page.evaluate(() => {
    const outline = document.getElementById('sheet-outline');
    const pts = outline ? outline.getAttribute('points').trim().split(/\s+/).map((p) => p.split(',').map(Number)) : [];
    return { outlineCenter: pts.length ? pts.reduce((c, p) => [c[0] + p[0] / pts.length, c[1] + p[1] / pts.length], [0, 0]) : null,
             rejected: !!outline && outline.classList.contains('rejected'),
             choices: document.querySelectorAll('#overlay circle.disc-choice').length,
             notes: document.getElementById('notes').textContent,
             message: document.getElementById('message').hidden ? '' : document.getElementById('message-text').textContent };
  });
  const rows = await tableRows(page);
  const near = (p, q, r) => Math.hypot(p[0] - q[0], p[1] - q[1]) < r;
  const others = discs.filter((d) => d !== coin).map((d) => ({ d, row: rows.find((r) => near(r.center, d.center_in_image, 15)) }));
  const diameter = Number(coin.metrics.length_mm.toFixed(2));
  check(`[11] ${screen}: ${touch ? 'tapping' : 'clicking'} a coin makes it the reference (${diameter} mm at ${coin.center_in_image.map(Math.round)})`,
        after === 'done' && !!seen.outlineCenter && !seen.rejected && near(seen.outlineCenter, coin.center_in_image, 8) && seen.choices === 0 &&
          seen.notes.includes(`Coin of ${diameter} mm found`) && !rows.some((r) => near(r.center, coin.center_in_image, 15)) &&
          others.every((o) => o.row && Math.abs(o.row.length - o.d.metrics.length_mm) <= 0.12 * o.d.metrics.length_mm) && !seen.message,
        `${after}, reference outline at ${seen.outlineCenter && seen.outlineCenter.map(Math.round)}, ${seen.choices} circles left, ` +
          `other coins ${others.map((o) => `${o.d.metrics.length_mm.toFixed(2)} mm -> ${o.row ? o.row.lengthText : 'missing'}`).join(', ')}; ${seen.notes.slice(0, 60)}`);
}

// [11] The same choice from the keyboard: Tab from the drop zone reaches the coins' circles and
// Enter on one makes that coin the reference.
async function checkCoinByKeyboard(page, coinsPhoto) {
  await upload(page, coinsPhoto, 'several coins, keyboard');
  await page.locator('#drop-zone').focus();
  let tabs = 0, circle = null;
  while (tabs < 60 && !circle) {
    await page.keyboard.press('Tab');
    tabs++;
    circle = await page.evaluate(() => {
      const a = document.activeElement;
      return a && a.matches('#overlay circle.disc-choice') ? [Number(a.getAttribute('cx')), Number(a.getAttribute('cy')), a.getAttribute('aria-label')] : null;
    });
  }
  if (!circle) {
    check('[11] the coins\' circles are reached with Tab and chosen with Enter', false, `${tabs} Tab presses, no circle reached`);
    return;
  }
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.getElementById('status').dataset.state !== 'error', null, { timeout: 10000 }).catch(() => {});
  const state = await waitForResult(page);
  const outline = await page.evaluate(() => {
    const o = document.getElementById('sheet-outline');
    const pts = o ? o.getAttribute('points').trim().split(/\s+/).map((p) => p.split(',').map(Number)) : [];
    return pts.length ? pts.reduce((c, p) => [c[0] + p[0] / pts.length, c[1] + p[1] / pts.length], [0, 0]) : null;
  });
  check('[11] the coins\' circles are reached with Tab and chosen with Enter',
        state === 'done' && !!outline && Math.hypot(outline[0] - circle[0], outline[1] - circle[1]) < 8 && /^Coin \d: make it the reference$/.test(circle[2]),
        `${tabs} Tab presses to "${circle[2]}" at ${circle.slice(0, 2).map(Math.round)}, ${state}, reference at ${outline && outline.map(Math.round)}`);
}

// A view of the page as a person sees it on that screen (the photo and its result in view,
// CSS pixels), for docs/WEB_APP.md.
// On a wide screen the top of the page shows the controls beside the photo; on a narrow one the
// photo is scrolled to the top.
async function saveView(page, file) {
  await page.evaluate(() => {
    if (document.activeElement) document.activeElement.blur();  // no focus ring in the picture
    if (window.innerWidth >= 900) window.scrollTo(0, 0);
    else document.getElementById('viewer').scrollIntoView({ block: 'start' });
  });
  await page.screenshot({ path: file, scale: 'css' });
}

function watchConsole(page, errors, tag) {
  // The browser logs every HTTP error status as a console error; the refusals tested are expected.
  page.on('console', (m) => {
    if (m.type() === 'error' && !/status of (400|415|422)/.test(m.text())) errors.push(`${tag}: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`${tag}: ${String(e)}`));
}

fs.mkdirSync(outDir, { recursive: true });
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'camruler-web-'));
let server, browser;
const openPages = [];  // screenshots of each when the test stops on an exception
try {
  // Seed 102: polygons, an ellipse and a disc (triangles' length/width follow another definition
  // in the truth, so a triangle-free scene keeps this test about the app, not the pipeline).
  execFileSync(camruler, ['synth', '--out', work, '--count', '1', '--seed', '102', '--size', '1600x1200'], { stdio: 'ignore' });
  const photo = path.join(work, 'scene_0000.jpg');
  const truth = JSON.parse(fs.readFileSync(path.join(work, 'scene_0000.truth.json'), 'utf8'));
  const coinDir = path.join(work, 'coin');
  execFileSync(camruler, ['synth', '--out', coinDir, '--count', '1', '--seed', '7', '--size', '1200x900',
                          '--reference', 'disc:24.26', '--tilt-max', '5', '--lighting', 'controlled'], { stdio: 'ignore' });
  const coinPhoto = path.join(coinDir, 'scene_0000.jpg');
  // Boxes standing on the sheet: objects that look three-dimensional, with notes.
  const boxDir = path.join(work, 'boxes');
  execFileSync(camruler, ['synth', '--out', boxDir, '--count', '1', '--seed', '3', '--size', '1200x900', '--boxes', '2'], { stdio: 'ignore' });
  const boxesPhoto = path.join(boxDir, 'scene_0000.jpg');
  // Three coins within 2 % of one size on a white desk (a wide scene, seed 13): no coin is the
  // obvious reference, so the user clicks the one that is.
  const coinsDir = path.join(work, 'coins');
  execFileSync(camruler, ['synth', '--out', coinsDir, '--count', '1', '--seed', '13', '--size', '1200x900', '--kind', 'wide'], { stdio: 'ignore' });
  const coinsPhoto = path.join(coinsDir, 'scene_0000.jpg');
  const coinsTruth = JSON.parse(fs.readFileSync(path.join(coinsDir, 'scene_0000.truth.json'), 'utf8'));
  const coinsInTruth = coinsTruth.objects.filter((o) => o.kind === 'disc');
  const noSheet = path.join(work, 'grey.png');
  fs.writeFileSync(noSheet, greyPng(320, 240));
  // Files that are no photo: text named .jpg, an empty .jpg, a .txt.
  const fakeJpeg = path.join(work, 'letter.jpg');
  fs.writeFileSync(fakeJpeg, 'Dear camruler, this is a text file with a photo\'s name.\n');
  const emptyJpeg = path.join(work, 'empty.jpg');
  fs.writeFileSync(emptyJpeg, '');
  const textFile = path.join(work, 'notes.txt');
  fs.writeFileSync(textFile, 'not a photo\n');
  const realDir = path.join(sharedDir, 'data', 'real_dev');
  const realCard = path.join(realDir, 'justingeeslin__Real-Time-Object-Measurement__ucard-one.jpg');
  const realOblique = path.join(realDir, 'scinerd68__FootDetection__23853.jpeg');

  server = await startServer();
  check('camruler serve prints the URL to open', /^http:\/\/127\.0\.0\.1:\d+\/$/.test(server.url), server.url);

  try {
    browser = await chromium.launch({
      executablePath: chromiumPath,
      headless: true,
      args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
             '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
  } catch (e) {
    // A Chromium that cannot start here (missing libraries, no /dev/shm) says nothing about the app.
    server.child.kill('SIGTERM');
    fs.rmSync(work, { recursive: true, force: true });
    skip(`Chromium at ${chromiumPath} did not start: ${String(e.message || e).split('\n')[0]}`);
  }
  // The first scene with a 70 x 45 mm oval on the table beside the sheet (A4: 210 x 297 mm).
  const beside = await photoWithOvalBeside(browser, photo, truth, [210, 297], [70, 45], path.join(outDir, 'oval_beside.jpg'));
  if (beside) beside.file = path.join(outDir, 'oval_beside.jpg');
  const consoleErrors = [];
  const desktop = await browser.newContext({ viewport: { width: 1366, height: 900 }, acceptDownloads: true });
  const page = await desktop.newPage();
  openPages.push(page);
  watchConsole(page, consoleErrors, 'desktop');
  // Intercepting file choosers is switched on by the first listener, asynchronously: one from the
  // start, so that the chooser opened by the keyboard below is caught.
  page.on('filechooser', () => {});

  await page.goto(server.url);
  check('page loads', (await page.title()).includes('camruler'));
  await page.waitForFunction(() => document.getElementById('server-info').textContent.startsWith('camruler'));
  check('[10] "Take a photo" is not shown on a desktop (no touch screen)', await page.locator('label.camera-only').isHidden());

  // The drop zone is a named button for screen readers, and Enter on it opens the file chooser:
  // the first photo is chosen from the keyboard.
  const namedDropZone = page.getByRole('button', { name: 'Choose a photo, or drop one here' });
  const named = await namedDropZone.count() === 1;
  check('[10] the drop zone is a button named "Choose a photo, or drop one here"', named);
  const dropZone = named ? namedDropZone : page.locator('#drop-zone');  // the checks below go on either way
  await dropZone.focus();
  const [chooser] = await Promise.all([page.waitForEvent('filechooser', { timeout: 10000 }), page.keyboard.press('Enter')]);
  await chooser.setFiles(photo);
  await waitForResult(page);
  await recordCliWords(page, 'first photo');
  await page.waitForSelector('#overlay polygon.object-outline');
  await page.waitForSelector('#objects-table tbody tr');
  const outlines = await page.locator('#overlay polygon.object-outline').count();
  const rows = await tableRows(page);
  check('sheet outline drawn', await page.locator('#sheet-outline').count() === 1);
  check('one outline and one table row per object', outlines === rows.length && rows.length > 0, `${outlines} outlines, ${rows.length} rows`);
  check('every object of the scene is found', rows.length === truth.objects.length, `${rows.length} of ${truth.objects.length}`);
  check('labels drawn', await page.locator('#overlay text.object-label').count() === rows.length);
  for (const t of truth.objects) {
    const near = rows.map((r) => ({ r, d: Math.hypot(r.center[0] - t.center_in_image[0], r.center[1] - t.center_in_image[1]) }))
      .sort((a, b) => a.d - b.d)[0];
    const L = t.metrics.length_mm, W = t.metrics.width_mm;
    const tol = (x) => Math.max(1.5, 0.03 * x);
    const ok = near && near.d < 20 && Math.abs(near.r.length - L) <= tol(L) && Math.abs(near.r.width - W) <= tol(W);
    check(`${t.kind} ${L.toFixed(1)} x ${W.toFixed(1)} mm measured within max(1.5 mm, 3%)`, !!ok,
          near ? `${near.r.length} x ${near.r.width} mm ± ${near.r.uncertainty}, ${near.d.toFixed(1)} px away` : 'not found');
  }
  const desktopLabels = await labelLayout(page);
  check('[9] desktop: labels on the photo neither overlap nor leave it',
        desktopLabels.count === rows.length && !desktopLabels.overlaps.length && !desktopLabels.outside.length, JSON.stringify(desktopLabels));
  check('[10] the Object column says nothing for outlines without a detector (and is not shown)',
        rows.every((r) => r.label === '' && !r.labelShown) && !(await page.locator('#objects-table th', { hasText: 'Object' }).isVisible()),
        rows.map((r) => JSON.stringify(r.label)).join(' '));

  await saveView(page, path.join(outDir, 'web_app_desktop.png'));

  // Hover shows all figures of an object.
  await page.locator('#overlay polygon.object-outline').first().hover({ force: true });
  const tip = await page.locator('#tooltip').textContent();
  check('hover shows the figures', !(await page.locator('#tooltip').isHidden()) && /Diagonal/.test(tip) && /Uncertainty/.test(tip));
  await page.mouse.move(5, 5);

  // Keyboard: Tab from the drop zone reaches the outlines; Enter selects one and shows its figures.
  await dropZone.focus();
  let tabs = 0, onOutline = false;
  while (tabs < 60 && !onOutline) {
    await page.keyboard.press('Tab');
    tabs++;
    onOutline = await page.evaluate(() => !!document.activeElement && document.activeElement.matches('#overlay polygon.object-outline'));
  }
  let keyboardDetail = `${tabs} Tab presses, no outline reached`;
  let keyboardOk = false;
  if (onOutline) {
    const id = await page.evaluate(() => document.activeElement.dataset.id);
    await page.keyboard.press('Enter');
    const details = await page.locator('#details').textContent();
    const stillFocused = await page.evaluate((id) => document.activeElement && document.activeElement.dataset.id === id, id);
    keyboardOk = !(await page.locator('#details').isHidden()) && details.includes(`Object #${id}`) && stillFocused &&
                 (await page.locator(`#overlay polygon.object-outline[data-id="${id}"]`).getAttribute('aria-pressed')) === 'true';
    keyboardDetail = `${tabs} Tab presses to #${id}, details: ${details.slice(0, 40)}`;
    await page.keyboard.press('Enter');  // unselect
  }
  check('[10] outlines are reached with Tab and selected with Enter', keyboardOk, keyboardDetail);

  await page.screenshot({ path: path.join(outDir, 'web_app_measured.png'), fullPage: true });

  // Ruler between two known points: sheet corners 0 and 1, the A4's short side (210 mm), by two
  // clicks and then by one drag. One screen pixel is about 1.7 image px here: ~0.5 mm.
  const [imgW, imgH] = truth.image_size;
  const corners = truth.sheets[0].corners_in_image;
  await page.click('#ruler-button');
  let toScreen = await photoToScreen(page, [imgW, imgH]);
  for (const corner of [corners[0], corners[1]]) await page.mouse.click(...toScreen(corner));
  const clicked = await rulerMm(page);
  check('[8] ruler by two clicks measures the sheet side 210 mm', Math.abs(clicked - 210) < 2.0, `${clicked.toFixed(2)} mm`);
  await page.screenshot({ path: path.join(outDir, 'web_app_ruler.png') });
  await page.mouse.move(...toScreen(corners[1]));
  await page.mouse.down();
  await page.mouse.move(...toScreen([(corners[0][0] + corners[1][0]) / 2, (corners[0][1] + corners[1][1]) / 2]), { steps: 5 });
  await page.mouse.move(...toScreen(corners[0]), { steps: 5 });
  await page.mouse.up();
  const dragged = await rulerMm(page);
  const points = await page.locator('#ruler-layer circle.ruler-point').count();
  check('[8] ruler by one drag measures the sheet side 210 mm', Math.abs(dragged - 210) < 2.0 && points === 2,
        `${dragged.toFixed(2)} mm, ${points} points drawn`);
  // Other units: the same measurement, converted, and the ruler keeps its points.
  await page.selectOption('#units', 'cm');
  await waitForResult(page);
  await recordCliWords(page, 'units cm');
  const inCm = await page.locator('#ruler-result').textContent();
  const cmRows = await tableRows(page);
  const cmValue = Number((inCm.match(/([\d.]+) cm/) || [])[1]);
  check('[8] changing units keeps the ruler\'s measurement and converts it',
        Math.abs(cmValue - dragged / 10) <= 0.006 && Math.abs((await rulerMm(page)) - dragged) < 1e-6 && (await page.locator('#ruler-button').getAttribute('aria-pressed')) === 'true',
        inCm);
  check('[3] the table converts to cm with the same objects',
        cmRows.length === rows.length && cmRows.every((r) => { const mm = rows.find((x) => x.id === r.id); return mm && Math.abs(r.length * 10 - mm.length) < 0.011; }),
        cmRows.map((r) => r.lengthText).join(' '));
  await page.selectOption('#units', 'mm');
  await waitForResult(page);
  await page.click('#ruler-button');

  // CSV download: the table's objects, each figure as the table shows it (no 88.35000000000001);
  // the JSON download keeps the server's precision.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-csv')]);
  const csvPath = path.join(outDir, 'web_app_objects.csv');
  await download.saveAs(csvPath);
  const csv = fs.readFileSync(csvPath, 'utf8').trim().split('\n');
  const header = csv[0].split(',');
  const col = (name) => header.indexOf(name);
  const csvRows = csv.slice(1).map((line) => line.split(','));
  const csvOk = csvRows.length === rows.length && col('length_mm') > 0 && col('width_mm') > 0 && csvRows.every((cells) => {
    const row = rows.find((r) => r.id === Number(cells[col('id')]));
    return row && cells[col('length_mm')] === row.lengthText && cells[col('width_mm')] === row.widthText;
  });
  check('CSV download has the table\'s objects and figures', csvOk, `${csvRows.length} rows, ${download.suggestedFilename()}`);
  const figureColumns = header.map((h, i) => [h, i]).filter(([h]) => /_mm2?$/.test(h));
  // A flat object has no 3D size: its solid_* cells are empty.
  const longDecimals = csvRows.flatMap((cells) => figureColumns.map(([h, i]) => cells[i])
    .filter((v, k) => !(v === '' && figureColumns[k][0].startsWith('solid_')) && !/^-?\d+(\.\d)?$/.test(v)));
  check('[10] CSV figures are rounded as shown (one decimal in mm)', figureColumns.length >= 10 && longDecimals.length === 0,
        longDecimals.slice(0, 5).join(' ') || `${figureColumns.length} figure columns`);
  check('[10] CSV class column is empty without a detector', col('class') > 0 && csvRows.every((c) => c[col('class')] === ''));

  // The other downloads are produced too.
  for (const [button, pattern] of [['#download-json', /\.json$/], ['#download-svg', /\.svg$/], ['#download-image', /\.jpg$/]]) {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
    const target = path.join(outDir, d.suggestedFilename());
    await d.saveAs(target);
    const size = fs.statSync(target).size;
    check(`${button.slice(1)} downloads ${d.suggestedFilename()}`, pattern.test(d.suggestedFilename()) && size > 100, `${size} bytes`);
  }
  const jsonReport = JSON.parse(fs.readFileSync(path.join(outDir, 'scene_0000_camruler.json'), 'utf8'));
  check('[10] JSON download keeps the server\'s precision',
        jsonReport.objects.length === rows.length && jsonReport.objects.every((o) => { const r = rows.find((x) => x.id === o.id); return r && o.length === r.length && o.width === r.width; }) &&
          jsonReport.objects.some((o) => !/^\d+(\.\d)?$/.test(String(o.length)) || !/^\d+(\.\d)?$/.test(String(o.width))));
  const svg = fs.readFileSync(path.join(outDir, fs.readdirSync(outDir).find((f) => f.endsWith('.svg'))), 'utf8');
  check('SVG outlines are at true scale (mm)', /width="[\d.]+mm"/.test(svg) && (svg.match(/<polygon/g) || []).length === rows.length);

  // Remove an object: it leaves the outlines, the table and the CSV, and stays removed in other units.
  const removedId = Number(await page.locator('#objects-table tbody tr:first-child').getAttribute('data-id'));
  await page.click('#objects-table tbody tr:first-child button.remove');
  const rowsAfter = await page.locator('#objects-table tbody tr').count();
  const outlinesAfter = await page.locator('#overlay polygon.object-outline').count();
  check('removing an object drops its row and outline', rowsAfter === rows.length - 1 && outlinesAfter === rows.length - 1);
  await page.selectOption('#units', 'in');
  await waitForResult(page);
  const inchIds = (await tableRows(page)).map((r) => r.id);
  check('[3] a removed object stays removed when the units change, and "Restore removed" stays',
        inchIds.length === rows.length - 1 && !inchIds.includes(removedId) &&
          (await page.locator(`#overlay polygon.object-outline[data-id="${removedId}"]`).count()) === 0 &&
          (await page.locator('#restore-button').isVisible()),
        `ids ${inchIds.join(',')}, removed #${removedId}`);
  const restorable = await page.locator('#restore-button').isVisible();
  if (restorable) await page.click('#restore-button');
  check('[3] "Restore removed" brings it back', restorable && (await page.locator('#objects-table tbody tr').count()) === rows.length &&
        (await page.locator('#restore-button').isHidden()));
  await page.selectOption('#units', 'mm');
  await waitForResult(page);
  await page.click('#objects-table tbody tr:first-child button.remove');

  // Box an object: a box dragged around an outline measures it by its box (GrabCut on the sheet's
  // plane): the same object, about the same size, now marked as coming from the box.
  const target = page.locator('#objects-table tbody tr').first();
  const targetLength = Number(await target.locator('td[data-field="length"]').getAttribute('data-value'));
  const targetCenter = (await target.getAttribute('data-center-px')).split(',').map(Number);
  const outline = page.locator(`#overlay polygon.object-outline[data-id="${await target.getAttribute('data-id')}"]`);
  await page.click('#box-button');  // first: pressing it may scroll the page
  await outline.scrollIntoViewIfNeeded();
  const ob = await outline.boundingBox();
  await page.mouse.move(ob.x - 15, ob.y - 15);
  await page.mouse.down();
  await page.mouse.move(ob.x + ob.width / 2, ob.y + ob.height / 2, { steps: 4 });
  await page.mouse.move(ob.x + ob.width + 15, ob.y + ob.height + 15, { steps: 4 });
  await page.mouse.up();
  await page.waitForSelector('#objects-table tbody tr[data-source="box"]', { timeout: 30000 });
  await recordCliWords(page, 'box');
  const boxed = page.locator('#objects-table tbody tr[data-source="box"]');
  const boxedLength = Number(await boxed.locator('td[data-field="length"]').getAttribute('data-value'));
  const boxedCenter = (await boxed.getAttribute('data-center-px')).split(',').map(Number);
  check('a box dragged around an object measures it from the box',
        Math.abs(boxedLength - targetLength) < Math.max(1.5, 0.05 * targetLength) &&
          Math.hypot(boxedCenter[0] - targetCenter[0], boxedCenter[1] - targetCenter[1]) < 10,
        `${boxedLength} vs ${targetLength} mm`);
  await page.screenshot({ path: path.join(outDir, 'web_app_box.png') });
  if (beside) {
    await checkBoxBesideSheet(page, beside, truth, 'desktop', false);
    await page.screenshot({ path: path.join(outDir, 'web_app_box_beside.png') });
  } else {
    check('[11] the first scene has room for a oval beside the sheet', false);
  }

  // A field the server refuses is named by the page's control: a height over the limit.
  await page.click('details.more summary');
  await page.fill('#object-height', '5000');
  await page.press('#object-height', 'Tab');
  await waitForResult(page);
  await recordCliWords(page, 'height 5000');
  const heightMessage = `${await page.locator('#message-text').textContent()} ${await page.locator('#message-hint').textContent()}`;
  check('[6] a refused height names "More options → Height", not the API field', /More options → Height/.test(heightMessage) && !/object_height_mm|--/.test(heightMessage), heightMessage);
  await page.fill('#object-height', '');
  await page.press('#object-height', 'Tab');
  await waitForResult(page);

  // A coin as the reference: the diameter box shows its whole value, the objects are measured,
  // and the notes say that a coin gives the scale only.
  await page.selectOption('#reference', 'custom');
  const customW = await inputShowsValue(page, 'custom-w'), customH = await inputShowsValue(page, 'custom-h');
  check('[2] desktop: the custom size boxes show their values', customW.ok && customH.ok, JSON.stringify([customW, customH]));
  await page.selectOption('#reference', 'disc');
  check('choosing a coin shows the diameter box', !(await page.locator('#disc-size').isHidden()));
  await page.fill('#disc-d', '24.26');
  const discDesktop = await inputShowsValue(page, 'disc-d');
  check('[2] desktop: the coin diameter box shows "24.26" beside its spinner', discDesktop.ok, JSON.stringify(discDesktop));
  await upload(page, coinPhoto, 'coin');
  const coinRows = await page.locator('#objects-table tbody tr').count();
  const coinNotes = await page.locator('#notes').textContent();
  check('a coin reference measures the objects and says scale only', coinRows > 0 && /scale only/.test(coinNotes),
        `${coinRows} rows, notes: ${coinNotes}`);
  check('the scene of several coins has three', coinsInTruth.length === 3, `${coinsInTruth.length} coins`);
  if (coinsInTruth.length) {
    await checkClickCoin(page, coinsPhoto, coinsTruth, coinsInTruth[0], 'desktop', false);
    await page.screenshot({ path: path.join(outDir, 'web_app_coin_clicked.png') });
    await checkCoinByKeyboard(page, coinsPhoto);
  }
  await page.selectOption('#reference', 'a4');
  await waitForResult(page);

  // Tall boxes: the note about their height names the page's Height box; the JSON download keeps
  // the API's own words for API clients.
  await upload(page, boxesPhoto, 'boxes');
  const boxNotes = await page.locator('#notes').textContent();
  const [boxJson] = await Promise.all([page.waitForEvent('download'), page.click('#download-json')]);
  const boxReport = JSON.parse(fs.readFileSync(await boxJson.path(), 'utf8'));
  const uncorrectedTall = boxReport.objects.some((o) => o.has_height && !o.height_corrected);
  if (uncorrectedTall) {
    check('[6] the note on tall objects names "More options → Height" (the JSON keeps the API\'s text)',
          /More options → Height/.test(boxNotes) && !/--object-height/.test(boxNotes) && boxReport.notes.some((n) => /--object-height/.test(n)), boxNotes);
  } else {
    skipCheck('[6] the note on tall objects names "More options → Height"', 'no object of the boxes scene was flagged has_height');
  }

  // A box or cylinder measured in 3D (the report's `solid`) shows length x width x height in its
  // label and its notes.
  const solids = boxReport.objects.filter((o) => o.solid && o.solid.shape !== 'other' && o.solid.height_measured);
  if (solids.length) {
    const f = (v) => v.toFixed(1);
    const shown = await page.evaluate((ids) => ids.map((id) => [
      document.querySelector(`#overlay text.object-label[data-id="${id}"]`)?.textContent || '',
      document.querySelector(`#objects-table tr[data-id="${id}"] td[data-field="notes"]`)?.textContent || '']), solids.map((o) => o.id));
    const ok = solids.every((o, i) => {
      const lwh = `${f(o.solid.length)} × ${f(o.solid.width)} × ${f(o.solid.height)} mm`;
      return shown[i][0].includes(lwh) && shown[i][1].includes(lwh);
    });
    check('[3D] boxes and cylinders measured in 3D show L × W × H in their label and notes', ok, shown.map((s) => s.join(' / ')).join(' | '));
  } else {
    skipCheck('[3D] boxes and cylinders show L × W × H', 'the report has no object measured in 3D');
  }

  // No sheet: a clear message with a hint, no table, no ruler.
  await upload(page, noSheet, 'no sheet');
  const message = await page.locator('#message-text').textContent();
  const hint = await page.locator('#message-hint').textContent();
  check('no-sheet photo gives a message and a hint', !(await page.locator('#message').isHidden()) && message.length > 10 && /sheet|corner/i.test(hint), `${message} / ${hint}`);
  check('no table without a measurement', await page.locator('#objects-table').isHidden());
  check('[5] no-sheet photo says "No sheet found"', /^No sheet found/.test(message), message);
  check('[4] no ruler and no box without an accepted reference',
        (await page.locator('#ruler-button').isDisabled()) && (await page.locator('#box-button').isDisabled()));
  await page.screenshot({ path: path.join(outDir, 'web_app_no_sheet.png') });

  // Files that are no photo, each after a measured photo: nothing of that photo stays.
  for (const [file, what] of [[fakeJpeg, 'a text file named .jpg'], [emptyJpeg, 'an empty .jpg'], [textFile, 'a .txt file']]) {
    await upload(page, photo, `photo before ${what}`);
    await pageRefusesFile(page, file, path.basename(file), what);
  }
  await page.screenshot({ path: path.join(outDir, 'web_app_refused.png') });

  // Real photos (../shared): the page gets the command line's confidence for the ID card on
  // Letter and measures it; an oblique sheet the finder doubts can be measured with its outline.
  if (fs.existsSync(realCard)) {
    // The command line exits non-zero when it refuses the sheet; its JSON says why either way.
    const cliJson = path.join(work, 'card_cli.json');
    spawnSync(camruler, ['measure', realCard, '--reference', 'letter', '--json', cliJson], { stdio: 'ignore' });
    const cli = JSON.parse(fs.readFileSync(cliJson, 'utf8'));
    await page.selectOption('#reference', 'letter');
    await waitForResult(page);
    await upload(page, realCard, 'real card');
    const confidence = await page.evaluate(() => {
      const m = document.getElementById('notes').textContent.match(/found with confidence ([\d.]+)/) ||
                document.getElementById('message-text').textContent.match(/confidence ([\d.]+)/);
      return m ? Number(m[1]) : null;
    });
    check('[1] the page gets the command line\'s sheet confidence on the real card photo',
          confidence !== null && Math.abs(confidence - cli.reference.confidence) < 0.006,
          `page ${confidence}, command line ${cli.reference.confidence}`);
    // Accepted, it is measured at once; doubted, its outline is offered and measures when pressed.
    const offered = await page.locator('#measure-anyway-button').isVisible();
    if (offered) {
      await page.click('#measure-anyway-button');
      await waitForResult(page);
      await recordCliWords(page, 'real card with its outline');
    }
    // The same objects as the command line given the same sheet (how well the card itself is
    // measured is the pipeline's matter, printed here for the record).
    const cliSame = cli.error ? JSON.parse((spawnSync(camruler, ['measure', realCard, '--reference', 'letter', '--min-confidence', '0',
                                                                 '--json', cliJson], { stdio: 'ignore' }), fs.readFileSync(cliJson, 'utf8'))) : cli;
    const largest = (list) => list.slice().sort((a, b) => b.length * b.width - a.length * a.width)[0];
    const card = largest(await tableRows(page)), cliCard = largest(cliSame.objects);
    check(`[1] the real card photo gives the command line's objects${offered ? ' with "Measure with this outline"' : ''}`,
          !!card && !!cliCard && Math.abs(card.length - cliCard.length) <= 0.5 && Math.abs(card.width - cliCard.width) <= 0.5,
          card && cliCard ? `page ${card.length} x ${card.width} mm, command line ${cliCard.length} x ${cliCard.width} mm, the card is 85.60 x 53.98` : 'no object');
    await saveView(page, path.join(outDir, 'web_app_real_desktop.png'));
  } else {
    skipCheck('[1] the real card photo measures as on the command line', `no ${realCard}`);
  }
  if (fs.existsSync(realOblique)) {
    await page.selectOption('#reference', 'a4');
    const state = await upload(page, realOblique, 'real oblique');
    const code = await page.evaluate(() => document.getElementById('measure-anyway-button').hidden ? 'no button' : 'button');
    if (state === 'error' && code === 'button') {
      const handles = await page.locator('#overlay circle.corner-handle').count();
      const handle = await page.locator('#overlay circle.corner-handle').first().boundingBox();
      await page.mouse.move(handle.x + handle.width / 2, handle.y + handle.height / 2);
      await page.mouse.down();
      await page.mouse.move(handle.x + handle.width / 2 + 3, handle.y + handle.height / 2 + 2, { steps: 3 });
      await page.mouse.up();
      await page.click('#measure-anyway-button');
      const after = await waitForResult(page);
      await recordCliWords(page, 'measure with this outline');
      const notes = await page.locator('#notes').textContent();
      check('[1] a doubtful sheet shows its outline with 4 corners to drag, and "Measure with this outline" measures with them',
            handles === 4 && after === 'done' && /outline you set/.test(notes), `${handles} handles, ${after}, ${notes.slice(0, 80)}`);
    } else {
      skipCheck('[1] "Measure with this outline" on a doubtful sheet', `the oblique photo gave ${state} with ${code}`);
    }
  } else {
    skipCheck('[1] "Measure with this outline" on a doubtful sheet', `no ${realOblique}`);
  }

  // ---------- the phone: 390x844, touch ----------
  const phoneContext = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2,
                                                  isMobile: true, hasTouch: true, acceptDownloads: true });
  const phone = await phoneContext.newPage();
  openPages.push(phone);
  watchConsole(phone, consoleErrors, 'phone');
  await phone.goto(server.url);
  await phone.waitForFunction(() => document.getElementById('server-info').textContent.startsWith('camruler'));
  check('[10] phone: "Take a photo" is shown on a touch screen', await phone.locator('label.camera-only').isVisible());
  await upload(phone, photo, 'phone photo');
  const overflow = await phone.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  check('phone layout has no sideways scroll', overflow <= 1, `${overflow} px`);
  const phoneLabels = await labelLayout(phone);
  check('[9] phone: labels on the photo neither overlap nor leave it',
        phoneLabels.count === truth.objects.length && !phoneLabels.overlaps.length && !phoneLabels.outside.length, JSON.stringify(phoneLabels));
  const cards = await phone.evaluate(() => {
    const wrap = document.querySelector('.table-wrap');
    const buttons = [...document.querySelectorAll('#objects-table button.remove')].map((b) => {
      b.scrollIntoView({ block: 'center' });
      const r = b.getBoundingClientRect();
      const hit = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
      return r.left >= 0 && r.right <= innerWidth && hit === b;
    });
    return { display: getComputedStyle(document.querySelector('#objects-table tbody tr')).display,
             scroll: wrap.scrollWidth - wrap.clientWidth, buttons };
  });
  check('[9] phone: the table is laid out as cards with every remove button in view',
        cards.display === 'grid' && cards.scroll <= 1 && cards.buttons.length === truth.objects.length && cards.buttons.every(Boolean), JSON.stringify(cards));
  await phone.screenshot({ path: path.join(outDir, 'web_app_phone_full.png'), fullPage: true });
  await saveView(phone, path.join(outDir, 'web_app_phone.png'));

  // Ruler by two taps and by one touch drag. A screen pixel is ~4.6 image px here (~1.2 mm).
  await phone.tap('#ruler-button');
  toScreen = await photoToScreen(phone, [imgW, imgH]);
  for (const corner of [corners[0], corners[1]]) await phone.touchscreen.tap(...toScreen(corner));
  const tapped = await rulerMm(phone);
  check('[8] phone: ruler by two taps measures the sheet side 210 mm', Math.abs(tapped - 210) < 3.5, `${tapped.toFixed(2)} mm`);
  const scrollBefore = await phone.evaluate(() => window.scrollY);
  await touchDrag(phone, toScreen(corners[1]), toScreen(corners[0]));
  const touched = await rulerMm(phone);
  const scrollAfter = await phone.evaluate(() => window.scrollY);
  check('[8] phone: ruler by one touch drag measures 210 mm (the page does not scroll)',
        Math.abs(touched - 210) < 3.5 && scrollAfter === scrollBefore, `${touched.toFixed(2)} mm, scroll ${scrollBefore} -> ${scrollAfter}`);
  await phone.tap('#ruler-button');
  if (beside) await checkBoxBesideSheet(phone, beside, truth, 'phone', true);

  // Notes in the cards: the boxes scene's tall objects carry them.
  await upload(phone, boxesPhoto, 'phone boxes');
  const noteCells = await phone.evaluate(() => [...document.querySelectorAll('#objects-table td[data-field="notes"]')]
    .filter((td) => td.textContent).map((td) => { td.scrollIntoView({ block: 'center' }); const r = td.getBoundingClientRect();
      return getComputedStyle(td).display !== 'none' && r.width > 0 && r.left >= 0 && r.right <= innerWidth; }));
  if (noteCells.length) {
    check('[9] phone: every object\'s notes are in view in its card', noteCells.every(Boolean), `${noteCells.length} notes`);
  } else {
    skipCheck('[9] phone: notes in view', 'no object of the boxes scene has notes');
  }

  await phone.selectOption('#reference', 'disc');
  await phone.fill('#disc-d', '24.26');
  const discPhone = await inputShowsValue(phone, 'disc-d');
  check('[2] phone: the coin diameter box shows "24.26"', discPhone.ok, JSON.stringify(discPhone));
  if (coinsInTruth.length) await checkClickCoin(phone, coinsPhoto, coinsTruth, coinsInTruth[coinsInTruth.length - 1], 'phone', true);
  await phone.selectOption('#reference', 'a4');
  await waitForResult(phone);
  if (fs.existsSync(realCard)) {
    await phone.selectOption('#reference', 'letter');
    await waitForResult(phone);
    await upload(phone, realCard, 'phone real card');
    await saveView(phone, path.join(outDir, 'web_app_real_phone.png'));
  }

  check('[6] no message, note or hint on the page uses the command line\'s words', cliWordsSeen.length === 0, cliWordsSeen.join(' || '));
  check('no errors in the browser console', consoleErrors.length === 0, consoleErrors.join(' | '));
} catch (e) {
  check('test ran to the end', false, e.stack || String(e));
  for (const [i, p] of openPages.entries()) {
    await p.screenshot({ path: path.join(outDir, `web_app_failure_${i}.png`), fullPage: true }).catch(() => {});
  }
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server) {
    const exited = new Promise((resolve) => server.child.once('exit', (code, signal) => resolve({ code, signal })));
    server.child.kill('SIGTERM');
    const timeout = new Promise((resolve) => setTimeout(() => resolve(null), 15000));
    const status = await Promise.race([exited, timeout]);
    if (!status) server.child.kill('SIGKILL');
    check('camruler serve stops cleanly on SIGTERM', !!status && status.code === 0, JSON.stringify(status));
  }
  fs.rmSync(work, { recursive: true, force: true });
}
if (docsImgDir) {
  fs.mkdirSync(docsImgDir, { recursive: true });
  for (const view of ['web_app_desktop.png', 'web_app_phone.png']) {
    // In a palette of 256 colours: a third of the bytes, and the same page to the eye.
    if (fs.existsSync(path.join(outDir, view))) writePalettePng(path.join(outDir, view), path.join(docsImgDir, view));
  }
}
const failed = results.filter((r) => !r.ok).length;
console.log(`screenshots and downloads in ${outDir}`);
console.log(`${results.length - failed} passed, ${failed} failed${skipped.length ? `, ${skipped.length} skipped` : ''}`);
process.exit(failed ? 1 : 0);
