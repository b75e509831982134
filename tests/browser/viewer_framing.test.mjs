// The viewer on rigs and takes nobody here designed (issue 24): the camera
// frames both skeletons over the whole take on load and on reset (every
// drawn joint of every frame projects inside the stage, spanning a good part
// of it), a ground root that never moves (the Bandai Namco rig's joint_Root)
// is not drawn, and frame rates are shown rounded ("30 fps" for a BVH frame
// time of 0.0333333 s) while the data keeps the exact rate. Runs on a
// synthetic pair given such a root (always), on a Bandai Namco pair and on a
// BCU pair (skipped without ../shared/data, a failure under CI=true).
// Screenshots are kept in the build dir.
import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { existsSync, readFileSync, writeFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { artefactDir, countCanvasPixels, launch, openPage, runCliOk, sourceDir } from "./support.mjs";

const out = artefactDir("viewer-framing");
const shared = resolve(sourceDir(), "..", "shared", "data");
const A_RGB = [78, 161, 255], B_RGB = [255, 154, 60];
let browser;

before(async () => { browser = await launch(); });
after(async () => { if (browser) await browser.close(); });

// A synthetic take given a root "Ground" above its Hips that never moves
// (all six channels zero, at the origin) while the Hips walk 4 m away from
// it, at a frame time of 0.0333333 s, as the Bandai Namco files have.
function groundedCopy(bvh, file) {
  const text = readFileSync(bvh, "utf8");
  const [hierarchy, motion] = text.split("MOTION\n");
  const rooted = hierarchy.replace("ROOT Hips\n{\n",
    "ROOT Ground\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n" +
    "\tJOINT Hips\n\t{\n") + "}\n";
  assert.notEqual(rooted, hierarchy + "}\n", "the synthetic rig's root is Hips");
  const lines = motion.trim().split("\n");
  const frames = lines.slice(2).map((line) => {
    const v = line.trim().split(/\s+/).map(Number);
    v[2] += 400;  // Hips' Z: far from the origin
    return "0 0 0 0 0 0 " + v.join(" ");
  });
  writeFileSync(file, rooted + "MOTION\n" + lines[0] + "\nFrame Time: 0.0333333\n" + frames.join("\n") + "\n");
  return file;
}

async function openViewer(file) {
  const opened = await openPage(browser, file);
  await opened.page.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready, null,
                                    { timeout: 30000 });
  return opened;
}

// Where every drawn joint of both clips over the whole take lands on the
// stage canvas (the camera's own projection), and each figure's height in
// pixels per frame.
const projectTake = (page) => page.evaluate(() => {
  const v = window.motionsimViewer, canvas = document.getElementById("view3d");
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const box = { x: [Infinity, -Infinity], y: [Infinity, -Infinity] };
  const heights = [];
  let behind = 0;
  for (const [clip, tag] of [[v.data.a, "A"], [v.data.b, "B"]]) {
    const offset = v.state.offsets[tag], n = clip.joints.length;
    for (let f = 0; f < clip.frames; ++f) {
      let top = Infinity, bottom = -Infinity;
      for (let j = 0; j < n; ++j) {
        if (clip.staticRoots.has(j)) continue;
        const i = (f * n + j) * 3;
        const s = v.camera.project([clip.positions[i] + offset[0], clip.positions[i + 1] + offset[1],
                                    clip.positions[i + 2] + offset[2]], w, h);
        if (!s) { ++behind; continue; }
        box.x = [Math.min(box.x[0], s[0]), Math.max(box.x[1], s[0])];
        box.y = [Math.min(box.y[0], s[1]), Math.max(box.y[1], s[1])];
        top = Math.min(top, s[1]); bottom = Math.max(bottom, s[1]);
      }
      heights.push((bottom - top) / h);
    }
  }
  heights.sort((p, q) => p - q);
  return { w, h, box, behind, medianFigure: heights[heights.length >> 1], camera: { ...v.camera } };
});

// The whole take inside the stage, filling at least 60% of it along one
// side, each figure at least 15% of its height on a median frame; the same
// after orbiting, zooming and pressing R.
async function checkFraming(page, label) {
  const p = await projectTake(page);
  const fw = (p.box.x[1] - p.box.x[0]) / p.w, fh = (p.box.y[1] - p.box.y[0]) / p.h;
  console.log(`${label}: take spans ${(100 * fw).toFixed(0)}% x ${(100 * fh).toFixed(0)}% of the ${p.w} x ${p.h} stage, ` +
              `median figure ${(100 * p.medianFigure).toFixed(0)}% of its height`);
  assert.equal(p.behind, 0, "no joint behind the camera");
  assert.ok(p.box.x[0] >= 0 && p.box.x[1] <= p.w && p.box.y[0] >= 0 && p.box.y[1] <= p.h,
            `${label}: the whole take is inside the stage: ${JSON.stringify(p.box)}`);
  assert.ok(Math.max(fw, fh) >= 0.6, `${label}: the take fills ${fw} x ${fh} of the stage`);
  assert.ok(p.medianFigure >= 0.15, `${label}: median figure ${p.medianFigure} of the stage's height`);
  // Orbit, zoom, then reset (key R): back to the same framing.
  const box = await page.locator("#view3d").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 150, box.y + box.height / 2 + 40, { steps: 4 });
  await page.mouse.up();
  await page.mouse.wheel(0, -500);
  assert.notDeepEqual((await projectTake(page)).camera, p.camera, "the camera moved");
  await page.focus("body");
  await page.keyboard.press("r");
  const reset = await projectTake(page);
  for (const key of ["yaw", "pitch", "distance"]) {
    assert.ok(Math.abs(reset.camera[key] - p.camera[key]) <= 1e-9 * Math.max(1, Math.abs(p.camera[key])), key);
  }
  return p;
}

