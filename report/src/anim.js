// The animation of a run: the snake's links drawn to scale in the plane of
// motion (top view for horizontal-plane runs, side view with the terrain for
// vertical-plane runs), trails of the head and of the CoM, contact forces,
// the current, the simulated time; play, pause, scrub, speed, follow/fixed
// view, wheel zoom and drag pan (double-click resets).

import {el, fmt, lowerIndex} from './util.js';
import {FONT_FAMILY} from './backend.js';
import {makeTicks} from './plot.js';

const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 5, 10];
const LINK_COLORS = ['#3f6fb0', '#6a98d3'];
const HEAD_COLOR = '#d1495b';
const OUTLINE = '#1d2b3a';
const COM_TRAIL = '#ff7f0e';
const HEAD_TRAIL = '#1f77b4';
const FORCE_COLOR = '#2ca02c';
const TERRAIN_FILL = '#c9b99b';
const TERRAIN_STROKE = '#6d5d45';
/// CoM speed (m/s) above which a frame is taken for a blow-up, not motion.
const MAX_PLAUSIBLE_SPEED = 100;
/// Link width as a fraction of the mean link length, when the model has none.
const DEFAULT_WIDTH_RATIO = 0.35;
/// Colour ramp of drawn lines (muscles) from the low end of their value
/// range (vented) to the high end (supply pressure): blue, pale yellow, red.
export const LINE_RAMP = [[0x45, 0x75, 0xb4], [0xfe, 0xe0, 0x90], [0xd7, 0x30, 0x27]];
const LINE_OUTLINE = '#1d2b3a';

/// Colour of fraction u (clamped to [0, 1]) along LINE_RAMP, as [r, g, b].
export function rampColor(u) {
  const x = Math.min(Math.max(Number.isFinite(u) ? u : 0, 0), 1) * (LINE_RAMP.length - 1);
  const k = Math.min(Math.floor(x), LINE_RAMP.length - 2);
  const f = x - k;
  return LINE_RAMP[k].map((a, c) => Math.round(a + f * (LINE_RAMP[k + 1][c] - a)));
}

/// A value with its column's unit, in kPa for pressures in Pa.
function valueLabel(v, column) {
  if (/_Pa$/.test(column)) return `${fmt(v / 1000, 3)} kPa`;
  const m = /_([A-Za-z]+)$/.exec(column);
  return `${fmt(v, 3)}${m ? ` ${m[1]}` : ''}`;
}

