// Synthetic run outputs in the format of docs/output_formats.md, for the
// report tests that need sizes or columns a real run does not give cheaply
// (a 60 s run stored at 1e-4 s; contact points; a current). The motion is a
// serpenoid wave whose CoM moves along +x, with the base pose chosen so that
// the columns agree with each other (CoM from the links, rates = d/dt).
//
//   node tests/report/fixtures.mjs DIR [--links N] [--duration S] [--dt S]

import fs from 'node:fs';
import path from 'node:path';

/// Writes DIR/trajectory.csv and DIR/summary.json. Options: links, duration
/// (s), dt (s between rows), plane, spring, contacts (points), current
/// ([vx, vy]), terrain (polygons), spikes ([{joint, t, value}]: one row of
/// torque each, far outside the rest), completed (false: a diverged run), drop
/// (column names to leave out, as an older or leaner writer would).
/// Returns {rows, tLast, columns}.
export function writeRunFixture(dir, options = {}) {
  const o = {links: 8, duration: 3, dt: 0.01, plane: 'horizontal', spring: false, contacts: 0,
    current: null, terrain: null, spikes: [], completed: true, drop: [], ...options};
  fs.mkdirSync(dir, {recursive: true});
  const n = o.links;
  const nj = n - 1;
  const L = 0.1;
  const mass = 0.1;
  const alpha = 0.5;
  const omega = 2 * Math.PI * 0.8;
  const delta = 2 * Math.PI / Math.max(nj, 1) * 0.9;
  const speed = 0.08;

  const columns = ['time_s', 'base_x_m', 'base_y_m', 'base_heading_rad', 'com_x_m', 'com_y_m', 'com_vx_m_per_s', 'com_vy_m_per_s', 'forward_velocity_m_per_s'];
  for (let i = 1; i <= nj; i++) columns.push(`phi_${i}_rad`);
  for (let i = 1; i <= nj; i++) columns.push(`phi_dot_${i}_rad_per_s`);
  for (let i = 1; i <= nj; i++) columns.push(`tau_${i}_Nm`);
  for (let i = 1; i <= nj; i++) columns.push(`phi_ref_${i}_rad`);
  columns.push('power_abs_W', 'kinetic_energy_J', 'potential_energy_J');
  if (o.spring) for (let i = 1; i <= nj; i++) columns.push(`spring_tau_${i}_Nm`);
  if (o.contacts > 0) {
    columns.push('contact_count', 'contact_fn_total_N', 'contact_fx_total_N', 'contact_fy_total_N');
    for (let k = 0; k < o.contacts; k++) columns.push(`contact_${k}_x_m`, `contact_${k}_y_m`, `contact_${k}_fx_N`, `contact_${k}_fy_N`);
  }

  const rows = Math.round(o.duration / o.dt) + 1;
  const keep = columns.map((c) => !o.drop.includes(c));
  const kept = columns.filter((c, i) => keep[i]);
  const fd = fs.openSync(path.join(dir, 'trajectory.csv'), 'w');
  let buf = kept.join(',') + '\n';
  const f6 = (v) => (Math.abs(v) < 5e-7 ? '0' : v.toFixed(6));
  const phi = new Float64Array(nj);
  const phid = new Float64Array(nj);
  const tau = new Float64Array(nj);
  const px = new Float64Array(n + 1);
  const py = new Float64Array(n + 1);
  let tLast = 0;
  for (let r = 0; r < rows; r++) {
    const t = r * o.dt;
    tLast = t;
    // Joint angles and rates of the travelling wave, torques leading them.
    for (let i = 0; i < nj; i++) {
      const ph = omega * t + i * delta;
      phi[i] = alpha * Math.sin(ph);
      phid[i] = alpha * omega * Math.cos(ph);
      tau[i] = 0.3 * Math.sin(ph + 0.6);
    }
    for (const sp of o.spikes) if (r === Math.round(sp.t / o.dt)) tau[sp.joint - 1] = sp.value;
    // Heading of link 1 so that the mean link heading is zero; links from the base at 0.
    let acc = 0;
    let sum = 0;
    for (let k = 1; k < n; k++) {
      acc += phi[k - 1];
      sum += acc;
    }
    const th1 = -sum / n;
    let th = th1;
    px[0] = 0;
    py[0] = 0;
    let cx = 0;
    let cy = 0;
    for (let k = 0; k < n; k++) {
      px[k + 1] = px[k] + L * Math.cos(th);
      py[k + 1] = py[k] + L * Math.sin(th);
      cx += 0.5 * (px[k] + px[k + 1]) / n;
      cy += 0.5 * (py[k] + py[k + 1]) / n;
      if (k < nj) th += phi[k];
    }
    // Base so that the CoM moves along +x (vertical plane: resting on y = 0).
    const comX = speed * t;
    const comY = o.plane === 'vertical' ? 0.05 : 0.01 * Math.sin(omega * t);
    const bx = comX - cx;
    const by = comY - cy;
    let pabs = 0;
    for (let i = 0; i < nj; i++) pabs += Math.abs(tau[i] * phid[i]);
    const vals = [t, bx, by, th1, comX, comY, speed, 0.01 * omega * Math.cos(omega * t), speed];
    for (let i = 0; i < nj; i++) vals.push(phi[i]);
    for (let i = 0; i < nj; i++) vals.push(phid[i]);
    for (let i = 0; i < nj; i++) vals.push(tau[i]);
    for (let i = 0; i < nj; i++) vals.push(phi[i] * 0.98);
    vals.push(pabs, 0.5 * n * mass * speed * speed, o.plane === 'vertical' ? n * mass * 9.81 * comY : 0);
    if (o.spring) for (let i = 0; i < nj; i++) vals.push(0.8 * tau[i]);
    if (o.contacts > 0) {
      vals.push(o.contacts, o.contacts * mass * 9.81, 0.05 * Math.sin(omega * t), o.contacts * mass * 9.81);
      for (let k = 0; k < o.contacts; k++) {
        const j = Math.round(k * n / o.contacts);
        vals.push(px[j] + bx, py[j] + by, 0.05 * Math.sin(omega * t + k), mass * 9.81 * (1 + 0.3 * Math.sin(omega * t)));
      }
    }
    let line = (r === 0 ? '0' : t.toFixed(6));
    for (let c = 1; c < vals.length; c++) if (keep[c]) line += ',' + f6(vals[c]);
    buf += line + '\n';
    if (buf.length > 1 << 20) {
      fs.writeSync(fd, buf);
      buf = '';
    }
  }
  if (!o.completed) buf += `${(tLast + o.dt).toFixed(6)}${',nan'.repeat(kept.length - 1)}\n`;
  fs.writeSync(fd, buf);
  fs.closeSync(fd);
  if (!o.completed) tLast += o.dt;

  const summary = {
    snakesim_version: '0.1.0',
    scenario_name: o.name || 'fixture_serpenoid',
    scenario_file: 'tests/report/fixtures.mjs',
    completed: o.completed,
    failure: o.completed ? '' : `state is not finite at t = ${tLast.toFixed(6)} s (phi_1)`,
    failure_time_s: o.completed ? null : tLast,
    metrics: {
      duration_s: tLast, average_speed_m_per_s: speed, forward_velocity_m_per_s: speed,
      com_displacement_m: speed * tLast, forward_distance_m: speed * tLast,
      com_start_m: [0, 0], com_end_m: [speed * tLast, 0], forward_direction: [1, 0],
      energy_abs_J: 1.2, energy_net_J: 0.4, average_power_W: 0.4, average_power_cycles_W: null, gait_cycles: 2,
      energy_per_distance_J_per_m: 5.0, cost_of_transport: 0.3, mean_square_torque_N2m2: 0.05,
      mean_normal_slip_m_per_s: 0.01, normal_slip_distance_m: 0.03, locomotive_efficiency: 0.7,
    },
    model: {plane: o.plane, links: n, link_length_m: new Array(n).fill(L), link_mass_kg: new Array(n).fill(mass),
      total_mass_kg: n * mass, total_length_m: n * L},
    integrator: {method: 'rk4', dt_s: 1e-4, steps: Math.round(tLast / 1e-4), evaluations: 4 * Math.round(tLast / 1e-4), rejected: 0},
    wall_time_s: 0.5,
    scenario: {name: 'fixture_serpenoid', run: {duration: o.duration}},
    scenario_yaml: `# synthetic fixture\nname: fixture_serpenoid\nrun:\n  duration: ${o.duration}\n  label: "</script><b>not markup</b>"\n`,
  };
  if (o.terrain) summary.terrain = {polygons: o.terrain};
  if (o.current) summary.environment = {current_m_per_s: o.current};
  fs.writeFileSync(path.join(dir, 'summary.json'), JSON.stringify(summary, null, 2));
  return {rows: rows + (o.completed ? 0 : 1), tLast, columns: kept};
}

