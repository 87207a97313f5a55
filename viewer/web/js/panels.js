// The panels beside the view: joint sliders, the tool-pose readout, the IK answer, the record
// table. They show API values as they come, formatted with their units.

/** `value` with `decimals` decimals; "-0.000" shows as "0.000". */
export function fmt(value, decimals) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '–';
  const text = value.toFixed(decimals);
  return /^-0\.?0*$/.test(text) ? text.slice(1) : text;
}

function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'class') node.className = v;
    else if (k === 'text') node.textContent = v;
    else node.setAttribute(k, v);
  }
  node.append(...children);
  return node;
}

/** One slider and one number box per joint, within the model's ranges. */
export class JointPanel {
  constructor(host, model, onChange) {
    this.model = model;
    this.rows = model.joints.map((joint, i) => {
      const [lo, hi] = joint.range;
      const range = el('input', { type: 'range', id: `joint-${i}-range`, min: lo, max: hi, step: 'any',
        'aria-label': `${joint.name} slider` });
      const number = el('input', { type: 'number', id: `joint-${i}-value`, step: 'any',
        'aria-label': `${joint.name} in ${joint.unit}` });
      const limits = joint.limits[0] === null && joint.limits[1] === null
        ? `${joint.type}, unlimited (slider ${fmt(lo, 0)} to ${fmt(hi, 0)} ${joint.unit})`
        : `${joint.type}, ${fmt(joint.limits[0], 1)} to ${fmt(joint.limits[1], 1)} ${joint.unit}`;
      const row = el('div', { class: 'joint', 'data-joint': joint.name },
        el('div', { class: 'head' }, el('span', { class: 'name', text: joint.name }),
          el('span', { class: 'limits', text: limits })),
        range, number, el('span', { class: 'unit', text: joint.unit }));
      host.append(row);
      range.addEventListener('input', () => {
        number.value = fmt(Number(range.value), joint.decimals);
        onChange(this.values(i, Number(range.value)));
      });
      number.addEventListener('change', () => {
        const v = Number(number.value);
        if (number.value.trim() === '' || !Number.isFinite(v)) return;
        range.value = v;
        onChange(this.values(i, v));
      });
      return { joint, range, number, row, value: joint.home };
    });
  }

  /** The joint values with joint i set to v. */
  values(i, v) {
    this.rows[i].value = v;
    return this.rows.map((r) => r.value);
  }

  /** Shows q (display units) on the sliders and boxes. */
  set(q) {
    q.forEach((v, i) => {
      const r = this.rows[i];
      r.value = v;
      r.range.value = v;
      r.number.value = fmt(v, r.joint.decimals);
    });
  }

  /** Marks the joints outside their limits (names from the FK answer). */
  markOutside(names) {
    this.rows.forEach((r) => r.row.classList.toggle('outside', names.includes(r.joint.name)));
  }
}

/** The tool pose readout (the Transform Sensor of the seed's Simscape model). */
export class PoseReadout {
  constructor(model) {
    this.ld = model.decimals.length;
    this.ad = model.decimals.angle;
    document.getElementById('pose-length-unit').textContent = model.units.length;
    document.getElementById('pose-angle-unit').textContent = model.units.angle;
    document.getElementById('pose-frame').textContent = `frame ${model.tool_frame} in ${model.root_frame}`;
  }

  show(fk) {
    ['x', 'y', 'z'].forEach((a, i) => { document.getElementById(`pose-${a}`).textContent = fmt(fk.position[i], this.ld); });
    ['roll', 'pitch', 'yaw'].forEach((a, i) => { document.getElementById(`pose-${a}`).textContent = fmt(fk.rpy[i], this.ad); });
    const note = document.getElementById('pose-limits');
    if (fk.within_limits) {
      note.textContent = 'every joint within its limits';
      note.classList.remove('outside');
    } else {
      note.textContent = 'outside the limits: ' + fk.limit_violations
        .map((v) => `${v.joint} = ${fmt(v.value, this.ad)} (limits ${fmt(v.limits[0], 1)} to ${fmt(v.limits[1], 1)})`)
        .join('; ');
      note.classList.add('outside');
    }
  }
}

/** The IK answer: its status in words, every solution as a button, and apart from them the
 *  closest approach of a failed solve (which does not reach the target). */
export class IkPanel {
  constructor(model, onPick) {
    this.model = model;
    this.onPick = onPick;
    this.message = document.getElementById('ik-message');
    this.list = document.getElementById('ik-solutions');
    this.closest = document.getElementById('ik-closest');
  }

  /** Says `text` (and `detail`) with the look of `status`. */
  say(status, text, detail = '') {
    this.message.dataset.status = status;
    this.message.textContent = text;
    if (detail) this.message.append(el('span', { class: 'detail', text: detail }));
    this.message.classList.add('shown');
  }

