// The three.js view: capsules in a water-like scene, the camera following the
// creature's centre of mass (or not: `followCamera`). The water: a dome shaded
// light toward the surface and dark toward the deep with a soft glow where the
// sun is, fog at eye level, shafts of light from above, a seabed far below with
// a grid, moving caustics and the creature's soft shadow, and drifting specks
// ("marine snow") that show motion. Knows nothing of the worker or of wasm.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Vec3 } from '../shared/protocol';

const FLOATS_PER_POSE = 7;
/** Looking up toward the surface, level (the fog's colour), and down into the deep. */
const WATER_UP = new THREE.Color(0x7cc8e4);
const WATER_LEVEL = new THREE.Color(0x1d6a93);
const WATER_DOWN = new THREE.Color(0x041a2c);
const SUN_GLOW = new THREE.Color(0xd8f4ff);
const DOME_RADIUS = 300;
const BODY = 0xd9773f;
/** The central body is drawn brighter, as in the paper's Figure 10. */
const CENTRAL = 0xffd34d;
const GRID_CELL = 2;
const PATH_COLOUR = 0xfff2a8;
/** The arrow on a path's first point. */
const START_COLOUR = 0x3ddc84;
/** A direction arrow about this often along a path (m). */
const DIRECTION_EVERY = 3;
const HANDLE = 0x7cc8e4;
const HANDLE_SELECTED = 0xff5fa2;
/** A path handle's radius on screen (CSS pixels), whatever the distance: small enough to see the scene past it. */
const HANDLE_PX = 7;
const HANDLE_SELECTED_PX = 10;
/** How near (CSS pixels) a press must land to a handle to grab it: a fingertip needs more room than a mouse. */
const PICK_PX = { mouse: 14, touch: 26 } as const;
/** The view of a fitted path: from this far above the horizontal (radians), from the side. */
const FIT_ELEVATION = 0.75;
const TARGET = 0xff3d7f;
const TRAIL = 0xffffff;
/** At most this many centre-of-mass dots; the oldest go first. */
const MAX_TRAIL = 4000;
const GRID_SIZE = 120;
/** The sun's direction (toward it): up and a little to one side, as the light comes. */
const SUN_DIR = new THREE.Vector3(0.3, 1, 0.2).normalize();
const SEABED = 0x0b3346;
/** Marine snow fills a cube this wide around the view's target and wraps at its faces. */
const SNOW_BOX = 40;
const SNOW_COUNT = 1400;
/** Light shafts around the target, and how far they reach. */
const SHAFTS = 7;
const SHAFT_AREA = 18;
const SHAFT_HEIGHT = 34;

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
  /** Where the path starts (a green arrow) and which way it runs (arrows along it). */
  #pathMarks: THREE.Mesh[] = [];
  readonly #arrowGeometry = new THREE.ConeGeometry(0.16, 0.5, 12).rotateX(Math.PI / 2);
  #handles: THREE.Mesh[] = [];
  /** A unit sphere, scaled each frame to HANDLE_PX on screen. */
  readonly #handleGeometry = new THREE.SphereGeometry(1, 16, 10);
  #selectedHandle = -1;
  /** The GPU fence of the last frame drawn, when it was drawn, and the frames skipped waiting for it. */
  #fence: WebGLSync | null = null;
  #fencedAt = 0;
  #skipped = 0;
  #shown = 0;
  /** Software WebGL's pipeline (see `render`): the off-screen target, the quad that copies it, the task that fills it. */
  readonly #pipeline: {
    target: THREE.WebGLRenderTarget;
    quad: THREE.Scene;
    camera: THREE.OrthographicCamera;
    channel: MessageChannel;
    /** A frame is drawn in the target and not yet shown. */
    ready: boolean;
    /** The task that draws the next one is on its way. */
    queued: boolean;
  } | null = null;
  /** The view is fitted to the path: the camera holds still instead of following the creature. */
  #framed = false;
  /** Software WebGL (no GPU): drawn at a lower resolution without antialiasing, so a frame stays short. */
  readonly software: boolean;
  readonly #targetMarker: THREE.Mesh;
  readonly #trail: THREE.Points;
  #trailCount = 0;
  readonly #raycaster = new THREE.Raycaster();
  /** Whether the view keeps the creature in the middle as it swims (else the camera stays put). */
  followCamera = true;
  readonly #seabed: THREE.Mesh;
  readonly #caustics: THREE.Mesh[] = [];
  readonly #shadow: THREE.Mesh;
  readonly #shafts = new THREE.Group();
  readonly #snowBase: Float32Array;
  #extent = 1;
  #com = new THREE.Vector3();
  #lastRender = performance.now();
  #clockSeconds = 0;

  constructor(canvas: HTMLCanvasElement) {
    this.#canvas = canvas;
    // A software rasteriser (SwiftShader, llvmpipe: no GPU, as on some school machines and in
    // headless tests) fills every pixel on the CPU the workers need: a full-size antialiased
    // frame took 100 to 200 ms there, a half-size plain one under 60 (npm run bench:longtasks).
    this.software = softwareWebGl();
    // preserveDrawingBuffer: tests (and people) can read the pixels after a frame.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: !this.software, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(this.software ? 0.5 : Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    if (this.software && this.renderer.capabilities.isWebGL2) {
      // Linear light in half floats, so the copy's sRGB encoding does not band the dark water.
      const float = this.renderer.extensions.has('EXT_color_buffer_float') || this.renderer.extensions.has('EXT_color_buffer_half_float');
      const target = new THREE.WebGLRenderTarget(1, 1, { type: float ? THREE.HalfFloatType : THREE.UnsignedByteType, depthBuffer: true });
      const quad = new THREE.Scene();
      quad.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2), new THREE.MeshBasicMaterial({ map: target.texture, depthTest: false, depthWrite: false, toneMapped: false })));
      const channel = new MessageChannel();
      channel.port1.onmessage = () => this.#drawOffscreen();
      this.#pipeline = { target, quad, camera: new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1), channel, ready: false, queued: false };
    }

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
    // Soft light: sky above, deep water below, the sun from above, a cool rim from behind.
    scene.add(new THREE.HemisphereLight(0xcdeeff, 0x0a2638, 1.6));
    const sun = new THREE.DirectionalLight(0xfff4dd, 2.2);
    sun.position.copy(SUN_DIR).multiplyScalar(10);
    scene.add(sun);
    const rim = new THREE.DirectionalLight(0x6fc9ff, 0.7);
    rim.position.set(-4, -2, -6);
    scene.add(rim);

    this.#seabed = new THREE.Mesh(new THREE.PlaneGeometry(2 * DOME_RADIUS, 2 * DOME_RADIUS), new THREE.MeshLambertMaterial({ color: SEABED }));
    this.#seabed.rotation.x = -Math.PI / 2;
    this.#seabed.name = 'seabed';
    scene.add(this.#seabed);
    const causticMap = causticTexture();
    for (const [scale, opacity] of [
      [7, 0.16],
      [11, 0.11],
    ] as const) {
      const map = causticMap.clone();
      map.repeat.set(GRID_SIZE / scale, GRID_SIZE / scale);
      map.needsUpdate = true;
      // The pattern is the alpha of a pale colour (normal blending), so the fog fades it with the floor.
      const layer = new THREE.Mesh(
        new THREE.PlaneGeometry(GRID_SIZE, GRID_SIZE),
        new THREE.MeshBasicMaterial({ alphaMap: map, color: 0xa8ecff, transparent: true, opacity, depthWrite: false }),
      );
      layer.rotation.x = -Math.PI / 2;
      layer.name = 'caustics';
      this.#caustics.push(layer);
      scene.add(layer);
    }
    this.#shadow = new THREE.Mesh(
      new THREE.CircleGeometry(1, 32),
      new THREE.MeshBasicMaterial({ map: shadowTexture(), color: 0x000000, transparent: true, opacity: 0.5, depthWrite: false }),
    );
    this.#shadow.rotation.x = -Math.PI / 2;
    this.#shadow.name = 'shadow';
    scene.add(this.#shadow);

    this.#grid = seabedGrid(GRID_SIZE, GRID_CELL);
    scene.add(this.#grid);

    lightShafts(this.#shafts);
    scene.add(this.#shafts);

    this.#snow = marineSnow(SNOW_COUNT, SNOW_BOX);
    this.#snowBase = Float32Array.from((this.#snow.geometry.getAttribute('position') as THREE.BufferAttribute).array as Float32Array);
    scene.add(this.#snow);
    scene.add(this.#creature);
    // Hidden until a path is followed or edited.
    this.#path.visible = false;
    scene.add(this.#path);

    this.#targetMarker = new THREE.Mesh(
      new THREE.OctahedronGeometry(0.22),
      new THREE.MeshBasicMaterial({ color: TARGET, wireframe: true, fog: false }),
    );
    (window as unknown as { __three: unknown }).__three = { scene, renderer: this.renderer, shafts: this.#shafts, caustics: this.#caustics, snow: this.#snow, dome: this.#dome, grid: this.#grid, seabed: this.#seabed };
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

  /** Shows or hides the path and its handles (hidden while swimming straight, so they do not hide the creature). */
  setPathShown(shown: boolean): void {
    this.#path.visible = shown;
  }

  get pathShown(): boolean {
    return this.#path.visible;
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
    for (const m of this.#pathMarks) {
      (m.material as THREE.Material).dispose();
      this.#path.remove(m);
    }
    this.#pathMarks = [];
    this.#markDirection(points);
    if (points.length >= 2) {
      const geometry = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
      this.#pathLine = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: PATH_COLOUR, fog: false }));
      this.#pathLine.name = 'path';
      this.#path.add(this.#pathLine);
    }
    points.forEach((p, i) => {
      const material = new THREE.MeshBasicMaterial({ color: i === selected ? HANDLE_SELECTED : HANDLE, transparent: true, opacity: 0.85, fog: false, depthTest: i !== selected });
      const h = new THREE.Mesh(this.#handleGeometry, material);
      h.position.set(p[0], p[1], p[2]);
      h.userData['index'] = i;
      if (i === selected) h.renderOrder = 2;
      this.#handles.push(h);
      this.#path.add(h);
    });
    this.#selectedHandle = selected;
    this.#sizeHandles();
  }

  /**
   * The start (a green arrow on the first point, along the first segment) and the
   * direction (an arrow about every 3 m of path, pointing the way it runs), so a
   * loop shows where it begins and which way round it goes.
   */
  #markDirection(points: readonly Vec3[]): void {
    const v = points.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
    const arrow = (at: THREE.Vector3, dir: THREE.Vector3, colour: number, scale: number): void => {
      const m = new THREE.Mesh(this.#arrowGeometry, new THREE.MeshBasicMaterial({ color: colour, fog: false }));
      m.position.copy(at);
      m.lookAt(at.clone().add(dir));
      m.scale.setScalar(scale);
      m.name = colour === START_COLOUR ? 'path-start' : 'path-direction';
      this.#pathMarks.push(m);
      this.#path.add(m);
    };
    const first = v.findIndex((p, i) => i > 0 && p.distanceTo(v[0] as THREE.Vector3) > 1e-6);
    if (first < 0) return;
    const start = v[0] as THREE.Vector3;
    arrow(start, (v[first] as THREE.Vector3).clone().sub(start).normalize(), START_COLOUR, 2);
    let since = 0;
    for (let i = 1; i < v.length; i++) {
      const a = v[i - 1] as THREE.Vector3;
      const b = v[i] as THREE.Vector3;
      const len = a.distanceTo(b);
      if (len < 1e-6) continue;
      const dir = b.clone().sub(a).normalize();
      let along = DIRECTION_EVERY - since;
      while (along < len) {
        arrow(a.clone().addScaledVector(dir, along), dir, PATH_COLOUR, 1);
        along += DIRECTION_EVERY;
      }
      since = (since + len) % DIRECTION_EVERY;
    }
  }

  /** How many start and direction marks the path shows (for the tests). */
  get pathMarks(): { start: number; direction: number } {
    return {
      start: this.#pathMarks.filter((m) => m.name === 'path-start').length,
      direction: this.#pathMarks.filter((m) => m.name === 'path-direction').length,
    };
  }

  /** The path's points, for a fit or a pick (the handles' positions). */
  get handleCount(): number {
    return this.#handles.length;
  }

  /** World metres per CSS pixel at distance `d` from the camera. */
  #metresPerPixel(d: number): number {
    const h = this.#canvas.clientHeight || 1;
    return (2 * d * Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2)) / h;
  }

  /** Every handle HANDLE_PX across on screen (the selected one a little more), however near or far. */
  #sizeHandles(): void {
    for (const h of this.#handles) {
      const d = h.position.distanceTo(this.camera.position);
      const px = h.userData['index'] === this.#selectedHandle ? HANDLE_SELECTED_PX : HANDLE_PX;
      h.scale.setScalar(Math.max(1e-4, px * this.#metresPerPixel(d)));
    }
  }

  /** Frames `points`: the camera looks at their middle from above and aside, far enough to see them all; it then holds still (`unframe` to follow again). */
  fitPath(points: readonly Vec3[]): void {
    if (points.length === 0) return;
    const box = new THREE.Box3();
    for (const p of points) box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2]));
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    const r = Math.max(1, sphere.radius);
    const aspect = this.camera.aspect > 0 ? this.camera.aspect : 1;
    const halfV = THREE.MathUtils.degToRad(this.camera.fov) / 2;
    const halfH = Math.atan(Math.tan(halfV) * aspect);
    const distance = (1.12 * r) / Math.sin(Math.min(halfV, halfH));
    const c = sphere.center;
    const dir = new THREE.Vector3(0.35, Math.tan(FIT_ELEVATION), 1).normalize();
    this.#target.copy(c);
    this.controls.target.copy(c);
    this.camera.position.copy(c).addScaledVector(dir, distance);
    this.camera.far = Math.max(400, 3 * distance);
    this.camera.updateProjectionMatrix();
    this.#framed = true;
    this.controls.update();
    this.#placeGrid();
    this.#sizeHandles();
  }

  /** Whether the view is fitted to the path (the camera does not follow the creature). */
  get framed(): boolean {
    return this.#framed;
  }

  /** Back to following the creature (if follow camera is on). */
  unframe(): void {
    this.#framed = false;
  }

  /** Shows the path's handles (while editing) or hides them (the line stays). */
  showHandles(show: boolean): void {
    for (const h of this.#handles) h.visible = show;
  }

  /**
   * The handle nearest a press on the canvas (client coordinates), within
   * PICK_PX on screen (more for a finger), in front of the camera; or -1.
   */
  pickHandle(clientX: number, clientY: number, pointer: 'mouse' | 'touch' | 'pen' = 'mouse'): number {
    const rect = this.#canvas.getBoundingClientRect();
    if (rect.width === 0 || rect.height === 0) return -1;
    this.camera.updateMatrixWorld();
    const reach = pointer === 'touch' ? PICK_PX.touch : PICK_PX.mouse;
    let best = -1;
    let bestD = reach * reach;
    const v = new THREE.Vector3();
    for (const h of this.#handles) {
      if (!h.visible) continue;
      v.copy(h.position).project(this.camera);
      if (v.z < -1 || v.z > 1) continue; // behind the camera or beyond its far plane
      const x = rect.left + ((v.x + 1) / 2) * rect.width;
      const y = rect.top + ((1 - v.y) / 2) * rect.height;
      const d = (x - clientX) ** 2 + (y - clientY) ** 2;
      const index = h.userData['index'];
      // The selected handle wins a tie, so it can always be grabbed again.
      if (typeof index === 'number' && (d < bestD || (d === bestD && index === this.#selectedHandle))) {
        best = index;
        bestD = d;
      }
    }
    return best;
  }

  /**
   * A drag of a point that starts at a press at (clientX, clientY): its plane
   * faces the camera and goes through `point`, so the point moves by what the
   * pointer moved on screen, at the point's depth (a 200 px drag moves it 200 px
   * on screen, never metres along a grazing floor). `to` gives where the point
   * is when the pointer is at (x, y); null if the ray misses the plane.
   */
  dragPlane(point: Vec3, clientX: number, clientY: number): { to(x: number, y: number): Vec3 | null } | null {
    const origin = new THREE.Vector3(point[0], point[1], point[2]);
    const normal = this.camera.getWorldDirection(new THREE.Vector3()).negate();
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(normal, origin);
    const hit = (x: number, y: number): THREE.Vector3 | null => {
      if (!this.#ray(x, y)) return null;
      const out = new THREE.Vector3();
      return this.#raycaster.ray.intersectPlane(plane, out);
    };
    const start = hit(clientX, clientY);
    if (!start) return null;
    // The press need not be at the handle's centre: keep that offset.
    const offset = origin.clone().sub(start);
    return {
      to: (x, y) => {
        const p = hit(x, y);
        if (!p) return null;
        p.add(offset);
        if (p.distanceTo(origin) > 1000) return null;
        return [p.x, p.y, p.z];
      },
    };
  }

  /** The radius on screen (CSS pixels) of handle `i` as last drawn, or null. */
  handleRadiusPx(i: number): number | null {
    const h = this.#handles[i];
    if (!h) return null;
    const d = h.position.distanceTo(this.camera.position);
    return h.scale.x / this.#metresPerPixel(d);
  }

  /** Where point `p` is drawn on the canvas (client coordinates), or null when behind the camera. */
  screenPoint(p: Vec3): { x: number; y: number } | null {
    const rect = this.#canvas.getBoundingClientRect();
    this.camera.updateMatrixWorld();
    const v = new THREE.Vector3(p[0], p[1], p[2]).project(this.camera);
    if (v.z < -1 || v.z > 1) return null;
    return { x: rect.left + ((v.x + 1) / 2) * rect.width, y: rect.top + ((1 - v.y) / 2) * rect.height };
  }

  /** The target point while following a path (null hides the marker). */
  setTarget(target: ArrayLike<number> | null): void {
    const ok = target !== null && target.length === 3 && Number.isFinite(target[0]) && Number.isFinite(target[1]) && Number.isFinite(target[2]);
    this.#targetMarker.visible = ok && this.showTarget;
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

  /** Whether the target marker is drawn while following (a classroom toggle; takes effect at the next `setTarget`). */
  showTarget = true;

  /** Shows or hides the centre-of-mass dots (a classroom toggle); they are kept either way. */
  set trailShown(shown: boolean) {
    this.#trail.visible = shown;
  }

  get trailShown(): boolean {
    return this.#trail.visible;
  }

  /** Adds an object of another module (overlays.ts, figures.ts) to the scene. */
  add(object: THREE.Object3D): void {
    this.#scene.add(object);
  }

  /** The three.js scene, for a render with another camera (figures.ts). */
  get three(): THREE.Scene {
    return this.#scene;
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
      const geometry = new THREE.CapsuleGeometry(radius, length, 8, 20);
      // three's capsule runs along Y; ours run along their local Z.
      geometry.rotateX(Math.PI / 2);
      const central = i === centralBody;
      const material = new THREE.MeshStandardMaterial({
        color: central ? CENTRAL : BODY,
        emissive: central ? 0x4a3300 : 0x1a0800,
        roughness: 0.45,
        metalness: 0.05,
      });
      const mesh = new THREE.Mesh(geometry, material);
      mesh.name = central ? `part ${i} (central)` : `part ${i}`;
      if (central) mesh.add(outline(radius, length));
      this.#parts.push(mesh);
      this.#creature.add(mesh);
      const x = (poses[FLOATS_PER_POSE * i] ?? 0) - com[0];
      const y = (poses[FLOATS_PER_POSE * i + 1] ?? 0) - com[1];
      const z = (poses[FLOATS_PER_POSE * i + 2] ?? 0) - com[2];
      extent = Math.max(extent, Math.hypot(x, y, z) + radius + length / 2);
    }
    this.showPoses(poses, poses, 1);

    // Frame the whole body from a little above and to the side: the seabed lies well below, the fog and the light beyond.
    // A view fitted to the path stays as it is, so the creature is seen on the whole path.
    if (!this.#framed) {
      const distance = Math.max(3, 4.5 * extent);
      this.#target.set(com[0], com[1], com[2]);
      this.controls.target.copy(this.#target);
      this.camera.position.set(com[0] + 0.6 * distance, com[1] + 0.28 * distance, com[2] + 0.75 * distance);
    }
    this.#gridDepth = com[1] - Math.max(6, 3 * extent);
    this.#extent = extent;
    this.#com.set(com[0], com[1], com[2]);
    this.#placeGrid();
    this.#placeShadow();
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
    this.#com.set(com[0], com[1], com[2]);
    this.#placeShadow();
    if (!this.followCamera || this.#framed) return;
    const k = 1 - Math.exp(-4 * Math.min(Math.max(seconds, 0), 0.5));
    this.#target.set(com[0], com[1], com[2]);
    this.#move.subVectors(this.#target, this.controls.target).multiplyScalar(k);
    this.controls.target.add(this.#move);
    this.camera.position.add(this.#move);
    this.#placeGrid();
  }

  /**
   * Draws a frame, unless the GPU has not finished the last one: then this
   * frame is skipped (false). Without that, a busy or software GPU makes the
   * page's main thread wait at every frame's commit for the frame before it
   * (200 ms and more while the workers use every core); skipped, the page
   * answers and the scene is drawn as often as the GPU can.
   *
   * With software WebGL the scene is drawn off screen in a task of its own, and
   * the next animation frame shows it by a cheap copy: the frame's commit then
   * waits for the copy only, not for the whole scene to be rasterised on the CPU.
   * `force`: draw now, in full (an export reads the canvas right after).
   */
  render(force = false): boolean {
    if (force) {
      this.#draw(null);
      return true;
    }
    const p = this.#pipeline;
    if ((p && p.queued) || !this.#gpuDone()) {
      this.#skipped++;
      return false;
    }
    if (!p) {
      this.#draw(null);
      this.#fenceFrame();
      this.#shown++;
      return true;
    }
    if (p.ready) {
      this.renderer.render(p.quad, p.camera);
      this.#shown++;
    }
    p.ready = false;
    p.queued = true;
    p.channel.port2.postMessage(0);
    return true;
  }

  /** The off-screen half of the software pipeline: the scene into its target, fenced. */
  #drawOffscreen(): void {
    const p = this.#pipeline;
    if (!p) return;
    p.queued = false;
    this.#draw(p.target);
    this.#fenceFrame();
    p.ready = true;
  }

  /** Advances the water's animation and draws the scene into `target` (null: the canvas). */
  #draw(target: THREE.WebGLRenderTarget | null): void {
    const now = performance.now();
    const dt = Math.min(0.25, Math.max(0, (now - this.#lastRender) / 1000));
    this.#lastRender = now;
    this.#clockSeconds += dt;
    this.#resize();
    this.controls.update();
    this.#sizeHandles();
    this.#dome.position.copy(this.camera.position);
    this.#animateWater(this.#clockSeconds);
    this.renderer.setRenderTarget(target);
    this.renderer.render(this.#scene, this.camera);
    this.renderer.setRenderTarget(null);
    this.#fencedAt = now;
  }

  /** Frames skipped because the GPU was still drawing the one before. */
  get skippedFrames(): number {
    return this.#skipped;
  }

  /** Frames of the scene shown so far (each a new picture on the canvas). */
  get shownFrames(): number {
    return this.#shown;
  }

  /** Marks the end of this frame's GPU work (WebGL 2), to be asked about before the next. */
  #fenceFrame(): void {
    const gl = this.renderer.getContext();
    if (!(gl instanceof WebGL2RenderingContext)) return;
    if (this.#fence) gl.deleteSync(this.#fence);
    this.#fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    gl.flush();
  }

  /** Whether the GPU has finished the last frame drawn (always, without WebGL 2's fences). */
  #gpuDone(): boolean {
    const fence = this.#fence;
    if (!fence) return true;
    const gl = this.renderer.getContext() as WebGL2RenderingContext;
    // Never a long wait: a frame not finished in a second is taken as finished (a lost context, a stuck driver).
    if (gl.getSyncParameter(fence, gl.SYNC_STATUS) === gl.SIGNALED || performance.now() - this.#fencedAt > 1000) {
      gl.deleteSync(fence);
      this.#fence = null;
      return true;
    }
    return false;
  }

  /** Caustics drift over the seabed, shafts stay around the view, the snow drifts and wraps around it. */
  #animateWater(t: number): void {
    const target = this.controls.target;
    this.#caustics.forEach((layer, i) => {
      const map = (layer.material as THREE.MeshBasicMaterial).alphaMap;
      if (map) map.offset.set(0.013 * t * (i ? -0.7 : 1), 0.009 * t * (i ? 1.1 : 1));
    });
    this.#shafts.position.set(target.x, this.#gridDepth, target.z);
    this.#shafts.children.forEach((shaft, i) => {
      const m = (shaft as THREE.Mesh).material as THREE.MeshBasicMaterial;
      m.opacity = 0.022 + 0.012 * Math.sin(0.4 * t + 1.7 * i);
    });
    const attr = this.#snow.geometry.getAttribute('position') as THREE.BufferAttribute;
    const out = attr.array as Float32Array;
    const base = this.#snowBase;
    const half = SNOW_BOX / 2;
    const c = [target.x, target.y, target.z];
    for (let i = 0; i < base.length; i += 3) {
      // A slow fall and sway, then wrapped into the box around the target.
      const drift = [0.05 * Math.sin(0.1 * t + i), -0.06 * t, 0.05 * Math.cos(0.13 * t + i)];
      for (let k = 0; k < 3; k++) {
        const ck = c[k] ?? 0;
        const p = (base[i + k] ?? 0) + (drift[k] ?? 0) - ck + half;
        out[i + k] = ck - half + (((p % SNOW_BOX) + SNOW_BOX) % SNOW_BOX);
      }
    }
    attr.needsUpdate = true;
  }

  dispose(): void {
    this.#clearCreature();
    this.controls.dispose();
    this.renderer.dispose();
  }

  /** The grid follows the target by whole cells, so it looks endless and never slides; the seabed and its caustics with it. */
  #placeGrid(): void {
    const t = this.controls.target;
    const x = Math.round(t.x / GRID_CELL) * GRID_CELL;
    const z = Math.round(t.z / GRID_CELL) * GRID_CELL;
    this.#grid.position.set(x, this.#gridDepth, z);
    this.#seabed.position.set(x, this.#gridDepth - 0.02, z);
    this.#caustics.forEach((layer, i) => layer.position.set(x, this.#gridDepth - 0.01 + 0.002 * i, z));
  }

  /** The creature's soft shadow on the seabed, straight below it: smaller and darker the nearer it swims to the floor. */
  #placeShadow(): void {
    const c = this.#com;
    const height = Math.max(0, c.y - this.#gridDepth);
    const size = this.#extent * (1 + 0.04 * height);
    this.#shadow.position.set(c.x, this.#gridDepth + 0.01, c.z);
    this.#shadow.scale.set(size, size, 1);
    (this.#shadow.material as THREE.MeshBasicMaterial).opacity = 0.55 / (1 + 0.08 * height);
  }

  #clearCreature(): void {
    for (const mesh of this.#parts) {
      mesh.traverse((o) => {
        if (o instanceof THREE.Mesh) {
          o.geometry.dispose();
          (o.material as THREE.Material).dispose();
        }
      });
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
    if (this.#pipeline) {
      const buffer = this.renderer.getDrawingBufferSize(new THREE.Vector2());
      this.#pipeline.target.setSize(buffer.x, buffer.y);
    }
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
  }
}

/** Whether WebGL here is a software rasteriser (no GPU): SwiftShader, llvmpipe, softpipe or a "software" renderer. */
function softwareWebGl(): boolean {
  try {
    const gl = document.createElement('canvas').getContext('webgl2') ?? document.createElement('canvas').getContext('webgl');
    if (!gl) return false;
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return /swiftshader|llvmpipe|softpipe|software/i.test(name);
  } catch {
    return false;
  }
}

/** A sphere around the camera, light toward the surface, dark toward the deep. */
function waterDome(): THREE.Mesh {
  const geometry = new THREE.SphereGeometry(DOME_RADIUS, 64, 32);
  const position = geometry.getAttribute('position');
  const colours = new Float32Array(3 * position.count);
  const c = new THREE.Color();
  const dir = new THREE.Vector3();
  for (let i = 0; i < position.count; i++) {
    const up = position.getY(i) / DOME_RADIUS; // -1 (down) to 1 (up)
    if (up >= 0) c.lerpColors(WATER_LEVEL, WATER_UP, Math.pow(up, 0.7));
    else c.lerpColors(WATER_LEVEL, WATER_DOWN, Math.pow(-up, 0.6));
    // The sun seen through the water: a wide, soft glow, no disc.
    dir.set(position.getX(i), position.getY(i), position.getZ(i)).normalize();
    const glow = Math.pow(Math.max(0, dir.dot(SUN_DIR)), 12);
    c.lerp(SUN_GLOW, 0.55 * glow);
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

/** Drifting specks that show motion against the water: a fixed pseudo-random cloud in a box `size` wide. */
function marineSnow(count: number, size: number): THREE.Points {
  const positions = new Float32Array(3 * count);
  let seed = 12345;
  const rand = () => {
    seed = (seed * 1664525 + 1013904223) >>> 0;
    return seed / 2 ** 32;
  };
  for (let i = 0; i < positions.length; i++) positions[i] = (rand() - 0.5) * size;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  const material = new THREE.PointsMaterial({ color: 0xcfefff, size: 0.05, transparent: true, opacity: 0.7, depthWrite: false });
  const points = new THREE.Points(geometry, material);
  // It is kept around the view every frame, so its bounds never hold.
  points.frustumCulled = false;
  return points;
}

/** A tileable pattern of bright, wobbly lines, like light focused by surface waves on the seabed. */
function causticTexture(): THREE.Texture {
  const n = 128;
  const data = new Uint8Array(4 * n * n);
  const tau = 2 * Math.PI;
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const u = (x / n) * tau;
      const v = (y / n) * tau;
      // Integer frequencies keep the pattern seamless across the tile's edges.
      const a = Math.sin(2 * u + 1.3 * Math.sin(3 * v)) + Math.sin(3 * v + 1.1 * Math.sin(2 * u + v));
      const b = Math.sin(u - 2 * v + 0.9 * Math.sin(u + 2 * v));
      const line = Math.pow(1 - Math.min(1, Math.abs(a + b) / 1.4), 4);
      const k = 4 * (y * n + x);
      const level = Math.round(255 * line);
      data[k] = level;
      data[k + 1] = level;
      data[k + 2] = level;
      data[k + 3] = 255;
    }
  }
  const texture = new THREE.DataTexture(data, n, n, THREE.RGBAFormat);
  texture.wrapS = THREE.RepeatWrapping;
  texture.wrapT = THREE.RepeatWrapping;
  texture.magFilter = THREE.LinearFilter;
  texture.minFilter = THREE.LinearMipmapLinearFilter;
  texture.generateMipmaps = true;
  texture.needsUpdate = true;
  return texture;
}

/** A radial falloff, opaque in the middle and clear at the rim: the alpha of a soft shadow. */
function shadowTexture(): THREE.Texture {
  const n = 64;
  const data = new Uint8Array(4 * n * n);
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const r = Math.hypot(x + 0.5 - n / 2, y + 0.5 - n / 2) / (n / 2);
      const a = Math.max(0, 1 - r);
      const k = 4 * (y * n + x);
      data[k] = 255;
      data[k + 1] = 255;
      data[k + 2] = 255;
      data[k + 3] = Math.round(255 * a * a * (3 - 2 * a));
    }
  }
  const texture = new THREE.DataTexture(data, n, n, THREE.RGBAFormat);
  texture.magFilter = THREE.LinearFilter;
  texture.needsUpdate = true;
  return texture;
}

/** Pale, see-through cones from the surface, leaning away from the sun and fading toward the floor. */
function lightShafts(group: THREE.Group): void {
  const n = 64;
  const data = new Uint8Array(4 * n);
  for (let i = 0; i < n; i++) {
    const v = i / (n - 1); // 0 at the bottom, 1 at the top
    const a = Math.pow(v, 1.6) * Math.min(1, (1 - v) * 8);
    data.set([255, 255, 255, Math.round(255 * a)], 4 * i);
  }
  const fade = new THREE.DataTexture(data, 1, n, THREE.RGBAFormat);
  fade.magFilter = THREE.LinearFilter;
  fade.needsUpdate = true;
  let seed = 777;
  const rand = () => {
    seed = (seed * 1664525 + 1013904223) >>> 0;
    return seed / 2 ** 32;
  };
  const lean = Math.atan2(Math.hypot(SUN_DIR.x, SUN_DIR.z), SUN_DIR.y);
  for (let i = 0; i < SHAFTS; i++) {
    const top = 0.8 + 1.4 * rand();
    const geometry = new THREE.CylinderGeometry(top, top * 0.5, SHAFT_HEIGHT, 20, 1, true);
    geometry.translate(0, SHAFT_HEIGHT / 2, 0);
    const material = new THREE.MeshBasicMaterial({
      color: 0xbfeaff,
      alphaMap: fade,
      transparent: true,
      opacity: 0.025,
      blending: THREE.AdditiveBlending,
      depthWrite: false,
      side: THREE.DoubleSide,
      fog: false,
    });
    const shaft = new THREE.Mesh(geometry, material);
    shaft.position.set((rand() - 0.5) * 2 * SHAFT_AREA, 0, (rand() - 0.5) * 2 * SHAFT_AREA);
    // Lean the top toward the sun, as light comes down along it.
    shaft.rotation.set(lean * (SUN_DIR.z / Math.hypot(SUN_DIR.x, SUN_DIR.z)), 0, -lean * (SUN_DIR.x / Math.hypot(SUN_DIR.x, SUN_DIR.z)));
    shaft.name = 'light shaft';
    group.add(shaft);
  }
}

/** A pale shell just outside a capsule (drawn from inside: an outline), marking the central body. */
function outline(radius: number, length: number): THREE.Mesh {
  const pad = Math.max(0.012, 0.14 * radius);
  const geometry = new THREE.CapsuleGeometry(radius + pad, length, 8, 20);
  geometry.rotateX(Math.PI / 2);
  const material = new THREE.MeshBasicMaterial({ color: 0xfff6c8, side: THREE.BackSide, transparent: true, opacity: 0.85 });
  const shell = new THREE.Mesh(geometry, material);
  shell.name = 'central body outline';
  return shell;
}
