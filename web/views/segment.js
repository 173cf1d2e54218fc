// prehend segment --html: the interest points, red where graspable, in an orbitable 3-D view.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { reportData } from './_common.js';

const data = reportData();
const root = document.getElementById('prehend-root');
const info = document.createElement('p');
info.textContent = `${data.category}: ${data.graspable_points} of ${data.interest_points} interest points graspable (red)`;
root.appendChild(info);
const canvas = document.createElement('canvas');
canvas.style.width = '100%';
canvas.style.height = '70vh';
root.appendChild(canvas);

const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const positions = new Float32Array(data.points.length * 3);
const colors = new Float32Array(data.points.length * 3);
data.points.forEach(([p, g], i) => {
  positions.set(p, 3 * i);
  colors.set(g ? [0.86, 0.16, 0.16] : [0.6, 0.6, 0.6], 3 * i);
});
const geometry = new THREE.BufferGeometry();
geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
geometry.computeBoundingSphere();
const { center, radius } = geometry.boundingSphere;
scene.add(new THREE.Points(geometry, new THREE.PointsMaterial({ size: radius / 60, vertexColors: true })));
const camera = new THREE.PerspectiveCamera(40, 1, radius / 100, radius * 100);
camera.position.set(center.x + radius * 1.5, center.y + radius, center.z + radius * 2.5);
const controls = new OrbitControls(camera, canvas);
controls.target.copy(center);
function frame() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) {
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
}
frame();
