// Genome files in and out of the page (web/src/client/genome-file.ts): the schema
// check and its one-line messages, the version and size refusals, and the
// exported file's provenance (no NaN, the measured figures, the CLI command).
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  MAX_GENOME_BYTES,
  checkFileSize,
  checkGenomeText,
  checkPathText,
  exportGenome,
  fileSlug,
  withoutProvenance,
  type Measured,
} from '../../web/src/client/genome-file';

const PUBLIC = new URL('../../public/', import.meta.url);
const read = (p: string) => readFileSync(new URL(p, PUBLIC), 'utf8');
const REFERENCE = read('creatures/reference.json');

function refusal(text: string, name = 'genome.json'): string {
  try {
    checkGenomeText(text, name);
  } catch (e) {
    const m = (e as Error).message;
    expect(m).not.toMatch(/\n/);
    return m;
  }
  throw new Error('expected a refusal');
}

const edit = (f: (g: Record<string, any>) => void) => {
  const g = JSON.parse(REFERENCE);
  f(g);
  return JSON.stringify(g);
};

describe('checkGenomeText', () => {
  it('accepts every shipped creature', () => {
    for (const f of readdirSync(new URL('creatures/', PUBLIC))) {
      expect(checkGenomeText(read(`creatures/${f}`), f)['format']).toBe('evoswim-genome');
    }
  });

  it('names the value and the rule that fails (the Ajv instancePath and message)', () => {
    expect(refusal(edit((g) => (g.nodes[0].radius = 0.5)))).toBe('genome.json: /nodes/0/radius must be <= 0.4');
    // 1e999 is Infinity to JSON.parse, which Ajv does not count as a number.
    expect(refusal(edit((g) => (g.nodes[0].radius = 0)).replace('"radius":0', '"radius":1e999'))).toBe(
      'genome.json: /nodes/0/radius must be a finite number (it is too large to be one)',
    );
    expect(refusal(edit((g) => (g.nodes[1].radius = 0.01)))).toBe('genome.json: /nodes/1/radius must be >= 0.1');
    expect(refusal(edit((g) => (g.cycle_duration = 'slow')))).toBe('genome.json: /cycle_duration must be number');
    expect(refusal(edit((g) => delete g.edges))).toBe("genome.json: (the top level) must have required property 'edges'");
    expect(refusal(edit((g) => (g.colour = 'red')))).toBe('genome.json: (the top level) must NOT have additional properties ("colour")');
    expect(refusal(edit((g) => (g.nodes = Array.from({ length: 33 }, () => g.nodes[0]))))).toBe('genome.json: /nodes must NOT have more than 32 items');
  });

  it('refuses a future version, saying which it reads, and another format', () => {
    expect(refusal(edit((g) => (g.version = 2)), 'future.json')).toBe('future.json: version 2 is not supported; this page reads genome version 1');
    expect(refusal(edit((g) => delete g.version))).toBe('genome.json: version missing is not supported; this page reads genome version 1');
    expect(refusal(read('paths/s-curve.json'), 's-curve.json')).toBe('s-curve.json: format is "evoswim-path", not "evoswim-genome"');
  });

  it('refuses what is not JSON, or not an object', () => {
    expect(refusal(REFERENCE.slice(0, 200))).toMatch(/^genome\.json: not valid JSON \(.+\)$/);
    expect(refusal('{"radius": NaN}')).toMatch(/^genome\.json: not valid JSON/);
    expect(refusal('\u0000\u00ff\u0013garbage')).toMatch(/^genome\.json: not valid JSON/);
    expect(refusal('[1, 2]')).toBe('genome.json: not a genome (expected a JSON object)');
  });

  it('leaves a missing node reference to the wasm core (the schema cannot see it)', () => {
    const g = edit((g) => (g.edges[0].to = 31));
    expect(() => checkGenomeText(g, 'genome.json')).not.toThrow();
  });

  it('refuses a file over 1 MiB before reading it', () => {
    expect(() => checkFileSize('big.json', MAX_GENOME_BYTES)).not.toThrow();
    expect(() => checkFileSize('big.json', MAX_GENOME_BYTES + 1)).toThrow('big.json: 1.00 MiB is too big for a genome (at most 1.00 MiB)');
    expect(() => checkFileSize('huge.json', 50 * 1024 * 1024)).toThrow('huge.json: 50 MiB is too big for a genome (at most 1.00 MiB)');
  });
});

