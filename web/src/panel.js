// The live panel: redrawn from the latest evaluation and the editor state.

import { inputColour } from './scene.js';

const $ = (id) => document.getElementById(id);
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));

/** A number with `d` significant digits, or an en dash for null. */
export function fmt(v, d = 3) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  if (v === 0) return '0';
  return Number(v.toPrecision(d)).toString();
}

const AXES = ['thrust_3d', 'torque_3d', 'fx', 'fy', 'fz', 'tx', 'ty', 'tz'];

function authorityTable(a) {
  const head = `<tr><th></th>${AXES.map((k) => `<th>${k.replace('_3d', ' 3d')}</th>`).join('')}</tr>`;
  if (!a || !a.available) {
    const why = a ? esc(a.message) : 'not computed';
    return `${head}<tr><td colspan="${AXES.length + 1}" class="warn" id="authority-none">${why}</td></tr>`;
  }
  const row = (name, r) => `<tr><th>${name}</th>${AXES.map((k) => `<td id="auth-${name}-${k}">${fmt(r[k])}</td>`).join('')}</tr>`;
  return head + row('pinv', a.pinv) + row('sphere', a.sphere);
}

/** The panel for an evaluation `ev` of the editor's configuration. */
export function renderPanel(ev, editor, handlers) {
  const v = $('validity');
  if (!ev.valid) {
    v.className = 'validity bad';
    v.textContent = ev.error.message;
    v.dataset.path = ev.error.path || '';
    for (const id of ['name', 'modules', 'layers', 'dof', 'mass', 'tw', 'hover']) $(id).textContent = '–';
    $('name').textContent = editor.config ? editor.config.name || '' : '';
    $('modules').textContent = editor.config && Array.isArray(editor.config.modules) ? editor.config.modules.length : '–';
    $('authority').innerHTML = authorityTable(null);
    $('inputs').innerHTML = '';
    $('conflicts').textContent = '';
    renderSelection(null, editor, handlers);
    return;
  }
  const info = ev.info;
  v.className = 'validity ok';
  v.textContent = 'valid';
  v.dataset.path = '';
  $('name').textContent = info.name;
  $('modules').textContent = info.modules;
  $('layers').textContent = info.layers;
  $('dof').textContent = info.dof;
  $('mass').textContent = `${fmt(info.mass_kg, 4)} kg`;
  $('tw').textContent = fmt(info.hover.thrust_to_weight);
  $('hover').textContent = info.hover_feasible ? 'feasible' : `not feasible: ${info.hover.message}`;
  $('hover').className = info.hover_feasible ? '' : 'warn';
  $('authority').innerHTML = authorityTable(ev.authority);
  $('inputs').innerHTML = info.hover_input_pinv
    .map((u, i) => `<span data-module="${i}" class="${i === editor.selected ? 'sel' : ''}" style="background:${inputColour(u).getStyle()}"
       title="module ${i}">${i}: ${fmt(u, 3)}</span>`)
    .join('');
  for (const s of $('inputs').querySelectorAll('span')) s.onclick = () => handlers.select(Number(s.dataset.module));
  const c = [];
  if (ev.wake_conflicts.length) c.push(`wake conflicts: ${ev.wake_conflicts.map((w) => `${w.module} in wake of ${w.in_wake_of}`).join(', ')}`);
  if (ev.rotor_overlaps.length) c.push(`rotor overlaps: ${ev.rotor_overlaps.map((o) => `${o.i}–${o.j} (${fmt(100 * o.fraction, 2)} %)`).join(', ')}`);
  $('conflicts').textContent = c.join('; ') || 'no wake conflicts, no rotor-disc overlaps';
  renderSelection(ev, editor, handlers);
}

function renderSelection(ev, editor, handlers) {
  const box = $('selection');
  const i = editor.selected;
  if (!ev || i === null || !ev.info || i >= ev.info.module_list.length) {
    box.innerHTML = '<span class="muted">Click a module to select it, or a green ghost to add one.</span>';
    return;
  }
  const m = ev.info.module_list[i];
  const feasible = ev.module_rotors[i];
  const upstream = ev.module_in_wake_of[i];
  const shown = feasible.length ? feasible : ev.rotor_directions.map((d) => d.index);
  const buttons = shown.map((k) => {
    const d = ev.rotor_directions[k];
    const cls = [k === m.rotor_index ? 'current' : '', feasible.includes(k) ? '' : 'conflict'].join(' ');
    return `<button data-rotor="${k}" class="${cls}" title="rotor ${k}">tilt ${fmt(d.tilt_deg, 3)}°, az ${fmt(d.azimuth_deg, 3)}°</button>`;
  });
  box.innerHTML = `<b id="sel-title">Module ${i}</b> <span class="muted">lattice [${m.lattice.join(', ')}], layer ${m.layer},
      spin <span id="sel-spin">${m.spin}</span>, u<sub>h</sub> ${fmt(ev.info.hover_input_pinv[i])}</span>
    <div class="muted">${feasible.length ? 'Rotor directions without a wake conflict (green arrows):'
      : `<span class="warn">In the wake of module ${upstream.join(', ')}: every direction conflicts.</span>`}</div>
    <div id="rotor-list">${buttons.join('')}</div>
    <div class="row"><button id="flip-spin" title="S">Flip spin</button><button id="delete-module" title="Delete">Delete module</button></div>`;
  for (const b of box.querySelectorAll('#rotor-list button')) b.onclick = () => handlers.setRotor(Number(b.dataset.rotor));
  $('flip-spin').onclick = handlers.flipSpin;
  $('delete-module').onclick = handlers.deleteSelected;
}
