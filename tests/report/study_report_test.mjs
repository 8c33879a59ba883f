// Browser test of the report of a real Taguchi, search or optimise study of
// the snakesim binary.
//
//   node study_report_test.mjs --snakesim BIN --work DIR --shots DIR --name NAME -- STUDY_ARGS...
//
// Runs `snakesim STUDY_ARGS --out WORK/NAME`, then `snakesim report WORK/NAME`,
// and checks the page against the study's own files.
//  - taguchi (optimum.json there): one main-effect panel per factor for the
//    mean S/N and one for the mean response, each plotting the values of
//    main_effects.csv in level order (and those agree with the means of
//    design.csv's S/N and response per level, recomputed here), the optimum
//    level starred; both ANOVA tables row by row against anova.csv (DF, SS,
//    MS, F, p, contribution as shown, to the digits shown); the pooled error
//    as optimum.json states it; the optimum's levels, predicted and confirmed
//    response; a row per run.
//  - search / optimise (search.json or optimise.json there): the objective
//    per evaluation as runs.csv has it, the best so far ending at the best of
//    the summary, a panel per key, the best evaluation marked in the table,
//    the best.yaml link.
// Both: no console errors, no network requests, a valid saved PNG.

import fs from 'node:fs';
import path from 'node:path';
import {checkSavedPng, finishPage, openReport, readCsv, reportTest, runSnakesim, testArgs} from './harness.mjs';

const TEST_TIMEOUT_S = 540;
/// Plotted values come from the same doubles as the files (JSON round trip).
const PLOT_REL_TOL = 1e-12;
/// Means recomputed here from design.csv against main_effects.csv.
const MEAN_REL_TOL = 1e-9;
/// Table cells shown with 6 significant digits (DF, SS, MS, F) and 4 (p, %).
const CELL6_REL_TOL = 1e-5;
const CELL4_REL_TOL = 1e-3;

const opt = testArgs(process.argv.slice(2), 'study');

const safeId = (t) => String(t).replace(/[^A-Za-z0-9_-]/g, '_');
const close = (a, b, rel) => (Number.isFinite(a) && Number.isFinite(b) ? Math.abs(a - b) <= rel * Math.abs(b) + 1e-300 : Object.is(a, b));
/// A number as the page shows it ('—' for none; − as minus).
const shown = (text) => {
  const t = String(text).trim().replace('\u2212', '-');
  if (t === '∞' || t === '-∞') return t === '∞' ? Infinity : -Infinity;
  return t === '—' || t === '' || t === 'not available' || t === 'pooled' ? NaN : Number(t);
};
const num = (s) => (s === '' || s === undefined ? NaN : s === 'inf' ? Infinity : s === '-inf' ? -Infinity : Number(s));
const records = ({header, rows}) => rows.map((r) => Object.fromEntries(header.map((h, i) => [h, r[i]])));

/// The plotted series of a plot card by id: [{label, x: [...], y: [...]}], its markers.
async function plotData(page, id) {
  return page.evaluate((pid) => {
    const p = window.snakesimReport.plots.find((q) => q.spec.id === pid);
    if (!p) return null;
    return {series: p.series.map((s) => ({label: s.label, x: Array.from(s.x), y: Array.from(s.y)})), markers: p.spec.markers || []};
  }, id);
}

