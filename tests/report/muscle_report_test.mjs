// Browser test: the animation of a muscle run draws every pneumatic muscle as
// the line between its attachment points, coloured by its pressure (vented
// to supply), with a legend.
//
//   node muscle_report_test.mjs --snakesim BIN --work DIR --shots DIR --name NAME -- SNAKESIM_ARGS...
//
// Runs `snakesim SNAKESIM_ARGS --out WORK/NAME` (a muscle scenario, with
// --report), opens its report in headless Chromium, and at two frames where
// muscle 1 L is vented and pressurised checks, against the run's own files
// (summary.json's drawn_lines, trajectory.csv):
//   - one line per muscle is drawn (2 per joint);
//   - each drawn line's world length is the muscle length of the trajectory
//     (so the attachment geometry reached the page);
//   - each line's value is the pressure of its trajectory row;
//   - the canvas pixel at the middle of each line has the line's colour (it
//     was drawn, on top);
//   - colour follows pressure: over all lines of both frames, of two lines
//     whose pressures differ by more than a fifth of the supply, the higher
//     one is redder (R - B larger), and muscle 1 L is blue when vented, red
//     when pressurised;
//   - the legend names pressure from 0 to the supply pressure in kPa.

import fs from 'node:fs';
import path from 'node:path';
import {openReport, readCsv, reportTest, runSnakesim, testArgs} from './harness.mjs';
import {checkRunReport} from './run_checks.mjs';

const TEST_TIMEOUT_S = 540;
/// A channel of the pixel under a line's middle may differ from its colour by this (0-255; antialiasing).
const PIXEL_TOLERANCE = 12;
/// Drawn length against trajectory.csv's muscle length (m): float32 frames, 6-digit CSV.
const LENGTH_TOLERANCE_M = 2e-5;
/// Pressure on the page against trajectory.csv (relative; float32 frames, 6-digit CSV).
const PRESSURE_TOLERANCE = 1e-4;
/// Lines whose middle lies this close (px) to the CoM marker are not pixel-checked.
const COM_MARKER_CLEARANCE_PX = 10;
/// Pressure fractions of supply: "vented" below, "pressurised" above.
const VENTED = 0.1;
const PRESSURISED = 0.9;
/// Pairs of lines compared for colour order differ by more than this fraction of the supply.
const ORDER_GAP = 0.2;

