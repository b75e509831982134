// The viewer on the paper's own takes, a 2 x 1,200-frame pair
// (Two_Handed_Pickup_01, 1,186 frames, against Two_Handed_Pickup_03, 1,202
// frames): the page shows the exported joint positions. Its load time (median
// of three loads, from navigation start to the first frame drawn, and the
// renderer's main-thread CPU) is printed, not asserted: speed is measured by
// benchmarks, not by tests that fail on a busy machine (docs/viewer.md gives
// the measured figures). Needs ../shared/data/bcu-mocap/fbx: skipped without it, a
// failure under CI=true.
import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { existsSync, statSync } from "node:fs";
import { join, resolve } from "node:path";
import { artefactDir, launch, openPage, readCsv, runCliOk, sourceDir } from "./support.mjs";

const fbx = resolve(sourceDir(), "..", "shared", "data", "bcu-mocap", "fbx");
const A = join(fbx, "Two_Handed_Pickup_01.fbx"), B = join(fbx, "Two_Handed_Pickup_03.fbx");
const present = existsSync(A) && existsSync(B);
const out = artefactDir("viewer-bcu");
let browser;

before(async () => { if (present) browser = await launch(); });
after(async () => { if (browser) await browser.close(); });

test("a 2 x 1,200-frame BCU pair shows the exported positions (load time printed)", async (t) => {
  if (!present) {
    if (process.env.CI === "true") assert.fail("CI=true but " + fbx + " is missing");
    t.skip("the BCU takes are not in " + fbx);
    return;
  }
  const page_file = join(out, "two-handed-pickup.html");
  const summary = JSON.parse(runCliOk(["view", A, B, "-o", page_file, "--json"]).stdout);
  assert.equal(summary.frames_b, 1202);
  const bytes = statSync(page_file).size;
  const loads = [];
  let cpu = [];
  for (let i = 0; i < 3; ++i) {
    const opened = await openPage(browser, page_file);
    const cdp = await opened.context.newCDPSession(opened.page);
    await cdp.send("Performance.enable");
    await opened.page.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready, null,
                                      { timeout: 30000 });
    const state = await opened.page.evaluate(() => window.motionsimViewer.state);
    const metrics = Object.fromEntries((await cdp.send("Performance.getMetrics")).metrics.map((m) => [m.name, m.value]));
    loads.push(state.loadMs);
    cpu.push(metrics.ThreadTime * 1000);
    console.log(`load ${i + 1}: first frame drawn at ${state.loadMs.toFixed(0)} ms ` +
                `(parsed ${state.timing.domInteractive.toFixed(0)}, decoded ${state.timing.decoded.toFixed(0)}); ` +
                `renderer main thread CPU ${(metrics.ThreadTime * 1000).toFixed(0)} ms`);
    if (i === 0) {
      // Positions at a middle frame, against export.
      await opened.page.evaluate(() => window.motionsimViewer.setFrame(600));
      const s = await opened.page.evaluate(() => JSON.parse(JSON.stringify(window.motionsimViewer.state)));
      for (const [tag, file] of [["A", A], ["B", B]]) {
        const csvFile = join(out, tag + "-global.csv");
        runCliOk(["export", file, "--param", "global-position", "-o", csvFile]);
        const csv = readCsv(csvFile);
        const row = csv.rows[tag === "A" ? s.aFrame : 600];
        for (const [label, { joint, position }] of Object.entries(s.joints[tag])) {
          if (label === "root") continue;
          for (const [c, axis] of ["x", "y", "z"].entries()) {
            const expected = row[csv.header.indexOf(joint + ":" + axis)];
            assert.ok(Math.abs(position[c] - expected) <= 1e-4 * Math.max(1, Math.abs(expected)),
                      `${tag} ${label} ${axis}: page ${position[c]}, export ${expected}`);
          }
        }
      }
      await opened.page.screenshot({ path: join(out, "two-handed-pickup-frame600.png"), fullPage: true });
      assert.deepEqual(opened.errors, []);
      assert.deepEqual(opened.blocked, []);
    }
    await opened.context.close();
  }
  const median = (v) => [...v].sort((p, q) => p - q)[Math.floor(v.length / 2)];
  console.log(`page ${(bytes / 1e6).toFixed(2)} MB; load median ${median(loads).toFixed(0)} ms ` +
              `(${loads.map((v) => v.toFixed(0)).join(", ")}); main-thread CPU median ${median(cpu).toFixed(0)} ms`);
});
