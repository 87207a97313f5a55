// The trajectory player: plays the trajectory of `armkin serve --trajectory FILE`, or one planned
// from waypoints typed on the page (POST /api/trajectory, the options of `armkin trajectory`).
// Play/pause, a time slider, speed x0.25 to x4, the tool path in the 3D view, and plots of the
// joint positions, speeds and accelerations with their limits and a cursor at the current time.
// The robot is moved through the page's FK, as by the joint sliders. window.__armkinPlayer reads
// the player back (for tests).
import { getTrajectory, postTrajectory } from './api.js';
import { fmt } from './panels.js';
import { COLOURS, TimePlot } from './plots.js';

const $ = (id) => document.getElementById(id);

/** The index k of the last sample at or before `time` in the sorted times t (0 before t[0]). */
function sampleBefore(t, time) {
  let lo = 0, hi = t.length - 1;
  if (time >= t[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= time) lo = mid; else hi = mid;
  }
  return lo;
}

export class Player {
  /** `onPose(q)` moves the robot to joint values q (display units); `currentJoints()` gives the
   *  joints shown now; `scene` (or null) draws the tool path. */
  constructor(model, { onPose, currentJoints, scene }) {
    this.model = model;
    this.onPose = onPose;
    this.currentJoints = currentJoints;
    this.scene = scene;
    this.traj = null;
    this.time = 0;
    this.playing = false;
    this.plots = [];
    $('player-play').addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    $('player-time').addEventListener('input', (e) => { this.pause(); this.seek(Number(e.target.value)); });
    $('player-speed').addEventListener('change', (e) => { this.speed = Number(e.target.value); });
    this.speed = Number($('player-speed').value);
    $('player-add').addEventListener('click', () => this.addCurrentJoints());
    $('player-plan').addEventListener('click', () => this.plan());
    $('player-waypoints').placeholder = `one waypoint per line: ${model.joints.map((j) => `${j.name} [${j.unit}]`).join(', ')}`;
    new ResizeObserver(() => this.plots.forEach((p) => p.redraw())).observe($('player-plots'));
    window.__armkinPlayer = {
      state: () => ({ loaded: !!this.traj, time: this.time, playing: this.playing, speed: this.speed,
        samples: this.traj?.samples ?? 0, start: this.traj?.start ?? 0, duration: this.traj?.duration ?? 0,
        joints: this.traj?.joints.map((j) => j.name) ?? [], source: this.traj?.source ?? null,
        plots: this.plots.map((p) => ({ title: p.title, series: p.series.length })) }),
      at: (time) => this.at(time),
    };
  }

  /** Loads the server's trajectory (serve --trajectory), if it has one. */
  async loadServed() {
    const { trajectory } = await getTrajectory();
    if (trajectory) this.show(trajectory);
  }

  /** Shows a trajectory (the JSON of /api/trajectory) and moves the robot to its start. */
  show(traj) {
    this.pause();
    this.traj = traj;
    $('player').hidden = false;
    const file = traj.source.split('/').pop();
    const stop = traj.rows_without_values > 0 ? ' (up to its stop)' : '';
    $('player-source').textContent = traj.source === 'request' ? `planned on this page, ${traj.samples} samples`
      : `${file}, ${traj.samples} samples${stop}`;
    $('player-source').title = traj.source;
    const slider = $('player-time');
    slider.min = traj.start;
    slider.max = traj.start + traj.duration;
    const joints = traj.joints;
    const units = [...new Set(joints.map((j) => j.unit))];
    const per = (suffix) => units.map((u) => u + suffix).join(' | ');
    const limit = (v) => (v === null ? [null, null] : [-v, v]);
    const series = (values, limits) => values.map((v, i) => ({ values: v, lower: limits(i)[0], upper: limits(i)[1] }));
    this.plots = [
      new TimePlot($('plot-q'), 'joint positions', per(''), traj.t, series(traj.q, (i) => joints[i].limits)),
      new TimePlot($('plot-qd'), 'speeds, dashed: limits', per('/s'), traj.t, series(traj.qd, (i) => limit(joints[i].velocity_limit))),
      new TimePlot($('plot-qdd'), 'accelerations', per('/s²'), traj.t, series(traj.qdd, (i) => limit(joints[i].acceleration_limit))),
    ];
    this.legend = joints.map((j, i) => {
      const value = document.createElement('output');
      const item = document.createElement('span');
      item.className = 'item';
      item.dataset.joint = j.name;
      const swatch = document.createElement('i');
      swatch.style.background = COLOURS[i % COLOURS.length];
      item.append(swatch, `${j.name} `, value, ` ${j.unit}`);
      return { item, value, decimals: this.model.joints[i]?.decimals ?? 3 };
    });
    $('player-legend').replaceChildren(...this.legend.map((l) => l.item));
    this.scene?.showPath(traj.path);
    this.seek(traj.start);
    document.body.dataset.trajectory = String(Number(document.body.dataset.trajectory || 0) + 1);
  }

