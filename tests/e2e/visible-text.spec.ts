// No cell shows markup as text: every cell mounted and typeset at 1366 × 768 (where cell
// 9's prose once read "<code>drive(t, obs)</code>"), its visible text holds no HTML tag.
import type {} from "../../web/src/app";
import type { CellId } from "../../web/src/registry";
import { expect, test } from "@playwright/test";
import { openNotebook } from "./notebook-helpers";

const TAG = /<\/?[a-z][a-z0-9-]*(\s[^<>]*)?\/?>/i;

test("no cell's visible text contains an HTML tag", async ({ page }) => {
  await page.setViewportSize({ width: 1366, height: 768 });
  await openNotebook(page);
  const ids = await page.locator("section[data-cell]").evaluateAll((s) => s.map((x) => (x as HTMLElement).dataset["cell"] as CellId));
  expect(ids.length).toBeGreaterThanOrEqual(9);
  for (const id of ids) await page.evaluate((c) => window.fishApp.cell(c), id);
  await expect(page.locator("section[data-cell][data-mount='done']")).toHaveCount(ids.length);
  await expect(page.locator(".tex-pending"), "every equation and paragraph typeset").toHaveCount(0);
  const code = page.locator('section[data-cell="code"] .prose');
  await expect(code.locator("code").first()).toHaveText("drive(t, obs)");
  for (const id of ids) {
    const text = await page.locator(`section[data-cell="${id}"]`).innerText();
    expect(text.match(TAG)?.[0] ?? null, `cell ${id}'s visible text`).toBeNull();
  }
});
