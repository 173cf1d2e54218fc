// prehend plan-hand --html: the object's points (graspable ones orange), the contact triplet
// (red spheres, with their normals) and the BarrettHand posed on it (palm disc, capsule links,
// fingertips blue), in an orbitable 3-D view.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { reportData } from './_common.js';

const data = reportData();
const root = document.getElementById('prehend-root');
const info = document.createElement('p');
const h = data.hand;
const deg = (r) => ((r * 180) / Math.PI).toFixed(1);
info.textContent =
  `${data.success ? 'success' : 'no successful grasp'}: epsilon ${data.quality.epsilon.toFixed(4)}, ` +
  `spread ${deg(h.spread_rad)} deg, proximal ${h.proximal_rad.map(deg).join(' / ')} deg, ` +
  `fingertip errors ${h.fingertip_errors_m.map((e) => (e * 1000).toFixed(1)).join(' / ')} mm`;
info.id = 'plan-hand-summary';
root.appendChild(info);
const canvas = document.createElement('canvas');
canvas.style.width = '100%';
canvas.style.height = '75vh';
root.appendChild(canvas);

const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
scene.add(new THREE.AmbientLight(0xffffff, 0.6));
const sun = new THREE.DirectionalLight(0xffffff, 0.9);
sun.position.set(1, 2, 3);
scene.add(sun);

function points(list, color, size) {
  const positions = new Float32Array(list.length * 3);
  list.forEach((p, i) => positions.set(p, 3 * i));
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  g.computeBoundingSphere();
  scene.add(new THREE.Points(g, new THREE.PointsMaterial({ color, size })));
  return g;
}
const cloud = points(data.cloud, 0x999999, 0.002);
const { center, radius } = cloud.boundingSphere;
points(data.graspable, 0xf08c28, 0.003);

const v = (p) => new THREE.Vector3(p[0], p[1], p[2]);
function sphere(p, r, color) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 12), new THREE.MeshStandardMaterial({ color }));
  m.position.copy(v(p));
  scene.add(m);
}
function capsule(a, b, r, color) {
  const pa = v(a), pb = v(b);
  const len = pa.distanceTo(pb);
  if (len < 1e-9) return;
  const m = new THREE.Mesh(new THREE.CapsuleGeometry(r, len, 6, 16),
    new THREE.MeshStandardMaterial({ color, transparent: true, opacity: 0.85 }));
  m.position.copy(pa.clone().add(pb).multiplyScalar(0.5));
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), pb.clone().sub(pa).normalize());
  scene.add(m);
}

for (const c of data.contacts) {
  sphere(c.position, 0.004, 0xd62728);
  const n = v(c.normal).multiplyScalar(0.02);
  const line = new THREE.BufferGeometry().setFromPoints([v(c.position), v(c.position).add(n)]);
  scene.add(new THREE.Line(line, new THREE.LineBasicMaterial({ color: 0xd62728 })));
}
const linkColor = 0x4a4a58;
for (const chain of h.finger_chains) {
  for (let i = 0; i < 3; i += 1) capsule(chain[i], chain[i + 1], h.link_radius_m, linkColor);
  sphere(chain[4], 0.003, 0x1f77b4);
}
// Palm: a disc-shaped cylinder from the wrist to the palm plane along the approach axis.
const palmLength = v(h.palm_center).distanceTo(v(h.wrist_position));
const palm = new THREE.Mesh(new THREE.CylinderGeometry(h.palm_radius_m, h.palm_radius_m, palmLength, 32),
  new THREE.MeshStandardMaterial({ color: 0x6f6f80, transparent: true, opacity: 0.6 }));
palm.position.copy(v(h.palm_center).add(v(h.wrist_position)).multiplyScalar(0.5));
palm.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), v(h.approach).normalize());
scene.add(palm);

const camera = new THREE.PerspectiveCamera(40, 1, radius / 100, radius * 100);
const view = Math.max(radius, 0.15);
camera.position.set(center.x + view * 1.5, center.y + view, center.z + view * 2.5);
const controls = new OrbitControls(camera, canvas);
controls.target.copy(center);
function frame() {
  const w = canvas.clientWidth, hh = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== hh) {
    renderer.setSize(w, hh, false);
    camera.aspect = w / hh;
    camera.updateProjectionMatrix();
  }
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
}
frame();
