// The 3D view: draws what POST /api/fk returns (frame poses, joint anchors and axes) with
// three.js primitives. Z is up, the scene is in metres; API lengths are converted on the way in.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { TransformControls } from 'three/addons/controls/TransformControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';

const AXIS_COLORS = [0xd62728, 0x2ca02c, 0x1f77b4];
const Y_UP = new THREE.Vector3(0, 1, 0);

/** 1, 2 or 5 times a power of ten, the largest not above x (x > 0). */
export function niceFloor(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  for (const m of [5, 2, 1]) if (m * p <= x * (1 + 1e-12)) return m * p;
  return p;
}

/** A text label drawn over the view; `center` says which point of the text box sits on the
 *  labelled point ((0, 0) its top left, (1, 1) its bottom right), so it keeps clear of it. */
function label(text, kind, center = [0.5, 0.5]) {
  const div = document.createElement('div');
  div.className = `label3d label3d-${kind}`;
  div.textContent = text;
  const object = new CSS2DObject(div);
  object.center.set(center[0], center[1]);
  return object;
}

/** Places a unit-height, y-aligned mesh (a cylinder) from a to b; hides it when a == b. */
function stretchBetween(mesh, a, b) {
  const d = new THREE.Vector3().subVectors(b, a);
  const length = d.length();
  mesh.visible = length > 1e-9;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(Y_UP, d.divideScalar(length));
  mesh.scale.set(1, length, 1);
}

function rotationQuaternion(R) {
  const m = new THREE.Matrix4().set(
    R[0][0], R[0][1], R[0][2], 0,
    R[1][0], R[1][1], R[1][2], 0,
    R[2][0], R[2][1], R[2][2], 0,
    0, 0, 0, 1);
  return new THREE.Quaternion().setFromRotationMatrix(m);
}

/** A triad of arrows along x (red), y (green), z (blue), `size` m long. */
function makeTriad(size, withLetters) {
  const group = new THREE.Group();
  const shaft = new THREE.CylinderGeometry(size * 0.035, size * 0.035, size * 0.8, 12);
  const head = new THREE.ConeGeometry(size * 0.09, size * 0.2, 16);
  for (let a = 0; a < 3; ++a) {
    const material = new THREE.MeshStandardMaterial({ color: AXIS_COLORS[a], roughness: 0.5 });
    const arrow = new THREE.Group();
    const s = new THREE.Mesh(shaft, material);
    s.position.y = size * 0.4;
    const h = new THREE.Mesh(head, material);
    h.position.y = size * 0.9;
    arrow.add(s, h);
    const dir = new THREE.Vector3().setComponent(a, 1);
    arrow.quaternion.setFromUnitVectors(Y_UP, dir);
    group.add(arrow);
    if (withLetters) {
      const letter = label('xyz'[a], 'axis');
      letter.element.style.color = `#${AXIS_COLORS[a].toString(16).padStart(6, '0')}`;
      letter.position.copy(dir).multiplyScalar(size * 1.12);
      group.add(letter);
    }
  }
  return group;
}

/** The 3D view of one robot. Throws when WebGL cannot start (the caller says so in words). */
export class RobotScene {
  constructor(host, model, { onTargetMoved, onTargetReleased } = {}) {
    this.host = host;
    this.toMetres = model.units.length === 'mm' ? 1e-3 : 1;
    this.reach = Math.max(model.reach * this.toMetres, 1e-3);
    this.onTargetMoved = onTargetMoved;
    this.onTargetReleased = onTargetReleased;

    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    host.appendChild(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    this.labels.domElement.style.position = 'absolute';
    this.labels.domElement.style.inset = '0';
    this.labels.domElement.style.pointerEvents = 'none';
    host.appendChild(this.labels.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xe9edf2);
    this.camera = new THREE.PerspectiveCamera(40, 1, this.reach * 0.01, this.reach * 200);
    this.camera.up.set(0, 0, 1);
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.orbit.addEventListener('change', () => this.render());

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a96a3, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);

    this.addGround();
    this.robot = new THREE.Group();
    this.scene.add(this.robot);
    this.frameLabels = [];
    this.allLabels = [];
    this.addTarget();
    this.workspace = null;
    this.built = false;

    new ResizeObserver(() => this.resize()).observe(host);
    this.resize();
    this.resetCamera();
  }

