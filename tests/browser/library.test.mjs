// The library page of `motionsim serve` in a real browser (headless
// Chromium; every request other than to the server is blocked and
// recorded): it lists the clips, filters them by name and by the labels in
// their names, searches by clicking a clip (and by keyboard) and by dropping
// a file, shows the results `motionsim search --json` gives with animated
// previews, keeps the search in its URL (a bookmark re-runs it), and opens a
// result in the viewer aligned to the query. Screenshots go to
// build/browser-artefacts/library/.
import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import { basename, join } from "node:path";
import { artefactDir, cliPath, launch, runCliOk } from "./support.mjs";

const out = artefactDir("library");
let browser, server, origin, index, takes;

function startServer(indexPath) {
  return new Promise((resolve, reject) => {
    const child = spawn(cliPath(), ["serve", indexPath, "--port", "0"], { stdio: ["ignore", "pipe", "pipe"] });
    let text = "";
    const timer = setTimeout(() => reject(new Error("motionsim serve printed no URL: " + text)), 20000);
    child.stdout.on("data", (chunk) => {
      text += chunk;
      const match = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(text);
      if (match) { clearTimeout(timer); resolve({ child, origin: "http://127.0.0.1:" + match[1] }); }
    });
    child.on("exit", (code) => reject(new Error("motionsim serve exited " + code)));
  });
}

before(async () => {
  const synth = JSON.parse(runCliOk(["synth", "--out", join(out, "takes"), "--movements", "4", "--takes", "3",
                                     "--frames", "120", "--seed", "3", "--json"]).stdout);
  takes = synth.takes.map((t) => t.bvh).sort();
  index = join(out, "library.msidx");
  runCliOk(["index", "build", join(out, "takes"), "-o", index]);
  ({ child: server, origin } = await startServer(index));
  browser = await launch();
});
after(async () => {
  if (browser) await browser.close();
  if (server) server.kill("SIGTERM");
});

async function openLibrary(path = "/", { width = 1280, height = 800 } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const blocked = [];
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith(origin + "/") || url.startsWith("data:") || url.startsWith("blob:")) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  const errors = [];
  context.on("page", (p) => {
    p.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
    p.on("pageerror", (e) => errors.push("page error: " + e.message));
  });
  const page = await context.newPage();
  await page.goto(origin + path, { waitUntil: "load" });
  await page.waitForFunction(() => document.querySelectorAll("#clips tbody tr").length > 0, null, { timeout: 20000 });
  return { context, page, errors, blocked };
}

const clipNames = (page) => page.$$eval("#clips tbody tr td:first-child", (cells) => cells.map((c) => c.textContent));
const resultRows = (page) => page.$$eval("#results tbody tr", (rows) => rows.map((r) => {
  const cells = [...r.cells].map((c) => c.textContent);
  return { rank: Number(cells[0]), clip: cells[1], distance: Number(cells[2]) };
}));
async function waitForResults(page, count) {
  await page.waitForFunction((n) => !document.getElementById("results").hidden &&
    document.querySelectorAll("#results tbody tr").length === n, count, { timeout: 30000 });
}

// The CLI's search of the same query: the page shows its ranks, clips and
// distances (to the 4 significant digits it prints).
function checkAgainstCli(rows, query, flags) {
  const cli = JSON.parse(runCliOk(["search", query, "--index", index, ...flags, "--json"]).stdout);
  assert.equal(rows.length, cli.results.length);
  rows.forEach((row, i) => {
    const expected = cli.results[i];
    assert.equal(row.rank, expected.rank);
    assert.equal(row.clip, expected.clip);
    assert.ok(Math.abs(row.distance - expected.distance) <= 5e-4 * Math.max(Math.abs(expected.distance), 1e-12) + 1e-15,
              `rank ${row.rank}: page ${row.distance}, cli ${expected.distance}`);
  });
}

