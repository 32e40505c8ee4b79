// The 3-D replay of one simulation run (docs/viewer.md): the robot's cubes coloured by
// hinge kind, the head marked, ground with a grid, shadows, the head's trail, and a camera
// that follows the robot or orbits it. Adam's world is z-up, metres; so is this scene.
//
// Data (written by src/viewer/replay_page.cpp):
//   { cube_size, modules: [{name, kind}], cubes: [{module, k, body, local: [x,y,z,qw,qx,qy,qz]}],
//     times: [frames], poses: [frames][bodies*7] (x y z qw qx qy qz per body), result: {...},
//     terrain?: {samples, spacing, z: [iy * samples + ix]}, target?: [x, y] }
// A cube's world pose is its body's pose composed with its local pose (src/sim/include/adam/simulation.hpp).
import * as THREE from 'three';

export const KIND_COLORS = { rigid: 0x8d99ae, powered: 0xe76f51, elastic: 0x2a9d8f };
const HEAD_COLOR = 0xffc300;

function quat(a, o) {
  return new THREE.Quaternion(a[o + 4], a[o + 5], a[o + 6], a[o + 3]);  // (x, y, z, w)
}

/// Creates a replay in `container` (a positioned element). Returns the controller.
export function createReplay(container, data, options = {}) {
  const s = data.cube_size;
  const nFrames = data.times.length;
  const nBodies = nFrames > 0 ? data.poses[0].length / 7 : 0;
  const duration = nFrames > 0 ? data.times[nFrames - 1] : 0;

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  container.appendChild(renderer.domElement);
  renderer.domElement.classList.add('adam-canvas');

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde7f0);
  scene.fog = new THREE.Fog(0xdde7f0, 60 * s, 160 * s);

  const camera = new THREE.PerspectiveCamera(40, 1, 0.05 * s, 500 * s);
  camera.up.set(0, 0, 1);

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a7f70, 1.4));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  const shadowSpan = 12 * s;
  Object.assign(sun.shadow.camera, { left: -shadowSpan, right: shadowSpan, top: shadowSpan, bottom: -shadowSpan, near: 0.1 * s, far: 80 * s });
  sun.shadow.bias = -0.0005;
  scene.add(sun, sun.target);

  // Ground: a plane that takes shadows, with the grid in its texture (one line per cube
  // edge, a darker one every 10). A texture rather than grid lines: lines that reach
  // behind the camera are dropped by some software renderers (SwiftShader).
  const groundSize = 400 * s;
  const tile = document.createElement('canvas');
  tile.width = tile.height = 1024;
  const g2 = tile.getContext('2d');
  g2.fillStyle = '#f4f1ea';
  g2.fillRect(0, 0, 1024, 1024);
  g2.fillStyle = '#cfc8b8';
  for (let i = 0; i < 10; ++i) { g2.fillRect(i * 102.4 - 1.5, 0, 3, 1024); g2.fillRect(0, i * 102.4 - 1.5, 1024, 3); }
  g2.fillStyle = '#9a927f';
  g2.fillRect(0, 0, 6, 1024); g2.fillRect(1018, 0, 6, 1024); g2.fillRect(0, 0, 1024, 6); g2.fillRect(0, 1018, 1024, 6);
  const gridTex = new THREE.CanvasTexture(tile);
  gridTex.wrapS = gridTex.wrapT = THREE.RepeatWrapping;
  gridTex.repeat.set(groundSize / (10 * s), groundSize / (10 * s));
  gridTex.colorSpace = THREE.SRGBColorSpace;
  gridTex.anisotropy = renderer.capabilities.getMaxAnisotropy();
  const groundMat = new THREE.MeshStandardMaterial({ map: gridTex, roughness: 1 });
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(groundSize, groundSize), groundMat);
  ground.receiveShadow = true;
  scene.add(ground);

  // A terrain (data.terrain: a square grid of heights centred on the origin, row iy at
  // y = -half + iy * spacing): a mesh of the same samples over the plane, which then lies at
  // the fallback floor's level below it (docs/simulation.md, "Terrains").
  const terrain = data.terrain || null;
  let terrainMesh = null;
  function groundHeight(x, y) {
    if (!terrain) return 0;
    const n = terrain.samples, sp = terrain.spacing, half = 0.5 * (n - 1) * sp;
    const u = (x + half) / sp, v = (y + half) / sp;
    if (!(u >= 0 && v >= 0 && u <= n - 1 && v <= n - 1)) return ground.position.z;
    const ix = Math.min(Math.floor(u), n - 2), iy = Math.min(Math.floor(v), n - 2), fu = u - ix, fv = v - iy;
    const z = (i, j) => terrain.z[j * n + i];
    return fu >= fv ? z(ix, iy) + fu * (z(ix + 1, iy) - z(ix, iy)) + fv * (z(ix + 1, iy + 1) - z(ix + 1, iy))
                    : z(ix, iy) + fv * (z(ix, iy + 1) - z(ix, iy)) + fu * (z(ix + 1, iy + 1) - z(ix, iy + 1));
  }
  if (terrain) {
    const n = terrain.samples, side = (n - 1) * terrain.spacing;
    let lowest = 0;
    for (const z of terrain.z) lowest = Math.min(lowest, z);
    ground.position.z = lowest - s;
    const geom = new THREE.PlaneGeometry(side, side, n - 1, n - 1);  // vertex row 0 at y = +side/2
    const pos = geom.attributes.position;
    for (let r = 0; r < n; ++r)
      for (let c = 0; c < n; ++c) pos.setZ(r * n + c, terrain.z[(n - 1 - r) * n + c]);
    geom.computeVertexNormals();
    const tex = gridTex.clone();
    tex.repeat.set(side / (10 * s), side / (10 * s));
    tex.needsUpdate = true;
    terrainMesh = new THREE.Mesh(geom, new THREE.MeshStandardMaterial({ map: tex, roughness: 1, color: 0xe8dcc0 }));
    terrainMesh.receiveShadow = true;
    scene.add(terrainMesh);
  }

  // The target of a directed task (data.target, world x y): a pole with a ball on top.
  let targetMarker = null;
  if (data.target) {
    const [tx, ty] = data.target;
    const tz = groundHeight(tx, ty);
    const mat = new THREE.MeshStandardMaterial({ color: 0x2b6cb0, emissive: 0x0a1f44 });
    const pole = new THREE.Mesh(new THREE.CylinderGeometry(0.05 * s, 0.05 * s, 2 * s, 12), mat);
    pole.rotation.x = Math.PI / 2;  // the cylinder's axis is +y; stand it along z
    pole.position.set(tx, ty, tz + s);
    const ball = new THREE.Mesh(new THREE.SphereGeometry(0.25 * s, 20, 14), mat);
    ball.position.set(tx, ty, tz + 2 * s);
    pole.castShadow = ball.castShadow = true;
    targetMarker = new THREE.Group();
    targetMarker.add(pole, ball);
    scene.add(targetMarker);
  }
  const axes = new THREE.AxesHelper(2 * s);
  axes.position.z = 0.006 * s;
  scene.add(axes);

  // The robot: one mesh per cube, each with dark edges; the head's cubes outlined in yellow.
  const box = new THREE.BoxGeometry(s, s, s);
  const edges = new THREE.EdgesGeometry(box);
  const edgeMat = new THREE.LineBasicMaterial({ color: 0x1d2330 });
  const headEdgeMat = new THREE.LineBasicMaterial({ color: HEAD_COLOR });
  const kindMats = {};
  for (const [kind, color] of Object.entries(KIND_COLORS)) {
    kindMats[kind] = [0, 1].map(k => new THREE.MeshStandardMaterial({
      color: new THREE.Color(color).offsetHSL(0, 0, k ? 0.08 : 0), roughness: 0.6, metalness: 0.05 }));
  }
  const cubes = data.cubes.map(c => {
    const kind = data.modules[c.module].kind;
    const mesh = new THREE.Mesh(box, kindMats[kind][c.k]);
    mesh.castShadow = true;
    mesh.receiveShadow = true;
    mesh.matrixAutoUpdate = false;
    const line = new THREE.LineSegments(edges, c.module === 0 ? headEdgeMat : edgeMat);
    line.scale.setScalar(c.module === 0 ? 1.01 : 1.002);
    mesh.add(line);
    mesh.userData.local = new THREE.Matrix4().compose(
      new THREE.Vector3(c.local[0], c.local[1], c.local[2]), quat(c.local, 0), new THREE.Vector3(1, 1, 1));
    scene.add(mesh);
    return { mesh, body: c.body, module: c.module, k: c.k };
  });
  const headCube = cubes.find(c => c.module === 0 && c.k === 0);

  // The head's marker: a cone above the head, pointing down at it.
  const marker = new THREE.Mesh(new THREE.ConeGeometry(0.18 * s, 0.45 * s, 20),
                                new THREE.MeshStandardMaterial({ color: HEAD_COLOR, emissive: 0x553300 }));
  marker.rotation.x = -Math.PI / 2;  // the cone's axis is +y; point it along -z
  scene.add(marker);

  // Body poses, interpolated between frames.
  const bodyMats = Array.from({ length: nBodies }, () => new THREE.Matrix4());
  const pa = new THREE.Vector3(), pb = new THREE.Vector3(), qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  const one = new THREE.Vector3(1, 1, 1);
  function frameAt(t) {  // index i and weight w with times[i] <= t < times[i+1]
    if (nFrames === 0 || t <= data.times[0]) return [0, 0];
    if (t >= duration) return [nFrames - 1, 0];
    let lo = 0, hi = nFrames - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (data.times[mid] <= t) lo = mid; else hi = mid; }
    return [lo, (t - data.times[lo]) / (data.times[hi] - data.times[lo])];
  }
  function setBodies(t) {
    const [i, w] = frameAt(t);
    const A = data.poses[i], B = data.poses[Math.min(i + 1, nFrames - 1)];
    for (let b = 0; b < nBodies; ++b) {
      const o = 7 * b;
      pa.set(A[o], A[o + 1], A[o + 2]); pb.set(B[o], B[o + 1], B[o + 2]);
      qa.copy(quat(A, o)); qb.copy(quat(B, o));
      pa.lerp(pb, w); qa.slerp(qb, w);
      bodyMats[b].compose(pa, qa, one);
    }
    for (const c of cubes) c.mesh.matrix.multiplyMatrices(bodyMats[c.body], c.mesh.userData.local);
  }
  // The head module's origin: centre of the face its two cubes share, (+s/2, 0, 0) from cube 0.
  const headOffset = new THREE.Vector3(s / 2, 0, 0);
  function headOfMatrix(m) { return headOffset.clone().applyMatrix4(m); }

  // Trail: the head's path over the whole run, drawn up to the current time.
  const headPath = [];
  for (let f = 0; f < nFrames; ++f) {
    setBodies(data.times[f]);
    headPath.push(headOfMatrix(headCube.mesh.matrix));
  }
  const trailGeom = new THREE.BufferGeometry().setFromPoints(headPath.length ? headPath : [new THREE.Vector3()]);
  const trail = new THREE.Line(trailGeom, new THREE.LineBasicMaterial({ color: 0xd62828 }));
  const shadowPts = headPath.map(p => new THREE.Vector3(p.x, p.y, groundHeight(p.x, p.y) + 0.008 * s));
  const trailGround = new THREE.Line(new THREE.BufferGeometry().setFromPoints(shadowPts.length ? shadowPts : [new THREE.Vector3()]),
                                     new THREE.LineBasicMaterial({ color: 0xd62828, transparent: true, opacity: 0.35 }));
  scene.add(trail, trailGround);

  // Robot size, for the camera distance.
  setBodies(0);
  const bbox = new THREE.Box3();
  for (const c of cubes) bbox.expandByPoint(new THREE.Vector3().setFromMatrixPosition(c.mesh.matrix));
  const robotSize = Math.max(bbox.getSize(new THREE.Vector3()).length() + s, 2 * s);

  // Camera: spherical coordinates about a target that follows the robot's centre.
  const view = { azimuth: -Math.PI / 3, elevation: 0.42, distance: 1.9 * robotSize, mode: options.camera || 'follow' };
  const target = new THREE.Vector3();
  const robotCentre = () => {
    const c = new THREE.Vector3();
    for (const q of cubes) c.add(new THREE.Vector3().setFromMatrixPosition(q.mesh.matrix));
    return cubes.length ? c.divideScalar(cubes.length) : c;
  };
  function placeCamera() {
    const ce = Math.cos(view.elevation);
    camera.position.set(target.x + view.distance * ce * Math.cos(view.azimuth),
                        target.y + view.distance * ce * Math.sin(view.azimuth),
                        target.z + view.distance * Math.sin(view.elevation));
    camera.lookAt(target);
    sun.position.set(target.x + 7 * s, target.y - 5 * s, target.z + 11 * s);
    sun.target.position.copy(target);
  }
  // Mouse: drag turns the view, the wheel zooms.
  const el = renderer.domElement;
  let drag = null;
  el.addEventListener('pointerdown', e => { drag = [e.clientX, e.clientY]; el.setPointerCapture(e.pointerId); });
  el.addEventListener('pointerup', () => { drag = null; });
  el.addEventListener('pointermove', e => {
    if (!drag) return;
    view.azimuth -= (e.clientX - drag[0]) * 0.008;
    view.elevation = Math.min(1.5, Math.max(0.03, view.elevation + (e.clientY - drag[1]) * 0.006));
    drag = [e.clientX, e.clientY];
    requestRender();
  });
  el.addEventListener('wheel', e => {
    e.preventDefault();
    view.distance = Math.min(150 * s, Math.max(1.5 * s, view.distance * Math.exp(e.deltaY * 0.001)));
    requestRender();
  }, { passive: false });

  // Playback.
  const state = { t: Math.min(Math.max(options.time || 0, 0), duration), playing: options.autoplay !== false,
                  speed: 1, trail: true, frames: 0, listeners: [] };
  let last = null, pending = false;
  function resize() {
    const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  function draw(dtWall) {
    setBodies(state.t);
    const head = headOfMatrix(headCube.mesh.matrix);
    marker.position.set(head.x, head.y, head.z + 0.9 * s);
    const [i] = frameAt(state.t);
    trail.geometry.setDrawRange(0, state.trail ? i + 1 : 0);
    trailGround.geometry.setDrawRange(0, state.trail ? i + 1 : 0);
    const c = robotCentre();
    if (state.frames === 0 || dtWall === null) target.copy(c);
    else target.lerp(c, Math.min(1, dtWall * 4));  // follow smoothly
    if (view.mode === 'orbit' && state.playing && dtWall) view.azimuth += dtWall * 0.35;
    placeCamera();
    renderer.render(scene, camera);
    state.frames += 1;
    state.head = head;
    for (const f of state.listeners) f(state);
  }
  function tick(now) {
    pending = false;
    const dt = last === null ? 0 : Math.min(0.1, (now - last) / 1000);
    last = now;
    if (state.playing && duration > 0) {
      state.t += dt * state.speed;
      if (state.t > duration) state.t = 0;  // loop
    }
    draw(dt);
    if (state.playing) requestRender();
  }
  function requestRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(tick);
  }
  new ResizeObserver(() => { resize(); requestRender(); }).observe(container);
  resize();
  draw(null);  // the first frame is drawn synchronously
  requestRender();

  // Renders a mask (robot white, everything else black) and returns the share of the
  // canvas the robot covers, in [0, 1]. Used by the browser tests.
  function robotShare() {
    const white = new THREE.MeshBasicMaterial({ color: 0xffffff });
    const saved = { bg: scene.background, fog: scene.fog, vis: [] };
    scene.background = new THREE.Color(0x000000);
    scene.fog = null;
    scene.traverse(o => { if (o !== scene) saved.vis.push([o, o.visible, o.material]); });
    const robot = new Set(cubes.map(c => c.mesh));
    for (const [o] of saved.vis) {
      if (robot.has(o)) o.material = white;
      else if (o.isMesh || o.isLine || o.isLineSegments) o.visible = false;
    }
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let on = 0;
    for (let i = 0; i < px.length; i += 4) if (px[i] > 127) ++on;
    for (const [o, vis, mat] of saved.vis) { o.visible = vis; if (mat) o.material = mat; }
    scene.background = saved.bg;
    scene.fog = saved.fog;
    white.dispose();
    draw(null);
    return on / (w * h);
  }

  return {
    duration, frameCount: nFrames, state, renderer, camera, scene,
    headPath: headPath.map(p => [p.x, p.y, p.z]),
    terrainVertices: terrainMesh ? terrainMesh.geometry.attributes.position.count : 0,
    hasTarget: targetMarker !== null,
    groundHeight,
    setTime(t) { state.t = Math.min(Math.max(t, 0), duration); draw(null); },
    play() { state.playing = true; last = null; requestRender(); },
    pause() { state.playing = false; },
    setSpeed(x) { state.speed = x; },
    setCamera(mode) { view.mode = mode; requestRender(); },
    setTrail(on) { state.trail = on; requestRender(); },
    onFrame(f) { state.listeners.push(f); },
    robotShare,
  };
}
