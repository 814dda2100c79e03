// The page's genome checker (Ajv against public/schema/genome.schema.json, then
// the version rule) over the same fixtures as sim-core/tests/fixtures.rs:
// every version 1 file under tests/fixtures/genomes/v1 loads, every file under
// refused/ is refused in one line that names the field.
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { checkGenomeText } from '../../web/src/client/genome-file';

const DIR = join(__dirname, '../fixtures/genomes');
const list = (sub: string) =>
  readdirSync(join(DIR, sub))
    .filter((f) => f.endsWith('.json'))
    .sort();

describe('genome fixtures in the page', () => {
  it('loads every version 1 file', () => {
    const files = list('v1');
    expect(files.length).toBeGreaterThanOrEqual(8);
    for (const f of files) {
      const g = checkGenomeText(readFileSync(join(DIR, 'v1', f), 'utf8'), f);
      expect(g.version, f).toBe(1);
    }
  });

  it('refuses other versions and formats in one line naming the field', () => {
    const want: Record<string, RegExp> = {
      'no-version.json': /version/,
      'version-2.json': /version 2 is not supported/,
      'wrong-format.json': /format/,
    };
    expect(list('refused')).toEqual(Object.keys(want).sort());
    for (const f of list('refused')) {
      let message = '';
      try {
        checkGenomeText(readFileSync(join(DIR, 'refused', f), 'utf8'), f);
      } catch (e) {
        message = (e as Error).message;
      }
      expect(message, f).toMatch(want[f] ?? /never/);
      expect(message, f).toMatch(new RegExp(`^${f.replace('.', '\\.')}`));
      expect(message, f).not.toContain('\n');
    }
  });
});
