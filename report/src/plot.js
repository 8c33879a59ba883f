// Plots in the style of matplotlib: axes with ticks and units, grid, legend,
// drag to zoom, double-click to reset, shift-drag to pan, a time cursor
// shared with the animation, and PNG / SVG export drawn by the same code.
//
// A plot is one of
//   kind 'line'    : series y(x) over a sorted x (time plots, sweep lines)
//   kind 'xy'      : paths y(x) with equal axis scales (the CoM path)
//   kind 'heatmap' : a grid of values over two categorical axes

import {CanvasBackend, SvgBackend, textWidth} from './backend.js';
import {downloadDataUrl, el, fmt, lowerIndex, nearestIndex, slug, textDataUrl} from './util.js';

const TICK_SIZE = 11;
const LABEL_SIZE = 12.5;
const TITLE_SIZE = 14;
const EXPORT_WIDTH = 900;
const EXPORT_HEIGHT = 520;
const EXPORT_PNG_SCALE = 2;
const EXPORT_LEGEND_MAX = 24;
const GRID_COLOR = '#e3e3e3';
const AXIS_COLOR = '#222';

/// Viridis at 9 stops (matplotlib's default colour map).
const VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];

/// Viridis colour at u in [0, 1].
export function viridis(u) {
  if (!Number.isFinite(u)) return '#bbbbbb';
  const x = Math.min(Math.max(u, 0), 1) * (VIRIDIS.length - 1);
  const i = Math.min(Math.floor(x), VIRIDIS.length - 2);
  const f = x - i;
  const c = VIRIDIS[i].map((a, k) => Math.round(a + f * (VIRIDIS[i + 1][k] - a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

/// Tick step near range/target from the 1-2-5 sequence.
function niceStep(range, target) {
  const raw = range / Math.max(target, 1);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/// Ticks covering [lo, hi], about `target` of them.
export function makeTicks(lo, hi, target) {
  if (!(hi > lo)) return {values: [lo], step: 1};
  const step = niceStep(hi - lo, target);
  const values = [];
  const first = Math.ceil(lo / step - 1e-9);
  for (let k = first; k * step <= hi + step * 1e-9 && values.length < 200; k++) values.push(k * step);
  return {values, step};
}

/// Tick label with as many decimals as the step needs; minus as in matplotlib.
export function tickLabel(v, step) {
  const a = Math.abs(v);
  let text;
  if (a !== 0 && (a >= 1e6 || step < 1e-5)) {
    text = v.toExponential(2).replace(/\.?0+e/, 'e');
  } else {
    const decimals = Math.min(Math.max(0, -Math.floor(Math.log10(step) + 1e-9)), 10);
    text = (Math.abs(v) < step * 1e-6 ? 0 : v).toFixed(decimals);
  }
  return text.replace(/^-/, '\u2212');
}

/// Keeps the time axes of linked plots (matplotlib's sharex) together.
export class AxisLink {
  constructor() {
    this.plots = [];
    this.enabled = true;
  }
  add(plot) {
    this.plots.push(plot);
  }
  /// Sends a new x range (null: full) from one plot to the others.
  broadcast(from, range) {
    if (!this.enabled) return;
    for (const p of this.plots) if (p !== from) p.setXRange(range, false);
  }
}

export class Plot {
  /// spec: {id, title, subtitle, kind, xLabel, yLabel, series: [{label, x, y,
  /// t?, color, width?, dash?, visible?, points?}], markers: [{x, y, label,
  /// symbol, color}], xTicks: [{v, label}], equalAspect, timeCursor,
  /// onSeek(t), link: AxisLink, heat: {xLabels, yLabels, z, zLabel, best}}
  constructor(parent, spec) {
    this.spec = spec;
    this.kind = spec.kind || 'line';
    this.series = (spec.series || []).map((s) => ({...s, visible: s.visible !== false}));
    this.xRange = null;
    this.yRange = null;
    this.cursorT = null;
    this.hoverPx = null;
    this.drag = null;
    this.layout = null;
    this.height = spec.height || 300;

    // Card: header (title, buttons), canvas and overlay, legend.
    this.root = el('section', {class: 'plot-card', id: spec.id, 'data-kind': this.kind,
      'data-series-count': String(this.series.length)});
    const buttons = el('div', {class: 'plot-buttons'},
      el('button', {type: 'button', class: 'btn-reset', title: 'Reset zoom (or double-click the plot)', onclick: () => this.resetZoom()}, 'Reset'),
      el('button', {type: 'button', class: 'btn-png', title: 'Save as PNG', onclick: () => this.savePng()}, 'PNG'),
      el('button', {type: 'button', class: 'btn-svg', title: 'Save as SVG', onclick: () => this.saveSvg()}, 'SVG'));
    this.root.append(el('header', {class: 'plot-head'},
      el('div', null, el('h3', {class: 'plot-title'}, spec.title), spec.subtitle ? el('div', {class: 'plot-subtitle'}, spec.subtitle) : null),
      buttons));
    this.stack = el('div', {class: 'plot-stack', style: `height:${this.height}px`});
    this.canvas = el('canvas', {class: 'plot-canvas'});
    this.overlay = el('canvas', {class: 'plot-overlay'});
    this.stack.append(this.canvas, this.overlay);
    this.root.append(this.stack);
    this.legend = this.buildLegend();
    if (this.legend) this.root.append(this.legend);
    parent.append(this.root);

    this.installEvents();
    if (spec.link) spec.link.add(this);
  }

  /// Number of series (visible or not).
  seriesCount() {
    return this.series.length;
  }

  // ---- legend --------------------------------------------------------------

  buildLegend() {
    if (this.kind === 'heatmap' || this.series.length === 0) return null;
    const box = el('div', {class: 'legend'});
    this.legendValues = [];
    if (this.series.length > 6) {
      box.append(el('span', {class: 'legend-tools'},
        el('button', {type: 'button', onclick: () => this.setAllVisible(true)}, 'all'),
        el('button', {type: 'button', onclick: () => this.setAllVisible(false)}, 'none')));
    }
    this.legendItems = this.series.map((s, i) => {
      const swatch = el('span', {class: 'swatch' + (s.dash ? ' dashed' : ''), style: `--c:${s.color}`});
      const value = el('span', {class: 'legend-value'});
      this.legendValues.push(value);
      const item = el('span', {class: 'legend-item' + (s.visible ? '' : ' off'), 'data-index': String(i),
        title: 'Click to show or hide', onclick: () => this.toggle(i)}, swatch, el('span', {class: 'legend-label'}, s.label), value);
      box.append(item);
      return item;
    });
    return box;
  }

  toggle(i) {
    this.series[i].visible = !this.series[i].visible;
    this.legendItems[i].classList.toggle('off', !this.series[i].visible);
    this.redraw();
  }

  setAllVisible(v) {
    this.series.forEach((s, i) => {
      s.visible = v;
      this.legendItems[i].classList.toggle('off', !v);
    });
    this.redraw();
  }

  // ---- ranges ----------------------------------------------------------------

  dataXRange() {
    if (this.spec.xDomain) return this.spec.xDomain.slice();
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of this.series) {
      for (let i = 0; i < s.x.length; i++) {
        const v = s.x[i];
        if (!Number.isFinite(v)) continue;  // past float32 (a diverged run): not drawn
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    if (!(hi >= lo)) return [0, 1];
    if (hi === lo) return [lo - 0.5, hi + 0.5];
    if (this.kind !== 'line' || this.spec.xMargin) {
      const m = (hi - lo) * 0.05;
      return [lo - m, hi + m];
    }
    return [lo, hi];
  }

  /// y range of the visible series over x in [x0, x1] (5 % margins).
  dataYRange(x0, x1) {
    let lo = Infinity;
    let hi = -Infinity;
    const scan = (s) => {
      const xs = s.x;
      const ys = s.y;
      let i0 = 0;
      let i1 = xs.length - 1;
      if (this.kind === 'line') {
        i0 = Math.max(lowerIndex(xs, x0), 0);
        i1 = Math.min(lowerIndex(xs, x1) + 1, xs.length - 1);
      }
      for (let i = i0; i <= i1; i++) {
        const v = ys[i];
        if (!Number.isFinite(v)) continue;  // past float32 (a diverged run): not drawn
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    };
    for (const s of this.series) if (s.visible) scan(s);
    for (const m of this.spec.markers || []) {
      if (Number.isFinite(m.y) && m.x >= x0 && m.x <= x1) {
        lo = Math.min(lo, m.y);
        hi = Math.max(hi, m.y);
      }
    }
    if (this.spec.yInclude) for (const v of this.spec.yInclude) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
    if (!(hi >= lo)) return [0, 1];
    if (hi === lo) {
      const d = Math.abs(hi) > 0 ? Math.abs(hi) * 0.1 : 1;
      return [lo - d, hi + d];
    }
    const m = (hi - lo) * 0.05;
    return [lo - m, hi + m];
  }

  /// Sets the x range (null: all); linked plots follow when `share`.
  setXRange(range, share = true) {
    this.xRange = range ? range.slice() : null;
    if (!range) this.yRange = null;
    this.redraw();
    if (share && this.spec.link) this.spec.link.broadcast(this, range);
  }

  resetZoom() {
    this.yRange = null;
    this.setXRange(null, true);
  }

  // ---- layout ----------------------------------------------------------------

  /// Plot area and ranges for a W x H drawing (export adds title and legend).
  computeLayout(W, H, exporting) {
    const top = (exporting ? 34 + (this.spec.subtitle ? 16 : 0) : 10);
    const bottom = 44;
    let right = 14;
    let legendW = 0;
    if (exporting && this.kind !== 'heatmap') {
      const shown = this.series.filter((s) => s.visible).slice(0, EXPORT_LEGEND_MAX);
      legendW = Math.min(Math.max(...shown.map((s) => textWidth(s.label, TICK_SIZE)), 40) + 44, 280);
      right += legendW + 8;
    }
    if (this.kind === 'heatmap') right += 78;
    const plotH = Math.max(H - top - bottom, 20);

    let xr;
    let yr;
    if (this.kind === 'heatmap') {
      const h = this.spec.heat;
      xr = [-0.5, h.xLabels.length - 0.5];
      yr = [-0.5, h.yLabels.length - 0.5];
    } else {
      xr = this.xRange || this.dataXRange();
      yr = this.yRange || this.dataYRange(xr[0], xr[1]);
    }
    let yTicks = this.makeYTicks(yr, plotH);
    let left = 16 + 8 + Math.max(...yTicks.labels.map((l) => textWidth(l, TICK_SIZE)), 10) + 8;
    let plotW = Math.max(W - left - right, 20);
    if (this.kind === 'xy' && this.spec.equalAspect) {
      // Equal scales: widen the range that has fewer metres per pixel.
      const sx = (xr[1] - xr[0]) / plotW;
      const sy = (yr[1] - yr[0]) / plotH;
      if (sx > sy) {
        const c = (yr[0] + yr[1]) / 2;
        const half = sx * plotH / 2;
        yr = [c - half, c + half];
      } else {
        const c = (xr[0] + xr[1]) / 2;
        const half = sy * plotW / 2;
        xr = [c - half, c + half];
      }
      yTicks = this.makeYTicks(yr, plotH);
      left = 16 + 8 + Math.max(...yTicks.labels.map((l) => textWidth(l, TICK_SIZE)), 10) + 8;
      plotW = Math.max(W - left - right, 20);
    }
    const xTicks = this.makeXTicks(xr, plotW);
    return {W, H, left, top, plotW, plotH, xr, yr, xTicks, yTicks, legendW, exporting};
  }

  makeYTicks(yr, plotH) {
    if (this.kind === 'heatmap') {
      const labels = this.spec.heat.yLabels.map(String);
      return {values: labels.map((_, i) => i), labels};
    }
    const t = makeTicks(yr[0], yr[1], Math.max(Math.floor(plotH / 42), 2));
    return {values: t.values, labels: t.values.map((v) => tickLabel(v, t.step))};
  }

  makeXTicks(xr, plotW) {
    if (this.kind === 'heatmap') {
      const labels = this.spec.heat.xLabels.map(String);
      return {values: labels.map((_, i) => i), labels};
    }
    if (this.spec.xTicks) {
      const ticks = this.spec.xTicks.filter((t) => t.v >= xr[0] && t.v <= xr[1]);
      return {values: ticks.map((t) => t.v), labels: ticks.map((t) => t.label)};
    }
    const t = makeTicks(xr[0], xr[1], Math.max(Math.floor(plotW / 85), 2));
    return {values: t.values, labels: t.values.map((v) => tickLabel(v, t.step))};
  }

  xToPx(L, x) {
    return L.left + (x - L.xr[0]) / (L.xr[1] - L.xr[0]) * L.plotW;
  }

  yToPx(L, y) {
    return L.top + L.plotH - (y - L.yr[0]) / (L.yr[1] - L.yr[0]) * L.plotH;
  }

  pxToX(L, px) {
    return L.xr[0] + (px - L.left) / L.plotW * (L.xr[1] - L.xr[0]);
  }

  pxToY(L, py) {
    return L.yr[0] + (L.top + L.plotH - py) / L.plotH * (L.yr[1] - L.yr[0]);
  }

  // ---- drawing ---------------------------------------------------------------

  /// Draws the whole plot with back end g on a W x H area.
  render(g, L) {
    g.rect(0, 0, L.W, L.H, {fill: '#ffffff'});
    const {left, top, plotW, plotH} = L;

    // Title (exports only: on screen it is the card's heading).
    if (L.exporting) {
      g.text(this.spec.title, L.W / 2, 10, {size: TITLE_SIZE, baseline: 'top', align: 'center', weight: 'bold'});
      if (this.spec.subtitle) g.text(this.spec.subtitle.replace(/ \(click[^)]*\)$/, ''), L.W / 2, 30, {size: TICK_SIZE, baseline: 'top', align: 'center', color: '#555'});
    }

    // Grid, then data clipped to the axes.
    g.beginGroup('grid');
    if (this.kind !== 'heatmap') {
      for (const v of L.xTicks.values) {
        const x = this.xToPx(L, v);
        g.line(x, top, x, top + plotH, {color: GRID_COLOR, width: 1});
      }
      for (const v of L.yTicks.values) {
        const y = this.yToPx(L, v);
        g.line(left, y, left + plotW, y, {color: GRID_COLOR, width: 1});
      }
    }
    g.endGroup();
    g.clip(left, top, plotW, plotH);
    if (this.kind === 'heatmap') this.renderHeat(g, L);
    else this.renderSeries(g, L);
    this.renderMarkers(g, L);
    g.unclip();

    // Axes box, ticks, tick labels, axis labels.
    g.rect(left, top, plotW, plotH, {stroke: AXIS_COLOR, width: 1});
    L.xTicks.values.forEach((v, i) => {
      const x = this.xToPx(L, v);
      g.line(x, top + plotH, x, top + plotH + 4, {color: AXIS_COLOR, width: 1});
      g.text(L.xTicks.labels[i], x, top + plotH + 7, {size: TICK_SIZE, baseline: 'top', align: 'center', color: AXIS_COLOR});
    });
    L.yTicks.values.forEach((v, i) => {
      const y = this.yToPx(L, v);
      g.line(left - 4, y, left, y, {color: AXIS_COLOR, width: 1});
      g.text(L.yTicks.labels[i], left - 7, y, {size: TICK_SIZE, baseline: 'middle', align: 'right', color: AXIS_COLOR});
    });
    g.text(this.spec.xLabel || '', left + plotW / 2, L.H - 8, {size: LABEL_SIZE, align: 'center', baseline: 'bottom'});
    g.text(this.spec.yLabel || '', 14, top + plotH / 2, {size: LABEL_SIZE, align: 'center', baseline: 'middle', rotate: -Math.PI / 2});

    if (this.kind === 'heatmap') this.renderColorbar(g, L);
    if (L.exporting && this.kind !== 'heatmap') this.renderExportLegend(g, L);
  }

  /// Series as lines (x-sorted ones reduced to first/min/max/last per pixel
  /// column, which keeps every peak) and optional point markers.
  renderSeries(g, L) {
    const n = this.series.length;
    for (let k = 0; k < n; k++) {
      const s = this.series[k];
      if (!s.visible) continue;
      const pts = this.project(L, s);
      const style = {color: s.color, width: s.width || 1.5, dash: s.dash, cls: 'series', label: s.label, alpha: s.alpha};
      if (s.line !== false) g.polyline(pts.xs, pts.ys, pts.n, style);
      if (s.points) {
        for (let i = 0; i < pts.n; i++) {
          if (pts.xs[i] === pts.xs[i] && pts.ys[i] === pts.ys[i]) g.circle(pts.xs[i], pts.ys[i], 3.2, {fill: s.color});
        }
      }
    }
  }

  project(L, s) {
    const xs = s.x;
    const ys = s.y;
    let i0 = 0;
    let i1 = xs.length - 1;
    const sorted = this.kind === 'line';
    if (sorted && xs.length > 2) {
      i0 = Math.max(lowerIndex(xs, L.xr[0]) - 1, 0);
      i1 = Math.min(lowerIndex(xs, L.xr[1]) + 2, xs.length - 1);
    }
    const count = i1 - i0 + 1;
    const ax = L.plotW / (L.xr[1] - L.xr[0]);
    const ay = L.plotH / (L.yr[1] - L.yr[0]);
    const x0 = L.left - L.xr[0] * ax;
    const y0 = L.top + L.plotH + L.yr[0] * ay;
    if (!sorted || count <= 4 * L.plotW) {
      const outX = new Float32Array(Math.max(count, 0));
      const outY = new Float32Array(Math.max(count, 0));
      for (let i = 0; i < count; i++) {
        outX[i] = x0 + xs[i0 + i] * ax;
        outY[i] = y0 - ys[i0 + i] * ay;
      }
      return {xs: outX, ys: outY, n: count};
    }
    // Per pixel column: first, min, max, last (in the order they occur).
    const outX = [];
    const outY = [];
    let col = NaN;
    let first = 0;
    let last = 0;
    let lo = 0;
    let hi = 0;
    let ilo = 0;
    let ihi = 0;
    let started = false;
    const emit = () => {
      const cx = x0 + col;
      outX.push(cx, cx, cx, cx);
      if (ilo < ihi) outY.push(first, lo, hi, last); else outY.push(first, hi, lo, last);
    };
    for (let i = i0; i <= i1; i++) {
      const y = ys[i];
      if (y !== y) {
        if (started) emit();
        started = false;
        outX.push(NaN);
        outY.push(NaN);
        col = NaN;
        continue;
      }
      const px = Math.floor(xs[i] * ax);
      const py = y0 - y * ay;
      if (px !== col) {
        if (started) emit();
        col = px;
        first = last = lo = hi = py;
        ilo = ihi = i;
        started = true;
      } else {
        last = py;
        if (py < lo) { lo = py; ilo = i; }
        if (py > hi) { hi = py; ihi = i; }
      }
    }
    if (started) emit();
    return {xs: outX, ys: outY, n: outX.length};
  }

  renderMarkers(g, L) {
    for (const m of this.spec.markers || []) {
      const x = this.xToPx(L, m.x);
      const y = this.yToPx(L, m.y);
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      drawSymbol(g, m.symbol || 'circle', x, y, m.size || 6, m.color || '#000');
      if (m.label) {
        const w = textWidth(m.label, TICK_SIZE - 1);
        const right = x + 10 + w < L.left + L.plotW;
        const below = y - 14 < L.top;
        g.text(m.label, right ? x + 10 : x - 10, below ? y + 14 : y - 8,
          {size: TICK_SIZE - 1, color: m.labelColor || '#333', align: right ? 'left' : 'right'});
      }
    }
  }

  renderHeat(g, L) {
    const h = this.spec.heat;
    const [zlo, zhi] = heatRange(h.z);
    for (let j = 0; j < h.yLabels.length; j++) {
      for (let i = 0; i < h.xLabels.length; i++) {
        const v = h.z[j][i];
        const x = this.xToPx(L, i - 0.5);
        const y = this.yToPx(L, j + 0.5);
        const w = this.xToPx(L, i + 0.5) - x;
        const hh = this.yToPx(L, j - 0.5) - y;
        const u = zhi > zlo ? (v - zlo) / (zhi - zlo) : 0.5;
        g.rect(x, y, w + 0.5, hh + 0.5, {fill: v === null || !Number.isFinite(v) ? '#d0d0d0' : viridis(u)});
        if (v === null || !Number.isFinite(v)) {
          g.text('×', x + w / 2, y + hh / 2, {size: 14, align: 'center', baseline: 'middle', color: '#666'});
        } else if (w > 44 && hh > 18) {
          g.text(fmt(v, 3), x + w / 2, y + hh / 2, {size: 10.5, align: 'center', baseline: 'middle', color: u > 0.6 ? '#111' : '#fff'});
        }
      }
    }
    if (h.best) {
      const [bi, bj] = h.best;
      const x = this.xToPx(L, bi - 0.5);
      const y = this.yToPx(L, bj + 0.5);
      g.rect(x + 1.5, y + 1.5, this.xToPx(L, bi + 0.5) - x - 3, this.yToPx(L, bj - 0.5) - y - 3, {stroke: '#d62728', width: 3});
    }
  }

  renderColorbar(g, L) {
    const h = this.spec.heat;
    const [zlo, zhi] = heatRange(h.z);
    const x = L.left + L.plotW + 16;
    const w = 16;
    const steps = 64;
    for (let k = 0; k < steps; k++) {
      const y = L.top + L.plotH * (1 - (k + 1) / steps);
      g.rect(x, y, w, L.plotH / steps + 0.6, {fill: viridis((k + 0.5) / steps)});
    }
    g.rect(x, L.top, w, L.plotH, {stroke: AXIS_COLOR, width: 1});
    if (zhi > zlo) {
      const t = makeTicks(zlo, zhi, 5);
      for (const v of t.values) {
        const y = L.top + L.plotH * (1 - (v - zlo) / (zhi - zlo));
        g.line(x + w, y, x + w + 4, y, {color: AXIS_COLOR});
        g.text(tickLabel(v, t.step), x + w + 6, y, {size: TICK_SIZE - 1, baseline: 'middle'});
      }
    }
    if (h.zLabel) g.text(h.zLabel, x + w + 66, L.top + L.plotH / 2, {size: TICK_SIZE, align: 'center', baseline: 'middle', rotate: -Math.PI / 2});
  }

  renderExportLegend(g, L) {
    const shown = this.series.filter((s) => s.visible);
    if (shown.length === 0) return;
    const items = shown.slice(0, EXPORT_LEGEND_MAX);
    const x = L.left + L.plotW + 12;
    const rowH = 17;
    const boxH = rowH * items.length + 8 + (shown.length > items.length ? rowH : 0);
    g.rect(x, L.top, L.legendW, boxH, {fill: '#fff', stroke: '#ccc', width: 1});
    items.forEach((s, i) => {
      const y = L.top + 4 + rowH * i + rowH / 2;
      g.line(x + 6, y, x + 30, y, {color: s.color, width: 2, dash: s.dash});
      if (s.points) g.circle(x + 18, y, 3, {fill: s.color});
      g.text(s.label, x + 36, y, {size: TICK_SIZE, baseline: 'middle'});
    });
    if (shown.length > items.length) {
      g.text(`… and ${shown.length - items.length} more`, x + 36, L.top + 4 + rowH * items.length + rowH / 2, {size: TICK_SIZE, baseline: 'middle', color: '#555'});
    }
  }

  /// Redraws the plot on screen (and its overlay).
  redraw() {
    const rect = this.stack.getBoundingClientRect();
    const W = Math.max(Math.floor(rect.width), 50);
    const H = this.height;
    const dpr = window.devicePixelRatio || 1;
    for (const c of [this.canvas, this.overlay]) {
      if (c.width !== Math.round(W * dpr) || c.height !== Math.round(H * dpr)) {
        c.width = Math.round(W * dpr);
        c.height = Math.round(H * dpr);
      }
    }
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.layout = this.computeLayout(W, H, false);
    this.render(new CanvasBackend(ctx), this.layout);
    this.drawOverlay();
  }

  // ---- cursor and overlay ----------------------------------------------------

  /// Moves the time cursor (from the animation) to t.
  setCursor(t) {
    this.cursorT = t;
    this.drawOverlay();
  }

  /// Value of series s at x (nearest sample), for the legend and the cursor.
  valueAt(s, x) {
    const xs = s.t || s.x;
    const i = nearestIndex(xs, x);
    return i < 0 ? NaN : s.y[i];
  }

  drawOverlay() {
    const L = this.layout;
    if (!L) return;
    const dpr = window.devicePixelRatio || 1;
    const ctx = this.overlay.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.overlay.width, this.overlay.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const g = new CanvasBackend(ctx);
    g.clip(L.left, L.top, L.plotW, L.plotH);
    const hoverX = this.hoverPx !== null && this.kind === 'line' ? this.pxToX(L, this.hoverPx.x) : null;

    // The animation's time: a red line in time plots, a dot on paths.
    if (this.cursorT !== null && this.spec.timeCursor) {
      if (this.kind === 'line') {
        const x = this.xToPx(L, this.cursorT);
        const xs = Math.round(x) + 0.5;
        g.line(xs, L.top, xs, L.top + L.plotH, {color: '#d62728', width: 1.5});
        let k = 0;
        for (const s of this.series) {
          if (!s.visible || k++ > 40) continue;
          const y = this.yToPx(L, this.valueAt(s, this.cursorT));
          if (Number.isFinite(y)) g.circle(x, y, 3, {fill: s.color, stroke: '#fff', width: 1});
        }
      } else if (this.kind === 'xy') {
        for (const s of this.series) {
          if (!s.visible || !s.t) continue;
          // the nearest point that can be drawn (a diverged run ends on values past float32)
          let i = nearestIndex(s.t, this.cursorT);
          const drawable = (k) => Number.isFinite(s.x[k]) && Number.isFinite(s.y[k]);
          for (let d = 1; i >= 0 && !drawable(i) && d < s.t.length; d++) {
            if (i - d >= 0 && drawable(i - d)) i -= d;
            else if (i + d < s.t.length && drawable(i + d)) i += d;
          }
          if (i < 0 || !drawable(i)) continue;
          g.circle(this.xToPx(L, s.x[i]), this.yToPx(L, s.y[i]), 5, {fill: '#d62728', stroke: '#fff', width: 1.5});
        }
      }
    }
    if (hoverX !== null && !this.drag) {
      const x = this.hoverPx.x;
      g.line(x, L.top, x, L.top + L.plotH, {color: '#555', width: 1, dash: [3, 3]});
    }
    if (this.drag && this.drag.mode === 'zoom') {
      const d = this.drag;
      const x0 = Math.min(d.x0, d.x1);
      const w = Math.abs(d.x1 - d.x0);
      if (this.kind === 'line') g.rect(x0, L.top, w, L.plotH, {fill: 'rgba(31,119,180,0.15)', stroke: '#1f77b4'});
      else g.rect(x0, Math.min(d.y0, d.y1), w, Math.abs(d.y1 - d.y0), {fill: 'rgba(31,119,180,0.15)', stroke: '#1f77b4'});
    }
    g.unclip();
    if (this.kind === 'heatmap' && this.hoverPx) this.drawHeatTip(g, L);
    this.updateLegendValues(hoverX !== null ? hoverX : this.cursorT);
  }

  drawHeatTip(g, L) {
    const h = this.spec.heat;
    const i = Math.round(this.pxToX(L, this.hoverPx.x));
    const j = Math.round(this.pxToY(L, this.hoverPx.y));
    if (i < 0 || j < 0 || i >= h.xLabels.length || j >= h.yLabels.length) return;
    const text = `${h.xName} = ${h.xLabels[i]}, ${h.yName} = ${h.yLabels[j]}: ${fmt(h.z[j][i], 5)}`;
    const w = textWidth(text, TICK_SIZE) + 12;
    const x = Math.min(this.hoverPx.x + 10, L.W - w - 2);
    const y = Math.max(this.hoverPx.y - 26, 2);
    g.rect(x, y, w, 20, {fill: 'rgba(255,255,255,0.95)', stroke: '#888'});
    g.text(text, x + 6, y + 10, {size: TICK_SIZE, baseline: 'middle'});
  }

  updateLegendValues(x) {
    if (!this.legendValues || this.kind !== 'line' && this.kind !== 'xy') return;
    const now = performance.now();
    if (this.hoverPx === null && this.lastLegendUpdate && now - this.lastLegendUpdate < 120) return;
    this.lastLegendUpdate = now;
    this.series.forEach((s, i) => {
      let text = '';
      if (x !== null && x !== undefined && s.visible) {
        if (this.kind === 'line') text = fmt(this.valueAt(s, x), 4);
        else if (s.t) {
          const k = nearestIndex(s.t, x);
          if (k >= 0) text = `(${fmt(s.x[k], 4)}, ${fmt(s.y[k], 4)})`;
        }
      }
      if (this.legendValues[i].textContent !== text) this.legendValues[i].textContent = text;
    });
  }

  // ---- mouse -----------------------------------------------------------------

  installEvents() {
    const o = this.overlay;
    const pos = (e) => {
      const r = o.getBoundingClientRect();
      return {x: e.clientX - r.left, y: e.clientY - r.top};
    };
    o.addEventListener('pointerdown', (e) => {
      if (!this.layout || e.button !== 0) return;
      const p = pos(e);
      o.setPointerCapture(e.pointerId);
      const mode = e.shiftKey && this.kind !== 'heatmap' ? 'pan' : 'zoom';
      this.drag = {mode, x0: p.x, y0: p.y, x1: p.x, y1: p.y, xr: this.layout.xr.slice(), yr: this.layout.yr.slice()};
    });
    o.addEventListener('pointermove', (e) => {
      const p = pos(e);
      this.hoverPx = p;
      if (this.drag) {
        this.drag.x1 = p.x;
        this.drag.y1 = p.y;
        if (this.drag.mode === 'pan') {
          const L = this.layout;
          const dx = (p.x - this.drag.x0) / L.plotW * (this.drag.xr[1] - this.drag.xr[0]);
          const dy = (p.y - this.drag.y0) / L.plotH * (this.drag.yr[1] - this.drag.yr[0]);
          this.xRange = [this.drag.xr[0] - dx, this.drag.xr[1] - dx];
          if (this.kind === 'xy') this.yRange = [this.drag.yr[0] + dy, this.drag.yr[1] + dy];
          this.redraw();
          return;
        }
      }
      this.drawOverlay();
    });
    o.addEventListener('pointerup', (e) => {
      const d = this.drag;
      this.drag = null;
      if (!d || !this.layout) return;
      const L = this.layout;
      const moved = Math.abs(d.x1 - d.x0) + Math.abs(d.y1 - d.y0);
      if (d.mode === 'pan') {
        if (this.spec.link && this.kind === 'line') this.spec.link.broadcast(this, this.xRange);
        return;
      }
      if (moved < 4) {
        // A click: the animation jumps to that time.
        if (this.spec.onSeek && this.kind === 'line' && this.spec.timeCursor) this.spec.onSeek(this.pxToX(L, d.x0));
        this.drawOverlay();
        return;
      }
      if (this.kind === 'heatmap') {
        this.drawOverlay();
        return;
      }
      const xa = this.pxToX(L, Math.min(d.x0, d.x1));
      const xb = this.pxToX(L, Math.max(d.x0, d.x1));
      if (this.kind === 'xy') {
        this.yRange = [this.pxToY(L, Math.max(d.y0, d.y1)), this.pxToY(L, Math.min(d.y0, d.y1))];
        this.xRange = [xa, xb];
        this.redraw();
      } else if (Math.abs(d.x1 - d.x0) >= 4) {
        this.yRange = null;
        this.setXRange([xa, xb], true);
      }
    });
    o.addEventListener('pointerleave', () => {
      this.hoverPx = null;
      this.drawOverlay();
    });
    o.addEventListener('dblclick', () => this.resetZoom());
  }

  // ---- export ----------------------------------------------------------------

  /// The plot as SVG text (title and legend included), at the current zoom.
  toSvg() {
    const L = this.exportLayout();
    const g = new SvgBackend(EXPORT_WIDTH, EXPORT_HEIGHT);
    this.render(g, L);
    return g.toString();
  }

  /// The plot as a PNG data: URL (EXPORT_PNG_SCALE x the export size).
  toPngDataUrl() {
    const L = this.exportLayout();
    const c = document.createElement('canvas');
    c.width = EXPORT_WIDTH * EXPORT_PNG_SCALE;
    c.height = EXPORT_HEIGHT * EXPORT_PNG_SCALE;
    const ctx = c.getContext('2d');
    ctx.setTransform(EXPORT_PNG_SCALE, 0, 0, EXPORT_PNG_SCALE, 0, 0);
    this.render(new CanvasBackend(ctx), L);
    return c.toDataURL('image/png');
  }

  exportLayout() {
    // Keep the on-screen x range; y follows (equal scales are recomputed).
    const L = this.computeLayout(EXPORT_WIDTH, EXPORT_HEIGHT, true);
    return L;
  }

  savePng() {
    downloadDataUrl(`${this.filenameBase()}.png`, this.toPngDataUrl());
  }

  saveSvg() {
    downloadDataUrl(`${this.filenameBase()}.svg`, textDataUrl(this.toSvg(), 'image/svg+xml'));
  }

  filenameBase() {
    return (this.spec.filePrefix ? this.spec.filePrefix + '_' : '') + slug(this.spec.title);
  }
}

/// Min and max of a grid with nulls.
function heatRange(z) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const row of z) for (const v of row) {
    if (v === null || !Number.isFinite(v)) continue;
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  return hi >= lo ? [lo, hi] : [0, 1];
}

/// Marker symbols: circle, square, star, triangle.
export function drawSymbol(g, symbol, x, y, r, color) {
  if (symbol === 'square') {
    g.rect(x - r * 0.8, y - r * 0.8, r * 1.6, r * 1.6, {fill: color, stroke: '#fff', width: 1});
  } else if (symbol === 'star') {
    const pts = [];
    for (let k = 0; k < 10; k++) {
      const a = -Math.PI / 2 + k * Math.PI / 5;
      const rr = k % 2 === 0 ? r * 1.6 : r * 0.68;
      pts.push(x + rr * Math.cos(a), y + rr * Math.sin(a));
    }
    g.polygon(pts, {fill: color, stroke: '#000', width: 0.8});
  } else if (symbol === 'triangle') {
    g.polygon([x, y - r, x + r, y + r * 0.8, x - r, y + r * 0.8], {fill: color, stroke: '#fff', width: 1});
  } else {
    g.circle(x, y, r * 0.8, {fill: color, stroke: '#fff', width: 1});
  }
}
