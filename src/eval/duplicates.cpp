#include "motionsim/eval/duplicates.h"

#include <cmath>
#include <cstdint>

namespace motionsim {

namespace {

// |x - y| <= tolerance, false for NaN.
bool within(double x, double y, double tolerance) { return std::abs(x - y) <= tolerance; }

bool same_rotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tolerance) {
  // The sign that brings b nearer to a (a dot product of NaN picks +1 and
  // the comparison below fails).
  const double sign = a.coeffs().dot(b.coeffs()) < 0.0 ? -1.0 : 1.0;
  for (int k = 0; k < 4; ++k) {
    if (!within(a.coeffs()[k], sign * b.coeffs()[k], tolerance)) return false;
  }
  return true;
}

// FNV-1a over raw bytes.
void fnv1a(std::uint64_t& hash, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
}

}  // namespace

std::uint64_t motion_data_hash(const Motion& motion) {
  std::uint64_t hash = 14695981039346656037ull;
  const int key[3] = {motion.frame_count(), motion.joint_count(), motion.has_euler() ? 1 : 0};
  fnv1a(hash, key, sizeof key);
  return hash;
}

std::vector<std::pair<int, int>> equal_hash_pairs(std::span<const std::uint64_t> hashes) {
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < hashes.size(); ++i) {
    for (std::size_t j = i + 1; j < hashes.size(); ++j) {
      if (hashes[i] == hashes[j]) pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  return pairs;
}

bool same_motion_data(const Motion& a, const Motion& b, const DuplicateTolerance& tolerance) {
  if (a.frame_count() != b.frame_count() || a.joint_count() != b.joint_count() ||
      a.has_euler() != b.has_euler()) {
    return false;
  }
  // Frame-major buffers of equal shape: element i is the same (frame, joint)
  // in both. Most different takes fail on the first few elements.
  const auto ra = a.all_rotations(), rb = b.all_rotations();
  const auto ta = a.all_translations(), tb = b.all_translations();
  const auto ea = a.all_euler(), eb = b.all_euler();
  for (std::size_t i = 0; i < ra.size(); ++i) {
    if (!same_rotation(ra[i], rb[i], tolerance.quaternion)) return false;
    for (int k = 0; k < 3; ++k) {
      if (!within(ta[i][k], tb[i][k], tolerance.translation_cm)) return false;
    }
    if (!ea.empty()) {
      for (int k = 0; k < 3; ++k) {
        if (!within(ea[i].xyz_deg[k], eb[i].xyz_deg[k], tolerance.euler_deg)) return false;
      }
    }
  }
  return true;
}

std::vector<std::pair<int, int>> find_duplicate_motions(std::span<const Motion* const> motions,
                                                        const DuplicateTolerance& tolerance) {
  std::vector<std::uint64_t> hashes(motions.size());
  for (std::size_t i = 0; i < motions.size(); ++i) hashes[i] = motion_data_hash(*motions[i]);
  std::vector<std::pair<int, int>> duplicates;
  for (const auto& [i, j] : equal_hash_pairs(hashes)) {
    if (same_motion_data(*motions[i], *motions[j], tolerance)) duplicates.emplace_back(i, j);
  }
  return duplicates;
}

}  // namespace motionsim
