// Two drawing back ends with one interface, so that the plot on screen, its
// PNG and its SVG come from the same drawing code: CanvasBackend draws on a
// 2D canvas, SvgBackend writes SVG text. Coordinates are CSS pixels, y down.
// Text is placed on its alphabetic baseline with the same offsets in both.

export const FONT_FAMILY = '"DejaVu Sans", "Bitstream Vera Sans", Helvetica, Arial, sans-serif';

let measureCtx = null;

/// Width in px of text at a size (and weight), measured on a canvas.
export function textWidth(text, size = 12, weight = 'normal') {
  if (!measureCtx) measureCtx = document.createElement('canvas').getContext('2d');
  measureCtx.font = `${weight} ${size}px ${FONT_FAMILY}`;
  return measureCtx.measureText(text).width;
}

/// Baseline shift for a vertical alignment, as a fraction of the font size.
function baselineShift(baseline, size) {
  switch (baseline) {
    case 'top': return 0.8 * size;
    case 'middle': return 0.36 * size;
    case 'bottom': return -0.22 * size;
    default: return 0;
  }
}

export class CanvasBackend {
  /// ctx: a 2D context already scaled to CSS pixels.
  constructor(ctx) {
    this.ctx = ctx;
  }

  applyStroke(s) {
    const ctx = this.ctx;
    ctx.strokeStyle = s.color || '#000';
    ctx.lineWidth = s.width || 1;
    ctx.setLineDash(s.dash || []);
    ctx.lineJoin = s.join || 'round';
    ctx.lineCap = s.cap || 'butt';
    ctx.globalAlpha = s.alpha === undefined ? 1 : s.alpha;
  }

  rect(x, y, w, h, s) {
    const ctx = this.ctx;
    ctx.globalAlpha = s.alpha === undefined ? 1 : s.alpha;
    if (s.fill) {
      ctx.fillStyle = s.fill;
      ctx.fillRect(x, y, w, h);
    }
    if (s.stroke) {
      this.applyStroke({...s, color: s.stroke});
      ctx.strokeRect(x, y, w, h);
    }
    ctx.globalAlpha = 1;
  }

  line(x1, y1, x2, y2, s) {
    const ctx = this.ctx;
    this.applyStroke(s);
    ctx.beginPath();
    ctx.moveTo(x1, y1);
    ctx.lineTo(x2, y2);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }

