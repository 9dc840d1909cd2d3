// The designer page: wires the editor state, the 3-D view, the panel and the server together.
// After every change of the configuration it asks /api/evaluate and redraws from the answer.

import * as api from './api.js';
import { Editor } from './editor.js';
import { fmt, renderPanel } from './panel.js';
import { View } from './scene.js';

const $ = (id) => document.getElementById(id);
const editor = new Editor();
let lastEval = null; // answer for editor.config
let lastValid = null; // the latest valid answer (its inradius draws invalid vehicles)
let evaluated = null; // the configuration object lastEval answers
let seq = 0; // evaluation requests sent; answers to older ones are dropped
let pending = 0;
let fitNext = true;
let job = null; // running optimisation {id, events}
let jobResult = null;

const view = new View($('view'), (pick) => {
  if (!pick) return editor.select(null);
  if (pick.kind === 'module') editor.select(pick.index);
  else if (pick.kind === 'ghost') addAt(pick.site);
  else if (pick.kind === 'rotor' && editor.selected !== null) setRotor(pick.rotor);
});

function directionVector(k) {
  return lastEval.rotor_directions[k].rotor;
}

/** A new module at a free site: the most upright feasible rotor, the spin that balances CW/CCW. */
function addAt(site) {
  const dirs = lastEval.rotor_directions;
  const choices = site.rotors.length ? site.rotors : [0];
  const k = choices.reduce((best, r) => (dirs[r].tilt_deg < dirs[best].tilt_deg ? r : best), choices[0]);
  const cw = editor.config.modules.filter((m) => m.spin === 'cw').length;
  const spin = cw <= editor.config.modules.length - cw ? 'cw' : 'ccw';
  editor.addModule(site.lattice, directionVector(k), spin);
}

function setRotor(k) {
  editor.setRotor(editor.selected, directionVector(k));
}

/** Rotor direction of a module as written in a file (for drawing an invalid vehicle). */
function rotorOf(m) {
  if (Array.isArray(m.rotor)) return m.rotor;
  if (m.rotor === 'down') return [0, 0, -1];
  if (m.rotor && typeof m.rotor === 'object') {
    const t = (m.rotor.tilt_deg * Math.PI) / 180, a = (m.rotor.azimuth_deg * Math.PI) / 180;
    return [Math.sin(t) * Math.cos(a), Math.sin(t) * Math.sin(a), Math.cos(t)];
  }
  return [0, 0, 1];
}

/** What the view draws: the server's centred positions, or (invalid) the lattice points centred here. */
function viewModel(ev) {
  const geometry = { ...ev.module_geometry };
  if (ev.valid) {
    const list = ev.info.module_list;
    return {
      geometry, positions: list.map((m) => m.position_m), rotors: list.map((m) => m.rotor), spins: list.map((m) => m.spin),
      layers: list.map((m) => m.layer), inputs: ev.info.hover_input_pinv, sites: ev.free_sites, overlaps: ev.rotor_overlaps,
      wake: ev.wake_conflicts, selected: editor.selected, directions: ev.rotor_directions,
      feasible: editor.selected !== null && editor.selected < list.length ? ev.module_rotors[editor.selected] : [],
    };
  }
  geometry.inradius_m = lastValid ? lastValid.module_geometry.inradius_m : 0.2;
  const L = geometry.lattice_matrix;
  const mods = (editor.config && Array.isArray(editor.config.modules) ? editor.config.modules : [])
    .filter((m) => Array.isArray(m.lattice) && m.lattice.length === 3 && m.lattice.every(Number.isInteger));
  const raw = mods.map((m) => [0, 1, 2].map((r) => geometry.inradius_m * (L[r][0] * m.lattice[0] + L[r][1] * m.lattice[1] + L[r][2] * m.lattice[2])));
  const mean = [0, 1, 2].map((k) => raw.reduce((s, p) => s + p[k], 0) / Math.max(raw.length, 1));
  return {
    geometry, positions: raw.map((p) => p.map((x, k) => x - mean[k])), rotors: mods.map(rotorOf),
    spins: mods.map((m) => (m.spin === 'ccw' ? 'ccw' : 'cw')), layers: mods.map(() => 0), inputs: null, sites: [],
    overlaps: [], wake: [], selected: null, directions: ev.rotor_directions, feasible: [],
  };
}

