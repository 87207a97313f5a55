#!/usr/bin/env node
// The viewer on many models in headless Chromium: every built-in robot, DH files and URDFs (a
// SCARA, PR2 with --tip, UR5 and Panda with their meshes, and a URDF written here with every kind
// of visual). For each, one page of one browser, read through the page's test hook
// (window.__armkinScene): every segment of the skeleton that POST /api/fk describes is drawn
// where it says and connects each frame to its parent; the camera frames the arm; no two labels
// overlap; the visuals load (or fall back to the skeleton with a warning naming the file). Then
// full-pose IK, the closest approach of a failed solve, stale messages, field widths, SI units.
//   node tests/browser/models.test.mjs path/to/armkin [screenshot-folder]
//   (ARMKIN_VIEWER_MODELS=REGEX: only the models whose name matches)
// Exit 0 pass, 1 fail, 77 skip (no Chromium). A few seconds per model.
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { check, chromiumOrExit, failureCount, launch, repo, startServer, stopServer } from './common.mjs';

const armkin = process.argv[2];
const shots = process.argv[3] || '';
const work = mkdtempSync(path.join(tmpdir(), 'armkin-models-'));
const data = path.join(repo, 'data', 'robots');
const meshes = path.join(data, 'meshes', 'example-robot-data', 'robots');
const chromium = await chromiumOrExit();
const browser = await launch(chromium);
const watchdog = setTimeout(() => { console.log('not ok - the test took longer than 1200 s'); process.exit(1); }, 1_200_000);

