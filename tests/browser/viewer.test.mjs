// The viewer page in a real browser (headless Chromium, network blocked):
// it loads without console errors, draws both skeletons, steps to frames
// where `motionsim export --param global-position` puts each paper joint,
// maps frames as `motionsim align --path` says under DTW (and by the UTW and
// lock-step rules), shows the scores `motionsim compare` prints, and plays
// at B's frame rate. Screenshots and pages are kept in the build dir.
import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, statSync } from "node:fs";
import { join } from "node:path";
import { artefactDir, countCanvasPixels, firstInputFrames, launch, openPage, readCsv, runCliOk, sleep, sourceDir }
  from "./support.mjs";

const out = artefactDir("viewer");
let browser;
let takes;  // two synthetic takes of one movement, of different lengths
const A_RGB = [78, 161, 255], B_RGB = [255, 154, 60];

before(async () => {
  const synth = JSON.parse(runCliOk(["synth", "--out", join(out, "takes"), "--movements", "1", "--takes", "2",
                                     "--frames", "240", "--seed", "7", "--json"]).stdout);
  takes = synth.takes.map((t) => t.bvh);
  browser = await launch();
});
after(async () => { if (browser) await browser.close(); });

async function openViewer(file, options) {
  const opened = await openPage(browser, file, options);
  await opened.page.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready, null, { timeout: 20000 });
  return opened;
}

function assertClean({ errors, blocked }) {
  assert.deepEqual(errors, [], "console errors");
  assert.deepEqual(blocked, [], "network requests");
}

// Each paper joint of the page's state at its frame against export's row.
function checkJoints(state, exports, frames) {
  for (const [tag, csv] of Object.entries(exports)) {
    const row = csv.rows[frames[tag]];
    const joints = Object.entries(state.joints[tag]).filter(([label]) => label !== "root");
    assert.equal(joints.length, 8, "eight paper joints in the state of " + tag);
    for (const [label, { joint, position }] of joints) {
      for (const [c, axis] of ["x", "y", "z"].entries()) {
        const column = csv.header.indexOf(joint + ":" + axis);
        assert.ok(column >= 0, "export has " + joint + ":" + axis);
        const expected = row[column];
        assert.ok(Math.abs(position[c] - expected) <= 1e-4 * Math.max(1, Math.abs(expected)),
                  `${tag} ${label} (${joint}) ${axis} at frame ${frames[tag]}: page ${position[c]}, export ${expected}`);
      }
    }
  }
}

