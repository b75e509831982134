// The evaluation report in a real browser, network blocked: no console
// errors, nothing requested, links to the viewer pages of `evaluate
// --report`, and each linked page opens (without errors) from the report.
import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { existsSync } from "node:fs";
import { dirname, join } from "node:path";
import { artefactDir, launch, openPage, runCliOk } from "./support.mjs";

const out = artefactDir("report");
let browser;
before(async () => { browser = await launch(); });
after(async () => { if (browser) await browser.close(); });

test("the report opens offline and links viewer pages that open", async () => {
  runCliOk(["synth", "--out", join(out, "takes"), "--movements", "3", "--frames", "120", "--seed", "5"]);
  const dir = join(out, "report");
  runCliOk(["evaluate", join(out, "takes"), "--report", dir, "--bootstrap", "50", "--no-timing"]);
  const report = join(dir, "report.html");
  const opened = await openPage(browser, report, { width: 1366, height: 900 });
  const { page } = opened;
  await page.screenshot({ path: join(out, "report.png"), fullPage: true });
  const links = await page.$$eval("a[href^='viewers/']", (as) => as.map((a) => a.getAttribute("href")));
  assert.equal(links.length, 12, "three pairs per pair set");
  for (const href of links) assert.ok(existsSync(join(dirname(report), href)), href + " exists");
  assert.deepEqual(opened.errors, []);
  assert.deepEqual(opened.blocked, []);

  // Open every linked page from the report, as a reader would.
  for (const href of links) {
    await page.goto(new URL(href, page.url()).href, { waitUntil: "load" });
    await page.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready, null, { timeout: 20000 });
    const state = await page.evaluate(() => ({ warp: window.motionsimViewer.state.warp,
                                               a: window.motionsimViewer.data.a.frames,
                                               b: window.motionsimViewer.data.b.frames }));
    // As the evaluation scored the pair: UTW where the lengths differ.
    assert.equal(state.warp, state.a === state.b ? "none" : "utw", href);
    if (href.endsWith("aligned-worst.html") || href.endsWith("dissimilar-best.html")) {
      await page.screenshot({ path: join(out, href.replace("viewers/", "viewer-").replace(".html", ".png")), fullPage: true });
    }
    await page.goBack({ waitUntil: "load" });
  }
  assert.deepEqual(opened.errors, []);
  assert.deepEqual(opened.blocked, []);
  await opened.context.close();
});
