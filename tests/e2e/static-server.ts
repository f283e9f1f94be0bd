// A plain static server for specs that must change what one origin serves (release.spec:
// one release, then the next, on the same port): files from `root`, which the spec may
// point elsewhere at any time, with no COOP/COEP and no caching headers, like a bare host.
import { createServer, type Server } from "node:http";
import { readFile } from "node:fs/promises";
import { extname, join, normalize } from "node:path";

const TYPES: Record<string, string> = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript", ".mjs": "text/javascript",
  ".css": "text/css", ".json": "application/json", ".wasm": "application/wasm",
  ".zip": "application/zip", ".whl": "application/zip", ".woff2": "font/woff2",
  ".svg": "image/svg+xml", ".png": "image/png", ".txt": "text/plain",
};

export interface StaticServer {
  /** e.g. http://127.0.0.1:41234 */
  origin: string;
  /** the folder served from now on */
  root: string;
  close(): Promise<void>;
}

/** Serve `root` on a free port of 127.0.0.1 (a secure context, as localhost is). */
export async function serveStatic(root: string): Promise<StaticServer> {
  const state = { root };
  const server: Server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? "/", "http://x").pathname);
    const file = normalize(join(state.root, path.endsWith("/") ? `${path}index.html` : path));
    if (!file.startsWith(normalize(state.root))) { res.writeHead(403).end(); return; }
    readFile(file).then(
      (body) => { res.writeHead(200, { "content-type": TYPES[extname(file)] ?? "application/octet-stream" }).end(body); },
      () => { res.writeHead(404, { "content-type": "text/plain" }).end("not found"); },
    );
  });
  await new Promise<void>((resolve) => server.listen(0, "127.0.0.1", resolve));
  const address = server.address();
  if (address === null || typeof address === "string") throw new Error("the static server has no port");
  return {
    origin: `http://127.0.0.1:${address.port}`,
    get root() { return state.root; },
    set root(dir: string) { state.root = dir; },
    close: () => new Promise((resolve) => { server.close(() => { resolve(); }); server.closeAllConnections(); }),
  };
}
