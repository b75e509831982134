// Data decoding: the JSON block written by motionsim (docs/viewer.md) into
// typed arrays. Numbers arrive as base64 of little-endian 32-bit values.

function bytesOf(base64) {
  if (typeof Uint8Array.fromBase64 === "function") return Uint8Array.fromBase64(base64);
  const text = atob(base64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return bytes;
}

function littleEndian() {
  return new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;
}

function words(base64, Type) {
  const bytes = bytesOf(base64);
  if (bytes.length % 4 !== 0) throw new Error("viewer data: array of " + bytes.length + " bytes is not 32-bit");
  if (!littleEndian()) {
    for (let i = 0; i < bytes.length; i += 4) {
      [bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]] = [bytes[i + 3], bytes[i + 2], bytes[i + 1], bytes[i]];
    }
  }
  return new Type(bytes.buffer);
}

export const decodeF32 = (base64) => words(base64, Float32Array);
export const decodeI32 = (base64) => words(base64, Int32Array);
export const decodeU8 = (base64) => bytesOf(base64);

function decodeClip(raw, label) {
  const joints = raw.joints.length;
  const positions = decodeF32(raw.positions);
  if (positions.length !== raw.frames * joints * 3) {
    throw new Error("viewer data: clip " + label + " has " + positions.length + " position values, expected " +
                    raw.frames * joints * 3);
  }
  return {
    label, name: raw.name, fps: raw.fps, fpsLabel: raw.fpsLabel, frames: raw.frames, joints: raw.joints,
    parents: raw.parents, measured: raw.measured, root: raw.root, positions,
    staticRoots: new Set(raw.staticRoots), bounds: raw.bounds,
  };
}

// The page's data, checked for consistent sizes.
export function decodeViewerData(text) {
  const raw = JSON.parse(text);
  if (raw.format !== "motionsim-viewer" || raw.version !== 1) throw new Error("viewer data: unknown format");
  const a = decodeClip(raw.a, "A");
  const b = decodeClip(raw.b, "B");
  const k = raw.jointLabels.length;
  const alignments = {};
  for (const [warp, al] of Object.entries(raw.alignments)) {
    const map = decodeI32(al.map);
    const distance = decodeF32(al.distance);
    if (map.length !== b.frames || distance.length !== b.frames * k) {
      throw new Error("viewer data: alignment " + warp + " does not cover B's frames");
    }
    alignments[warp] = { warp, map, distance, scores: al.scores, note: al.note };
  }
  const cells = decodeU8(raw.cost.cells);
  if (cells.length !== raw.cost.rows * raw.cost.cols) throw new Error("viewer data: cost image size mismatch");
  return {
    a, b, jointLabels: raw.jointLabels, initial: raw.initial, utw: raw.utw, metrics: raw.metrics, alignments,
    dtw: { path: decodeI32(raw.dtw.path), totalCost: raw.dtw.totalCost },
    cost: { ...raw.cost, cells },
  };
}
