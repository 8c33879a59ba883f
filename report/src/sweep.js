// The report of a sweep: every metric against every swept parameter (a line
// per value of a second parameter), heat maps for two-parameter grids, the
// best case (by a metric the reader picks) marked in every plot and in the
// table of cases, with links to the per-case reports when they were kept.

import {Plot} from './plot.js';
import {axisLabel, cycleColor, el, fmt, splitUnit} from './util.js';
import {notesBox} from './common.js';

/// Metrics where smaller is better; the rest are maximised.
const SMALLER_IS_BETTER = /energy|power|cost|torque|slip|wall_time|error/;
const PREFERRED_BEST = ['forward_velocity_m_per_s', 'average_speed_m_per_s', 'forward_distance_m'];

function truthy(v) {
  return v === true || v === 1 || v === '1' || v === 'true' || v === 'True';
}

/// Distinct values in order (numbers ascending, else as first seen).
function distinct(values) {
  const seen = [];
  for (const v of values) if (!seen.some((s) => s === v)) seen.push(v);
  if (seen.every((v) => typeof v === 'number')) seen.sort((a, b) => a - b);
  return seen;
}

function mean(xs) {
  const ok = xs.filter((x) => typeof x === 'number' && Number.isFinite(x));
  return ok.length ? ok.reduce((a, b) => a + b, 0) / ok.length : NaN;
}

function paramText(v) {
  return typeof v === 'number' ? fmt(v, 6) : String(v);
}