function wrapAngle(a) {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

/// Length of a "nice" scale bar of about `target` metres.
function niceLength(target) {
  const mag = Math.pow(10, Math.floor(Math.log10(target)));
  const f = target / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

function lengthLabel(m) {
  if (m >= 1) return `${fmt(m, 3)} m`;
  if (m >= 0.01) return `${fmt(m * 100, 3)} cm`;
  return `${fmt(m * 1000, 3)} mm`;
}

export class SnakeView {
  /// anim: {time: Float64Array, cols: {name: Float64Array}}; model: {links,
  /// lengths, width, plane}; extras: {terrain, current, lines (summary.json's
  /// drawn_lines: muscles)}; onTime(t) is called
  /// whenever the shown time changes.
  constructor(parent, anim, model, extras, onTime) {
    this.anim = anim;
    this.model = model;
    this.extras = extras || {};
    this.onTime = onTime || (() => {});
    this.time = anim.time;
    this.t0 = this.time[0];
    this.t1 = this.time[this.time.length - 1];
    this.t = this.t0;
    this.speed = 1;
    this.playing = false;
    this.loop = false;
    this.viewMode = 'fixed';
    this.zoom = 1;
    this.pan = [0, 0];
    this.showTrails = true;
    this.showForces = true;
    this.nj = model.links - 1;
    this.phi = [];
    for (let i = 1; i <= this.nj; i++) this.phi.push(anim.cols[`phi_${i}_rad`] || null);
    this.contacts = this.findContacts();
    this.lines = this.findLines();
    this.showLines = true;
    this.precompute();
    // Follow the snake by default when it travels far beyond its own length.
    const [x0, x1, y0, y1] = this.bounds;
    this.viewMode = Math.max(x1 - x0, y1 - y0) > 3 * this.totalLength ? 'follow' : 'fixed';
    this.build(parent);
  }

  // ---- kinematics ------------------------------------------------------------

  /// Contact point columns contact_<k>_{x_m, y_m, fx_N, fy_N}.
  findContacts() {
    const found = [];
    for (const name of Object.keys(this.anim.cols)) {
      const m = /^contact_(\d+)_x_m$/.exec(name);
      if (!m) continue;
      const k = m[1];
      const c = this.anim.cols;
      if (!c[`contact_${k}_y_m`]) continue;
      found.push({x: c[name], y: c[`contact_${k}_y_m`], fx: c[`contact_${k}_fx_N`] || null, fy: c[`contact_${k}_fy_N`] || null});
    }
    return found;
  }

  /// Lines to draw between links (summary.json drawn_lines, links 1-based),
  /// each with its colour column when the trajectory has it.
  findLines() {
    const found = [];
    const src = Array.isArray(this.extras.lines) ? this.extras.lines : [];
    const nl = this.model.lengths.length;
    for (const l of src) {
      if (!l || !Array.isArray(l.point_a_m) || !Array.isArray(l.point_b_m)) continue;
      const a = Number(l.link_a) - 1;
      const b = Number(l.link_b) - 1;
      if (!(a >= 0 && a < nl && b >= 0 && b < nl)) continue;
      const range = Array.isArray(l.value_range) ? l.value_range.map(Number) : [0, 1];
      found.push({name: String(l.name || ''), a, b, pa: l.point_a_m.map(Number), pb: l.point_b_m.map(Number),
        column: String(l.value_column || ''), values: this.anim.cols[l.value_column] || null,
        label: String(l.value_label || l.value_column || ''), lo: range[0], hi: range[1]});
    }
    return found;
  }

  /// Frames (origin and heading) of every link of a pose, as points() walks them.
  linkFrames(pose) {
    const L = this.model.lengths;
    const frames = [];
    let x = pose.x;
    let y = pose.y;
    let th = pose.heading;
    for (let k = 0; k < L.length; k++) {
      frames.push([x, y, th]);
      x += L[k] * Math.cos(th);
      y += L[k] * Math.sin(th);
      if (k < pose.phi.length) th += pose.phi[k];
    }
    return frames;
  }

  /// Pose at time t, interpolated between frames: {x, y, heading, phi[]}.
  poseAt(t) {
    const time = this.time;
    const c = this.anim.cols;
    let i = Math.max(lowerIndex(time, t), 0);
    let j = Math.min(i + 1, time.length - 1);
    // Frames with a non-finite state (a diverged run) show the last finite one.
    if (this.valid && !this.valid[i]) {
      i = j = Math.max(this.lastValid[i], 0);
    } else if (this.valid && !this.valid[j]) {
      j = i;
    }
    const f = j > i && time[j] > time[i] ? Math.min(Math.max((t - time[i]) / (time[j] - time[i]), 0), 1) : 0;
    const lerp = (a) => (a ? a[i] + f * (a[j] - a[i]) : 0);
    const h = c.base_heading_rad;
    const heading = h ? h[i] + f * wrapAngle(h[j] - h[i]) : 0;
    const phi = this.phi.map((a) => lerp(a));
    return {i, j, f, x: lerp(c.base_x_m), y: lerp(c.base_y_m), heading, phi};
  }

  /// Joint points (links + 1 of them, tail to head) of a pose (paper
  /// convention: theta_{k+1} = theta_k + phi_k).
  points(pose) {
    const L = this.model.lengths;
    const pts = new Float64Array(2 * (L.length + 1));
    let x = pose.x;
    let y = pose.y;
    let th = pose.heading;
    pts[0] = x;
    pts[1] = y;
    for (let k = 0; k < L.length; k++) {
      x += L[k] * Math.cos(th);
      y += L[k] * Math.sin(th);
      pts[2 * k + 2] = x;
      pts[2 * k + 3] = y;
      if (k < pose.phi.length) th += pose.phi[k];
    }
    return pts;
  }

  /// CoM of a pose: from the columns when there, else mass-weighted link centres.
  comAt(pose, pts) {
    const c = this.anim.cols;
    if (c.com_x_m && c.com_y_m) {
      const {i, j, f} = pose;
      return [c.com_x_m[i] + f * (c.com_x_m[j] - c.com_x_m[i]), c.com_y_m[i] + f * (c.com_y_m[j] - c.com_y_m[i])];
    }
    const m = this.model.masses;
    let sx = 0;
    let sy = 0;
    let sm = 0;
    for (let k = 0; k < this.model.lengths.length; k++) {
      const w = m ? m[k] : 1;
      sx += w * 0.5 * (pts[2 * k] + pts[2 * k + 2]);
      sy += w * 0.5 * (pts[2 * k + 1] + pts[2 * k + 3]);
      sm += w;
    }
    return [sx / sm, sy / sm];
  }

  totalLengthOf() {
    return this.model.lengths.reduce((a, b) => a + b, 0);
  }

  /// Head and CoM trails at every frame, the bounds of the whole motion and the
  /// force scale.
  precompute() {
    const F = this.time.length;
    const c = this.anim.cols;
    this.valid = new Uint8Array(F);
    this.lastValid = new Int32Array(F);
    let last = -1;
    for (let i = 0; i < F; i++) {
      let ok = Number.isFinite(this.time[i]);
      for (const a of [c.base_x_m, c.base_y_m, c.base_heading_rad, ...this.phi]) if (a && !Number.isFinite(a[i])) ok = false;
      this.valid[i] = ok ? 1 : 0;
      if (ok) last = i;
      this.lastValid[i] = last;
    }
    this.tValidEnd = last >= 0 ? this.time[last] : this.t0;
    this.headTrail = new Float64Array(2 * F);
    this.comTrail = new Float64Array(2 * F);
    let x0 = Infinity;
    let x1 = -Infinity;
    let y0 = Infinity;
    let y1 = -Infinity;
    // The fixed view fits the frames up to the first implausible jump (a run
    // that blew up before it stopped would otherwise zoom out to nothing).
    let plausible = true;
    const bodyLength = this.totalLengthOf();
    for (let i = 0; i < F; i++) {
      const pose = this.poseAt(this.time[i]);
      const pts = this.points(pose);
      const n = pts.length / 2;
      this.headTrail[2 * i] = pts[2 * n - 2];
      this.headTrail[2 * i + 1] = pts[2 * n - 1];
      const com = this.comAt(pose, pts);
      this.comTrail[2 * i] = com[0];
      this.comTrail[2 * i + 1] = com[1];
      if (i > 0 && plausible) {
        const dt = this.time[i] - this.time[i - 1];
        const jump = Math.hypot(com[0] - this.comTrail[2 * i - 2], com[1] - this.comTrail[2 * i - 1]);
        if (!(jump <= MAX_PLAUSIBLE_SPEED * dt + bodyLength)) plausible = false;
      }
      if (!plausible) continue;
      for (let k = 0; k < n; k++) {
        const x = pts[2 * k];
        const y = pts[2 * k + 1];
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        if (x < x0) x0 = x;
        if (x > x1) x1 = x;
        if (y < y0) y0 = y;
        if (y > y1) y1 = y;
      }
    }
    if (!(x1 >= x0)) {
      x0 = -1; x1 = 1; y0 = -1; y1 = 1;
    }
    this.bounds = [x0, x1, y0, y1];
    const total = this.totalLengthOf();
    this.totalLength = total > 0 ? total : 1;
    const meanL = this.totalLength / Math.max(this.model.lengths.length, 1);
    this.linkWidth = this.model.width > 0 ? this.model.width : DEFAULT_WIDTH_RATIO * meanL;
    let fmax = 0;
    for (const c of this.contacts) {
      if (!c.fx || !c.fy) continue;
      for (let i = 0; i < F; i++) {
        const f = Math.hypot(c.fx[i], c.fy[i]);
        if (Number.isFinite(f) && f > fmax) fmax = f;
      }
    }
    this.forceMax = fmax;
    // Metres of arrow per newton: the largest force is a quarter body length.
    this.forceScale = fmax > 0 ? 0.25 * this.totalLength / fmax : 0;
  }

  // ---- DOM -------------------------------------------------------------------

  build(parent) {
    const vertical = this.model.plane === 'vertical';
    this.root = el('div', {class: 'anim', id: 'animation'});
    this.canvas = el('canvas', {class: 'anim-canvas', id: 'anim-canvas', tabindex: '0',
      'aria-label': 'Animation of the snake'});
    this.timeLabel = el('div', {class: 'anim-time', id: 'anim-time'}, '');
    this.viewLabel = el('span', {class: 'anim-view-label'},
      vertical ? 'side view (vertical plane, y up)' : 'top view (horizontal plane)');
    const stage = el('div', {class: 'anim-stage'}, this.canvas, this.timeLabel);

    this.playBtn = el('button', {type: 'button', class: 'btn-play', id: 'btn-play', title: 'Play / pause (space)',
      onclick: () => this.toggle()}, '▶ Play');
    const stepBack = el('button', {type: 'button', title: 'Previous frame (←)', onclick: () => this.step(-1)}, '◀|');
    const stepFwd = el('button', {type: 'button', title: 'Next frame (→)', onclick: () => this.step(1)}, '|▶');
    const toStart = el('button', {type: 'button', title: 'To the start (Home)', onclick: () => this.seek(this.t0)}, '|◀◀');
    this.slider = el('input', {type: 'range', class: 'scrub', id: 'scrub', min: String(this.t0), max: String(this.t1),
      step: 'any', value: String(this.t0), 'aria-label': 'Simulated time'});
    this.slider.addEventListener('input', () => {
      this.pause();
      this.seek(Number(this.slider.value));
    });
    this.speedSel = el('select', {id: 'speed', title: 'Playback speed (x real time)'},
      SPEEDS.map((s) => el('option', {value: String(s), selected: s === 1}, `${s}×`)));
    this.speedSel.addEventListener('change', () => { this.speed = Number(this.speedSel.value); });
    this.viewSel = el('select', {id: 'view-mode', title: 'Camera'},
      el('option', {value: 'fixed', selected: this.viewMode === 'fixed'}, 'fixed view'),
      el('option', {value: 'follow', selected: this.viewMode === 'follow'}, 'follow snake'));
    this.viewSel.addEventListener('change', () => this.setViewMode(this.viewSel.value));
    const check = (label, value, onchange, id) => {
      const box = el('input', {type: 'checkbox', id, checked: value});
      box.addEventListener('change', () => onchange(box.checked));
      return el('label', {class: 'check'}, box, label);
    };
    const controls = el('div', {class: 'anim-controls'},
      el('div', {class: 'row'}, toStart, stepBack, this.playBtn, stepFwd, this.slider),
      el('div', {class: 'row small'},
        el('label', null, 'speed ', this.speedSel),
        el('label', null, 'camera ', this.viewSel),
        el('button', {type: 'button', title: 'Reset zoom and pan (or double-click)', onclick: () => this.resetCamera()}, 'reset camera'),
        check('trails', true, (v) => { this.showTrails = v; this.draw(); }, 'show-trails'),
        this.contacts.length ? check('contact forces', true, (v) => { this.showForces = v; this.draw(); }, 'show-forces') : null,
        this.lines.length ? check('muscles', true, (v) => { this.showLines = v; this.draw(); }, 'show-lines') : null,
        check('loop', false, (v) => { this.loop = v; }, 'loop')));
    const legend = el('div', {class: 'anim-legend'}, this.viewLabel,
      el('span', null, el('i', {class: 'key', style: `--c:${HEAD_TRAIL}`}), 'head trail'),
      el('span', null, el('i', {class: 'key', style: `--c:${COM_TRAIL}`}), 'CoM trail'),
      el('span', null, el('i', {class: 'key dot', style: `--c:${HEAD_COLOR}`}), 'head link'),
      this.contacts.length ? el('span', null, el('i', {class: 'key', style: `--c:${FORCE_COLOR}`}), 'contact force') : null,
      this.lineLegend(),
      el('span', {class: 'hint'}, 'wheel: zoom · drag: pan · double-click: reset · space: play'));
    this.root.append(stage, controls, legend);
    parent.append(this.root);
    this.installEvents();
    window.addEventListener('resize', () => {
      this.size = null;
      this.draw();
    });
    this.updateTimeLabel();
  }

  /// Legend of the drawn lines' colour: one ramp per (what, range).
  lineLegend() {
    if (!this.lines.length) return null;
    const seen = new Map();
    for (const l of this.lines) {
      const key = `${l.label}|${l.lo}|${l.hi}`;
      if (!seen.has(key)) seen.set(key, l);
    }
    const css = `linear-gradient(to right, ${LINE_RAMP.map((c) => `rgb(${c.join(',')})`).join(', ')})`;
    return el('span', {class: 'line-legend', id: 'line-legend'}, ...[...seen.values()].map((l) =>
      el('span', {class: 'line-legend-item'}, `muscle ${l.label} `, valueLabel(l.lo, l.column),
        el('i', {class: 'key ramp', style: `background:${css}`}), valueLabel(l.hi, l.column),
        l.lo === 0 ? ' (vented to supply)' : '')));
  }

  installEvents() {
    const c = this.canvas;
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const r = c.getBoundingClientRect();
      const before = this.screenToWorld(e.clientX - r.left, e.clientY - r.top);
      this.zoom *= Math.exp(-e.deltaY * 0.0015);
      this.zoom = Math.min(Math.max(this.zoom, 0.05), 200);
      this.camera = null;
      const after = this.screenToWorld(e.clientX - r.left, e.clientY - r.top);
      this.pan[0] += before[0] - after[0];
      this.pan[1] += before[1] - after[1];
      this.draw();
    }, {passive: false});
    let drag = null;
    c.addEventListener('pointerdown', (e) => {
      c.setPointerCapture(e.pointerId);
      drag = {x: e.clientX, y: e.clientY, pan: this.pan.slice()};
    });
    c.addEventListener('pointermove', (e) => {
      if (!drag || !this.camera) return;
      const s = this.camera.scale;
      this.pan = [drag.pan[0] - (e.clientX - drag.x) / s, drag.pan[1] + (e.clientY - drag.y) / s];
      this.draw();
    });
    c.addEventListener('pointerup', () => { drag = null; });
    c.addEventListener('dblclick', () => this.resetCamera());
    document.addEventListener('keydown', (e) => {
      const tag = (e.target && e.target.tagName) || '';
      if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA' || tag === 'BUTTON') return;
      if (e.key === ' ') { e.preventDefault(); this.toggle(); }
      else if (e.key === 'ArrowRight') { e.preventDefault(); this.step(1); }
      else if (e.key === 'ArrowLeft') { e.preventDefault(); this.step(-1); }
      else if (e.key === 'Home') { this.seek(this.t0); }
      else if (e.key === 'End') { this.seek(this.t1); }
    });
  }

  // ---- playback --------------------------------------------------------------

  /// Shows time t (clamped to the run).
  seek(t) {
    this.t = Math.min(Math.max(t, this.t0), this.t1);
    if (Number(this.slider.value) !== this.t) this.slider.value = String(this.t);
    this.draw();
    this.updateTimeLabel();
    this.onTime(this.t);
  }

  step(d) {
    this.pause();
    const i = lowerIndex(this.time, this.t + 1e-12);
    const k = Math.min(Math.max(i + d, 0), this.time.length - 1);
    this.seek(d < 0 && this.time[i] < this.t - 1e-12 ? this.time[i] : this.time[k]);
  }

  play() {
    if (this.playing) return;
    if (this.t >= this.t1) this.t = this.t0;
    this.playing = true;
    this.playBtn.textContent = '⏸ Pause';
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const dt = Math.min((now - last) / 1000, 0.1);
      last = now;
      let t = this.t + dt * this.speed;
      if (t >= this.t1) {
        if (this.loop) t = this.t0;
        else {
          this.seek(this.t1);
          this.pause();
          return;
        }
      }
      this.seek(t);
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    this.playBtn.textContent = '▶ Play';
  }

  toggle() {
    if (this.playing) this.pause(); else this.play();
  }

  updateTimeLabel() {
    this.timeLabel.textContent = `t = ${this.t.toFixed(3)} s`;
    this.timeLabel.title = `of ${this.t1.toFixed(3)} s simulated`;
  }

  setViewMode(mode) {
    this.viewMode = mode;
    this.viewSel.value = mode;
    this.resetCamera();
  }

  resetCamera() {
    this.zoom = 1;
    this.pan = [0, 0];
    this.draw();
  }

  // ---- drawing ---------------------------------------------------------------

  /// Camera for the current frame: centre (world) and scale (px per metre).
  cameraFor(W, H, com) {
    let cx;
    let cy;
    let span;
    if (this.viewMode === 'follow') {
      cx = com[0];
      cy = com[1];
      span = 1.6 * this.totalLength;
      const scale = Math.min(W, H) / span;
      return {cx: cx + this.pan[0], cy: cy + this.pan[1], scale: scale * this.zoom, W, H};
    }
    const [x0, x1, y0, y1] = this.bounds;
    const margin = 0.12 * Math.max(x1 - x0, y1 - y0, 0.25 * this.totalLength);
    cx = (x0 + x1) / 2;
    cy = (y0 + y1) / 2;
    const scale = Math.min(W / (x1 - x0 + 2 * margin), H / (y1 - y0 + 2 * margin));
    return {cx: cx + this.pan[0], cy: cy + this.pan[1], scale: scale * this.zoom, W, H};
  }

  worldToScreen(x, y) {
    const c = this.camera;
    return [c.W / 2 + (x - c.cx) * c.scale, c.H / 2 - (y - c.cy) * c.scale];
  }

  screenToWorld(px, py) {
    const c = this.camera;
    if (!c) return [0, 0];
    return [c.cx + (px - c.W / 2) / c.scale, c.cy - (py - c.H / 2) / c.scale];
  }

  /// Screen box (CSS px) of the snake at time t: [x0, y0, x1, y1] (for tests).
  snakeScreenBox(t) {
    const pose = this.poseAt(t === undefined ? this.t : t);
    const pts = this.points(pose);
    let b = [Infinity, Infinity, -Infinity, -Infinity];
    const pad = Math.max(this.linkWidth * this.camera.scale / 2, 1) + 2;
    for (let k = 0; k < pts.length; k += 2) {
      const [x, y] = this.worldToScreen(pts[k], pts[k + 1]);
      b = [Math.min(b[0], x - pad), Math.min(b[1], y - pad), Math.max(b[2], x + pad), Math.max(b[3], y + pad)];
    }
    return b;
  }

  draw() {
    // The canvas size is read once and again on resize (reading it forces a layout).
    if (!this.size) {
      const rect = this.canvas.getBoundingClientRect();
      this.size = [Math.max(Math.floor(rect.width), 100), Math.max(Math.floor(rect.height), 100)];
    }
    const [W, H] = this.size;
    const dpr = window.devicePixelRatio || 1;
    if (this.canvas.width !== Math.round(W * dpr) || this.canvas.height !== Math.round(H * dpr)) {
      this.canvas.width = Math.round(W * dpr);
      this.canvas.height = Math.round(H * dpr);
    }
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const pose = this.poseAt(this.t);
    const pts = this.points(pose);
    const com = this.comAt(pose, pts);
    this.camera = this.cameraFor(W, H, com);
    const vertical = this.model.plane === 'vertical';

    ctx.fillStyle = vertical ? '#eef3f9' : '#f7f7f4';
    ctx.fillRect(0, 0, W, H);
    this.drawGrid(ctx, W, H);
    if (this.extras.terrain) this.drawTerrain(ctx);
    if (this.showTrails) this.drawTrails(ctx, pose);
    this.drawSnake(ctx, pts);
    this.drawnLines = [];
    if (this.showLines && this.lines.length) this.drawLines(ctx, pose);
    this.drawCom(ctx, com);
    if (this.showForces && this.contacts.length) this.drawContacts(ctx, pose);
    this.drawScaleBar(ctx, W, H);
    if (this.extras.current) this.drawCurrent(ctx);
    if (vertical) this.drawGravity(ctx, W);
    if (this.t > this.tValidEnd) {
      ctx.fillStyle = '#b42318';
      ctx.font = `bold 13px ${FONT_FAMILY}`;
      ctx.textAlign = 'center';
      ctx.fillText(`state not finite after t = ${this.tValidEnd.toFixed(3)} s: last finite frame shown`, W / 2, 48);
      ctx.textAlign = 'left';
    }
    if (!this.firstDrawn) {
      this.firstDrawn = true;
      if (window.snakesimReport) window.snakesimReport.firstFrameMs = performance.now();
    }
  }

  /// Metre grid with labels along the left and bottom edges.
  drawGrid(ctx, W, H) {
    const [wx0, wy1] = this.screenToWorld(0, 0);
    const [wx1, wy0] = this.screenToWorld(W, H);
    const major = makeTicks(wx0, wx1, Math.max(W / 110, 2)).step;
    const minor = major / 5;
    ctx.lineWidth = 1;
    const lines = (step, color) => {
      ctx.strokeStyle = color;
      ctx.beginPath();
      for (let k = Math.ceil(wx0 / step); k * step <= wx1; k++) {
        const [x] = this.worldToScreen(k * step, 0);
        ctx.moveTo(Math.round(x) + 0.5, 0);
        ctx.lineTo(Math.round(x) + 0.5, H);
      }
      for (let k = Math.ceil(wy0 / step); k * step <= wy1; k++) {
        const [, y] = this.worldToScreen(0, k * step);
        ctx.moveTo(0, Math.round(y) + 0.5);
        ctx.lineTo(W, Math.round(y) + 0.5);
      }
      ctx.stroke();
    };
    if (minor * this.camera.scale > 6) lines(minor, 'rgba(0,0,0,0.045)');
    lines(major, 'rgba(0,0,0,0.13)');
    ctx.fillStyle = 'rgba(0,0,0,0.5)';
    ctx.font = `10px ${FONT_FAMILY}`;
    const decimals = Math.max(0, -Math.floor(Math.log10(major) + 1e-9));
    ctx.textAlign = 'left';
    for (let k = Math.ceil(wx0 / major); k * major <= wx1; k++) {
      const [x] = this.worldToScreen(k * major, 0);
      ctx.fillText(`${(k * major).toFixed(decimals)}`, x + 2, H - 4);
    }
    for (let k = Math.ceil(wy0 / major); k * major <= wy1; k++) {
      const [, y] = this.worldToScreen(0, k * major);
      ctx.fillText(`${(k * major).toFixed(decimals)}`, 3, y - 3);
    }
  }

  drawTerrain(ctx) {
    for (const poly of this.extras.terrain) {
      if (!Array.isArray(poly) || poly.length < 2) continue;
      ctx.beginPath();
      poly.forEach((p, k) => {
        const [x, y] = this.worldToScreen(p[0], p[1]);
        if (k === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      });
      ctx.closePath();
      ctx.fillStyle = TERRAIN_FILL;
      ctx.fill();
      ctx.strokeStyle = TERRAIN_STROKE;
      ctx.lineWidth = 1.5;
      ctx.stroke();
    }
  }

  drawTrails(ctx, pose) {
    const trail = (arr, color, width, dash) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.setLineDash(dash);
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i <= pose.i; i++) {
        const x = arr[2 * i];
        const y = arr[2 * i + 1];
        if (!Number.isFinite(x) || !Number.isFinite(y)) { pen = false; continue; }
        const [sx, sy] = this.worldToScreen(x, y);
        if (pen) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy);
        pen = true;
      }
      ctx.stroke();
      ctx.setLineDash([]);
    };
    trail(this.headTrail, HEAD_TRAIL, 1.6, []);
    trail(this.comTrail, COM_TRAIL, 2, [6, 4]);
  }

  /// Links as outlined capsules, alternating colours, the head link red, dots at joints.
  drawSnake(ctx, pts) {
    const n = pts.length / 2 - 1;
    const wpx = Math.max(this.linkWidth * this.camera.scale, 3);
    ctx.lineCap = 'round';
    const screen = [];
    for (let k = 0; k <= n; k++) screen.push(this.worldToScreen(pts[2 * k], pts[2 * k + 1]));
    // Outline first (one path), then each link's fill.
    ctx.strokeStyle = OUTLINE;
    ctx.lineWidth = wpx + 2;
    ctx.beginPath();
    for (let k = 0; k < n; k++) {
      ctx.moveTo(screen[k][0], screen[k][1]);
      ctx.lineTo(screen[k + 1][0], screen[k + 1][1]);
    }
    ctx.stroke();
    ctx.lineWidth = wpx;
    for (let k = 0; k < n; k++) {
      ctx.strokeStyle = k === n - 1 ? HEAD_COLOR : LINK_COLORS[k % 2];
      ctx.beginPath();
      ctx.moveTo(screen[k][0], screen[k][1]);
      ctx.lineTo(screen[k + 1][0], screen[k + 1][1]);
      ctx.stroke();
    }
    // Joints as small dots where links are big enough to see them.
    const linkPx = this.totalLength / Math.max(n, 1) * this.camera.scale;
    if (linkPx > 10) {
      ctx.fillStyle = OUTLINE;
      const r = Math.max(Math.min(wpx * 0.22, 4), 1.2);
      for (let k = 1; k < n; k++) {
        ctx.beginPath();
        ctx.arc(screen[k][0], screen[k][1], r, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
    // Eye on the head end.
    const [hx, hy] = screen[n];
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.arc(hx, hy, Math.max(wpx * 0.22, 1.5), 0, 2 * Math.PI);
    ctx.fill();
    ctx.lineCap = 'butt';
  }

  /// The lines between links (muscles), each coloured by its value at the
  /// pose along LINE_RAMP; what was drawn is kept in this.drawnLines (screen
  /// end points in CSS px, value, colour) for tests.
  drawLines(ctx, pose) {
    const frames = this.linkFrames(pose);
    const {i, j, f} = pose;
    const wpx = Math.max(Math.min(0.3 * this.linkWidth * this.camera.scale, 6), 3);
    ctx.lineCap = 'round';
    for (const l of this.lines) {
      const world = (k, p) => {
        const [x, y, th] = frames[k];
        const c = Math.cos(th);
        const s = Math.sin(th);
        return [x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]];
      };
      const A = world(l.a, l.pa);
      const B = world(l.b, l.pb);
      if (![...A, ...B].every(Number.isFinite)) continue;
      const v = l.values ? l.values[i] + f * (l.values[j] - l.values[i]) : NaN;
      const u = l.hi > l.lo ? (v - l.lo) / (l.hi - l.lo) : 0;
      const rgb = rampColor(u);
      const [x0, y0] = this.worldToScreen(A[0], A[1]);
      const [x1, y1] = this.worldToScreen(B[0], B[1]);
      ctx.strokeStyle = LINE_OUTLINE;
      ctx.lineWidth = wpx + 2;
      ctx.beginPath();
      ctx.moveTo(x0, y0);
      ctx.lineTo(x1, y1);
      ctx.stroke();
      ctx.strokeStyle = `rgb(${rgb.join(',')})`;
      ctx.lineWidth = wpx;
      ctx.beginPath();
      ctx.moveTo(x0, y0);
      ctx.lineTo(x1, y1);
      ctx.stroke();
      this.drawnLines.push({name: l.name, column: l.column, value: v, fraction: u, rgb, width: wpx,
        screen: [x0, y0, x1, y1], world: [...A, ...B]});
    }
    ctx.lineCap = 'butt';
  }

  drawCom(ctx, com) {
    const [x, y] = this.worldToScreen(com[0], com[1]);
    if (!Number.isFinite(x) || !Number.isFinite(y)) return;
    const r = 6;
    ctx.fillStyle = '#fff';
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1.2;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    ctx.fillStyle = '#000';
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.arc(x, y, r, -Math.PI / 2, 0);
    ctx.closePath();
    ctx.fill();
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.arc(x, y, r, Math.PI / 2, Math.PI);
    ctx.closePath();
    ctx.fill();
  }

  arrow(ctx, x0, y0, x1, y1, color, width) {
    const len = Math.hypot(x1 - x0, y1 - y0);
    if (!(len > 0.5)) return;
    const ux = (x1 - x0) / len;
    const uy = (y1 - y0) / len;
    const head = Math.min(8, len * 0.45);
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.lineTo(x1 - ux * head * 0.8, y1 - uy * head * 0.8);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(x1, y1);
    ctx.lineTo(x1 - ux * head - uy * head * 0.5, y1 - uy * head + ux * head * 0.5);
    ctx.lineTo(x1 - ux * head + uy * head * 0.5, y1 - uy * head - ux * head * 0.5);
    ctx.closePath();
    ctx.fill();
  }

  drawContacts(ctx, pose) {
    const {i, j, f} = pose;
    const lerp = (a) => a[i] + f * (a[j] - a[i]);
    for (const c of this.contacts) {
      const x = lerp(c.x);
      const y = lerp(c.y);
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      const [sx, sy] = this.worldToScreen(x, y);
      ctx.fillStyle = FORCE_COLOR;
      ctx.beginPath();
      ctx.arc(sx, sy, 3, 0, 2 * Math.PI);
      ctx.fill();
      if (c.fx && c.fy && this.forceScale > 0) {
        const fx = lerp(c.fx);
        const fy = lerp(c.fy);
        if (!Number.isFinite(fx) || !Number.isFinite(fy)) continue;
        const [ex, ey] = this.worldToScreen(x + fx * this.forceScale, y + fy * this.forceScale);
        this.arrow(ctx, sx, sy, ex, ey, FORCE_COLOR, 2);
      }
    }
  }

  /// Scale bar (and the force scale when there are contacts), bottom right.
  drawScaleBar(ctx, W, H) {
    const s = this.camera.scale;
    const len = niceLength(110 / s);
    const px = len * s;
    const x1 = W - 14;
    const x0 = x1 - px;
    const y = H - 18;
    ctx.strokeStyle = '#222';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x0, y - 5);
    ctx.lineTo(x0, y);
    ctx.lineTo(x1, y);
    ctx.lineTo(x1, y - 5);
    ctx.stroke();
    ctx.fillStyle = '#222';
    ctx.font = `12px ${FONT_FAMILY}`;
    ctx.textAlign = 'center';
    ctx.fillText(lengthLabel(len), (x0 + x1) / 2, y - 6);
    if (this.contacts.length && this.forceScale > 0 && this.showForces) {
      const newtons = niceLength(90 / (this.forceScale * s));
      const fpx = newtons * this.forceScale * s;
      this.arrow(ctx, W - 14 - fpx, y - 30, W - 14, y - 30, FORCE_COLOR, 2);
      ctx.fillStyle = FORCE_COLOR;
      ctx.fillText(`${fmt(newtons, 3)} N`, W - 14 - fpx / 2, y - 36);
    }
    ctx.textAlign = 'left';
  }

  /// The current's direction and speed, top left.
  drawCurrent(ctx) {
    const v = this.extras.current;
    const speed = Math.hypot(v[0], v[1]);
    if (!(speed > 0)) return;
    const cx = 52;
    const cy = 56;
    const ux = v[0] / speed;
    const uy = -v[1] / speed;
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.fillRect(8, 8, 96, 84);
    this.arrow(ctx, cx - 28 * ux, cy - 28 * uy, cx + 28 * ux, cy + 28 * uy, '#17becf', 3);
    ctx.fillStyle = '#0b6f7a';
    ctx.font = `11px ${FONT_FAMILY}`;
    ctx.textAlign = 'center';
    ctx.fillText(`current ${fmt(speed, 3)} m/s`, cx + 4, 22);
    ctx.textAlign = 'left';
  }

  drawGravity(ctx, W) {
    const x = W - 30;
    this.arrow(ctx, x, 40, x, 78, '#555', 2);
    ctx.fillStyle = '#555';
    ctx.font = `italic 13px ${FONT_FAMILY}`;
    ctx.fillText('g', x + 6, 58);
  }
}
