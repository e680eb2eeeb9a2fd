// exofmu view: the 3D scene (three.js, inlined as text and imported from a blob URL so that the
// page stays one offline file). Poses come from window.exofmuView (view.js), never from three.js's
// float32 matrices.
const source = document.getElementById("three-src").textContent;
const THREE = await import(URL.createObjectURL(new Blob([source], { type: "text/javascript" })));
const view = window.exofmuView;
const data = view.data;
const host = document.getElementById("scene");

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
host.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef1f5);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
camera.up.set(0, 0, 1);
scene.add(new THREE.AmbientLight(0xffffff, 0.9));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(2, -3, 4);
scene.add(sun);
const grid = new THREE.GridHelper(2, 20, 0x999999, 0xcccccc);
grid.rotation.x = Math.PI / 2;
grid.position.z = -0.69;
scene.add(grid);

// Cylinders and capsules: three.js builds them along y, URDF along z.
function geometry(v) {
  switch (v.shape) {
    case "box": return new THREE.BoxGeometry(...v.size_m);
    case "cylinder": return new THREE.CylinderGeometry(v.radius_m, v.radius_m, v.length_m, 32).rotateX(Math.PI / 2);
    case "capsule": return new THREE.CapsuleGeometry(v.radius_m, v.length_m, 8, 24).rotateX(Math.PI / 2);
    case "sphere": return new THREE.SphereGeometry(v.radius_m, 24, 16);
    default: return null; // meshes: listed in the page's notes, not drawn
  }
}
function setPose(object, p, R) {
  object.matrix.set(R[0], R[1], R[2], p[0], R[3], R[4], R[5], p[1], R[6], R[7], R[8], p[2], 0, 0, 0, 1);
  object.matrixWorldNeedsUpdate = true;
}
/// One arm: a group per link, posed each frame; `style` picks solid or ghost materials.
function makeArm(style) {
  return data.links.map((l) => {
    const group = new THREE.Group();
    group.matrixAutoUpdate = false;
    for (const v of l.visuals) {
      const g = geometry(v);
      if (!g) continue;
      const rgba = v.rgba || [0.6, 0.6, 0.6, 1];
      const colour = style.tint ? new THREE.Color(style.tint) : new THREE.Color(rgba[0], rgba[1], rgba[2]);
      const material = style.ghost
        ? new THREE.MeshBasicMaterial({ color: 0x30c070, transparent: true, opacity: 0.28, depthWrite: false })
        : new THREE.MeshStandardMaterial({ color: colour, roughness: 0.6, metalness: 0.1,
            transparent: style.opacity < 1, opacity: style.opacity });
      const mesh = new THREE.Mesh(g, material);
      mesh.matrixAutoUpdate = false;
      setPose(mesh, v.origin_p, v.origin_R);
      group.add(mesh);
    }
    scene.add(group);
    return group;
  });
}
// Plant 0 solid, further plants tinted and translucent, the reference as a green ghost.
const arms = data.plants.map((p, k) => makeArm(k === 0 ? { opacity: 1 } : { opacity: 0.55, tint: p.colour }));
const ghost = makeArm({ ghost: true });
// Only the fixed base of the reference is the recorded arm's base: hide it on the ghost and overlays.
data.links.forEach((l, i) => {
  if (l.body === null) {
    ghost[i].visible = false;
    arms.slice(1).forEach((a) => { a[i].visible = false; });
  }
});

function line(points, colour, dashed) {
  const g = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(...p)));
  const m = dashed
    ? new THREE.LineDashedMaterial({ color: colour, dashSize: 0.01, gapSize: 0.008 })
    : new THREE.LineBasicMaterial({ color: colour });
  const l = new THREE.Line(g, m);
  if (dashed) l.computeLineDistances();
  scene.add(l);
  return l;
}
view.paths.forEach((path, k) => line(path.q, k === 0 ? 0x1f4fbf : data.plants[k].colour, false));
line(view.paths[0].ref, 0x20a060, true);
const marker = (colour) => {
  const m = new THREE.Mesh(new THREE.SphereGeometry(0.012, 16, 12), new THREE.MeshBasicMaterial({ color: colour }));
  scene.add(m);
  return m;
};
const eeMarker = marker(0x1f4fbf), refMarker = marker(0x20a060);

// A small orbit of the camera by dragging (no extra library).
let azimuth = -0.9, elevation = 0.35, distance = 2.2;
const target = new THREE.Vector3(0.25, 0.1, 0.0);
function placeCamera() {
  camera.position.set(
    target.x + distance * Math.cos(elevation) * Math.cos(azimuth),
    target.y + distance * Math.cos(elevation) * Math.sin(azimuth),
    target.z + distance * Math.sin(elevation));
  camera.lookAt(target);
}
let drag = null;
renderer.domElement.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; });
window.addEventListener("pointerup", () => { drag = null; });
window.addEventListener("pointermove", (e) => {
  if (!drag) return;
  azimuth -= (e.clientX - drag[0]) * 0.01;
  elevation = Math.min(1.5, Math.max(-0.2, elevation + (e.clientY - drag[1]) * 0.01));
  drag = [e.clientX, e.clientY];
  render();
});
renderer.domElement.addEventListener("wheel", (e) => {
  distance = Math.min(6, Math.max(0.5, distance * (e.deltaY > 0 ? 1.1 : 0.9)));
  e.preventDefault();
  render();
}, { passive: false });

function render() {
  const w = host.clientWidth, h = host.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  placeCamera();
  const t = view.time;
  data.plants.forEach((_, k) => {
    const s = view.posesAt(t, k);
    s.q.forEach((pose, i) => setPose(arms[k][i], pose.p, pose.R));
    if (k === 0) {
      s.ref.forEach((pose, i) => setPose(ghost[i], pose.p, pose.R));
      eeMarker.position.set(...view.paths[0].q[s.i]);
      refMarker.position.set(...view.paths[0].ref[s.i]);
    }
  });
  renderer.render(scene, camera);
  // Where the end effector is drawn (page pixels): the screenshot test looks there.
  const box = renderer.domElement.getBoundingClientRect();
  const onPage = (m) => {
    const v = m.position.clone().project(camera);
    return [box.left + (v.x + 1) / 2 * box.width, box.top + (1 - v.y) / 2 * box.height];
  };
  view.screen = { ee: onPage(eeMarker), ref: onPage(refMarker),
    scene: [box.left, box.top, box.width, box.height] };
  document.body.dataset.screen = JSON.stringify(view.screen);
}
view.listeners.push(render);
window.addEventListener("resize", render);
render();
// For the browser test and screenshots: the first frame has been drawn.
document.body.dataset.rendered = "yes";
