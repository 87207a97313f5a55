// Label placement over the 3D view, by the rules of `armkin render` (cli/svg.cpp, LabelPlacer):
// labels of points closer than 6 px on screen merge into one "a, b" label; each label then takes
// the first of eight spots around its point that overlaps no label placed before and no joint
// mark, the tool label first, then joints, then frames.
import * as THREE from 'three';

const MERGE_PX = 6;
const MARK_PX = 9;
// Offsets of the text's reference point from the labelled point (px) and its anchor
// (0 start, 1 middle, 2 end), as in render: upper right, lower left, lower right, upper left, ...
const SPOTS = [[14, -12, 0], [-14, 22, 2], [14, 22, 0], [-14, -12, 2], [18, 5, 0], [-18, 5, 2], [0, -18, 1], [0, 30, 1]];
const PREFERRED = { tool: [0, 3, 2, 1], joint: [0, 2], frame: [1, 3] };

function overlap(a, b) {
  const dx = Math.min(a[2], b[2]) - Math.max(a[0], b[0]);
  const dy = Math.min(a[3], b[3]) - Math.max(a[1], b[1]);
  return dx > 0 && dy > 0 ? dx * dy : 0;
}

function shown(object) {
  for (let o = object; o; o = o.parent) if (!o.visible) return false;
  return true;
}

/**
 * Places `labels` (CSS2DObjects with userData.kind 'tool' | 'joint' | 'frame' and userData.text)
 * for `camera` in a view of width x height px; `marks` are world points to keep clear (joints,
 * the tool). Sets each label's text, hidden flag and center; returns the boxes placed (px).
 */
export function placeLabels(labels, marks, camera, width, height) {
  const toScreen = (world) => {
    const p = world.clone().project(camera);
    return [(p.x + 1) * width / 2, (1 - p.y) * height / 2, p.z];
  };
  const taken = [];
  for (const m of marks) {
    const [x, y, z] = toScreen(m);
    if (z >= -1 && z <= 1) taken.push([x - MARK_PX, y - MARK_PX, x + MARK_PX, y + MARK_PX]);
  }
  const order = { tool: 0, joint: 1, frame: 2 };
  const candidates = labels.filter((l) => shown(l))
    .sort((a, b) => order[a.userData.kind] - order[b.userData.kind]);
  // Merge the labels of one kind whose points fall together on screen.
  const groups = [];
  for (const l of candidates) {
    const at = toScreen(l.getWorldPosition(new THREE.Vector3()));
    const group = groups.find((g) => g.kind === l.userData.kind &&
      Math.hypot(g.at[0] - at[0], g.at[1] - at[1]) < MERGE_PX);
    if (group) {
      group.names.push(l.userData.text);
      l.element.hidden = true;
    } else {
      groups.push({ kind: l.userData.kind, at, label: l, names: [l.userData.text] });
    }
  }
  const boxes = [];
  for (const g of groups) {
    const { label: l, at } = g;
    l.element.hidden = false;
    l.element.textContent = g.names.join(', ');
    if (at[2] < -1 || at[2] > 1) continue;
    const w = l.element.offsetWidth || 8 * l.element.textContent.length;
    const h = l.element.offsetHeight || 16;
    const order8 = [...PREFERRED[g.kind], ...SPOTS.keys()].filter((k, i, all) => all.indexOf(k) === i);
    let best = null;
    for (const k of order8) {
      const [dx, dy, anchor] = SPOTS[k];
      const left = at[0] + dx - 0.5 * anchor * w;
      const top = at[1] + dy - 0.75 * h;
      const box = [left, top, left + w, top + h];
      const inside = [8, 8, width - 8, height - 8];
      let cost = 10 * (w * h - overlap(box, inside));
      for (const t of taken) cost += overlap(box, t);
      if (!best || cost < best.cost - 1e-9) best = { cost, box };
      if (cost === 0) break;
    }
    taken.push(best.box);
    boxes.push({ text: l.element.textContent, kind: g.kind, box: best.box });
    // CSS2DRenderer puts the point `center` (fractions of the element) on the labelled point.
    l.center.set((at[0] - best.box[0]) / w, (at[1] - best.box[1]) / h);
  }
  return boxes;
}
