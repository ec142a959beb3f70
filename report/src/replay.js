// The 3D replay: helicopter (body, tail, rotor disc, skids), tether and deck, posed from
// one row of a run. Everything is placed in a group whose axes are NED (x north, y east,
// z down), so poses go in exactly as the CSV has them; the group maps NED to three.js
// (y up). Euler angles are ZYX (yaw, pitch, roll), as in docs/model.md.
import {
  AmbientLight, BoxGeometry, BufferGeometry, CircleGeometry, Color, CylinderGeometry,
  DirectionalLight, DoubleSide, EdgesGeometry, Euler, Float32BufferAttribute, GridHelper, Group,
  HemisphereLight, Line, LineBasicMaterial, LineSegments, Matrix4, Mesh, MeshLambertMaterial,
  PerspectiveCamera, RingGeometry, Scene, SphereGeometry, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export const BACKGROUND = 0xdfe9f3;

const mat = (color, extra = {}) => new MeshLambertMaterial({ color, ...extra });

// A cylinder between two points a, b (NED), radius r.
function rod(a, b, r, material) {
  const va = new Vector3(...a), vb = new Vector3(...b);
  const len = va.distanceTo(vb);
  const m = new Mesh(new CylinderGeometry(r, r, len, 10), material);
  m.position.copy(va).add(vb).multiplyScalar(0.5);
  m.quaternion.setFromUnitVectors(new Vector3(0, 1, 0), vb.sub(va).normalize());
  return m;
}

// The helicopter in body axes (x forward, y starboard, z down), about 2 m long.
function buildHelicopter() {
  const heli = new Group();
  const body = mat(0xc8372d), dark = mat(0x2b2f36);
  const fuselage = new Mesh(new SphereGeometry(0.5, 24, 16), body);
  fuselage.scale.set(1.3, 0.62, 0.72);
  heli.add(fuselage);
  const canopy = new Mesh(new SphereGeometry(0.3, 16, 12), mat(0x7fb3d5));
  canopy.position.set(0.38, 0, -0.08);
  canopy.scale.set(1, 0.9, 0.8);
  heli.add(canopy);
  heli.add(rod([-0.5, 0, -0.1], [-1.7, 0, -0.25], 0.07, body));      // tail boom
  heli.add(rod([-1.7, 0, -0.25], [-1.8, 0, -0.6], 0.05, body));      // fin
  heli.add(rod([0, 0, -0.35], [0, 0, -0.55], 0.04, dark));           // mast
  // Skids: two runners and four struts.
  for (const y of [-0.38, 0.38]) {
    heli.add(rod([-0.55, y, 0.5], [0.6, y, 0.5], 0.03, dark));
    heli.add(rod([0.25, y * 0.6, 0.25], [0.25, y, 0.5], 0.025, dark));
    heli.add(rod([-0.3, y * 0.6, 0.25], [-0.3, y, 0.5], 0.025, dark));
  }
  // Main rotor disc (translucent, radius 0.9 m) with two blades that turn.
  const disc = new Mesh(new CircleGeometry(0.9, 40),
    mat(0x555555, { transparent: true, opacity: 0.22, side: DoubleSide, depthWrite: false }));
  disc.position.z = -0.56;
  heli.add(disc);
  const blades = new Group();
  blades.position.z = -0.56;
  blades.add(new Mesh(new BoxGeometry(1.8, 0.07, 0.015), dark));
  blades.add(new Mesh(new BoxGeometry(0.07, 1.8, 0.015), dark));
  heli.add(blades);
  // Tail rotor disc, in the body x-z plane (a circle lies in x-y: turn it about x).
  const tail = new Mesh(new CircleGeometry(0.22, 24),
    mat(0x555555, { transparent: true, opacity: 0.35, side: DoubleSide, depthWrite: false }));
  tail.rotation.x = Math.PI / 2;
  tail.position.set(-1.75, 0.09, -0.3);
  heli.add(tail);
  return { heli, blades };
}

// The deck in deck axes: top surface at z = 0 through the anchor, 8 m x 6 m.
function buildDeck(wire) {
  const deck = new Group();
  const slab = new BoxGeometry(8, 6, 0.3);
  if (wire) {
    deck.add(new LineSegments(new EdgesGeometry(slab), new LineBasicMaterial({ color: 0x1565c0 })));
  } else {
    const m = new Mesh(slab, mat(0x6d7378));
    deck.add(m);
    const ring = new Mesh(new RingGeometry(1.1, 1.25, 48), mat(0xf2c12e, { side: DoubleSide }));
    ring.position.z = -0.151;
    deck.add(ring);
    const bar = (x, y, w, h) => {
      const b = new Mesh(new BoxGeometry(w, h, 0.01), mat(0xffffff));
      b.position.set(x, y, -0.155);
      deck.add(b);
    };
    bar(0, -0.35, 1.0, 0.12); bar(0, 0.35, 1.0, 0.12); bar(0, 0, 0.12, 0.7);  // "H"
  }
  deck.children.forEach((c) => { c.position.z += 0.15; });  // top surface at z = 0
  return deck;
}

// Creates the replay in container for run; returns {setIndex(i), render(), canvas, info}.
export function createReplay(container, run) {
  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(new Color(BACKGROUND), 1);
  container.appendChild(renderer.domElement);

  const scene = new Scene();
  scene.add(new HemisphereLight(0xffffff, 0x445566, 1.6));
  scene.add(new AmbientLight(0xffffff, 0.4));
  const sun = new DirectionalLight(0xffffff, 1.6);
  sun.position.set(5, 10, 4);
  scene.add(sun);

  // NED -> three.js: north -> -z, east -> +x, down -> -y (a proper rotation).
  const ned = new Group();
  ned.matrixAutoUpdate = false;
  ned.matrix.set(0, 1, 0, 0, 0, 0, -1, 0, -1, 0, 0, 0, 0, 0, 0, 1);
  scene.add(ned);

  const sea = new GridHelper(40, 40, 0x8aa4bd, 0xaec3d6);
  sea.position.y = -1.2;
  scene.add(sea);

  const deck = buildDeck(false);
  ned.add(deck);
  // The deck pose estimated from the tether, when the run has it: a wire outline.
  const hasEstimate = ['x_s_est', 'y_s_est', 'z_s_est', 'phi_s_est', 'theta_s_est']
    .every((n) => run.has(n));
  const deckEst = hasEstimate ? buildDeck(true) : null;
  if (deckEst) ned.add(deckEst);

  const { heli, blades } = buildHelicopter();
  ned.add(heli);

  const cablePos = new Float32BufferAttribute(new Float32Array(6), 3);
  const cableGeom = new BufferGeometry();
  cableGeom.setAttribute('position', cablePos);
  const cable = new Line(cableGeom, new LineBasicMaterial({ color: 0xff8f00 }));
  cable.frustumCulled = false;
  ned.add(cable);

  const rhc = run.summary?.r_hc_m ?? [0, 0, 0.5];
  const camera = new PerspectiveCamera(40, 1, 0.1, 200);
  camera.position.set(7.5, 4.2, 7.5);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 1.0, 0);
  controls.update();

  function resize() {
    const w = container.clientWidth || 600, h = container.clientHeight || 400;
    renderer.setSize(w, h, true);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  resize();
  window.addEventListener('resize', resize);

  const euler = new Euler(0, 0, 0, 'ZYX');
  const pose = (obj, i, p, a) => {
    obj.position.set(run.at(p[0], i), run.at(p[1], i), run.at(p[2], i));
    euler.set(run.at(a[0], i), run.at(a[1], i), a[2] ? run.at(a[2], i) : 0, 'ZYX');
    obj.quaternion.setFromEuler(euler);
  };
  const info = { index: -1, heli: [0, 0, 0] };
  function setIndex(i) {
    pose(deck, i, ['x_s', 'y_s', 'z_s'], ['phi_s', 'theta_s', 'psi_s']);
    if (deckEst) {
      pose(deckEst, i, ['x_s_est', 'y_s_est', 'z_s_est'],
        ['phi_s_est', 'theta_s_est', run.has('psi_s_est') ? 'psi_s_est' : null]);
    }
    pose(heli, i, ['x', 'y', 'z'], ['phi', 'theta', 'psi']);
    blades.rotation.z = run.t[i] * 2 * Math.PI * 0.9;  // a visible turn, not the real speed
    heli.updateMatrix();
    const a = new Vector3(...rhc).applyMatrix4(heli.matrix);
    cablePos.setXYZ(0, a.x, a.y, a.z);
    cablePos.setXYZ(1, run.at('x_s', i), run.at('y_s', i), run.at('z_s', i));
    cablePos.needsUpdate = true;
    info.index = i;
    info.heli = [heli.position.x, heli.position.y, heli.position.z];
  }
  function render() {
    controls.update();
    renderer.render(scene, camera);
  }
  return { setIndex, render, canvas: renderer.domElement, info };
}
