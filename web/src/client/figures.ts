// The paper's picture figures, made from the run in the page:
// - Figure 12, "Sequential image of creature in basic motion (sampled at each 30
//   time steps)": ghost capsules of the body at every 30th step (the poses come
//   from the worker, `PosesMessage.strobe`), shown in the scene by a toggle and
//   exported as a PNG of the 3D view. That one is a render of the WebGL canvas
//   (it keeps its drawing buffer), framed from the side on all the ghosts with a
//   camera of its own: the picture is a 3D scene, and only the renderer can
//   draw the capsules as the scene shows them.
// - Figure 13, the centre-of-mass dots every 10 steps over the path: drawn as an
//   offscreen 2D view (plan view for a level path, side view for an upright one)
//   and exported as a PNG. A 2D drawing, not the 3D canvas: the camera follows
//   the creature, so a whole 30 m path with its dots never fits one 3D view,
//   while a flat plot with a scale bar reads like the paper's figure.
import * as THREE from 'three';
import type { Vec3 } from '../shared/protocol';
import { downloadHref } from './export';

/** The worker keeps the whole pose every this many steps (worker/session.ts's STROBE_EVERY). */
export const STROBE_EVERY = 30;
/** At most this many ghosts; the oldest go first. */
export const MAX_GHOSTS = 60;
/** At most this many centre-of-mass dots kept for the picture. */
const MAX_DOTS = 20_000;
const FLOATS_PER_POSE = 7;
const GHOST = 0xffd9b8;
const GHOST_CENTRAL = 0xffe48a;
const PATH = '#ffffff';
const DOT = '#ff4a4a';
const BACKGROUND = '#06233b';
const INK = '#e6f4fb';
const MUTED = '#9cc3d6';

/** What the figures need of the scene (scene.ts's `SwimScene`). */
export interface SceneAccess {
  add(object: THREE.Object3D): void;
  readonly three: THREE.Scene;
  readonly renderer: THREE.WebGLRenderer;
  readonly camera: THREE.PerspectiveCamera;
  render(force?: boolean): unknown;
}

/** A plane to draw 3D points on: the two axes along which they spread most. */
export interface Projection {
  /** Axis indices (0 x, 1 y, 2 z) drawn across and up the picture. */
  across: number;
  up: number;
  /** Whether the up axis is drawn with its values growing upwards (false: downwards, a plan view seen from above). */
  upIsUp: boolean;
  name: string;
}

/**
 * The view of a set of points: the two axes of largest extent. A level path (x
 * and z) is drawn in plan, seen from above (x right, z down the page); one that
 * rises (y among the two) from the side, with y up.
 */
export function chooseProjection(points: readonly (readonly number[])[]): Projection {
  const extent = [0, 1, 2].map((a) => {
    let lo = Infinity;
    let hi = -Infinity;
    for (const p of points) {
      const v = p[a] ?? NaN;
      if (Number.isFinite(v)) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }
    return hi >= lo ? hi - lo : 0;
  });
  // The smallest extent is the axis we look along; ties keep the plan view (look along y).
  let along = 1;
  for (const a of [0, 2]) if ((extent[a] ?? 0) < (extent[along] ?? 0) - 1e-9) along = a;
  if (along === 1) return { across: 0, up: 2, upIsUp: false, name: 'plan view (x right, z down), seen from above' };
  // Seen from the side, y (up in the water) is up in the picture.
  const across = along === 0 ? 2 : 0;
  return { across, up: 1, upIsUp: true, name: `side view (${across === 0 ? 'x' : 'z'} right, y up)` };
}