// The rows a preview canvas draws on: the figure's height as a fraction of
// the canvas (in place, so a take that travels stays as tall as one on the spot).
const drawnHeight = (page, row) => page.evaluate((r) => {
  const canvas = document.querySelectorAll("#results tbody tr")[r].querySelector("canvas");
  const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  let top = canvas.height, bottom = -1;
  for (let y = 0; y < canvas.height; ++y) {
    for (let x = 0; x < canvas.width; ++x) {
      if (data[(y * canvas.width + x) * 4 + 3] > 0) { top = Math.min(top, y); bottom = y; }
    }
  }
  return bottom < 0 ? 0 : (bottom - top + 1) / canvas.height;
}, row);

// Pixels of a preview canvas that are not its background.
const drawnPixels = (page, row) => page.evaluate((r) => {
  const canvas = document.querySelectorAll("#results tbody tr")[r].querySelector("canvas");
  const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
  let n = 0;
  for (let i = 3; i < data.length; i += 4) if (data[i] > 0) ++n;
  return n;
}, row);

test("a preview draws a travelling take in place and leaves out a still ground root", async () => {
  const { context, page, errors } = await openLibrary();
  // A two-joint figure (hips over a foot, 1 m tall) walking 10 m along x, 5 m
  // away in z from a ground root that stays at the origin (as a Bandai take
  // walks away from its joint_Root): drawn from the whole take's bounds it
  // would be a sliver, and with the root counted the 5 m would look like
  // the vertical; in place it fills the canvas, and no bone joins it to the
  // still root.
  const result = await page.evaluate(async () => {
    const { Preview } = await import("/library/preview.js");
    const frames = 50;
    const joints = 3;  // 0: still ground root, 1: hips, 2: foot
    const positions = new Float32Array(frames * joints * 3);
    for (let f = 0; f < frames; ++f) {
      const x = (10 * f) / (frames - 1);
      positions.set([0, 0, 0, x, 1, 5, x + 0.1 * Math.sin(f), 0, 5], f * joints * 3);
    }
    const bytes = new Uint8Array(positions.buffer);
    let text = "";
    for (const b of bytes) text += String.fromCharCode(b);
    const clip = { joints: ["joint_Root", "Hips", "Foot"], parents: [-1, 0, 1], root: 1,
                   staticRoots: [0], frames, fps: 30, positions: btoa(text) };
    const canvas = document.createElement("canvas");
    canvas.width = 96; canvas.height = 72;
    const preview = new Preview(canvas, clip);
    preview.draw(preview.start);
    const data = canvas.getContext("2d").getImageData(0, 0, 96, 72).data;
    let top = 72, bottom = -1, left = 96, right = -1;
    for (let y = 0; y < 72; ++y) for (let x = 0; x < 96; ++x) {
      if (data[(y * 96 + x) * 4 + 3] > 0) {
        top = Math.min(top, y); bottom = y; left = Math.min(left, x); right = Math.max(right, x);
      }
    }
    return { bones: preview.bones, height: (bottom - top + 1) / 72, left, right };
  });
  assert.deepEqual(result.bones, [[1, 2]], "only the hips-foot bone is drawn");
  assert.ok(result.height > 0.8, `the walking figure fills its canvas height: ${JSON.stringify(result)}`);
  assert.ok(result.left > 10 && result.right < 86, `and stays near the middle: ${result.left}-${result.right}`);
  assert.deepEqual(errors, []);
  await context.close();
});

test("lists and filters the library by name and by the labels in the names", async () => {
  const { context, page, errors, blocked } = await openLibrary();
  const names = await clipNames(page);
  assert.deepEqual(names, takes.map((t) => basename(t, ".bvh")));
  assert.match(await page.textContent("#library-summary"), /^12 clips/);
  await page.screenshot({ path: join(out, "library-laptop.png"), fullPage: true });
  await page.fill("#filter-name", "jog");
  assert.deepEqual(await clipNames(page), names.filter((n) => n.toLowerCase().includes("jog")));
  assert.match(page.url(), /[?&]q=jog/);
  await page.fill("#filter-name", "");
  // Names are MOVEMENT_NN: a filter per field with few values.
  await page.selectOption("select[name=label2]", "02");
  assert.deepEqual(await clipNames(page), names.filter((n) => n.endsWith("_02")));
  await page.selectOption("select[name=label2]", "");
  assert.deepEqual(errors, []);
  assert.deepEqual(blocked, []);
  await context.close();
});

