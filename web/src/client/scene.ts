// The three.js view: capsules in a water-like scene, the camera following the
// creature's centre of mass. Knows nothing of the worker or of wasm.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Vec3 } from '../shared/protocol';

const FLOATS_PER_POSE = 7;
/** Looking up toward the surface, level (the fog's colour), and down into the deep. */
const WATER_UP = new THREE.Color(0x7cc8e4);
const WATER_LEVEL = new THREE.Color(0x1d6a93);
const WATER_DOWN = new THREE.Color(0x041a2c);
const DOME_RADIUS = 300;
const BODY = 0xd9773f;
/** The central body is drawn brighter, as in the paper's Figure 10. */
const CENTRAL = 0xffd34d;
const GRID_CELL = 2;
const PATH_COLOUR = 0xfff2a8;
const HANDLE = 0x7cc8e4;
const HANDLE_SELECTED = 0xff5fa2;
const TARGET = 0xff3d7f;
const TRAIL = 0xffffff;
/** At most this many centre-of-mass dots; the oldest go first. */
const MAX_TRAIL = 4000;
const GRID_SIZE = 120;

export class SwimScene {
  readonly renderer: THREE.WebGLRenderer;
  readonly camera: THREE.PerspectiveCamera;
  readonly controls: OrbitControls;
  readonly #scene = new THREE.Scene();
  readonly #creature = new THREE.Group();
  readonly #grid: THREE.LineSegments;
  readonly #snow: THREE.Points;
  readonly #dome: THREE.Mesh;
  #parts: THREE.Mesh[] = [];
  #gridDepth = -6;
  readonly #canvas: HTMLCanvasElement;
  readonly #qa = new THREE.Quaternion();
  readonly #qb = new THREE.Quaternion();
  readonly #target = new THREE.Vector3();
  readonly #move = new THREE.Vector3();
  readonly #path = new THREE.Group();
  #pathLine: THREE.Line | null = null;
  #handles: THREE.Mesh[] = [];
  readonly #handleGeometry = new THREE.SphereGeometry(0.18, 16, 10);
  readonly #targetMarker: THREE.Mesh;
  readonly #trail: THREE.Points;
  #trailCount = 0;
  readonly #raycaster = new THREE.Raycaster();

