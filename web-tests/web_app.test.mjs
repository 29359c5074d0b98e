// Browser test of the camruler web app: real headless Chromium (Debian's package) driven by the
// pinned playwright-core. Registered as the CTest test camruler_web_app_browser
// (src/camruler/server/CMakeLists.txt); run by hand with
//   node web-tests/web_app.test.mjs --camruler build/camruler --out build/test-output/web
// It generates a scene with known ground truth (camruler synth), starts `camruler serve` on a
// free port, uploads the photo, waits for the outlines and the table, checks the dimensions
// against the truth, measures a known distance (the sheet's short side) with the ruler, downloads
// the CSV, removes an object, checks the no-sheet message and the phone layout, saves
// screenshots, and stops the server with SIGTERM (it must exit 0).
// Exit codes: 0 passed, 1 failed, 77 skipped (what is missing is printed).
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
const camruler = path.resolve(args.camruler || path.join(here, '..', 'build', 'camruler'));
const chromiumPath = args.chromium || '/usr/bin/chromium';
const outDir = path.resolve(args.out || path.join(here, '..', 'build', 'test-output', 'web'));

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

// A plain grey PNG made here: a photo without any sheet.
function greyPng(width, height) {
  const crcTable = Array.from({ length: 256 }, (_, n) => {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    return c >>> 0;
  });
  const crc = (buf) => { let c = 0xffffffff; for (const b of buf) c = crcTable[(c ^ b) & 0xff] ^ (c >>> 8); return (c ^ 0xffffffff) >>> 0; };
  const chunk = (type, data) => {
    const len = Buffer.alloc(4); len.writeUInt32BE(data.length);
    const td = Buffer.concat([Buffer.from(type), data]);
    const c = Buffer.alloc(4); c.writeUInt32BE(crc(td));
    return Buffer.concat([len, td, c]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0); ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; ihdr[9] = 2; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0;
  const row = Buffer.alloc(1 + width * 3, 120); row[0] = 0;
  const raw = Buffer.concat(Array.from({ length: height }, () => row));
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk('IHDR', ihdr), chunk('IDAT', zlib.deflateSync(raw)), chunk('IEND', Buffer.alloc(0))]);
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

