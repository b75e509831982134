// Aligns a time-stretched copy of a clip back onto the original with DTW
// and shows the angular distance before (after uniform warping) and after.

#include <cmath>
#include <cstdio>
#include <memory>

#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace {

motionsim::Motion bend(int frames, double (*timing)(double)) {
  const char* names[] = {"Hips",     "LeftArm",      "LeftForeArm", "LeftUpLeg", "LeftLeg",
                         "RightArm", "RightForeArm", "RightUpLeg",  "RightLeg"};
  std::vector<motionsim::JointDesc> joints(9);
  for (int i = 0; i < 9; ++i) {
    joints[i].name = names[i];
    joints[i].parent = i == 0 ? -1 : 0;
    joints[i].rest_offset = Eigen::Vector3d(0, 10, 0);
  }
  motionsim::Motion motion(std::make_shared<const motionsim::Skeleton>(std::move(joints)), 120.0,
                           frames, true);
  for (int f = 0; f < frames; ++f) {
    const double u = timing(f / double(frames - 1));
    for (int j = 1; j < 9; ++j) {
      motionsim::EulerAngles angles;
      angles.xyz_deg = Eigen::Vector3d(60.0 * std::sin(3 * M_PI * u + 0.3 * j), 0, 20.0 * u);
      motion.set_euler(f, j, angles);
    }
  }
  return motion;
}

double mean_angular(const motionsim::Motion& a, const motionsim::Motion& b) {
  motionsim::PairScorer scorer(a, b, motionsim::pair_joints(a.skeleton(), b.skeleton(), {"paper"}));
  return scorer.score(*motionsim::Metric::parse("angular")).score;
}

}  // namespace

int main() {
  const motionsim::Motion target = bend(200, [](double u) { return u; });
  const motionsim::Motion input =
      bend(260, [](double u) { return u * u * (3 - 2 * u); });  // ease in and out
  const motionsim::JointPairing joints =
      motionsim::pair_joints(input.skeleton(), target.skeleton(), {"paper"});
  const motionsim::Motion uniform = motionsim::resample_uniform(input, target.frame_count());
  const motionsim::DtwResult warp = motionsim::dynamic_time_warp(input, target, joints);
  const motionsim::Motion aligned = motionsim::apply_time_warp(input, warp, target.fps());
  const double before = mean_angular(uniform, target);
  const double after = mean_angular(aligned, target);
  std::printf("angular distance: after UTW %.4f, after DTW %.4f (path of %zu cells)\n", before,
              after, warp.path.size());
  return after < before ? 0 : 1;
}
