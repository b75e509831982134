// An orbit camera (Y up) and its perspective projection onto a canvas.

const sub = (p, q) => [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
const dot = (p, q) => p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
const cross = (p, q) => [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]];
const normalise = (p) => { const l = Math.hypot(p[0], p[1], p[2]) || 1; return [p[0] / l, p[1] / l, p[2] / l]; };

export class OrbitCamera {
  constructor() {
    this.target = [0, 0, 0];
    this.yaw = 0.6;      // about Y, radians; 0 looks along -Z
    this.pitch = 0.25;   // above the horizon, radians
    this.distance = 500;
    this.fovY = (40 * Math.PI) / 180;
    this.near = 1e-3;
    this.update();
  }

  // Frames `box` (both clips over the whole take) from a three-quarter view
  // (`yaw`, slightly above): from the nearest distance at which every one
  // of `points` (each(callback) calls back with [x, y, z]; default: the
  // box's corners) projects inside `fill` of a canvas `aspect` (width /
  // height) wide, with the target moved so that they are centred. So the
  // motion fills the view along its tighter side, whatever the canvas's shape.
  frame(box, { aspect = 1, yaw = 0.6, fill = 0.9, points = null } = {}) {
    const size = Math.max(box.max[0] - box.min[0], box.max[1] - box.min[1], box.max[2] - box.min[2], 1e-6);
    const each = points || ((callback) => {
      for (let i = 0; i < 8; ++i) callback([0, 1, 2].map((c) => ((i >> c) & 1 ? box.max[c] : box.min[c])));
    });
    this.target = [(box.min[0] + box.max[0]) / 2, (box.min[1] + box.max[1]) / 2, (box.min[2] + box.max[2]) / 2];
    this.near = size * 1e-3;
    this.yaw = yaw;
    this.pitch = 0.22;
    this.distance = 1;
    this.update();  // the view's axes depend on yaw and pitch only
    const ty = Math.tan(this.fovY / 2) * fill, tx = ty * Math.max(aspect, 1e-3);
    // A point at (x, y) across the view and z along it from the target
    // projects inside when |x| <= tx (D + z) and |y| <= ty (D + z), for the
    // eye at distance D: D >= |x| / tx - z and D >= |y| / ty - z.
    const fit = () => {
      let distance = 0;
      each((p) => {
        const d = sub(p, this.target);
        const x = dot(d, this.right), y = dot(d, this.up), z = dot(d, this.forward);
        distance = Math.max(distance, Math.abs(x) / tx - z, Math.abs(y) / ty - z, this.near * 10 - z);
      });
      return distance;
    };
    for (let pass = 0; pass < 2; ++pass) {
      // Centre the projections: move the target in the view plane by the
      // middle of their extent (exact at the target's depth), then refit.
      const distance = fit();
      const lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
      each((p) => {
        const d = sub(p, this.target);
        const depth = distance + dot(d, this.forward);
        const u = dot(d, this.right) / depth, v = dot(d, this.up) / depth;
        lo[0] = Math.min(lo[0], u); hi[0] = Math.max(hi[0], u);
        lo[1] = Math.min(lo[1], v); hi[1] = Math.max(hi[1], v);
      });
      if (!(lo[0] <= hi[0])) break;  // no points
      const du = ((lo[0] + hi[0]) / 2) * distance, dv = ((lo[1] + hi[1]) / 2) * distance;
      for (let c = 0; c < 3; ++c) this.target[c] += du * this.right[c] + dv * this.up[c];
    }
    this.distance = fit();
    this.update();
  }

  orbit(dx, dy) {
    this.yaw -= dx * 0.008;
    this.pitch = Math.min(1.5, Math.max(-1.2, this.pitch + dy * 0.008));
    this.update();
  }

  // Moves the target in the view plane by pixels of a canvas `height` high.
  pan(dx, dy, height) {
    const scale = (2 * this.distance * Math.tan(this.fovY / 2)) / height;
    for (let c = 0; c < 3; ++c) this.target[c] += (-dx * this.right[c] + dy * this.up[c]) * scale;
    this.update();
  }

  zoom(factor) {
    this.distance = Math.min(1e7, Math.max(this.near * 10, this.distance * factor));
    this.update();
  }

  update() {
    const cp = Math.cos(this.pitch);
    const back = [cp * Math.sin(this.yaw), Math.sin(this.pitch), cp * Math.cos(this.yaw)];
    this.eye = [0, 1, 2].map((c) => this.target[c] + back[c] * this.distance);
    this.forward = normalise(sub(this.target, this.eye));
    this.right = normalise(cross(this.forward, [0, 1, 0]));
    this.up = cross(this.right, this.forward);
  }

  // Camera-space point: [right, up, depth along the view].
  toView(p) {
    const d = sub(p, this.eye);
    return [dot(d, this.right), dot(d, this.up), dot(d, this.forward)];
  }

  // View-space point to canvas pixels [x, y, depth], or null behind the near plane.
  projectView(v, width, height) {
    if (v[2] <= this.near) return null;
    const f = height / 2 / Math.tan(this.fovY / 2);
    return [width / 2 + (f * v[0]) / v[2], height / 2 - (f * v[1]) / v[2], v[2]];
  }

  project(p, width, height) { return this.projectView(this.toView(p), width, height); }

  // A segment clipped to the near plane, in pixels, or null when all behind.
  projectSegment(p, q, width, height) {
    let u = this.toView(p), v = this.toView(q);
    const near = this.near * 2;
    if (u[2] < near && v[2] < near) return null;
    if (u[2] < near || v[2] < near) {
      const t = (near - u[2]) / (v[2] - u[2]);
      const hit = [0, 1, 2].map((c) => u[c] + t * (v[c] - u[c]));
      if (u[2] < near) u = hit; else v = hit;
    }
    return [this.projectView(u, width, height), this.projectView(v, width, height)];
  }
}
