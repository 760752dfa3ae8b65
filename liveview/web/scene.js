// The nano scene in 3-D (three.js r111 from Debian's libjs-three): the sample plane, the tip at its gap above it,
// the cantilever with its deflection exaggerated and labelled, the particle, the virtual-fixture path and the tip
// force as an arrow at a stated scale. Scene units are nanometres, z up (the sample surface is z = 0).
'use strict';

const NM = 1e9;  // scene units per metre

// 1, 2 or 5 times a power of ten, at most `value`.
function niceFloor(value) {
  const power = Math.pow(10, Math.floor(Math.log10(value)));
  for (const step of [5, 2, 1]) if (step * power <= value) return step * power;
  return power;
}

const scene3d = {
  renderer: null, scene: null, camera: null,
  tip: null, cantilever: null, particle: null, fixture: null, arrow: null,
  tipRadius: 20, tipHeight: 120, beamLength: 400,
  deflectionGain: 1, maxDeflection: 0,   // the drawn bend is gain × δ; the gain drops as larger |δ| come
  arrowScale: 0, maxForce: 0,            // nm of arrow per N of tip force
};

function makeScene() {
  const container = document.getElementById('scene');
  const renderer = new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0x101216);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 1, 1, 1e5);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  const sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(-300, -500, 900);
  scene.add(sun);

  const plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(4000, 4000),
      new THREE.MeshLambertMaterial({color: 0x3a4150}));
  scene.add(plane);
  const grid = new THREE.GridHelper(4000, 80, 0x59627a, 0x485066);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = 0.2;
  scene.add(grid);

  Object.assign(scene3d, {renderer, scene, camera});
  window.addEventListener('resize', resizeScene);
  resizeScene();
}

function resizeScene() {
  const container = document.getElementById('scene');
  const width = container.clientWidth, height = container.clientHeight;
  scene3d.renderer.setSize(width, height);
  scene3d.camera.aspect = width / Math.max(1, height);
  scene3d.camera.updateProjectionMatrix();
}

// The fixed parts, from the server's hello.
function buildScene(hello) {
  const s = scene3d;
  for (const old of [s.tip, s.cantilever, s.particle, s.fixture, s.arrow]) if (old) s.scene.remove(old);
  const sceneInfo = hello.scene;
  s.tipRadius = sceneInfo.tip_radius_m * NM;
  s.tipHeight = Math.max(6 * s.tipRadius, 60);
  s.beamLength = 3 * s.tipHeight;
  Object.assign(s, {deflectionGain: 1, maxDeflection: 0, arrowScale: 0, maxForce: 0});

  // The tip: a cone standing on its spherical apex (the apex is the object's origin).
  const tip = new THREE.Group();
  const material = new THREE.MeshLambertMaterial({color: 0xc8ccd4});
  const apex = new THREE.Mesh(new THREE.SphereBufferGeometry(s.tipRadius, 32, 16), material);
  apex.position.z = s.tipRadius;
  tip.add(apex);
  const coneRadius = s.tipHeight * 0.35;
  const cone = new THREE.Mesh(new THREE.ConeBufferGeometry(coneRadius, s.tipHeight, 32), material);
  cone.rotation.x = -Math.PI / 2;  // point down
  cone.position.z = s.tipRadius + s.tipHeight / 2;
  tip.add(cone);
  s.tip = tip;
  s.scene.add(tip);

  s.cantilever = new THREE.Mesh(new THREE.BoxBufferGeometry(1, s.tipHeight * 0.5, s.tipHeight * 0.08),
      new THREE.MeshLambertMaterial({color: 0xd9a441}));
  s.scene.add(s.cantilever);

  if (sceneInfo.particle_radius_m > 0) {
    const r = sceneInfo.particle_radius_m * NM;
    s.particle = new THREE.Mesh(new THREE.SphereBufferGeometry(r, 32, 16),
        new THREE.MeshLambertMaterial({color: 0x5fb3ff}));
    s.particle.position.z = r;
    s.scene.add(s.particle);
  } else {
    s.particle = null;
  }
  if (sceneInfo.fixture_path_m.length >= 2) {
    const points = sceneInfo.fixture_path_m.map(([x, y]) => new THREE.Vector3(x * NM, y * NM, 0.5));
    s.fixture = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
        new THREE.LineBasicMaterial({color: 0x7fd67f}));
    s.scene.add(s.fixture);
  } else {
    s.fixture = null;
  }
  s.arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1, 0xff7b72);
  s.scene.add(s.arrow);
}

