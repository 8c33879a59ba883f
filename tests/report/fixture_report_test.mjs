// Browser tests of reports of synthetic outputs (tests/report/fixtures.mjs),
// written by the real `snakesim report`, for what real runs do not give
// cheaply:
//
//   --group large     a 60 s run stored at 1e-4 s (600 001 rows): the report is
//                     under 20 MB, one-row torque peaks survive the display
//                     decimation, and the load-to-first-frame time is printed.
//   --group variants  2 and 200 links; a vertical-plane run with terrain,
//                     contact points, spring torques and a current; a run
//                     that diverged (last row NaN); a lean
//                     trajectory without optional columns; a three-parameter
//                     sweep; and the errors of `snakesim report` on folders
//                     that are neither a run nor a sweep.
//
//   node fixture_report_test.mjs --snakesim BIN --work DIR --shots DIR --group large|variants

import fs from 'node:fs';
import path from 'node:path';
import {Checks, launchBrowser, openReport, runSnakesim, screenshotDir, watchdog} from './harness.mjs';
import {writeRunFixture, writeSweepFixture} from './fixtures.mjs';
import {checkRunReport} from './run_checks.mjs';

const TEST_TIMEOUT_S = 900;
const MAX_REPORT_BYTES = 20 * 1024 * 1024;
/// One-row torque peaks put into the large trajectory (joint 1 is always shown).
const SPIKE_HIGH = {joint: 1, t: 37.1234, value: 7.5};
const SPIKE_LOW = {joint: 1, t: 12.3456, value: -6.25};
const FLOAT32_TOLERANCE = 1e-5;

const argv = process.argv.slice(2);
const get = (k) => (argv.includes(k) ? argv[argv.indexOf(k) + 1] : null);
const opt = {snakesim: get('--snakesim'), work: get('--work'), shots: get('--shots'), group: get('--group') || 'variants'};
const c = new Checks(`report fixtures (${opt.group})`);
let browser = null;
watchdog(TEST_TIMEOUT_S, async () => browser && browser.close());

