// Drawing the panels under the stage: per-joint distance curves with a
// cursor at the current frame, and the DTW cost matrix with the path.

// Colours of the measured joints (also their dots on the stage).
export const JOINT_COLOURS = ["#e6550d", "#fdae6b", "#31a354", "#a1d99b", "#3182bd", "#9ecae1", "#d6616b", "#e7969c",
                              "#8c6d31", "#e7ba52", "#7b4173", "#ce6dbd", "#637939", "#b5cf6b", "#843c39", "#bd9e39"];
export const jointColour = (k) => JOINT_COLOURS[k % JOINT_COLOURS.length];

// Round tick values covering [lo, hi], about `count` of them.
export function niceTicks(lo, hi, count) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / Math.max(1, count);
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  let step = 10 * p;
  for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= raw) { step = m * p; break; }
  const ticks = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) ticks.push(Number(v.toFixed(10)));
  return ticks;
}

const tickLabel = (v) => (Math.abs(v) >= 1000 || Number.isInteger(v) ? String(Math.round(v)) : String(Number(v.toPrecision(3))));

function setupCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h, dpr };
}

const AXIS = "#8d939b", TEXT = "#b9bec5", FONT = "11px 'DejaVu Sans', sans-serif";

export class CurvePlot {
  constructor(canvas) {
    this.canvas = canvas;
    this.cache = null;
    this.margin = { left: 42, right: 10, top: 8, bottom: 30 };
  }

  // Frame of B under a canvas x (CSS pixels), clamped.
  frameAt(x, frames) {
    const w = this.canvas.clientWidth - this.margin.left - this.margin.right;
    const t = (x - this.margin.left) / Math.max(1, w);
    return Math.max(0, Math.min(frames - 1, Math.round(t * (frames - 1))));
  }

  // The curves (redrawn only when what they show changes) and the cursor.
  draw(view) {
    const { ctx, w, h, dpr } = setupCanvas(this.canvas);
    const key = [view.warp, [...view.hidden].join(","), w, h, dpr].join("|");
    if (!this.cache || this.cache.key !== key) this.cache = { key, image: this.render(view, w, h, dpr) };
    ctx.clearRect(0, 0, w, h);
    ctx.drawImage(this.cache.image, 0, 0, w, h);
    const { left, right, top, bottom } = this.margin;
    const pw = w - left - right;
    const x = left + (view.frames > 1 ? (view.frame / (view.frames - 1)) * pw : 0);
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(x, top);
    ctx.lineTo(x, h - bottom);
    ctx.stroke();
  }

