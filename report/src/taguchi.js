// The report of a Taguchi study (snakesim taguchi): main-effect plots (mean
// S/N per level, one panel per factor, and the same for the raw response),
// the ANOVA tables of the S/N and of the response with the error named (F
// and p "not available" when the error has no DF, "pooled" for a pooled
// factor), the optimum (predicted by the additive model against the
// confirmation run, and run 1 as the baseline) and the table of runs.

import {Plot} from './plot.js';
import {axisLabel, el, fmt, splitUnit} from './util.js';
import {notesBox} from './common.js';

/// Significant digits of the numbers in the tables.
const TABLE_DIGITS = 6;
const BEST_COLOR = '#ffd92f';

/// Rows of a {columns, rows} table as objects keyed by column name.
function records(table) {
  if (!table || !Array.isArray(table.columns) || !Array.isArray(table.rows)) return [];
  return table.rows.map((r) => Object.fromEntries(table.columns.map((c, i) => [c, r[i]])));
}

function safeId(text) {
  return String(text).replace(/[^A-Za-z0-9_-]/g, '_');
}

function valueText(v) {
  return typeof v === 'number' ? fmt(v, TABLE_DIGITS) : v === null || v === undefined ? '—' : String(v);
}

/// A number cell; "inf" (an F with no error variance) as ∞, missing as —.
function numCell(v, digits = TABLE_DIGITS) {
  const ok = typeof v === 'number' && Number.isFinite(v);
  if (v === 'inf' || v === '-inf') return el('td', {class: 'num', 'data-value': v}, v === 'inf' ? '∞' : '−∞');
  return el('td', {class: 'num', 'data-value': ok ? String(v) : null}, ok ? fmt(v, digits) : '—');
}

/// The factors in column order: from the study's identity, else from main_effects.csv.
function factorList(data, effects) {
  const params = (data.study && data.study.identity && data.study.identity.parameters) || {};
  if (Array.isArray(params.factors) && params.factors.length) return params.factors.map((f) => f.key);
  const seen = [];
  for (const e of effects) if (!seen.includes(e.factor)) seen.push(e.factor);
  return seen;
}

export function buildTaguchiPage(root, data, api) {
  const optimum = data.optimum || null;
  const effects = records(data.main_effects);
  const anova = records(data.anova);
  const runs = records(data.runs);
  const design = records(data.design);
  const study = data.study || {};
  const identity = study.identity || {};
  const params = identity.parameters || {};
  const factors = factorList(data, effects);
  const response = optimum ? optimum.response : null;
  const goal = optimum ? optimum.goal : null;
  const failed = runs.filter((r) => !(r.completed === 1 || r.completed === true)).length;
  const analysed = Boolean(optimum && effects.length && anova.length);

  // Heading and notices.
  const arrayName = (optimum && optimum.array) || params.array || '';
  const sub = [`${arrayName}`, `${runs.length} runs`, `${factors.length} factors`];
  if (response) sub.push(`response ${axisLabel(response)}, ${goal}-the-${goal === 'nominal' ? 'best' : 'better'}`);
  root.append(el('header', {class: 'page-head'},
    el('h1', null, `Taguchi study: ${identity.scenario_file || ''}`),
    el('div', {class: 'page-sub'}, sub.join(' · ')),
    el('span', {class: `status ${failed || !analysed ? 'bad' : 'ok'}`, id: 'run-status'},
      failed ? `${failed} runs failed` : analysed ? 'analysed' : 'not analysed')));
  if (!analysed) {
    root.append(el('div', {class: 'notice-incomplete', id: 'notice-incomplete', role: 'alert'},
      el('strong', null, 'No analysis.'), ` ${failed ? `${failed} of ${runs.length} runs did not complete; ` : ''}`,
      'the main effects, the ANOVA and the optimum need every run (the runs are listed below).'));
  }
  notesBox(root, data.notes || []);

  const plots = [];
  if (analysed) {
    root.append(optimumPanel(optimum, factors, response));
    buildMainEffects(root, plots, factors, effects, optimum, response);
    for (const [analysis, title] of [['sn', 'ANOVA of the S/N ratio (dB)'], ['response', `ANOVA of the response: ${response ? axisLabel(response) : ''}`]]) {
      root.append(anovaPanel(analysis, title, anova.filter((r) => r.analysis === analysis),
        optimum.anova_error ? optimum.anova_error[analysis] : null));
    }
  }
  root.append(runsPanel(factors, runs, design, response));

  api.plots = plots;
  api.factors = factors;
  requestAnimationFrame(() => plots.forEach((p) => p.redraw()));
  window.addEventListener('resize', () => plots.forEach((p) => p.redraw()));
  api.ready = true;
  api.firstFrameMs = performance.now();
}

