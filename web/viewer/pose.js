// Skeleton pose: joint positions of a clip at a frame, the bones drawn and
// where each clip is placed on the stage.

export function jointPosition(clip, frame, joint) {
  const n = clip.joints.length;
  const at = (frame * n + joint) * 3;
  return [clip.positions[at], clip.positions[at + 1], clip.positions[at + 2]];
}

// Whether joint j is drawn: all but the static roots the library found
// (a ground root that never moves, such as Bandai's joint_Root).
export const drawn = (clip, joint) => !clip.staticRoots.has(joint);

// [parent, child] index pairs of the bones drawn.
export function bones(clip) {
  const out = [];
  clip.parents.forEach((parent, child) => { if (parent >= 0 && drawn(clip, parent)) out.push([parent, child]); });
  return out;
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
// position; side by side, set apart across the direction they travel most
// (`travel`: 0 for X, 2 for Z).
export function placement(a, b, layout) {
  const ra = rootStats(a), rb = rootStats(b);
  const ba = a.bounds, bb = b.bounds;  // of the drawn joints over the whole take
  const offsetA = [-ra.centre[0], 0, -ra.centre[1]];
  const offsetB = [-rb.centre[0], 0, -rb.centre[1]];
  const travelX = Math.max(ra.range.x[1] - ra.range.x[0], rb.range.x[1] - rb.range.x[0]);
  const travelZ = Math.max(ra.range.z[1] - ra.range.z[0], rb.range.z[1] - rb.range.z[0]);
  const travel = travelX >= travelZ ? 0 : 2;
  if (layout === "side") {
    const axis = 2 - travel;  // set apart across the main travel
    const width = (box) => box.max[axis] - box.min[axis];
    const height = Math.max(ba.max[1] - ba.min[1], bb.max[1] - bb.min[1]);
    const gap = (Math.max(width(ba), width(bb)) * 0.5 + height * 0.25);
    offsetA[axis] -= gap;
    offsetB[axis] += gap;
  }
  const floor = Math.min(ba.min[1], bb.min[1]);
  return { a: offsetA, b: offsetB, floor, height: Math.max(ba.max[1], bb.max[1]) - floor, travel };
}
