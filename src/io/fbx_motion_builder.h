#pragma once
// From the FBX object graph to a Motion.
//
// Take: one AnimationStack. Frame i is FBX time LocalStart + i / fps
// (fps from GlobalSettings TimeMode / CustomFrameRate), i = 0 .. N-1,
// N = floor((LocalStop - LocalStart) * fps) + 1: the take's declared span at
// every frame, both ends included. A stack without a span uses the key range
// of its curves.
//
// Channels: a model's Lcl Translation / Rotation / Scaling at time t is its
// Properties70 value, replaced by the stack's base layer where that layer
// animates it (each axis from its curve, or the curve node's d|X/Y/Z value
// without one), then blended with the further layers (BlendMode additive:
// + weight * value, scaling multiplied; override: a weighted mix). Muted
// layers are skipped.
//
// Joints: the models that are not Null nodes and are animated in the take
// or are skeleton bones (LimbNode), parents before children in depth-first
// order of the Connections. With several top-level candidates the one with
// the largest subtree is the skeleton root; other models (the nodes above
// the root, unanimated nodes between joints) contribute their transforms.
//
// Per joint and frame, with the node transform of fbx_transform.h:
//  - euler(f, j): the authored Lcl Rotation values, exactly (no rotation
//    round trip);
//  - pre_rotation: PreRotation, preceded by the rotation of any non-joint
//    nodes between the parent joint and this one (for the root: everything
//    above it, including the axis conversion); post_rotation: PostRotation;
//  - rotation(f, j) = pre * R(euler) * post^-1 (Skeleton::local_rotation);
//  - translation(f, j): the node's global origin relative to the parent
//    joint's, in the parent joint's rigid frame: exact global positions with
//    pivots, offsets and the scale of every ancestor applied.
// If the nodes between a joint and its parent joint rotate during the take
// (so no constant pre-rotation exists), that joint's Euler channels are
// decomposed from its rotation from the first frame where it differs.
//
// Units and axes: positions in centimetres (UnitScaleFactor applied). The
// file's axis system (UpAxis, FrontAxis, CoordAxis and signs) is rotated to
// Y up, Z front, X coord when it is right-handed; a left-handed (mirrored)
// axis system is kept as it is, since a mirror is no rotation.

#include <string>
#include <vector>

#include "io/fbx_scene.h"
#include "motionsim/core/motion.h"
#include "motionsim/io/fbx.h"

namespace motionsim::detail {

// The stack named `take` (first stack when empty). Throws
// Error(kCorruptInput) naming `path` when there is none.
int find_fbx_stack(const FbxScene& scene, const std::string& take, const std::string& path);

std::vector<TakeInfo> fbx_takes(FbxScene& scene, const std::string& path);

// Decodes the curves it needs (the scene is changed only that way).
Motion build_fbx_motion(FbxScene& scene, int stack, const std::string& path);

}  // namespace motionsim::detail