export function buildSweepPage(root, data, api) {
  const sweep = data.sweep || {};
  const cols = (data.results && data.results.columns) || [];
  const rows = (data.results && data.results.rows) || [];
  const idx = (n) => cols.indexOf(n);
  const c_completed = idx('completed');

  // Swept parameters and metrics, by name.
  let params = Array.isArray(sweep.grid) ? sweep.grid.map((g) => g.key).filter((k) => idx(k) >= 0) : [];
  if (!params.length && c_completed > 1) params = cols.slice(1, c_completed);
  let metrics = Array.isArray(sweep.metrics) ? sweep.metrics.filter((m) => idx(m) >= 0) : [];
  if (!metrics.length) metrics = cols.filter((n, i) => i > c_completed && n !== 'wall_time_s' && rows.some((r) => typeof r[i] === 'number'));

  const cases = rows.map((r, k) => {
    const caseNo = idx('case') >= 0 ? r[idx('case')] : k;
    const info = (data.cases || []).find((c) => c && c.case === caseNo) || {};
    return {
      case: caseNo,
      p: Object.fromEntries(params.map((p) => [p, r[idx(p)]])),
      completed: c_completed < 0 ? true : truthy(r[c_completed]),
      m: Object.fromEntries(metrics.map((m) => [m, typeof r[idx(m)] === 'number' ? r[idx(m)] : NaN])),
      report: info.report || null,
    };
  });
  // Metrics without a finite value in any case have nothing to plot: named in a note.
  const empty = metrics.filter((m) => !cases.some((c) => Number.isFinite(c.m[m])));
  const plotted = metrics.filter((m) => !empty.includes(m));
  const failed = cases.filter((c) => !c.completed).length;
  const values = Object.fromEntries(params.map((p) => [p, distinct(cases.map((c) => c.p[p]))]));

  // Heading and notices.
  const gridText = params.map((p) => `${p} ∈ {${values[p].map(paramText).join(', ')}}`).join(' × ');
  root.append(el('header', {class: 'page-head'},
    el('h1', null, `Sweep: ${sweep.scenario_file || ''}`),
    el('div', {class: 'page-sub'}, `${cases.length} cases · ${cases.length - failed} completed · ${gridText}`),
    el('span', {class: `status ${failed ? 'bad' : 'ok'}`, id: 'run-status'}, failed ? `${failed} failed` : 'all completed')));
  if (failed) {
    root.append(el('div', {class: 'notice-incomplete', id: 'notice-incomplete', role: 'alert'},
      el('strong', null, `${failed} of ${cases.length} cases did not complete.`),
      ' They are marked × in the heat maps, left out of the lines and greyed in the table.'));
  }
  notesBox(root, [...(data.notes || []), ...(empty.length ? [`Not plotted, no finite value in any case: ${empty.map((m) => splitUnit(m).label).join(', ')}.`] : [])]);

  // Best case: metric and direction chosen by the reader.
  let bestMetric = PREFERRED_BEST.find((m) => plotted.includes(m)) || plotted[0];
  let minimise = bestMetric ? SMALLER_IS_BETTER.test(bestMetric) : false;
  const metricSel = el('select', {id: 'best-metric'}, plotted.map((m) => el('option', {value: m, selected: m === bestMetric}, splitUnit(m).label)));
  const dirSel = el('select', {id: 'best-direction'},
    el('option', {value: 'max', selected: !minimise}, 'largest'), el('option', {value: 'min', selected: minimise}, 'smallest'));
  const bestText = el('div', {class: 'best-text', id: 'best-case'});
  root.append(el('div', {class: 'panel best-panel'}, el('label', null, 'best case: ', dirSel, ' ', metricSel), bestText));

  const plotsBox = el('div', {id: 'plots'});
  const tableBox = el('div', {class: 'panel', id: 'cases'});
  root.append(plotsBox, tableBox);

  const findBest = () => {
    let best = null;
    for (const c of cases) {
      if (!c.completed || !bestMetric) continue;
      const v = c.m[bestMetric];
      if (!Number.isFinite(v)) continue;
      if (!best || (minimise ? v < best.m[bestMetric] : v > best.m[bestMetric])) best = c;
    }
    return best;
  };

  const render = () => {
    const best = findBest();
    api.best = best ? best.case : null;
    bestText.replaceChildren(best
      ? el('span', null, `case ${best.case} (${params.map((p) => `${p} = ${paramText(best.p[p])}`).join(', ')}): `,
        el('strong', null, `${splitUnit(bestMetric).label} = ${fmt(best.m[bestMetric], 5)} ${splitUnit(bestMetric).unit}`),
        best.report ? el('a', {href: best.report, class: 'case-link'}, ' open its report →') : null)
      : el('span', null, 'no completed case with this metric'));
    plotsBox.replaceChildren();
    const plots = [];
    buildMetricPlots(plotsBox, plots, params, plotted, values, cases, best);
    if (params.length === 2) buildHeatMaps(plotsBox, plots, params, plotted, values, cases, best);
    api.plots = plots;
    requestAnimationFrame(() => plots.forEach((p) => p.redraw()));
    buildTable(tableBox, params, metrics, cases, best);
  };
  metricSel.addEventListener('change', () => {
    bestMetric = metricSel.value;
    minimise = SMALLER_IS_BETTER.test(bestMetric);
    dirSel.value = minimise ? 'min' : 'max';
    render();
  });
  dirSel.addEventListener('change', () => {
    minimise = dirSel.value === 'min';
    render();
  });
  render();
  window.addEventListener('resize', () => (api.plots || []).forEach((p) => p.redraw()));
  api.ready = true;
  if (window.snakesimReport) window.snakesimReport.firstFrameMs = performance.now();
}

/// x positions of a parameter's values: the numbers themselves, or 0, 1, ...
/// with text ticks for values that are not numbers.
function axisOf(vals) {
  if (vals.every((v) => typeof v === 'number')) return {pos: (v) => v, ticks: null};
  return {pos: (v) => vals.indexOf(v), ticks: vals.map((v, i) => ({v: i, label: String(v)}))};
}

function buildMetricPlots(box, plots, params, metrics, values, cases, best) {
  params.forEach((p, a) => {
    const q = params.length > 1 ? params[(a + 1) % params.length] : null;
    const section = el('div', {class: 'plot-grid small'});
    box.append(el('h2', null, `Metrics against ${p}`), section);
    const xs = values[p];
    const ax = axisOf(xs);
    const groups = q ? values[q] : [null];
    const note = (q ? `one line per ${q}` : '') + (params.length > 2 ? '; mean over the other parameters' : '');
    for (const m of metrics) {
      const series = groups.map((g, k) => {
        const y = new Float64Array(xs.length);
        xs.forEach((x, i) => {
          const sel = cases.filter((c) => c.completed && c.p[p] === x && (q === null || c.p[q] === g));
          y[i] = mean(sel.map((c) => c.m[m]));
        });
        return {label: q ? `${q} = ${paramText(g)}` : splitUnit(m).label, x: Float64Array.from(xs.map(ax.pos)), y,
          color: cycleColor(k), width: 1.6, points: true};
      });
      const markers = best && Number.isFinite(best.m[m])
        ? [{x: ax.pos(best.p[p]), y: best.m[m], symbol: 'star', color: '#ffd92f', size: 6, label: `best (case ${best.case})`}]
        : [];
      plots.push(new Plot(section, {id: `plot-${p}-${m}`.replace(/[^A-Za-z0-9_-]/g, '_'), title: splitUnit(m).label,
        subtitle: note || null, kind: 'line', xLabel: p, yLabel: axisLabel(m), series, markers, xTicks: ax.ticks,
        xMargin: true, height: 240, filePrefix: 'sweep'}));
    }
  });
}

