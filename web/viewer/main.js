// The viewer: decodes the page's data, keeps the state (inspectable as
// window.motionsimViewer.state) and redraws the stage and panels from it.
import { decodeViewerData } from "motionsim/decode.js";
import { drawn, jointPosition, placement } from "motionsim/pose.js";
import { OrbitCamera } from "motionsim/camera.js";
import { CLIP_COLOURS, drawScene, gridStep } from "motionsim/scene.js";
import { CostPlot, CurvePlot, formatScore, jointColour, renderScores } from "motionsim/plots.js";
import { Player, bindControls } from "motionsim/controls.js";

const $ = (id) => document.getElementById(id);
const WARP_LABELS = { dtw: "DTW path", utw: "uniform time warping", none: "lock-step" };

const scriptStart = performance.now();

function start() {
  const data = decodeViewerData($("motionsim-data").textContent);
  const decoded = performance.now();
  const { a, b } = data;
  const k = data.jointLabels.length;
  const state = {
    ready: false,
    frame: 0,           // frame of B
    aFrame: 0,          // frame of A shown with it
    frameCount: b.frames,
    fps: b.fps,
    warp: data.alignments[data.initial] ? data.initial : "dtw",
    layout: "side",
    playing: false,
    speed: 1,
    labels: false,
    joints: { A: {}, B: {} },  // measured joints (and root): rig name and global position
    offsets: { A: [0, 0, 0], B: [0, 0, 0] },  // where each clip is drawn on the stage
    loadMs: null,       // performance.now() when the first frame was drawn (ms since navigation)
    timing: null,       // where the load time went
    renders: 0,
  };
  const camera = new OrbitCamera();
  const canvas = $("view3d");
  const curvePlot = new CurvePlot($("curves"));
  const costPlot = new CostPlot($("cost"), data.cost, data.dtw.path);
  const hidden = new Set();
  let stage = null;

  const player = new Player(b.fps, b.frames, (f) => setFrame(f, true));

  function layoutStage() {
    const place = placement(a, b, state.layout);
    state.offsets = { A: place.a, B: place.b };
    const box = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
    for (const [clip, off] of [[a, place.a], [b, place.b]]) {
      const cb = clip.bounds;  // the drawn joints over the whole take (the library's)
      for (let c = 0; c < 3; ++c) {
        box.min[c] = Math.min(box.min[c], cb.min[c] + off[c]);
        box.max[c] = Math.max(box.max[c], cb.max[c] + off[c]);
      }
    }
    const size = Math.max(box.max[0] - box.min[0], box.max[2] - box.min[2], place.height);
    const step = gridStep(size * 1.6);
    const pad = size * 0.35;
    stage = {
      box, height: place.height, travel: place.travel,
      grid: { floor: place.floor, step, min: [box.min[0] - pad, box.min[2] - pad], max: [box.max[0] + pad, box.max[2] + pad] },
    };
  }

  // Both clips' bounds over the whole take, fitted to the stage's shape,
  // seen three-quarter from the side of the main travel (a walk along Z
  // runs across the screen, not into it).
  function frameCamera() {
    camera.frame(stage.box, {
      aspect: canvas.clientWidth / Math.max(1, canvas.clientHeight),
      yaw: stage.travel === 2 ? 0.6 + Math.PI / 2 : 0.6,
      points: stagePoints,
    });
  }

  // Every drawn joint of both clips at every frame, where the stage puts it.
  function stagePoints(callback) {
    for (const [clip, offset] of [[a, state.offsets.A], [b, state.offsets.B]]) {
      const n = clip.joints.length, p = clip.positions;
      for (let f = 0; f < clip.frames; ++f) {
        for (let j = 0; j < n; ++j) {
          if (!drawn(clip, j)) continue;
          const i = (f * n + j) * 3;
          callback([p[i] + offset[0], p[i + 1] + offset[1], p[i + 2] + offset[2]]);
        }
      }
    }
  }

  function updateJoints() {
    for (const [clip, tag, frame] of [[a, "A", state.aFrame], [b, "B", state.frame]]) {
      const joints = {};
      joints.root = { joint: clip.joints[clip.root], position: jointPosition(clip, frame, clip.root) };
      clip.measured.forEach((j, q) => {
        joints[data.jointLabels[q]] = { joint: clip.joints[j], position: jointPosition(clip, frame, j) };
      });
      state.joints[tag] = joints;
    }
  }

  function resizeStage() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    const ctx = canvas.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { ctx, w, h };
  }

  let pending = false;
  function render(now = false) {
    if (!now) {
      if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; render(true); }); }
      return;
    }
    const { ctx, w, h } = resizeStage();
    drawScene(ctx, camera, w, h, {
      clips: [
        { clip: a, frame: state.aFrame, offset: state.offsets.A, colour: CLIP_COLOURS.A, tag: "A" },
        { clip: b, frame: state.frame, offset: state.offsets.B, colour: CLIP_COLOURS.B, tag: "B" },
      ],
      grid: stage.grid, figureHeight: stage.height,
      jointColours: data.jointLabels.map((_, q) => jointColour(q)),
      labels: state.labels ? data.jointLabels : null,
      // Overlaid, one set of labels is enough (B's: the timeline's clip).
      labelled: state.layout === "overlay" ? ["B"] : ["A", "B"],
    });
    const alignment = data.alignments[state.warp];
    curvePlot.draw({ warp: state.warp, distance: alignment.distance, k, frames: b.frames, frame: state.frame, hidden, fpsLabel: b.fpsLabel });
    costPlot.draw({ warp: state.warp, map: alignment.map, frame: state.frame });
    state.renders += 1;
  }

  function updateReadouts() {
    const alignment = data.alignments[state.warp];
    $("frame-b").textContent = state.frame;
    $("frame-a").textContent = state.aFrame;
    $("time").textContent = (state.frame / b.fps).toFixed(3) + " s";
    $("scrubber").value = state.frame;
    $("btn-play").querySelector("path").setAttribute("d", state.playing ? "M3 2h3.5v12H3zM9.5 2H13v12H9.5z" : "M4 2v12l10-6z");
    const legend = $("joint-legend").children;
    for (let q = 0; q < k; ++q) {
      legend[q].querySelector(".value").textContent = alignment.distance[state.frame * k + q].toFixed(3);
    }
    $("overlay-info").textContent =
      "B frame " + state.frame + "  \u2190  A frame " + state.aFrame + "   (" + WARP_LABELS[state.warp] + ")\n" +
      (state.layout === "side" ? "side by side" : "overlaid") + ", each clip centred on its mean root position";
  }

  function setFrame(frame, fromPlayer = false) {
    const f = Math.max(0, Math.min(b.frames - 1, Math.round(Number(frame)) || 0));
    if (!fromPlayer && state.playing) pause();
    state.frame = f;
    state.aFrame = data.alignments[state.warp].map[f];
    updateJoints();
    updateReadouts();
    render();
    return state.frame;
  }

  function setWarp(warp) {
    if (!data.alignments[warp]) throw new Error("unknown alignment " + warp);
    state.warp = warp;
    for (const button of document.querySelectorAll("[data-warp]")) button.classList.toggle("on", button.dataset.warp === warp);
    const alignment = data.alignments[warp];
    $("scores-mode").textContent = "(" + WARP_LABELS[warp] + (warp === "utw" ? ", " + data.utw : "") + ")";
    renderScores($("scores-table"), data.metrics, alignment.scores);
    $("scores-note").textContent = alignment.note +
      (warp === "dtw" ? (alignment.note ? "; " : "") + "DTW total cost " + formatScore(data.dtw.totalCost) : "");
    $("matrix-note").textContent = warp === "dtw" ? "(white: DTW path)" : "(white dashed: DTW path, red: " + WARP_LABELS[warp] + ")";
    setFrame(state.frame, true);
  }

  function setLayout(layout) {
    state.layout = layout === "overlay" ? "overlay" : "side";
    $("btn-layout").textContent = state.layout === "side" ? "Side by side" : "Overlaid";
    $("btn-layout").classList.toggle("on", state.layout === "overlay");
    layoutStage();
    frameCamera();
    updateReadouts();
    render();
  }

  function play() { state.playing = true; player.play(state.frame); updateReadouts(); }
  function pause() { state.playing = false; player.pause(); updateReadouts(); }

  const viewer = {
    state, data, camera, curvePlot, costPlot,
    get stage() { return stage; },  // box (both clips placed, whole take), floor grid, travel axis
    setFrame: (f) => setFrame(f),
    step: (n) => setFrame(state.frame + n),
    setWarp, setLayout, play, pause,
    togglePlay: () => (state.playing ? pause() : play()),
    setSpeed: (s) => {
      state.speed = s;
      $("speed").value = String(s);
      player.setSpeed(s, state.frame);
    },
    toggleLabels: () => { state.labels = !state.labels; $("btn-labels").classList.toggle("on", state.labels); render(); },
    toggleHelp: () => { $("help").hidden = !$("help").hidden; },
    resetCamera: () => { frameCamera(); render(); },
    render: (now) => render(now === true),
  };
  window.motionsimViewer = viewer;

  // Static parts of the page.
  $("name-a").textContent = a.name;
  $("name-b").textContent = b.name;
  // Rounded rates ("30 fps"): the exact ones are in data.a.fps / data.b.fps.
  $("info-a").textContent = a.frames + " frames, " + a.fpsLabel + " fps";
  $("info-b").textContent = b.frames + " frames, " + b.fpsLabel + " fps";
  $("frames-a").textContent = a.frames - 1;
  $("frames-b").textContent = b.frames - 1;
  $("scrubber").max = b.frames - 1;
  const legend = $("joint-legend");
  data.jointLabels.forEach((label, q) => {
    const li = document.createElement("li");
    li.title = "A: " + a.joints[a.measured[q]] + ", B: " + b.joints[b.measured[q]] + " (click to hide)";
    li.innerHTML = `<span class="key" style="background:${jointColour(q)}"></span><span></span><span class="value"></span>`;
    li.children[1].textContent = label;
    li.addEventListener("click", () => {
      if (hidden.has(q)) hidden.delete(q); else hidden.add(q);
      li.classList.toggle("off", hidden.has(q));
      render();
    });
    legend.appendChild(li);
  });
  for (const button of document.querySelectorAll("[data-warp]")) {
    if (!data.alignments[button.dataset.warp]) button.disabled = true;
  }
  bindControls(viewer, {
    canvas, scrubber: $("scrubber"), speed: $("speed"), curves: $("curves"), cost: $("cost"),
    buttons: {
      play: $("btn-play"), first: $("btn-first"), last: $("btn-last"), prev: $("btn-prev"), next: $("btn-next"),
      layout: $("btn-layout"), labels: $("btn-labels"), camera: $("btn-camera"), help: $("btn-help"),
      warps: [...document.querySelectorAll("[data-warp]")],
    },
  });
  layoutStage();
  frameCamera();
  setWarp(state.warp);
  const prepared = performance.now();
  render(true);
  state.ready = true;
  state.loadMs = performance.now();
  const nav = performance.getEntriesByType("navigation")[0];
  state.timing = {
    responseEnd: nav ? nav.responseEnd : null, domInteractive: nav ? nav.domInteractive : null,
    scriptStart, decoded, prepared, drawn: state.loadMs,
  };
}

try {
  start();
} catch (error) {
  console.error("motionsim viewer: " + (error && error.message ? error.message : error));
  document.body.insertAdjacentHTML("afterbegin", "<p style='color:#ff6b6b;padding:8px 14px'>The viewer could not start: " +
    String(error && error.message ? error.message : error).replace(/[<&]/g, (c) => (c === "<" ? "&lt;" : "&amp;")) + "</p>");
}
