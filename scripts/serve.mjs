#!/usr/bin/env node
// Serve the build (dist/) with the plain static server of scripts/lib/static.mjs:
//   node scripts/serve.mjs [--host 127.0.0.1] [--port 0] [--prefix /school/science/fish/]
// Prints one line, "serving dist/ at URL", once listening (port 0: a free port). The
// tests serve the build from a folder and under a LAN name with it; `npm start -- --lan`
// uses the same server (scripts/lib/lan.mjs).
import { join } from "node:path";
import { parseArgs } from "node:util";
import { serveStatic } from "./lib/static.mjs";
import { ROOT } from "./lib/util.mjs";

const { values } = parseArgs({
  options: { host: { type: "string", default: "127.0.0.1" }, port: { type: "string", default: "0" }, prefix: { type: "string", default: "/" } },
});
const port = Number(values.port);
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`--port ${values.port}: allowed a whole number in [0, 65535]`);
  process.exit(2);
}
if (!values.prefix.startsWith("/")) {
  console.error(`--prefix ${values.prefix}: allowed a path that starts with /`);
  process.exit(2);
}
const prefix = values.prefix.endsWith("/") ? values.prefix : `${values.prefix}/`;
const { port: bound } = await serveStatic({ root: join(ROOT, "dist"), host: values.host, port, prefix });
console.log(`serving dist/ at http://${values.host}:${String(bound)}${prefix}`);