function buildHeatMaps(box, plots, params, metrics, values, cases, best) {
  const [p, q] = params;
  const section = el('div', {class: 'plot-grid small'});
  box.append(el('h2', null, `Heat maps: ${p} × ${q}`), section);
  for (const m of metrics) {
    const z = values[q].map((vq) => values[p].map((vp) => {
      const sel = cases.filter((c) => c.completed && c.p[p] === vp && c.p[q] === vq);
      return sel.length ? mean(sel.map((c) => c.m[m])) : null;
    }));
    const heat = {xLabels: values[p].map(paramText), yLabels: values[q].map(paramText), z, zLabel: axisLabel(m), xName: p, yName: q,
      best: best ? [values[p].indexOf(best.p[p]), values[q].indexOf(best.p[q])] : null};
    plots.push(new Plot(section, {id: `heat-${m}`.replace(/[^A-Za-z0-9_-]/g, '_'), title: splitUnit(m).label,
      subtitle: best ? 'red box: best case' : null, kind: 'heatmap', xLabel: p, yLabel: q, heat, series: [], height: 280,
      filePrefix: 'sweep_heat'}));
  }
}

function buildTable(box, params, metrics, cases, best) {
  let sortKey = null;
  let sortDir = 1;
  const draw = () => {
    const sorted = cases.slice();
    if (sortKey) {
      sorted.sort((a, b) => {
        const va = sortKey.get(a);
        const vb = sortKey.get(b);
        const fa = typeof va === 'number' && Number.isFinite(va);
        const fb = typeof vb === 'number' && Number.isFinite(vb);
        if (fa && fb) return sortDir * (va - vb);
        if (fa !== fb) return fa ? -1 : 1;
        return sortDir * String(va).localeCompare(String(vb));
      });
    }
    const headers = [
      {label: 'case', get: (c) => c.case},
      ...params.map((p) => ({label: p, get: (c) => c.p[p]})),
      {label: 'completed', get: (c) => (c.completed ? 1 : 0)},
      ...metrics.map((m) => ({label: axisLabel(m), get: (c) => c.m[m]})),
    ];
    const head = el('tr', null, headers.map((h) => el('th', {class: 'sortable', title: 'Sort',
      onclick: () => {
        if (sortKey && sortKey.label === h.label) sortDir = -sortDir; else { sortKey = h; sortDir = 1; }
        draw();
      }}, h.label + (sortKey && sortKey.label === h.label ? (sortDir > 0 ? ' ▲' : ' ▼') : ''))), el('th', null, 'report'));
    const body = el('tbody', null, sorted.map((c) => el('tr', {class: [c === best ? 'best' : '', c.completed ? '' : 'failed'].join(' ').trim() || null,
      'data-case': String(c.case)},
      headers.map((h, i) => {
        const v = h.get(c);
        const text = i === params.length + 1 ? (c.completed ? 'yes' : 'no') : typeof v === 'number' ? fmt(v, 5) : String(v);
        return el('td', {class: typeof v === 'number' ? 'num' : null}, text);
      }),
      el('td', null, c.report ? el('a', {href: c.report, class: 'case-link'}, 'open') : '—'))));
    box.replaceChildren(el('h2', null, 'Cases'), el('div', {class: 'table-scroll'}, el('table', {class: 'cases', id: 'cases-table'}, el('thead', null, head), body)));
  };
  draw();
}