function optimumPanel(optimum, factors, response) {
  const levels = optimum.optimum || {};
  const unit = response ? splitUnit(response).unit : '';
  const body = el('tbody', null, factors.map((f) => {
    const o = levels[f] || {};
    return el('tr', {'data-factor': f}, el('th', null, f), el('td', {class: 'num'}, o.level === undefined ? '—' : String(o.level)),
      el('td', {class: 'num'}, valueText(o.value)));
  }));
  const pred = optimum.predicted || {};
  const conf = optimum.confirmed || {};
  const base = optimum.baseline_run_1 || {};
  const imp = optimum.improvement || null;
  const row = (id, label, resp, sn, extra) => el('tr', {id}, el('th', null, label), numCell(resp), el('td', {class: 'unit'}, unit),
    numCell(sn), el('td', {class: 'unit'}, 'dB'), el('td', null, extra || ''));
  const results = el('tbody', null,
    row('optimum-predicted', 'predicted (additive model on the S/N)', pred.response_from_sn, pred.sn_dB,
      Number.isFinite(pred.response_additive) ? `additive model on the response: ${fmt(pred.response_additive, TABLE_DIGITS)} ${unit}` : ''),
    row('optimum-confirmed', 'confirmation run at the optimum', conf.response, conf.sn_dB,
      conf.completed === false ? `did not complete: ${conf.failure || ''}` : ''),
    row('optimum-baseline', 'run 1 (baseline)', base.response, base.sn_dB, ''),
    imp ? el('tr', {id: 'optimum-improvement'}, el('th', null, 'change of the confirmation run on run 1'),
      numCell(imp.response_percent, 4), el('td', {class: 'unit'}, '%'), numCell(imp.sn_dB, 4), el('td', {class: 'unit'}, 'dB'),
      el('td', null, '')) : null);
  return el('div', {class: 'panel', id: 'optimum'},
    el('h2', null, 'Optimum: the level of each factor with the highest mean S/N'),
    el('div', {class: 'metrics'},
      el('table', {class: 'kv', id: 'optimum-levels'}, el('caption', null, 'Levels'),
        el('thead', null, el('tr', null, el('th', null, 'factor'), el('th', null, 'level'), el('th', null, 'value'))), body),
      el('table', {class: 'kv', id: 'optimum-results'}, el('caption', null, `Predicted and confirmed${response ? `: ${splitUnit(response).label}` : ''}`),
        el('thead', null, el('tr', null, el('th', null, ''), el('th', null, 'response'), el('th', null, ''), el('th', null, 'S/N'),
          el('th', null, ''), el('th', null, ''))), results)));
}

/// Positions of a factor's level values on the x axis: the values when all
/// are numbers, else 1, 2, ... with the values as tick labels.
function levelAxis(values) {
  if (values.every((v) => typeof v === 'number' && Number.isFinite(v))) return {x: values, ticks: values.map((v) => ({v, label: fmt(v, TABLE_DIGITS)}))};
  return {x: values.map((_, i) => i + 1), ticks: values.map((v, i) => ({v: i + 1, label: String(v)}))};
}

