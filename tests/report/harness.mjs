// Shared pieces of the report browser tests: headless Chromium (Debian's, via
// playwright-core) with bounded start-up and clean-up, a page opened with every
// request, console error and page error recorded, a strict PNG decoder, the
// snakesim binary run with a time limit, and a tiny check/report helper.

import {spawnSync} from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {pathToFileURL} from 'node:url';
import zlib from 'node:zlib';
import {createRequire} from 'node:module';

const here = path.dirname(new URL(import.meta.url).pathname);
export const repoRoot = path.resolve(here, '..', '..');
// playwright-core lives in report/node_modules (installed by `npm ci` there).
const require = createRequire(path.join(repoRoot, 'report', 'package.json'));

/// Launch flags for this closed network (no sandbox as root, no background traffic).
export const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const CHROMIUM = process.env.SNAKESIM_CHROMIUM || '/usr/bin/chromium';
const LAUNCH_TIMEOUT_MS = 60000;

/// Checks with a running count; a failed check is reported and fails the test.
export class Checks {
  constructor(name) {
    this.name = name;
    this.passed = 0;
    this.failed = 0;
  }
  ok(cond, what, detail = '') {
    if (cond) {
      this.passed++;
      console.log(`  ok   ${what}`);
    } else {
      this.failed++;
      console.log(`  FAIL ${what}${detail ? `: ${detail}` : ''}`);
    }
    return cond;
  }
  /// Prints the closing line and exits with the status.
  finish() {
    console.log(`${this.name}: ${this.passed} passed, ${this.failed} failed`);
    process.exit(this.failed ? 1 : 0);
  }
}

/// Kills the whole test after `seconds` (so a hung browser never hangs ctest).
export function watchdog(seconds, cleanup) {
  const timer = setTimeout(async () => {
    console.log(`FAIL watchdog: test still running after ${seconds} s`);
    try { await cleanup(); } catch { /* exiting anyway */ }
    process.exit(2);
  }, seconds * 1000);
  timer.unref();
}

/// Starts Chromium with a new empty profile; returns {context, close}.
export async function launchBrowser() {
  const {chromium} = require('playwright-core');
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'snakesim-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_FLAGS,
    timeout: LAUNCH_TIMEOUT_MS,
    acceptDownloads: true,
    viewport: {width: 1400, height: 1000},
    deviceScaleFactor: 1,
  });
  context.setDefaultTimeout(30000);
  let closed = false;
  const close = async () => {
    if (closed) return;
    closed = true;
    try {
      await Promise.race([context.close(), new Promise((r) => setTimeout(r, 10000))]);
    } finally {
      fs.rmSync(profile, {recursive: true, force: true});
    }
  };
  process.on('exit', () => fs.rmSync(profile, {recursive: true, force: true}));
  return {context, close};
}

/// Opens a report file; returns {page, requests, errors, loadMs} where
/// requests are all URLs other than the file itself and data: URLs, and
/// errors are console errors and uncaught page errors. Waits until the page
/// says it is ready (all plots drawn).
export async function openReport(context, file) {
  const page = await context.newPage();
  const url = pathToFileURL(path.resolve(file)).href;
  const requests = [];
  const errors = [];
  page.on('request', (r) => {
    const u = r.url();
    if (u !== url && !u.startsWith('data:')) requests.push(u);
  });
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  const t0 = Date.now();
  await page.goto(url, {waitUntil: 'load'});
  await page.waitForFunction(() => window.snakesimReport && window.snakesimReport.ready === true, null, {timeout: 60000});
  const loadMs = Date.now() - t0;
  return {page, requests, errors, loadMs, url};
}

