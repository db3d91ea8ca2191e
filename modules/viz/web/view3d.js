// report.html's 3D view (an ES module; three.js comes from the page's import map, inlined by
// dingdent). The data is the JSON of the element #view3d-data, written by view3d_section.cpp:
// positions and one scalar per vertex as base64 little-endian Uint16 quantised over their
// ranges, triangles as base64 Uint32, the colour table, and one marker per deformation.
// Markers and table rows are linked both ways: a click on either selects both.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const root = document.getElementById('view3d');
const data = JSON.parse(document.getElementById('view3d-data').textContent);

function bytes(b64) {
  const text = atob(b64);
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
  return out.buffer;
}

function surfaceGeometry() {
  const q = new Uint16Array(bytes(data.positions));
  const n = q.length / 3;
  const lo = data.bounds.min, hi = data.bounds.max;
  const pos = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i)
    for (let k = 0; k < 3; ++k) pos[3 * i + k] = lo[k] + (hi[k] - lo[k]) * q[3 * i + k] / 65535;
  const colors = new Float32Array(3 * n).fill(0.7);
  if (data.scalar) {
    const s = new Uint16Array(bytes(data.scalar));
    const lut = data.colors.table, last = lut.length - 1;
    const [smin, smax] = data.scalar_range, [cmin, cmax] = data.colors.range;
    for (let i = 0; i < n; ++i) {
      const v = smin + (smax - smin) * s[i] / 65535;
      const t = cmax > cmin ? (v - cmin) / (cmax - cmin) : 0;
      const c = lut[Math.max(0, Math.min(last, Math.round(t * last)))];
      colors.set(c, 3 * i);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  g.setIndex(new THREE.BufferAttribute(new Uint32Array(bytes(data.triangles)), 1));
  g.computeVertexNormals();
  g.computeBoundingSphere();
  return g;
}

// A browser without WebGL gets one line instead of the view (and the error in its console).
function unavailable(error) {
  document.documentElement.dataset.view3d = 'error';
  const note = document.createElement('p');
  note.className = 'note';
  note.id = 'view3d-unavailable';
  note.textContent = `The 3D view could not start in this browser (${error.message || error}).`;
  root.prepend(note);
}
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true });
} catch (error) {
  unavailable(error);
  throw error;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
const canvasBox = root.querySelector('.view3d-canvas');
canvasBox.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f6f9);
const surface = new THREE.Mesh(surfaceGeometry(), new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide }));
scene.add(surface);
const sphere = surface.geometry.boundingSphere;
const camera = new THREE.PerspectiveCamera(35, 1, sphere.radius / 100, sphere.radius * 20);
camera.add(new THREE.DirectionalLight(0xffffff, 1.7));
scene.add(camera, new THREE.AmbientLight(0xffffff, 0.9));
const controls = new OrbitControls(camera, renderer.domElement);

// The markers: a ball on a stem along the outward normal, and the segment's box.
const markers = new Map();
const groups = { kept: new THREE.Group(), rejected: new THREE.Group() };
groups.rejected.visible = false;
scene.add(groups.kept, groups.rejected);
const ballRadius = sphere.radius * 0.012;
for (const d of data.markers) {
  const group = new THREE.Group();
  const centroid = new THREE.Vector3(...d.centroid), normal = new THREE.Vector3(...d.normal).normalize();
  const r = Math.max(ballRadius, 0.2 * d.size);
  const ball = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14), new THREE.MeshBasicMaterial({ color: d.color }));
  ball.position.copy(centroid).addScaledVector(normal, 3 * r);
  ball.userData.key = d.key;
  const stem = new THREE.Line(new THREE.BufferGeometry().setFromPoints([centroid, ball.position]),
                              new THREE.LineBasicMaterial({ color: d.color }));
  const box = new THREE.Box3Helper(new THREE.Box3(new THREE.Vector3(...d.bbox_min), new THREE.Vector3(...d.bbox_max)), d.color);
  box.material.depthTest = false;  // a dent's box is partly under the surface: show it whole
  group.add(ball, stem, box);
  (d.kept ? groups.kept : groups.rejected).add(group);
  markers.set(d.key, { d, ball, box, centroid, normal });
}