function redraw() {
  if (!lastEval) return;
  view.show(viewModel(lastEval), fitNext);
  fitNext = false;
  renderPanel(lastEval, editor, {
    select: (i) => editor.select(i),
    setRotor,
    flipSpin: () => editor.selected !== null && editor.flipSpin(editor.selected),
    deleteSelected: () => editor.selected !== null && editor.deleteModule(editor.selected),
  });
  $('undo').disabled = editor.undoStack.length === 0;
  $('redo').disabled = editor.redoStack.length === 0;
}

async function reevaluate() {
  const mine = ++seq;
  const config = editor.config;
  pending++;
  const t0 = performance.now();
  try {
    const ev = await api.evaluate(config);
    if (mine !== seq) return;
    lastEval = ev;
    evaluated = config;
    if (ev.valid) lastValid = ev;
    $('latency').textContent = `evaluated in ${fmt(performance.now() - t0, 3)} ms`;
  } catch (e) {
    if (mine !== seq) return;
    evaluated = config;
    lastEval = { valid: false, error: { message: e.message, path: e.path || '' },
      rotor_directions: lastValid ? lastValid.rotor_directions : [], module_geometry: lastValid ? lastValid.module_geometry : null };
  } finally {
    pending--;
  }
  if (lastEval.module_geometry) redraw();
  else renderPanel(lastEval, editor, {});
}

let lastConfig = null;
editor.onChange(() => {
  if (editor.config !== lastConfig) {
    lastConfig = editor.config;
    $('sigma-result').textContent = '';
    view.showDeformed(null);
    $('sigma-hide').hidden = true;
    reevaluate();
  } else {
    redraw(); // only the selection changed
  }
});

function download(blob, filename) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = filename;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

async function loadBuiltin(name) {
  fitNext = true;
  editor.load(`load ${name}`, await api.builtinConfig(name));
}

function setupToolbar(list) {
  const sel = $('builtin');
  sel.innerHTML = list.configurations.map((c) => `<option value="${c.name}">${c.name} (${c.modules})</option>`).join('');
  sel.onchange = () => loadBuiltin(sel.value);
  $('open-file').onchange = async (e) => {
    const f = e.target.files[0];
    if (!f) return;
    const text = await f.text();
    e.target.value = '';
    let cfg;
    try {
      cfg = JSON.parse(text);
    } catch (err) {
      lastEval = { ...lastEval, valid: false, error: { message: `${f.name}: not valid JSON: ${err.message}`, path: '' } };
      return redraw();
    }
    fitNext = true;
    editor.load(`open ${f.name}`, cfg);
  };
  $('save').onclick = () => {
    const name = (editor.config.name || 'vehicle').replace(/[^A-Za-z0-9._-]/g, '_');
    download(new Blob([JSON.stringify(editor.config, null, 2) + '\n'], { type: 'application/json' }), `${name}.json`);
  };
  $('undo').onclick = () => editor.undo();
  $('redo').onclick = () => editor.redo();
  $('reset-view').onclick = () => view.resetView();
  $('exports').innerHTML = api.EXPORT_FORMATS.map((f) => `<button data-format="${f}">${f}</button>`).join(' ');
  for (const b of $('exports').querySelectorAll('button'))
    b.onclick = async () => {
      try {
        const { blob, filename } = await api.exportFile(editor.config, b.dataset.format);
        download(blob, filename);
      } catch (e) {
        $('conflicts').textContent = `export ${b.dataset.format}: ${e.message}`;
      }
    };
}

function setupKeyboard() {
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
    const ctrl = e.ctrlKey || e.metaKey;
    const key = e.key.toLowerCase();
    if (ctrl && key === 'z' && !e.shiftKey) editor.undo();
    else if (ctrl && (key === 'y' || (key === 'z' && e.shiftKey))) editor.redo();
    else if ((e.key === 'Delete' || e.key === 'Backspace') && editor.selected !== null) editor.deleteModule(editor.selected);
    else if (key === 's' && !ctrl && editor.selected !== null) editor.flipSpin(editor.selected);
    else if (e.key === 'Escape') editor.select(null);
    else if (key === 'f' && !ctrl) view.resetView();
    else return;
    e.preventDefault();
  });
}

