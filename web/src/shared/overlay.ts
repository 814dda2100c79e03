// Reads the buffer of sim-core's `inspect` module (`Swimmer.overlay()`,
// `Follower.overlay()`, sent as `PosesMessage.overlay`): what the simulation
// applied in its last step, for the classroom overlays and Figure 9's plot. The
// layout's sizes are sim-core's `OVERLAY_HEADER`, `PART_FLOATS` and `DOF_FLOATS`,
// generated into core-types.ts; a test (tests/wasm/overlay.test.ts) reads a real
// buffer through it.
//
// Header: parts, DOFs, brain, time, steps, cycle duration, duration output, cycle phase.
// Per part: centre xyz, drag force xyz (N), drag torque xyz (N m), world axes.
// Per DOF: anchor xyz, axis xyz, target angle, angle, part, axis index, held scale, held shift, scale output, phase output.
import { DOF_FLOATS, OVERLAY_HEADER, PART_FLOATS } from './core-types';

export { DOF_FLOATS, OVERLAY_HEADER, PART_FLOATS };

export type Triple = [number, number, number];

/** The drag of equations 2 to 9 on one capsule, as applied in the last step. */
export interface PartDrag {
  centre: Triple;
  force: Triple;
  torque: Triple;
}

/** One motorised joint DOF. */
export interface DofView {
  /** The body part whose joint it is. */
  part: number;
  /** 0, 1, 2: the hinge turns about the child's x, y or z (twist) axis. */
  axisIndex: number;
  anchor: Triple;
  /** Unit, world axes. */
  axis: Triple;
  /** Radians: what the PD motor aimed for in the last step (equation 1, or the brain's warped and scaled signal). */
  target: number;
  /** Radians: the joint's angle now. */
  angle: number;
  /** The brain's scale factor `1 + o` and time warp `0.5 o` (cycles) held for this cycle (1 and 0 without a brain). */
  heldScale: number;
  heldShift: number;
  /** The network's continuous scale and phase outputs, in (-1, 1); NaN without a brain. */
  scaleOutput: number;
  phaseOutput: number;
}

export interface OverlayView {
  brain: boolean;
  /** Simulated seconds and steps of the state. */
  time: number;
  steps: number;
  /** The cycle duration in force (s) and the brain's duration output (NaN without one). */
  duration: number;
  durationOutput: number;
  /** The phase within the cycle, 0 to 1. */
  cyclePhase: number;
  parts: PartDrag[];
  dofs: DofView[];
}

function triple(b: Float32Array, at: number): Triple {
  return [b[at] ?? NaN, b[at + 1] ?? NaN, b[at + 2] ?? NaN];
}

/** Decodes an overlay buffer; null when it is too short for what its header says. */
export function readOverlay(b: Float32Array): OverlayView | null {
  if (b.length < OVERLAY_HEADER) return null;
  const parts = b[0] ?? 0;
  const dofs = b[1] ?? 0;
  if (!Number.isInteger(parts) || !Number.isInteger(dofs) || parts < 0 || dofs < 0) return null;
  if (b.length !== OVERLAY_HEADER + PART_FLOATS * parts + DOF_FLOATS * dofs) return null;
  const view: OverlayView = {
    brain: b[2] === 1,
    time: b[3] ?? NaN,
    steps: b[4] ?? NaN,
    duration: b[5] ?? NaN,
    durationOutput: b[6] ?? NaN,
    cyclePhase: b[7] ?? NaN,
    parts: [],
    dofs: [],
  };
  for (let i = 0; i < parts; i++) {
    const at = OVERLAY_HEADER + PART_FLOATS * i;
    view.parts.push({ centre: triple(b, at), force: triple(b, at + 3), torque: triple(b, at + 6) });
  }
  for (let k = 0; k < dofs; k++) {
    const at = OVERLAY_HEADER + PART_FLOATS * parts + DOF_FLOATS * k;
    view.dofs.push({
      anchor: triple(b, at),
      axis: triple(b, at + 3),
      target: b[at + 6] ?? NaN,
      angle: b[at + 7] ?? NaN,
      part: b[at + 8] ?? NaN,
      axisIndex: b[at + 9] ?? NaN,
      heldScale: b[at + 10] ?? NaN,
      heldShift: b[at + 11] ?? NaN,
      scaleOutput: b[at + 12] ?? NaN,
      phaseOutput: b[at + 13] ?? NaN,
    });
  }
  return view;
}

/** Decodes overlay buffers laid one after the other (one per step of a frame); stops at the first that does not fit. */
export function readOverlays(b: Float32Array): OverlayView[] {
  const out: OverlayView[] = [];
  let at = 0;
  while (at + OVERLAY_HEADER <= b.length) {
    const parts = b[at] ?? -1;
    const dofs = b[at + 1] ?? -1;
    if (!Number.isInteger(parts) || !Number.isInteger(dofs) || parts < 0 || dofs < 0) break;
    const size = OVERLAY_HEADER + PART_FLOATS * parts + DOF_FLOATS * dofs;
    if (at + size > b.length) break;
    const view = readOverlay(b.subarray(at, at + size));
    if (!view) break;
    out.push(view);
    at += size;
  }
  return out;
}

/** A DOF's name for a person: "part 2, x axis". */
export function dofLabel(d: Pick<DofView, 'part' | 'axisIndex'>, index: number): string {
  const axis = ['x', 'y', 'z (twist)'][d.axisIndex] ?? '?';
  return `DOF ${index + 1}: part ${d.part}, ${axis} axis`;
}