  /** Removes the message, the solutions and the closest approach (a new target is being set). */
  clear() {
    this.message.textContent = '';
    delete this.message.dataset.status;
    this.message.classList.remove('shown');
    this.list.replaceChildren();
    this.closest.replaceChildren();
    this.closest.hidden = true;
    this.buttons = [];
  }

  /** The joint values of a solution, each with its joint's decimals. */
  jointsText(q) {
    return this.model.joints.map((j, i) => `${j.name} ${fmt(q[i], j.decimals)}`).join(', ');
  }

  show(answer) {
    const detail = answer.message && !answer.summary.includes(answer.message) ? answer.message : '';
    this.say(answer.status, answer.summary, detail);
    this.list.replaceChildren();
    const pose = answer.orientation === 'pose';
    const A = this.model.units.angle;
    this.buttons = answer.solutions.map((s, k) => {
      const out = s.outside_limits;
      const joint = out && this.model.joints.find((j) => j.name === out.joint);
      const tags = [s.valid ? 'within limits'
        : out ? `${out.joint} ${fmt(out.by, joint ? joint.decimals : 4)}${joint && joint.unit ? ` ${joint.unit}` : ''} outside its limits`
          : 'outside limits'];
      if (s.singular) tags.push('singular: a free joint kept its seed');
      if (pose && s.orientation_error > 1e-9) tags.push(`${fmt(s.orientation_error, 3)} ${A} off`);
      const button = el('button', { type: 'button', class: s.valid ? 'valid' : 'invalid', 'data-solution': k },
        el('span', { text: `#${k + 1}` }), el('span', { text: this.jointsText(s.q) }),
        el('span', { class: 'tag', text: tags.join(', ') }));
      button.addEventListener('click', () => this.onPick(answer.solutions[k]));
      this.list.append(el('li', {}, button));
      return button;
    });
    this.closest.replaceChildren();
    this.closest.hidden = !answer.closest_approach;
    if (answer.closest_approach) {
      const c = answer.closest_approach;
      const L = this.model.units.length;
      const button = el('button', { type: 'button', id: 'ik-closest-show' }, el('span', { text: this.jointsText(c.q) }));
      button.addEventListener('click', () => this.onPick(c));
      this.closest.append(
        el('span', { text: `Closest approach (not a solution): the tool stops ${fmt(c.position_error, this.model.decimals.length)} ${L} from the target` +
          (pose ? `, ${fmt(c.orientation_error, 3)} ${A} off its orientation` : '') + '. Show it:' }),
        button);
    }
  }

  /** Highlights the solution shown on the arm (or none for -1). */
  mark(k) {
    this.buttons?.forEach((b, i) => b.classList.toggle('current', i === k));
  }
}

/** Recorded poses: one row per press of "record", downloadable as CSV. */
export class RecordTable {
  constructor(model) {
    this.model = model;
    this.rows = [];
    const L = model.units.length;
    const A = model.units.angle;
    this.columns = [...model.joints.map((j) => `${j.name} [${j.unit}]`),
      `x [${L}]`, `y [${L}]`, `z [${L}]`, `roll [${A}]`, `pitch [${A}]`, `yaw [${A}]`];
    this.body = document.querySelector('#record-table tbody');
    document.querySelector('#record-table thead').replaceChildren(
      el('tr', {}, el('th', { text: '#' }), ...this.columns.map((c) => el('th', { text: c }))));
  }

  add(fk) {
    const values = [...fk.q, ...fk.position, ...fk.rpy];
    this.rows.push(values);
    const decimals = [...this.model.joints.map((j) => j.decimals),
      ...Array(3).fill(this.model.decimals.length), ...Array(3).fill(this.model.decimals.angle)];
    this.body.append(el('tr', {}, el('td', { text: String(this.rows.length) }),
      ...values.map((v, i) => el('td', { text: fmt(v, decimals[i]) }))));
    this.body.parentElement.parentElement.scrollTop = 1e9;
  }

  clear() {
    this.rows = [];
    this.body.replaceChildren();
  }

  /** The table as CSV: a comment naming the model and units, a header, full-precision values. */
  csv() {
    const header = this.columns.map((c) => c.replace(/ \[.*\]$/, ''));
    const lines = [
      `# armkin viewer: poses of frame ${this.model.tool_frame} in ${this.model.root_frame}, model ${this.model.name}; ` +
        `columns ${this.columns.join(', ')}`,
      header.join(','),
      ...this.rows.map((r) => r.map((v) => (Number.isFinite(v) ? String(v) : '')).join(',')),
    ];
    return lines.join('\n') + '\n';
  }
}