function render() { renderer.render(scene, camera); }
controls.addEventListener('change', render);

function lookFrom(target, direction, distance) {
  controls.target.copy(target);
  camera.position.copy(target).addScaledVector(direction.clone().normalize(), distance);
  camera.up.set(0, 0, 1);
  if (Math.abs(direction.clone().normalize().z) > 0.99) camera.up.set(0, 1, 0);
  camera.lookAt(target);
  controls.update();
}
const home = data.viewpoint ? new THREE.Vector3(...data.viewpoint).sub(sphere.center) : new THREE.Vector3(0, 0, 1);
lookFrom(sphere.center, home.lengthSq() > 0 ? home : new THREE.Vector3(0, 0, 1), sphere.radius * 2.5);

function resize() {
  const w = Math.max(1, canvasBox.clientWidth), h = Math.max(1, canvasBox.clientHeight);
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  render();
}
new ResizeObserver(resize).observe(canvasBox);

const rejectedToggle = root.querySelector('#view3d-rejected');
function setRejectedVisible(on) {
  groups.rejected.visible = on;
  rejectedToggle.checked = on;
  render();
}
rejectedToggle.addEventListener('change', () => setRejectedVisible(rejectedToggle.checked));

const view = { ready: false, selected: null, triangles: surface.geometry.index.count / 3 };
function select(key, { focus = false, scroll = false } = {}) {
  const m = markers.get(key);
  if (!m) return false;
  for (const other of markers.values()) {
    other.ball.scale.setScalar(1);
    other.box.material.color.set(other.d.color);
  }
  m.ball.scale.setScalar(1.8);
  m.box.material.color.set(0xffb000);
  if (!m.d.kept) setRejectedVisible(true);
  for (const row of document.querySelectorAll('tr.selected')) row.classList.remove('selected');
  const row = document.querySelector(`tr[data-marker="${key}"]`);
  if (row) {
    row.classList.add('selected');
    if (scroll) row.scrollIntoView({ block: 'nearest' });
  }
  if (focus) lookFrom(m.centroid, camera.position.clone().sub(controls.target), Math.max(8 * m.d.size, sphere.radius * 0.6));
  view.selected = key;
  root.querySelector('.view3d-selected').textContent = `selected: ${m.d.label}`;
  render();
  return true;
}

// A click (not a drag) on a ball selects it and its row.
const raycaster = new THREE.Raycaster();
let down = null;
renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 5) return;
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const balls = [...markers.values()].filter((m) => m.d.kept || groups.rejected.visible).map((m) => m.ball);
  const hit = raycaster.intersectObjects(balls, false)[0];
  if (hit) select(hit.object.userData.key, { scroll: true });
});
for (const row of document.querySelectorAll('tr[data-marker]')) {
  row.style.cursor = 'pointer';
  row.addEventListener('click', () => select(row.dataset.marker, { focus: true }));
}

// Where a ball is on the page (CSS pixels), for the browser test and for anyone scripting the page.
view.markerScreenPosition = (key) => {
  const m = markers.get(key);
  if (!m) return null;
  const p = m.ball.getWorldPosition(new THREE.Vector3()).project(camera);
  const rect = renderer.domElement.getBoundingClientRect();
  return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
};
view.select = select;
view.setRejectedVisible = setRejectedVisible;
Object.defineProperty(view, 'rejectedVisible', { get: () => groups.rejected.visible });
view.home = () => lookFrom(sphere.center, home.lengthSq() > 0 ? home : new THREE.Vector3(0, 0, 1), sphere.radius * 2.5);
root.querySelector('#view3d-home').addEventListener('click', () => { view.home(); render(); });
window.dingdentView = view;
resize();
view.ready = true;
document.documentElement.dataset.view3d = 'ready';
