#include "motionsim/eval/duplicates.h"

#include <cstring>
#include <map>

namespace motionsim {

namespace {

// FNV-1a over raw bytes: fast, deterministic, and good enough to pick
// candidates (equal hashes are confirmed exactly).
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
  const int counts[2] = {motion.frame_count(), motion.joint_count()};
  fnv1a(hash, counts, sizeof counts);
  const auto rotations = motion.all_rotations();
  const auto translations = motion.all_translations();
  for (const Eigen::Quaterniond& q : rotations) fnv1a(hash, q.coeffs().data(), 4 * sizeof(double));
  for (const Eigen::Vector3d& t : translations) fnv1a(hash, t.data(), 3 * sizeof(double));
  return hash;
}

bool same_motion_data(const Motion& a, const Motion& b) {
  if (a.frame_count() != b.frame_count() || a.joint_count() != b.joint_count()) return false;
  const auto ra = a.all_rotations(), rb = b.all_rotations();
  const auto ta = a.all_translations(), tb = b.all_translations();
  for (std::size_t i = 0; i < ra.size(); ++i) {
    if (std::memcmp(ra[i].coeffs().data(), rb[i].coeffs().data(), 4 * sizeof(double)) != 0) return false;
  }
  for (std::size_t i = 0; i < ta.size(); ++i) {
    if (std::memcmp(ta[i].data(), tb[i].data(), 3 * sizeof(double)) != 0) return false;
  }
  return true;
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

std::vector<std::pair<int, int>> find_duplicate_motions(std::span<const Motion* const> motions) {
  std::vector<std::uint64_t> hashes(motions.size());
  for (std::size_t i = 0; i < motions.size(); ++i) hashes[i] = motion_data_hash(*motions[i]);
  std::vector<std::pair<int, int>> duplicates;
  for (const auto& [i, j] : equal_hash_pairs(hashes)) {
    if (same_motion_data(*motions[i], *motions[j])) duplicates.emplace_back(i, j);
  }
  return duplicates;
}

}  // namespace motionsim