/// Writes a fixture (fresh folder), then `snakesim report` on it; returns the folder.
function makeRun(name, options) {
  const dir = path.join(opt.work, `fixture_${name}`);
  fs.rmSync(dir, {recursive: true, force: true});
  const t0 = Date.now();
  const info = writeRunFixture(dir, options);
  console.log(`  ${name}: fixture of ${info.rows} rows x ${info.columns.length} columns written in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  const t1 = Date.now();
  runSnakesim(opt.snakesim, ['report', dir]);
  console.log(`  ${name}: snakesim report took ${((Date.now() - t1) / 1000).toFixed(2)} s`);
  return dir;
}

async function large(shots) {
  // A peak one row wide in each direction: the writer sees it at fine
  // resolution, which only min/max decimation keeps.
  const dir = makeRun('large_60s_1e-4', {links: 16, duration: 60, dt: 1e-4, spikes: [SPIKE_HIGH, SPIKE_LOW]});
  const csvSize = fs.statSync(path.join(dir, 'trajectory.csv')).size;
  const size = fs.statSync(path.join(dir, 'report.html')).size;
  console.log(`  large: trajectory.csv ${(csvSize / 1e6).toFixed(0)} MB -> report.html ${(size / 1e6).toFixed(2)} MB`);
  c.ok(size < MAX_REPORT_BYTES, 'large: report of a 60 s run at 1e-4 s is under 20 MB', `${size} bytes`);
  const result = await checkRunReport(browser.context, dir, c, {name: 'fixture_large', shots});

  // Peaks survive: the plotted torque series reaches the spike, and so does the drawn y range.
  const {page, errors} = await openReport(browser.context, path.join(dir, 'report.html'));
  const peak = await page.evaluate((j) => {
    const p = window.snakesimReport.plots.find((q) => q.spec.id === 'plot-torques');
    const s = p.series[j - 1];
    let max = -Infinity;
    let min = Infinity;
    for (const v of s.y) {
      if (v > max) max = v;
      if (v < min) min = v;
    }
    return {max, min, yTop: p.layout.yr[1], yBottom: p.layout.yr[0], points: s.y.length, visible: s.visible};
  }, SPIKE_HIGH.joint);
  console.log(`  large: torque series plotted with ${peak.points} points`);
  c.ok(Math.abs(peak.max - SPIKE_HIGH.value) <= FLOAT32_TOLERANCE * Math.abs(SPIKE_HIGH.value), 'large: a one-row torque maximum survives decimation', `max ${peak.max}`);
  c.ok(Math.abs(peak.min - SPIKE_LOW.value) <= FLOAT32_TOLERANCE * Math.abs(SPIKE_LOW.value), 'large: a one-row torque minimum survives decimation', `min ${peak.min}`);
  c.ok(peak.visible && peak.yTop >= SPIKE_HIGH.value && peak.yBottom <= SPIKE_LOW.value, 'large: the torque plot\'s y axis spans both peaks', `${peak.yBottom} .. ${peak.yTop}`);

  // Playback: frames drawn in 1.5 s at 1x, printed (no timing assertion).
  const fps = await page.evaluate(async () => {
    const api = window.snakesimReport;
    let frames = 0;
    const orig = api.anim.draw.bind(api.anim);
    api.anim.draw = () => { frames++; orig(); };
    api.anim.seek(api.anim.t0);
    api.anim.play();
    await new Promise((r) => setTimeout(r, 1500));
    api.anim.pause();
    api.anim.draw = orig;
    return frames / 1.5;
  });
  console.log(`  large: playback drew ${fps.toFixed(0)} frames per second; first frame ${result && result.firstFrameMs !== null ? result.firstFrameMs.toFixed(0) : '?'} ms after navigation start`);
  c.ok(fps > 0, 'large: playback draws frames');
  c.ok(errors.length === 0, 'large: no console errors while playing', errors.join(' | '));
  await page.close();
  // The 400 MB input is not worth keeping.
  fs.rmSync(path.join(dir, 'trajectory.csv'), {force: true});
}

async function variants(shots) {
  await checkRunReport(browser.context, makeRun('links_2', {links: 2, duration: 3, dt: 0.01}), c, {name: 'fixture_links_2', shots});
  await checkRunReport(browser.context, makeRun('links_200', {links: 200, duration: 4, dt: 2e-3}), c, {name: 'fixture_links_200', shots});

  // Vertical plane with terrain, contact points with forces, spring torques, a current.
  const terrain = [[[-2, 0], [0.6, 0], [0.6, 0.05], [1.2, 0.05], [1.2, 0.1], [3, 0.1], [3, -0.5], [-2, -0.5]]];
  const rich = makeRun('vertical_contacts', {links: 12, duration: 3, dt: 0.005, plane: 'vertical', contacts: 5, spring: true, current: [0.05, 0.02], terrain});
  await checkRunReport(browser.context, rich, c, {name: 'fixture_vertical_contacts', shots});
  {
    const {page, errors} = await openReport(browser.context, path.join(rich, 'report.html'));
    const label = await page.textContent('.anim-view-label');
    c.ok(/side view/.test(label), 'vertical_contacts: side view for a vertical-plane run', label);
    const colours = await page.evaluate(() => {
      const cv = document.getElementById('anim-canvas');
      const d = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data;
      const near = (i, r, g, b) => Math.abs(d[i] - r) < 10 && Math.abs(d[i + 1] - g) < 10 && Math.abs(d[i + 2] - b) < 10;
      let terrainPx = 0;
      let forcePx = 0;
      let currentPx = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (near(i, 0xc9, 0xb9, 0x9b)) terrainPx++;
        if (near(i, 0x2c, 0xa0, 0x2c)) forcePx++;
        if (near(i, 0x17, 0xbe, 0xcf)) currentPx++;
      }
      return {terrainPx, forcePx, currentPx};
    });
    c.ok(colours.terrainPx > 1000, 'vertical_contacts: terrain polygons drawn', JSON.stringify(colours));
    c.ok(colours.forcePx > 50, 'vertical_contacts: contact force arrows drawn', JSON.stringify(colours));
    c.ok(colours.currentPx > 20, 'vertical_contacts: current direction drawn', JSON.stringify(colours));
    c.ok(errors.length === 0, 'vertical_contacts: no console errors', errors.join(' | '));
    await page.close();
  }

  // A run that diverged: the notice on top, and what was computed still shown.
  await checkRunReport(browser.context, makeRun('diverged', {links: 8, duration: 2, dt: 0.01, completed: false}), c, {name: 'fixture_diverged', shots});

  // A lean writer: no optional columns (no CoM, rates, references, power, energies).
  const drop = ['com_x_m', 'com_y_m', 'com_vx_m_per_s', 'com_vy_m_per_s', 'power_abs_W', 'kinetic_energy_J', 'potential_energy_J'];
  for (let i = 1; i < 6; i++) drop.push(`phi_dot_${i}_rad_per_s`, `phi_ref_${i}_rad`);
  await checkRunReport(browser.context, makeRun('lean_columns', {links: 6, duration: 2, dt: 0.01, drop}), c, {name: 'fixture_lean_columns', shots});

  // A sweep over three parameters (lines per value of the next one, mean over the third).
  const sweepDir = path.join(opt.work, 'fixture_sweep_3d');
  fs.rmSync(sweepDir, {recursive: true, force: true});
  const grid = [{key: 'gait.alpha', values: [0.3, 0.5]}, {key: 'gait.omega', values: [1, 2, 3]}, {key: 'gait.delta', values: [0.4, 0.6]}];
  const info = writeSweepFixture(sweepDir, {grid, failCase: 4});
  runSnakesim(opt.snakesim, ['report', sweepDir]);
  {
    const {page, errors, requests} = await openReport(browser.context, path.join(sweepDir, 'report.html'));
    const plots = await page.$$eval('.plot-card', (e) => e.map((x) => ({id: x.id, n: Number(x.dataset.seriesCount)})));
    c.ok(plots.length === grid.length * info.metrics.length, 'sweep_3d: one plot per metric and parameter, no heat maps', `${plots.length}`);
    const wantLines = grid.map((g, a) => grid[(a + 1) % grid.length].values.length);
    c.ok(plots.every((p, i) => p.n === wantLines[Math.floor(i / info.metrics.length)]), 'sweep_3d: a line per value of the next parameter');
    const notice = await page.textContent('#notice-incomplete');
    c.ok(/1 of 12 cases did not complete/.test(notice), 'sweep_3d: failed case reported in words', notice);
    c.ok(errors.length === 0 && requests.length === 0, 'sweep_3d: no console errors or requests', errors.join(' | '));
    await page.screenshot({path: path.join(shots, 'fixture_sweep_3d_page.png'), fullPage: true});
    await page.close();
  }

  // Folders that are neither: the error names what is missing.
  const empty = path.join(opt.work, 'fixture_not_a_run');
  fs.rmSync(empty, {recursive: true, force: true});
  fs.mkdirSync(empty, {recursive: true});
  let r = runSnakesim(opt.snakesim, ['report', empty], {allowFail: true});
  c.ok(r.status !== 0 && /summary\.json/.test(r.stderr + r.stdout), 'report on an empty folder fails naming summary.json', (r.stderr + r.stdout).trim());
  fs.writeFileSync(path.join(empty, 'results.csv'), 'case,completed\n0,1\n');
  r = runSnakesim(opt.snakesim, ['report', empty], {allowFail: true});
  c.ok(r.status !== 0 && /sweep\.json/.test(r.stderr + r.stdout), 'report on results.csv without sweep.json fails naming sweep.json', (r.stderr + r.stdout).trim());
}

try {
  fs.mkdirSync(opt.work, {recursive: true});
  const shots = screenshotDir(opt.shots);
  browser = await launchBrowser();
  if (opt.group === 'large') await large(shots);
  else await variants(shots);
} catch (err) {
  c.ok(false, `${opt.group}: test ran to the end`, err && err.stack);
} finally {
  if (browser) await browser.close();
}
c.finish();