// The bones the page draws (pose.js, as the scene draws them).
const drawnBones = (page, tag) => page.evaluate(async (tag) => {
  const { bones } = await import("motionsim/pose.js");
  const v = window.motionsimViewer;
  return bones(tag === "A" ? v.data.a : v.data.b);
}, tag);

test("a synthetic pair under a still ground root: root not drawn, whole take framed, 30 fps shown", async () => {
  const synth = JSON.parse(runCliOk(["synth", "--out", join(out, "takes"), "--movements", "1", "--takes", "2",
                                     "--frames", "150", "--seed", "11", "--json"]).stdout);
  const [a, b] = synth.takes.map((t, i) => groundedCopy(t.bvh, join(out, `grounded_${i + 1}.bvh`)));
  const file = join(out, "grounded.html");
  runCliOk(["view", a, b, "-o", file]);
  const opened = await openViewer(file);
  const { page } = opened;
  const data = await page.evaluate(() => {
    const { a, b } = window.motionsimViewer.data;
    return { joints: a.joints, staticA: [...a.staticRoots], staticB: [...b.staticRoots], fps: b.fps, label: b.fpsLabel };
  });
  assert.equal(data.joints[0], "Ground");
  assert.deepEqual(data.staticA, [0]);
  assert.deepEqual(data.staticB, [0]);
  for (const tag of ["A", "B"]) {
    const bones = await drawnBones(page, tag);
    assert.equal(bones.length, data.joints.length - 2, "every bone but Ground-Hips");
    assert.ok(bones.every(([parent]) => parent !== 0), "no bone from Ground");
  }
  // The exact rate in the data, rounded on the page.
  assert.equal(data.fps, 1 / 0.0333333);
  assert.equal(data.label, "30");
  assert.match(await page.textContent("#info-a"), /^\d+ frames, 30 fps$/);
  assert.match(await page.textContent("#info-b"), /^\d+ frames, 30 fps$/);
  assert.ok(await countCanvasPixels(page, "#view3d", A_RGB) > 200, "A is drawn");
  assert.ok(await countCanvasPixels(page, "#view3d", B_RGB) > 200, "B is drawn");
  await checkFraming(page, "synthetic, grounded");
  await page.screenshot({ path: join(out, "grounded.png"), fullPage: true });
  assert.deepEqual(opened.errors, []);
  assert.deepEqual(opened.blocked, []);
  await opened.context.close();
});

// No joint map: the resolver reads the Bandai rig's names.
test("a Bandai Namco pair (CC BY-NC 4.0): joint_Root not drawn, framed, 30 fps", async (t) => {
  const dir = join(shared, "bandai-namco", "dataset-2");
  const A = join(dir, "dataset-2_walk_normal_001.bvh"), B = join(dir, "dataset-2_walk_normal_002.bvh");
  if (!existsSync(A) || !existsSync(B)) {
    if (process.env.CI === "true") assert.fail("CI=true but " + dir + " is missing");
    t.skip("the Bandai Namco takes are not in " + dir);
    return;
  }
  const file = join(out, "bandai-walk.html");
  runCliOk(["view", A, B, "-o", file]);
  const opened = await openViewer(file);
  const { page } = opened;
  const data = await page.evaluate(() => {
    const { a, b } = window.motionsimViewer.data;
    return { root: a.joints[0], staticA: [...a.staticRoots], staticB: [...b.staticRoots], fps: b.fps };
  });
  assert.equal(data.root, "joint_Root");
  assert.deepEqual(data.staticA, [0]);
  assert.deepEqual(data.staticB, [0]);
  assert.ok(Math.abs(data.fps - 30) < 1e-4 && data.fps !== 30, "the exact rate stays in the data: " + data.fps);
  for (const tag of ["A", "B"]) assert.ok((await drawnBones(page, tag)).every(([parent]) => parent !== 0));
  assert.match(await page.textContent("#info-b"), /^265 frames, 30 fps$/);
  await checkFraming(page, "Bandai Namco walk pair");
  await page.screenshot({ path: join(out, "bandai-walk.png"), fullPage: true });
  await page.evaluate(() => window.motionsimViewer.setFrame(130));
  await page.screenshot({ path: join(out, "bandai-walk-frame130.png"), fullPage: true });
  assert.deepEqual(opened.errors, []);
  await opened.context.close();
});

test("a BCU pair: nothing hidden, framed, 120 fps", async (t) => {
  const dir = join(shared, "bcu-mocap", "fbx");
  const A = join(dir, "Two_Handed_Pickup_01.fbx"), B = join(dir, "Two_Handed_Pickup_03.fbx");
  if (!existsSync(A) || !existsSync(B)) {
    if (process.env.CI === "true") assert.fail("CI=true but " + dir + " is missing");
    t.skip("the BCU takes are not in " + dir);
    return;
  }
  const file = join(out, "bcu-pickup.html");
  runCliOk(["view", A, B, "-o", file]);
  const opened = await openViewer(file);
  const { page } = opened;
  const hidden = await page.evaluate(() => [...window.motionsimViewer.data.a.staticRoots, ...window.motionsimViewer.data.b.staticRoots]);
  assert.deepEqual(hidden, []);
  assert.match(await page.textContent("#info-b"), /^1202 frames, 120 fps$/);
  await checkFraming(page, "BCU pickup pair");
  await page.screenshot({ path: join(out, "bcu-pickup.png"), fullPage: true });
  assert.deepEqual(opened.errors, []);
  await opened.context.close();
});