  render(view, w, h, dpr) {
    const image = document.createElement("canvas");
    image.width = Math.round(w * dpr);
    image.height = Math.round(h * dpr);
    const ctx = image.getContext("2d");
    ctx.scale(dpr, dpr);
    const { left, right, top, bottom } = this.margin;
    const pw = w - left - right, ph = h - top - bottom;
    const { distance, k, frames, hidden, fpsLabel } = view;
    let peak = 0;
    for (let i = 0; i < distance.length; ++i) if (!hidden.has(i % k) && distance[i] > peak) peak = distance[i];
    const yTicks = niceTicks(0, peak > 0 ? peak : 1, 4);
    const yMax = Math.max(yTicks[yTicks.length - 1], peak, 1e-6);
    const X = (f) => left + (frames > 1 ? (f / (frames - 1)) * pw : 0);
    const Y = (v) => top + ph - (v / yMax) * ph;
    ctx.font = FONT;
    ctx.lineWidth = 1;
    ctx.fillStyle = TEXT;
    ctx.textAlign = "right";
    for (const v of yTicks) {
      ctx.strokeStyle = v === 0 ? AXIS : "rgba(141,147,155,0.22)";
      ctx.beginPath();
      ctx.moveTo(left, Y(v));
      ctx.lineTo(left + pw, Y(v));
      ctx.stroke();
      ctx.fillText(tickLabel(v), left - 5, Y(v) + 4);
    }
    ctx.textAlign = "center";
    const xTicks = niceTicks(0, frames - 1, Math.max(2, Math.floor(pw / 80)));
    for (const f of xTicks) {
      ctx.strokeStyle = AXIS;
      ctx.beginPath();
      ctx.moveTo(X(f), top + ph);
      ctx.lineTo(X(f), top + ph + 4);
      ctx.stroke();
      ctx.fillText(tickLabel(f), X(f), top + ph + 15);
    }
    ctx.fillStyle = "#8d939b";
    ctx.fillText("frame of B (" + fpsLabel + " fps)", left + pw / 2, h - 3);
    ctx.lineJoin = "round";
    for (let q = 0; q < k; ++q) {
      if (hidden.has(q)) continue;
      ctx.strokeStyle = jointColour(q);
      ctx.lineWidth = 1.3;
      ctx.beginPath();
      // At most one vertex per half pixel: the max and min of each column.
      const perPixel = frames / Math.max(1, pw * 2);
      if (perPixel <= 1) {
        for (let f = 0; f < frames; ++f) {
          const x = X(f), y = Y(distance[f * k + q]);
          if (f === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
        }
      } else {
        const columns = Math.ceil(pw * 2);
        for (let c = 0; c < columns; ++c) {
          const f0 = Math.floor((c * frames) / columns), f1 = Math.max(f0 + 1, Math.floor(((c + 1) * frames) / columns));
          let lo = Infinity, hi = -Infinity;
          for (let f = f0; f < f1 && f < frames; ++f) { const v = distance[f * k + q]; lo = Math.min(lo, v); hi = Math.max(hi, v); }
          const x = X(f0);
          if (c === 0) ctx.moveTo(x, Y(lo)); else ctx.lineTo(x, Y(lo));
          ctx.lineTo(x, Y(hi));
        }
      }
      ctx.stroke();
    }
    ctx.strokeStyle = AXIS;
    ctx.beginPath();
    ctx.moveTo(left, top);
    ctx.lineTo(left, top + ph);
    ctx.stroke();
    return image;
  }
}

// A perceptually ordered dark-to-bright map (viridis-like), t in [0, 1].
const STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
export function colourMap(t) {
  const x = Math.min(1, Math.max(0, t)) * (STOPS.length - 1);
  const i = Math.min(STOPS.length - 2, Math.floor(x)), u = x - i;
  return STOPS[i].map((c, n) => Math.round(c + u * (STOPS[i + 1][n] - c)));
}

export class CostPlot {
  constructor(canvas, cost, path) {
    this.canvas = canvas;
    this.cost = cost;
    this.path = path;
    this.margin = { left: 46, right: 58, top: 8, bottom: 30 };
    this.image = document.createElement("canvas");
    this.image.width = cost.cols;
    this.image.height = cost.rows;
    const ctx = this.image.getContext("2d");
    const pixels = ctx.createImageData(cost.cols, cost.rows);
    const lut = new Uint8Array(256 * 3);
    for (let v = 0; v < 256; ++v) lut.set(colourMap(v / 255), 3 * v);
    const out = pixels.data;
    for (let i = 0; i < cost.cells.length; ++i) {
      const v = 3 * cost.cells[i];
      out[4 * i] = lut[v];
      out[4 * i + 1] = lut[v + 1];
      out[4 * i + 2] = lut[v + 2];
      out[4 * i + 3] = 255;
    }
    ctx.putImageData(pixels, 0, 0);
  }

  area(w, h) {
    const { left, right, top, bottom } = this.margin;
    const side = Math.max(40, Math.min(w - left - right, h - top - bottom));
    return { x: left, y: top, w: side, h: side };
  }

  // Frame of B under canvas x, or null outside the matrix.
  frameAt(x, y) {
    const a = this.area(this.canvas.clientWidth, this.canvas.clientHeight);
    if (x < a.x || x > a.x + a.w || y < a.y || y > a.y + a.h) return null;
    const n = this.cost.targetFrames;
    return Math.max(0, Math.min(n - 1, Math.floor(((x - a.x) / a.w) * n)));
  }

