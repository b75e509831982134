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

  // Looks at the centre of `box` from far enough to see all of it.
  frame(box) {
    const size = Math.max(box.max[0] - box.min[0], box.max[1] - box.min[1], box.max[2] - box.min[2], 1e-6);
    this.target = [(box.min[0] + box.max[0]) / 2, (box.min[1] + box.max[1]) / 2, (box.min[2] + box.max[2]) / 2];
    this.distance = (0.45 * size) / Math.tan(this.fovY / 2);
    this.near = size * 1e-3;
    this.yaw = 0.6;
    this.pitch = 0.22;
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
