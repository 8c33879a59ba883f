// Browser test of the report of a real sweep of the snakesim binary.
//
//   node sweep_report_test.mjs --snakesim BIN --work DIR --shots DIR --name NAME -- SWEEP_ARGS...
//
// Runs `snakesim SWEEP_ARGS --out WORK/NAME`, then `snakesim report WORK/NAME`,
// and checks the page against results.csv and sweep.json: one plot per metric
// and swept parameter with a line per value of the next parameter, heat maps
// for two-parameter grids, the best case (largest forward velocity, computed
// here from results.csv) marked, working links to kept cases' reports, a
// valid PNG, no console errors and no network requests.

import fs from 'node:fs';
import path from 'node:path';
import {checkSavedPng, finishPage, openReport, readCsv, reportTest, runSnakesim, testArgs} from './harness.mjs';

const TEST_TIMEOUT_S = 540;
const BEST_METRIC = 'forward_velocity_m_per_s';

function plotId(prefix, ...parts) {
  return `${prefix}-${parts.join('-')}`.replace(/[^A-Za-z0-9_-]/g, '_');
}

const opt = testArgs(process.argv.slice(2), 'sweep');
await reportTest(opt, TEST_TIMEOUT_S, async ({c, out, shots, openBrowser}) => {
  runSnakesim(opt.snakesim, [...opt.args, '--out', out]);
  runSnakesim(opt.snakesim, ['report', out]);

  // What the page must show, from the sweep's own files.
  const sweep = JSON.parse(fs.readFileSync(path.join(out, 'sweep.json'), 'utf8'));
  const {header, rows} = readCsv(path.join(out, 'results.csv'));
  const params = sweep.grid.map((g) => g.key);
  const col = (n) => header.indexOf(n);
  // Metrics with a finite value in some case are plotted (the others are named in a note).
  const metrics = sweep.metrics.filter((m) => header.includes(m) && rows.some((r) => Number.isFinite(Number(r[col(m)]))));
  const unplotted = sweep.metrics.filter((m) => header.includes(m) && !metrics.includes(m));
  const distinct = (p) => new Set(rows.map((r) => r[col(p)])).size;
  const completed = (r) => ['1', 'true', 'True'].includes(r[col('completed')]);
  let best = null;
  for (const r of rows) {
    const v = Number(r[col(BEST_METRIC)]);
    if (completed(r) && Number.isFinite(v) && (best === null || v > best.v)) best = {v, k: Number(r[col('case')]), row: r};
  }

  const browser = await openBrowser();
  const {page, requests, errors, loadMs} = await openReport(browser.context, path.join(out, 'report.html'));
  console.log(`  ${opt.name}: ${rows.length} cases, ${params.length} parameters, ${metrics.length} metrics; page ready after ${loadMs} ms`);
  c.ok(requests.length === 0, `${opt.name}: no network requests`, requests.join(' '));
  c.ok(errors.length === 0, `${opt.name}: no console errors`, errors.join(' | '));

  // Every metric against every parameter, a line per value of the next parameter.
  const bad = [];
  params.forEach((p, a) => {
    const lines = params.length > 1 ? distinct(params[(a + 1) % params.length]) : 1;
    for (const m of metrics) bad.push({id: plotId('plot', p, m), n: lines});
  });
  if (params.length === 2) for (const m of metrics) bad.push({id: plotId('heat', m), n: 0, heat: true});
  const found = await page.evaluate((list) => list.map(({id, heat}) => {
    const el = document.getElementById(id);
    if (!el) return null;
    return {count: Number(el.dataset.seriesCount), legend: el.querySelectorAll('.legend-item').length, kind: el.dataset.kind, heat};
  }), bad);
  const wrong = bad.filter((b, i) => {
    const f = found[i];
    if (!f) return true;
    return b.heat ? f.kind !== 'heatmap' : f.count !== b.n || f.legend !== b.n;
  }).map((b) => b.id);
  c.ok(wrong.length === 0, `${opt.name}: ${params.length * metrics.length} metric plots with the right line count${params.length === 2 ? ` and ${metrics.length} heat maps` : ''}`, wrong.join(', '));
  const total = await page.$$eval('.plot-card', (e) => e.length);
  c.ok(total === bad.length, `${opt.name}: no other plots`, `${total} vs ${bad.length}`);

  // The best case, marked in the table and named above the plots.
  if (best) {
    const marked = await page.$$eval('#cases-table tr.best', (r) => r.map((x) => Number(x.dataset.case)));
    c.ok(marked.length === 1 && marked[0] === best.k, `${opt.name}: best case (largest forward velocity, case ${best.k}) marked in the table`, JSON.stringify(marked));
    const text = await page.textContent('#best-case');
    c.ok(text.includes(`case ${best.k} `), `${opt.name}: best case named`, text);
    const stars = await page.evaluate(() => window.snakesimReport.plots.filter((p) => (p.spec.markers || []).some((m) => m.symbol === 'star')).length);
    const starrable = metrics.filter((m) => Number.isFinite(Number(best.row[col(m)]))).length;
    c.ok(stars === params.length * starrable, `${opt.name}: best case starred in every metric plot where it has a value`, `${stars} vs ${params.length * starrable}`);
  }
  if (unplotted.length) {
    const notes = await page.textContent('#notes');
    c.ok(/no finite value/.test(notes), `${opt.name}: metrics without values are named in a note`, notes);
  }
  const tableRows = await page.$$eval('#cases-table tbody tr', (r) => r.length);
  c.ok(tableRows === rows.length, `${opt.name}: table lists every case`, `${tableRows}`);

  // Kept cases: each row links to its report, which opens cleanly.
  if (sweep.kept_cases) {
    const links = await page.$$eval('#cases-table a.case-link', (a) => a.map((x) => x.getAttribute('href')));
    const okLinks = links.filter((h) => fs.existsSync(path.join(out, h)));
    c.ok(links.length === rows.length && okLinks.length === links.length, `${opt.name}: every kept case links to its report`, `${okLinks.length}/${links.length}/${rows.length}`);
    if (links.length) {
      const sub = await openReport(browser.context, path.join(out, links[0]));
      c.ok(sub.errors.length === 0 && sub.requests.length === 0, `${opt.name}: a case report opens cleanly`, sub.errors.join(' | '));
      const back = await sub.page.$('a.back');
      c.ok(back !== null && fs.existsSync(path.resolve(path.join(out, links[0]), '..', await back.getAttribute('href'))), `${opt.name}: a case report links back to the sweep`);
      await sub.page.close();
    }
  }

  // A saved PNG (of a heat map when there is one) is a valid image.
  const target = params.length === 2 ? `#${plotId('heat', metrics[0])} .btn-png` : `#${plotId('plot', params[0], metrics[0])} .btn-png`;
  await checkSavedPng(page, target, shots, opt.name, c);
  await finishPage(page, errors, shots, opt.name, c);
});
