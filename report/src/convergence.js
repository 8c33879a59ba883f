// The report of a convergence study (snakesim convergence): per metric its
// relative difference to the reference against the step or tolerance, both as
// log10 (the page's plots have linear axes, so the log is taken here and the
// axes say so), with the tolerance drawn; per metric its value against the
// setting; the table of rungs with their cost and verdict.

import {Plot} from './plot.js';
import {axisLabel, el, fmt} from './util.js';
import {notesBox} from './common.js';

const TABLE_DIGITS = 6;

function safeId(text) {
  return String(text).replace(/[^A-Za-z0-9_-]/g, '_');
}

/// log10 of |v|, NaN where v is not a positive finite number (a zero difference has no log).
function log10Abs(v) {
  return typeof v === 'number' && Number.isFinite(v) && v !== 0 ? Math.log10(Math.abs(v)) : NaN;
}

export function buildConvergencePage(root, data, api) {
  const s = data.summary || {};
  const rungs = Array.isArray(s.rungs) ? s.rungs : [];
  const metrics = Array.isArray(s.metrics) ? s.metrics : [];
  const ladder = s.ladder || 'dt';
  const settingLabel = ladder === 'dt' ? 'log10 dt (s)' : 'log10 rtol';
  const cheapest = s.cheapest ? s.cheapest.rung : null;
  const failed = rungs.filter((r) => !r.completed).length;
  const reference = s.reference || {};

  root.append(el('header', {class: 'page-head'},
    el('h1', null, `Convergence: ${s.scenario_file || ''}`),
    el('div', {class: 'page-sub'}, [`${s.method || ''} on a ${ladder} ladder of ${rungs.length} rungs`,
      `tolerance ${fmt(s.tol, 3)} relative`, `reference: ${reference.source || ''}`].join(' · ')),
    el('span', {class: `status ${cheapest === null ? 'bad' : 'ok'}`, id: 'run-status'},
      cheapest === null ? 'no rung within tol' : `converged from rung ${cheapest}`)));
  notesBox(root, [...(data.notes || []), ...(failed ? [`${failed} rung(s) did not complete (see the table)`] : [])]);
  root.append(el('div', {class: 'panel best-panel'}, el('div', {class: 'best-text', id: 'convergence-note'}, s.note || '')));

  // the rungs in increasing setting, so that x is sorted
  const order = rungs.map((r, i) => i).sort((a, b) => rungs[a].setting - rungs[b].setting);
  const x = Float64Array.from(order.map((i) => Math.log10(rungs[i].setting)));
  const plots = [];
  const diffGrid = el('div', {class: 'plot-grid small', id: 'convergence-differences'});
  root.append(el('h2', null, 'Relative difference to the reference'), diffGrid);
  const tolLine = Float64Array.from(order.map(() => Math.log10(s.tol)));
  for (const m of metrics) {
    const y = Float64Array.from(order.map((i) => log10Abs(rungs[i].metrics[m] && rungs[i].metrics[m].relative_difference)));
    const p = s.observed_order ? s.observed_order[m] : null;
    plots.push(new Plot(diffGrid, {id: safeId(`conv-diff-${m}`), title: `${m}: relative difference`, kind: 'line',
      subtitle: `observed order ${p === null || p === undefined ? 'n/a' : fmt(p, 3)}`, xLabel: settingLabel,
      yLabel: 'log10 |v - v_ref| / |v_ref|', xMargin: true, height: 240, filePrefix: 'convergence',
      series: [{label: 'relative difference', x, y, color: '#1f77b4', width: 1.4, points: true},
        {label: `tolerance ${fmt(s.tol, 3)}`, x, y: tolLine, color: '#d62728', width: 1, dash: [5, 3]}]}));
  }
  const valueGrid = el('div', {class: 'plot-grid small', id: 'convergence-values'});
  root.append(el('h2', null, 'Value on each rung'), valueGrid);
  for (const m of metrics) {
    const y = Float64Array.from(order.map((i) => {
      const v = rungs[i].metrics[m] && rungs[i].metrics[m].value;
      return typeof v === 'number' ? v : NaN;
    }));
    plots.push(new Plot(valueGrid, {id: safeId(`conv-value-${m}`), title: m, kind: 'line',
      subtitle: `reference ${fmt(reference.values ? reference.values[m] : NaN, 8)}`, xLabel: settingLabel,
      yLabel: axisLabel(m), xMargin: true, height: 240, filePrefix: 'convergence',
      series: [{label: m, x, y, color: '#2ca02c', width: 1.4, points: true}]}));
  }

  // the rungs, coarsest first
  const head = el('tr', null, el('th', null, 'rung'), el('th', null, ladder), el('th', null, 'steps'),
    el('th', null, 'CPU s'), el('th', null, 'max rel. difference'), metrics.map((m) => el('th', null, axisLabel(m))),
    el('th', null, 'verdict'));
  const body = el('tbody', null, rungs.map((r, k) => el('tr', {'data-rung': String(k),
    class: [k === cheapest ? 'best' : '', r.completed ? '' : 'failed'].join(' ').trim() || null},
  el('td', {class: 'num'}, String(k)), el('td', {class: 'num'}, fmt(r.setting, TABLE_DIGITS)),
  el('td', {class: 'num'}, r.steps === null ? '—' : String(r.steps)),
  el('td', {class: 'num'}, fmt(r.cpu_time_s, 3)),
  el('td', {class: 'num'}, r.checked ? fmt(r.max_relative_difference, 3) : '—'),
  metrics.map((m) => el('td', {class: 'num'}, fmt(r.metrics[m] ? r.metrics[m].value : NaN, TABLE_DIGITS))),
  el('td', null, !r.completed ? `failed: ${r.failure || ''}` : !r.checked ? 'reference (not checked)'
    : r.passes ? 'within tol' : 'outside tol'))));
  root.append(el('div', {class: 'panel', id: 'rungs'}, el('h2', null, 'Rungs'),
    el('div', {class: 'table-scroll'}, el('table', {class: 'cases', id: 'rungs-table'}, el('thead', null, head), body))));

  api.plots = plots;
  api.cheapest = cheapest;
  requestAnimationFrame(() => plots.forEach((p) => p.redraw()));
  window.addEventListener('resize', () => plots.forEach((p) => p.redraw()));
  api.ready = true;
  api.firstFrameMs = performance.now();
}
