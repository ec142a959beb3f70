// The report page: reads the data (data.js), then draws a replay, plots and the summary
// for one run, with play, pause, speed and a time scrubber. A campaign's runs are chosen
// from a list. window.tetherland exposes the state for the browser tests.
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { loadData } from './data.js';
import { createReplay } from './replay.js';
import { createPlots } from './plots.js';
import { renderSummary } from './summary.js';

const $ = (id) => document.getElementById(id);

function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl'));
  } catch { return false; }
}

// Shows one run; returns a function that tears it down.
function showRun(run, hook) {
  $('run-name').textContent = `— ${run.name}`;
  const replayEl = $('replay'), plotsEl = $('plots');
  replayEl.innerHTML = '';
  plotsEl.innerHTML = '';
  renderSummary($('summary'), run);
  // A diverged run says so on top; a decimated one says how much of it the page draws.
  const alert = $('alert');
  alert.hidden = !run.stop;
  alert.textContent = run.stop ? `diverged: ${run.stop.reason} (the red line in the plots marks where it stopped)` : '';
  const peaks = Object.values(run.peaks).reduce((n, p) => n + p.t.length, 0);
  $('decimation').textContent = run.decimated
    ? `Decimated for this page: ${run.length} of ${run.rowsTotal} rows (uniform frames for the replay and plots, ` +
      `plus ${peaks} peak samples, each bucket's min and max, so the plots keep every peak); trajectory.csv has all ${run.rowsTotal} rows.`
    : `All ${run.rowsTotal} rows of trajectory.csv are drawn.`;
  const replay = webglAvailable() ? createReplay(replayEl, run) : null;
  if (!replay) replayEl.innerHTML = '<p class="no-webgl">This browser has no WebGL: no 3D replay.</p>';

  const scrubber = $('scrubber'), play = $('play'), speed = $('speed'), label = $('time');
  scrubber.max = String(run.length - 1);
  let index = 0, playing = false, simTime = run.t[0], last = null, rendered = -1, frames = 0;
  const plots = createPlots(plotsEl, run, (i) => seek(i));

  function seek(i) {
    index = Math.max(0, Math.min(run.length - 1, i | 0));
    simTime = run.t[index];
    scrubber.value = String(index);
    label.textContent = `t = ${run.t[index].toFixed(2)} s`;
    replay?.setIndex(index);
    plots.setIndex(index);
  }
  function setPlaying(on) {
    playing = on;
    if (on && index >= run.length - 1) seek(0);
    play.textContent = on ? 'Pause' : 'Play';
    last = null;
  }
  play.onclick = () => setPlaying(!playing);
  scrubber.oninput = () => { setPlaying(false); seek(Number(scrubber.value)); };

  let stop = false;
  function frame(now) {
    if (stop) return;
    if (playing) {
      if (last != null) {
        simTime += ((now - last) / 1000) * Number(speed.value);
        const i = run.indexAt(simTime);
        if (i !== index) seek(i);
        simTime = Math.max(simTime, run.t[index]);
        if (index >= run.length - 1) setPlaying(false);
      }
      last = now;
    }
    if (replay) { replay.render(); rendered = index; frames++; }
    requestAnimationFrame(frame);
  }
  seek(0);
  requestAnimationFrame(frame);

  // Getters stay live: copy property descriptors, not values.
  Object.defineProperties(hook, Object.getOwnPropertyDescriptors({
    run, seek, setPlaying,
    get index() { return index; },
    get renderedIndex() { return rendered; },
    get frames() { return frames; },
    get playing() { return playing; },
    canvas: replay?.canvas ?? null,
    replayInfo: replay?.info ?? null,
    plots: plots.charts,
  }));
  return () => { stop = true; };
}

function main() {
  const hook = {};
  Object.defineProperty(hook, 'ready', { value: false, writable: true, configurable: true });
  window.tetherland = hook;
  const data = loadData();
  let teardown = showRun(data.runs[0], hook);
  if (data.runs.length > 1) {
    const sel = $('run-select');
    sel.hidden = false;
    sel.innerHTML = data.runs.map((r, i) => `<option value="${i}">${r.name}</option>`).join('');
    sel.onchange = () => { teardown(); teardown = showRun(data.runs[Number(sel.value)], hook); };
  }
  hook.ready = true;
}

try {
  main();
} catch (e) {
  document.body.insertAdjacentHTML('afterbegin', `<p style="color:#c62828;padding:1em">report: ${e.message}</p>`);
  window.tetherland = { ready: false, error: String(e.message) };
  throw e;
}
