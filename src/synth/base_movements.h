#pragma once
// The eight base movements, each a function of canonical time u in [0, 1].

#include "motionsim/synth/movement.h"

namespace motionsim::detail {

SynthPose walk_pose(double u);   // two gait cycles, 2.6 m forward
SynthPose jog_pose(double u);    // three running cycles, 7.2 m forward, short flight phases
SynthPose jump_pose(double u);   // crouch, arm swing, 45 cm jump forward, land, recover
SynthPose squat_pose(double u);  // two deep squats with the arms raised forward
SynthPose kick_pose(double u);   // right front kick (chamber, extend, re-chamber), step forward
SynthPose wave_pose(double u);   // raise the right arm, wave the forearm, lower it
SynthPose reach_pose(
    double u);                  // bend to reach forward-down with the right hand, then up on tiptoe
SynthPose turn_pose(double u);  // turn 180 degrees to the left, stepping in place

// Adds the secondary motion of base movement `base` at u: smooth periodic
// curves on the axes of the shoulders, elbows and hips that the base curves
// leave nearly still, so that, as in the BCU takes, every free axis of a
// paper joint moves (docs/synth.md). Periodic in u, so repeated variants
// stay continuous; applied before mirroring, so mirrored variants mirror it.
void add_secondary_motion(SynthPose& pose, int base, double u);

}  // namespace motionsim::detail