test("a synthetic pair: loads offline, draws, steps to exported positions, maps frames as the path says", async () => {
  const [a, b] = takes;
  const page_file = join(out, "synthetic-dtw.html");
  const summary = JSON.parse(runCliOk(["view", a, b, "-o", page_file, "--json"]).stdout);
  assert.equal(summary.warp, "dtw");
  assert.equal(Object.keys(summary.scores).length, 19);
  const exports = {};
  for (const [tag, file] of [["A", a], ["B", b]]) {
    const csvFile = join(out, tag + "-global.csv");
    runCliOk(["export", file, "--param", "global-position", "-o", csvFile]);
    exports[tag] = readCsv(csvFile);
  }
  const pathCsv = join(out, "path.csv");
  runCliOk(["align", a, b, "-o", join(out, "aligned.bvh"), "--path", pathCsv]);
  const nA = exports.A.rows.length, nB = exports.B.rows.length;
  assert.notEqual(nA, nB, "the two takes differ in length");

  const opened = await openViewer(page_file);
  const { page } = opened;
  const state = () => page.evaluate(() => JSON.parse(JSON.stringify(window.motionsimViewer.state)));
  let s = await state();
  assert.equal(s.frameCount, nB);
  assert.equal(s.warp, "dtw");
  console.log(`synthetic pair ${nA} x ${nB} frames: page ${statSync(page_file).size} bytes, ready after ${s.loadMs.toFixed(1)} ms`);

  // The canvas is drawn: both clips' colours, on the background.
  assert.ok(await countCanvasPixels(page, "#view3d", A_RGB) > 200, "clip A is drawn");
  assert.ok(await countCanvasPixels(page, "#view3d", B_RGB) > 200, "clip B is drawn");
  for (const id of ["#curves", "#cost"]) {
    const painted = await page.evaluate((sel) => {
      const c = document.querySelector(sel);
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 3; i < d.length; i += 4) if (d[i] > 0) ++n;
      return n / (d.length / 4);
    }, id);
    assert.ok(painted > 0.05, id + " is drawn (" + painted + " of the pixels)");
  }
  await page.screenshot({ path: join(out, "synthetic-dtw-frame0.png"), fullPage: true });

  // Stepping with the keyboard and the scrubber, then by the page's API.
  await page.focus("body");
  for (let i = 0; i < 5; ++i) await page.keyboard.press("ArrowRight");
  s = await state();
  assert.equal(s.frame, 5);
  checkJoints(s, exports, { A: s.aFrame, B: 5 });
  await page.keyboard.press("Shift+ArrowRight");
  await page.keyboard.press("Shift+ArrowRight");
  await page.keyboard.press("ArrowLeft");
  assert.equal((await state()).frame, 24);
  await page.$eval("#scrubber", (el) => { el.value = "61"; el.dispatchEvent(new Event("input")); });
  s = await state();
  assert.equal(s.frame, 61);
  checkJoints(s, exports, { A: s.aFrame, B: 61 });
  await page.keyboard.press("End");
  s = await state();
  assert.equal(s.frame, nB - 1);
  assert.equal(s.aFrame, nA - 1, "the path ends at both clips' last frames");
  checkJoints(s, exports, { A: nA - 1, B: nB - 1 });
  await page.keyboard.press("Home");
  assert.equal((await state()).frame, 0);
  for (const n of [0, 37, Math.floor(nB / 2), nB - 2]) {
    await page.evaluate((f) => window.motionsimViewer.setFrame(f), n);
    s = await state();
    assert.equal(s.frame, n);
    checkJoints(s, exports, { A: s.aFrame, B: n });
  }

  // The alignments: DTW as the path file says, UTW and lock-step by rule.
  const shown = async (mode) => page.evaluate((warp) => {
    const v = window.motionsimViewer;
    v.setWarp(warp);
    const frames = [];
    for (let j = 0; j < v.state.frameCount; ++j) { v.setFrame(j); frames.push(v.state.aFrame); }
    return frames;
  }, mode);
  const pathFrames = firstInputFrames(pathCsv, nB);
  assert.deepEqual(await shown("dtw"), pathFrames, "DTW: frame j of B shows the path's first frame of A");
  const utw = await shown("utw");
  utw.forEach((i, j) => {
    // Nearest frame to t = j (nA - 1) / (nB - 1), halves up: -1/2 < i - t <= 1/2.
    const twice = 2 * (i * (nB - 1) - j * (nA - 1));
    assert.ok(twice > -(nB - 1) && twice <= nB - 1, `UTW frame ${j} -> ${i}`);
  });
  assert.deepEqual(await shown("none"), pathFrames.map((_, j) => Math.min(j, nA - 1)), "lock-step");
  // Keys 1, 2, 3 switch the alignment; positions follow the frame shown.
  await page.keyboard.press("2");
  assert.equal((await state()).warp, "utw");
  await page.evaluate(() => window.motionsimViewer.setFrame(100));
  s = await state();
  checkJoints(s, exports, { A: utw[100], B: 100 });
  await page.keyboard.press("1");
  assert.equal((await state()).warp, "dtw");
  await page.keyboard.press("3");
  s = await state();
  assert.equal(s.warp, "none");
  assert.match(await page.textContent("#scores-note"), /differ in length/);
  await page.keyboard.press("1");

  // Scores as `motionsim compare --warp dtw` prints them (4 significant digits).
  const compare = JSON.parse(runCliOk(["compare", a, b, "--warp", "dtw", "--json"]).stdout);
  for (const [metric, value] of Object.entries(compare.scores)) {
    const text = await page.textContent(`#scores-table td[data-metric="${metric}"]`);
    assert.equal(Number(text), Number(value.toPrecision(4)), metric);
  }

  // Overlaid, labelled; the state's positions stay the clips' own.
  await page.evaluate(() => window.motionsimViewer.setFrame(80));
  const before = await state();
  await page.keyboard.press("o");
  await page.keyboard.press("l");
  const overlaid = await state();
  assert.equal(overlaid.layout, "overlay");
  assert.deepEqual(overlaid.joints, before.joints);
  await page.screenshot({ path: join(out, "synthetic-overlay-labels.png"), fullPage: true });
  await page.keyboard.press("o");
  await page.keyboard.press("l");

  // Mouse: orbit and zoom change the camera.
  const yaw = await page.evaluate(() => window.motionsimViewer.camera.yaw);
  const box = await page.locator("#view3d").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 10, { steps: 4 });
  await page.mouse.up();
  assert.notEqual(await page.evaluate(() => window.motionsimViewer.camera.yaw), yaw, "dragging orbits");
  const distance = await page.evaluate(() => window.motionsimViewer.camera.distance);
  await page.mouse.wheel(0, -300);
  await sleep(50);
  assert.ok(await page.evaluate(() => window.motionsimViewer.camera.distance) < distance, "the wheel zooms in");
  await page.screenshot({ path: join(out, "synthetic-orbited.png"), fullPage: true });

  // Playback at B's frame rate (time-based: frames advanced / seconds).
  await page.keyboard.press("Home");
  await page.keyboard.press(" ");
  const t0 = await page.evaluate(() => ({ t: performance.now(), f: window.motionsimViewer.state.frame }));
  await sleep(1200);
  const t1 = await page.evaluate(() => ({ t: performance.now(), f: window.motionsimViewer.state.frame,
                                          playing: window.motionsimViewer.state.playing }));
  await page.keyboard.press(" ");
  assert.ok(t1.playing);
  let advanced = t1.f - t0.f;
  if (advanced < 0) advanced += nB;
  const rate = advanced / ((t1.t - t0.t) / 1000);
  console.log(`playback: ${rate.toFixed(1)} frames/s at ${s.fps} fps`);
  assert.ok(Math.abs(rate - s.fps) < 0.15 * s.fps, `plays at ${rate} frames/s, B has ${s.fps} fps`);
  assert.equal((await state()).playing, false);
  assertClean(opened);
  await opened.context.close();
});