async function checkTaguchi(page, out, c) {
  const effects = records(readCsv(path.join(out, 'main_effects.csv')));
  const anova = records(readCsv(path.join(out, 'anova.csv')));
  const design = records(readCsv(path.join(out, 'design.csv')));
  const runs = readCsv(path.join(out, 'runs.csv')).rows;
  const optimum = JSON.parse(fs.readFileSync(path.join(out, 'optimum.json'), 'utf8'));
  const study = JSON.parse(fs.readFileSync(path.join(out, 'study.json'), 'utf8'));
  const factors = study.identity.parameters.factors.map((f) => f.key);
  const response = optimum.response;

  // Main effects: one panel per factor and analysis, values of main_effects.csv in level order.
  const wrong = [];
  for (const [what, col, designCol] of [['sn', 'mean_sn_dB', 'sn_dB'], ['response', 'mean_response', response]]) {
    for (const f of factors) {
      const rows = effects.filter((e) => e.factor === f).sort((a, b) => num(a.level) - num(b.level));
      const id = safeId(`me-${what}-${f}`);
      const d = await plotData(page, id);
      if (!d || d.series.length !== 1) {
        wrong.push(`${id}: ${d ? `${d.series.length} series` : 'missing'}`);
        continue;
      }
      const y = d.series[0].y;
      const want = rows.map((r) => num(r[col]));
      if (y.length !== want.length || y.some((v, i) => !close(v, want[i], PLOT_REL_TOL))) wrong.push(`${id}: y ${y} vs ${want}`);
      const xs = rows.map((r) => num(r.value));
      if (xs.every(Number.isFinite) && d.series[0].x.some((v, i) => !close(v, xs[i], PLOT_REL_TOL))) wrong.push(`${id}: x ${d.series[0].x} vs ${xs}`);
      // the same means from design.csv (run levels and the per-run S/N / response), each distinct case
      // once (a run whose case_run is another run reuses that run's case)
      const cases = design.filter((dr) => dr.case_run === dr.run);
      const again = rows.map((r) => {
        const sel = cases.filter((dr) => dr[`${f}_level`] === r.level).map((dr) => num(dr[designCol]));
        return sel.reduce((a, b) => a + b, 0) / sel.length;
      });
      if (again.some((v, i) => !close(y[i], v, MEAN_REL_TOL))) wrong.push(`${id}: y ${y} vs design.csv means ${again}`);
      const lvl = optimum.optimum[f].level;
      const star = d.markers.find((m) => m.symbol === 'star');
      const bi = rows.findIndex((r) => num(r.level) === lvl);
      if (!star || !close(star.y, want[bi], PLOT_REL_TOL)) wrong.push(`${id}: optimum level ${lvl} not starred`);
    }
  }
  c.ok(wrong.length === 0, `${opt.name}: ${2 * factors.length} main-effect panels (mean S/N and mean response per level, one per factor) plot main_effects.csv, agree with design.csv, star the optimum`, wrong.join('; '));
  const total = await page.$$eval('.plot-card', (e) => e.length);
  c.ok(total === 2 * factors.length, `${opt.name}: no other plots`, `${total} vs ${2 * factors.length}`);

  // ANOVA tables: every row of anova.csv, as shown.
  for (const analysis of ['sn', 'response']) {
    const want = anova.filter((r) => r.analysis === analysis);
    const got = await page.$$eval(`#anova-${analysis}-table tbody tr`, (trs) => trs.map((tr) => ({
      source: tr.dataset.source, cells: Array.from(tr.querySelectorAll('td')).map((td) => td.textContent)})));
    const bad = [];
    if (got.map((g) => g.source).join('|') !== want.map((w) => w.source).join('|'))
      bad.push(`sources ${got.map((g) => g.source)} vs ${want.map((w) => w.source)}`);
    want.forEach((w, i) => {
      const g = got[i];
      if (!g) return;
      const cols = [['df', CELL6_REL_TOL], ['ss', CELL6_REL_TOL], ['ms', CELL6_REL_TOL], ['f', CELL6_REL_TOL], ['p', CELL4_REL_TOL],
        ['contribution_percent', CELL4_REL_TOL]];
      cols.forEach(([k, tol], j) => {
        if (!close(shown(g.cells[j]), num(w[k]), tol)) bad.push(`${w.source} ${k}: shown ${g.cells[j]}, anova.csv ${w[k]}`);
      });
      // a factor without F or p says why, not a dash or a number
      const factorRow = w.source !== 'error' && w.source !== 'total';
      const why = w.pooled === '1' ? 'pooled' : 'not available';
      for (const [k, j] of [['f', 3], ['p', 4]])
        if (factorRow && (w[k] === 'nan' || w[k] === '') && g.cells[j].trim() !== why) bad.push(`${w.source} ${k}: shown ${g.cells[j]}, want ${why}`);
    });
    c.ok(bad.length === 0, `${opt.name}: ANOVA of the ${analysis === 'sn' ? 'S/N' : 'response'}: ${want.length} rows of DF, SS, MS, F, p, % as anova.csv`, bad.join('; '));
    const note = await page.textContent(`#anova-${analysis}-error`);
    c.ok(note.includes(optimum.anova_error[analysis]), `${opt.name}: the pooled error of the ${analysis} ANOVA is stated`, note);
  }
  const hasF = anova.some((r) => r.f !== '' && r.f !== 'nan');
  console.log(`  ${opt.name}: F and p ${hasF ? 'present' : 'absent (no error DF)'} in anova.csv`);

  // The optimum: levels, predicted and confirmed.
  const levels = await page.$$eval('#optimum-levels tbody tr', (trs) => trs.map((tr) => [tr.dataset.factor, tr.querySelectorAll('td')[0].textContent]));
  c.ok(levels.length === factors.length && levels.every(([f, l]) => Number(l) === optimum.optimum[f].level),
    `${opt.name}: the optimum's levels as optimum.json`, JSON.stringify(levels));
  const cell = (id) => page.$eval(`#${id} td.num`, (td) => Number(td.dataset.value));
  const pred = await cell('optimum-predicted');
  const conf = await cell('optimum-confirmed');
  c.ok(close(pred, optimum.predicted.response_from_sn, PLOT_REL_TOL) && close(conf, optimum.confirmed.response, PLOT_REL_TOL),
    `${opt.name}: predicted and confirmed response as optimum.json`, `${pred} ${conf}`);
  const tableRows = await page.$$eval('#runs-table tbody tr', (r) => r.length);
  c.ok(tableRows === runs.length, `${opt.name}: the runs table lists every run`, `${tableRows} vs ${runs.length}`);
  return `#${safeId(`me-sn-${factors[0]}`)} .btn-png`;
}

