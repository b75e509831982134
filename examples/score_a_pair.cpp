// Builds two short clips in code (an arm swinging, and the same swing with
// an offset, a larger amplitude and an ease-in), then scores them with a
// correlation metric and a distance metric.
//
// Correlation ignores offset and amplitude (the paper's Figure 1), so
// kendall-displacement stays near 1 while the angular distance does not.

#include <cmath>
#include <cstdio>
#include <memory>

#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/skeleton/joint_map.h"

namespace {

std::shared_ptr<const motionsim::Skeleton> make_rig() {
  const char* names[] = {"Hips",     "LeftArm",      "LeftForeArm", "LeftUpLeg", "LeftLeg",
                         "RightArm", "RightForeArm", "RightUpLeg",  "RightLeg"};
  std::vector<motionsim::JointDesc> joints(9);
  for (int i = 0; i < 9; ++i) {
    joints[i].name = names[i];
    joints[i].parent = i == 0 ? -1 : (i == 2 || i == 4 || i == 6 || i == 8) ? i - 1 : 0;
    joints[i].rest_offset = Eigen::Vector3d(i % 2 ? 10 : -10, i < 5 ? 20 : -20, 0);
  }
  return std::make_shared<const motionsim::Skeleton>(std::move(joints));
}

motionsim::Motion swing(const std::shared_ptr<const motionsim::Skeleton>& rig, double offset_deg,
                        double amplitude, double gamma) {
  const int frames = 120;
  motionsim::Motion motion(rig, 60.0, frames, true);
  for (int f = 0; f < frames; ++f) {
    const double u = std::pow(f / double(frames - 1), gamma);
    for (int j = 1; j < 9; ++j) {
      motionsim::EulerAngles angles;
      angles.xyz_deg = Eigen::Vector3d(offset_deg + amplitude * 40.0 * std::sin(2 * M_PI * u + j),
                                       5.0 * j, amplitude * 10.0 * std::cos(2 * M_PI * u));
      motion.set_euler(f, j, angles);
    }
  }
  return motion;
}

}  // namespace

int main() {
  const auto rig = make_rig();
  const motionsim::Motion a = swing(rig, 0.0, 1.0, 1.0);
  const motionsim::Motion b = swing(rig, 8.0, 1.2, 1.3);
  motionsim::PairScorer scorer(a, b, motionsim::pair_joints(a.skeleton(), b.skeleton(), {"paper"}));
  const double tau = scorer.score(*motionsim::Metric::parse("kendall-euler")).score;
  const double angular = scorer.score(*motionsim::Metric::parse("angular")).score;
  std::printf("kendall-euler %.4f  angular %.4f\n", tau, angular);
  motionsim::PairScorer self(a, a, motionsim::pair_joints(a.skeleton(), a.skeleton(), {"paper"}));
  const bool ok = self.score(*motionsim::Metric::parse("kendall-euler")).score == 1.0 &&
                  self.score(*motionsim::Metric::parse("angular")).score == 0.0 && tau > 0.5 &&
                  angular > 0.0;
  return ok ? 0 : 1;
}