  addGround() {
    const R = this.reach;
    this.cell = niceFloor(R / 3);
    const half = Math.ceil((R * 1.3) / this.cell) * this.cell;
    const grid = new THREE.GridHelper(2 * half, Math.round((2 * half) / this.cell), 0x8795a8, 0xc3cbd5);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in xz; the ground is z = 0
    this.scene.add(grid);
    const world = makeTriad(R * 0.22, true);
    this.scene.add(world);
    this.worldTriad = world;
    const base = new THREE.Mesh(
      new THREE.CylinderGeometry(R * 0.07, R * 0.085, R * 0.03, 40),
      new THREE.MeshStandardMaterial({ color: 0x3a4452, roughness: 0.7 }));
    base.rotation.x = Math.PI / 2;
    base.position.z = -R * 0.015;
    this.scene.add(base);
  }

  addTarget() {
    const R = this.reach;
    this.target = new THREE.Mesh(
      new THREE.SphereGeometry(R * 0.028, 24, 16),
      new THREE.MeshStandardMaterial({ color: 0x22a06b, transparent: true, opacity: 0.55 }));
    this.target.visible = false;
    this.scene.add(this.target);
    this.drag = new TransformControls(this.camera, this.renderer.domElement);
    this.drag.setSize(0.8);
    this.drag.attach(this.target);
    this.dragHelper = this.drag.getHelper();
    this.dragHelper.visible = false;
    this.drag.enabled = false;
    this.scene.add(this.dragHelper);
    this.drag.addEventListener('dragging-changed', (e) => {
      this.orbit.enabled = !e.value;
      if (!e.value && this.onTargetReleased) this.onTargetReleased(this.targetPosition());
    });
    this.drag.addEventListener('objectChange', () => {
      if (this.onTargetMoved) this.onTargetMoved(this.targetPosition());
    });
    this.drag.addEventListener('change', () => this.render());
  }

  /** The target's position in API length units. */
  targetPosition() {
    const p = this.target.position;
    return [p.x / this.toMetres, p.y / this.toMetres, p.z / this.toMetres];
  }

  /** Shows the target at p (API length units), coloured by the IK status. */
  setTarget(p, status) {
    this.target.position.set(p[0] * this.toMetres, p[1] * this.toMetres, p[2] * this.toMetres);
    this.target.visible = true;
    const colour = status === 'solved' ? 0x22a06b : status === 'singular' ? 0xe0a100 : 0xd03a2b;
    this.target.material.color.setHex(status ? colour : 0x22a06b);
    this.render();
  }

  /** Turns dragging of the target on or off. */
  setDragEnabled(on) {
    this.drag.enabled = on;
    this.dragHelper.visible = on;
    this.target.visible = this.target.visible || on;
    this.render();
  }

  /** Builds the meshes once, from the structure of the first FK answer. */
  build(fk) {
    const R = this.reach;
    const linkMaterial = new THREE.MeshStandardMaterial({ color: 0x7d8fa5, roughness: 0.45, metalness: 0.2 });
    const rodMaterial = new THREE.MeshStandardMaterial({ color: 0xe0a43a, roughness: 0.35, metalness: 0.4 });
    const jointMaterial = new THREE.MeshStandardMaterial({ color: 0x2f3b4a, roughness: 0.5 });
    const sleeveMaterial = new THREE.MeshStandardMaterial({ color: 0xb9c3cf, roughness: 0.5 });
    const unitCylinder = (r) => new THREE.CylinderGeometry(r, r, 1, 24);
    this.links = fk.joint_axes.map(() => new THREE.Mesh(unitCylinder(R * 0.02), linkMaterial));
    this.rods = fk.joint_axes.map(() => new THREE.Mesh(unitCylinder(R * 0.012), rodMaterial));
    this.fixedLinks = [];
    this.joints = fk.joint_axes.map((j) => {
      const mesh = j.type === 'prismatic'
        ? new THREE.Mesh(new THREE.BoxGeometry(R * 0.055, R * 0.1, R * 0.055), sleeveMaterial)
        : new THREE.Mesh(new THREE.CylinderGeometry(R * 0.032, R * 0.032, R * 0.075, 32), jointMaterial);
      const name = label(j.name, 'joint', [-0.25, 1.15]);
      mesh.add(name);
      this.allLabels.push(name);
      return mesh;
    });
    this.robot.add(...this.links, ...this.rods, ...this.joints);
    // Axes for the root, the tool and every link a joint moves; the helper frames of fixed
    // joints (DH intermediate frames, flanges) stay undrawn, as in `armkin render`.
    const moved = new Set(fk.joint_axes.map((j) => j.child));
    this.frames = fk.frames.map((f, i) => {
      const triad = makeTriad(R * 0.09, false);
      triad.userData.shown = i === 0 || f.name === fk.frame || moved.has(f.name);
      triad.visible = triad.userData.shown;
      const name = label(f.name, 'frame', [1.2, -0.25]);
      triad.add(name);
      this.allLabels.push(name);
      this.frameLabels.push(name);
      this.robot.add(triad);
      return { triad, label: name, index: i };
    });
    this.tool = new THREE.Mesh(new THREE.SphereGeometry(R * 0.022, 24, 16),
      new THREE.MeshStandardMaterial({ color: 0xe4572e, roughness: 0.4 }));
    this.toolLabel = label('tool', 'tool', [-0.12, 1.6]);
    this.tool.add(this.toolLabel);
    this.allLabels.push(this.toolLabel);
    this.robot.add(this.tool);
    this.built = true;
    if (this.labelMode) this.setLabels(this.labelMode);
  }