test("clicking a clip searches with it, as motionsim search does; previews move; the URL holds the search", async () => {
  const { context, page, errors, blocked } = await openLibrary();
  await page.click("#clips tbody tr:nth-child(5)");
  await waitForResults(page, 10);
  const rows = await resultRows(page);
  checkAgainstCli(rows, takes[4], ["-k", "10"]);
  assert.ok(!rows.some((r) => r.clip === basename(takes[4], ".bvh")), "the query clip itself is left out");
  assert.match(page.url(), /[?&]clip=4(&|$)/);
  // The previews draw and animate (frame 0 and a later frame differ).
  await page.waitForFunction(() => document.querySelectorAll("#results canvas").length === 10);
  await page.waitForTimeout(400);
  const first = await page.evaluate(() => document.querySelector("#results canvas").toDataURL());
  assert.ok(await drawnPixels(page, 0) > 50, "the first preview draws a figure");
  // At any one frame a figure may crouch or leap below its whole-take
  // bounds; most stand near their full height.
  await page.waitForFunction(() => [...document.querySelectorAll("#results canvas")].every((c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    for (let i = 3; i < d.length; i += 4) if (d[i] > 0) return true;
    return false;
  }));
  const heights = [];
  for (let r = 0; r < 10; ++r) heights.push(await drawnHeight(page, r));
  heights.sort((a, b) => a - b);
  assert.ok(heights[0] > 0.3, `every preview fills a third of its canvas: ${heights}`);
  assert.ok(heights[5] > 0.6, `the median preview fills most of its canvas: ${heights}`);
  await page.waitForTimeout(300);
  const later = await page.evaluate(() => document.querySelector("#results canvas").toDataURL());
  assert.notEqual(first, later, "the preview is animated");
  await page.screenshot({ path: join(out, "search-by-clip.png"), fullPage: true });

  // Options: position, k = 3, rerank; the URL follows.
  await page.fill("input[name=k]", "3");
  await page.selectOption("select[name=by]", "position");
  await page.selectOption("select[name=rerank]", "kendall-displacement");
  await page.click("#search-button");
  await page.waitForFunction(() => document.querySelectorAll("#results tbody tr").length === 3);
  await page.waitForFunction(() => /rerank=kendall-displacement/.test(location.search));
  const reranked = await resultRows(page);
  const cli = JSON.parse(runCliOk(["search", takes[4], "--index", index, "-k", "3", "--by", "position",
                                   "--rerank", "kendall-displacement", "--json"]).stdout);
  assert.deepEqual(reranked.map((r) => r.clip), cli.results.map((r) => r.clip));
  const bookmark = new URL(page.url());
  assert.equal(bookmark.searchParams.get("k"), "3");
  assert.equal(bookmark.searchParams.get("by"), "position");
  await context.close();

  // The bookmark, opened afresh, runs the same search.
  const again = await openLibrary(bookmark.pathname + bookmark.search);
  await again.page.waitForFunction(() => document.querySelectorAll("#results tbody tr").length === 3, null, { timeout: 30000 });
  assert.deepEqual((await resultRows(again.page)).map((r) => r.clip), cli.results.map((r) => r.clip));
  assert.equal(await again.page.inputValue("input[name=k]"), "3");
  assert.deepEqual(again.errors, []);
  assert.deepEqual(again.blocked, []);
  await again.context.close();
  assert.deepEqual(errors, []);
  assert.deepEqual(blocked, []);
});

test("the keyboard reaches the clips and searches", async () => {
  const { context, page, errors } = await openLibrary();
  await page.focus("#filter-name");
  let focused = "";
  for (let i = 0; i < 10 && focused !== "TR"; ++i) {
    await page.keyboard.press("Tab");
    focused = await page.evaluate(() => document.activeElement.tagName);
  }
  assert.equal(focused, "TR", "Tab reaches the clip rows");
  await page.keyboard.press("ArrowDown");
  await page.keyboard.press("Enter");
  await waitForResults(page, 10);
  checkAgainstCli(await resultRows(page), takes[1], ["-k", "10"]);
  assert.deepEqual(errors, []);
  await context.close();
});

