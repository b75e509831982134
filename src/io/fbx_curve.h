#pragma once
// Evaluating an FBX animation curve at a time, as FBX applications do.
//
// Before the first key and after the last the curve holds the end key's
// value. At a key's time it is the key's value exactly. Between key k and
// k+1 (times t0 < t1, values v0, v1, duration d = t1 - t0 in seconds) key
// k's segment attributes decide:
//  - constant: v0 (v1 with "constant next");
//  - linear:   v0 + (v1 - v0) u, u = (t - t0) / (t1 - t0);
//  - cubic:    the Bezier segment with control values
//              v0 + s0 w0 d and v1 - s1 w1 d at times t0 + w0 d and t1 - w1 d,
//              where s0 / s1 are the key's right / next-left slopes (value per
//              second) and w0 / w1 its right / next-left weights (1/3 when not
//              weighted, which makes time linear in the Bezier parameter and
//              the segment a cubic Hermite). With weights the parameter is
//              found by solving the time polynomial (monotone bisection).
//              TCB tangents use Catmull-Rom slopes of the neighbouring keys
//              (tension, continuity and bias taken as 0).
// Equal key times (a step) take the later key from that time on.

#include <cstdint>

#include "io/fbx_scene.h"

namespace motionsim::detail {

// Value of `curve` (loaded: load_fbx_curve, with its attributes wherever
// `time` may fall between keys) at FBX time `time` (ticks). `cursor` (start at 0) speeds
// up evaluation at increasing times; any value is valid.
double evaluate_fbx_curve(const FbxCurve& curve, std::int64_t time, std::size_t& cursor);

}  // namespace motionsim::detail
