// The 3-D view (three.js): module frames, rotor discs coloured by spin, rotor arrows, layers by
// colour, hover inputs on the module centres, free sites as ghosts, overlaps and wake conflicts
// in red, the selected module's feasible rotors as arrows, the deformed frame on request.
// Body frame: z up, metres (the server's positions).

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

// The colours of `dodeca render` (CW blue, CCW orange), so pictures and the designer agree.
export const SPIN_COLOUR = { cw: 0x2b6cb0, ccw: 0xdd6b20 };
const LAYER_COLOURS = [0x3d5a99, 0x2f8f5b, 0x9a6a12, 0x7b3fa0, 0xa3324d, 0x237f8a];
const SELECTED = 0xffb400;
const BAD = 0xe0262b;
const GHOST_OK = 0x53c27a;
const GHOST_BLOCKED = 0xb0b0b0;

/** Colour of a hover input u in [0, 1]: blue (0) through green to red (1). */
export function inputColour(u) {
  const t = Math.min(1, Math.max(0, Number.isFinite(u) ? u : 0));
  return new THREE.Color().setHSL(((1 - t) * 240) / 360, 0.8, 0.48);
}

/** Unit vector and a quaternion turning +z onto it. */
function toward(v) {
  const d = new THREE.Vector3(v[0], v[1], v[2]).normalize();
  return { d, q: new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 0, 1), d) };
}