/// Decodes a PNG strictly (signature, chunk CRCs, IHDR, zlib stream, row
/// filters); returns {width, height, colorType, bitDepth, pixels} (8-bit
/// truecolour with or without alpha only, which is what canvases write).
export function decodePng(buf) {
  const sig = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  if (buf.length < 8 || !buf.subarray(0, 8).equals(sig)) throw new Error('no PNG signature');
  let pos = 8;
  let ihdr = null;
  const idat = [];
  let ended = false;
  while (pos + 12 <= buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('latin1', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    const crc = buf.readUInt32BE(pos + 8 + len);
    if (zlib.crc32 && zlib.crc32(buf.subarray(pos + 4, pos + 8 + len)) !== crc) throw new Error(`bad CRC in ${type}`);
    if (type === 'IHDR') ihdr = {width: data.readUInt32BE(0), height: data.readUInt32BE(4), bitDepth: data[8], colorType: data[9], interlace: data[12]};
    else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') {
      ended = true;
      break;
    }
    pos += 12 + len;
  }
  if (!ihdr) throw new Error('no IHDR');
  if (!ended) throw new Error('no IEND');
  if (ihdr.width === 0 || ihdr.height === 0) throw new Error('zero size');
  const channels = {2: 3, 6: 4}[ihdr.colorType];
  if (!channels || ihdr.bitDepth !== 8 || ihdr.interlace !== 0) throw new Error(`unexpected format ${JSON.stringify(ihdr)}`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = ihdr.width * channels;
  if (raw.length !== ihdr.height * (stride + 1)) throw new Error(`pixel data of ${raw.length} bytes, expected ${ihdr.height * (stride + 1)}`);
  // Undo the row filters (so a corrupt stream is caught here too).
  const pixels = Buffer.alloc(ihdr.height * stride);
  for (let y = 0; y < ihdr.height; y++) {
    const filter = raw[y * (stride + 1)];
    const row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = pixels.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? pixels.subarray((y - 1) * stride, y * stride) : Buffer.alloc(stride);
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? out[x - channels] : 0;
      const b = prev[x];
      const c = x >= channels ? prev[x - channels] : 0;
      let v;
      switch (filter) {
        case 0: v = row[x]; break;
        case 1: v = row[x] + a; break;
        case 2: v = row[x] + b; break;
        case 3: v = row[x] + ((a + b) >> 1); break;
        case 4: {
          const p = a + b - c;
          const pa = Math.abs(p - a);
          const pb = Math.abs(p - b);
          const pc = Math.abs(p - c);
          v = row[x] + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
          break;
        }
        default: throw new Error(`bad filter ${filter} in row ${y}`);
      }
      out[x] = v & 255;
    }
  }
  return {...ihdr, channels, pixels};
}

/// Runs the snakesim binary; throws with its output when it fails
/// (unless allowFail); returns {status, stdout, stderr}.
export function runSnakesim(binary, args, {allowFail = false, timeoutS = 600} = {}) {
  let r = null;
  // A binary being relinked by a build running beside the tests cannot be
  // started for a moment: try again a few times.
  for (let attempt = 0; attempt < 5; attempt++) {
    r = spawnSync(binary, args, {cwd: repoRoot, encoding: 'utf8', timeout: timeoutS * 1000, maxBuffer: 64 << 20});
    if (!r.error || !['EACCES', 'ETXTBSY'].includes(r.error.code)) break;
    spawnSync('sleep', ['3']);
  }
  const cmd = `snakesim ${args.join(' ')}`;
  console.log(`  $ ${cmd}  -> exit ${r.status}${r.error ? ` (${r.error.message})` : ''}`);
  if (r.error) throw new Error(`${cmd}: ${r.error.message}`);
  if (r.status !== 0 && !allowFail) throw new Error(`${cmd} exited ${r.status}\n${r.stdout}\n${r.stderr}`);
  return r;
}

