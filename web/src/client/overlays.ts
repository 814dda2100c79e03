// The classroom's 3D overlays, drawn from what the simulation reports (sim-core
// `inspect`, decoded by shared/overlay.ts), never recomputed here:
// - per capsule, the drag force (equation 2) and torque (equations 3 to 9) that
//   the last step applied, as arrows from the capsule's centre;
// - per joint DOF, its hinge axis through the joint centre, coloured x red,
//   y green, z (the twist) blue;
// - Figure 7's look-ahead: the segment from the centre of mass to the target
//   point the brain steers for (the marker itself is scene.ts's).
// The objects are added to the scene through `SwimScene.add`; they draw over the
// bodies (no depth test) so an arrow inside a capsule stays visible.
import * as THREE from 'three';
import type { OverlayView } from '../shared/overlay';
import type { Vec3 } from '../shared/protocol';

const FORCE = 0x6dff8a;
const TORQUE = 0xc79bff;
const LOOK_AHEAD = 0xff3d7f;
const AXIS_COLOURS = [0xff5a5a, 0x5aff7a, 0x5aa8ff];
/** A joint axis is drawn this far (m) either side of the joint centre. */
const AXIS_HALF = 0.35;
/** At most this many DOFs drawn (Table 1: 10 parts of at most 3 DOF). */
const MAX_DOFS = 64;
/**
 * Arrow length (m) for a force of F newtons: `ARROW_M log10(1 + F / F0)`, so
 * that 1 N and 1000 N both show; torques likewise with T0 newton metres.
 */
export const ARROW_M = 0.5;
export const F0 = 10;
export const T0 = 10;

/** The length an arrow is drawn for a magnitude `x` with reference `x0` (0 for nothing to show). */
export function arrowLength(x: number, x0: number): number {
  return Number.isFinite(x) && x > 1e-9 ? ARROW_M * Math.log10(1 + x / x0) : 0;
}

function onTop<T extends THREE.Material>(m: T): T {
  m.depthTest = false;
  m.depthWrite = false;
  m.transparent = true;
  if ('fog' in m) (m as { fog: boolean }).fog = false;
  return m;
}

function arrow(colour: number): THREE.ArrowHelper {
  const a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, colour, 0.12, 0.07);
  onTop(a.line.material as THREE.Material);
  onTop(a.cone.material as THREE.Material);
  a.renderOrder = 10;
  a.line.renderOrder = 10;
  a.cone.renderOrder = 10;
  a.visible = false;
  return a;
}

/** What the tests read (`window.__evoswim.overlays()`). */
export interface OverlayCounts {
  /** Drag force arrows drawn (visible, non-zero). */
  forceArrows: number;
  torqueArrows: number;
  jointAxes: number;
  lookAhead: boolean;
}

export class SceneOverlays {
  readonly #drag = new THREE.Group();
  readonly #forces: THREE.ArrowHelper[] = [];
  readonly #torques: THREE.ArrowHelper[] = [];
  readonly #axes: THREE.LineSegments;
  readonly #lookAhead: THREE.Line;
  #showDrag = false;
  #showAxes = false;
  #showLookAhead = true;
  #axisCount = 0;
  readonly #dir = new THREE.Vector3();
  readonly #at = new THREE.Vector3();

