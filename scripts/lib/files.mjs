// Reading untrusted genome and path files with a size bound, as the native CLI does.
import { readFileSync, statSync } from 'node:fs';
import { UsageError } from './args.mjs';

const MAX_FILE_BYTES = 1024 * 1024;

/** The text of `file`; a UsageError naming the file when it cannot be read or is too big. */
export function readCreature(file) {
  let size;
  try {
    const st = statSync(file);
    if (!st.isFile()) throw new UsageError(file, 'not a file');
    size = st.size;
  } catch (e) {
    if (e instanceof UsageError) throw e;
    throw new UsageError(file, `cannot open: ${e.code === 'ENOENT' ? 'no such file' : e.message}`);
  }
  if (size > MAX_FILE_BYTES) throw new UsageError(file, `file is ${size} bytes, over the 1 MiB limit`);
  try {
    return readFileSync(file, 'utf8');
  } catch (e) {
    throw new UsageError(file, e.message);
  }
}