  /** Moves everything to the poses of an FK answer. */
  update(fk) {
    if (!this.built) this.build(fk);
    const s = this.toMetres;
    const v = (p) => new THREE.Vector3(p[0] * s, p[1] * s, p[2] * s);
    const framePos = new Map(fk.frames.map((f) => [f.name, v(f.position)]));
    fk.joint_axes.forEach((j, i) => {
      const anchor = v(j.anchor);
      stretchBetween(this.links[i], framePos.get(j.parent), anchor);
      if (j.type === 'prismatic') stretchBetween(this.rods[i], anchor, framePos.get(j.child));
      else this.rods[i].visible = false;
      const joint = this.joints[i];
      joint.position.copy(anchor);
      joint.quaternion.setFromUnitVectors(Y_UP, new THREE.Vector3(...j.axis).normalize());
    });
    // Frames at the same point share one label ("base, turret").
    const shared = new Map();
    fk.frames.forEach((f, i) => {
      const { triad, label: name } = this.frames[i];
      triad.position.copy(v(f.position));
      triad.quaternion.copy(rotationQuaternion(f.rotation));
      if (!triad.userData.shown) return;
      const key = f.position.map((x) => Math.round(x / (s === 1 ? 1e-6 : 1e-3))).join(',');
      const first = shared.get(key);
      if (first) {
        first.element.textContent += `, ${f.name}`;
        name.element.hidden = true;
      } else {
        shared.set(key, name);
        name.element.textContent = f.name;
        name.element.hidden = false;
      }
    });
    this.tool.position.copy(v(fk.position));
    const d = fk.units.length === 'mm' ? 1 : 4;
    this.toolLabel.element.textContent =
      `${fk.frame} (${fk.position.map((x) => x.toFixed(d)).join(', ')}) ${fk.units.length}`;
    this.render();
  }

  /** Shows sampled tool positions (API length units), or hides them for null. */
  showWorkspace(points) {
    if (this.workspace) {
      this.scene.remove(this.workspace);
      this.workspace.geometry.dispose();
      this.workspace = null;
    }
    if (points) {
      const xyz = new Float32Array(points.length * 3);
      points.forEach((p, i) => xyz.set([p[0] * this.toMetres, p[1] * this.toMetres, p[2] * this.toMetres], 3 * i));
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
      this.workspace = new THREE.Points(geometry, new THREE.PointsMaterial({
        color: 0x4f7fd0, size: this.reach * 0.012, transparent: true, opacity: 0.45, depthWrite: false }));
      this.scene.add(this.workspace);
    }
    this.render();
  }

  setFramesVisible(on) {
    this.frames?.forEach((f) => { f.triad.visible = on && f.triad.userData.shown; });
    this.render();
  }

  /** Which labels to show: 'all', 'joints' (joints and the tool) or 'none'. */
  setLabels(which) {
    this.labelMode = which;
    this.allLabels.forEach((l) => {
      l.visible = which === 'all' || (which === 'joints' && !this.frameLabels.includes(l));
    });
    this.render();
  }

  resetCamera() {
    const R = this.reach;
    this.orbit.target.set(0, 0, R * 0.3);
    const from = new THREE.Vector3(1.25, -1.0, 0.8).normalize().multiplyScalar(R * 2.3);
    this.camera.position.copy(from).add(this.orbit.target);
    this.orbit.update();
    this.render();
  }

  resize() {
    const w = Math.max(this.host.clientWidth, 1);
    const h = Math.max(this.host.clientHeight, 1);
    this.renderer.setSize(w, h);
    this.labels.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  /** Draws on the next animation frame (once, however many calls come before it). */
  render() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      if (this.tool) {  // the tool's label goes to the left of it near the right edge
        const x = this.tool.getWorldPosition(new THREE.Vector3()).project(this.camera).x;
        this.toolLabel.center.set(x > 0.3 ? 1.12 : -0.12, 1.6);
      }
      this.renderer.render(this.scene, this.camera);
      this.labels.render(this.scene, this.camera);
    });
  }
}