function buildMainEffects(root, plots, factors, effects, optimum, response) {
  const levels = optimum.optimum || {};
  const sections = [
    {what: 'sn', title: 'Main effects: mean S/N ratio per level', col: 'mean_sn_dB', yLabel: 'mean S/N (dB)'},
    {what: 'response', title: `Main effects: mean response per level (${response ? splitUnit(response).label : ''})`, col: 'mean_response',
      yLabel: response ? `mean ${axisLabel(response)}` : 'mean response'},
  ];
  for (const s of sections) {
    const grid = el('div', {class: 'plot-grid small', id: `main-effects-${s.what}`});
    root.append(el('h2', null, s.title), grid);
    for (const f of factors) {
      const rows = effects.filter((e) => e.factor === f).sort((a, b) => a.level - b.level);
      const ax = levelAxis(rows.map((r) => r.value));
      const y = Float64Array.from(rows.map((r) => (typeof r[s.col] === 'number' ? r[s.col] : NaN)));
      const best = levels[f] ? rows.findIndex((r) => r.level === levels[f].level) : -1;
      const delta = rows.length ? rows[0].delta_sn_dB : NaN;
      const rank = rows.length ? rows[0].rank : null;
      plots.push(new Plot(grid, {
        id: safeId(`me-${s.what}-${f}`), title: f,
        subtitle: `S/N delta ${fmt(delta, 4)} dB, rank ${rank}${best >= 0 ? ` · ★ optimum level ${levels[f].level}` : ''}`,
        kind: 'line', xLabel: f, yLabel: s.yLabel, xTicks: ax.ticks, xMargin: true, height: 230, filePrefix: 'taguchi',
        series: [{label: s.what === 'sn' ? 'mean S/N' : 'mean response', x: Float64Array.from(ax.x), y, color: '#1f77b4', width: 1.8, points: true}],
        markers: best >= 0 && Number.isFinite(y[best]) ? [{x: ax.x[best], y: y[best], symbol: 'star', color: BEST_COLOR, size: 7, label: 'optimum level'}] : [],
      }));
    }
  }
}

function anovaPanel(analysis, title, rows, errorNote) {
  const head = el('tr', null, ['source', 'DF', 'SS', 'MS', 'F', 'p', 'contribution (%)'].map((h) => el('th', null, h)));
  // F and p of a factor: "pooled" when pooled into the error, "not available" when the error has no DF
  const fp = (r, v, digits) => {
    const sum = r.source === 'error' || r.source === 'total';
    if (sum || (typeof v === 'number' && Number.isFinite(v)) || v === 'inf') return numCell(v, digits);
    return el('td', {class: 'num na'}, r.pooled === 1 ? 'pooled' : 'not available');
  };
  const body = el('tbody', null, rows.map((r) => el('tr', {'data-source': String(r.source), class: r.source === 'error' || r.source === 'total' ? 'anova-sum' : null},
    el('th', null, r.pooled === 1 ? `${r.source} (pooled)` : String(r.source)), numCell(r.df), numCell(r.ss), numCell(r.ms), fp(r, r.f),
    fp(r, r.p, 4), numCell(r.contribution_percent, 4))));
  return el('div', {class: 'panel anova', id: `anova-${analysis}`},
    el('h2', null, title),
    el('div', {class: 'table-scroll'}, el('table', {class: 'cases anova-table', id: `anova-${analysis}-table`}, el('thead', null, head), body)),
    el('p', {class: 'anova-error', id: `anova-${analysis}-error`}, `Error: ${errorNote || '(not stated)'}`));
}

function runsPanel(factors, runs, design, response) {
  const byRun = new Map(design.map((d) => [d.run, d]));
  const head = el('tr', null, el('th', null, 'run'), factors.map((f) => el('th', null, f)), el('th', null, 'completed'),
    response ? el('th', null, axisLabel(response)) : null, el('th', null, 'S/N (dB)'));
  const body = el('tbody', null, runs.map((r) => {
    const d = byRun.get(r.run) || {};
    const done = r.completed === 1 || r.completed === true;
    return el('tr', {'data-run': String(r.run), class: done ? null : 'failed'}, el('td', {class: 'num'}, String(r.run)),
      factors.map((f) => el('td', {class: 'num', title: d[`${f}_level`] !== undefined ? `level ${d[`${f}_level`]}` : null}, valueText(r[f]))),
      el('td', null, done ? 'yes' : `no: ${r.failure || ''}`), response ? numCell(r[response]) : null, numCell(d.sn_dB));
  }));
  return el('div', {class: 'panel', id: 'runs'}, el('h2', null, 'Runs'),
    el('div', {class: 'table-scroll'}, el('table', {class: 'cases', id: 'runs-table'}, el('thead', null, head), body)));
}
