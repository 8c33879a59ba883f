// Browser test of the report of a real run of the snakesim binary.
//
//   node run_report_test.mjs --snakesim BIN --work DIR --shots DIR --name NAME
//        [--diverge] -- SNAKESIM_ARGS... [--else FALLBACK_ARGS...]
//
// Runs `snakesim SNAKESIM_ARGS --out WORK/NAME` (adding `snakesim report` when
// the arguments have no --report), opens WORK/NAME/report.html in headless
// Chromium and checks it (run_checks.mjs). With --diverge the run is expected
// to stop early ("completed": false); if that command does not give such a
// run, the test makes one from the run FALLBACK_ARGS gives by marking a copy
// not completed and cutting its trajectory short, as a diverged run leaves it.

import fs from 'node:fs';
import path from 'node:path';
import {reportTest, runSnakesim, testArgs} from './harness.mjs';
import {checkRunReport} from './run_checks.mjs';

const TEST_TIMEOUT_S = 540;

/// testArgs, with --diverge and the run after --else (FALLBACK_ARGS) split off.
function parseArgs(argv) {
  const opt = testArgs(argv, 'run');
  const elseAt = opt.args.indexOf('--else');
  const fallback = elseAt >= 0 ? opt.args.slice(elseAt + 1) : null;
  if (elseAt >= 0) opt.args = opt.args.slice(0, elseAt);
  return {...opt, diverge: opt.has('--diverge'), fallback};
}

/// Marks a copy of a completed run as diverged: summary "completed": false
/// with a failure message, trajectory cut at 60 % with a last row of NaN.
function craftDiverged(src, dst) {
  fs.rmSync(dst, {recursive: true, force: true});
  fs.mkdirSync(dst, {recursive: true});
  const lines = fs.readFileSync(path.join(src, 'trajectory.csv'), 'utf8').split('\n').filter((l) => l.length);
  const header = lines[0].split(',');
  const keep = lines.slice(0, Math.max(3, Math.floor(lines.length * 0.6)));
  const lastT = Number(keep[keep.length - 1].split(',')[0]);
  const prevT = Number(keep[keep.length - 2].split(',')[0]);
  const tBad = lastT + (lastT - prevT);
  keep.push([tBad.toPrecision(10), ...new Array(header.length - 1).fill('nan')].join(','));
  fs.writeFileSync(path.join(dst, 'trajectory.csv'), keep.join('\n') + '\n');
  const summary = JSON.parse(fs.readFileSync(path.join(src, 'summary.json'), 'utf8'));
  summary.completed = false;
  summary.failure = `state is not finite at t = ${tBad} s (made by the test from a completed run)`;
  summary.failure_time_s = tBad;
  // the rows the cut file holds (snakesim report refuses a trajectory.csv shorter than this)
  summary.trajectory_rows = keep.length - 1;
  fs.writeFileSync(path.join(dst, 'summary.json'), JSON.stringify(summary, null, 2));
}

const opt = parseArgs(process.argv.slice(2));
await reportTest(opt, TEST_TIMEOUT_S, async ({c, out, shots, openBrowser}) => {
  const args = [...opt.args, '--out', out];
  const r = runSnakesim(opt.snakesim, args, {allowFail: opt.diverge});
  let dir = out;
  if (opt.diverge) {
    const sp = path.join(out, 'summary.json');
    const summary = fs.existsSync(sp) ? JSON.parse(fs.readFileSync(sp, 'utf8')) : null;
    if (summary && summary.completed === false) {
      c.ok(r.status !== 0, `${opt.name}: a run that diverged exits non-zero`, `exit ${r.status}`);
    } else {
      if (!opt.fallback) throw new Error('the run did not diverge and no --else run was given');
      console.log(`  (the run did not leave "completed": false; making a diverged copy of a real run instead)`);
      const good = `${out}_completed`;
      fs.rmSync(good, {recursive: true, force: true});
      runSnakesim(opt.snakesim, [...opt.fallback, '--out', good]);
      dir = `${out}_crafted`;
      craftDiverged(good, dir);
    }
    if (dir !== out || !fs.existsSync(path.join(out, 'report.html'))) runSnakesim(opt.snakesim, ['report', dir]);
  } else if (!opt.args.includes('--report')) {
    runSnakesim(opt.snakesim, ['report', dir]);
  }
  const browser = await openBrowser();
  await checkRunReport(browser.context, dir, c, {name: opt.name, shots, motion: !opt.diverge});
});
