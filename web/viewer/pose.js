// Skeleton pose: joint positions of a clip at a frame, bones, bounds and
// where each clip is placed on the stage.

export function jointPosition(clip, frame, joint) {
  const n = clip.joints.length;
  const at = (frame * n + joint) * 3;
  return [clip.positions[at], clip.positions[at + 1], clip.positions[at + 2]];
}

// [parent, child] index pairs.
export function bones(clip) {
  const out = [];
  clip.parents.forEach((parent, child) => { if (parent >= 0) out.push([parent, child]); });
  return out;
}

// Axis-aligned bounds over every frame and joint.
export function clipBounds(clip) {
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  const p = clip.positions;
  for (let i = 0; i < p.length; i += 3) {
    for (let c = 0; c < 3; ++c) {
      const v = p[i + c];
      if (v < min[c]) min[c] = v;
      if (v > max[c]) max[c] = v;
    }
  }
  return { min, max };
}

// Mean root position on the floor (x, z) and the root's travel range.
function rootStats(clip) {
  let sx = 0, sz = 0;
  const range = { x: [Infinity, -Infinity], z: [Infinity, -Infinity] };
  for (let f = 0; f < clip.frames; ++f) {
    const [x, , z] = jointPosition(clip, f, clip.root);
    sx += x; sz += z;
    range.x = [Math.min(range.x[0], x), Math.max(range.x[1], x)];
    range.z = [Math.min(range.z[0], z), Math.max(range.z[1], z)];
  }
  return { centre: [sx / clip.frames, sz / clip.frames], range };
}

// Stage offsets [x, y, z] for A and B: each clip centred on its mean root
// position; side by side, set apart across the direction they travel most.
export function placement(a, b, layout) {
  const ra = rootStats(a), rb = rootStats(b);
  const ba = clipBounds(a), bb = clipBounds(b);
  const offsetA = [-ra.centre[0], 0, -ra.centre[1]];
  const offsetB = [-rb.centre[0], 0, -rb.centre[1]];
  if (layout === "side") {
    const travelX = Math.max(ra.range.x[1] - ra.range.x[0], rb.range.x[1] - rb.range.x[0]);
    const travelZ = Math.max(ra.range.z[1] - ra.range.z[0], rb.range.z[1] - rb.range.z[0]);
    const axis = travelX > travelZ ? 2 : 0;  // set apart across the main travel
    const width = (box) => box.max[axis] - box.min[axis];
    const height = Math.max(ba.max[1] - ba.min[1], bb.max[1] - bb.min[1]);
    const gap = (Math.max(width(ba), width(bb)) * 0.5 + height * 0.25);
    offsetA[axis] -= gap;
    offsetB[axis] += gap;
  }
  const floor = Math.min(ba.min[1], bb.min[1]);
  return { a: offsetA, b: offsetB, floor, height: Math.max(ba.max[1], bb.max[1]) - floor };
}
