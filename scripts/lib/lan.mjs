// `npm start -- --lan`: the app for a classroom's own network. Serves dist/ on every
// interface (0.0.0.0) with ./static.mjs, prints the URL of each LAN address of this
// machine and a QR code of the first, for students to open. The QR code is drawn in the
// terminal by the qrcode package (pinned in package.json; it runs offline).
// Plain http on a LAN address is not a secure context in the students' browsers: the
// page works, without a service worker, a Python snapshot or SharedArrayBuffer, and says
// so (web/src/ui/notice.ts). docs/deploy.md, "A classroom network".
import { networkInterfaces } from "node:os";
import QRCode from "qrcode";
import { serveStatic } from "./static.mjs";

/** This machine's IPv4 addresses on its networks (not loopback), in interface order.
 * @returns {string[]} */
export function lanAddresses() {
  /** @type {string[]} */
  const found = [];
  for (const list of Object.values(networkInterfaces())) {
    for (const a of list ?? []) if (a.family === "IPv4" && !a.internal) found.push(a.address);
  }
  return found;
}

/** The students' URLs for `port`: one per LAN address.
 * @param {string[]} addresses @param {number} port @returns {string[]} */
export function lanURLs(addresses, port) {
  return addresses.map((a) => `http://${a}:${String(port)}/`);
}

/** Serve `root` on 0.0.0.0:`port` and print where students open it.
 * @param {{ root: string, port: number }} options */
export async function startLan({ root, port }) {
  const { port: bound } = await serveStatic({ root, host: "0.0.0.0", port });
  const urls = lanURLs(lanAddresses(), bound);
  const [first] = urls;
  if (!first) {
    console.log(`No network address found on this machine: connect it to the classroom's network (Wi-Fi or cable) and start again.`);
    console.log(`Meanwhile the app is at http://127.0.0.1:${String(bound)}/ on this machine only.`);
    return;
  }
  console.log(`Students open: ${urls.join("  or  ")}`);
  console.log(await QRCode.toString(first, { type: "terminal", small: true }));
  console.log("Over plain http on the classroom's network the students' browsers keep no copy for offline use and no");
  console.log("snapshot of Python: every visit starts Python from scratch (slower), and Stop in the Python cell restarts");
  console.log("Python instead of interrupting it. The page says so.");
  console.log("(Ctrl-C to stop)");
}
