// Frames: the server sends body -> North-West-Up quaternions (w, x, y, z). three.js
// draws in (x right, y up, z toward the viewer); the scene puts East to the right, Up
// up and South toward the viewer: x3 = -W, y3 = U, z3 = -N. A board model drawn in body
// coordinates (X, Y, Z as printed; Z up when flat) is turned by EARTH_TO_SCENE * q.
import * as THREE from "three";

const nwuToScene = new THREE.Matrix4().set(
  0, -1, 0, 0,
  0, 0, 1, 0,
  -1, 0, 0, 0,
  0, 0, 0, 1,
);
export const EARTH_TO_SCENE = new THREE.Quaternion().setFromRotationMatrix(nwuToScene);
const SCENE_TO_EARTH = EARTH_TO_SCENE.clone().invert();

/** The scene rotation of a body -> NWU quaternion [w, x, y, z]. */
export function sceneQuaternion(q) {
  const body = new THREE.Quaternion(q[1], q[2], q[3], q[0]);
  return new THREE.Quaternion().multiplyQuaternions(EARTH_TO_SCENE, body);
}

/** The body -> NWU quaternion [w, x, y, z] a scene rotation stands for. */
export function earthQuaternion(sceneQ) {
  const q = new THREE.Quaternion().multiplyQuaternions(SCENE_TO_EARTH, sceneQ);
  return [q.w, q.x, q.y, q.z];
}

/** A point given in NWU (metres or any unit), in scene coordinates. */
export function nwu(n, w, u) {
  return new THREE.Vector3(-w, u, -n);
}
