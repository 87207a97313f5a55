// The robot's own looks: the URDF <visual> elements of GET /api/model (boxes, cylinders, spheres
// and STL, COLLADA or OBJ meshes served by armkin serve), each on the frame it moves with.
import * as THREE from 'three';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { ColladaLoader } from 'three/addons/loaders/ColladaLoader.js';

const DEFAULT_COLOUR = 0xb9c0c9;

function material(colour) {
  const m = new THREE.MeshStandardMaterial({ color: DEFAULT_COLOUR, roughness: 0.55, metalness: 0.1 });
  if (colour) {
    m.color.setRGB(colour[0], colour[1], colour[2], THREE.SRGBColorSpace);
    if (colour[3] < 1) { m.transparent = true; m.opacity = colour[3]; }
  }
  return m;
}

/** The three.js object of a mesh file's content, in the file's own coordinates. */
async function loadMesh(visual) {
  const url = visual.url;
  if (visual.format === 'stl') {
    const geometry = await new STLLoader().loadAsync(url);
    geometry.computeVertexNormals();
    return new THREE.Mesh(geometry, material(visual.color));
  }
  if (visual.format === 'obj') {
    const object = await new OBJLoader().loadAsync(url);
    object.traverse((o) => { if (o.isMesh) o.material = material(visual.color); });
    return object;
  }
  // COLLADA keeps its own materials (as RViz does). Its up axis is not applied: URDF meshes are
  // in their link's coordinates whatever the file's <up_axis> says (the unit scale stays).
  const collada = await new ColladaLoader().loadAsync(url);
  collada.scene.rotation.set(0, 0, 0);
  return collada.scene;
}

/** The object of one visual, placed in its frame (lengths converted to metres by `toMetres`). */
async function visualObject(visual, toMetres) {
  let object;
  if (visual.shape === 'mesh') {
    object = await loadMesh(visual);
    const holder = new THREE.Group();
    holder.add(object);
    holder.scale.set(...visual.scale);
    object = holder;
  } else {
    const s = visual.size.map((x) => x * toMetres);
    let geometry;
    if (visual.shape === 'box') geometry = new THREE.BoxGeometry(s[0], s[1], s[2]);
    else if (visual.shape === 'sphere') geometry = new THREE.SphereGeometry(s[0], 32, 16);
    else {  // URDF cylinders lie along z, three.js ones along y
      geometry = new THREE.CylinderGeometry(s[0], s[0], s[2], 32);
      geometry.rotateX(Math.PI / 2);
    }
    object = new THREE.Mesh(geometry, material(visual.color));
  }
  const placed = new THREE.Group();
  placed.add(object);
  placed.position.set(...visual.position.map((x) => x * toMetres));
  placed.quaternion.set(...visual.quaternion);
  placed.userData.visual = visual;
  return placed;
}

/**
 * Builds the visuals of `model` into one group per frame (`groups`: frame name -> THREE.Group).
 * Resolves to the sentences of every visual that could not be shown (its file named): the
 * server's own warnings (a mesh not found) and every file that failed to load here.
 */
export async function buildVisuals(model, groups, toMetres) {
  const problems = [...(model.visual_warnings || [])];
  const jobs = (model.visuals || []).map(async (visual) => {
    if (visual.shape === 'mesh' && !visual.url) return;  // the server said why
    try {
      const object = await visualObject(visual, toMetres);
      groups.get(visual.frame)?.add(object);
    } catch (e) {
      problems.push(`mesh '${visual.mesh}' of link '${visual.link}' could not be loaded ` +
        `(${e.message || e}); that link is drawn as the skeleton`);
    }
  });
  await Promise.all(jobs);
  return problems;
}
