// Parts shared by run and sweep pages: the summary metrics table, the
// scenario (YAML) section and the notes box.

import {downloadDataUrl, el, fmt, splitUnit, textDataUrl} from './util.js';

/// What the known metrics mean (docs/output_formats.md, with the papers' equations).
const METRIC_HELP = {
  duration_s: 'simulated time covered',
  average_speed_m_per_s: '|p_CM(T) − p_CM(0)| / T (paper 001 eq 24)',
  forward_velocity_m_per_s: '(p_CM(T) − p_CM(0)) · e_forward / T',
  com_displacement_m: '|p_CM(T) − p_CM(0)|',
  forward_distance_m: '(p_CM(T) − p_CM(0)) · e_forward',
  energy_abs_J: '∫ Σ|τᵢ φ̇ᵢ| dt (paper 001 eq 27)',
  energy_net_J: '∫ Σ τᵢ φ̇ᵢ dt',
  average_power_W: 'paper 001 eq 28 over the run',
  average_power_cycles_W: 'paper 001 eq 28 over whole gait cycles',
  power_last_cycle_W: 'paper 001 eq 28 over the last whole gait cycle',
  energy_per_distance_J_per_m: 'paper 002 eq 14',
  cost_of_transport: 'energy_abs / (m g distance)',
  mean_square_torque_N2m2: '(1/T) ∫ Σ τᵢ² dt',
  mean_normal_slip_m_per_s: 'normal-direction slip rate',
  normal_slip_distance_m: 'normal-direction slip distance per link',
  locomotive_efficiency: 'paper 004 eq 13',
  com_start_m: 'p_CM(0)',
  com_end_m: 'p_CM(T)',
  forward_direction: 'e_forward: the unit vector of the scenario\'s forward direction',
  gait_cycles: 'whole gait periods in the run',
  energy_per_distance_printed_J_per_m: 'paper 002 eq 14 as printed: ∫ Σ τᵢ ωᵢ dt / distance (link rates, signed)',
  energy_per_distance_net_J_per_m: 'paper 002 eq 14 as net joint work: energy_net / distance',
  joint_limit_energy_J: 'energy the joint end stops took (0 without stops)',
  self_intersection_events: 'times two non-adjacent links started to cross',
  self_intersection_time_s: 'time spent with the body crossed',
  self_intersecting: '1 when the body crossed itself at any check',
  climbed: 'stair runs (paper 000 sec. 4.2): the tail tip passed the stair\'s far edge',
  climb_time_s: 'when the tail tip passed the stair\'s far edge',
  stuck_time_s: 'start of the first stall: CoM x under 1 cm up in 10 s',
  climbing_speed_m_per_s: 'forward velocity of a run that climbed the stair',
};

function valueText(v) {
  if (Array.isArray(v)) return `(${v.map((x) => fmt(x, 5)).join(', ')})`;
  if (typeof v === 'number') return fmt(v, 5);
  if (v === null || v === undefined) return '—';
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

function rowsTable(caption, rows, id) {
  const body = el('tbody');
  for (const [label, value, unit, help] of rows) {
    body.append(el('tr', {title: help || null}, el('th', null, label), el('td', {class: 'num'}, value), el('td', {class: 'unit'}, unit || '')));
  }
  return el('table', {class: 'kv', id}, el('caption', null, caption), body);
}

/// Tables of the summary: metrics, model, integrator.
export function metricsTable(summary, traj) {
  const box = el('div', {class: 'metrics'});
  const metrics = summary.metrics || {};
  const rows = Object.entries(metrics).map(([name, v]) => {
    const {label, unit} = splitUnit(name);
    return [label, valueText(v), unit, METRIC_HELP[name]];
  });
  box.append(rowsTable('Summary metrics', rows, 'metrics-table'));
  const model = summary.model || {};
  const mrows = [];
  if (model.plane) mrows.push(['plane', model.plane, '']);
  if (model.links !== undefined) mrows.push(['links', String(model.links), '']);
  if (model.total_length_m !== undefined) mrows.push(['total length', fmt(model.total_length_m, 5), 'm']);
  if (model.total_mass_kg !== undefined) mrows.push(['total mass', fmt(model.total_mass_kg, 5), 'kg']);
  if (mrows.length) box.append(rowsTable('Model', mrows, 'model-table'));
  const integ = summary.integrator || {};
  const irows = Object.entries(integ).map(([name, v]) => {
    const {label, unit} = splitUnit(name);
    return [label, valueText(v), unit];
  });
  if (summary.wall_time_s !== undefined) irows.push(['wall time', fmt(summary.wall_time_s, 4), 's']);
  if (traj) irows.push(['trajectory rows', String(traj.file_rows), '']);
  if (irows.length) box.append(rowsTable('Integrator', irows, 'integrator-table'));
  return box;
}

/// YAML text with keys and comments marked for colour (DOM nodes, no HTML parsing).
function yamlNodes(text) {
  const out = [];
  for (const line of text.split('\n')) {
    const m = /^(\s*(?:-\s+)?)([^\s#:][^:#]*?)(:)(\s.*|$)/.exec(line);
    if (m) {
      out.push(m[1], el('span', {class: 'y-key'}, m[2]), m[3]);
      const rest = m[4];
      const c = rest.indexOf(' #');
      if (c >= 0) out.push(rest.slice(0, c), el('span', {class: 'y-comment'}, rest.slice(c)));
      else out.push(rest);
    } else if (/^\s*#/.test(line)) {
      out.push(el('span', {class: 'y-comment'}, line));
    } else {
      out.push(line);
    }
    out.push('\n');
  }
  return out;
}

/// The resolved scenario as YAML (or JSON when no YAML text is stored).
export function scenarioSection(summary) {
  const yaml = typeof summary.scenario_yaml === 'string' && summary.scenario_yaml.length ? summary.scenario_yaml : null;
  const text = yaml || (summary.scenario ? JSON.stringify(summary.scenario, null, 2) : '(no scenario stored)');
  const pre = el('pre', {class: 'yaml', id: 'scenario-yaml'}, yaml ? yamlNodes(text) : text);
  const file = (summary.scenario_name || 'scenario') + (yaml ? '.yaml' : '.json');
  const save = el('button', {type: 'button', onclick: () => downloadDataUrl(file, textDataUrl(text, yaml ? 'text/yaml' : 'application/json'))}, `Save ${yaml ? 'YAML' : 'JSON'}`);
  const copy = el('button', {type: 'button', onclick: () => {
    const sel = window.getSelection();
    const range = document.createRange();
    range.selectNodeContents(pre);
    sel.removeAllRanges();
    sel.addRange(range);
    if (navigator.clipboard) navigator.clipboard.writeText(text).catch(() => {});
  }}, 'Select all');
  return el('details', {class: 'panel scenario', open: true},
    el('summary', null, el('h2', null, yaml ? 'Resolved scenario (YAML)' : 'Resolved scenario (JSON)')),
    el('div', {class: 'row'}, save, copy), pre);
}

/// Notes from the report writer (missing files and the like).
export function notesBox(root, notes) {
  if (!notes || !notes.length) return;
  root.append(el('div', {class: 'notes', id: 'notes'}, el('ul', null, notes.map((n) => el('li', null, n)))));
}