test("dropping a file searches with it (the file's own clip first) and opens the aligned viewer", async () => {
  const { context, page, errors, blocked } = await openLibrary("/", { width: 1024, height: 768 });
  const bytes = [...readFileSync(takes[7])];
  await page.evaluate(({ bytes, name }) => {
    const file = new File([new Uint8Array(bytes)], name, { type: "application/octet-stream" });
    const transfer = new DataTransfer();
    transfer.items.add(file);
    const zone = document.getElementById("drop-zone");
    zone.dispatchEvent(new DragEvent("dragover", { dataTransfer: transfer, bubbles: true, cancelable: true }));
    zone.dispatchEvent(new DragEvent("drop", { dataTransfer: transfer, bubbles: true, cancelable: true }));
  }, { bytes, name: basename(takes[7]) });
  await waitForResults(page, 10);
  const rows = await resultRows(page);
  checkAgainstCli(rows, takes[7], ["-k", "10", "--include-self"]);
  assert.equal(rows[0].clip, basename(takes[7], ".bvh"));
  assert.equal(rows[0].distance, 0);
  assert.match(await page.textContent("#query-name"), /uploaded/);
  await page.screenshot({ path: join(out, "search-by-drop.png"), fullPage: true });
  // Open rank 2 in the viewer: the file is posted again, the page opens in a tab.
  const [viewer] = await Promise.all([context.waitForEvent("page"),
                                      page.click("#results tbody tr:nth-child(2) button.open")]);
  await viewer.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready, null, { timeout: 30000 });
  const title = await viewer.title();
  assert.ok(title.includes(rows[1].clip) && title.includes(basename(takes[7])), title);
  await viewer.screenshot({ path: join(out, "viewer-from-drop.png") });
  assert.deepEqual(errors, []);
  assert.deepEqual(blocked, []);
  await context.close();
});

test("a result of a clip search opens in the viewer aligned onto the query, as motionsim view shows it", async () => {
  const { context, page, errors, blocked } = await openLibrary("/?clip=2&band=0.3");
  await waitForResults(page, 10);
  const rows = await resultRows(page);
  const [viewer] = await Promise.all([context.waitForEvent("page"), page.click("#results tbody tr:nth-child(1) a.open")]);
  await viewer.waitForFunction(() => window.motionsimViewer && window.motionsimViewer.state.ready, null, { timeout: 30000 });
  assert.match(viewer.url(), /\/view\?clip=\d+&query=2&band=0.3/);
  // The viewer's DTW map is the one `motionsim view RESULT QUERY --band 0.3` writes.
  const result = takes.find((t) => basename(t, ".bvh") === rows[0].clip);
  const file = join(out, "cli-view.html");
  runCliOk(["view", result, takes[2], "--band", "0.3", "-o", file]);
  const cliData = /<script type="application\/json" id="motionsim-data">([\s\S]*?)<\/script>/.exec(readFileSync(file, "utf8"))[1];
  const served = await viewer.evaluate(() => document.getElementById("motionsim-data").textContent);
  assert.deepEqual(JSON.parse(served).alignments, JSON.parse(cliData).alignments);
  await viewer.waitForTimeout(300);
  await viewer.screenshot({ path: join(out, "viewer-from-clip.png") });
  assert.deepEqual(errors, []);
  assert.deepEqual(blocked, []);
  await context.close();
});

test("errors from the server are shown, not thrown", async () => {
  const { context, page, errors } = await openLibrary("/?clip=1&band=-1");
  await page.waitForFunction(() => document.getElementById("status").classList.contains("error"), null, { timeout: 20000 });
  assert.match(await page.textContent("#status"), /band must be a positive/);
  assert.equal(await page.isHidden("#results"), true);
  // The 400 response is logged by the browser as a failed resource; nothing else.
  assert.ok(errors.every((e) => /status of 400/.test(e)), errors.join("\n"));
  await context.close();
});
