// The build (dist/) served by the plain static server of scripts/serve.mjs, as a school's
// web server or `npm start -- --lan` serves it: under a folder, on a free port. For the
// specs that open the app somewhere else than vite preview's root.
import { spawn } from "node:child_process";

export interface Served {
  /** the app's URL, ending in the folder's slash */
  url: string;
  port: number;
  close(): void;
}

/** Start `node scripts/serve.mjs --prefix prefix` and resolve once it listens. */
export function serveDist(prefix = "/", host = "127.0.0.1"): Promise<Served> {
  const child = spawn(process.execPath, ["scripts/serve.mjs", "--prefix", prefix, "--host", host, "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
  return new Promise((resolve, reject) => {
    let out = "";
    child.once("error", reject);
    child.once("exit", (code) => { reject(new Error(`scripts/serve.mjs exited (${String(code)}) before it listened: ${out}`)); });
    child.stdout.on("data", (chunk: Buffer) => {
      out += chunk.toString();
      const m = /serving dist\/ at (http:\/\/\S+)/.exec(out);
      if (m?.[1]) {
        const url = m[1];
        resolve({ url, port: Number(new URL(url).port), close: () => child.kill() });
      }
    });
  });
}