async function checkSearch(page, out, c) {
  const summaryName = fs.existsSync(path.join(out, 'optimise.json')) ? 'optimise.json' : 'search.json';
  const summary = JSON.parse(fs.readFileSync(path.join(out, summaryName), 'utf8'));
  const study = JSON.parse(fs.readFileSync(path.join(out, 'study.json'), 'utf8'));
  const {header, rows} = readCsv(path.join(out, 'runs.csv'));
  const metric = study.identity.parameters.metric;
  const maximise = study.identity.parameters.maximise;
  const keys = header.slice(1, header.indexOf('completed'));
  const ys = rows.map((r) => (r[header.indexOf('completed')] === '1' ? num(r[header.indexOf(metric)]) : NaN));

  const d = await plotData(page, 'search-progress');
  c.ok(d && d.series.length === 2 && d.series[0].y.length === ys.length && d.series[0].y.every((v, i) => close(v, ys[i], PLOT_REL_TOL)),
    `${opt.name}: ${metric} of every evaluation in runs.csv order`, d ? JSON.stringify(d.series[0].y) : 'no plot');
  if (d && d.series.length === 2) {
    const run = d.series[1].y;
    const mono = run.every((v, i) => i === 0 || !Number.isFinite(run[i - 1]) || (maximise ? v >= run[i - 1] : v <= run[i - 1]));
    c.ok(mono && close(run[run.length - 1], summary.best[metric], PLOT_REL_TOL),
      `${opt.name}: the best so far never worsens and ends at the summary's best`, JSON.stringify(run));
  }
  const keyPlots = [];
  for (const k of keys) keyPlots.push(await plotData(page, safeId(`search-key-${k}`)));
  c.ok(keyPlots.every((p) => p && p.series.length === 1 && p.series[0].x.every((v, i, a) => i === 0 || v >= a[i - 1])),
    `${opt.name}: a panel of ${metric} against each key (${keys.join(', ')}), sorted by the key`);
  const total = await page.$$eval('.plot-card', (e) => e.length);
  c.ok(total === 1 + keys.length, `${opt.name}: no other plots`, `${total}`);
  const marked = await page.$$eval('#evaluations-table tr.best', (r) => r.map((x) => Number(x.dataset.evaluation)));
  c.ok(marked.length === 1 && marked[0] === summary.best.evaluation, `${opt.name}: best evaluation ${summary.best.evaluation} marked`, JSON.stringify(marked));
  const tableRows = await page.$$eval('#evaluations-table tbody tr', (r) => r.length);
  c.ok(tableRows === rows.length, `${opt.name}: the table lists every evaluation`, `${tableRows} vs ${rows.length}`);
  const href = await page.$eval('#best-case a', (a) => a.getAttribute('href')).catch(() => null);
  c.ok(href !== null && fs.existsSync(path.join(out, href)), `${opt.name}: links to best.yaml`, String(href));
  return '#search-progress .btn-png';
}

await reportTest(opt, TEST_TIMEOUT_S, async ({c, out, shots, openBrowser}) => {
  runSnakesim(opt.snakesim, [...opt.args, '--out', out]);
  runSnakesim(opt.snakesim, ['report', out]);
  const taguchi = fs.existsSync(path.join(out, 'optimum.json'));

  const browser = await openBrowser();
  const {page, requests, errors, loadMs} = await openReport(browser.context, path.join(out, 'report.html'));
  console.log(`  ${opt.name}: ${taguchi ? 'taguchi' : 'search'} page ready after ${loadMs} ms`);
  c.ok(requests.length === 0, `${opt.name}: no network requests`, requests.join(' '));
  c.ok(errors.length === 0, `${opt.name}: no console errors`, errors.join(' | '));
  const kind = await page.evaluate(() => window.snakesimReport.kind);
  c.ok(kind === (taguchi ? 'taguchi' : 'search'), `${opt.name}: page kind ${kind}`);
  const target = taguchi ? await checkTaguchi(page, out, c) : await checkSearch(page, out, c);
  await checkSavedPng(page, target, shots, opt.name, c);
  await finishPage(page, errors, shots, opt.name, c);
});
