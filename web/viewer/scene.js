// Drawing the 3-D stage on a 2-D canvas: floor grid, both skeletons (bones
// and joints sorted back to front), their floor shadows, and an axis gizmo.

import { bones, drawn, jointPosition } from "motionsim/pose.js";

export const CLIP_COLOURS = { A: "#4ea1ff", B: "#ff9a3c" };

// A round grid step: 1, 2 or 5 times a power of ten, about size / 12.
export function gridStep(size) {
  const raw = Math.max(size, 1e-9) / 12;
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

function drawBackground(ctx, w, h) {
  const g = ctx.createLinearGradient(0, 0, 0, h);
  g.addColorStop(0, "#3a3e45");
  g.addColorStop(1, "#1c1e22");
  ctx.fillStyle = g;
  ctx.fillRect(0, 0, w, h);
}

function drawGrid(ctx, camera, w, h, grid) {
  const { floor, step, min, max } = grid;
  ctx.lineWidth = 1;
  const lines = [];
  const x0 = Math.floor(min[0] / step), x1 = Math.ceil(max[0] / step);
  const z0 = Math.floor(min[1] / step), z1 = Math.ceil(max[1] / step);
  for (let i = x0; i <= x1; ++i) lines.push([[i * step, floor, z0 * step], [i * step, floor, z1 * step], i]);
  for (let k = z0; k <= z1; ++k) lines.push([[x0 * step, floor, k * step], [x1 * step, floor, k * step], k]);
  for (const [p, q, index] of lines) {
    const s = camera.projectSegment(p, q, w, h);
    if (!s) continue;
    ctx.strokeStyle = index === 0 ? "rgba(200,210,225,0.55)" : index % 5 === 0 ? "rgba(190,198,210,0.30)" : "rgba(170,178,190,0.14)";
    ctx.beginPath();
    ctx.moveTo(s[0][0], s[0][1]);
    ctx.lineTo(s[1][0], s[1][1]);
    ctx.stroke();
  }
}

function drawGizmo(ctx, camera, h) {
  const origin = [46, h - 46];
  const axes = [[[1, 0, 0], "#e05555", "X"], [[0, 1, 0], "#5cc45c", "Y"], [[0, 0, 1], "#5b8def", "Z"]];
  ctx.lineWidth = 2;
  ctx.font = "11px 'DejaVu Sans', sans-serif";
  for (const [axis, colour, name] of axes) {
    const x = axis[0] * camera.right[0] + axis[1] * camera.right[1] + axis[2] * camera.right[2];
    const y = axis[0] * camera.up[0] + axis[1] * camera.up[1] + axis[2] * camera.up[2];
    ctx.strokeStyle = colour;
    ctx.fillStyle = colour;
    ctx.beginPath();
    ctx.moveTo(origin[0], origin[1]);
    ctx.lineTo(origin[0] + 26 * x, origin[1] - 26 * y);
    ctx.stroke();
    ctx.fillText(name, origin[0] + 32 * x - 3, origin[1] - 32 * y + 4);
  }
}

// `clips`: [{clip, frame, offset, colour, tag}]; `jointColours`: one colour per
// measured joint (its curve's colour), `labels`: names per measured joint or null.
export function drawScene(ctx, camera, w, h, scene) {
  const { clips, grid, figureHeight, jointColours, labels, labelled } = scene;
  drawBackground(ctx, w, h);
  drawGrid(ctx, camera, w, h, grid);
  const f = h / 2 / Math.tan(camera.fovY / 2);
  const items = [];
  const shadows = [];
  for (const item of clips) {
    const { clip, frame, offset, colour } = item;
    const world = clip.joints.map((_, j) => {
      const p = jointPosition(clip, frame, j);
      return [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]];
    });
    const screen = world.map((p) => camera.project(p, w, h));
    const measuredIndex = new Map(clip.measured.map((j, k) => [j, k]));
    for (const [parent, child] of bones(clip)) {
      const s = camera.projectSegment(world[parent], world[child], w, h);
      if (!s) continue;
      const depth = (s[0][2] + s[1][2]) / 2;
      items.push({ depth, kind: "bone", s, colour, width: Math.max(1.5, (f * figureHeight * 0.016) / depth) });
      const g0 = camera.projectSegment([world[parent][0], grid.floor, world[parent][2]],
                                       [world[child][0], grid.floor, world[child][2]], w, h);
      if (g0) shadows.push({ s: g0, width: Math.max(1.5, (f * figureHeight * 0.02) / depth) });
    }
    let top = null;
    world.forEach((p, j) => {
      const s = screen[j];
      if (!s || !drawn(clip, j)) return;
      if (!top || s[1] < top[1]) top = s;
      const k = measuredIndex.get(j);
      const measured = k !== undefined;
      const r = Math.max(measured ? 3.5 : 1.8, (f * figureHeight * (measured ? 0.02 : 0.009)) / s[2]);
      items.push({ depth: s[2] - 1e-6, kind: "joint", s, r, colour, fill: measured ? jointColours[k] : colour,
                   measured, label: measured && labels && (!labelled || labelled.includes(item.tag)) ? labels[k] : null });
    });
    if (top) items.push({ depth: top[2], kind: "tag", s: top, colour, text: item.tag });
  }
  ctx.lineCap = "round";
  ctx.strokeStyle = "rgba(0,0,0,0.22)";
  for (const sh of shadows) {
    ctx.lineWidth = sh.width;
    ctx.beginPath();
    ctx.moveTo(sh.s[0][0], sh.s[0][1]);
    ctx.lineTo(sh.s[1][0], sh.s[1][1]);
    ctx.stroke();
  }
  items.sort((p, q) => q.depth - p.depth);
  ctx.font = "12px 'DejaVu Sans', sans-serif";
  for (const it of items) {
    if (it.kind === "bone") {
      ctx.strokeStyle = it.colour;
      ctx.lineWidth = it.width;
      ctx.beginPath();
      ctx.moveTo(it.s[0][0], it.s[0][1]);
      ctx.lineTo(it.s[1][0], it.s[1][1]);
      ctx.stroke();
    } else if (it.kind === "joint") {
      ctx.beginPath();
      ctx.arc(it.s[0], it.s[1], it.r, 0, 2 * Math.PI);
      ctx.fillStyle = it.fill;
      ctx.fill();
      if (it.measured) {
        ctx.lineWidth = Math.max(1.5, it.r * 0.35);
        ctx.strokeStyle = "#ffffff";
        ctx.stroke();
      }
      if (it.label) {
        ctx.fillStyle = "rgba(15,16,18,0.75)";
        const tw = ctx.measureText(it.label).width;
        ctx.fillRect(it.s[0] + it.r + 3, it.s[1] - 8, tw + 6, 15);
        ctx.fillStyle = "#f0f2f5";
        ctx.fillText(it.label, it.s[0] + it.r + 6, it.s[1] + 4);
      }
    } else {
      ctx.fillStyle = it.colour;
      ctx.font = "bold 14px 'DejaVu Sans', sans-serif";
      ctx.fillText(it.text, it.s[0] - 5, it.s[1] - 14);
      ctx.font = "12px 'DejaVu Sans', sans-serif";
    }
  }
  drawGizmo(ctx, camera, h);
}
