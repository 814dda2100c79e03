import { describe, expect, it } from 'vitest';
import { assertNever, errorText, transferables, type Message } from '../../web/src/shared/protocol';

describe('protocol', () => {
  it('transfers the poses buffer of a poses message', () => {
    const poses = new Float32Array(14);
    const msg: Message = { type: 'poses', poses, com: [0, 0, 0], time: 0, steps: 0, fitness: 0, distance: 0, blewUp: false, target: null, trail: null, follow: null };
    expect(transferables(msg)).toEqual([poses.buffer]);
  });

  it('transfers the target and trail of a poses message while following a path', () => {
    const poses = new Float32Array(14);
    const target = new Float32Array(3);
    const trail = new Float32Array(6);
    const msg: Message = { type: 'poses', poses, com: [0, 0, 0], time: 0, steps: 20, fitness: 0, distance: 0, blewUp: false, target, trail, follow: { progress: 0.1, meanDmin: 0.2 } };
    expect(transferables(msg)).toEqual([poses.buffer, target.buffer, trail.buffer]);
  });

  it('transfers both buffers of a loaded message, once each', () => {
    const shapes = new Float32Array(4);
    const poses = new Float32Array(14);
    const msg: Message = { type: 'loaded', genome: '{}', shapes, centralBody: 0, bodyParts: 2, poses, com: [0, 0, 0], target: null };
    expect(transferables(msg)).toEqual([shapes.buffer, poses.buffer]);
    const shared = new Float32Array(18);
    const views: Message = { ...msg, shapes: shared.subarray(0, 4), poses: shared.subarray(4) };
    expect(transferables(views)).toEqual([shared.buffer]);
  });

  it('transfers nothing for messages without arrays', () => {
    const plain: Message[] = [
      { type: 'load', genome: '{}', dt: 0.05 },
      { type: 'load-random', seed: 1, dt: 0.05 },
      { type: 'frame', steps: 3 },
      { type: 'error', message: 'x' },
      { type: 'evolve-start', settings: { seed: 1, population: 10, generations: 2, steps: 60, phase_shift: false }, workers: 2 },
      { type: 'evolve-resume', state: '{}', workers: 1 },
      { type: 'evolve-pause' },
      { type: 'evolve-continue' },
      { type: 'evolve-watch', watch: false },
      { type: 'evolve-watched', generation: 3 },
      { type: 'train-watch', watch: true },
      { type: 'train-watched', generation: 0 },
      { type: 'evolve-progress', run: 1, phase: 'running', generation: 0, evaluated: 1, toEvaluate: 10, workers: 2 },
      { type: 'evolve-error', during: 'worker', message: 'x', workers: 1 },
      { type: 'eval-batch', batch: 1, steps: 60, dt: 0.05, cull: null, items: [{ index: 0, genome: '{}' }] },
      { type: 'eval-ready' },
      { type: 'eval-results', batch: 1, results: [{ index: 0, evaluation: '{}' }] },
      { type: 'eval-error', batch: null, message: 'x' },
      { type: 'follow', genome: '{}', path: '{}' },
      { type: 'train-start', settings: { seed: 1, population: 6, generations: 2, steps: 100 }, genome: '{}', path: '{}', workers: 2 },
      { type: 'train-stop' },
      { type: 'train-progress', run: 1, generation: 0, evaluated: 1, toEvaluate: 6, workers: 2 },
      { type: 'train-error', message: 'x', workers: 1 },
      { type: 'eval-brains', batch: 1, context: '{}', items: [] },
    ];
    for (const msg of plain) expect(transferables(msg)).toEqual([]);
  });

  it('throws on a message kind it does not know, naming it', () => {
    const unknown = { type: 'explode' } as unknown as Message;
    expect(() => transferables(unknown)).toThrow(/unknown message type "explode"/);
    expect(() => assertNever(undefined as never)).toThrow(/unknown message type/);
  });

  it('turns anything thrown into one line', () => {
    expect(errorText(new Error('genome: bad\n  at line 2'))).toBe('genome: bad at line 2');
    expect(errorText('plain')).toBe('plain');
    expect(errorText(new Error(''))).toBe('unknown error');
  });
});
