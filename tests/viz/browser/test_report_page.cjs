// The 3D view of report.html in a real browser: headless Chromium (software WebGL) opens the
// page from file://, and the test fails unless the page logs no console error, its WebGL
// canvas is not blank (a screenshot checked by pixels), a click on a table row selects that
// row's marker, a click on a marker selects its row, and the rejected-segment toggle works.
// The run folder is made first: `dingdent synth` of a small casing panel, then `dingdent run`.
//
// node test_report_page.cjs --dingdent BIN --node-modules DIR --chromium EXE --work DIR [--screenshot PNG]
'use strict';
const { execFileSync } = require('child_process');
const fs = require('fs');
const path = require('path');
const { pathToFileURL } = require('url');

function args() {
  const out = {};
  const a = process.argv.slice(2);
  for (let i = 0; i + 1 < a.length; i += 2) out[a[i].replace(/^--/, '')] = a[i + 1];
  for (const k of ['dingdent', 'node-modules', 'chromium', 'work'])
    if (!out[k]) throw new Error(`missing --${k}`);
  return out;
}

const SPEC = `scans:
  - name: panel
    seed: 7
    panel: {shape: flat, size_mm: [200, 150], corner_radius_mm: 3, border_roll_mm: 3}
    deformations:
      - {type: dent, profile: hammer, position: [-52, 24], diameter_mm: 21, depth_mm: 2.5}
      - {type: ding, profile: hammer, position: [40, -30], diameter_mm: 20, depth_mm: 2.4}
    scanner: {viewpoint: [40, -90, 480], look_at: [0, 0, 0], spacing_mm: 1.4, target_points: 14000, noise_sigma_mm: 0.05}
    operator: {min_size_mm: 10, max_size_mm: 40}
`;

function makeRun(o) {
  fs.rmSync(o.work, { recursive: true, force: true });
  fs.mkdirSync(o.work, { recursive: true });
  fs.writeFileSync(path.join(o.work, 'spec.yaml'), SPEC);
  const scans = path.join(o.work, 'scans');
  execFileSync(o.dingdent, ['-q', 'synth', path.join(o.work, 'spec.yaml'), '--output', scans], { stdio: 'inherit' });
  const scan = fs.readdirSync(scans).find((f) => f.endsWith('.ply') || f.endsWith('.pcd'));
  if (!scan) throw new Error(`dingdent synth wrote no scan into ${scans}`);
  const run = path.join(o.work, 'run');
  execFileSync(o.dingdent, ['-q', 'run', path.join(scans, scan), '--output', run, '--min-size', '10', '--max-size', '40'],
               { stdio: 'inherit', env: { ...process.env, DISPLAY: '' } });
  const page = path.join(run, 'report.html');
  if (!fs.existsSync(page)) throw new Error(`dingdent run wrote no ${page}`);
  return page;
}

function check(ok, what, failures) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}

// How much of the screenshot is not the empty background, and how many colours it has.
function pixelStats(PNG, buffer, background) {
  const png = PNG.sync.read(buffer);
  let drawn = 0;
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (Math.abs(r - background[0]) + Math.abs(g - background[1]) + Math.abs(b - background[2]) > 24) ++drawn;
    colours.add((r >> 3) << 10 | (g >> 3) << 5 | (b >> 3));
  }
  return { drawn: drawn / (png.width * png.height), colours: colours.size, width: png.width, height: png.height };
}

async function main() {
  const o = args();
  const { chromium } = require(path.resolve(o['node-modules'], 'playwright-core'));
  const { PNG } = require(path.resolve(o['node-modules'], 'pngjs'));
  const pageFile = makeRun(o);
  const failures = [];
  const browser = await chromium.launch({
    executablePath: o.chromium, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
    await page.goto(pathToFileURL(pageFile).href);
    const state = await page.waitForFunction(() => document.documentElement.dataset.view3d, null, { timeout: 90000 })
                            .then((h) => h.jsonValue()).catch(() => 'never ready');
    check(state === 'ready', `the 3D view is ready (${state}; unavailable note: ${await page.locator('#view3d-unavailable').count()})`, failures);
    if (state !== 'ready') return failures.concat(errors);

    const canvas = page.locator('#view3d canvas');
    await page.evaluate(() => window.dingdentView.home());
    const shot = await canvas.screenshot();
    if (o.screenshot) fs.writeFileSync(o.screenshot, shot);
    const stats = pixelStats(PNG, shot, [0xf4, 0xf6, 0xf9]);
    check(stats.width > 600 && stats.height > 400, `the canvas is ${stats.width} x ${stats.height} px`, failures);
    check(stats.drawn > 0.05, `${(100 * stats.drawn).toFixed(1)}% of the canvas is drawn (> 5%)`, failures);
    check(stats.colours > 40, `the canvas has ${stats.colours} colours (> 40: shaded and coloured, not flat)`, failures);

    const keys = await page.$$eval('tr[data-marker]', (rows) => rows.map((r) => r.dataset.marker));
    const rejected = keys.filter((k) => k.startsWith('r'));
    const toggle = page.locator('#view3d-rejected');
    const shown = () => page.evaluate(() => window.dingdentView.rejectedVisible);
    check(!(await toggle.isChecked()) && !(await shown()), 'rejected segments start hidden', failures);
    await toggle.check();
    check(await shown(), `the toggle shows the ${rejected.length} rejected segments`, failures);
    await toggle.uncheck();
    check(!(await shown()), 'and hides them again', failures);
    const kept = keys.filter((k) => k.startsWith('d'));
    check(kept.length >= 1, `the table has ${kept.length} deformation rows with markers`, failures);
    if (kept.length >= 1) {
      // Row -> marker: click the row's type cell (the id cell is a link to the card).
      await page.locator(`tr[data-marker="${kept[0]}"] td:nth-child(2)`).click();
      const sel = await page.evaluate(() => window.dingdentView.selected);
      check(sel === kept[0], `a click on row ${kept[0]} selects marker ${sel}`, failures);
      // Marker -> row: select something else, then click the marker where the camera shows it.
      const other = keys.find((k) => k !== kept[0]);
      await page.evaluate((k) => { window.dingdentView.home(); if (k) window.dingdentView.select(k); }, other);
      await canvas.scrollIntoViewIfNeeded();
      const at = await page.evaluate((k) => window.dingdentView.markerScreenPosition(k), kept[0]);
      await page.mouse.click(at.x, at.y);
      const back = await page.evaluate(() => [window.dingdentView.selected, document.querySelector('tr.selected')?.dataset.marker]);
      if (o.screenshot) fs.writeFileSync(o.screenshot.replace(/\.png$/, '-selected.png'), await canvas.screenshot());
      check(back[0] === kept[0] && back[1] === kept[0], `a click on marker ${kept[0]} at (${at.x.toFixed(0)}, ${at.y.toFixed(0)}) selects it and its row (${back})`, failures);
    }
    check(errors.length === 0, `no console error (${errors.join(' | ') || 'none'})`, failures);
  } finally {
    await browser.close();
  }
  return failures;
}

main().then((failures) => {
  if (failures.length) { console.error(`FAILED: ${failures.length} check(s)`); process.exit(1); }
  console.log('all checks passed');
}, (e) => { console.error(`FAILED: ${e.stack || e}`); process.exit(1); });
