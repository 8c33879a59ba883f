// The report of one run: notice when it did not complete, the animation with
// the summary metrics beside it, the plots (every time plot's cursor follows
// the animation, and a click in one moves the animation), the scenario YAML.

import {SnakeView} from './anim.js';
import {AxisLink, Plot} from './plot.js';
import {axisLabel, cycleColor, downloadDataUrl, el, fmt, splitUnit, textDataUrl, toFloat, TAB10} from './util.js';
import {metricsTable, scenarioSection, notesBox} from './common.js';

/// Joints shown at first in plots with many joints (the others are in the legend).
const MAX_JOINTS_SHOWN = 6;

/// Joint indices 1..n present for a pattern, e.g. phi_<i>_rad.
function indexed(series, prefix, suffix) {
  const out = [];
  const re = new RegExp(`^${prefix}(\\d+)${suffix}$`);
  for (const name of Object.keys(series)) {
    const m = re.exec(name);
    if (m) out.push(Number(m[1]));
  }
  return out.sort((a, b) => a - b);
}

/// Evenly spread subset of joints (first and last included) shown at first.
function shownJoints(joints) {
  if (joints.length <= MAX_JOINTS_SHOWN + 2) return new Set(joints);
  const set = new Set();
  for (let k = 0; k < MAX_JOINTS_SHOWN; k++) set.add(joints[Math.round(k * (joints.length - 1) / (MAX_JOINTS_SHOWN - 1))]);
  return set;
}

/// Number of links and their lengths and masses from summary.model (with
/// fallbacks from the trajectory's joint columns).
function modelOf(summary, anim) {
  const m = summary.model || {};
  const joints = indexed(anim.cols, 'phi_', '_rad');
  let links = Number.isInteger(m.links) ? m.links : (joints.length ? joints[joints.length - 1] + 1 : 2);
  let lengths = Array.isArray(m.link_length_m) ? m.link_length_m.map(Number) : null;
  if (!lengths || lengths.length === 0) {
    const total = Number(m.total_length_m) > 0 ? Number(m.total_length_m) : 0.1 * links;
    lengths = new Array(links).fill(total / links);
  }
  links = lengths.length;
  const masses = Array.isArray(m.link_mass_kg) && m.link_mass_kg.length === links ? m.link_mass_kg.map(Number) : null;
  const width = Number(m.link_width_m) > 0 ? Number(m.link_width_m) : Number(m.link_radius_m) > 0 ? 2 * Number(m.link_radius_m) : 0;
  return {links, lengths, masses, width, plane: m.plane === 'vertical' ? 'vertical' : 'horizontal'};
}

function columnsOf(block) {
  const cols = {};
  for (const [name, values] of Object.entries((block && block.series) || {})) cols[name] = toFloat(values);
  return cols;
}