  /** The joint values at `time` (s), linear between samples (exact at a sample time). */
  at(time) {
    const { t, q } = this.traj;
    const k = sampleBefore(t, time);
    if (k === t.length - 1 || t[k + 1] <= t[k] || time <= t[k]) return q.map((joint) => joint[k]);
    const f = (time - t[k]) / (t[k + 1] - t[k]);
    return q.map((joint) => joint[k] + f * (joint[k + 1] - joint[k]));
  }

  /** Moves to `time` (s, clamped to the trajectory): slider, clock, cursors, legend, robot. */
  seek(time) {
    const { start, duration } = this.traj;
    this.time = Math.min(Math.max(time, start), start + duration);
    $('player-time').value = this.time;
    $('player-clock').textContent = `${fmt(this.time - start, 2)} / ${fmt(duration, 2)} s`;
    this.plots.forEach((p) => p.setCursor(this.time));
    const q = this.at(this.time);
    this.legend.forEach((l, i) => { l.value.textContent = fmt(q[i], l.decimals); });
    this.onPose(q);
  }

  play() {
    if (!this.traj || this.playing) return;
    const { start, duration } = this.traj;
    if (this.time >= start + duration) this.seek(start);  // from the start again
    this.playing = true;
    $('player-play').textContent = 'pause';
    let last = performance.now();
    const step = (now) => {
      if (!this.playing) return;
      this.seek(this.time + ((now - last) / 1000) * this.speed);
      last = now;
      if (this.time >= start + duration) this.pause();
      else requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    $('player-play').textContent = 'play';
  }

  /** Appends the joints shown now as a waypoint line. */
  addCurrentJoints() {
    const box = $('player-waypoints');
    const line = this.currentJoints().map((v, i) => fmt(v, this.model.joints[i].decimals)).join(', ');
    box.value = `${box.value.trim() ? `${box.value.replace(/\s+$/, '')}\n` : ''}${line}`;
  }

  say(status, text) {
    const message = $('player-message');
    message.dataset.status = status;
    message.textContent = text;
    message.classList.toggle('shown', text !== '');
  }

  /** Plans through the typed waypoints (POST /api/trajectory) and shows the result. */
  async plan() {
    const lines = $('player-waypoints').value.split('\n').map((l) => l.trim()).filter((l) => l !== '');
    const to = lines.map((l) => l.split(/[\s,;]+/).filter((c) => c !== '').map(Number));
    const n = this.model.joints.length;
    const bad = to.findIndex((w) => w.length !== n || !w.every(Number.isFinite));
    if (to.length === 0 || bad >= 0) {
      this.say('error', to.length === 0 ? 'Type one waypoint per line (or press "add the current joints").'
        : `Line ${bad + 1}: expected ${n} numbers (${this.model.joints.map((j) => j.name).join(', ')}).`);
      return;
    }
    const rate = Number($('player-rate').value);
    try {
      const { trajectory } = await postTrajectory({ to, profile: $('player-profile').value, rate });
      this.say('solved', `Planned: ${trajectory.samples} samples, ${fmt(trajectory.duration, 2)} s.`);
      this.show(trajectory);
    } catch (e) {
      this.say('error', e.message);
    }
  }
}