/** `armkin ARGS --json` parsed. */
const armkinJson = (...args) => {
  try {
    return JSON.parse(execFileSync(armkin, [...args, '--json'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
  } catch (e) {
    if (e.stdout) return JSON.parse(e.stdout);
    throw e;
  }
};

// A URDF with every kind of visual: box, cylinder and sphere with origins and colours, an OBJ
// (relative path), an STL (file://, scaled), a COLLADA mesh (package://, through --package-path)
// and a mesh that does not exist.
const obj = ['v 0 0 0', 'v 0.1 0 0', 'v 0 0.1 0', 'v 0 0 0.1', 'f 1 3 2', 'f 1 2 4', 'f 1 4 3', 'f 2 3 4'].join('\n');
writeFileSync(path.join(work, 'tetra.obj'), `${obj}\n`);
copyFileSync(path.join(meshes, 'panda_description', 'meshes', 'collision', 'link0.stl'), path.join(work, 'link0.stl'));
const visualsUrdf = path.join(work, 'visuals.urdf');
writeFileSync(visualsUrdf, `<?xml version="1.0"?>
<robot name="visuals_test">
  <material name="red"><color rgba="0.9 0.1 0.1 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.3 0.2 0.1"/></geometry><material name="red"/></visual>
    <visual><geometry><mesh filename="file://${path.join(work, 'link0.stl')}" scale="0.5 0.5 0.5"/></geometry></visual>
  </link>
  <link name="upper">
    <visual><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.4"/></geometry>
      <material name="blue"><color rgba="0.1 0.2 0.9 1"/></material></visual>
    <visual><geometry><mesh filename="tetra.obj"/></geometry></visual>
  </link>
  <link name="lower">
    <visual><geometry><sphere radius="0.05"/></geometry><material name="red"/></visual>
    <visual><geometry><mesh filename="package://ur_description/meshes/ur5/visual/wrist3.dae"/></geometry></visual>
  </link>
  <link name="flange">
    <visual><geometry><mesh filename="package://nowhere/missing_part.stl"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="lower"/><child link="flange"/><origin xyz="0.2 0 0"/></joint>
</robot>
`);

/** Union-find over points that coincide within `tol`. */
function components(tol) {
  const points = [];
  const parent = [];
  const find = (i) => (parent[i] === i ? i : (parent[i] = find(parent[i])));
  const node = (p) => {
    let k = points.findIndex((q) => Math.hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]) < tol);
    if (k < 0) { k = points.push(p) - 1; parent.push(k); }
    return k;
  };
  return { node, find, join: (a, b) => { parent[find(node(a))] = find(node(b)); } };
}

/** The checks every model gets; `expect` says what its visuals should be. */
// ARMKIN_VIEWER_MODELS=REGEX runs only the models whose name matches (for debugging).
const only = process.env.ARMKIN_VIEWER_MODELS ? new RegExp(process.env.ARMKIN_VIEWER_MODELS) : null;

async function checkModel(name, args, expect = {}) {
  if (only && !only.test(name)) return null;
  const t0 = Date.now();
  const server = await startServer(armkin, args);
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    return await checkOnPage(name, expect, server, page);
  } catch (e) {
    check(false, `${name}: ${e.message.split('\n')[0]}`);
    return null;
  } finally {
    await page.close();
    const code = await stopServer(server);
    check(code === 0, `${name}: the server stops cleanly`, server.stderr());
    console.log(`# ${name}: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  }
}

async function checkOnPage(name, expect, server, page) {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(server.url);
  // Generous: on a loaded machine a page with 10 MB of COLLADA takes long to parse.
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 150_000 });
  const ready = await page.evaluate(() => document.body.dataset.ready);
  if (!check(ready === 'true', `${name}: the page loads`, await page.textContent('#status'))) return null;
  const state = await page.evaluate(() => window.__armkinScene.visualsLoaded());
  const model = await (await fetch(`${server.url}api/model`)).json();
  const home = model.joints.map((j) => j.home);
  const fk = await (await fetch(`${server.url}api/fk`, { method: 'POST', body: JSON.stringify({ q: home }) })).json();
  const m = model.units.length === 'mm' ? 1e-3 : 1;
  const tol = 1e-6 * Math.max(1, model.reach * m);

  // The skeleton: what the API describes is what is drawn, and it connects every frame.
  if (model.visuals.length) await page.selectOption('#show-robot', 'both');
  const drawn = await page.evaluate(() => window.__armkinScene.segments());
  const near = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < tol;
  const scaled = (p) => p.map((x) => x * m);
  const mismatched = fk.skeleton.segments.filter((s, i) => {
    const d = drawn[i];
    const length = Math.hypot(...s.to.map((x, k) => (x - s.from[k]) * m));
    return !d || d.joint !== s.joint || d.kind !== s.kind ||
      (length > tol && !(d.drawn && near(d.from, scaled(s.from)) && near(d.to, scaled(s.to))));
  });
  check(drawn.length === fk.skeleton.segments.length && mismatched.length === 0,
    `${name}: all ${fk.skeleton.segments.length} skeleton segments are drawn where /api/fk puts them`,
    `drawn ${drawn.length}; wrong: ${mismatched.map((s) => `${s.kind} of ${s.joint}`).join(', ')}`);
  const frames = await page.evaluate(() => window.__armkinScene.frames());
  const graph = components(tol);
  for (const d of drawn) if (d.drawn) graph.join(d.from, d.to);
  const position = new Map(frames.map((f) => [f.name, f.position]));
  const loose = model.frames.filter((f) => f.parent &&
    graph.find(graph.node(position.get(f.name))) !== graph.find(graph.node(position.get(f.parent))));
  check(loose.length === 0, `${name}: every frame is joined to its parent by drawn links (${frames.length} frames)`,
    `not joined: ${loose.map((f) => `${f.parent} -> ${f.name}`).join(', ')}`);

  // The camera shows the whole arm on load.
  const outside = (await page.evaluate(() => window.__armkinScene.framing()))
    .filter((p) => Math.abs(p[0]) > 1 || Math.abs(p[1]) > 1);
  check(outside.length === 0, `${name}: the camera frames every frame, the tool and the visuals on load`,
    JSON.stringify(outside));

  // Labels, all of them shown: none overlaps another.
  await page.selectOption('#show-labels', 'all');
  await page.waitForTimeout(100);
  const boxes = await page.evaluate(() => window.__armkinScene.labels());
  const clashes = [];
  boxes.forEach((a, i) => boxes.slice(i + 1).forEach((b) => {
    const dx = Math.min(a.box[2], b.box[2]) - Math.max(a.box[0], b.box[0]);
    const dy = Math.min(a.box[3], b.box[3]) - Math.max(a.box[1], b.box[1]);
    if (dx > 1 && dy > 1) clashes.push(`'${a.text}' / '${b.text}'`);
  }));
  check(boxes.length > 0 && clashes.length === 0, `${name}: ${boxes.length} labels, none over another`, clashes.join(', '));

  // Visuals.
  const visuals = await page.evaluate(() => window.__armkinScene.visuals());
  // fromApi: as many as the API lists with a shape or a served mesh (PR2: its meshes are not shipped).
  const wantShown = expect.fromApi ? model.visuals.filter((v) => v.shape !== 'mesh' || v.url).length : expect.shown ?? 0;
  check(visuals.length === wantShown && visuals.every((v) => v.shape !== 'mesh' || v.triangles > 0),
    `${name}: ${wantShown} visuals drawn${wantShown ? ', every mesh with triangles' : ''}`,
    `drawn ${visuals.length}: ${visuals.map((v) => `${v.link} ${v.shape} ${v.triangles}`).join(', ')}`);
  const missing = expect.fromApi
    ? model.visuals.filter((v) => v.shape === 'mesh' && !v.url).map((v) => v.mesh).filter((f, i, all) => all.indexOf(f) === i)
    : expect.missing ?? [];
  const warningsOk = state.warnings.length === missing.length &&
    missing.every((file) => state.warnings.filter((w) => w.includes(file)).length === 1);
  check(warningsOk, `${name}: ${missing.length ? `one warning per missing mesh (${missing.length})` : 'no mesh warnings'}`,
    state.warnings.join(' | '));
  if (missing.length) {
    const text = await page.textContent('#view-warning');
    check(missing.every((f) => text.includes(f)) && await page.locator('#view-warning').isVisible(),
      `${name}: the page says which mesh files are missing`, text);
    await page.selectOption('#show-robot', 'visuals');
    const s = await page.evaluate(() => window.__armkinScene.state());
    check(s.skeleton && s.visuals, `${name}: with a mesh missing, "visuals" still draws the skeleton`);
  } else if (model.visuals.length) {
    await page.selectOption('#show-robot', 'visuals');
    const s1 = await page.evaluate(() => window.__armkinScene.state());
    await page.selectOption('#show-robot', 'skeleton');
    const s2 = await page.evaluate(() => window.__armkinScene.state());
    check(!s1.skeleton && s1.visuals && s2.skeleton && !s2.visuals, `${name}: the toggle shows visuals or the skeleton`);
    await page.selectOption('#show-robot', 'visuals');
  } else {
    check(await page.isDisabled('#show-robot'), `${name}: no visuals, the skeleton only (toggle disabled)`);
  }
  if (expect.test) await expect.test(page, server, model);
  if (shots) {
    await page.selectOption('#show-labels', model.dof <= 4 ? 'all' : 'joints');
    await page.waitForTimeout(200);
    await page.screenshot({ path: path.join(shots, `${name.replace(/[^a-z0-9_.-]+/gi, '_')}.png`) });
  }
  check(errors.length === 0, `${name}: no errors in the page`, errors.join('; '));
  return model;
}

const counter = (page, name) => page.evaluate((n) => Number(document.body.dataset[n] || 0), name);
async function settle(page, name, before) {
  await page.waitForFunction(([n, b]) => Number(document.body.dataset[n] || 0) > b, [name, before], { timeout: 10_000 });
  await page.waitForTimeout(150);
}
async function solveTyped(page, values) {
  for (const [id, v] of Object.entries(values)) await page.fill(`#${id}`, String(v));
  const before = await counter(page, 'ikDone');
  await page.click('#ik-solve');
  await settle(page, 'ikDone', before);
}
const readout = (page) => page.evaluate(() => ['x', 'y', 'z', 'roll', 'pitch', 'yaw']
  .map((a) => Number(document.getElementById(`pose-${a}`).textContent)));

/** UR5: full-pose targets typed and rotated, position only, the closest approach, stale
 *  messages, field widths, reset view. */
async function ur5Interactions(page, server, model) {
  const q = ['10', '-40', '60', '-30', '90', '20'];
  const goal = armkinJson('fk', '--urdf', path.join(data, 'ur5.urdf'), '--tip', 'tool0', ...q);
  const requests = [];
  page.on('request', (r) => { if (r.url().endsWith('/api/ik')) requests.push(JSON.parse(r.postData())); });
  check(!(await page.isChecked('#ik-position-only')), 'ur5: a 6-joint arm starts with full-pose targets');
  await solveTyped(page, { 'ik-x': goal.position[0], 'ik-y': goal.position[1], 'ik-z': goal.position[2],
    'ik-roll': goal.rpy[0], 'ik-pitch': goal.rpy[1], 'ik-yaw': goal.rpy[2] });
  let shown = await readout(page);
  const near = (a, b, t) => a.every((x, i) => Math.abs(x - b[i]) < t);
  check(await page.getAttribute('#ik-message', 'data-status') === 'solved' &&
    near(shown.slice(0, 3), goal.position, 2e-3) && near(shown.slice(3), goal.rpy, 2e-3),
  'ur5: a typed position and roll/pitch/yaw is solved as a full pose', `readout ${shown} vs ${goal.position} ${goal.rpy}`);
  check(requests.at(-1)?.rpy?.length === 3, 'ur5: the request carries the orientation', JSON.stringify(requests.at(-1)));

  // Rotate mode: the gizmo turns the target; the arm follows its orientation.
  await page.check('#ik-drag');
  await page.selectOption('#ik-gizmo', 'rotate');
  check((await page.evaluate(() => window.__armkinScene.target())).mode === 'rotate', 'ur5: the gizmo has a rotate mode');
  const other = armkinJson('fk', '--urdf', path.join(data, 'ur5.urdf'), '--tip', 'tool0', '10', '-40', '60', '-30', '60', '50');
  const before = await counter(page, 'ikDone');
  await page.evaluate((quaternion) => window.__armkinScene.rotateTarget(quaternion), other.quaternion);
  await settle(page, 'ikDone', before);
  shown = await readout(page);
  const last = requests.at(-1);
  check(last?.quaternion?.length === 4 && await page.getAttribute('#ik-message', 'data-status') === 'solved' &&
    near(shown.slice(3), other.rpy, 2e-3) && near(shown.slice(0, 3), goal.position, 2e-3),
  'ur5: rotating the target solves for the new orientation at the same position', `readout ${shown}; rpy wanted ${other.rpy}`);
  const angles = await Promise.all(['ik-roll', 'ik-pitch', 'ik-yaw'].map((id) => page.inputValue(`#${id}`)));
  check(near(angles.map(Number), other.rpy, 2e-3), 'ur5: the roll/pitch/yaw boxes follow the rotated target', `${angles}`);
  await page.uncheck('#ik-drag');

  // Position only, as an explicit choice.
  await page.check('#ik-position-only');
  await solveTyped(page, { 'ik-x': 300, 'ik-y': 200, 'ik-z': 400 });
  check(requests.at(-1) && !('rpy' in requests.at(-1)) && !('quaternion' in requests.at(-1)) &&
    await page.isDisabled('#ik-roll') && await page.getAttribute('#ik-message', 'data-status') === 'solved',
  'ur5: "position only" sends the position alone', JSON.stringify(requests.at(-1)));

  // A failed solve: the closest approach is apart from the solutions; every length in mm.
  await solveTyped(page, { 'ik-x': 3000, 'ik-y': 0, 'ik-z': 0 });
  const message = await page.textContent('#ik-message');
  check(await page.locator('#ik-solutions li').count() === 0 && await page.locator('#ik-closest').isVisible() &&
    /Closest approach/.test(await page.textContent('#ik-closest')),
  'ur5: an unreachable target lists no solution, and the closest approach apart', message);
  check(/mm/.test(message) && !/\d m\b/.test(message), 'ur5: the message gives its lengths in mm, not m', message);
  await page.click('#ik-from-tool');
  check(await page.locator('#ik-message').isHidden() && await page.locator('#ik-closest').isHidden(),
    'ur5: "target = tool" clears the old message and the closest approach');

  // Boxes wide enough for the longest value of the unit.
  await page.uncheck('#ik-position-only');
  const longest = `-${'9'.repeat(String(Math.floor(model.reach)).length)}.${'9'.repeat(model.decimals.length)}`;
  const cut = [];
  for (const id of ['ik-x', 'ik-y', 'ik-z', 'ik-roll']) {
    const value = id === 'ik-roll' ? `-179.${'9'.repeat(model.decimals.angle)}` : longest;
    await page.fill(`#${id}`, value);
    if (await page.$eval(`#${id}`, (e) => e.scrollWidth > e.clientWidth)) cut.push(`${id} ${value}`);
  }
  check(cut.length === 0, `ur5: the IK boxes show ${longest} whole`, cut.join(', '));

  // Reset view after turning the camera away frames the arm and the target again.
  const box = await page.locator('#canvas-host canvas').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down({ button: 'right' });
  await page.mouse.move(box.x + box.width * 0.95, box.y + box.height * 0.95, { steps: 6 });
  await page.mouse.up({ button: 'right' });
  await page.mouse.wheel(0, -1500);
  await page.waitForTimeout(100);
  await page.click('#reset-camera');
  await page.waitForTimeout(100);
  const outside = (await page.evaluate(() => window.__armkinScene.framing()))
    .filter((p) => Math.abs(p[0]) > 1 || Math.abs(p[1]) > 1);
  check(outside.length === 0, 'ur5: "reset view" frames the arm and the target again', JSON.stringify(outside));
}

/** RRP: picking a solution by click; SI units in the legend and the readout. */
async function rrpSolutions(page) {
  await solveTyped(page, { 'ik-x': 68.4, 'ik-y': 12.0, 'ik-z': 703.9 });
  const ik = armkinJson('ik', '--all', '68.4', '12.0', '703.9');
  await page.click('#ik-solutions li:nth-child(2) button');
  await page.waitForTimeout(300);
  const boxes = await Promise.all([0, 1, 2].map((i) => page.inputValue(`#joint-${i}-value`)));
  check(boxes.map(Number).every((v, i) => Math.abs(v - ik.solutions[1].q[i]) < 1e-3),
    'rrp: a click on solution #2 puts the arm in it', `${boxes} vs ${ik.solutions[1].q}`);
}

async function siUnits(page) {
  const legend = await page.textContent('#view-legend');
  check(/grid 0\.\d*[1-9] m|grid [1-9]\d* m/.test(legend), 'SI: the legend gives the grid cell in m, not "0 m"', legend);
  // Each value narrower than its cell less the 10 px padding that keeps it from the previous one.
  const crowded = await page.$$eval('table.readout output', (outputs) => outputs
    .filter((o) => o.getBoundingClientRect().width > o.parentElement.clientWidth - 10 ||
      o.parentElement.scrollWidth > o.parentElement.clientWidth).map((o) => o.id));
  const texts = await page.$$eval('table.readout output', (outputs) => outputs.map((o) => o.textContent));
  check(crowded.length === 0 && texts.every((t) => /^-?\d+\.\d+$/.test(t)),
    'SI: every pose readout value fits its cell with room to spare', `${crowded} ${texts}`);
}

const robots = execFileSync(armkin, ['robots'], { encoding: 'utf8' }).split('\n')
  .slice(1).map((l) => l.trim().split(/\s+/)[0]).filter((n) => /^[a-z0-9_]+$/.test(n));
check(robots.length >= 8, `armkin robots lists ${robots.length} built-ins: ${robots.join(' ')}`);
for (const robot of robots) await checkModel(robot, ['--robot', robot], robot === 'rrp' ? { test: rrpSolutions } : {});
await checkModel('rrp SI', ['--robot', 'rrp', '--length', 'm', '--angle', 'rad'], { test: siUnits });
await checkModel('puma560.dh', ['--dh', path.join(data, 'puma560.dh')]);
await checkModel('stanford_arm.dh', ['--dh', path.join(data, 'stanford_arm.dh')]);
await checkModel('scara_dtu.urdf', ['--urdf', path.join(data, 'scara_dtu.urdf')],
  { missing: ['base.dae', 'link1.dae', 'link2.dae', 'link3.dae'] });
await checkModel('pr2.urdf --tip r_gripper_tool_frame',
  ['--urdf', path.join(data, 'pr2.urdf'), '--tip', 'r_gripper_tool_frame'], { fromApi: true });
await checkModel('ur5.urdf', ['--urdf', path.join(data, 'ur5.urdf'), '--tip', 'tool0'], { shown: 7, test: ur5Interactions });
await checkModel('panda.urdf', ['--urdf', path.join(data, 'panda.urdf'), '--tip', 'panda_hand'], { shown: 9 });
await checkModel('visuals.urdf', ['--urdf', visualsUrdf, '--package-path', meshes],
  { shown: 6, missing: ['missing_part.stl'] });

await browser.close();
clearTimeout(watchdog);
rmSync(work, { recursive: true, force: true });
console.log(failureCount() === 0 ? 'viewer models test: all checks passed' : `viewer models test: ${failureCount()} check(s) failed`);
process.exit(failureCount() === 0 ? 0 : 1);