  constructor(canvas: HTMLCanvasElement) {
    this.#canvas = canvas;
    // preserveDrawingBuffer: tests (and people) can read the pixels after a frame.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;

    this.camera = new THREE.PerspectiveCamera(50, 1, 0.05, 400);
    this.camera.position.set(4, 2.5, 5);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.controls.maxDistance = 120;

    const scene = this.#scene;
    // The water: a dome shaded by direction that the fog fades into at eye level.
    scene.background = WATER_LEVEL.clone();
    scene.fog = new THREE.FogExp2(WATER_LEVEL.getHex(), 0.03);
    this.#dome = waterDome();
    scene.add(this.#dome);
    scene.add(new THREE.HemisphereLight(0xcdeeff, 0x0a2638, 1.6));
    const sun = new THREE.DirectionalLight(0xfff4dd, 2.2);
    sun.position.set(3, 10, 2);
    scene.add(sun);

    this.#grid = seabedGrid(GRID_SIZE, GRID_CELL);
    scene.add(this.#grid);

    this.#snow = marineSnow();
    scene.add(this.#snow);
    scene.add(this.#creature);
    scene.add(this.#path);

    this.#targetMarker = new THREE.Mesh(
      new THREE.OctahedronGeometry(0.22),
      new THREE.MeshBasicMaterial({ color: TARGET, wireframe: true, fog: false }),
    );
    this.#targetMarker.name = 'target';
    this.#targetMarker.visible = false;
    scene.add(this.#targetMarker);

    const trail = new THREE.BufferGeometry();
    trail.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * MAX_TRAIL), 3));
    trail.setDrawRange(0, 0);
    this.#trail = new THREE.Points(trail, new THREE.PointsMaterial({ color: TRAIL, size: 0.09, transparent: true, opacity: 0.9, depthWrite: false }));
    this.#trail.frustumCulled = false;
    scene.add(this.#trail);
  }

  /** Draws the path as a line with a handle (sphere) per point; `selected` is highlighted. */
  setPath(points: readonly Vec3[], selected: number): void {
    if (this.#pathLine) {
      this.#pathLine.geometry.dispose();
      (this.#pathLine.material as THREE.Material).dispose();
      this.#path.remove(this.#pathLine);
      this.#pathLine = null;
    }
    for (const h of this.#handles) {
      (h.material as THREE.Material).dispose();
      this.#path.remove(h);
    }
    this.#handles = [];
    if (points.length >= 2) {
      const geometry = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
      this.#pathLine = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: PATH_COLOUR, fog: false }));
      this.#pathLine.name = 'path';
      this.#path.add(this.#pathLine);
    }
    points.forEach((p, i) => {
      const material = new THREE.MeshBasicMaterial({ color: i === selected ? HANDLE_SELECTED : HANDLE, transparent: true, opacity: 0.85, fog: false });
      const h = new THREE.Mesh(this.#handleGeometry, material);
      h.position.set(p[0], p[1], p[2]);
      h.scale.setScalar(i === selected ? 1.35 : 1);
      h.userData['index'] = i;
      this.#handles.push(h);
      this.#path.add(h);
    });
  }

  /** Shows the path's handles (while editing) or hides them (the line stays). */
  showHandles(show: boolean): void {
    for (const h of this.#handles) h.visible = show;
  }

  /** The handle under a point of the canvas (client coordinates), or -1. */
  pickHandle(clientX: number, clientY: number): number {
    if (!this.#ray(clientX, clientY)) return -1;
    const hit = this.#raycaster.intersectObjects(this.#handles.filter((h) => h.visible), false)[0];
    const index = hit?.object.userData['index'];
    return typeof index === 'number' ? index : -1;
  }

  /**
   * Where a point of the canvas meets the dragging plane through `through`:
   * horizontal (y = const), or, `vertical`, upright and facing the camera. Null when it misses.
   */
  planePoint(clientX: number, clientY: number, through: Vec3, vertical: boolean): Vec3 | null {
    if (!this.#ray(clientX, clientY)) return null;
    const origin = new THREE.Vector3(through[0], through[1], through[2]);
    const normal = new THREE.Vector3(0, 1, 0);
    if (vertical) {
      this.camera.getWorldDirection(normal);
      normal.y = 0;
      if (normal.lengthSq() < 1e-9) return null;
      normal.normalize();
    }
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(normal, origin);
    const out = new THREE.Vector3();
    if (!this.#raycaster.ray.intersectPlane(plane, out)) return null;
    if (out.distanceTo(origin) > 200) return null;
    return [out.x, out.y, out.z];
  }

  /** The target point while following a path (null hides the marker). */
  setTarget(target: ArrayLike<number> | null): void {
    const ok = target !== null && target.length === 3 && Number.isFinite(target[0]) && Number.isFinite(target[1]) && Number.isFinite(target[2]);
    this.#targetMarker.visible = ok;
    if (ok) this.#targetMarker.position.set(target[0] ?? 0, target[1] ?? 0, target[2] ?? 0);
  }

  /** Adds centre-of-mass dots (3 floats each); beyond MAX_TRAIL the oldest are dropped. */
  addTrail(dots: Float32Array): void {
    const position = this.#trail.geometry.getAttribute('position') as THREE.BufferAttribute;
    const buf = position.array as Float32Array;
    const n = Math.floor(dots.length / 3);
    if (n === 0) return;
    let count = this.#trailCount;
    if (count + n > MAX_TRAIL) {
      const keep = Math.max(0, MAX_TRAIL - n);
      buf.copyWithin(0, 3 * (count - keep), 3 * count);
      count = keep;
    }
    buf.set(dots.subarray(3 * Math.max(0, n - MAX_TRAIL)), 3 * count);
    this.#trailCount = Math.min(MAX_TRAIL, count + n);
    this.#trail.geometry.setDrawRange(0, this.#trailCount);
    position.needsUpdate = true;
  }

  clearTrail(): void {
    this.#trailCount = 0;
    this.#trail.geometry.setDrawRange(0, 0);
  }

  get trailDots(): number {
    return this.#trailCount;
  }

  #ray(clientX: number, clientY: number): boolean {
    const rect = this.#canvas.getBoundingClientRect();
    if (rect.width === 0 || rect.height === 0) return false;
    const ndc = new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    this.camera.updateMatrixWorld();
    this.#raycaster.setFromCamera(ndc, this.camera);
    return true;
  }

  /** Replaces the creature: `shapes` is `[radius, length]` per part, `poses` 7 floats per part. */
  setCreature(shapes: Float32Array, centralBody: number, poses: Float32Array, com: Vec3): void {
    this.#clearCreature();
    const parts = Math.floor(shapes.length / 2);
    let extent = 0.5;
    for (let i = 0; i < parts; i++) {
      const radius = shapes[2 * i] ?? 0.1;
      const length = shapes[2 * i + 1] ?? 0.2;
      const geometry = new THREE.CapsuleGeometry(radius, length, 6, 16);
      // three's capsule runs along Y; ours run along their local Z.
      geometry.rotateX(Math.PI / 2);
      const central = i === centralBody;
      const material = new THREE.MeshStandardMaterial({
        color: central ? CENTRAL : BODY,
        emissive: central ? 0x4a3300 : 0x1a0800,
        roughness: 0.5,
        metalness: 0.05,
      });
      const mesh = new THREE.Mesh(geometry, material);
      mesh.name = central ? `part ${i} (central)` : `part ${i}`;
      this.#parts.push(mesh);
      this.#creature.add(mesh);
      const x = (poses[FLOATS_PER_POSE * i] ?? 0) - com[0];
      const y = (poses[FLOATS_PER_POSE * i + 1] ?? 0) - com[1];
      const z = (poses[FLOATS_PER_POSE * i + 2] ?? 0) - com[2];
      extent = Math.max(extent, Math.hypot(x, y, z) + radius + length / 2);
    }
    this.showPoses(poses, poses, 1);

    // Frame the whole body from above and to the side; the grid lies well below.
    const distance = Math.max(3, 4.5 * extent);
    this.#target.set(com[0], com[1], com[2]);
    this.controls.target.copy(this.#target);
    this.camera.position.set(com[0] + 0.55 * distance, com[1] + 0.45 * distance, com[2] + 0.7 * distance);
    this.#gridDepth = com[1] - Math.max(6, 3 * extent);
    this.#placeGrid();
    this.#snow.position.set(com[0], com[1], com[2]);
    this.controls.update();
  }

  /** Draws the poses `alpha` of the way from `from` to `to` (positions lerped, rotations slerped). */
  showPoses(from: Float32Array, to: Float32Array, alpha: number): void {
    const t = Math.min(1, Math.max(0, alpha));
    this.#parts.forEach((mesh, i) => {
      const k = FLOATS_PER_POSE * i;
      if (k + 6 >= to.length) return;
      const a = from.length === to.length ? from : to;
      const p = (j: number) => (a[k + j] ?? 0) * (1 - t) + (to[k + j] ?? 0) * t;
      mesh.position.set(p(0), p(1), p(2));
      this.#qa.set(a[k + 3] ?? 0, a[k + 4] ?? 0, a[k + 5] ?? 0, a[k + 6] ?? 1);
      this.#qb.set(to[k + 3] ?? 0, to[k + 4] ?? 0, to[k + 5] ?? 0, to[k + 6] ?? 1);
      mesh.quaternion.slerpQuaternions(this.#qa, this.#qb, t).normalize();
    });
  }

  /** Eases the orbit target (and the camera with it) toward the centre of mass. */
  follow(com: Vec3, seconds: number): void {
    if (!com.every(Number.isFinite)) return;
    const k = 1 - Math.exp(-4 * Math.min(Math.max(seconds, 0), 0.5));
    this.#target.set(com[0], com[1], com[2]);
    this.#move.subVectors(this.#target, this.controls.target).multiplyScalar(k);
    this.controls.target.add(this.#move);
    this.camera.position.add(this.#move);
    this.#placeGrid();
  }

  render(): void {
    this.#resize();
    this.controls.update();
    this.#dome.position.copy(this.camera.position);
    this.renderer.render(this.#scene, this.camera);
  }

  dispose(): void {
    this.#clearCreature();
    this.controls.dispose();
    this.renderer.dispose();
  }

  /** The grid follows the target by whole cells, so it looks endless and never slides. */
  #placeGrid(): void {
    const t = this.controls.target;
    this.#grid.position.set(Math.round(t.x / GRID_CELL) * GRID_CELL, this.#gridDepth, Math.round(t.z / GRID_CELL) * GRID_CELL);
  }

  #clearCreature(): void {
    for (const mesh of this.#parts) {
      mesh.geometry.dispose();
      (mesh.material as THREE.Material).dispose();
      this.#creature.remove(mesh);
    }
    this.#parts = [];
  }

  #resize(): void {
    const width = this.#canvas.clientWidth;
    const height = this.#canvas.clientHeight;
    if (width === 0 || height === 0) return;
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x === width && size.y === height) return;
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
  }
}

/** A sphere around the camera, light toward the surface, dark toward the deep. */
function waterDome(): THREE.Mesh {
  const geometry = new THREE.SphereGeometry(DOME_RADIUS, 48, 24);
  const position = geometry.getAttribute('position');
  const colours = new Float32Array(3 * position.count);
  const c = new THREE.Color();
  for (let i = 0; i < position.count; i++) {
    const up = position.getY(i) / DOME_RADIUS; // -1 (down) to 1 (up)
    if (up >= 0) c.lerpColors(WATER_LEVEL, WATER_UP, Math.pow(up, 0.7));
    else c.lerpColors(WATER_LEVEL, WATER_DOWN, Math.pow(-up, 0.6));
    c.toArray(colours, 3 * i);
  }
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  const material = new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.BackSide, fog: false, depthWrite: false });
  const dome = new THREE.Mesh(geometry, material);
  dome.renderOrder = -1;
  dome.frustumCulled = false;
  return dome;
}

/**
 * A grid on the XZ plane, like three's GridHelper but cut into one segment per
 * cell: a software rasteriser (SwiftShader, headless Chromium) drops whole lines
 * that pass behind the camera, which took every nearby line of a GridHelper.
 */
function seabedGrid(size: number, cell: number): THREE.LineSegments {
  const n = Math.round(size / cell);
  const half = size / 2;
  const positions: number[] = [];
  const colours: number[] = [];
  const major = new THREE.Color(0x9fe0f5);
  const minor = new THREE.Color(0x5aaed0);
  for (let i = 0; i <= n; i++) {
    const u = -half + i * cell;
    // Every fifth line, counted from the centre, is brighter (10 m apart at 2 m cells).
    const c = Math.abs(i - Math.floor(n / 2)) % 5 === 0 ? major : minor;
    for (let j = 0; j < n; j++) {
      const a = -half + j * cell;
      const b = a + cell;
      positions.push(u, 0, a, u, 0, b, a, 0, u, b, 0, u);
      for (let k = 0; k < 4; k++) colours.push(c.r, c.g, c.b);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(colours, 3));
  const material = new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.32, depthWrite: false });
  return new THREE.LineSegments(geometry, material);
}

/** Drifting specks that show motion against the water; a fixed pseudo-random cloud. */
function marineSnow(): THREE.Points {
  const count = 1200;
  const positions = new Float32Array(3 * count);
  let seed = 12345;
  const rand = () => {
    seed = (seed * 1664525 + 1013904223) >>> 0;
    return seed / 2 ** 32;
  };
  for (let i = 0; i < positions.length; i++) positions[i] = (rand() - 0.5) * 60;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  const material = new THREE.PointsMaterial({ color: 0xcfefff, size: 0.05, transparent: true, opacity: 0.7, depthWrite: false });
  return new THREE.Points(geometry, material);
}