/// Writes a sweep directory (results.csv, sweep.json, and with keep the
/// cases' run outputs) over a grid [{key, values}]; case `failCase` (if any)
/// did not complete. Metrics are smooth functions of the parameters.
export function writeSweepFixture(dir, {grid, keep = false, failCase = -1, links = 6}) {
  fs.mkdirSync(dir, {recursive: true});
  const metrics = ['average_speed_m_per_s', 'forward_velocity_m_per_s', 'energy_abs_J', 'average_power_W', 'energy_per_distance_J_per_m'];
  const combos = grid.reduce((acc, g) => acc.flatMap((c) => g.values.map((v) => [...c, v])), [[]]);
  const lines = [['case', ...grid.map((g) => g.key), 'completed', ...metrics, 'wall_time_s'].join(',')];
  combos.forEach((vals, k) => {
    const a = vals[0];
    const b = vals.length > 1 ? vals[1] : 1;
    const speed = 0.1 * Math.sin(Math.PI * a) * (1 + 0.2 * b);
    const energy = 2 + a * a + 0.3 * b;
    const ok = k !== failCase;
    const m = [speed, speed * 0.95, energy, energy / 3, energy / Math.max(speed * 3, 1e-3)];
    lines.push([k, ...vals, ok ? 1 : 0, ...m.map((x) => (ok ? x.toFixed(6) : 'nan')), '0.1'].join(','));
    if (keep) writeRunFixture(path.join(dir, 'cases', `case_${String(k).padStart(4, '0')}`), {links, duration: 1, dt: 0.01, completed: ok, name: `case_${k}`});
  });
  fs.writeFileSync(path.join(dir, 'results.csv'), lines.join('\n') + '\n');
  fs.writeFileSync(path.join(dir, 'sweep.json'), JSON.stringify({scenario_file: 'tests/report/fixtures.mjs', grid,
    cases: combos.length, completed: combos.length - (failCase >= 0 ? 1 : 0), metrics, kept_cases: keep}, null, 2));
  return {cases: combos.length, metrics};
}

if (process.argv[1] && path.resolve(process.argv[1]) === path.resolve(new URL(import.meta.url).pathname)) {
  const dir = process.argv[2];
  const opt = (name, def) => {
    const i = process.argv.indexOf(name);
    return i > 0 ? Number(process.argv[i + 1]) : def;
  };
  const info = writeRunFixture(dir, {links: opt('--links', 8), duration: opt('--duration', 3), dt: opt('--dt', 0.01),
    contacts: opt('--contacts', 0), spring: process.argv.includes('--spring'),
    plane: process.argv.includes('--vertical') ? 'vertical' : 'horizontal',
    completed: !process.argv.includes('--diverged'),
    current: process.argv.includes('--current') ? [0.05, 0.02] : null,
    terrain: process.argv.includes('--vertical') ? [[[-2, 0], [0.6, 0], [0.6, 0.05], [1.2, 0.05], [1.2, 0.1], [3, 0.1], [3, -0.5], [-2, -0.5]]] : null});
  console.log(JSON.stringify({rows: info.rows, tLast: info.tLast, columns: info.columns.length}));
}
