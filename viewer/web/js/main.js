// armkin viewer: wires the API, the 3D view and the panels together.
import { getModel, getWorkspace, postFk, postIk } from './api.js';
import { IkPanel, JointPanel, PoseReadout, RecordTable, fmt } from './panels.js';
import { Player } from './player.js';

const $ = (id) => document.getElementById(id);

function setStatus(text, error = false) {
  const status = $('status');
  status.textContent = text;
  status.classList.toggle('error', error);
}

/** The 3D view, or null (with the reason on the page) when WebGL or three.js is unavailable. */
async function createScene(model, callbacks) {
  try {
    const { RobotScene } = await import('./scene.js');
    return new RobotScene($('canvas-host'), model, callbacks);
  } catch (e) {
    const message = $('view-message');
    message.hidden = false;
    message.textContent = `The 3D view could not start (${e.message}). The sliders, the pose ` +
      'readout, inverse kinematics and recording still work.';
    return null;
  }
}

async function start() {
  const model = await getModel();
  document.title = `armkin viewer: ${model.name}`;
  $('model-name').textContent = model.name;
  $('model-description').textContent = model.description;
  $('model-units').textContent = `lengths in ${model.units.length}, angles in ${model.units.angle}`;
  $('ik-unit').textContent = model.units.length;
  $('ik-angle-unit').textContent = model.units.angle;
  $('ik-solver').textContent = model.ik.available ? model.ik.solver : 'no solver for this model';

  let q = model.joints.map((j) => j.home);
  let scene = null;  // the 3D view, once it starts
  let lastFk = null;
  let ik = null;  // the last IK answer

  // FK: one request in flight at a time; the newest joint values always get drawn last.
  let fkBusy = false;
  let fkAgain = false;
  async function refresh() {
    if (fkBusy) { fkAgain = true; return; }
    fkBusy = true;
    try {
      do {
        fkAgain = false;
        const fk = await postFk(q);
        lastFk = fk;
        readout.show(fk);
        joints.markOutside(fk.limit_violations.map((v) => v.joint));
        scene?.update(fk);
        setStatus(`connected: ${location.host}, model ${model.name}`);
      } while (fkAgain);
    } catch (e) {
      setStatus(e.message, true);
    } finally {
      fkBusy = false;
      document.body.dataset.fkDone = String(Number(document.body.dataset.fkDone || 0) + 1);
    }
  }

  const joints = new JointPanel($('joints'), model, (values) => {
    q = values;
    ikPanel.mark(-1);
    refresh();
  });
  const readout = new PoseReadout(model);
  const records = new RecordTable(model);
  const ikPanel = new IkPanel(model, (solution) => {
    q = [...solution.q];
    joints.set(q);
    ikPanel.mark(ik ? ik.solutions.indexOf(solution) : -1);
    refresh();
  });

  // IK: from the typed target, or from dragging the target in the view. Arms of 6 joints or
  // more get full-pose targets unless "position only" is ticked.
  const targetInputs = ['ik-x', 'ik-y', 'ik-z'].map($);
  const angleInputs = ['ik-roll', 'ik-pitch', 'ik-yaw'].map($);
  // Boxes wide enough for the longest value: sign, the digits of twice the reach (lengths) or of
  // 180 (angles), the point, the decimals, and room for the caret.
  const digits = (x) => String(Math.floor(Math.abs(x))).length;
  const lengthChars = 1 + digits(model.reach * 2) + 1 + model.decimals.length + 0.5;
  const angleChars = 1 + digits(model.units.angle === 'deg' ? 180 : 3.2) + 1 + model.decimals.angle + 0.5;
  targetInputs.forEach((input) => { input.style.width = `${lengthChars}ch`; });
  angleInputs.forEach((input) => { input.style.width = `${angleChars}ch`; });
  const positionOnly = $('ik-position-only');
  positionOnly.checked = model.dof < 6;
  const orientationShown = () => {
    angleInputs.forEach((input) => { input.disabled = positionOnly.checked; });
    scene?.setTargetOrientationShown(!positionOnly.checked);
  };
  positionOnly.addEventListener('change', orientationShown);
  /** The request for the typed target, or null (with a message) when a box is not a number. */
  function typedTarget() {
    const target = targetInputs.map((input) => Number(input.value));
    if (targetInputs.some((input) => input.value.trim() === '') || !target.every(Number.isFinite)) {
      ikPanel.say('error', 'Type the target as three numbers x, y, z.');
      return null;
    }
    if (positionOnly.checked) return { target };
    const rpy = angleInputs.map((input) => Number(input.value || 0));
    if (!rpy.every(Number.isFinite)) {
      ikPanel.say('error', 'Type the orientation as three numbers roll, pitch, yaw (or tick "position only").');
      return null;
    }
    return { target, rpy };
  }
  /** The request for a target dragged in the view. */
  const draggedTarget = (pose) => (positionOnly.checked ? { target: pose.position }
    : { target: pose.position, quaternion: pose.quaternion });
  let ikBusy = false;
  let ikAgain = null;
  async function solve(target) {
    if (!model.ik.available) {
      ikPanel.say('error', `This model has no IK solver (${model.ik.solver}); move the joints with the sliders.`);
      return;
    }
    if (ikBusy) { ikAgain = target; return; }
    ikBusy = true;
    try {
      for (let t = target; t; t = ikAgain, ikAgain = null) {
        const answer = await postIk(t, $('ik-seed').checked ? q : undefined);
        ik = answer;
        ikPanel.show(answer);
        scene?.setTarget(answer.target, answer.target_quaternion || null, answer.status);
        if (answer.target_rpy) {
          angleInputs.forEach((input, i) => { input.value = fmt(answer.target_rpy[i], model.decimals.angle); });
        }
        if (answer.preferred !== null) {
          q = [...answer.solutions[answer.preferred].q];
          joints.set(q);
          ikPanel.mark(answer.preferred);
          await refresh();
        }
      }
    } catch (e) {
      ikPanel.say('error', e.message);
    } finally {
      ikBusy = false;
      ikAgain = null;
      document.body.dataset.ikDone = String(Number(document.body.dataset.ikDone || 0) + 1);
    }
  }

  scene = await createScene(model, {
    onTargetMoved(pose) {
      targetInputs.forEach((input, i) => { input.value = fmt(pose.position[i], model.decimals.length); });
      solve(draggedTarget(pose));
    },
    onTargetReleased(pose) { solve(draggedTarget(pose)); },
  });
  orientationShown();

  $('ik-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const request = typedTarget();
    if (request) solve(request);
  });
  // The target at the tool: position and orientation; the last answer no longer applies.
  function targetAtTool() {
    targetInputs.forEach((input, i) => { input.value = fmt(lastFk.position[i], model.decimals.length); });
    angleInputs.forEach((input, i) => { input.value = fmt(lastFk.rpy[i], model.decimals.angle); });
    scene?.setTarget(lastFk.position, lastFk.quaternion, null);
    ik = null;
    ikPanel.clear();
  }
  $('ik-from-tool').addEventListener('click', () => { if (lastFk) targetAtTool(); });
  $('ik-drag').addEventListener('change', (e) => {
    if (e.target.checked && lastFk && !ik) targetAtTool();
    scene?.setDragEnabled(e.target.checked, $('ik-gizmo').value);
  });
  $('ik-gizmo').addEventListener('change', (e) => {
    if (e.target.value === 'rotate' && positionOnly.checked) {
      positionOnly.checked = false;  // rotating the target asks for its orientation
      orientationShown();
    }
    scene?.setDragEnabled($('ik-drag').checked, e.target.value);
  });
  $('home').addEventListener('click', () => {
    q = model.joints.map((j) => j.home);
    joints.set(q);
    ikPanel.mark(-1);
    refresh();
  });

  // Recording: the seed's `pos` vector, one row per press.
  $('record').addEventListener('click', () => {
    if (!lastFk) return;
    records.add(lastFk);
    $('download-csv').disabled = false;
    $('clear-records').disabled = false;
  });
  $('clear-records').addEventListener('click', () => {
    records.clear();
    $('download-csv').disabled = true;
    $('clear-records').disabled = true;
  });
  $('download-csv').addEventListener('click', () => {
    const blob = new Blob([records.csv()], { type: 'text/csv' });
    const link = document.createElement('a');
    link.href = URL.createObjectURL(blob);
    link.download = `armkin-${model.name}-poses.csv`;
    link.click();
    setTimeout(() => URL.revokeObjectURL(link.href), 1000);
  });

  // View options.
  $('show-frames').addEventListener('change', (e) => scene?.setFramesVisible(e.target.checked));
  // Many joints make many labels: frames are named only on small arms unless asked for.
  $('show-labels').value = model.dof <= 4 ? 'all' : 'joints';
  scene?.setLabels($('show-labels').value);
  $('show-labels').addEventListener('change', (e) => scene?.setLabels(e.target.value));
  $('reset-camera').addEventListener('click', () => scene?.resetCamera());
  scene?.visualsReady.then(() => scene.resetCamera());  // frame the meshes too, once loaded
  $('show-workspace').addEventListener('change', async (e) => {
    if (!e.target.checked) { scene?.showWorkspace(null); return; }
    try {
      const ws = await getWorkspace(4000);
      if ($('show-workspace').checked) scene?.showWorkspace(ws.points);
      setStatus(`workspace: ${ws.samples} tool positions at random joint values within the limits`);
    } catch (err) {
      setStatus(err.message, true);
    }
  });
  if (scene) {
    const L = model.units.length;
    const cell = scene.cell / scene.toMetres;  // 1, 2 or 5 times a power of ten
    $('view-legend').innerHTML = `axes <span class="x">x</span> <span class="y">y</span> ` +
      `<span class="z">z</span> · grid ${fmt(cell, Math.max(0, -Math.floor(Math.log10(cell) + 1e-9)))} ${L} · ` +
      'drag to turn, wheel to zoom, right-drag to pan';
  }
  // What is drawn: the URDF's visuals (when it has any), the skeleton, or both.
  const robotSelect = $('show-robot');
  robotSelect.value = scene?.hasVisuals ? 'visuals' : 'skeleton';
  robotSelect.disabled = !scene?.hasVisuals;
  robotSelect.title = scene?.hasVisuals ? robotSelect.title : 'This model has no URDF visuals: the skeleton is drawn';
  robotSelect.addEventListener('change', (e) => scene?.setMode(e.target.value));
  scene?.visualsReady.then((problems) => {
    if (problems.length === 0) return;
    // One line naming every file; the full sentences (where each was looked for) unfold below.
    const files = problems.map((p) => (p.match(/^mesh '([^']*)'/) || [])[1] || p);
    const details = document.createElement('details');
    const summary = document.createElement('summary');
    summary.textContent = `${problems.length} mesh file${problems.length === 1 ? '' : 's'} not shown ` +
      `(the skeleton is drawn): ${files.join(', ')}`;
    details.append(summary, ...problems.map((p) => Object.assign(document.createElement('div'), { textContent: p })));
    const box = $('view-warning');
    box.replaceChildren(details);
    box.hidden = false;
  });
  // The trajectory player: the served trajectory (serve --trajectory), or one planned here.
  const player = new Player(model, {
    onPose(values) {
      q = values;
      joints.set(q);
      ikPanel.mark(-1);
      refresh();
    },
    currentJoints: () => q,
    scene,
  });
  try {
    await player.loadServed();
  } catch (e) {
    setStatus(e.message, true);
  }
  joints.set(q);
  await refresh();
  if (lastFk) {  // the IK boxes start at the tool pose
    targetInputs.forEach((input, i) => { input.value = fmt(lastFk.position[i], model.decimals.length); });
    angleInputs.forEach((input, i) => { input.value = fmt(lastFk.rpy[i], model.decimals.angle); });
  }
  document.body.dataset.ready = 'true';
}

start().catch((e) => {
  setStatus(`could not start: ${e.message}`, true);
  document.body.dataset.ready = 'error';
});