  constructor(add: (object: THREE.Object3D) => void) {
    this.#drag.name = 'drag arrows';
    this.#drag.visible = false;
    add(this.#drag);

    const axes = new THREE.BufferGeometry();
    axes.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * MAX_DOFS), 3));
    axes.setAttribute('color', new THREE.BufferAttribute(new Float32Array(6 * MAX_DOFS), 3));
    axes.setDrawRange(0, 0);
    this.#axes = new THREE.LineSegments(axes, onTop(new THREE.LineBasicMaterial({ vertexColors: true })));
    this.#axes.name = 'joint axes';
    this.#axes.frustumCulled = false;
    this.#axes.renderOrder = 10;
    this.#axes.visible = false;
    add(this.#axes);

    const look = new THREE.BufferGeometry();
    look.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
    this.#lookAhead = new THREE.Line(look, onTop(new THREE.LineBasicMaterial({ color: LOOK_AHEAD })));
    this.#lookAhead.name = 'look-ahead';
    this.#lookAhead.frustumCulled = false;
    this.#lookAhead.renderOrder = 10;
    this.#lookAhead.visible = false;
    add(this.#lookAhead);
  }

  showDrag(show: boolean): void {
    this.#showDrag = show;
    this.#drag.visible = show;
  }

  showAxes(show: boolean): void {
    this.#showAxes = show;
    this.#axes.visible = show && this.#axisCount > 0;
  }

  showLookAhead(show: boolean): void {
    this.#showLookAhead = show;
    if (!show) this.#lookAhead.visible = false;
  }

  /** Whether the page needs the simulation's overlay buffer for these objects. */
  get wantsOverlay(): boolean {
    return this.#showDrag || this.#showAxes;
  }

  /** Places the arrows and axes from one overlay (null: none to show, e.g. a new creature). */
  update(view: OverlayView | null): void {
    const parts = view?.parts ?? [];
    while (this.#forces.length < parts.length) {
      const f = arrow(FORCE);
      const t = arrow(TORQUE);
      this.#forces.push(f);
      this.#torques.push(t);
      this.#drag.add(f, t);
    }
    this.#forces.forEach((a, i) => this.#place(a, parts[i]?.centre, parts[i]?.force, F0));
    this.#torques.forEach((a, i) => this.#place(a, parts[i]?.centre, parts[i]?.torque, T0));

    const dofs = (view?.dofs ?? []).slice(0, MAX_DOFS);
    const position = this.#axes.geometry.getAttribute('position') as THREE.BufferAttribute;
    const colour = this.#axes.geometry.getAttribute('color') as THREE.BufferAttribute;
    const c = new THREE.Color();
    let n = 0;
    for (const d of dofs) {
      if (![...d.anchor, ...d.axis].every(Number.isFinite)) continue;
      c.setHex(AXIS_COLOURS[d.axisIndex] ?? 0xffffff);
      for (const s of [-1, 1]) {
        const v = 2 * n + (s + 1) / 2;
        position.setXYZ(v, d.anchor[0] + s * AXIS_HALF * d.axis[0], d.anchor[1] + s * AXIS_HALF * d.axis[1], d.anchor[2] + s * AXIS_HALF * d.axis[2]);
        colour.setXYZ(v, c.r, c.g, c.b);
      }
      n++;
    }
    this.#axisCount = n;
    this.#axes.geometry.setDrawRange(0, 2 * n);
    position.needsUpdate = true;
    colour.needsUpdate = true;
    this.#axes.visible = this.#showAxes && n > 0;
  }

  /** Figure 7's look-ahead: from the centre of mass to the target point (null hides it). */
  setLookAhead(com: Vec3, target: ArrayLike<number> | null): void {
    const ok = this.#showLookAhead && target !== null && target.length === 3 && [...com, target[0], target[1], target[2]].every((x) => Number.isFinite(x));
    this.#lookAhead.visible = ok;
    if (!ok || !target) return;
    const position = this.#lookAhead.geometry.getAttribute('position') as THREE.BufferAttribute;
    position.setXYZ(0, com[0], com[1], com[2]);
    position.setXYZ(1, target[0] ?? 0, target[1] ?? 0, target[2] ?? 0);
    position.needsUpdate = true;
  }

  /** Hides everything until the next overlay (a new creature). */
  clear(): void {
    this.update(null);
    this.#lookAhead.visible = false;
  }

  counts(): OverlayCounts {
    const drawn = (arrows: THREE.ArrowHelper[]) => (this.#drag.visible ? arrows.filter((a) => a.visible).length : 0);
    return {
      forceArrows: drawn(this.#forces),
      torqueArrows: drawn(this.#torques),
      jointAxes: this.#axes.visible ? this.#axisCount : 0,
      lookAhead: this.#lookAhead.visible,
    };
  }

  #place(a: THREE.ArrowHelper, centre: readonly number[] | undefined, v: readonly number[] | undefined, ref: number): void {
    if (!centre || !v || ![...centre, ...v].every(Number.isFinite)) {
      a.visible = false;
      return;
    }
    this.#dir.set(v[0] ?? 0, v[1] ?? 0, v[2] ?? 0);
    const length = arrowLength(this.#dir.length(), ref);
    if (length <= 0) {
      a.visible = false;
      return;
    }
    this.#at.set(centre[0] ?? 0, centre[1] ?? 0, centre[2] ?? 0);
    a.position.copy(this.#at);
    a.setDirection(this.#dir.normalize());
    a.setLength(length, Math.min(0.12, 0.4 * length), Math.min(0.07, 0.25 * length));
    a.visible = true;
  }
}
