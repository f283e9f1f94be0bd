// What the browser scripts (benches, the screenshot, the lanes) share: dist/ served by
// `vite preview` on a port of their own, headless Chromium's launch options (as
// playwright.config.ts's), and the median their figures are reported by.
import { spawn, spawnSync } from "node:child_process";
import { ROOT } from "./util.mjs";
import { join } from "node:path";

/** Debian's Chromium, headless, WebGL on the CPU (SwiftShader) as in CI. */
export const CHROMIUM_LAUNCH = {
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--no-first-run", "--enable-unsafe-swiftshader"],
};

/** Build dist/ (node scripts/setup.mjs build) unless the arguments say --no-build; exits
 * with the build's status if it fails. @param {string[]} args */
export function buildUnlessNoBuild(args) {
  if (args.includes("--no-build")) return;
  const r = spawnSync(process.execPath, [join(ROOT, "scripts", "setup.mjs"), "build"], { stdio: "inherit" });
  if (r.status !== 0) process.exit(r.status ?? 1);
}

/** The median of `xs` (NaN for none). @param {number[]} xs @returns {number} */
export const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] ?? NaN : ((s[m - 1] ?? NaN) + (s[m] ?? NaN)) / 2;
};

/**
 * Serve the build with `vite preview` on 127.0.0.1:port (outDir: another build folder,
 * relative to web/ as vite's option is); resolves once it answers, with the server and
 * its URL. A port already taken makes vite exit: that rejects, naming the port, rather
 * than measuring whatever answers there.
 * @param {{ port: number, outDir?: string | undefined, waitMs?: number, stdio?: import("node:child_process").StdioOptions }} o
 * @returns {Promise<{ server: import("node:child_process").ChildProcess, url: string }>}
 */
export async function servePreview({ port, outDir, waitMs = 60_000, stdio = ["ignore", "ignore", "inherit"] }) {
  const url = `http://127.0.0.1:${String(port)}/`;
  // something already answering there would pass for our server before vite exits
  if (await fetch(url).then(() => true, () => false)) throw new Error(`port ${String(port)} is taken: something answers at ${url}`);
  const out = outDir === undefined ? [] : ["--outDir", outDir];
  const server = spawn(join(ROOT, "node_modules", ".bin", "vite"), ["preview", ...out, "--port", String(port), "--strictPort", "--host", "127.0.0.1"], { cwd: ROOT, stdio });
  /** @type {Promise<never>} */
  const exited = new Promise((_, reject) => { server.on("exit", (code) => { reject(new Error(`vite preview exited (${String(code)}): is port ${String(port)} taken?`)); }); });
  const answers = (async () => {
    for (const end = Date.now() + waitMs; ;) {
      try { if ((await fetch(url)).ok) return; } catch { /* not up yet */ }
      if (Date.now() > end) throw new Error(`vite preview did not answer at ${url} within ${String(waitMs / 1000)} s`);
      await new Promise((r) => setTimeout(r, 100));
    }
  })();
  await Promise.race([answers, exited]);
  exited.catch(() => { /* a later exit (kill) is expected */ });
  return { server, url };
}
