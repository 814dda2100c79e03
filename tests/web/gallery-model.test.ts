// The shipped gallery (public/gallery.json) and what a provenance says of how a
// creature was made (web/src/client/gallery-model.ts).
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { originOf, parseGallery, provenanceOf } from '../../web/src/client/gallery-model';

const PUBLIC = new URL('../../public/', import.meta.url);
const read = (p: string) => readFileSync(new URL(p, PUBLIC), 'utf8');
const MANIFEST = read('gallery.json');

describe('public/gallery.json', () => {
  const gallery = parseGallery(MANIFEST);

  it('lists every shipped creature, a follower with its path, and a default', () => {
    expect(gallery.items.map((i) => i.file).sort()).toEqual(
      ['reference', 's-curve-follower', 'swimmer-seed1', 'swimmer-seed2', 'swimmer-seed3', 'swimmer-seed8'].map((n) => `creatures/${n}.json`),
    );
    for (const item of gallery.items) {
      expect(existsSync(new URL(item.file, PUBLIC)), item.file).toBe(true);
      if (item.kind === 'follower') expect(existsSync(new URL(item.path ?? '', PUBLIC)), item.path ?? '').toBe(true);
    }
    const follower = gallery.items.find((i) => i.id === 's-curve-follower');
    expect(follower?.kind).toBe('follower');
    expect(follower?.path).toBe('paths/s-curve.json');
    expect(gallery.items.some((i) => i.id === gallery.defaultId)).toBe(true);
  });

  it("repeats each file's own command and seed (they cannot drift apart)", () => {
    for (const item of gallery.items) {
      const origin = originOf(provenanceOf(read(item.file)), null);
      expect(origin.madeBy, item.id).toBe(item.madeBy);
      expect(origin.seed, item.id).not.toBeNull();
      // The seed shown is the command's --seed.
      expect(item.madeBy).toContain(`--seed ${origin.seed}`);
    }
  });
});

describe('parseGallery', () => {
  const edit = (f: (g: any) => void) => {
    const g = JSON.parse(MANIFEST);
    f(g);
    return JSON.stringify(g);
  };

  it('names what is wrong', () => {
    expect(() => parseGallery('{')).toThrow(/^gallery\.json: not valid JSON/);
    expect(() => parseGallery(edit((g) => (g.version = 2)))).toThrow('gallery.json: version 2 is not supported (this page reads 1)');
    expect(() => parseGallery(edit((g) => (g.items[0].kind = 'fish')))).toThrow('gallery.json: items[0].kind is "fish", not "swimmer" or "follower"');
    expect(() => parseGallery(edit((g) => (g.items[1].file = '../secret.json')))).toThrow(/items\[1\]\.file/);
    expect(() => parseGallery(edit((g) => (g.items[1].file = 'https://example.com/x.json')))).toThrow(/items\[1\]\.file/);
    expect(() => parseGallery(edit((g) => (g.items[1].id = g.items[0].id)))).toThrow(/used twice/);
    expect(() => parseGallery(edit((g) => (g.default = 'nobody')))).toThrow('gallery.json: default "nobody" is not one of the items');
    const f = (JSON.parse(MANIFEST) as { items: { kind: string }[] }).items.findIndex((i) => i.kind === 'follower');
    expect(() => parseGallery(edit((g) => delete g.items[f].path))).toThrow(`gallery.json: items[${f}].path is not a non-empty string`);
  });
});

describe('originOf', () => {
  it('reads a stage-1 swimmer, a follower (its stage-2 record) and a random body', () => {
    expect(originOf(provenanceOf(read('creatures/swimmer-seed8.json')), null)).toEqual({
      seed: 8,
      madeBy: 'evoswim evolve --seed 8 --population 100 --generations 100 --steps 500',
      how: 'evolved (stage 1)',
    });
    const f = originOf(provenanceOf(read('creatures/s-curve-follower.json')), null);
    expect(f.how).toBe('trained (stage 2)');
    expect(f.seed).toBe(2);
    expect(f.madeBy).toMatch(/^evoswim train --creature public\/creatures\/swimmer-seed8\.json/);
    expect(originOf({ made_by: 'evoswim random --seed 130', seed: 130 }, null)).toEqual({ seed: 130, madeBy: 'evoswim random --seed 130', how: 'random' });
  });

  it('falls back on the manifest, and copes with no or odd provenance', () => {
    expect(originOf(null, 'evoswim random --seed 4')).toEqual({ seed: null, madeBy: 'evoswim random --seed 4', how: 'random' });
    expect(originOf(null, null)).toEqual({ seed: null, madeBy: '', how: 'unknown origin' });
    expect(originOf([1, 2], null).madeBy).toBe('');
    expect(originOf({ made_by: 'evoswim page, stage 1', settings: { seed: 9 } }, null)).toEqual({ seed: 9, madeBy: 'evoswim page, stage 1', how: 'evolved in the page (stage 1)' });
    expect(provenanceOf('not json')).toBeNull();
  });
});
