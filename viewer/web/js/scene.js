// The 3D view: draws what POST /api/fk returns (the skeleton of `armkin render`: links, rods,
// joint anchors and axes, frame poses) with three.js primitives, and the URDF visuals of
// GET /api/model on their frames. Z is up, the scene is in metres; API lengths are converted on
// the way in. window.__armkinScene reads the drawn scene back (for tests).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { TransformControls } from 'three/addons/controls/TransformControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';
import { placeLabels } from './labels.js';
import { buildVisuals } from './visuals.js';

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
  object.userData = { kind, text };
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
    this.model = model;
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
    this.skeleton = new THREE.Group();  // links, rods, joint marks: what `armkin render` draws
    this.visuals = new THREE.Group();   // the URDF's own geometry, one group per frame
    this.robot = new THREE.Group();     // frame triads, the tool point
    this.scene.add(this.skeleton, this.visuals, this.robot);
    this.frameLabels = [];
    this.allLabels = [];
    this.mode = 'skeleton';
    this.warnings = [];
    this.addTarget();
    this.workspace = null;
    this.built = false;
    this.hasVisuals = (model.visuals || []).length > 0;
    this.visualGroups = new Map(model.frames.map((f) => {
      const g = new THREE.Group();
      this.visuals.add(g);
      return [f.name, g];
    }));
    this.visualsReady = this.hasVisuals
      ? buildVisuals(model, this.visualGroups, this.toMetres).then((problems) => {
        this.warnings = problems;
        this.setMode(this.mode);
        return problems;
      })
      : Promise.resolve([]);
    if (this.hasVisuals) this.setMode('visuals');

    new ResizeObserver(() => this.resize()).observe(host);
    this.resize();
    window.__armkinScene = new SceneProbe(this);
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
    // The target: a sphere for its position, a small triad for its orientation.
    this.target = new THREE.Group();
    this.targetBall = new THREE.Mesh(
      new THREE.SphereGeometry(R * 0.028, 24, 16),
      new THREE.MeshStandardMaterial({ color: 0x22a06b, transparent: true, opacity: 0.55 }));
    this.targetTriad = makeTriad(R * 0.07, false);
    this.target.add(this.targetBall, this.targetTriad);
    this.target.visible = false;
    this.scene.add(this.target);
    this.drag = new TransformControls(this.camera, this.renderer.domElement);
    this.drag.setSize(0.8);
    this.drag.setSpace('local');
    this.drag.attach(this.target);
    this.dragHelper = this.drag.getHelper();
    this.dragHelper.visible = false;
    this.drag.enabled = false;
    this.scene.add(this.dragHelper);
    this.drag.addEventListener('dragging-changed', (e) => {
      this.orbit.enabled = !e.value;
      if (!e.value && this.onTargetReleased) this.onTargetReleased(this.targetPose());
    });
    this.drag.addEventListener('objectChange', () => {
      if (this.onTargetMoved) this.onTargetMoved(this.targetPose());
    });
    this.drag.addEventListener('change', () => this.render());
  }

  /** The target: position in API length units, orientation as a quaternion [x, y, z, w]. */
  targetPose() {
    const p = this.target.position;
    const q = this.target.quaternion;
    return { position: [p.x / this.toMetres, p.y / this.toMetres, p.z / this.toMetres],
      quaternion: [q.x, q.y, q.z, q.w] };
  }

  /** Shows the target at p (API length units) with orientation `quaternion` ([x, y, z, w], or
   *  null to keep it), coloured by the IK status. */
  setTarget(p, quaternion, status) {
    this.target.position.set(p[0] * this.toMetres, p[1] * this.toMetres, p[2] * this.toMetres);
    if (quaternion) this.target.quaternion.set(...quaternion);
    this.target.visible = true;
    const colour = status === 'solved' ? 0x22a06b : status === 'singular' ? 0xe0a100 : 0xd03a2b;
    this.targetBall.material.color.setHex(status ? colour : 0x22a06b);
    this.render();
  }

  /** Whether the target's triad (its orientation) is shown: off for position-only targets. */
  setTargetOrientationShown(on) {
    this.targetTriad.visible = on;
    this.render();
  }

  /** Turns dragging of the target on or off; `mode` is 'translate' or 'rotate'. */
  setDragEnabled(on, mode = this.drag.mode) {
    this.drag.enabled = on;
    this.drag.setMode(mode);
    this.dragHelper.visible = on;
    this.target.visible = this.target.visible || on;
    this.render();
  }

  /** What is drawn of the robot: 'visuals', 'skeleton' or 'both'. The skeleton is drawn with
   *  the visuals whenever a visual could not be shown, so that no link goes missing. */
  setMode(mode) {
    this.mode = mode;
    const fallback = this.warnings.length > 0;
    this.skeleton.visible = mode !== 'visuals' || !this.hasVisuals || fallback;
    this.visuals.visible = mode !== 'skeleton';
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
    const linkGeometry = unitCylinder(R * 0.02);
    const rodGeometry = unitCylinder(R * 0.012);
    // One mesh per skeleton segment: the links (fixed offsets included) and prismatic rods.
    this.segments = fk.skeleton.segments.map((s) => {
      const mesh = new THREE.Mesh(s.kind === 'rod' ? rodGeometry : linkGeometry,
        s.kind === 'rod' ? rodMaterial : linkMaterial);
      mesh.userData.segment = { joint: s.joint, kind: s.kind, parent: s.parent, child: s.child };
      return mesh;
    });
    this.joints = fk.joint_axes.map((j) => {
      const mesh = j.type === 'prismatic'
        ? new THREE.Mesh(new THREE.BoxGeometry(R * 0.055, R * 0.1, R * 0.055), sleeveMaterial)
        : new THREE.Mesh(new THREE.CylinderGeometry(R * 0.032, R * 0.032, R * 0.075, 32), jointMaterial);
      return mesh;
    });
    // Joint labels ride on holders of their own, so that they stay with the visuals alone.
    this.jointLabels = fk.joint_axes.map((j) => {
      const name = label(j.name, 'joint');
      this.allLabels.push(name);
      const holder = new THREE.Object3D();
      holder.add(name);
      this.robot.add(holder);
      return holder;
    });
    if (this.segments.length) this.skeleton.add(...this.segments);
    if (this.joints.length) this.skeleton.add(...this.joints);
    // Axes for the root, the tool and every link a joint moves; the helper frames of fixed
    // joints (DH intermediate frames, flanges) stay undrawn, as in `armkin render`.
    const moved = new Set(fk.joint_axes.map((j) => j.child));
    this.frames = fk.frames.map((f, i) => {
      const triad = makeTriad(R * 0.09, false);
      triad.userData.shown = i === 0 || f.name === fk.frame || moved.has(f.name);
      triad.visible = triad.userData.shown;
      const name = label(f.name, 'frame');
      triad.add(name);
      this.allLabels.push(name);
      this.frameLabels.push(name);
      this.robot.add(triad);
      return { triad, label: name, index: i, name: f.name };
    });
    this.tool = new THREE.Mesh(new THREE.SphereGeometry(R * 0.022, 24, 16),
      new THREE.MeshStandardMaterial({ color: 0xe4572e, roughness: 0.4 }));
    this.toolLabel = label('tool', 'tool');
    this.tool.add(this.toolLabel);
    this.allLabels.push(this.toolLabel);
    this.robot.add(this.tool);
    this.built = true;
    if (this.labelMode) this.setLabels(this.labelMode);
  }

  /** Moves everything to the poses of an FK answer. */
  update(fk) {
    const first = !this.built;
    if (first) this.build(fk);
    this.lastFk = fk;
    const s = this.toMetres;
    const v = (p) => new THREE.Vector3(p[0] * s, p[1] * s, p[2] * s);
    fk.skeleton.segments.forEach((seg, i) => stretchBetween(this.segments[i], v(seg.from), v(seg.to)));
    fk.joint_axes.forEach((j, i) => {
      const joint = this.joints[i];
      joint.position.copy(v(j.anchor));
      this.jointLabels[i].position.copy(joint.position);
      joint.quaternion.setFromUnitVectors(Y_UP, new THREE.Vector3(...j.axis).normalize());
    });
    fk.frames.forEach((f, i) => {
      const { triad } = this.frames[i];
      triad.position.copy(v(f.position));
      triad.quaternion.copy(rotationQuaternion(f.rotation));
      const group = this.visualGroups.get(f.name);
      if (group) {
        group.position.copy(triad.position);
        group.quaternion.copy(triad.quaternion);
      }
    });
    this.tool.position.copy(v(fk.position));
    const d = fk.units.length === 'mm' ? 1 : 4;
    this.toolLabel.userData.text =
      `${fk.frame} (${fk.position.map((x) => x.toFixed(d).replace(/^-(0\.?0*)$/, '$1')).join(', ')}) ${fk.units.length}`;
    if (first) this.resetCamera();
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

  /** Draws the tool path of a trajectory (API length units, in time order) as a tube, or hides it
   *  for null. Long paths are thinned to a few hundred points (far below a pixel). */
  showPath(points) {
    if (this.path) {
      this.scene.remove(this.path);
      this.path.geometry.dispose();
      this.path = null;
    }
    if (points && points.length >= 2) {
      const every = Math.ceil(points.length / 400);
      const kept = points.filter((_, i) => i % every === 0 || i === points.length - 1);
      const curve = new THREE.CurvePath();
      const v = (p) => new THREE.Vector3(p[0] * this.toMetres, p[1] * this.toMetres, p[2] * this.toMetres);
      for (let i = 1; i < kept.length; ++i) curve.add(new THREE.LineCurve3(v(kept[i - 1]), v(kept[i])));
      if (curve.getLength() > 1e-9) {
        this.path = new THREE.Mesh(new THREE.TubeGeometry(curve, 2 * kept.length, this.reach * 0.005, 8, false),
          new THREE.MeshStandardMaterial({ color: 0xd9480f, roughness: 0.5 }));
        this.path.userData.points = points.length;
        this.scene.add(this.path);
      }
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

  /** The points the camera must show: every frame origin, the tool, the target when shown, and
   *  the visuals' bounding box (metres). */
  framedPoints() {
    const points = [new THREE.Vector3()];
    this.frames?.forEach((f) => points.push(f.triad.position.clone()));
    if (this.target.visible) points.push(this.target.position.clone());
    if (this.path) {
      const box = new THREE.Box3().setFromObject(this.path);
      points.push(box.min.clone(), box.max.clone());
    }
    if (this.visuals.visible && this.hasVisuals) {
      this.visuals.updateMatrixWorld(true);
      const box = new THREE.Box3().setFromObject(this.visuals);
      if (!box.isEmpty()) points.push(box.min.clone(), box.max.clone());
    }
    return points;
  }

  /** Aims the camera at the arm and the target from the usual direction, near enough that all
   *  of framedPoints() is in view with a margin. */
  resetCamera() {
    const points = this.framedPoints();
    const box = new THREE.Box3().setFromPoints(points);
    const centre = box.getCenter(new THREE.Vector3());
    // At least half the reach, so that the arm stays in view as it moves.
    const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, this.reach * 0.5);
    const vertical = THREE.MathUtils.degToRad(this.camera.fov) / 2;
    const horizontal = Math.atan(Math.tan(vertical) * this.camera.aspect);
    const distance = (radius * 1.15) / Math.sin(Math.min(vertical, horizontal));
    this.orbit.target.copy(centre);
    const from = new THREE.Vector3(1.25, -1.0, 0.8).normalize().multiplyScalar(distance);
    this.camera.position.copy(from).add(centre);
    this.camera.near = distance * 0.01;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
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
      this.renderer.render(this.scene, this.camera);
      this.labels.render(this.scene, this.camera);  // shows or hides each label's element
      if (this.built) {
        this.scene.updateMatrixWorld();
        const marks = [this.tool.position, ...this.joints.map((j) => j.position)];
        const w = Math.max(this.host.clientWidth, 1);
        const h = Math.max(this.host.clientHeight, 1);
        this.labelBoxes = placeLabels(this.allLabels, marks, this.camera, w, h);
        this.labels.render(this.scene, this.camera);  // again, with the places found
      }
      this.frameCount = (this.frameCount || 0) + 1;
    });
  }
}

