// A tiny static server for dist/, mounted under a sub-path to prove that the
// build's relative URLs (vite base './') work anywhere. Loopback only.
import { createReadStream, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
};

/**
 * Serves `root` at `http://127.0.0.1:<free port><mount>`; resolves to
 * `{ url, close(), requests, block(regexp | null) }` where `requests` lists
 * `[status, path]` and `block` makes paths that match answer 404 (to test a
 * file that fails to load where the browser's routing does not reach, such as
 * a worker started by a worker). `headers` go with every file served (e.g. a
 * Content-Security-Policy). `setOffline(true)` drops every connection, as a
 * network gone; `setRoot(dir)` serves a new version of the site.
 */
export function serve(root, mount = '/evoswim/', { headers = {} } = {}) {
  const requests = [];
  let blocked = null;
  let offline = false;
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    const reply = (status, body = '') => {
      requests.push([status, path]);
      res.writeHead(status, { 'content-type': 'text/plain; charset=utf-8' });
      res.end(body);
    };
    if (offline) {
      // As a dropped network: the connection closes with no answer.
      requests.push([0, path]);
      req.socket.destroy();
      return;
    }
    if (blocked?.test(path)) return reply(404, 'blocked by the test');
    if (path === mount.slice(0, -1)) {
      requests.push([301, path]);
      res.writeHead(301, { location: mount });
      res.end();
      return;
    }
    if (!path.startsWith(mount)) return reply(404, 'not under the mount point');
    let rel = path.slice(mount.length);
    const base = root;
    if (rel === '' || rel.endsWith('/')) rel += 'index.html';
    const file = normalize(join(base, rel));
    if (file !== base && !file.startsWith(base.endsWith(sep) ? base : base + sep)) return reply(403, 'outside the root');
    let st;
    try {
      st = statSync(file);
    } catch {
      return reply(404, 'not found');
    }
    if (!st.isFile()) return reply(404, 'not a file');
    requests.push([200, path]);
    res.writeHead(200, {
      'content-type': TYPES[extname(file)] ?? 'application/octet-stream',
      'content-length': st.size,
      'cache-control': 'no-store',
      ...headers,
    });
    createReadStream(file).pipe(res);
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({
        url: `http://127.0.0.1:${port}${mount}`,
        requests,
        block: (re) => {
          blocked = re;
        },
        /** Every request from now on fails as with no network (true), or is served again (false). */
        setOffline: (off) => {
          offline = off;
        },
        /** Serves another directory from now on (a new version of the site). */
        setRoot: (dir) => {
          root = dir;
        },
        close: () =>
          new Promise((done) => {
            server.closeAllConnections?.();
            server.close(() => done());
          }),
      });
    });
  });
}
