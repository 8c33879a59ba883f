// Entry of the report page: reads the inlined data (JSON in
// <script id="snakesim-data">), builds the run, sweep, taguchi or search page, and exposes
// window.snakesimReport for scripting and for the browser tests.

import {buildRunPage} from './run.js';
import {buildSweepPage} from './sweep.js';
import {buildTaguchiPage} from './taguchi.js';
import {buildSearchPage} from './search.js';
import {buildConvergencePage} from './convergence.js';
import {el} from './util.js';

function start() {
  const api = {kind: null, plots: [], anim: null, ready: false, firstFrameMs: null, dataParseMs: null};
  window.snakesimReport = api;
  const root = document.getElementById('report');
  try {
    const t0 = performance.now();
    const data = JSON.parse(document.getElementById('snakesim-data').textContent);
    api.dataParseMs = performance.now() - t0;
    api.kind = data.kind;
    if (data.kind === 'sweep') buildSweepPage(root, data, api);
    else if (data.kind === 'taguchi') buildTaguchiPage(root, data, api);
    else if (data.kind === 'search') buildSearchPage(root, data, api);
    else if (data.kind === 'convergence') buildConvergencePage(root, data, api);
    else buildRunPage(root, data, api);
  } catch (err) {
    root.append(el('div', {class: 'notice-incomplete'}, `This report could not be shown: ${err && err.message}`));
    console.error(err);
  }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
