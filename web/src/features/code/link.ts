// Student code in a share link (URL field "code", web/src/url/state.ts):
//
//   "1." + base64url(deflate(JSON {e: entry, c: code}))
//
// Decoding checks the entry and the code's length against pysim's limit (describe's
// code.maxLinkChars) and never runs anything: the page shows the code with a notice and
// waits for Run.
import { Inflate, deflateSync, strFromU8, strToU8 } from "fflate";
import type { CodeEntry } from "../../protocol";
import { t } from "../../i18n/index";

export interface LinkedCode { entry: CodeEntry; code: string }

const ENTRIES: readonly CodeEntry[] = ["drive", "fitness"];

/** The inflated code passed pysim's limit (told apart from fflate's own errors). */
class TooLong extends Error {}

export function encodeCode(c: LinkedCode): string {
  const bytes = deflateSync(strToU8(JSON.stringify({ e: c.entry, c: c.code })), { level: 9 });
  let s = "";
  for (const b of bytes) s += String.fromCharCode(b);
  return `1.${btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "")}`;
}

/** The link's code; throws an Error saying what is wrong (`maxChars`: pysim's limit). */
export function decodeCode(text: string, maxChars: number): LinkedCode {
  const [version, body, ...rest] = text.split(".");
  if (version !== "1" || body === undefined || rest.length) throw new Error(t("code.link.format"));
  let bytes: Uint8Array;
  try {
    const s = atob(body.replace(/-/g, "+").replace(/_/g, "/") + "===".slice((body.length + 3) % 4));
    bytes = Uint8Array.from(s, (ch) => ch.charCodeAt(0));
  } catch {
    throw new Error(t("code.link.base64"));
  }
  // UTF-8 takes at most 4 bytes a character, and the JSON a little more: a hostile link
  // must not inflate to more than that
  const limit = maxChars * 4 + 64;
  const chunks: Uint8Array[] = [];
  let total = 0;
  const stream = new Inflate((chunk) => {
    total += chunk.length;
    if (total > limit) throw new TooLong(t("code.link.bomb", { max: maxChars }));
    chunks.push(chunk);
  });
  try {
    stream.push(bytes, true);
  } catch (e) {
    throw e instanceof TooLong ? e : new Error(t("code.link.inflate"));
  }
  const out = new Uint8Array(total);
  let at = 0;
  for (const c of chunks) { out.set(c, at); at += c.length; }
  let v: unknown;
  try { v = JSON.parse(strFromU8(out)); } catch { throw new Error(t("code.link.notJson")); }
  const o: { e?: unknown; c?: unknown } | null = typeof v === "object" ? v : null;
  if (o === null || !ENTRIES.includes(o.e as CodeEntry) || typeof o.c !== "string") {
    throw new Error(t("code.link.shape", { entries: ENTRIES.join(" | ") }));
  }
  if (o.c.length > maxChars) throw new Error(t("code.link.tooLong", { n: o.c.length, max: maxChars }));
  return { entry: o.e as CodeEntry, code: o.c };
}