/** A round length for a scale bar of about `span` / 5: 1, 2 or 5 times a power of ten. */
export function scaleBar(span: number): number {
  if (!(span > 0) || !Number.isFinite(span)) return 1;
  const raw = span / 5;
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

/**
 * Draws Figure 13 into `ctx` (`width` by `height` pixels): the path as a white
 * line (when following one), the centre-of-mass dots in red, a start marker, a
 * scale bar and a caption.
 */
export function drawTrajectory(ctx: CanvasRenderingContext2D, width: number, height: number, path: readonly Vec3[] | null, dots: Float32Array, dotCount: number, caption: string): void {
  const points: number[][] = [];
  for (const p of path ?? []) points.push([...p]);
  for (let i = 0; i < dotCount; i++) points.push([dots[3 * i] ?? NaN, dots[3 * i + 1] ?? NaN, dots[3 * i + 2] ?? NaN]);
  ctx.fillStyle = BACKGROUND;
  ctx.fillRect(0, 0, width, height);
  const font = Math.max(12, Math.round(height / 36));
  ctx.font = `${font}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  ctx.fillStyle = INK;
  if (caption) ctx.fillText(caption, font, font * 0.6);
  if (points.length === 0) {
    ctx.fillStyle = MUTED;
    ctx.fillText('No trajectory yet: a dot comes every 10 steps.', font, font * (caption ? 2.2 : 0.8));
    return;
  }
  const view = chooseProjection(points);
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const p of points) {
    const a = p[view.across] ?? NaN;
    const b = p[view.up] ?? NaN;
    if (!Number.isFinite(a) || !Number.isFinite(b)) continue;
    x0 = Math.min(x0, a);
    x1 = Math.max(x1, a);
    y0 = Math.min(y0, b);
    y1 = Math.max(y1, b);
  }
  const span = Math.max(x1 - x0, y1 - y0, 1);
  const margin = font * 3;
  const top = caption ? font * 2.6 : font;
  const scale = Math.min((width - 2 * margin) / Math.max(x1 - x0, 1e-6), (height - top - 2 * margin) / Math.max(y1 - y0, 1e-6), ((width - 2 * margin) / span) * 4);
  const cx = (x0 + x1) / 2;
  const cy = (y0 + y1) / 2;
  const px = (p: readonly number[]) => width / 2 + ((p[view.across] ?? 0) - cx) * scale;
  const py = (p: readonly number[]) => top + (height - top) / 2 + (view.upIsUp ? -1 : 1) * ((p[view.up] ?? 0) - cy) * scale;

  if (path && path.length >= 2) {
    ctx.strokeStyle = PATH;
    ctx.lineWidth = Math.max(1.5, height / 400);
    ctx.beginPath();
    path.forEach((p, i) => (i === 0 ? ctx.moveTo(px(p), py(p)) : ctx.lineTo(px(p), py(p))));
    ctx.stroke();
    const s = path[0];
    if (s) {
      ctx.fillStyle = PATH;
      ctx.beginPath();
      ctx.arc(px(s), py(s), Math.max(3, height / 150), 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  ctx.fillStyle = DOT;
  const r = Math.max(1.5, height / 300);
  for (let i = 0; i < dotCount; i++) {
    const p = [dots[3 * i] ?? NaN, dots[3 * i + 1] ?? NaN, dots[3 * i + 2] ?? NaN];
    if (!p.every(Number.isFinite)) continue;
    ctx.beginPath();
    ctx.arc(px(p), py(p), r, 0, 2 * Math.PI);
    ctx.fill();
  }
  // Scale bar, bottom left.
  const bar = scaleBar(span);
  const bx = margin;
  const by = height - margin * 0.6;
  ctx.strokeStyle = INK;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(bx, by);
  ctx.lineTo(bx + bar * scale, by);
  ctx.stroke();
  ctx.fillStyle = INK;
  ctx.textBaseline = 'bottom';
  ctx.fillText(`${bar} m`, bx, by - 4);
  ctx.fillStyle = MUTED;
  ctx.textAlign = 'right';
  ctx.fillText(view.name, width - font, by);
  ctx.textAlign = 'left';
}

/** What the tests read (`window.__evoswim.figures()`). */
export interface FiguresView {
  /** Ghost snapshots kept, and whether they are shown. */
  ghosts: number;
  strobeShown: boolean;
  /** Steps of the snapshots kept (multiples of 30). */
  ghostSteps: number[];
  /** Centre-of-mass dots kept for Figure 13. */
  dots: number;
}

export class Figures {
  readonly #scene: SceneAccess;
  readonly #ghosts = new THREE.Group();
  #meshes: THREE.InstancedMesh[] = [];
  #snapshots: { step: number; poses: Float32Array }[] = [];
  #parts = 0;
  #dots = new Float32Array(3 * 1024);
  #dotCount = 0;
  #path: Vec3[] | null = null;
  readonly #matrix = new THREE.Matrix4();
  readonly #position = new THREE.Vector3();
  readonly #quaternion = new THREE.Quaternion();
  readonly #one = new THREE.Vector3(1, 1, 1);

  constructor(scene: SceneAccess) {
    this.#scene = scene;
    this.#ghosts.name = 'strobe (Figure 12)';
    this.#ghosts.visible = false;
    scene.add(this.#ghosts);
  }

  /** A new creature: `shapes` `[radius, length]` per part, its first pose is the first ghost (step 0). */
  setCreature(shapes: Float32Array, centralBody: number, poses: Float32Array): void {
    for (const m of this.#meshes) {
      m.geometry.dispose();
      (m.material as THREE.Material).dispose();
      this.#ghosts.remove(m);
    }
    this.#meshes = [];
    this.#parts = Math.floor(shapes.length / 2);
    for (let i = 0; i < this.#parts; i++) {
      const geometry = new THREE.CapsuleGeometry(shapes[2 * i] ?? 0.1, shapes[2 * i + 1] ?? 0.2, 4, 12);
      // three's capsule runs along Y; ours run along their local Z (as scene.ts).
      geometry.rotateX(Math.PI / 2);
      const material = new THREE.MeshStandardMaterial({
        color: i === centralBody ? GHOST_CENTRAL : GHOST,
        transparent: true,
        opacity: 0.3,
        depthWrite: false,
        roughness: 0.7,
      });
      const mesh = new THREE.InstancedMesh(geometry, material, MAX_GHOSTS);
      mesh.count = 0;
      mesh.frustumCulled = false;
      mesh.name = `ghosts of part ${i}`;
      this.#meshes.push(mesh);
      this.#ghosts.add(mesh);
    }
    this.#snapshots = [];
    this.#dotCount = 0;
    this.addPose(0, poses);
  }

  /** Figure 13's path (following), or null (swimming straight). */
  setPath(points: readonly Vec3[] | null): void {
    this.#path = points ? points.map((p) => [p[0], p[1], p[2]] as Vec3) : null;
  }

  showStrobe(show: boolean): void {
    this.#ghosts.visible = show;
  }

  /** One pose snapshot (7 floats a part) taken at `step`. */
  addPose(step: number, poses: Float32Array): void {
    if (poses.length !== FLOATS_PER_POSE * this.#parts || !poses.every(Number.isFinite)) return;
    this.#snapshots.push({ step, poses: poses.slice() });
    if (this.#snapshots.length > MAX_GHOSTS) this.#snapshots.splice(0, this.#snapshots.length - MAX_GHOSTS);
    this.#layout();
  }

  /** `PosesMessage.strobe`: for each snapshot its step, then 7 floats a part. */
  addStrobe(buffer: Float32Array): void {
    const size = 1 + FLOATS_PER_POSE * this.#parts;
    if (this.#parts === 0) return;
    for (let at = 0; at + size <= buffer.length; at += size) this.addPose(buffer[at] ?? 0, buffer.subarray(at + 1, at + size));
  }

  /** `PosesMessage.trail`: centre-of-mass dots, 3 floats each. */
  addTrail(dots: Float32Array): void {
    const n = Math.floor(dots.length / 3);
    if (n === 0) return;
    if (this.#dotCount + n > MAX_DOTS) {
      // Keep the newest: drop the oldest half.
      const keep = Math.floor(MAX_DOTS / 2);
      this.#dots.copyWithin(0, 3 * (this.#dotCount - keep), 3 * this.#dotCount);
      this.#dotCount = keep;
    }
    if (3 * (this.#dotCount + n) > this.#dots.length) {
      const grown = new Float32Array(Math.max(2 * this.#dots.length, 3 * (this.#dotCount + n)));
      grown.set(this.#dots.subarray(0, 3 * this.#dotCount));
      this.#dots = grown;
    }
    this.#dots.set(dots.subarray(0, 3 * n), 3 * this.#dotCount);
    this.#dotCount += n;
  }

  view(): FiguresView {
    return { ghosts: this.#snapshots.length, strobeShown: this.#ghosts.visible, ghostSteps: this.#snapshots.map((s) => s.step), dots: this.#dotCount };
  }

  /** Draws Figure 13 into a canvas of its own size. */
  drawTrajectoryInto(canvas: HTMLCanvasElement, caption: string): void {
    const ctx = canvas.getContext('2d');
    if (ctx) drawTrajectory(ctx, canvas.width, canvas.height, this.#path, this.#dots, this.#dotCount, caption);
  }

  /** Downloads Figure 13 as a PNG (1200 × 900). */
  exportTrajectoryPng(filename = 'evoswim-figure13-trajectory.png'): void {
    const canvas = document.createElement('canvas');
    canvas.width = 1200;
    canvas.height = 900;
    this.drawTrajectoryInto(canvas, 'Centre of mass every 10 steps (red)' + (this.#path ? ' over the path (white)' : ', swimming straight'));
    downloadHref(filename, canvas.toDataURL('image/png'));
  }

  /**
   * Downloads Figure 12 as a PNG: the scene rendered once with the ghosts shown,
   * from the side of the motion, framed on all of them; the page's own camera
   * draws the next frame as before.
   */
  exportStrobePng(filename = 'evoswim-figure12-strobe.png'): void {
    const { three, renderer } = this.#scene;
    const shown = this.#ghosts.visible;
    this.#ghosts.visible = true;
    const fog = three.fog;
    this.#scene.render(true); // sizes the canvas and places the scene's helpers as usual
    const camera = this.#framingCamera();
    three.fog = null; // a long run's first ghosts would fade into the water
    renderer.render(three, camera);
    const url = renderer.domElement.toDataURL('image/png');
    three.fog = fog;
    this.#ghosts.visible = shown;
    downloadHref(filename, url);
  }

  /** A camera looking at all the ghosts from the side of their motion, a little above. */
  #framingCamera(): THREE.PerspectiveCamera {
    const main = this.#scene.camera;
    const box = new THREE.Box3();
    for (const s of this.#snapshots) {
      for (let i = 0; i < this.#parts; i++) box.expandByPoint(this.#position.set(s.poses[7 * i] ?? 0, s.poses[7 * i + 1] ?? 0, s.poses[7 * i + 2] ?? 0));
    }
    if (box.isEmpty()) return main;
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    const radius = Math.max(sphere.radius + 1, 1.5);
    const first = this.#centre(this.#snapshots[0]);
    const last = this.#centre(this.#snapshots[this.#snapshots.length - 1]);
    const travel = last.sub(first);
    const up = new THREE.Vector3(0, 1, 0);
    let side = new THREE.Vector3().crossVectors(travel, up);
    if (side.lengthSq() < 1e-8) side = new THREE.Vector3(1, 0, 0);
    side.normalize();
    const camera = new THREE.PerspectiveCamera(main.fov, main.aspect, 0.05, 1000);
    const fov = THREE.MathUtils.degToRad(main.fov) / 2;
    const fit = Math.min(fov, Math.atan(Math.tan(fov) * main.aspect));
    const distance = (1.1 * radius) / Math.sin(fit);
    camera.position.copy(sphere.center).addScaledVector(side, distance).addScaledVector(up, 0.35 * distance);
    camera.lookAt(sphere.center);
    camera.updateMatrixWorld();
    return camera;
  }

  #centre(s: { poses: Float32Array } | undefined): THREE.Vector3 {
    const c = new THREE.Vector3();
    if (!s || this.#parts === 0) return c;
    for (let i = 0; i < this.#parts; i++) c.add(this.#position.set(s.poses[7 * i] ?? 0, s.poses[7 * i + 1] ?? 0, s.poses[7 * i + 2] ?? 0));
    return c.divideScalar(this.#parts);
  }

  #layout(): void {
    this.#meshes.forEach((mesh, i) => {
      this.#snapshots.forEach((s, k) => {
        const p = s.poses;
        const at = FLOATS_PER_POSE * i;
        this.#position.set(p[at] ?? 0, p[at + 1] ?? 0, p[at + 2] ?? 0);
        this.#quaternion.set(p[at + 3] ?? 0, p[at + 4] ?? 0, p[at + 5] ?? 0, p[at + 6] ?? 1).normalize();
        mesh.setMatrixAt(k, this.#matrix.compose(this.#position, this.#quaternion, this.#one));
      });
      mesh.count = this.#snapshots.length;
      mesh.instanceMatrix.needsUpdate = true;
    });
  }
}
