// Checks of a run report in the browser, shared by the tests on real runs and
// on synthetic outputs. Everything expected is derived from the run's own
// files (trajectory.csv header and last row, summary.json), not from the page.

import fs from 'node:fs';
import path from 'node:path';
import {csvHeadTail, decodePng, openReport} from './harness.mjs';

/// Colours of the links in the animation (report/src/anim.js).
const SNAKE_COLORS = [[0x3f, 0x6f, 0xb0], [0x6a, 0x98, 0xd3], [0xd1, 0x49, 0x5b]];
/// A pixel "changed" when a channel moved by more than this (0-255).
const PIXEL_CHANGE = 48;
/// Pixels of a snake colour that must be found in its box; changed pixels
/// that must be found in each of the first and last boxes.
const MIN_SNAKE_PIXELS = 30;
const MIN_CHANGED_PIXELS = 30;
/// Time shown on screen is rounded to the millisecond.
const TIME_TOLERANCE_S = 0.0005 + 1e-9;
const EXPORT_PNG_SIZE = [1800, 1040];

function count(header, re) {
  return header.filter((h) => re.test(h)).length;
}

/// Plot id -> expected series count (absent plots map to 0), from the header.
export function expectedSeries(header) {
  const has = (n) => header.includes(n);
  const tau = count(header, /^tau_\d+_Nm$/);
  const phidot = count(header, /^phi_dot_\d+_rad_per_s$/);
  const netPower = tau > 0 && tau === phidot;
  return {
    'plot-com-path': has('com_x_m') && has('com_y_m') ? 1 : 0,
    'plot-velocity': has('forward_velocity_m_per_s') ? 2 : 0,
    'plot-joint-angles': count(header, /^phi_\d+_rad$/) + count(header, /^phi_ref_\d+_rad$/),
    'plot-torques': tau,
    'plot-spring-torques': count(header, /^spring_tau_\d+_Nm$/),
    'plot-power': (has('power_abs_W') || netPower ? 1 : 0) + (netPower ? 1 : 0),
    'plot-contact-force': ['contact_fn_total_N', 'contact_fx_total_N', 'contact_fy_total_N'].filter(has).length,
    'plot-contact-count': has('contact_count') ? 1 : 0,
    'plot-energy': (has('kinetic_energy_J') ? 1 : 0) + (has('potential_energy_J') ? 1 : 0),
  };
}

function pixel(img, x, y) {
  const i = (y * img.width + x) * img.channels;
  return [img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]];
}

/// Pixels inside box [x0, y0, x1, y1] that changed between two images, and
/// pixels of a snake colour in the first image.
function compareInBox(a, b, box) {
  const x0 = Math.max(Math.floor(box[0]), 0);
  const y0 = Math.max(Math.floor(box[1]), 0);
  const x1 = Math.min(Math.ceil(box[2]), a.width - 1);
  const y1 = Math.min(Math.ceil(box[3]), a.height - 1);
  let changed = 0;
  let snake = 0;
  for (let y = y0; y <= y1; y++) {
    for (let x = x0; x <= x1; x++) {
      const p = pixel(a, x, y);
      const q = pixel(b, x, y);
      if (Math.max(Math.abs(p[0] - q[0]), Math.abs(p[1] - q[1]), Math.abs(p[2] - q[2])) > PIXEL_CHANGE) changed++;
      if (SNAKE_COLORS.some((c) => Math.abs(c[0] - p[0]) < 14 && Math.abs(c[1] - p[1]) < 14 && Math.abs(c[2] - p[2]) < 14)) snake++;
    }
  }
  return {changed, snake};
}

async function shownTime(page) {
  const text = await page.textContent('#anim-time');
  const m = /t = (-?[0-9.]+) s/.exec(text || '');
  return m ? Number(m[1]) : NaN;
}

/// Saves what a button offers for download; returns the file's bytes.
async function download(page, selector, saveAs) {
  await page.locator(selector).scrollIntoViewIfNeeded();
  const [dl] = await Promise.all([page.waitForEvent('download', {timeout: 20000}), page.click(selector)]);
  const file = await dl.path();
  const bytes = fs.readFileSync(file);
  if (saveAs) fs.writeFileSync(saveAs, bytes);
  return {bytes, name: dl.suggestedFilename()};
}