test("UTW first, laptop width, a small BVH rig with --joints", async () => {
  const [a, b] = takes;
  const file = join(out, "synthetic-utw.html");
  runCliOk(["view", a, b, "-o", file, "--warp", "utw"]);
  const opened = await openViewer(file, { width: 1280, height: 800 });
  const s = await opened.page.evaluate(() => window.motionsimViewer.state);
  assert.equal(s.warp, "utw");
  const compare = JSON.parse(runCliOk(["compare", a, b, "--json"]).stdout);  // UTW (slerp) by default
  for (const [metric, value] of Object.entries(compare.scores)) {
    const text = await opened.page.textContent(`#scores-table td[data-metric="${metric}"]`);
    assert.equal(Number(text), Number(value.toPrecision(4)), metric);
  }
  await opened.page.screenshot({ path: join(out, "synthetic-utw-1280.png"), fullPage: true });
  assertClean(opened);
  await opened.context.close();

  const bvh = join(sourceDir(), "tests", "data", "mixed_orders.bvh");
  const small = join(out, "mixed-orders.html");
  runCliOk(["view", bvh, bvh, "-o", small, "--joints", "all", "--warp", "none"]);
  const second = await openViewer(small);
  const t = await second.page.evaluate(() => window.motionsimViewer.state);
  assert.ok(t.frameCount >= 2);
  assert.ok(await countCanvasPixels(second.page, "#view3d", B_RGB) > 20);
  await second.page.screenshot({ path: join(out, "mixed-orders.png") });
  assertClean(second);
  await second.context.close();
});

test("the page is one file: nothing else is read when it opens", async () => {
  const file = join(out, "synthetic-dtw.html");
  const html = readFileSync(file, "utf8");
  assert.doesNotMatch(html, /\b(src|href)\s*=/i);
  const opened = await openPage(browser, file);
  const requests = [];
  opened.page.on("request", (r) => requests.push(r.url()));
  await opened.page.reload({ waitUntil: "load" });
  await opened.page.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready);
  const others = requests.filter((u) => !u.startsWith("data:") && u !== opened.page.url());
  assert.deepEqual(others, [], "only the page itself is loaded");
  assertClean(opened);
  await opened.context.close();
});
