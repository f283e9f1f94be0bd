// The Python cell: a student's drive swims the fish; syntax, runtime and return errors
// show their line (highlighted in the editor); an endless loop is stopped and the page
// goes on working; a link's code is shown but not run before Run; an evolution with a
// custom fitness (speed only) is marked as such in the chart.
import type {} from "../../web/src/app";
import { readFileSync } from "node:fs";
import AxeBuilder from "@axe-core/playwright";
import { expect, test, type BrowserContext, type Locator, type Page } from "@playwright/test";
import { encodeCode } from "../../web/src/features/code/link";
import { openNotebook, openSharedNotebook, showCell } from "./notebook-helpers";
import { waitAttr, waitFor } from "./wait";

test.describe.configure({ mode: "serial" });

let context: BrowserContext;
let page: Page;

interface CodeApi { last: { head: Float64Array; frames: number; fish: number } | null }

test.beforeAll(async ({ browser }) => {
  ({ context, page } = await openSharedNotebook(browser, { width: 1366, height: 900 }));
});

test.afterAll(async () => { await context.close(); });

/** Replace the editor's text by typing it (CodeMirror's own input path, with undo). */
async function write(cell: Locator, code: string): Promise<void> {
  const content = cell.locator(".cm-content");
  await content.click();
  await page.keyboard.press("ControlOrMeta+a");
  await page.keyboard.press("Delete");
  await page.keyboard.insertText(code);
  await expect.poll(() => page.evaluate(() => (window.fishApp.cells["code"] as { editor: { text: string } }).editor.text))
    .toBe(code);
}

async function run(cell: Locator, what: string, state = /^(done|error|stopped)$/): Promise<void> {
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", state, what);
}

