// The 3-D board: an Arduino Uno-sized blue board with a GY-87-like module on it, the
// body axes X (red), Y (green), Z (blue) drawn and labelled as MISSION.md's body frame
// (the MPU6050's axes as printed; flat, parts up: Z up), over a compass ground disc.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { nwu, sceneQuaternion, earthQuaternion } from "./frames.js";
import { label } from "./labels.js";
import { stage } from "./stage.js";

function arrow(direction, color, text) {
  const group = new THREE.Group();
  group.add(new THREE.ArrowHelper(direction, new THREE.Vector3(0, 0, 0), 1.25, color, 0.18, 0.09));
  const tag = label(text, "#" + new THREE.Color(color).getHexString());
  tag.position.copy(direction.clone().multiplyScalar(1.45));
  group.add(tag);
  return group;
}

function boardModel() {
  // Units: 1 = 50 mm. Body coordinates: X along the module's X, Z up out of the parts side.
  const group = new THREE.Group();
  const pcb = new THREE.Mesh(
    new THREE.BoxGeometry(1.37, 1.07, 0.035),
    new THREE.MeshStandardMaterial({ color: 0x1e5aa8, roughness: 0.7 }),
  );
  group.add(pcb);
  const parts = [
    // [size x, y, z], [position x, y], colour: USB socket, power jack, the ATmega328P, headers
    [[0.32, 0.24, 0.22], [-0.6, 0.2], 0xb0b0b0],
    [[0.28, 0.18, 0.22], [-0.6, -0.34], 0x202020],
    [[0.7, 0.15, 0.07], [0.15, -0.3], 0x222222],
    [[1.0, 0.05, 0.16], [0.1, 0.5], 0x111111],
    [[0.8, 0.05, 0.16], [0.2, -0.5], 0x111111],
  ];
  for (const [size, at, color] of parts) {
    const box = new THREE.Mesh(new THREE.BoxGeometry(...size), new THREE.MeshStandardMaterial({ color }));
    box.position.set(at[0], at[1], 0.0175 + size[2] / 2);
    group.add(box);
  }
  // The GY-87 module, on standoffs, its chips on top.
  const module = new THREE.Mesh(
    new THREE.BoxGeometry(0.44, 0.3, 0.03),
    new THREE.MeshStandardMaterial({ color: 0x5e35b1 }),
  );
  module.position.set(0.35, 0.12, 0.28);
  group.add(module);
  const chip = new THREE.Mesh(new THREE.BoxGeometry(0.08, 0.08, 0.02), new THREE.MeshStandardMaterial({ color: 0x111111 }));
  chip.position.set(0.3, 0.12, 0.305);
  group.add(chip);
  const dot = new THREE.Mesh(new THREE.CylinderGeometry(0.012, 0.012, 0.005, 12), new THREE.MeshBasicMaterial({ color: 0xffffff }));
  dot.rotation.x = Math.PI / 2;
  dot.position.set(0.275, 0.145, 0.316);
  group.add(dot);
  group.add(arrow(new THREE.Vector3(1, 0, 0), 0xef5350, "X"));
  group.add(arrow(new THREE.Vector3(0, 1, 0), 0x66bb6a, "Y"));
  group.add(arrow(new THREE.Vector3(0, 0, 1), 0x42a5f5, "Z"));
  return group;
}

function ground() {
  const group = new THREE.Group();
  const disc = new THREE.Mesh(
    new THREE.CircleGeometry(2.0, 64),
    new THREE.MeshBasicMaterial({ color: 0x1f2a35, transparent: true, opacity: 0.75, side: THREE.DoubleSide }),
  );
  disc.rotation.x = -Math.PI / 2;
  disc.position.y = -1.3;
  group.add(disc);
  const ring = new THREE.Mesh(new THREE.RingGeometry(1.95, 2.0, 64), new THREE.MeshBasicMaterial({ color: 0x5b6b7a, side: THREE.DoubleSide }));
  ring.rotation.x = -Math.PI / 2;
  ring.position.y = -1.29;
  group.add(ring);
  for (const [text, n, w] of [["N", 1, 0], ["S", -1, 0], ["W", 0, 1], ["E", 0, -1]]) {
    const tag = label(text, text === "N" ? "#ef5350" : "#9aa8b5", 0.3);
    tag.position.copy(nwu(2.3 * n, 2.3 * w, -1.25));
    group.add(tag);
  }
  const north = new THREE.ArrowHelper(nwu(1, 0, 0), nwu(0, 0, -1.28), 1.8, 0xef5350, 0.25, 0.14);
  group.add(north);
  return group;
}

export class Board3D {
  constructor(element) {
    this.element = element;
    Object.assign(this, stage(element, 100));
    this.camera.position.copy(nwu(-4.6, -3.3, 2.9)); // south-east of the board, above it
    this.camera.lookAt(0, 0, 0);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, -0.45, 0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x334455, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);
    this.scene.add(ground());
    this.board = boardModel();
    this.board.scale.setScalar(1.4);
    this.scene.add(this.board);
    this.resize();
    window.addEventListener("resize", () => this.resize());
  }

  resize() {
    const width = this.element.clientWidth || 400;
    const height = this.element.clientHeight || 300;
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
  }

  /** Turns the model to a body -> NWU quaternion [w, x, y, z]. */
  setQuaternion(q) {
    this.board.quaternion.copy(sceneQuaternion(q));
  }

  /** The body -> NWU quaternion the model shows now. */
  quaternion() {
    return earthQuaternion(this.board.quaternion);
  }

  render() {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}