  draw(view) {
    const { ctx, w, h } = setupCanvas(this.canvas);
    ctx.clearRect(0, 0, w, h);
    const a = this.area(w, h);
    const m = this.cost.inputFrames, n = this.cost.targetFrames;
    ctx.imageSmoothingEnabled = a.w < this.cost.cols;
    ctx.drawImage(this.image, a.x, a.y, a.w, a.h);
    const X = (j) => a.x + ((j + 0.5) / n) * a.w, Y = (i) => a.y + ((i + 0.5) / m) * a.h;
    // The DTW path, and the current mode's frame map when it is another.
    const drawLine = (points, colour, width, dash) => {
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.setLineDash(dash);
      ctx.beginPath();
      points((i, j, first) => (first ? ctx.moveTo(X(j), Y(i)) : ctx.lineTo(X(j), Y(i))));
      ctx.stroke();
      ctx.setLineDash([]);
    };
    const path = this.path;
    drawLine((to) => { for (let p = 0; p < path.length; p += 2) to(path[p], path[p + 1], p === 0); },
             "rgba(255,255,255,0.95)", view.warp === "dtw" ? 1.8 : 1.1, view.warp === "dtw" ? [] : [4, 3]);
    if (view.warp !== "dtw") {
      drawLine((to) => { for (let j = 0; j < view.map.length; ++j) to(view.map[j], j, j === 0); }, "#ff5d73", 1.8, []);
    }
    const cx = X(view.frame), cy = Y(view.map[view.frame]);
    ctx.strokeStyle = "rgba(255,255,255,0.55)";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(cx, a.y); ctx.lineTo(cx, a.y + a.h);
    ctx.moveTo(a.x, cy); ctx.lineTo(a.x + a.w, cy);
    ctx.stroke();
    ctx.fillStyle = "#ff5d73";
    ctx.strokeStyle = "#fff";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(cx, cy, 4.5, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    // Axes: B's frames across, A's frames down (row i of the matrix is A's frame i).
    ctx.font = FONT;
    ctx.fillStyle = TEXT;
    ctx.strokeStyle = AXIS;
    ctx.textAlign = "center";
    for (const j of niceTicks(0, n - 1, Math.max(2, Math.floor(a.w / 70)))) {
      ctx.beginPath(); ctx.moveTo(X(j), a.y + a.h); ctx.lineTo(X(j), a.y + a.h + 4); ctx.stroke();
      ctx.fillText(tickLabel(j), X(j), a.y + a.h + 15);
    }
    ctx.fillStyle = "#8d939b";
    ctx.fillText("frame of B", a.x + a.w / 2, a.y + a.h + 28);
    ctx.fillStyle = TEXT;
    ctx.textAlign = "right";
    for (const i of niceTicks(0, m - 1, Math.max(2, Math.floor(a.h / 50)))) {
      ctx.beginPath(); ctx.moveTo(a.x - 4, Y(i)); ctx.lineTo(a.x, Y(i)); ctx.stroke();
      ctx.fillText(tickLabel(i), a.x - 6, Y(i) + 4);
    }
    ctx.save();
    ctx.translate(11, a.y + a.h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "center";
    ctx.fillStyle = "#8d939b";
    ctx.fillText("frame of A", 0, 0);
    ctx.restore();
    // Colour bar.
    const bx = a.x + a.w + 12, bw = 10;
    for (let y = 0; y < a.h; ++y) {
      const [r, g, b] = colourMap(1 - y / a.h);
      ctx.fillStyle = "rgb(" + r + "," + g + "," + b + ")";
      ctx.fillRect(bx, a.y + y, bw, 1.5);
    }
    ctx.fillStyle = TEXT;
    ctx.textAlign = "left";
    ctx.fillText(tickLabel(this.cost.max), bx + bw + 3, a.y + 9);
    ctx.fillText(tickLabel(this.cost.min), bx + bw + 3, a.y + a.h);
    ctx.fillStyle = "#8d939b";
    ctx.fillText("cost", bx + bw + 3, a.y + a.h / 2 + 4);
  }
}

const PARAMETERISATIONS = [["euler", "Euler"], ["quaternion", "Quaternion"], ["matrix", "Rotation matrix"],
                           ["displacement", "Displacement"], ["logmap", "Log map"]];
const METHODS = [["pearson", "Pearson"], ["spearman", "Spearman"], ["kendall", "Kendall"]];
const DISTANCES = [["angular", "Angular distance"], ["position", "Position distance"],
                   ["velocity", "Velocity distance"], ["pointcloud", "Point cloud distance"]];

export const formatScore = (v) => (v === null || v === undefined || !Number.isFinite(v) ? "n/a" : Number(v.toPrecision(4)).toString());

// The metrics' scores for one alignment: correlations as a grid
// (parameterisation x method), then the distances.
export function renderScores(element, metrics, scores) {
  const value = (name) => {
    const i = metrics.indexOf(name);
    return i < 0 ? null : scores ? scores[i] : null;
  };
  const has = (name) => metrics.includes(name);
  const cell = (name) => `<td data-metric="${name}" title="${name}">${has(name) ? formatScore(value(name)) : ""}</td>`;
  let html = "<table><thead><tr><th>Correlation <span class='dim'>(1 = identical)</span></th>" +
             METHODS.map(([, label]) => `<th>${label}</th>`).join("") + "</tr></thead><tbody>";
  for (const [p, label] of PARAMETERISATIONS) {
    if (!METHODS.some(([m]) => has(m + "-" + p))) continue;
    html += `<tr><td>${label}</td>` + METHODS.map(([m]) => cell(m + "-" + p)).join("") + "</tr>";
  }
  if (DISTANCES.some(([d]) => has(d))) {
    html += "<tr class='sep'><th>Distance <span class='dim'>(0 = identical)</span></th><th></th><th></th><th></th></tr>";
  }
  for (const [d, label] of DISTANCES) {
    if (has(d)) html += `<tr><td>${label}</td>` + cell(d) + "<td></td><td></td></tr>";
  }
  element.innerHTML = html + "</tbody></table>";
}