test("a drive written in the cell swims the fish: the head moves, the joint angles are plotted", async () => {
  const cell = page.locator("#cell-code");
  await showCell(cell);
  await write(cell, [
    "import math",
    "",
    "def drive(t, obs):",
    "    s = math.sin(2 * math.pi * 2.0 * t)",
    "    print('t =', t) if t == 0 else None",
    "    return [s, -s, 2 * s]  # 2 s is clipped to 1, with a note",
  ].join("\n"));
  await run(cell, "the student's drive simulated", /^done$/);
  const head = await page.evaluate(() => {
    const t = (window.fishApp.cells["code"] as CodeApi).last;
    if (!t) throw new Error("no trajectory from the code cell");
    const last = (t.frames - 1) * t.fish * 2;
    return { dx: (t.head[last] ?? NaN) - (t.head[0] ?? NaN), dy: (t.head[last + 1] ?? NaN) - (t.head[1] ?? NaN), frames: t.frames };
  });
  expect(head.frames).toBeGreaterThan(10);
  expect(Math.hypot(head.dx, head.dy)).toBeGreaterThan(0.01);
  await expect(cell.locator(".code-result")).toContainText("head moved");
  await expect(cell.locator(".code-stdout")).toContainText("t = 0");
  await expect(cell.locator(".code-notes")).toContainText("clipped");
  const points = await page.evaluate(() => (window.fishApp.cells["code"] as { angles: { length(i: number): number } }).angles.length(0));
  expect(points).toBe(head.frames);
  // the cell, editor included, has no serious or critical axe violation (WCAG 2 A, AA)
  const r = await new AxeBuilder({ page }).withTags(["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]).include("#cell-code").analyze();
  expect(r.violations.filter((v) => v.impact === "serious" || v.impact === "critical").map((v) => v.id)).toEqual([]);
});

test("a syntax error and a runtime error show their line, highlighted in the editor; a wrong return is refused", async () => {
  const cell = page.locator("#cell-code");
  const error = cell.locator(".code-error");
  await write(cell, "import math\n\ndef drive(t, obs)\n    return [0, 0, 0]\n");
  await run(cell, "the syntax error reported", /^error$/);
  await expect(error).toHaveAttribute("data-kind", "syntax");
  await expect(error).toHaveAttribute("data-line", "3");
  await expect(error).toContainText("line 3");
  await expect(cell.locator('.cm-error-line[data-error-line="3"]')).toHaveCount(1);

  await write(cell, "def drive(t, obs):\n    x = 1\n    y = x / 0\n    return [y, 0, 0]\n");
  await run(cell, "the runtime error reported", /^error$/);
  await expect(error).toHaveAttribute("data-kind", "runtime");
  await expect(error).toHaveAttribute("data-line", "3");
  await expect(error).toContainText("ZeroDivisionError");
  await expect(cell.locator('.cm-error-line[data-error-line="3"]')).toHaveCount(1);

  await write(cell, "def drive(t, obs):\n    return [0, 0]\n");
  await run(cell, "the wrong return refused", /^error$/);
  await expect(error).toHaveAttribute("data-kind", "return");
  await expect(error).toContainText("expected");
  await expect(cell.locator('.cm-error-line[data-error-line="1"]')).toHaveCount(1);
});

test("an endless loop is stopped by Stop, and the page goes on working", async () => {
  const cell = page.locator("#cell-code");
  await write(cell, "def drive(t, obs):\n    while True:\n        pass\n");
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "running", "the endless loop started");
  const stop = cell.locator('button[name="code-stop"]');
  await expect(stop).toBeEnabled();
  await stop.click();
  await waitAttr(cell.locator(".widget"), "data-state", "stopped", "the loop stopped");
  await expect(cell.locator(".code-error")).toContainText("Stopped");
  // the springs cell still simulates (on the new worker) ...
  const springs = page.locator("#cell-springs");
  await showCell(springs);
  const before = await springs.locator("#swim-result").textContent();
  await springs.locator('.control[data-param="amplitude"] input.number').fill("0.8");
  await springs.locator('.control[data-param="amplitude"] input.number').press("Enter");
  await waitFor(() => springs.locator("#swim-result").textContent(), "the springs cell to swim again after the stop")
    .not.toBe(before);
  // ... and so does the code cell
  await showCell(cell);
  await write(cell, "def drive(t, obs):\n    return [0.5, 0, -0.5]\n");
  await run(cell, "a drive after the stop", /^done$/);
});

test("a custom fitness (speed only) is tried, then an evolution with it is marked in the chart", async () => {
  const cell = page.locator("#cell-code");
  await showCell(cell);
  await cell.locator('input[name="code-entry"][value="fitness"]').check();
  await expect(cell.locator(".widget")).toHaveAttribute("data-entry", "fitness");
  await expect(cell.locator(".cm-content")).toContainText("def fitness(trace)"); // the starter: speed only
  await run(cell, "the fitness benchmarked", /^done$/);
  expect(Number(await cell.locator(".widget").getAttribute("data-slowdown"))).toBeGreaterThan(0);

  const evo = page.locator("#cell-evolution");
  await showCell(evo);
  for (const [name, value] of [["population", 4], ["iterations", 2]] as const) {
    const box = evo.locator(`input[name="${name}"]`);
    await box.fill(String(value));
    await box.press("Enter");
    // the form draws itself anew once pysim has checked the value: the next box is filled
    // after that, or its typing is lost with the old box (seen with two checkouts testing)
    await expect.poll(() => page.evaluate(async (key) => {
      const evolution = window.fishApp.cells["evolution"] as { form: { settled(): Promise<Record<string, unknown>> } };
      return (await evolution.form.settled())[key];
    }, name), { timeout: 120_000 }).toBe(value);
    await expect(box).toHaveValue(String(value));
  }
  const mine = evo.locator('input[name="use-my-fitness"]');
  await expect(mine).toBeEnabled();
  await mine.check();
  await expect(mine).toBeChecked();
  await evo.locator('button[name="run"]').click();
  await waitAttr(evo.locator(".widget"), "data-state", "done", "the evolution with the custom fitness");
  await expect(evo.locator(".evo-chart")).toHaveAttribute("data-fitness", "custom");
  await expect(evo.locator(".evo-chart .plot-title")).toContainText("YOUR fitness");
  const record = await page.evaluate(() => {
    const s = (window.fishApp.cells["evolution"] as { session: { history: { best: number[] } } }).session;
    return s.history.best.length;
  });
  expect(record).toBe(2);

  // its best, saved as a genome file, says whose fitness it is (and never passes as the paper's)
  const share = page.locator("#cell-share");
  await showCell(share);
  const [download] = await Promise.all([page.waitForEvent("download"), share.locator('button[name="export-genome"]').click()]);
  const file = JSON.parse(readFileSync(await download.path(), "utf8")) as { custom_fitness?: boolean; fitness_code?: string };
  expect(file.custom_fitness).toBe(true);
  expect(file.fitness_code).toContain("def fitness(trace)");
});

test("a link that carries code shows it with a notice and does not run it until Run", async ({ browser }) => {
  const code = "print('RAN')\n\ndef drive(t, obs):\n    return [0.3, 0, 0]\n";
  const ctx = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  const p = await ctx.newPage();
  await openNotebook(p, `?code=${encodeCode({ entry: "drive", code })}`);
  const cell = p.locator("#cell-code");
  await showCell(cell);
  const widget = cell.locator(".widget");
  await expect(cell.locator(".code-notice")).toBeVisible();
  await expect(cell.locator(".code-notice")).toContainText("runs only when you press Run");
  await expect(widget).toHaveAttribute("data-foreign", "true");
  await expect(cell.locator(".cm-content")).toContainText("print('RAN')");
  await expect(widget).toHaveAttribute("data-state", "idle");
  await expect(cell.locator(".code-stdout")).not.toContainText("RAN");
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(widget, "data-state", "done", "the link's drive, run after the click");
  await expect(cell.locator(".code-stdout")).toContainText("RAN");
  await ctx.close();
});

test("where the page is cross-origin isolated, Stop interrupts Python in place (no new worker)", async ({ browser }) => {
  const ctx = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  // the headers that make a page cross-origin isolated (SharedArrayBuffer, the interrupt buffer)
  await ctx.route("**/*", async (route) => {
    const response = await route.fetch();
    await route.fulfill({
      response,
      headers: { ...response.headers(), "cross-origin-opener-policy": "same-origin", "cross-origin-embedder-policy": "require-corp" },
    });
  });
  const p = await ctx.newPage();
  await openNotebook(p);
  expect(await p.evaluate(() => self.crossOriginIsolated)).toBe(true);
  await waitFor(() => p.evaluate(() => window.fishApp.client.canInterrupt), "the worker to take the interrupt buffer").toBe(true);
  const cell = p.locator("#cell-code");
  await showCell(cell);
  await p.evaluate(() => (window.fishApp.cells["code"] as { editor: { setText(e: string, t: string): void } })
    .editor.setText("drive", "def drive(t, obs):\n    while True:\n        pass\n"));
  const stagesBefore = await p.evaluate(() => window.fishApp.client.stages.length);
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "running", "the endless loop started");
  await cell.locator('button[name="code-stop"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "stopped", "the loop interrupted");
  await expect(cell.locator(".code-error")).toContainText("KeyboardInterrupt");
  // the same worker goes on: no new start-up stages, and a drive runs at once
  expect(await p.evaluate(() => window.fishApp.client.stages.length)).toBe(stagesBefore);
  await p.evaluate(() => (window.fishApp.cells["code"] as { editor: { setText(e: string, t: string): void } })
    .editor.setText("drive", "def drive(t, obs):\n    return [0.5, 0, -0.5]\n"));
  await cell.locator('button[name="code-run"]').click();
  await waitAttr(cell.locator(".widget"), "data-state", "done", "a drive after the interrupt");
  await ctx.close();
});