fs.mkdirSync(outDir, { recursive: true });
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'camruler-web-'));
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'camruler-chromium-'));
let server, context;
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
  const noSheet = path.join(work, 'grey.png');
  fs.writeFileSync(noSheet, greyPng(320, 240));

  server = await startServer();
  check('camruler serve prints the URL to open', /^http:\/\/127\.0\.0\.1:\d+\/$/.test(server.url), server.url);

  context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = context.pages()[0] || await context.newPage();
  const consoleErrors = [];
  // The browser logs every HTTP error status as a console error; the no-sheet 422 is expected.
  page.on('console', (m) => {
    if (m.type() === 'error' && !/status of 422/.test(m.text())) consoleErrors.push(m.text());
  });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));

  await page.goto(server.url);
  check('page loads', (await page.title()).includes('camruler'));
  await page.waitForFunction(() => document.getElementById('server-info').textContent.startsWith('camruler'));

  // Upload and wait for outlines and table.
  await page.setInputFiles('#file-input', photo);
  await page.waitForSelector('#status[data-state="done"]', { timeout: 120000 });
  await page.waitForSelector('#overlay polygon.object-outline');
  await page.waitForSelector('#objects-table tbody tr');
  const outlines = await page.locator('#overlay polygon.object-outline').count();
  const rows = await page.$$eval('#objects-table tbody tr', (trs) => trs.map((tr) => {
    const v = (f) => Number(tr.querySelector(`[data-field="${f}"]`).dataset.value);
    return { id: Number(tr.dataset.id), center: tr.dataset.centerPx.split(',').map(Number),
             length: v('length'), width: v('width'), uncertainty: v('uncertainty') };
  }));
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

  // Hover shows all figures of an object.
  await page.locator('#overlay polygon.object-outline').first().hover({ force: true });
  const tip = await page.locator('#tooltip').textContent();
  check('hover shows the figures', !(await page.locator('#tooltip').isHidden()) && /Diagonal/.test(tip) && /Uncertainty/.test(tip));

  await page.screenshot({ path: path.join(outDir, 'web_app_measured.png'), fullPage: true });

  // Ruler between two known points: sheet corners 0 and 1, the A4's short side (210 mm).
  await page.click('#ruler-button');
  await page.locator('#photo').scrollIntoViewIfNeeded();
  const box = await page.locator('#photo').boundingBox();
  const [imgW, imgH] = truth.image_size;
  const toScreen = (p) => [box.x + (p[0] * box.width) / imgW, box.y + (p[1] * box.height) / imgH];
  const corners = truth.sheets[0].corners_in_image;
  for (const corner of [corners[0], corners[1]]) {
    const [x, y] = toScreen(corner);
    await page.mouse.click(x, y);
  }
  const rulerMm = Number(await page.locator('#ruler-result').getAttribute('data-mm'));
  // One screen pixel is about 1.7 image px here: clicks land within ~1 px, i.e. ~0.5 mm.
  check('ruler measures the sheet side 210 mm', Math.abs(rulerMm - 210) < 2.0, `${rulerMm.toFixed(2)} mm`);
  await page.screenshot({ path: path.join(outDir, 'web_app_ruler.png') });
  await page.click('#ruler-button');

  // CSV download matches the table.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-csv')]);
  const csvPath = path.join(outDir, 'web_app_objects.csv');
  await download.saveAs(csvPath);
  const csv = fs.readFileSync(csvPath, 'utf8').trim().split('\n');
  const header = csv[0].split(',');
  const li = header.indexOf('length_mm'), wi = header.indexOf('width_mm'), ii = header.indexOf('id');
  const csvOk = csv.length - 1 === rows.length && li > 0 && wi > 0 && csv.slice(1).every((line) => {
    const cells = line.split(',');
    const row = rows.find((r) => r.id === Number(cells[ii]));
    return row && Number(cells[li]) === row.length && Number(cells[wi]) === row.width;
  });
  check('CSV download has the table\'s objects and figures', csvOk, `${csv.length - 1} rows, ${download.suggestedFilename()}`);

  // The other downloads are produced too.
  for (const [button, pattern] of [['#download-json', /\.json$/], ['#download-svg', /\.svg$/], ['#download-image', /\.jpg$/]]) {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
    const target = path.join(outDir, d.suggestedFilename());
    await d.saveAs(target);
    const size = fs.statSync(target).size;
    check(`${button.slice(1)} downloads ${d.suggestedFilename()}`, pattern.test(d.suggestedFilename()) && size > 100, `${size} bytes`);
  }
  const svg = fs.readFileSync(path.join(outDir, fs.readdirSync(outDir).find((f) => f.endsWith('.svg'))), 'utf8');
  check('SVG outlines are at true scale (mm)', /width="[\d.]+mm"/.test(svg) && (svg.match(/<polygon/g) || []).length === rows.length);

  // Remove an object: it leaves the outlines, the table and the CSV.
  await page.click('#objects-table tbody tr:first-child button.remove');
  const rowsAfter = await page.locator('#objects-table tbody tr').count();
  const outlinesAfter = await page.locator('#overlay polygon.object-outline').count();
  check('removing an object drops its row and outline', rowsAfter === rows.length - 1 && outlinesAfter === rows.length - 1);

  // Box an object: a box dragged around an outline measures it by its box (GrabCut on the sheet's
  // plane): the same object, about the same size, now marked as coming from the box.
  const target = page.locator('#objects-table tbody tr').first();
  const targetLength = Number(await target.locator('td[data-field="length"]').getAttribute('data-value'));
  const targetCenter = (await target.getAttribute('data-center-px')).split(',').map(Number);
  const outline = page.locator(`#overlay polygon.object-outline[data-id="${await target.getAttribute('data-id')}"]`);
  const ob = await outline.boundingBox();
  await page.click('#box-button');
  await page.mouse.move(ob.x - 15, ob.y - 15);
  await page.mouse.down();
  await page.mouse.move(ob.x + ob.width / 2, ob.y + ob.height / 2, { steps: 4 });
  await page.mouse.move(ob.x + ob.width + 15, ob.y + ob.height + 15, { steps: 4 });
  await page.mouse.up();
  await page.waitForSelector('#objects-table tbody tr[data-source="box"]', { timeout: 120000 });
  const boxed = page.locator('#objects-table tbody tr[data-source="box"]');
  const boxedLength = Number(await boxed.locator('td[data-field="length"]').getAttribute('data-value'));
  const boxedCenter = (await boxed.getAttribute('data-center-px')).split(',').map(Number);
  check('a box dragged around an object measures it from the box',
        Math.abs(boxedLength - targetLength) < Math.max(1.5, 0.05 * targetLength) &&
          Math.hypot(boxedCenter[0] - targetCenter[0], boxedCenter[1] - targetCenter[1]) < 10,
        `${boxedLength} vs ${targetLength} mm`);
  await page.screenshot({ path: path.join(outDir, 'web_app_box.png') });

  // A coin as the reference: the diameter box appears, the objects are measured, and the notes say
  // that a coin gives the scale only.
  await page.selectOption('#reference', 'disc');
  check('choosing a coin shows the diameter box', !(await page.locator('#disc-size').isHidden()));
  await page.fill('#disc-d', '24.26');
  await page.setInputFiles('#file-input', coinPhoto);
  await page.waitForSelector('#status[data-state="done"]', { timeout: 120000 });
  const coinRows = await page.locator('#objects-table tbody tr').count();
  const coinNotes = await page.locator('#notes').textContent();
  check('a coin reference measures the objects and says scale only', coinRows > 0 && /scale only/.test(coinNotes),
        `${coinRows} rows, notes: ${coinNotes}`);
  await page.selectOption('#reference', 'a4');

  // No sheet: a clear message with a hint, no table.
  await page.setInputFiles('#file-input', noSheet);
  await page.waitForSelector('#status[data-state="error"]', { timeout: 60000 });
  const message = await page.locator('#message-text').textContent();
  const hint = await page.locator('#message-hint').textContent();
  check('no-sheet photo gives a message and a hint', !(await page.locator('#message').isHidden()) && message.length > 10 && /sheet|corner/i.test(hint), `${message} / ${hint}`);
  check('no table without a measurement', await page.locator('#objects-table').isHidden());
  check('no-sheet photo says "No sheet found"', /^No sheet found/.test(message), message);
  check('no ruler and no box without an accepted reference',
        (await page.locator('#ruler-button').isDisabled()) && (await page.locator('#box-button').isDisabled()));
  await page.screenshot({ path: path.join(outDir, 'web_app_no_sheet.png') });

  // Phone screen: the page fits without sideways scrolling and still measures.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.setInputFiles('#file-input', photo);
  await page.waitForSelector('#status[data-state="done"]', { timeout: 120000 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  check('phone layout has no sideways scroll', overflow <= 1, `${overflow} px`);
  await page.screenshot({ path: path.join(outDir, 'web_app_phone.png'), fullPage: true });

  check('no errors in the browser console', consoleErrors.length === 0, consoleErrors.join(' | '));
} catch (e) {
  check('test ran to the end', false, e.stack || String(e));
} finally {
  if (context) await context.close().catch(() => {});
  if (server) {
    const exited = new Promise((resolve) => server.child.once('exit', (code, signal) => resolve({ code, signal })));
    server.child.kill('SIGTERM');
    const timeout = new Promise((resolve) => setTimeout(() => resolve(null), 15000));
    const status = await Promise.race([exited, timeout]);
    if (!status) server.child.kill('SIGKILL');
    check('camruler serve stops cleanly on SIGTERM', !!status && status.code === 0, JSON.stringify(status));
  }
  fs.rmSync(work, { recursive: true, force: true });
  fs.rmSync(profile, { recursive: true, force: true });
}
const failed = results.filter((r) => !r.ok).length;
console.log(`screenshots and downloads in ${outDir}`);
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