const opt = testArgs(process.argv.slice(2), 'muscle');
await reportTest(opt, TEST_TIMEOUT_S, async ({c, out, shots, openBrowser}) => {
  runSnakesim(opt.snakesim, [...opt.args, '--out', out]);
  if (!opt.args.includes('--report')) runSnakesim(opt.snakesim, ['report', out]);

  const summary = JSON.parse(fs.readFileSync(path.join(out, 'summary.json'), 'utf8'));
  const traj = readCsv(path.join(out, 'trajectory.csv'));
  const col = (n) => traj.header.indexOf(n);
  const pressureCols = traj.header.filter((h) => /^pressure_\d+_[LR]_Pa$/.test(h));
  const lines = summary.drawn_lines || [];
  const joints = summary.model.links - 1;
  c.ok(pressureCols.length === 2 * joints && lines.length === 2 * joints,
    `summary.json has one drawn line per muscle (2 x ${joints} joints)`, `${lines.length} lines, ${pressureCols.length} pressure columns`);
  const supply = lines.length ? lines[0].value_range[1] : NaN;
  c.ok(lines.every((l) => l.value_range[0] === 0 && l.value_range[1] === supply && pressureCols.includes(l.value_column)),
    'every line is coloured by its pressure column, from 0 Pa to the supply pressure');

  const browser = await openBrowser();
  const {page, errors} = await openReport(browser.context, path.join(out, 'report.html'));
  c.ok(errors.length === 0, 'no console errors', errors.join(' | '));
  await page.selectOption('#view-mode', 'fixed');
  if (await page.isChecked('#show-trails')) await page.click('#show-trails');

  // Two frames: muscle 1 L vented, then pressurised.
  const frames = await page.evaluate(({vented, pressurised, supply}) => {
    const a = window.snakesimReport.anim;
    const p = a.anim.cols.pressure_1_L_Pa;
    let lo = -1;
    let hi = -1;
    for (let i = 0; i < a.time.length; i++) {
      if (lo < 0 && p[i] < vented * supply && a.time[i] > 0) lo = i;
      if (hi < 0 && p[i] > pressurised * supply) hi = i;
    }
    return [lo, hi].map((i) => (i >= 0 ? a.time[i] : null));
  }, {vented: VENTED, pressurised: PRESSURISED, supply});
  c.ok(frames.every((t) => t !== null), 'the run has frames with muscle 1 L vented and pressurised', JSON.stringify(frames));

  const seen = [];
  for (const [k, t] of frames.entries()) {
    if (t === null) continue;
    const got = await page.evaluate(({t, clearance}) => {
      const a = window.snakesimReport.anim;
      a.pause();
      a.seek(t);
      const ctx = a.canvas.getContext('2d');
      const dpr = window.devicePixelRatio || 1;
      const pose = a.poseAt(a.t);
      const com = a.comAt(pose, a.points(pose));
      const [cx, cy] = a.worldToScreen(com[0], com[1]);
      return a.drawnLines.map((l) => {
        const mx = (l.screen[0] + l.screen[2]) / 2;
        const my = (l.screen[1] + l.screen[3]) / 2;
        const px = ctx.getImageData(Math.round(mx * dpr), Math.round(my * dpr), 1, 1).data;
        return {...l, pixel: [px[0], px[1], px[2]], nearCom: Math.hypot(mx - cx, my - cy) < clearance, t: a.t};
      });
    }, {t, clearance: COM_MARKER_CLEARANCE_PX});
    const label = k === 0 ? 'muscle 1 L vented' : 'muscle 1 L pressurised';
    await page.locator('#anim-canvas').screenshot({path: path.join(shots, `${opt.name}_${k === 0 ? 'vented' : 'pressurised'}.png`)});
    c.ok(got.length === lines.length, `${label} (t = ${t.toFixed(3)} s): ${got.length} muscles drawn`, `expected ${lines.length}`);
    // The trajectory row of this frame (frames are rows of trajectory.csv).
    const rows = traj.rows.map((r) => Number(r[col('time_s')]));
    let r = 0;
    for (let i = 1; i < rows.length; i++) if (Math.abs(rows[i] - t) < Math.abs(rows[r] - t)) r = i;
    const row = traj.rows[r];
    c.ok(Math.abs(rows[r] - t) < 1e-6, `${label}: the frame is trajectory row ${r + 1}`, `${rows[r]} vs ${t}`);
    let badLen = [];
    let badP = [];
    let badPixel = [];
    for (const l of got) {
      const lenCol = l.column.replace(/^pressure_/, 'muscle_length_').replace(/_Pa$/, '_m');
      const L = Number(row[col(lenCol)]);
      const drawn = Math.hypot(l.world[2] - l.world[0], l.world[3] - l.world[1]);
      if (!(Math.abs(drawn - L) <= LENGTH_TOLERANCE_M)) badLen.push(`${l.name}: ${drawn} vs ${L}`);
      const P = Number(row[col(l.column)]);
      if (!(Math.abs(l.value - P) <= PRESSURE_TOLERANCE * supply)) badP.push(`${l.name}: ${l.value} vs ${P}`);
      if (!l.nearCom && !l.pixel.every((v, ch) => Math.abs(v - l.rgb[ch]) <= PIXEL_TOLERANCE))
        badPixel.push(`${l.name}: pixel ${l.pixel} vs ${l.rgb}`);
      seen.push(l);
    }
    c.ok(badLen.length === 0, `${label}: drawn lengths are the trajectory's muscle lengths (${LENGTH_TOLERANCE_M} m)`, badLen.join('; '));
    c.ok(badP.length === 0, `${label}: each line's value is its pressure in trajectory.csv`, badP.join('; '));
    c.ok(badPixel.length === 0 && got.some((l) => !l.nearCom),
      `${label}: the pixel under each line's middle has the line's colour (+-${PIXEL_TOLERANCE})`, badPixel.join('; '));
    const m1 = got.find((l) => l.column === 'pressure_1_L_Pa');
    if (m1) {
      const redder = m1.rgb[0] - m1.rgb[2];
      c.ok(k === 0 ? redder < 0 : redder > 0, `${label}: muscle 1 L is ${k === 0 ? 'blue' : 'red'} (R - B = ${redder})`);
    }
  }
  // Colour order follows pressure over every pair of lines seen.
  let pairs = 0;
  const wrong = [];
  for (const a of seen)
    for (const b of seen) {
      if (!(a.value - b.value > ORDER_GAP * supply)) continue;
      pairs++;
      if (!(a.pixel[0] - a.pixel[2] > b.pixel[0] - b.pixel[2]) && !a.nearCom && !b.nearCom)
        wrong.push(`${a.name}@${a.t.toFixed(2)} (${a.value.toFixed(0)} Pa) not redder than ${b.name}@${b.t.toFixed(2)} (${b.value.toFixed(0)} Pa)`);
    }
  c.ok(pairs > 0 && wrong.length === 0, `colour follows pressure on screen: of ${pairs} pairs, the higher pressure is redder`, wrong.slice(0, 5).join('; '));

  const legend = await page.$('#line-legend');
  const text = legend ? await legend.textContent() : '';
  c.ok(/pressure/.test(text) && text.includes('0 kPa') && text.includes(`${supply / 1000} kPa`),
    `legend: pressure from 0 to ${supply / 1000} kPa`, text);
  // Switched off, no muscle is drawn.
  await page.click('#show-lines');
  const off = await page.evaluate(() => window.snakesimReport.anim.drawnLines.length);
  c.ok(off === 0, 'the muscles checkbox hides them', `${off} drawn`);
  await page.close();
  // The rest of the report, as for every run.
  await checkRunReport(browser.context, out, c, {name: opt.name, shots, motion: true});
});