export function buildRunPage(root, data, api) {
  const summary = data.summary || {};
  const traj = data.trajectory;
  const name = summary.scenario_name || 'run';
  const completed = summary.completed !== false;

  // Title line.
  const sub = [];
  if (summary.scenario_file) sub.push(summary.scenario_file);
  if (summary.snakesim_version) sub.push(`snakesim ${summary.snakesim_version}`);
  if (summary.model && summary.model.links) sub.push(`${summary.model.links} links, ${summary.model.plane || 'horizontal'} plane`);
  root.append(el('header', {class: 'page-head'},
    el('h1', null, `Run: ${name}`),
    el('div', {class: 'page-sub'}, sub.join(' · ')),
    data.links && data.links.sweep_report ? el('a', {class: 'back', href: data.links.sweep_report}, '← sweep report') : null,
    el('span', {class: `status ${completed ? 'ok' : 'bad'}`, id: 'run-status'}, completed ? 'completed' : 'did not complete')));

  // Not completed: say so at the top, in words.
  if (!completed) {
    const tEnd = traj ? traj.t_last : null;
    const requested = summary.scenario && summary.scenario.run && summary.scenario.run.duration;
    const when = summary.failure_time_s !== null && summary.failure_time_s !== undefined ? summary.failure_time_s : tEnd;
    const parts = [`This run did not complete: the simulation stopped early${when !== null && when !== undefined ? ` at t = ${fmt(when, 6)} s` : ''}`];
    if (requested) parts.push(` of the ${fmt(Number(requested), 6)} s requested`);
    parts.push('.');
    const reason = summary.failure ? `Reason: ${summary.failure}${/[.!?]$/.test(summary.failure) ? '' : '.'}` : 'No reason was recorded.';
    root.append(el('div', {class: 'notice-incomplete', id: 'notice-incomplete', role: 'alert'},
      el('strong', null, parts.join('')), ' ', reason,
      ' The plots show what was computed up to then; the summary metrics are not reported (summary.json keeps' +
      ' the numbers of that part in metrics_before_failure).'));
  }
  notesBox(root, data.notes);

  const top = el('div', {class: 'top'});
  const animBox = el('div', {class: 'panel anim-panel'});
  const side = el('aside', {class: 'panel side'});
  top.append(animBox, side);
  root.append(top);
  side.append(metricsTable(summary, traj));

  const animTime = traj && traj.anim ? toFloat(traj.anim.time) : new Float64Array(0);
  if (animTime.length === 0) {
    animBox.append(el('p', {class: 'empty'}, 'No trajectory rows: nothing to animate or plot.'));
    root.append(scenarioSection(summary));
    return;
  }

  // Animation.
  const anim = {time: animTime, cols: columnsOf(traj.anim)};
  const model = modelOf(summary, anim);
  const extras = {
    terrain: summary.terrain && Array.isArray(summary.terrain.polygons) ? summary.terrain.polygons : null,
    current: summary.environment && Array.isArray(summary.environment.current_m_per_s) ? summary.environment.current_m_per_s.map(Number) : null,
    lines: Array.isArray(summary.drawn_lines) ? summary.drawn_lines : null,
  };
  const plots = [];
  let visiblePlots = new Set();
  const view = new SnakeView(animBox, anim, model, extras, (t) => {
    for (const p of plots) if (visiblePlots.has(p)) p.setCursor(t); else p.cursorT = t;
  });
  api.anim = view;

  // Plots.
  const plotTime = toFloat(traj.plot.time);
  const grid = el('div', {class: 'plot-grid', id: 'plots'});
  root.append(el('h2', null, 'Plots'), el('p', {class: 'hint'},
    'Drag to zoom, shift-drag to pan, double-click to reset; a click moves the animation there. Time axes are linked.',
    ' ', decimationNote(traj, plotTime.length, animTime.length)), grid);
  const seek = (t) => { view.pause(); view.seek(t); };
  const link = new AxisLink();
  const S = columnsOf(traj.plot);
  const used = new Set();
  const take = (n) => { used.add(n); return S[n]; };
  const timeSpec = (id, title, yLabel, series, extra) => ({id, title, kind: 'line', xLabel: 'time (s)', yLabel, series,
    timeCursor: true, onSeek: seek, link, filePrefix: name, ...extra});
  const add = (spec) => {
    if (!spec.series.length) return;
    plots.push(new Plot(grid, spec));
  };

  // CoM path (equal axis scales), start and end marked.
  const path = traj.path || {};
  const px = path.series && path.series.com_x_m ? toFloat(path.series.com_x_m) : null;
  const py = path.series && path.series.com_y_m ? toFloat(path.series.com_y_m) : null;
  if (px && py && px.length) {
    add({id: 'plot-com-path', title: 'CoM path', kind: 'xy', equalAspect: true, xLabel: 'x (m)', yLabel: 'y (m)',
      series: [{label: 'CoM', x: px, y: py, t: toFloat(path.time), color: TAB10[1], width: 1.8}],
      markers: [{x: px[0], y: py[0], symbol: 'circle', color: TAB10[2], label: 'start'},
        {x: px[px.length - 1], y: py[py.length - 1], symbol: 'square', color: TAB10[3], label: 'end'}],
      timeCursor: true, filePrefix: name});
  }

  // Forward velocity and its running mean.
  const vel = [];
  if (S.forward_velocity_m_per_s) vel.push({label: 'forward velocity', x: plotTime, y: take('forward_velocity_m_per_s'), color: TAB10[0], width: 1.2});
  if (S.forward_velocity_running_mean_m_per_s) vel.push({label: 'running mean (from t = 0)', x: plotTime, y: take('forward_velocity_running_mean_m_per_s'), color: TAB10[1], width: 2.2});
  add(timeSpec('plot-velocity', 'Forward velocity', 'forward velocity (m/s)', vel));

  // Joint angles against their references (same colour, reference dashed).
  const joints = indexed(S, 'phi_', '_rad');
  const shown = shownJoints(joints);
  const angles = [];
  joints.forEach((i, k) => {
    angles.push({label: `φ${i}`, x: plotTime, y: take(`phi_${i}_rad`), color: cycleColor(k), visible: shown.has(i), width: 1.4});
    if (S[`phi_ref_${i}_rad`]) angles.push({label: `φ${i} ref`, x: plotTime, y: take(`phi_ref_${i}_rad`), color: cycleColor(k), dash: [5, 3], visible: shown.has(i), width: 1.2});
  });
  add(timeSpec('plot-joint-angles', 'Joint angles and references', 'joint angle (rad)', angles,
    {subtitle: joints.length > shown.size ? `${shown.size} of ${joints.length} joints shown (click the legend for the others)` : 'solid: angle φᵢ, dashed: reference'}));

  // Joint torques; spring torques (series elastic actuators) where present.
  const tj = indexed(S, 'tau_', '_Nm');
  const tshown = shownJoints(tj);
  add(timeSpec('plot-torques', 'Joint torques', 'joint torque (N·m)',
    tj.map((i, k) => ({label: `τ${i}`, x: plotTime, y: take(`tau_${i}_Nm`), color: cycleColor(k), visible: tshown.has(i), width: 1.3})),
    {subtitle: tj.length > tshown.size ? `${tshown.size} of ${tj.length} joints shown (click the legend for the others)` : 'controller torques, min/max kept per display bucket'}));
  const sj = indexed(S, 'spring_tau_', '_Nm');
  const sshown = shownJoints(sj);
  add(timeSpec('plot-spring-torques', 'Spring torques', 'spring torque (N·m)',
    sj.map((i, k) => ({label: `τs${i}`, x: plotTime, y: take(`spring_tau_${i}_Nm`), color: cycleColor(k), visible: sshown.has(i), width: 1.3}))));

  // Power.
  const power = [];
  if (S.power_abs_W) power.push({label: 'Σ|τᵢ φ̇ᵢ| (absolute)', x: plotTime, y: take('power_abs_W'), color: TAB10[3], width: 1.4});
  if (S.power_net_W) power.push({label: 'Σ τᵢ φ̇ᵢ (net)', x: plotTime, y: take('power_net_W'), color: TAB10[4], width: 1.2});
  add(timeSpec('plot-power', 'Joint power', 'power (W)', power));

  // Contact force totals and the number of contacts.
  const contact = [];
  // (contact_fn_total_N: the sum of the normal forces; fx, fy: the world components of the total force)
  if (S.contact_fn_total_N) contact.push({label: 'Σ normal force', x: plotTime, y: take('contact_fn_total_N'), color: TAB10[2], width: 1.4});
  if (S.contact_fx_total_N) contact.push({label: 'Σ Fx (world)', x: plotTime, y: take('contact_fx_total_N'), color: TAB10[0], width: 1.2});
  if (S.contact_fy_total_N) contact.push({label: 'Σ Fy (world)', x: plotTime, y: take('contact_fy_total_N'), color: TAB10[1], width: 1.2});
  add(timeSpec('plot-contact-force', 'Contact force', 'force (N)', contact));
  if (S.contact_count) add(timeSpec('plot-contact-count', 'Contacts', 'contact points (count)',
    [{label: 'contact points', x: plotTime, y: take('contact_count'), color: TAB10[5], width: 1.2}]));

  // Energies.
  const energy = [];
  if (S.kinetic_energy_J) energy.push({label: 'kinetic', x: plotTime, y: take('kinetic_energy_J'), color: TAB10[0], width: 1.3});
  if (S.potential_energy_J) energy.push({label: 'potential', x: plotTime, y: take('potential_energy_J'), color: TAB10[2], width: 1.3});
  add(timeSpec('plot-energy', 'Energy', 'energy (J)', energy));

  // Anything else the trajectory has (later columns), one plot per unit.
  const rest = Object.keys(S).filter((n) => !used.has(n));
  const byUnit = new Map();
  for (const n of rest) {
    const {unit} = splitUnit(n);
    if (!byUnit.has(unit)) byUnit.set(unit, []);
    byUnit.get(unit).push(n);
  }
  let other = 0;
  for (const [unit, names] of byUnit) {
    const keep = names.slice(0, 24);
    add(timeSpec(`plot-other-${other++}`, keep.length === 1 ? axisLabel(keep[0]) : `Other quantities${unit ? ` (${unit})` : ''}`,
      keep.length === 1 ? axisLabel(keep[0]) : (unit || 'value'),
      keep.map((n, k) => ({label: splitUnit(n).label, x: plotTime, y: S[n], color: cycleColor(k), width: 1.3})),
      names.length > keep.length ? {subtitle: `${keep.length} of ${names.length} columns`} : {}));
  }
  api.plots = plots;

  root.append(scenarioSection(summary));

  // First frame now; the plots after it, one per task, so the page shows at once.
  view.seek(view.t0);
  const io = 'IntersectionObserver' in window ? new IntersectionObserver((entries) => {
    for (const e of entries) {
      const p = plots.find((q) => q.root === e.target);
      if (!p) continue;
      if (e.isIntersecting) {
        visiblePlots.add(p);
        p.setCursor(view.t);
      } else visiblePlots.delete(p);
    }
  }) : null;
  let k = 0;
  const next = () => {
    if (k >= plots.length) {
      api.ready = true;
      return;
    }
    const p = plots[k++];
    p.cursorT = view.t;
    p.redraw();
    if (io) io.observe(p.root); else visiblePlots.add(p);
    setTimeout(next, 0);
  };
  setTimeout(next, 0);
  let resizeTimer = null;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => plots.forEach((p) => p.redraw()), 80);
  });
  api.saveYaml = () => downloadDataUrl(`${name}.yaml`, textDataUrl(summary.scenario_yaml || '', 'text/yaml'));
}

function decimationNote(traj, pts, frames) {
  const rows = traj.file_rows;
  if (traj.plot.decimation === 'minmax') {
    return `Display decimation: ${rows.toLocaleString('en')} rows shown as ${pts.toLocaleString('en')} points per series, keeping each bucket's minimum and maximum (peaks survive); animation at ${frames.toLocaleString('en')} frames.`;
  }
  return `All ${rows.toLocaleString("en")} ${rows === 1 ? "row is" : "rows are"} plotted.`;
}
