// A three.js renderer in a page element, with its scene and camera (both 3-D panels).
import * as THREE from "three";

export function stage(element, far) {
  // preserveDrawingBuffer: a screenshot of the page shows the 3-D panels too
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  element.appendChild(renderer.domElement);
  return { renderer, scene: new THREE.Scene(), camera: new THREE.PerspectiveCamera(40, 1, 0.1, far) };
}
