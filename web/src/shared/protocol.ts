// Every message between the page (client/) and the simulation worker (worker/):
// one discriminated union on `type`. Each side handles its half with a switch
// whose default calls `assertNever`, so a new message kind that one side forgets
// fails to compile.

/** Centre of mass, metres. */
export type Vec3 = [number, number, number];

/** Page → worker: develop this genome (JSON text) in a fresh world stepping `dt` seconds. */
export interface LoadMessage {
  type: 'load';
  genome: string;
  dt: number;
}

/** Page → worker: develop the random creature of this seed (the page's fallback). */
export interface LoadRandomMessage {
  type: 'load-random';
  seed: number;
  dt: number;
}

/** Page → worker: advance `steps` fixed steps, then reply with `poses`. */
export interface FrameMessage {
  type: 'frame';
  steps: number;
}

/** Worker → page: the creature is built. `shapes` holds `[radius, length]` per part. */
export interface LoadedMessage {
  type: 'loaded';
  genome: string;
  shapes: Float32Array;
  centralBody: number;
  bodyParts: number;
  poses: Float32Array;
  com: Vec3;
}

/**
 * Worker → page: the state after a `frame`. `poses` holds 7 floats per part
 * (x, y, z, qx, qy, qz, qw) and is transferred, not copied. Once the run has
 * blown up, `blewUp` is true and `poses`/`com` are the last finite ones.
 */
export interface PosesMessage {
  type: 'poses';
  poses: Float32Array;
  com: Vec3;
  time: number;
  steps: number;
  fitness: number;
  distance: number;
  blewUp: boolean;
}

/** Worker → page: a load (or the wasm module) failed; `message` is one line. */
export interface ErrorMessage {
  type: 'error';
  message: string;
}

export type Message =
  | LoadMessage
  | LoadRandomMessage
  | FrameMessage
  | LoadedMessage
  | PosesMessage
  | ErrorMessage;

/** What the page sends. */
export type ToWorker = Extract<Message, { type: 'load' | 'load-random' | 'frame' }>;
/** What the worker sends. */
export type FromWorker = Exclude<Message, ToWorker>;

/** The default of an exhaustive switch: unreachable by the types, loud if reached at run time. */
export function assertNever(value: never): never {
  const type = (value as { type?: unknown } | null)?.type;
  throw new Error(`unknown message type ${JSON.stringify(type)}`);
}

/** The buffers to transfer with a message (its typed arrays are not copied). */
export function transferables(msg: Message): ArrayBuffer[] {
  switch (msg.type) {
    case 'loaded':
      return distinct([msg.shapes.buffer, msg.poses.buffer]);
    case 'poses':
      return [msg.poses.buffer as ArrayBuffer];
    case 'load':
    case 'load-random':
    case 'frame':
    case 'error':
      return [];
    default:
      return assertNever(msg);
  }
}

function distinct(buffers: ArrayBufferLike[]): ArrayBuffer[] {
  return [...new Set(buffers)] as ArrayBuffer[];
}

/** A one-line message from anything thrown (wasm throws `Error`s; be safe with the rest). */
export function errorText(e: unknown): string {
  const text = e instanceof Error ? e.message : String(e);
  return text.replace(/\s*[\r\n]+\s*/g, ' ').trim() || 'unknown error';
}