/// All checks of one run report. opts: {name, shots, motion (check that the
/// snake moved between first and last frame; default true)}.
export async function checkRunReport(context, dir, c, opts) {
  const name = opts.name;
  const shot = (suffix) => path.join(opts.shots, `${name}_${suffix}`);
  const file = path.join(dir, 'report.html');
  if (!c.ok(fs.existsSync(file), `${name}: report.html written`)) return;
  const size = fs.statSync(file).size;
  console.log(`  ${name}: report.html is ${(size / 1e6).toFixed(2)} MB`);
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const {header, first: firstRow, last} = csvHeadTail(path.join(dir, 'trajectory.csv'));
  const tLast = Number(last[header.indexOf('time_s')]);
  const t0 = firstRow ? Number(firstRow[header.indexOf('time_s')]) : tLast;
  const span = tLast > t0;

  const {page, requests, errors, loadMs} = await openReport(context, file);
  const firstFrameMs = await page.evaluate(() => window.snakesimReport.firstFrameMs);
  console.log(`  ${name}: load to first frame ${firstFrameMs === null ? '?' : firstFrameMs.toFixed(0)} ms (from navigation start), all plots drawn after ${loadMs} ms`);
  c.ok(requests.length === 0, `${name}: no network requests`, requests.join(' '));
  c.ok(errors.length === 0, `${name}: no console errors`, errors.join(' | '));
  c.ok(firstFrameMs !== null, `${name}: first animation frame drawn`);

  // The not-completed notice: there exactly when the run did not complete, on top, in words.
  const notice = await page.$('#notice-incomplete');
  if (summary.completed === false) {
    const text = notice ? await notice.textContent() : '';
    c.ok(notice !== null && /did not complete/i.test(text), `${name}: says "did not complete" in words`, text);
    if (notice) {
      const nb = await notice.boundingBox();
      const ab = await page.locator('#animation').boundingBox();
      c.ok(nb && ab && nb.y + nb.height <= ab.y, `${name}: the notice is above the animation and plots`);
      if (summary.failure) c.ok(text.includes(summary.failure), `${name}: the notice gives the failure message`);
    }
  } else {
    c.ok(notice === null, `${name}: no not-completed notice on a completed run`);
  }

  // Scrub with the slider (keyboard, as a person would): Home, then End.
  await page.selectOption('#view-mode', 'fixed');
  await page.focus('#scrub');
  await page.keyboard.press('Home');
  const tFirst = await shownTime(page);
  const canvas = page.locator('#anim-canvas');
  const first = decodePng(await canvas.screenshot({path: shot('first_frame.png')}));
  const boxFirst = await page.evaluate(() => window.snakesimReport.anim.snakeScreenBox());
  await page.keyboard.press('End');
  const tEnd = await shownTime(page);
  c.ok(Math.abs(tEnd - tLast) <= TIME_TOLERANCE_S, `${name}: scrubbing to the end shows the final simulated time`, `shown ${tEnd}, last time_s ${tLast}`);
  c.ok(Math.abs(tFirst - t0) <= TIME_TOLERANCE_S, `${name}: scrubbing to the start shows the first time`, `shown ${tFirst}, first time_s ${t0}`);
  const lastImg = decodePng(await canvas.screenshot({path: shot('last_frame.png')}));
  const boxLast = await page.evaluate(() => window.snakesimReport.anim.snakeScreenBox());
  const atFirst = compareInBox(first, lastImg, boxFirst);
  const atLast = compareInBox(lastImg, first, boxLast);
  c.ok(atFirst.snake >= MIN_SNAKE_PIXELS, `${name}: the snake is drawn where its first pose puts it`, `${atFirst.snake} snake-coloured pixels`);
  if (opts.motion !== false && span) {
    c.ok(atLast.snake >= MIN_SNAKE_PIXELS, `${name}: the snake is drawn where its last pose puts it`, `${atLast.snake} snake-coloured pixels`);
    c.ok(atFirst.changed >= MIN_CHANGED_PIXELS && atLast.changed >= MIN_CHANGED_PIXELS,
      `${name}: first and last frames differ where the snake was and went`, `changed ${atFirst.changed} / ${atLast.changed} px`);
  }

  // Play advances the time, pause holds it (looping, so that a short run
  // cannot end by itself between the two clicks).
  await page.keyboard.press('Home');
  await page.check('#loop');
  await page.selectOption('#speed', tLast - t0 >= 2 ? '1' : '0.1');
  await page.click('#btn-play');
  const moved = span ? await page.waitForFunction((t) => window.snakesimReport.anim.t > t, tFirst, {timeout: 10000}).then(() => true, () => false) : false;
  const label = await page.textContent('#btn-play');
  await page.click('#btn-play');
  const tPlayed = await shownTime(page);
  await page.waitForTimeout(300);
  const tHeld = await shownTime(page);
  await page.uncheck('#loop');
  if (span) {
    c.ok(/Pause/.test(label), `${name}: the play button turns into pause while playing`, label);
    c.ok(moved && tPlayed > tFirst, `${name}: play advances the simulated time`, `${tFirst} -> ${tPlayed}`);
  }
  c.ok(tHeld === tPlayed, `${name}: pause holds it`, `${tPlayed} -> ${tHeld}`);

  // Series count of every plot, from the header of trajectory.csv.
  const expected = expectedSeries(header);
  for (const [id, n] of Object.entries(expected)) {
    const got = await page.evaluate((pid) => {
      const el = document.getElementById(pid);
      return el ? {attr: Number(el.dataset.seriesCount), legend: el.querySelectorAll('.legend-item').length} : null;
    }, id);
    if (n === 0) c.ok(got === null, `${name}: no ${id} (no such columns)`);
    else c.ok(got && got.attr === n && got.legend === n, `${name}: ${id} has ${n} series`, JSON.stringify(got));
  }

  // A click in a time plot moves the animation there; every plot's cursor follows.
  const vel = page.locator('#plot-velocity .plot-overlay');
  if (await vel.count()) {
    await vel.scrollIntoViewIfNeeded();
    const target = await page.evaluate(() => {
      const p = window.snakesimReport.plots.find((q) => q.spec.id === 'plot-velocity');
      const L = p.layout;
      const t = (L.xr[0] + L.xr[1]) / 2;
      return {x: p.xToPx(L, t), y: L.top + L.plotH / 2, t, dtPerPx: (L.xr[1] - L.xr[0]) / L.plotW};
    });
    await vel.click({position: {x: target.x, y: target.y}});
    const tClicked = await shownTime(page);
    c.ok(Math.abs(tClicked - target.t) <= 2 * target.dtPerPx + TIME_TOLERANCE_S, `${name}: a click in a plot moves the animation to that time`, `${tClicked} vs ${target.t}`);
    const ids = await page.evaluate(() => window.snakesimReport.plots.filter((p) => p.spec.timeCursor).map((p) => p.spec.id));
    const missing = [];
    for (const id of ids) {
      await page.locator(`#${id}`).scrollIntoViewIfNeeded();
      // Polls for up to a second: a plot scrolled into view draws its cursor on the next frames.
      const red = await page.evaluate(async (pid) => {
        const redAtCursor = () => {
          const api = window.snakesimReport;
          const p = api.plots.find((q) => q.spec.id === pid);
          const L = p.layout;
          const dpr = window.devicePixelRatio || 1;
          const t = api.anim.t;
          let x = p.kind === 'line' ? p.xToPx(L, t) : null;
          let y0 = L.top;
          let h = L.plotH;
          if (p.kind === 'xy') {
            // the dot at the CoM position of time t
            const s = p.series[0];
            let k = 0;
            // the nearest point that can be drawn, as the page picks it (a diverged run
            // ends on values past float32 range)
            const drawable = (i) => Number.isFinite(s.x[i]) && Number.isFinite(s.y[i]);
            while (k < s.t.length && !drawable(k)) k++;
            for (let i = 0; i < s.t.length; i++) {
              if (drawable(i) && Math.abs(s.t[i] - t) < Math.abs(s.t[k] - t)) k = i;
            }
            x = p.xToPx(L, s.x[k]);
            y0 = p.yToPx(L, s.y[k]) - 3;
            h = 6;
          }
          const img = p.overlay.getContext('2d').getImageData(Math.round((x - 2) * dpr), Math.round(y0 * dpr),
            Math.round(5 * dpr), Math.max(Math.round(h * dpr), 1));
          let n = 0;
          for (let i = 0; i < img.data.length; i += 4) {
            if (img.data[i] > 170 && img.data[i + 1] < 100 && img.data[i + 2] < 100 && img.data[i + 3] > 100) n++;
          }
          return n;
        };
        let found = 0;
        for (let tries = 0; tries < 20 && found < 3; tries++) {
          await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
          if (tries) await new Promise((r) => setTimeout(r, 50));
          found = redAtCursor();
        }
        return found;
      }, id);
      if (red < 3) missing.push(`${id} (${red})`);
    }
    c.ok(missing.length === 0, `${name}: the cursor of all ${ids.length} plots sits at the animation's time`, missing.join(', '));
  }

  // Save as PNG (valid image of the export size) and as SVG (well-formed, one path per shown series).
  const firstPlot = (await page.$('#plot-com-path')) ? '#plot-com-path' : '#plot-velocity';
  const png = await download(page, `${firstPlot} .btn-png`, shot('saved_plot.png'));
  let decoded = null;
  try {
    decoded = decodePng(png.bytes);
  } catch (err) {
    c.ok(false, `${name}: saved PNG decodes`, err.message);
  }
  if (decoded) {
    c.ok(decoded.width === EXPORT_PNG_SIZE[0] && decoded.height === EXPORT_PNG_SIZE[1], `${name}: saved PNG is a valid ${EXPORT_PNG_SIZE.join('x')} image`, `${decoded.width}x${decoded.height}`);
    let ink = 0;
    for (let i = 0; i < decoded.pixels.length; i += decoded.channels) if (decoded.pixels[i] < 200 || decoded.pixels[i + 1] < 200 || decoded.pixels[i + 2] < 200) ink++;
    c.ok(ink > 0.01 * decoded.width * decoded.height, `${name}: saved PNG shows the plot (not blank)`, `${ink} dark pixels`);
    c.ok(/\.png$/.test(png.name), `${name}: PNG file name ends in .png`, png.name);
  }
  if (await page.$('#plot-joint-angles')) {
    const svg = await download(page, '#plot-joint-angles .btn-svg', shot('saved_plot.svg'));
    const text = svg.bytes.toString('utf8');
    const check = await page.evaluate((t) => {
      const doc = new DOMParser().parseFromString(t, 'image/svg+xml');
      const p = window.snakesimReport.plots.find((q) => q.spec.id === 'plot-joint-angles');
      return {wellFormed: doc.querySelector('parsererror') === null && doc.documentElement.nodeName === 'svg',
        paths: doc.querySelectorAll('path.series').length, shown: p.series.filter((s) => s.visible).length,
        texts: [...doc.querySelectorAll('text')].map((n) => n.textContent)};
    }, text);
    c.ok(check.wellFormed, `${name}: saved SVG is well-formed`);
    c.ok(check.paths === check.shown && check.shown > 0, `${name}: saved SVG has one path per shown series`, `${check.paths} vs ${check.shown}`);
    c.ok(check.texts.includes('time (s)') && check.texts.includes('joint angle (rad)'), `${name}: saved SVG has axis labels with units`);
  }

  // Metrics table and scenario.
  const rows = await page.$$eval('#metrics-table tbody tr', (r) => r.length);
  c.ok(rows === Object.keys(summary.metrics || {}).length, `${name}: metrics table lists every metric of summary.json`, `${rows}`);
  const untitled = await page.$$eval('#metrics-table tbody tr', (r) => r.filter((tr) => !tr.title).map((tr) => tr.cells[0].textContent));
  c.ok(untitled.length === 0, `${name}: every metric row says what it means (hover text)`, untitled.join(', '));
  if (typeof summary.scenario_yaml === 'string' && summary.scenario_yaml.length) {
    const yaml = await page.textContent('#scenario-yaml');
    c.ok(yaml.trim() === summary.scenario_yaml.trim(), `${name}: shows the resolved scenario YAML`);
  }

  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({path: shot('page.png'), fullPage: true});
  const ok = errors.length === 0;
  c.ok(ok, `${name}: still no console errors after interacting`, errors.join(' | '));
  await page.close();
  return {page: null, size, firstFrameMs};
}