/** window.__armkinScene: what the scene draws, read back from the three.js objects (metres,
 *  root frame), for the browser test. */
class SceneProbe {
  constructor(scene) { this.s = scene; }

  /** Every skeleton segment: its joint, kind, frames, whether it is drawn, and its end points
   *  as the mesh places them. */
  segments() {
    const s = this.s;
    s.scene.updateMatrixWorld(true);
    return (s.segments || []).map((mesh) => {
      const a = new THREE.Vector3(0, -0.5, 0).applyMatrix4(mesh.matrixWorld);
      const b = new THREE.Vector3(0, 0.5, 0).applyMatrix4(mesh.matrixWorld);
      let drawn = true;
      for (let o = mesh; o; o = o.parent) drawn = drawn && o.visible;
      return { ...mesh.userData.segment, drawn, from: a.toArray(), to: b.toArray() };
    });
  }

  /** Every frame: name and origin. */
  frames() {
    return (this.s.frames || []).map((f) => ({ name: f.name, position: f.triad.position.toArray() }));
  }

  /** The visuals drawn: frame, link, shape, mesh file, triangle count, world bounding box. */
  visuals() {
    const out = [];
    this.s.scene.updateMatrixWorld(true);
    this.s.visualGroups.forEach((group, frame) => group.children.forEach((placed) => {
      let triangles = 0;
      placed.traverse((o) => {
        if (o.isMesh) {
          const g = o.geometry;
          triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
        }
      });
      const box = new THREE.Box3().setFromObject(placed);
      const v = placed.userData.visual;
      out.push({ frame, link: v.link, shape: v.shape, mesh: v.mesh || null, triangles,
        min: box.min.toArray(), max: box.max.toArray() });
    }));
    return out;
  }