function drawScene(f) {
  const s = scene3d;
  if (!s.tip) return;
  const x = f.stage_position_m[0] * NM, y = f.stage_position_m[1] * NM;
  const gap = Math.max(0, f.gap_m * NM);
  s.tip.position.set(x, y, gap);

  // Cantilever: its free end holds the tip; its base is where the beam would be without deflection, drawn
  // gain × δ away (δ = z_tip − z_base), so the bend shows. The gain adapts to the largest |δ| seen.
  const deflection = f.deflection_m * NM;
  if (Math.abs(deflection) > s.maxDeflection) {
    s.maxDeflection = Math.abs(deflection);
    s.deflectionGain = Math.min(1000, Math.max(1, niceFloor(0.2 * s.beamLength / s.maxDeflection)));
  }
  const endZ = gap + 2 * s.tipRadius + s.tipHeight;
  const baseZ = endZ - s.deflectionGain * deflection;
  const dz = endZ - baseZ;
  const length = Math.hypot(s.beamLength, dz);
  s.cantilever.scale.x = length;
  s.cantilever.position.set(x - s.beamLength / 2, y, (endZ + baseZ) / 2);
  s.cantilever.rotation.set(0, -Math.atan2(dz, s.beamLength), 0);

  if (s.particle) s.particle.position.set(f.particle_position_m[0] * NM, f.particle_position_m[1] * NM,
      s.particle.position.z);

  // Force arrow at the apex: length = scale × |F|, the scale a round number fixed by the largest force seen.
  const F = new THREE.Vector3(f.tip_force_N[0], f.tip_force_N[1], f.tip_force_N[2]);
  const magnitude = F.length();
  if (magnitude > s.maxForce) {
    s.maxForce = magnitude;
    s.arrowScale = niceFloor(1.5 * s.tipHeight / s.maxForce);
  }
  const arrowLength = s.arrowScale * magnitude;
  if (arrowLength > 1e-3) {
    s.arrow.visible = true;
    s.arrow.position.set(x, y, gap);
    s.arrow.setDirection(F.normalize());
    s.arrow.setLength(arrowLength, Math.min(0.3 * arrowLength, 12), Math.min(0.2 * arrowLength, 8));
  } else {
    s.arrow.visible = false;
  }

  const look = new THREE.Vector3(x - s.beamLength * 0.3, y, gap + s.tipHeight * 0.6);
  s.camera.position.set(look.x + s.beamLength * 0.4, look.y - s.beamLength * 2.2, look.z + s.beamLength * 0.8);
  s.camera.lookAt(look);
  s.renderer.render(s.scene, s.camera);

  setText('deflection-label', 'cantilever deflection δ = ' + formatSi(f.deflection_m, 'm', 3) +
      ' (drawn ×' + s.deflectionGain + ')');
  // The scale in the force's own unit: "1 pN = 100 nm".
  const unitForce = Math.pow(1000, Math.floor(Math.log10(Math.max(s.maxForce, 1e-18)) / 3));
  setText('arrow-label', s.arrowScale > 0 ?
      'force arrow: ' + formatSi(unitForce, 'N', 1) + ' = ' + formatSi(s.arrowScale * unitForce / NM, 'm', 3) +
      ' (|F| = ' + formatSi(magnitude, 'N', 3) + ')' : 'force arrow: no force yet');
  placeLabel('deflection-label', new THREE.Vector3(x - s.beamLength * 0.6, y, (endZ + baseZ) / 2 + 20));
}

// Puts an overlay label at a scene point.
function placeLabel(id, point) {
  const p = point.clone().project(scene3d.camera);
  const canvas = scene3d.renderer.domElement;
  const label = document.getElementById(id);
  label.style.left = ((p.x + 1) / 2 * canvas.clientWidth) + 'px';
  label.style.top = ((1 - p.y) / 2 * canvas.clientHeight) + 'px';
}

// Dynamic resolution: the scene's pixels are what a software renderer spends its time on, so below 40 frames/s the
// scene renders at 3/4 of the resolution before (down to 1/4); after 3 s at 58 frames/s or more it goes back up.
const kMinResolution = 0.25;
let fastSeconds = 0;
function adaptResolution(rate) {
  const s = scene3d;
  const full = window.devicePixelRatio || 1;
  let ratio = s.renderer.getPixelRatio();
  fastSeconds = rate >= 58 ? fastSeconds + 1 : 0;
  if (rate < 40 && ratio > kMinResolution * full) {
    ratio = Math.max(kMinResolution * full, ratio * 0.75);
  } else if (fastSeconds >= 3 && ratio < full) {
    ratio = Math.min(full, ratio / 0.75);
    fastSeconds = 0;
  } else {
    return;
  }
  s.renderer.setPixelRatio(ratio);
  resizeScene();
  view.rateNote = ratio < full ? ' (scene at ' + Math.round(100 * ratio / full) + ' %)' : '';
}

window.addEventListener('load', () => {
  makeScene();
  view.onRate.push(adaptResolution);
  view.onHello.push(buildScene);
  view.onDraw.push(drawScene);
});