export class View {
  constructor(canvas, onPick) {
    this.canvas = canvas;
    this.onPick = onPick;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xfbfcfe, 1);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.draw());
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);
    this.vehicle = new THREE.Group();
    this.scene.add(this.vehicle);
    this.deformed = new THREE.Group();
    this.scene.add(this.deformed);
    this.ground = new THREE.GridHelper(4, 16, 0xd0d5de, 0xe6e9ef);
    this.ground.rotation.x = Math.PI / 2;
    this.scene.add(this.ground);
    this.pickables = [];
    this.radius = 1;
    this.raycaster = new THREE.Raycaster();
    this.raycaster.params.Line.threshold = 0.01;
    this.screenItems = { modules: [], ghosts: [] };
    this.installPicking();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  installPicking() {
    let down = null;
    this.canvas.addEventListener('pointerdown', (e) => { down = { x: e.clientX, y: e.clientY }; });
    this.canvas.addEventListener('pointerup', (e) => {
      if (!down || Math.hypot(e.clientX - down.x, e.clientY - down.y) > 4) return; // a drag, not a click
      const r = this.canvas.getBoundingClientRect();
      const p = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
      this.raycaster.setFromCamera(p, this.camera);
      const hit = this.raycaster.intersectObjects(this.pickables, false)[0];
      this.onPick(hit ? hit.object.userData.pick : null);
    });
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (!w || !h) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.draw();
  }

  draw() {
    this.renderer.render(this.scene, this.camera);
  }

  resetView() {
    const r = Math.max(this.radius, 0.4);
    this.controls.target.set(0, 0, 0);
    this.camera.position.set(r * 2.0, -r * 2.9, r * 1.8);
    this.camera.near = r / 100;
    this.camera.far = r * 100;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.draw();
  }

  clear(group) {
    for (const o of [...group.children]) {
      group.remove(o);
      o.traverse((x) => {
        if (x.geometry) x.geometry.dispose();
        if (x.material) x.material.dispose();
      });
    }
  }

  pickable(obj, pick) {
    obj.userData.pick = pick;
    this.pickables.push(obj);
    return obj;
  }

  /**
   * Redraws the vehicle. `model` = {positions [[x,y,z] m], rotors [[x,y,z]], spins, layers, inputs,
   * geometry (module_geometry), sites (free_sites or []), overlaps, wake, selected, feasible
   * (rotor indices of the selected module), directions (rotor_directions)}.
   */
  show(model, fit) {
    this.clear(this.vehicle);
    this.pickables = [];
    this.screenItems = { modules: [], ghosts: [], rotors: [] };
    const g = model.geometry;
    const a = g.inradius_m;
    const frame = new THREE.BufferGeometry();
    const pts = [];
    for (const [i, j] of g.edges) pts.push(...g.vertices[i].map((x) => x * a), ...g.vertices[j].map((x) => x * a));
    frame.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    const bad = new Set();
    for (const o of model.overlaps) bad.add(o.i).add(o.j);
    for (const w of model.wake) bad.add(w.module).add(w.in_wake_of);
    let radius = 0.3;
    model.positions.forEach((p, i) => {
      const pos = new THREE.Vector3(...p);
      radius = Math.max(radius, pos.length() + a * 1.3);
      const sel = i === model.selected;
      const lines = new THREE.LineSegments(frame, new THREE.LineBasicMaterial({
        color: sel ? SELECTED : LAYER_COLOURS[model.layers[i] % LAYER_COLOURS.length],
        linewidth: 1,
      }));
      lines.position.copy(pos);
      this.vehicle.add(lines);
      if (sel) { // a second, slightly larger frame makes the selection bold in any renderer
        const halo = new THREE.LineSegments(frame, new THREE.LineBasicMaterial({ color: SELECTED }));
        halo.position.copy(pos);
        halo.scale.setScalar(1.04);
        this.vehicle.add(halo);
      }
      // The module's pick target: an invisible sphere inside the frame.
      const core = new THREE.Mesh(new THREE.SphereGeometry(a * 0.9, 16, 12), new THREE.MeshBasicMaterial({ visible: false }));
      core.position.copy(pos);
      this.vehicle.add(this.pickable(core, { kind: 'module', index: i }));
      // Hover input on the module centre.
      const dot = new THREE.Mesh(new THREE.SphereGeometry(a * 0.22, 16, 12),
        new THREE.MeshLambertMaterial({ color: inputColour(model.inputs ? model.inputs[i] : NaN) }));
      dot.position.copy(pos);
      this.vehicle.add(dot);
      // Rotor disc (propeller radius) and arrow along the rotor direction.
      const { d, q } = toward(model.rotors[i]);
      const disc = new THREE.Mesh(new THREE.CircleGeometry(g.rotor_disc_radius_m, 48), new THREE.MeshBasicMaterial({
        color: SPIN_COLOUR[model.spins[i]], transparent: true, opacity: 0.33, side: THREE.DoubleSide, depthWrite: false,
      }));
      disc.position.copy(pos);
      disc.quaternion.copy(q);
      this.vehicle.add(disc);
      const rim = new THREE.LineLoop(new THREE.EdgesGeometry(new THREE.CircleGeometry(g.rotor_disc_radius_m, 48)),
        new THREE.LineBasicMaterial({ color: bad.has(i) ? BAD : SPIN_COLOUR[model.spins[i]] }));
      rim.position.copy(pos);
      rim.quaternion.copy(q);
      this.vehicle.add(rim);
      this.vehicle.add(new THREE.ArrowHelper(d, pos, a * 1.5, SPIN_COLOUR[model.spins[i]], a * 0.35, a * 0.2));
      this.screenItems.modules.push({ index: i, pos });
    });
    for (const w of model.wake) { // wake conflicts: a red line from the upstream module
      const l = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...model.positions[w.in_wake_of]),
        new THREE.Vector3(...model.positions[w.module])]);
      this.vehicle.add(new THREE.Line(l, new THREE.LineBasicMaterial({ color: BAD })));
    }
    for (const s of model.sites) {
      const ok = s.rotors.length > 0;
      const ghost = new THREE.Mesh(new THREE.SphereGeometry(a * 0.2, 16, 12), new THREE.MeshBasicMaterial({
        color: ok ? GHOST_OK : GHOST_BLOCKED, transparent: true, opacity: 0.45, depthWrite: false,
      }));
      ghost.position.set(...s.position_m);
      radius = Math.max(radius, ghost.position.length() + a * 0.3);
      this.vehicle.add(this.pickable(ghost, { kind: 'ghost', site: s }));
      this.screenItems.ghosts.push({ site: s, pos: ghost.position.clone() });
    }
    if (model.selected !== null && model.selected < model.positions.length) {
      const pos = new THREE.Vector3(...model.positions[model.selected]);
      for (const k of model.feasible) { // feasible rotors of the selection, clickable
        const { d } = toward(model.directions[k].rotor);
        const arrow = new THREE.ArrowHelper(d, pos, a * 2.1, 0x1c9c4a, a * 0.3, a * 0.16);
        this.vehicle.add(arrow);
        this.pickable(arrow.cone, { kind: 'rotor', rotor: k });
        this.screenItems.rotors.push({ rotor: k, pos: pos.clone().addScaledVector(d, a * 1.95) });
      }
    }
    this.radius = radius;
    this.ground.position.z = -radius * 0.6;
    if (fit) this.resetView();
    else this.draw();
  }

  /** The deformed frame: members between joints displaced by `scale` × the load case's translations. */
  showDeformed(shape, scale) {
    this.clear(this.deformed);
    if (!shape) return this.draw();
    const pts = [];
    const at = (j) => shape.joints_m[j].map((x, k) => x + scale * (shape.displacement_m[j] ? shape.displacement_m[j][k] : 0));
    for (const [i, j] of shape.members) pts.push(...at(i), ...at(j));
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    this.deformed.add(new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ color: 0xd1206b })));
    this.draw();
  }

  /** Screen positions (CSS pixels in the page) of modules, ghosts and selectable rotors: for tests. */
  screenPositions() {
    const r = this.canvas.getBoundingClientRect();
    const project = (v) => {
      const p = v.clone().project(this.camera);
      return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
    };
    return {
      modules: this.screenItems.modules.map((m) => ({ index: m.index, ...project(m.pos) })),
      ghosts: this.screenItems.ghosts.map((g) => ({ lattice: g.site.lattice, rotors: g.site.rotors, ...project(g.pos) })),
      rotors: (this.screenItems.rotors || []).map((g) => ({ rotor: g.rotor, ...project(g.pos) })),
    };
  }
}
