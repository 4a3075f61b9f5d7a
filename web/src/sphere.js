// The sphere of magnetometer directions (body frame, as MotionCal shows it): each
// reading a dot on the unit sphere, each equal-area coverage bin (the server's
// centres) a marker, grey while empty, green once it holds enough readings.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { label } from "./labels.js";
import { stage } from "./stage.js";

const MAX_POINTS = 4000;

export class Sphere {
  constructor(element) {
    this.element = element;
    Object.assign(this, stage(element, 50));
    this.camera.up.set(0, 0, 1); // body Z up
    this.camera.position.set(2.6, 2.0, 1.6);
    this.camera.lookAt(0, 0, 0);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.autoRotate = true;
    this.controls.autoRotateSpeed = 1.2;
    this.scene.add(
      new THREE.Mesh(
        new THREE.SphereGeometry(1, 24, 16),
        new THREE.MeshBasicMaterial({ color: 0x37474f, wireframe: true, transparent: true, opacity: 0.35 }),
      ),
    );
    for (const [v, color, text] of [[[1.3, 0, 0], "#ef5350", "X"], [[0, 1.3, 0], "#66bb6a", "Y"], [[0, 0, 1.3], "#42a5f5", "Z"]]) {
      const tag = label(text, color, 0.16);
      tag.position.set(...v);
      this.scene.add(tag);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(MAX_POINTS * 3), 3));
    geometry.setDrawRange(0, 0);
    this.points = new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0x4fc3f7, size: 0.035 }));
    this.scene.add(this.points);
    this.bins = null;
    this.resize();
  }

  resize() {
    const size = this.element.clientWidth || 300;
    this.renderer.setSize(size, size);
  }

  setBins(centres) {
    if (this.bins) this.scene.remove(this.bins);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(centres.flat().map((v) => v * 1.04)), 3));
    geometry.setAttribute("color", new THREE.BufferAttribute(new Float32Array(centres.length * 3).fill(0.35), 3));
    this.bins = new THREE.Points(geometry, new THREE.PointsMaterial({ size: 0.11, vertexColors: true, transparent: true, opacity: 0.85 }));
    this.scene.add(this.bins);
  }

  update(points, counts, minimum) {
    const position = this.points.geometry.attributes.position;
    const n = Math.min(points.length, MAX_POINTS);
    for (let i = 0; i < n; i++) position.setXYZ(i, points[i][0], points[i][1], points[i][2]);
    position.needsUpdate = true;
    this.points.geometry.setDrawRange(0, n);
    if (this.bins && counts.length) {
      const color = this.bins.geometry.attributes.color;
      counts.forEach((c, i) => {
        if (c >= minimum) color.setXYZ(i, 0.26, 0.8, 0.35);
        else if (c > 0) color.setXYZ(i, 0.95, 0.75, 0.2);
        else color.setXYZ(i, 0.35, 0.35, 0.35);
      });
      color.needsUpdate = true;
    }
  }

  render() {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}
