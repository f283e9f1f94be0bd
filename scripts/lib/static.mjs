// A plain static file server for dist/ (node:http, no dependencies), as a school's web
// server would serve it: the right MIME types (application/wasm, text/javascript for
// .mjs), the caching docs/deploy.md recommends (hashed assets/ immutable; sw.js,
// index.html and the unhashed files revalidated), no COOP/COEP headers, and optionally
// under a folder (`prefix`, e.g. /school/science/fish/). Used by `npm start -- --lan`
// (./lan.mjs) and by the tests that serve the build from a folder or a LAN name.
import { createReadStream, statSync } from "node:fs";
import { createServer } from "node:http";
import { extname, join, normalize, sep } from "node:path";

/** @type {Record<string, string>} */
const TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".json": "application/json; charset=utf-8",
  ".wasm": "application/wasm",
  ".zip": "application/zip",
  ".whl": "application/zip",
  ".woff2": "font/woff2",
  ".woff": "font/woff",
  ".ttf": "font/ttf",
  ".png": "image/png",
  ".svg": "image/svg+xml",
  ".txt": "text/plain; charset=utf-8",
};

/** Cache-Control for a path below the app's root: names with a content hash (assets/) never
 * change; everything else (index.html, sw.js, pyodide/, pysim.zip, genomes/) is revalidated.
 * @param {string} rel @returns {string} */
export function cacheControl(rel) {
  return rel.startsWith("assets/") ? "public, max-age=31536000, immutable" : "no-cache";
}

/**
 * Serve `root` at http://host:port{prefix}. Resolves once listening, with the server and
 * its port (port 0: any free port). `root` may be a function, read at each request: a
 * test deploys the next release on the same origin by returning another folder.
 * @param {{ root: string | (() => string), host?: string, port?: number, prefix?: string }} options
 * @returns {Promise<{ server: import("node:http").Server, port: number }>}
 */
export function serveStatic({ root, host = "127.0.0.1", port = 0, prefix = "/" }) {
  const base = prefix.endsWith("/") ? prefix : `${prefix}/`;
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? "/", "http://x").pathname);
    // the folder without its slash: relative URLs need the slash
    if (`${path}/` === base) { res.writeHead(301, { location: base }).end(); return; }
    if (!path.startsWith(base) || (req.method !== "GET" && req.method !== "HEAD")) {
      res.writeHead(404, { "content-type": "text/plain" }).end("not found\n");
      return;
    }
    const dir = typeof root === "function" ? root() : root;
    let rel = path.slice(base.length);
    if (rel === "" || rel.endsWith("/")) rel += "index.html";
    const file = normalize(join(dir, rel));
    if (!file.startsWith(normalize(dir) + sep)) { res.writeHead(403).end(); return; }
    let st;
    try { st = statSync(file); } catch { st = null; }
    if (!st?.isFile()) { res.writeHead(404, { "content-type": "text/plain" }).end("not found\n"); return; }
    const etag = `"${st.size.toString(16)}-${st.mtimeMs.toString(16)}"`;
    const headers = {
      "content-type": TYPES[extname(file)] ?? "application/octet-stream",
      "cache-control": cacheControl(rel),
      etag,
    };
    if (req.headers["if-none-match"] === etag) { res.writeHead(304, headers).end(); return; }
    res.writeHead(200, { ...headers, "content-length": st.size });
    if (req.method === "HEAD") { res.end(); return; }
    createReadStream(file).pipe(res);
  });
  return new Promise((resolve, reject) => {
    server.once("error", reject);
    server.listen(port, host, () => {
      const addr = server.address();
      resolve({ server, port: typeof addr === "object" && addr ? addr.port : port });
    });
  });
}