/// Header, first and last row of a CSV, cheaply for big files.
export function csvHeadTail(file) {
  const fd = fs.openSync(file, 'r');
  const size = fs.fstatSync(fd).size;
  const head = Buffer.alloc(Math.min(size, 1 << 16));
  fs.readSync(fd, head, 0, head.length, 0);
  const tailLen = Math.min(size, 1 << 16);
  const tail = Buffer.alloc(tailLen);
  fs.readSync(fd, tail, 0, tailLen, size - tailLen);
  fs.closeSync(fd);
  const headLines = head.toString('utf8').split('\n').map((l) => l.replace(/\r$/, ''));
  const header = headLines[0].split(',');
  const first = headLines.length > 2 || (headLines.length === 2 && size <= head.length) ? (headLines[1] || '').split(',') : null;
  const lines = tail.toString('utf8').split('\n').map((l) => l.replace(/\r$/, '')).filter((l) => l.length);
  const last = lines[lines.length - 1].split(',');
  return {header, first, last};
}

/// Parses a small CSV into {header, rows} of strings.
export function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n').map((l) => l.replace(/\r$/, '')).filter((l) => l.length);
  return {header: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(','))};
}

/// The screenshot folder (made if missing).
export function screenshotDir(dir) {
  fs.mkdirSync(dir, {recursive: true});
  return dir;
}

/// The command line of a report test: `OWN... -- SNAKESIM_ARGS...`, where OWN
/// holds --snakesim BIN --work DIR --shots DIR --name NAME and the test's own
/// flags (read with get / has).
export function testArgs(argv, defaultName) {
  const sep = argv.indexOf('--');
  const own = sep >= 0 ? argv.slice(0, sep) : argv;
  const get = (k) => (own.includes(k) ? own[own.indexOf(k) + 1] : null);
  return {snakesim: get('--snakesim'), work: get('--work'), shots: get('--shots'), name: get('--name') || defaultName,
    args: sep >= 0 ? argv.slice(sep + 1) : [], get, has: (k) => own.includes(k)};
}

/// Runs one report test: a watchdog of `timeoutS`, a fresh WORK/NAME folder
/// and the screenshot folder, then `body({c, out, shots, openBrowser})`. An
/// exception fails the test ("ran to the end"); the browser is always closed
/// and the process exits with the checks' status.
export async function reportTest(opt, timeoutS, body) {
  const c = new Checks(`report ${opt.name}`);
  let browser = null;
  watchdog(timeoutS, async () => browser && browser.close());
  try {
    const out = path.join(opt.work, opt.name);
    fs.rmSync(out, {recursive: true, force: true});
    fs.mkdirSync(opt.work, {recursive: true});
    const shots = screenshotDir(opt.shots);
    const openBrowser = async () => {
      browser = await launchBrowser();
      return browser;
    };
    await body({c, out, shots, openBrowser});
  } catch (err) {
    c.ok(false, `${opt.name}: test ran to the end`, err && err.stack);
  } finally {
    if (browser) await browser.close();
  }
  c.finish();
}

/// Clicks the save-PNG button `selector`, keeps the download as
/// SHOTS/NAME_saved_plot.png and checks it decodes as a PNG.
export async function checkSavedPng(page, selector, shots, name, c) {
  await page.locator(selector).scrollIntoViewIfNeeded();
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  const bytes = fs.readFileSync(await dl.path());
  fs.writeFileSync(path.join(shots, `${name}_saved_plot.png`), bytes);
  try {
    const img = decodePng(bytes);
    c.ok(img.width > 0 && img.height > 0, `${name}: saved PNG is a valid image`, `${img.width}x${img.height}`);
  } catch (err) {
    c.ok(false, `${name}: saved PNG is a valid image`, err.message);
  }
}

/// A full-page screenshot SHOTS/NAME_page.png, the check that no console
/// error came while interacting, and the page closed.
export async function finishPage(page, errors, shots, name, c) {
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({path: path.join(shots, `${name}_page.png`), fullPage: true});
  c.ok(errors.length === 0, `${name}: still no console errors after interacting`, errors.join(' | '));
  await page.close();
}
