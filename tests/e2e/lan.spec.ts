// Issue 24, item 3: the app on a classroom's own network, over plain http on a LAN name
// (`npm start -- --lan` serves it so). Chromium maps classroom.test to this machine
// (--host-resolver-rules) and, as for any such name, treats the page as not a secure
// context: no service worker, no Cache Storage (no Python snapshot), no SharedArrayBuffer.
// The page works, says once what is off and what it costs, and a second visit starts
// Python from scratch.
import type {} from "../../web/src/app";
import { expect, test } from "@playwright/test";
import config from "../../playwright.config";
import { NOTICES } from "../../web/src/ui/notice";
import { serveDist, type Served } from "./serve";
import { waitReady } from "./wait";
import { watch } from "./watch";

const launch = config.use?.launchOptions ?? {};
test.use({
  launchOptions: { ...launch, args: [...(launch.args ?? []), "--host-resolver-rules=MAP classroom.test 127.0.0.1"] },
  serviceWorkers: "allow", // the page would register one if the context allowed it
});

let served: Served;
test.beforeAll(async () => { served = await serveDist("/"); });
test.afterAll(() => { served.close(); });

test("over plain http on a LAN name: not a secure context, the page works and says once what is off", async ({ page, context }) => {
  const seen = watch(context, page);
  const url = `http://classroom.test:${String(served.port)}/`;
  await page.goto(url);
  await waitReady(page, `the notebook at ${url}`);
  const env = await page.evaluate(() => ({
    secure: window.isSecureContext, sw: "serviceWorker" in navigator, caches: typeof caches !== "undefined",
    isolated: window.crossOriginIsolated, sab: typeof SharedArrayBuffer !== "undefined",
  }));
  expect(env).toEqual({ secure: false, sw: false, caches: false, isolated: false, sab: false });
  const notice = page.locator('#notices [data-notice="insecure"]');
  await expect(notice).toHaveText(NOTICES.insecure);
  await expect(notice).toContainText("takes longer to get ready");
  await expect(notice).toContainText("Stop in the Python cell restarts Python");
  // nothing kept for the next visit, and it computes
  expect((await page.evaluate(() => window.fishApp.snapshot)).kind).toBe("off");
  const moved = await page.evaluate(async () => {
    const t = await window.fishApp.swim();
    const last = (t.frames - 1) * t.fish;
    return (t.head[last * 2] ?? NaN) - (t.head[0] ?? NaN);
  });
  expect(moved).toBeGreaterThan(2); // metres in 5 s, as in app.spec
  // a second visit: ready again, Python from scratch, the notice once
  await page.reload();
  await waitReady(page, "the second visit");
  expect(await page.evaluate(() => window.fishApp.client.pythonStart?.from)).toBe("scratch");
  await expect(page.locator("#notices .notice")).toHaveCount(1);
  expect(seen.errors).toEqual([]);
});