  /// Polyline through (xs[i], ys[i]), i < n; a NaN breaks the line.
  polyline(xs, ys, n, s) {
    const ctx = this.ctx;
    this.applyStroke(s);
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i < n; i++) {
      const x = xs[i];
      const y = ys[i];
      if (x !== x || y !== y) {
        pen = false;
        continue;
      }
      if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
      pen = true;
    }
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }

  /// Closed polygon from flat [x0, y0, x1, y1, ...].
  polygon(pts, s) {
    const ctx = this.ctx;
    ctx.beginPath();
    for (let i = 0; i < pts.length; i += 2) {
      if (i === 0) ctx.moveTo(pts[i], pts[i + 1]); else ctx.lineTo(pts[i], pts[i + 1]);
    }
    ctx.closePath();
    ctx.globalAlpha = s.alpha === undefined ? 1 : s.alpha;
    if (s.fill) {
      ctx.fillStyle = s.fill;
      ctx.fill();
    }
    if (s.stroke) {
      this.applyStroke({...s, color: s.stroke});
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
  }

  circle(x, y, r, s) {
    const ctx = this.ctx;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.globalAlpha = s.alpha === undefined ? 1 : s.alpha;
    if (s.fill) {
      ctx.fillStyle = s.fill;
      ctx.fill();
    }
    if (s.stroke) {
      this.applyStroke({...s, color: s.stroke});
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
  }

  text(str, x, y, s) {
    const ctx = this.ctx;
    const size = s.size || 12;
    ctx.save();
    ctx.font = `${s.weight || 'normal'} ${size}px ${FONT_FAMILY}`;
    ctx.fillStyle = s.color || '#000';
    ctx.textAlign = s.align || 'left';
    ctx.textBaseline = 'alphabetic';
    ctx.translate(x, y);
    if (s.rotate) ctx.rotate(s.rotate);
    ctx.fillText(str, 0, baselineShift(s.baseline, size));
    ctx.restore();
  }

  clip(x, y, w, h) {
    this.ctx.save();
    this.ctx.beginPath();
    this.ctx.rect(x, y, w, h);
    this.ctx.clip();
  }

  unclip() {
    this.ctx.restore();
  }

  beginGroup() {}
  endGroup() {}
}

function esc(text) {
  return String(text).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
}

function num(v) {
  return Number.isFinite(v) ? String(Math.round(v * 100) / 100) : '0';
}

function strokeAttrs(s, color) {
  let a = ` stroke="${esc(color || s.color || '#000')}" stroke-width="${num(s.width || 1)}"`;
  if (s.dash && s.dash.length) a += ` stroke-dasharray="${s.dash.map(num).join(' ')}"`;
  if (s.alpha !== undefined && s.alpha !== 1) a += ` stroke-opacity="${s.alpha}"`;
  return a;
}

export class SvgBackend {
  constructor(width, height) {
    this.width = width;
    this.height = height;
    this.parts = [];
    this.clips = 0;
  }

  rect(x, y, w, h, s) {
    let a = `<rect x="${num(x)}" y="${num(y)}" width="${num(w)}" height="${num(h)}" fill="${esc(s.fill || 'none')}"`;
    if (s.alpha !== undefined && s.alpha !== 1) a += ` fill-opacity="${s.alpha}"`;
    if (s.stroke) a += strokeAttrs(s, s.stroke);
    this.parts.push(a + '/>');
  }

  line(x1, y1, x2, y2, s) {
    this.parts.push(`<line x1="${num(x1)}" y1="${num(y1)}" x2="${num(x2)}" y2="${num(y2)}"${strokeAttrs(s)}/>`);
  }

  polyline(xs, ys, n, s) {
    let d = '';
    let pen = false;
    for (let i = 0; i < n; i++) {
      const x = xs[i];
      const y = ys[i];
      if (x !== x || y !== y) {
        pen = false;
        continue;
      }
      d += (pen ? 'L' : 'M') + num(x) + ' ' + num(y);
      pen = true;
    }
    const cls = s.cls ? ` class="${esc(s.cls)}"` : '';
    const label = s.label !== undefined ? ` data-label="${esc(s.label)}"` : '';
    this.parts.push(`<path${cls}${label} d="${d}" fill="none"${strokeAttrs(s)} stroke-linejoin="round"/>`);
  }

  polygon(pts, s) {
    const p = [];
    for (let i = 0; i < pts.length; i += 2) p.push(`${num(pts[i])},${num(pts[i + 1])}`);
    let a = `<polygon points="${p.join(' ')}" fill="${esc(s.fill || 'none')}"`;
    if (s.alpha !== undefined && s.alpha !== 1) a += ` fill-opacity="${s.alpha}"`;
    if (s.stroke) a += strokeAttrs(s, s.stroke);
    this.parts.push(a + '/>');
  }

  circle(x, y, r, s) {
    let a = `<circle cx="${num(x)}" cy="${num(y)}" r="${num(r)}" fill="${esc(s.fill || 'none')}"`;
    if (s.stroke) a += strokeAttrs(s, s.stroke);
    this.parts.push(a + '/>');
  }

  text(str, x, y, s) {
    const size = s.size || 12;
    const anchor = s.align === 'center' ? 'middle' : s.align === 'right' ? 'end' : 'start';
    const rot = s.rotate ? ` transform="translate(${num(x)} ${num(y)}) rotate(${num(s.rotate * 180 / Math.PI)})"` : '';
    const px = s.rotate ? 0 : x;
    const py = (s.rotate ? 0 : y) + baselineShift(s.baseline, size);
    const weight = s.weight && s.weight !== 'normal' ? ` font-weight="${esc(s.weight)}"` : '';
    this.parts.push(`<text x="${num(px)}" y="${num(py)}"${rot} font-size="${size}" fill="${esc(s.color || '#000')}" text-anchor="${anchor}"${weight}>${esc(str)}</text>`);
  }

  clip(x, y, w, h) {
    const id = `clip${++this.clips}`;
    this.parts.push(`<clipPath id="${id}"><rect x="${num(x)}" y="${num(y)}" width="${num(w)}" height="${num(h)}"/></clipPath><g clip-path="url(#${id})">`);
  }

  unclip() {
    this.parts.push('</g>');
  }

  beginGroup(cls) {
    this.parts.push(`<g class="${esc(cls)}">`);
  }

  endGroup() {
    this.parts.push('</g>');
  }

  toString() {
    return `<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="${this.width}" height="${this.height}" viewBox="0 0 ${this.width} ${this.height}" font-family='${FONT_FAMILY}'>\n${this.parts.join('\n')}\n</svg>\n`;
  }
}