  /** The drawing mode, whether the skeleton and the visuals are visible, the warnings. */
  state() {
    const s = this.s;
    return { mode: s.mode, skeleton: s.skeleton.visible, visuals: s.visuals.visible,
      warnings: s.warnings, frames: s.frameCount || 0 };
  }

  /** Resolves once every visual has loaded or failed. */
  async visualsLoaded() { await this.s.visualsReady; return this.state(); }

  /** Normalised device coordinates of framedPoints() (all within [-1, 1] when in view). */
  framing() {
    const s = this.s;
    s.camera.updateMatrixWorld(true);
    return s.framedPoints().map((p) => p.project(s.camera).toArray());
  }

  /** The label boxes of the last frame drawn (px), with their text. */
  labels() { return this.s.labelBoxes || []; }

  /** The tool path drawn: its number of points and its bounding box (metres), or null. */
  path() {
    const p = this.s.path;
    if (!p) return null;
    const box = new THREE.Box3().setFromObject(p);
    return { points: p.userData.points, min: box.min.toArray(), max: box.max.toArray(), drawn: p.visible };
  }

  /** The tool's drawn position (metres). */
  tool() { return this.s.tool ? this.s.tool.position.toArray() : null; }

  /** The target's pose (API units) and the gizmo's mode. */
  target() { return { ...this.s.targetPose(), visible: this.s.target.visible, mode: this.s.drag.mode }; }

  /** Sets the target's orientation (quaternion [x, y, z, w]) as a rotation drag would, and tells
   *  the page, which solves for it. */
  rotateTarget(quaternion) {
    const s = this.s;
    s.target.quaternion.set(...quaternion);
    s.onTargetMoved?.(s.targetPose());
    s.onTargetReleased?.(s.targetPose());
  }
}
