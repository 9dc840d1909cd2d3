// The editing state: the configuration (file format) and the selection, changed only through
// commands that keep an undo and a redo list. Views redraw from it after every change.

const clone = (x) => JSON.parse(JSON.stringify(x));

export class Editor {
  constructor() {
    this.config = null;
    this.selected = null; // module index or null
    this.undoStack = [];
    this.redoStack = [];
    this.listeners = [];
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  emit() {
    for (const fn of this.listeners) fn(this);
  }

  /** Runs a command: `edit` changes a copy of the configuration in place. */
  apply(label, edit, selectAfter = this.selected) {
    const before = { config: this.config, selected: this.selected };
    const next = clone(this.config);
    edit(next);
    this.undoStack.push({ label, before, after: { config: next, selected: selectAfter } });
    this.redoStack = [];
    this.config = next;
    this.selected = selectAfter;
    this.emit();
  }

  /** Replaces the whole configuration (loading a built-in, a file or an optimisation result). */
  load(label, config) {
    const before = { config: this.config, selected: this.selected };
    this.config = clone(config);
    this.selected = null;
    if (before.config) this.undoStack.push({ label, before, after: { config: this.config, selected: null } });
    this.redoStack = [];
    this.emit();
  }

  undo() {
    const c = this.undoStack.pop();
    if (!c) return;
    this.redoStack.push(c);
    this.config = c.before.config;
    this.selected = c.before.selected;
    this.emit();
  }

  redo() {
    const c = this.redoStack.pop();
    if (!c) return;
    this.undoStack.push(c);
    this.config = c.after.config;
    this.selected = c.after.selected;
    this.emit();
  }

  select(i) {
    this.selected = i;
    this.emit();
  }

  addModule(lattice, rotor, spin) {
    const index = this.config.modules.length;
    this.apply(`add module at [${lattice}]`, (c) => c.modules.push({ lattice, rotor, spin }), index);
  }

  setRotor(i, rotor) {
    this.apply(`rotor of module ${i}`, (c) => { c.modules[i].rotor = rotor; });
  }

  flipSpin(i) {
    this.apply(`spin of module ${i}`, (c) => { c.modules[i].spin = c.modules[i].spin === 'cw' ? 'ccw' : 'cw'; });
  }

  deleteModule(i) {
    this.apply(`delete module ${i}`, (c) => { c.modules.splice(i, 1); }, null);
  }
}
