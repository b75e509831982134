// Shared by the browser tests: the motionsim CLI, CSV files, and pages opened
// in headless Chromium with the network blocked and console errors recorded.
import { spawnSync } from "node:child_process";
import { mkdirSync, readFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { pathToFileURL } from "node:url";

export const chromiumPath = () => process.env.MOTIONSIM_CHROMIUM || "/usr/bin/chromium";
export const cliPath = () => {
  if (!process.env.MOTIONSIM_CLI) throw new Error("MOTIONSIM_CLI is not set (run the tests through CTest)");
  return process.env.MOTIONSIM_CLI;
};
export const sourceDir = () => process.env.MOTIONSIM_SOURCE_DIR;

// Artefacts (pages, screenshots) go to the build dir, kept after the run.
export function artefactDir(name) {
  const dir = join(process.env.MOTIONSIM_ARTEFACTS || join(tmpdir(), "motionsim-browser"), name);
  mkdirSync(dir, { recursive: true });
  return dir;
}

export function runCli(args) {
  const r = spawnSync(cliPath(), args, { encoding: "utf8", maxBuffer: 1 << 28 });
  if (r.error) throw r.error;
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

export function runCliOk(args) {
  const r = runCli(args);
  if (r.code !== 0) throw new Error("motionsim " + args.join(" ") + " exited " + r.code + ": " + r.stderr);
  return r;
}

// A CSV with a header: { header: [...], rows: [[...numbers or strings]] }.
export function readCsv(path) {
  const lines = readFileSync(path, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  const rows = lines.slice(1).map((line) => line.split(",").map((v) => (v === "" || isNaN(Number(v)) ? v : Number(v))));
  return { header, rows };
}

export async function launch() {
  const { chromium } = await import("playwright-core");
  // playwright-core gives every launch a fresh, temporary --user-data-dir.
  const args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync"];
  const browser = await chromium.launch({ executablePath: chromiumPath(), args, headless: true });
  return browser;
}

// Opens `file` in a fresh context whose every request other than file: (and
// data: URLs, which never reach the network) is aborted and recorded.
export async function openPage(browser, file, { width = 1440, height = 1000 } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const blocked = [];
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith("file:") || url.startsWith("data:")) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  const page = await context.newPage();
  const errors = [];
  page.on("console", (message) => { if (message.type() === "error") errors.push("console: " + message.text()); });
  page.on("pageerror", (error) => errors.push("page error: " + error.message));
  page.on("requestfailed", (request) => {
    const url = request.url();
    if (!blocked.includes(url)) errors.push("request failed: " + url);
  });
  await page.goto(pathToFileURL(file).href, { waitUntil: "load" });
  return { context, page, errors, blocked };
}

// Pixels of the 3-D canvas near a colour (per channel within `tolerance`).
export async function countCanvasPixels(page, selector, rgb, tolerance = 40) {
  return page.evaluate(({ selector, rgb, tolerance }) => {
    const canvas = document.querySelector(selector);
    const data = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
    let count = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - rgb[0]) <= tolerance && Math.abs(data[i + 1] - rgb[1]) <= tolerance &&
          Math.abs(data[i + 2] - rgb[2]) <= tolerance) ++count;
    }
    return count;
  }, { selector, rgb, tolerance });
}

// For each target frame, the first input frame on the path (align --path CSV:
// target_frame,input_frame in path order).
export function firstInputFrames(pathCsv, targetFrames) {
  const { header, rows } = readCsv(pathCsv);
  if (header.join(",") !== "target_frame,input_frame") throw new Error("unexpected path header " + header);
  const first = new Array(targetFrames).fill(-1);
  for (const [target, input] of rows) if (first[target] === -1) first[target] = input;
  return first;
}

export const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

