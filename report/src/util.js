// Small helpers shared by the report pages: DOM building, number formatting,
// colours, downloads (as data: URLs, so nothing but the page itself is ever
// requested), units from column names.

/// Matplotlib's default colour cycle ("tab10").
export const TAB10 = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd',
  '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];

/// Colour i of the cycle; past 10 the hue keeps turning (many joints).
export function cycleColor(i) {
  if (i < TAB10.length) return TAB10[i];
  const hue = (i * 137.508) % 360;
  return `hsl(${hue.toFixed(1)}, 62%, 42%)`;
}

/// Element with attributes and children: el('div', {class: 'x'}, 'text', child).
export function el(tag, attrs, ...children) {
  const node = document.createElement(tag);
  if (attrs) {
    for (const [key, value] of Object.entries(attrs)) {
      if (value === undefined || value === null || value === false) continue;
      if (key.startsWith('on') && typeof value === 'function') node.addEventListener(key.slice(2), value);
      else if (key === 'text') node.textContent = value;
      else node.setAttribute(key, value === true ? '' : String(value));
    }
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

/// A number with about `digits` significant digits, no trailing zeros.
export function fmt(v, digits = 4) {
  if (v === null || v === undefined || Number.isNaN(v)) return '—';
  if (typeof v !== 'number') return String(v);
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-4) return v.toExponential(Math.max(digits - 1, 0)).replace(/\.?0+e/, 'e');
  const decimals = Math.max(0, digits - 1 - Math.floor(Math.log10(a)));
  return v.toFixed(Math.min(decimals, 12)).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '');
}

/// Binary search: the last index i with xs[i] <= x (0 when x is before xs[0]).
export function lowerIndex(xs, x) {
  let lo = 0;
  let hi = xs.length - 1;
  if (hi < 0) return -1;
  if (x <= xs[0]) return 0;
  if (x >= xs[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xs[mid] <= x) lo = mid; else hi = mid;
  }
  return lo;
}

/// Index of the sample nearest to x in a sorted array.
export function nearestIndex(xs, x) {
  const i = lowerIndex(xs, x);
  if (i < 0) return -1;
  if (i + 1 < xs.length && Math.abs(xs[i + 1] - x) < Math.abs(xs[i] - x)) return i + 1;
  return i;
}

/// Bytes of a base64 string.
function base64Bytes(text) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(text);
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

/// A series from the page data as a typed array: "f32:<base64>" and
/// "f64:<base64>" (little-endian, as src/io/report.cpp packs them), or a JSON
/// array with nulls (null -> NaN).
export function toFloat(values) {
  if (typeof values === 'string') {
    const kind = values.slice(0, 4);
    const bytes = base64Bytes(values.slice(4));
    if (kind === 'f32:') return new Float32Array(bytes.buffer, bytes.byteOffset, bytes.byteLength >> 2);
    if (kind === 'f64:') return new Float64Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
    throw new Error(`unknown series encoding ${kind}`);
  }
  const out = new Float64Array(values ? values.length : 0);
  for (let i = 0; i < out.length; i++) {
    const v = values[i];
    out[i] = v === null || v === undefined ? NaN : v;
  }
  return out;
}

/// Offers a file to the user; the URL is a data: URL (no request leaves the page).
export function downloadDataUrl(filename, url) {
  const a = el('a', {href: url, download: filename, style: 'display:none'});
  document.body.append(a);
  a.click();
  a.remove();
}

/// UTF-8 text as a base64 data: URL.
export function textDataUrl(text, mime) {
  const bytes = new TextEncoder().encode(text);
  let binary = '';
  const chunk = 0x8000;
  for (let i = 0; i < bytes.length; i += chunk) binary += String.fromCharCode(...bytes.subarray(i, i + chunk));
  return `data:${mime};base64,${btoa(binary)}`;
}

/// Unit suffixes of column and metric names (docs/output_formats.md), longest first.
const UNIT_SUFFIXES = [
  ['_rad_per_s', 'rad/s'], ['_m_per_s', 'm/s'], ['_J_per_m', 'J/m'], ['_N2m2', 'N²·m²'],
  ['_rad', 'rad'], ['_Nm', 'N·m'], ['_N', 'N'], ['_W', 'W'], ['_J', 'J'], ['_kg', 'kg'],
  ['_m', 'm'], ['_s', 's'],
];

/// {label, unit} of a name such as "average_speed_m_per_s".
export function splitUnit(name) {
  for (const [suffix, unit] of UNIT_SUFFIXES) {
    if (name.endsWith(suffix) && name.length > suffix.length) {
      return {label: name.slice(0, -suffix.length).replace(/_/g, ' '), unit};
    }
  }
  return {label: name.replace(/_/g, ' '), unit: ''};
}

/// "label (unit)" for an axis.
export function axisLabel(name) {
  const {label, unit} = splitUnit(name);
  return unit ? `${label} (${unit})` : label;
}

/// Filename-safe form of a title.
export function slug(text) {
  return String(text).toLowerCase().replace(/[^a-z0-9]+/g, '_').replace(/^_+|_+$/g, '') || 'plot';
}