function setupStructure() {
  $('sigma').onclick = async () => {
    $('sigma-result').textContent = 'computing…';
    try {
      const r = await api.structure(editor.config, 'sigma1');
      $('sigma-result').innerHTML = `σ1 = ${fmt(r.sigma1, 4)} m/N (${fmt(r.sigma1_rel_quadrotor, 3)} × quadrotor), ` +
        `σ2 = ${fmt(r.sigma2, 4)} N/N (${fmt(r.sigma2_rel_quadrotor, 3)} × quadrotor); shape: σ1's worst unit force, exaggerated`;
      const maxd = Math.max(...r.shape.displacement_m.map((d) => Math.hypot(...d)), 1e-12);
      view.showDeformed(r.shape, (0.15 * view.radius) / maxd);
      $('sigma-hide').hidden = false;
    } catch (e) {
      $('sigma-result').textContent = e.message;
    }
  };
  $('sigma-hide').onclick = () => {
    view.showDeformed(null);
    $('sigma-hide').hidden = true;
  };
}

function jobFinished(st) {
  $('opt-start').disabled = false;
  $('opt-cancel').disabled = true;
  job = null;
  if (st.state === 'done' && st.result) {
    jobResult = st.result;
    $('opt-progress').value = 1;
    $('opt-status').textContent = `${st.state} (${st.status}): ${st.result.objective} = ${fmt(st.result.value, 4)} in ${fmt(st.result.seconds, 3)} s`;
    $('opt-use-wrap').hidden = !st.result.config;
  } else if (st.state === 'cancelled') {
    $('opt-status').textContent = 'cancelled';
  } else {
    $('opt-status').textContent = `${st.state}: ${st.error ? st.error.message : ''}`;
  }
}

function setupOptimise() {
  $('opt-start').onclick = async () => {
    if (!lastEval || !lastEval.valid) return ($('opt-status').textContent = 'the configuration is not valid');
    const limit = Number($('opt-time').value) || 20;
    const dof = Math.min(6, Math.max(4, lastEval.info.dof));
    $('opt-use-wrap').hidden = true;
    try {
      const started = await api.optimize({ config: editor.config, start: true, objective: $('opt-objective').value,
        time_limit: limit, dof, threads: 1 });
      $('opt-start').disabled = true;
      $('opt-cancel').disabled = false;
      $('opt-progress').value = 0;
      $('opt-status').textContent = 'queued';
      job = { id: started.id, limit };
      job.events = api.jobEvents(started.id, (st, finished) => {
        if (finished) return jobFinished(st);
        const p = st.progress;
        $('opt-status').textContent = `${st.state}${p ? `: best ${fmt(p.incumbent, 4)} after ${fmt(p.seconds, 3)} s` : ''}`;
        if (p) $('opt-progress').value = Math.min(1, p.seconds / limit);
      });
    } catch (e) {
      $('opt-status').textContent = e.message;
    }
  };
  $('opt-cancel').onclick = async () => {
    if (!job) return;
    $('opt-status').textContent = 'cancelling…';
    await api.cancelJob(job.id);
  };
  $('opt-use').onclick = () => {
    if (!jobResult || !jobResult.config) return;
    fitNext = true;
    editor.load('optimisation result', jobResult.config);
    $('opt-use-wrap').hidden = true;
  };
}

// For tests and scripts: read-only views of the state.
window.dodecaDesigner = {
  config: () => editor.config,
  evaluation: () => lastEval,
  screen: () => view.screenPositions(),
  /** True when the panel shows the answer for the current configuration. */
  settled: () => pending === 0 && lastEval !== null && evaluated === editor.config,
  selected: () => editor.selected,
};

async function start() {
  setupKeyboard();
  setupStructure();
  setupOptimise();
  const list = await api.builtins();
  setupToolbar(list);
  $('builtin').value = 'tetra-quad';
  await loadBuiltin('tetra-quad');
}

start();