describe('checkPathText', () => {
  it('accepts the shipped paths and names what is wrong with a bad one', () => {
    for (const f of readdirSync(new URL('paths/', PUBLIC))) checkPathText(read(`paths/${f}`), f);
    const bad = JSON.parse(read('paths/s-curve.json'));
    bad.points[2] = [1, 2];
    expect(() => checkPathText(JSON.stringify(bad), 'p')).toThrow('p: /points/2 must NOT have fewer than 3 items');
    bad.points = Array.from({ length: 10_001 }, (_, i) => [i, 0, 0]);
    expect(() => checkPathText(JSON.stringify(bad), 'p')).toThrow('p: /points must NOT have more than 10000 items');
  });
});

describe('exportGenome', () => {
  const measured: Measured = { mode: 'swim', steps: 120, dt: 0.05, distance: 1.2345678901234567, fitness: 2.5, blewUp: false };

  it('keeps the genome and its provenance, and adds what the page measured', () => {
    const out = exportGenome(REFERENCE, { source: 'gallery: reference', measured, when: '2026-01-01T00:00:00.000Z' });
    expect(out.endsWith('\n')).toBe(true);
    const g = JSON.parse(out);
    expect(withoutProvenance(out)).toBe(withoutProvenance(REFERENCE));
    expect(g.provenance.made_by).toBe('evoswim random --seed 130');
    expect(g.provenance.seed).toBe(130);
    expect(g.provenance.page).toEqual({
      exported_by: 'evoswim page',
      exported_at: '2026-01-01T00:00:00.000Z',
      source: 'gallery: reference',
      measured: { mode: 'swim', steps: 120, dt: 0.05, distance: 1.2345678901234567, fitness: 2.5, blew_up: false },
      check_with: 'evoswim swim --creature FILE --steps 120 --dt 0.05',
    });
    // The page's own check passes on what it wrote.
    expect(() => checkGenomeText(out, 'x.json')).not.toThrow();
  });

  it('never writes NaN or Infinity, and marks such a run as blown up', () => {
    const out = exportGenome(REFERENCE, { source: 's', measured: { ...measured, distance: Number.NaN, fitness: Number.POSITIVE_INFINITY }, when: 't' });
    expect(out).not.toMatch(/NaN|Infinity/);
    const m = JSON.parse(out).provenance.page.measured;
    expect(m.distance).toBeNull();
    expect(m.fitness).toBeNull();
    expect(m.blew_up).toBe(true);
  });

  it('records the drag form, and the CLI flag for the printed one', () => {
    const out = exportGenome(REFERENCE, { source: 's', measured: { ...measured, drag: 'printed' }, when: 't' });
    const p = JSON.parse(out).provenance.page;
    expect(p.measured.drag).toBe('printed');
    expect(p.check_with).toBe('evoswim swim --creature FILE --steps 120 --dt 0.05 --printed');
  });

  it('records the path when following', () => {
    const out = exportGenome(REFERENCE, { source: 's', measured: { ...measured, mode: 'follow', path: 's-curve', progress: 0.5, meanDmin: Number.NaN }, when: 't' });
    const p = JSON.parse(out).provenance.page;
    expect(p.measured).toMatchObject({ mode: 'follow', path: 's-curve', progress: 0.5, mean_dmin: null });
    expect(p.check_with).toBe('evoswim follow --creature FILE --path s-curve --steps 120');
  });

  it('makes a plain file name', () => {
    expect(fileSlug('Swimmer, seed 3.JSON')).toBe('swimmer-seed-3');
    expect(fileSlug('../../etc')).toBe('etc');
    expect(fileSlug('***')).toBe('creature');
  });
});
