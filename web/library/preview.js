// A small animated stick figure of a clip (GET /api/clips/{id}/motion: the
// viewer's clip data), drawn on a canvas from the front and in place: the
// root's horizontal travel is taken out of every frame, so a walk across a
// room stays as large in its thumbnail as a wave on the spot. The figure is
// fitted to its in-place bounds over the whole take. Joints the library
// marks as still roots (clip.staticRoots, such as Bandai's joint_Root) are
// not drawn, nor their bones.

function decodeF32(base64) {
  const text = atob(base64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

// The vertical axis: the one along which the drawn joints (still roots left
// out: a ground node at the origin, metres from a figure that walked away,
// would make the walk's axis look tallest) spread most on frame 0.
function upAxis(clip, positions, drawn) {
  const extent = [0, 1, 2].map((c) => {
    let lo = Infinity, hi = -Infinity;
    for (const j of drawn) {
      const v = positions[j * 3 + c];
      lo = Math.min(lo, v); hi = Math.max(hi, v);
    }
    return hi - lo;
  });
  return extent.indexOf(Math.max(...extent));
}

export class Preview {
  constructor(canvas, clip) {
    this.canvas = canvas;
    this.clip = clip;
    this.positions = decodeF32(clip.positions);
    const still = new Set(clip.staticRoots || []);
    this.bones = [];
    clip.parents.forEach((p, j) => { if (p >= 0 && !still.has(p)) this.bones.push([p, j]); });
    this.up = upAxis(clip, this.positions, new Set(this.bones.flat()));
    this.side = this.up === 0 ? 2 : 0;
    this.fit();
    this.frame = 0;
    this.start = performance.now();
  }

  // Joint k's horizontal coordinate at frame f, relative to the root's.
  sideAt(f, k) {
    const joints = this.clip.joints.length;
    const p = this.positions;
    return p[(f * joints + k) * 3 + this.side] - p[(f * joints + this.clip.root) * 3 + this.side];
  }

  fit() {
    const { clip, positions } = this;
    const joints = clip.joints.length;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (let f = 0; f < clip.frames; ++f) {
      for (const bone of this.bones) {
        for (const j of bone) {  // both ends: a bone's parent may be no bone's child
          const x = this.sideAt(f, j), y = positions[(f * joints + j) * 3 + this.up];
          x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
        }
      }
    }
    this.bounds = { x0, x1, y0, y1 };
  }

  draw(now) {
    const { canvas, clip, positions, bounds } = this;
    const joints = clip.joints.length;
    const f = Math.floor(((now - this.start) / 1000) * clip.fps) % clip.frames;
    const ctx = canvas.getContext("2d");
    const w = canvas.width, h = canvas.height, pad = 4;
    const scale = Math.min((w - 2 * pad) / Math.max(bounds.x1 - bounds.x0, 1e-9),
                           (h - 2 * pad) / Math.max(bounds.y1 - bounds.y0, 1e-9));
    const cx = (bounds.x0 + bounds.x1) / 2, cy = (bounds.y0 + bounds.y1) / 2;
    ctx.clearRect(0, 0, w, h);
    ctx.strokeStyle = "#1f6fc5";
    ctx.lineWidth = 2;
    ctx.lineCap = "round";
    ctx.beginPath();
    for (const [p, j] of this.bones) {
      const at = (k) => [w / 2 + (this.sideAt(f, k) - cx) * scale,
                         h / 2 - (positions[(f * joints + k) * 3 + this.up] - cy) * scale];
      const [ax, ay] = at(p), [bx, by] = at(j);
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
    }
    ctx.stroke();
    this.frame = f;
  }
}

// One animation loop for every preview on the page.
const running = new Set();
function tick(now) {
  for (const preview of running) {
    if (!preview.canvas.isConnected) running.delete(preview);
    else preview.draw(now);
  }
  if (running.size > 0) requestAnimationFrame(tick);
}
export function animate(preview) {
  running.add(preview);
  if (running.size === 1) requestAnimationFrame(tick);
}
