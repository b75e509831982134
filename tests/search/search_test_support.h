#pragma once
// Libraries for the search tests: random feature clips (smooth random
// rotations and positions, any length) and synthetic takes through the
// project's own loader-free generator.

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "motionsim/search/clip_features.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim::testing {

inline const std::vector<std::string>& random_labels(int joints) {
  static std::vector<std::string> labels;
  while (static_cast<int>(labels.size()) < joints)
    labels.push_back("j" + std::to_string(labels.size()));
  return labels;
}

// A clip of smooth random motion: each joint's rotation a random walk on
// the sphere around a random rest pose (its hemisphere fixed the way
// extract_clip_features fixes it), positions a random walk. `step` sets
// how fast it moves.
inline ClipFeatures random_clip(std::mt19937_64& rng, int frames, int joints,
                                const std::string& name, double step = 0.08) {
  std::normal_distribution<double> normal(0.0, 1.0);
  ClipFeatures clip;
  clip.name = name;
  clip.source_path = "/lib/" + name + ".bvh";
  clip.fps = 120.0;
  clip.frame_count = frames;
  for (int q = 0; q < joints; ++q) {
    clip.joint_labels.push_back(random_labels(joints)[q]);
    clip.rig_joint_names.push_back("Rig" + std::to_string(q));
    clip.euler_orders.push_back(EulerOrder::kZXY);
  }
  clip.rotations.resize(static_cast<std::size_t>(frames) * joints * 4);
  clip.euler_deg.resize(static_cast<std::size_t>(frames) * joints * 3);
  clip.positions.resize(static_cast<std::size_t>(frames) * joints * 3);
  for (int q = 0; q < joints; ++q) {
    Eigen::Quaterniond rot =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Quaterniond rest = rot;
    Eigen::Vector3d position(normal(rng), normal(rng), normal(rng));
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
      rot = (rot *
             Eigen::Quaterniond(Eigen::AngleAxisd(step * std::abs(normal(rng)), axis.normalized())))
                .normalized();
      // Not exactly unit, as loaded data is not.
      const double scale = 1.0 + 1e-9 * normal(rng);
      const double sign = rot.coeffs().dot(rest.coeffs()) < 0 ? -1.0 : 1.0;
      double* r = &clip.rotations[(static_cast<std::size_t>(f) * joints + q) * 4];
      r[0] = sign * scale * rot.w();
      r[1] = sign * scale * rot.x();
      r[2] = sign * scale * rot.y();
      r[3] = sign * scale * rot.z();
      position += step * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      for (int c = 0; c < 3; ++c) {
        clip.positions[(static_cast<std::size_t>(f) * joints + q) * 3 + c] = 10.0 * position[c];
        clip.euler_deg[(static_cast<std::size_t>(f) * joints + q) * 3 + c] = 30.0 * position[c];
      }
    }
  }
  return clip;
}

inline std::vector<ClipView> views(const std::vector<ClipFeatures>& clips) {
  std::vector<ClipView> out;
  for (const ClipFeatures& c : clips) out.push_back(c.view());
  return out;
}

// Synthetic takes (movement-major) and their features on the paper's joints.
struct SynthLibrary {
  std::vector<SynthTake> takes;
  std::vector<ClipFeatures> features;
};

inline SynthLibrary synth_library(int movements, int takes, int frames, std::uint64_t seed = 7) {
  SynthOptions options;
  options.movements = movements;
  options.takes = takes;
  options.frames = frames;
  options.seed = seed;
  SynthLibrary out;
  out.takes = generate_synthetic_takes(options);
  for (const SynthTake& take : out.takes) {
    out.features.push_back(
        extract_clip_features(take.motion, "/synth/" + take.file_stem() + ".bvh"));
  }
  return out;
}

}  // namespace motionsim::testing
