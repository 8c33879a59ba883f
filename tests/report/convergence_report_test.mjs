// Browser test of the report of a real convergence study of the snakesim binary.
//
//   node convergence_report_test.mjs --snakesim BIN --work DIR --shots DIR --name NAME
//
// Writes a 4-link scenario on stiff viscous ground (c_n 5000 1/s) whose RK4
// ladder from 2 ms diverges on its two coarsest rungs, runs `snakesim
// convergence` on it (--tol 1e-2, 5 rungs), then `snakesim report`, and checks
// the page against the study's convergence.csv: per metric a plot of
// log10 relative difference against log10 dt (x sorted, the values
// recomputed here from the CSV, the failed rungs as gaps, the tolerance
// line) and a plot of the value; a row per rung, failed rungs marked with
// their failure, the cheapest rung of convergence.json marked; no console
// errors, no network requests, a valid saved PNG.

import fs from 'node:fs';
import path from 'node:path';
import {checkSavedPng, finishPage, openReport, readCsv, reportTest, runSnakesim, testArgs} from './harness.mjs';

const TEST_TIMEOUT_S = 300;
/// Plotted values come from the same doubles as the CSV (shortest round-trip text), up to log10's rounding.
const PLOT_ABS_TOL = 1e-12;
const TOL = 1e-2;

const opt = testArgs(process.argv.slice(2), 'convergence');
const safeId = (t) => String(t).replace(/[^A-Za-z0-9_-]/g, '_');
const same = (a, b) => (Number.isFinite(a) && Number.isFinite(b) ? Math.abs(a - b) <= PLOT_ABS_TOL : Number.isNaN(a) && Number.isNaN(b));

const SCENARIO = `name: stiff
robot: {links: 4, link_length: 0.1, link_mass: 0.1}
environment: {ground: {model: viscous, c_t: 1, c_n: 5000}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.2}
integrator: {method: rk4, dt: 2.0e-3}
run: {duration: 0.2}
output: {rate: 100}
`;

async function plotData(page, id) {
  return page.evaluate((pid) => {
    const p = window.snakesimReport.plots.find((q) => q.spec.id === pid);
    if (!p) return null;
    return {series: p.series.map((s) => ({label: s.label, x: Array.from(s.x), y: Array.from(s.y)}))};
  }, id);
}

await reportTest(opt, TEST_TIMEOUT_S, async ({c, out, shots, openBrowser}) => {
  fs.mkdirSync(out, {recursive: true});
  const scenario = path.join(out, 'stiff.yaml');
  fs.writeFileSync(scenario, SCENARIO);
  const study = path.join(out, 'study');
  runSnakesim(opt.snakesim, ['convergence', scenario, '--rungs', '5', '--tol', String(TOL), '--out', study]);
  runSnakesim(opt.snakesim, ['report', study]);
  const summary = JSON.parse(fs.readFileSync(path.join(study, 'convergence.json'), 'utf8'));
  const {header, rows} = readCsv(path.join(study, 'convergence.csv'));
  const col = (n) => header.indexOf(n);
  c.ok(summary.rungs.filter((r) => !r.completed).length === 2, `${opt.name}: the two coarsest rungs diverge (the case this test is about)`,
    JSON.stringify(summary.rungs.map((r) => r.completed)));

  const browser = await openBrowser();
  const {page, requests, errors, loadMs} = await openReport(browser.context, path.join(study, 'report.html'));
  console.log(`  ${opt.name}: convergence page ready after ${loadMs} ms`);
  c.ok(requests.length === 0, `${opt.name}: no network requests`, requests.join(' '));
  c.ok(errors.length === 0, `${opt.name}: no console errors`, errors.join(' | '));
  c.ok(await page.evaluate(() => window.snakesimReport.kind) === 'convergence', `${opt.name}: page kind convergence`);

  // per metric: log10 relative difference against log10 dt, recomputed from convergence.csv
  for (const m of summary.metrics) {
    const mine = rows.filter((r) => r[col('metric')] === m).sort((a, b) => Number(a[col('dt')]) - Number(b[col('dt')]));
    const x = mine.map((r) => Math.log10(Number(r[col('dt')])));
    const y = mine.map((r) => {
      const v = Number(r[col('relative_difference')]);  // 'nan' -> NaN
      return Number.isFinite(v) && v !== 0 ? Math.log10(v) : NaN;
    });
    const d = await plotData(page, safeId(`conv-diff-${m}`));
    c.ok(d && d.series.length === 2 && d.series[0].x.every((v, i) => same(v, x[i])) && d.series[0].y.every((v, i) => same(v, y[i])),
      `${opt.name}: ${m}: log10 relative difference per rung as convergence.csv has it`, d ? JSON.stringify(d.series[0]) : 'no plot');
    c.ok(d && d.series.length === 2 && d.series[1].y.every((v) => same(v, Math.log10(TOL))), `${opt.name}: ${m}: the tolerance line at log10 ${TOL}`);
    const v = await plotData(page, safeId(`conv-value-${m}`));
    const values = mine.map((r) => Number(r[col('value')]));
    c.ok(v && v.series.length === 1 && v.series[0].y.every((q, i) => same(q, values[i])), `${opt.name}: ${m}: value per rung`,
      v ? JSON.stringify(v.series[0].y) : 'no plot');
  }
  const total = await page.$$eval('.plot-card', (e) => e.length);
  c.ok(total === 2 * summary.metrics.length, `${opt.name}: two plots per metric, no others`, `${total}`);

  // the rungs: one row each, failed ones with their failure, the cheapest marked
  const tableRows = await page.$$eval('#rungs-table tbody tr', (r) => r.map((x) => ({k: Number(x.dataset.rung), cls: x.className, text: x.textContent})));
  c.ok(tableRows.length === summary.rungs.length, `${opt.name}: a row per rung`, `${tableRows.length}`);
  const failedOk = summary.rungs.every((r, k) => !tableRows[k] || (r.completed ? !tableRows[k].cls.includes('failed')
    : tableRows[k].cls.includes('failed') && tableRows[k].text.includes(r.failure)));
  c.ok(failedOk, `${opt.name}: failed rungs marked with their failure`, JSON.stringify(tableRows));
  const best = tableRows.filter((r) => r.cls.includes('best')).map((r) => r.k);
  c.ok(summary.cheapest !== null && best.length === 1 && best[0] === summary.cheapest.rung,
    `${opt.name}: the cheapest rung ${summary.cheapest && summary.cheapest.rung} marked`, JSON.stringify(best));
  await checkSavedPng(page, `#${safeId(`conv-diff-${summary.metrics[0]}`)} .btn-png`, shots, opt.name, c);
  await finishPage(page, errors, shots, opt.name, c);
});
