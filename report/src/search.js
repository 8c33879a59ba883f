// The report of a search (snakesim search: golden-section) or an
// optimisation (snakesim optimise: NLopt): the objective against the
// evaluation with the best so far, the objective against each key, the best
// point (and best.yaml) and the table of evaluations.

import {Plot} from './plot.js';
import {axisLabel, el, fmt} from './util.js';
import {notesBox} from './common.js';

const TABLE_DIGITS = 6;
const BEST_COLOR = '#ffd92f';

function safeId(text) {
  return String(text).replace(/[^A-Za-z0-9_-]/g, '_');
}

function truthy(v) {
  return v === true || v === 1 || v === '1' || v === 'true';
}

export function buildSearchPage(root, data, api) {
  const cols = (data.runs && data.runs.columns) || [];
  const rows = (data.runs && data.runs.rows) || [];
  const idx = (n) => cols.indexOf(n);
  const study = data.study || {};
  const identity = study.identity || {};
  const params = identity.parameters || {};
  const summary = data.summary || {};
  const kind = identity.kind || 'search';
  const metric = params.metric || summary.maximise || summary.minimise;
  const maximise = params.maximise !== undefined ? Boolean(params.maximise) : summary.maximise !== undefined;
  // the keys: the columns between "evaluation" and "completed"
  const cCompleted = idx('completed');
  const keys = cCompleted > 1 ? cols.slice(1, cCompleted) : [];
  const constraints = Array.isArray(params.constraints) ? params.constraints : [];
  const shown = [metric, ...constraints.map((c) => c.metric)].filter((m, i, a) => m && idx(m) >= 0 && a.indexOf(m) === i);

  const evals = rows.map((r) => ({
    n: r[0],
    k: Object.fromEntries(keys.map((k) => [k, r[idx(k)]])),
    completed: truthy(r[cCompleted]),
    v: Object.fromEntries(shown.map((m) => [m, typeof r[idx(m)] === 'number' ? r[idx(m)] : NaN])),
    failure: idx('failure') >= 0 ? r[idx('failure')] : '',
  }));
  // feasible: every --constraint holds (the best is the best feasible completed evaluation)
  const feasible = (e) => e.completed && constraints.every((c) => {
    const v = e.v[c.metric];
    return Number.isFinite(v) && (c.op === '<=' ? v <= c.value : v >= c.value);
  });
  const bestNo = summary.best && summary.best.evaluation !== undefined ? summary.best.evaluation : null;
  const best = evals.find((e) => e.n === bestNo) || null;
  const failed = evals.filter((e) => !e.completed).length;

  const method = summary.method || params.method || kind;
  const title = kind === 'optimise' ? `Optimisation (${method})` : 'Golden-section search';
  const sub = [`${evals.length} evaluations`, `${maximise ? 'maximise' : 'minimise'} ${metric ? axisLabel(metric) : ''}`,
    `over ${keys.join(', ')}`];
  if (constraints.length) sub.push(`subject to ${constraints.map((c) => `${c.metric} ${c.op} ${fmt(c.value, 6)}`).join(', ')}`);
  if (summary.stop_reason) sub.push(summary.stop_reason);
  const notBracketed = kind === 'search' && summary.bracketed === false;
  root.append(el('header', {class: 'page-head'},
    el('h1', null, `${title}: ${identity.scenario_file || ''}`),
    el('div', {class: 'page-sub'}, sub.join(' · ')),
    el('span', {class: `status ${failed || notBracketed || !best ? 'bad' : 'ok'}`, id: 'run-status'},
      notBracketed ? 'not bracketed' : failed ? `${failed} failed` : best ? 'finished' : 'no best')));
  if (notBracketed) {
    root.append(el('div', {class: 'notice-incomplete', id: 'notice-incomplete', role: 'alert'},
      el('strong', null, 'The bracket does not bracket an interior optimum: '),
      'neither interior golden point beats both ends; the best evaluation is an end of the bracket.'));
  }
  notesBox(root, data.notes || []);

  const bestText = best
    ? el('span', null, `evaluation ${best.n}: ${keys.map((k) => `${k} = ${fmt(best.k[k], 8)}`).join(', ')} gives `,
      el('strong', null, `${metric} = ${fmt(best.v[metric], 8)}`),
      data.best_yaml ? el('a', {href: data.best_yaml, class: 'case-link'}, ' best.yaml (runnable) →') : null)
    : el('span', null, 'no evaluation completed' + (constraints.length ? ' within the constraints' : ''));
  root.append(el('div', {class: 'panel best-panel'}, el('div', {class: 'best-text', id: 'best-case'}, bestText)));

  // Objective against the evaluation, with the best so far; then against each key.
  const plots = [];
  const grid = el('div', {class: 'plot-grid small', id: 'search-plots'});
  root.append(el('h2', null, 'Objective'), grid);
  if (metric) {
    const ok = evals.filter((e) => e.completed && Number.isFinite(e.v[metric]));
    const x = Float64Array.from(evals.map((e) => e.n));
    const y = Float64Array.from(evals.map((e) => (e.completed ? e.v[metric] : NaN)));
    let run = NaN;
    const bestSoFar = Float64Array.from(evals.map((e) => {
      const v = feasible(e) ? e.v[metric] : NaN;
      if (Number.isFinite(v) && (!Number.isFinite(run) || (maximise ? v > run : v < run))) run = v;
      return run;
    }));
    const markers = best ? [{x: best.n, y: best.v[metric], symbol: 'star', color: BEST_COLOR, size: 7, label: `best (evaluation ${best.n})`}] : [];
    plots.push(new Plot(grid, {id: 'search-progress', title: `${metric} against the evaluation`, kind: 'line',
      subtitle: `${ok.length} completed`, xLabel: 'evaluation', yLabel: axisLabel(metric), xMargin: true, height: 260, filePrefix: 'search',
      series: [{label: metric, x, y, color: '#1f77b4', width: 1, points: true, line: false},
        {label: `best so far (${maximise ? 'largest' : 'smallest'}${constraints.length ? ', feasible' : ''})`, x, y: bestSoFar, color: '#d62728', width: 1.6, dash: [5, 3]}],
      markers}));
    for (const k of keys) {
      const pts = ok.slice().sort((a, b) => a.k[k] - b.k[k]);
      plots.push(new Plot(grid, {id: safeId(`search-key-${k}`), title: `${metric} against ${k}`, kind: 'line',
        subtitle: keys.length > 1 ? 'the other keys vary too' : 'evaluations sorted by the key', xLabel: k, yLabel: axisLabel(metric),
        xMargin: true, height: 260, filePrefix: 'search',
        series: [{label: metric, x: Float64Array.from(pts.map((e) => e.k[k])), y: Float64Array.from(pts.map((e) => e.v[metric])),
          color: '#1f77b4', width: 1, points: true, line: keys.length === 1}],
        markers: best ? [{x: best.k[k], y: best.v[metric], symbol: 'star', color: BEST_COLOR, size: 7, label: 'best'}] : []}));
    }
  }

  // The evaluations.
  const head = el('tr', null, el('th', null, 'evaluation'), keys.map((k) => el('th', null, k)), el('th', null, 'completed'),
    shown.map((m) => el('th', null, axisLabel(m))), constraints.length ? el('th', null, 'feasible') : null);
  const body = el('tbody', null, evals.map((e) => el('tr', {'data-evaluation': String(e.n),
    class: [e === best ? 'best' : '', e.completed ? '' : 'failed'].join(' ').trim() || null},
  el('td', {class: 'num'}, String(e.n)), keys.map((k) => el('td', {class: 'num'}, fmt(e.k[k], TABLE_DIGITS + 2))),
  el('td', null, e.completed ? 'yes' : `no: ${e.failure || ''}`),
  shown.map((m) => el('td', {class: 'num'}, fmt(e.v[m], TABLE_DIGITS))),
  constraints.length ? el('td', null, feasible(e) ? 'yes' : 'no') : null)));
  root.append(el('div', {class: 'panel', id: 'evaluations'}, el('h2', null, 'Evaluations'),
    el('div', {class: 'table-scroll'}, el('table', {class: 'cases', id: 'evaluations-table'}, el('thead', null, head), body))));

  api.plots = plots;
  api.best = best ? best.n : null;
  requestAnimationFrame(() => plots.forEach((p) => p.redraw()));
  window.addEventListener('resize', () => plots.forEach((p) => p.redraw()));
  api.ready = true;
  api.firstFrameMs = performance.now();
}
