#include "motionsim/eval/takes.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <regex>

#include "motionsim/core/error.h"

namespace motionsim {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool is_motion_file(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  return ext == ".bvh" || ext == ".fbx";
}

std::string stem_of(std::string_view path) { return fs::path(std::string(path)).stem().string(); }

}  // namespace

std::vector<std::string> collect_take_files(const std::vector<std::string>& paths) {
  std::vector<fs::path> files;
  for (const std::string& path : paths) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) throw_not_found(path, "no such file or folder");
    if (fs::is_directory(status)) {
      const std::size_t before = files.size();
      for (const fs::directory_entry& entry : fs::directory_iterator(path, ec)) {
        if (entry.is_regular_file(ec) && is_motion_file(entry.path()))
          files.push_back(entry.path());
      }
      if (ec) throw_not_found(path, "cannot list folder: " + ec.message());
      // A folder named on the command line that holds no take is a mistake
      // worth stopping for (a typo, or a file path that is really a folder).
      if (files.size() == before) throw_not_found(path, "folder holds no .bvh or .fbx takes");
    } else if (fs::is_regular_file(status)) {
      if (!is_motion_file(path)) throw_unsupported(path, "not a .bvh or .fbx file");
      files.emplace_back(path);
    } else {
      throw_unsupported(path, "neither a file nor a folder");
    }
  }
  std::sort(files.begin(), files.end(), [](const fs::path& x, const fs::path& y) {
    const std::string fx = x.filename().string(), fy = y.filename().string();
    return fx != fy ? fx < fy : x.string() < y.string();
  });
  std::vector<std::string> result;
  for (const fs::path& file : files) {
    const std::string text = file.string();
    if (result.empty() || result.back() != text) result.push_back(text);
  }
  return result;
}

std::string movement_of(std::string_view path) {
  std::string stem = stem_of(path);  // not const: returned as is (moved)
  // Strip a trailing `_?\d+_?` by hand (clearer than a regex and no backtracking).
  std::size_t end = stem.size();
  if (end > 0 && stem[end - 1] == '_') --end;
  std::size_t digits_begin = end;
  while (digits_begin > 0 && std::isdigit(static_cast<unsigned char>(stem[digits_begin - 1])))
    --digits_begin;
  if (digits_begin == end) return stem;  // no take number
  std::size_t cut = digits_begin;
  if (cut > 0 && stem[cut - 1] == '_') --cut;
  if (cut == 0) return stem;  // nothing would be left
  return stem.substr(0, cut);
}

std::string movement_of(std::string_view path, const std::string& group_regex) {
  std::regex pattern;
  try {
    pattern = std::regex(group_regex, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw_invalid_argument("group: invalid regular expression '" + group_regex + "': " + e.what());
  }
  const std::string stem = stem_of(path);
  std::smatch match;
  if (!std::regex_search(stem, match, pattern)) {
    throw_corrupt_input(std::string(path), 0,
                        "file name does not match group '" + group_regex + "'");
  }
  std::string movement = match.size() > 1 ? match[1].str() : match[0].str();
  if (movement.empty()) {
    throw_corrupt_input(std::string(path), 0,
                        "group '" + group_regex + "' matched an empty movement name");
  }
  return movement;
}

namespace {

// FNV-1a of a movement's name: each movement's shuffle has its own stream,
// so adding or removing one movement does not change another's design.
std::uint64_t name_hash(std::string_view name) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const unsigned char c : name) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

// Uniform integer in [0, bound) without the implementation-defined
// std::uniform_int_distribution (the same on every platform).
std::size_t uniform_below(std::mt19937_64& rng, std::size_t bound) {
  const std::uint64_t n = bound;
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r = rng();
  while (r >= limit) r = rng();
  return static_cast<std::size_t>(r % n);
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

}  // namespace

std::vector<std::array<int, kTakesPerTriplet>> movement_triplets(int take_count) {
  std::vector<std::array<int, kTakesPerTriplet>> triplets;
  if (take_count < kTakesPerTriplet) return triplets;
  const int full = take_count / kTakesPerTriplet;
  for (int i = 0; i < full; ++i) triplets.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  const int rest = take_count % kTakesPerTriplet;
  if (rest == 2) {
    // The two left over with the first take of the first triplet: no take
    // pair repeats.
    triplets.push_back({3 * full, 3 * full + 1, 0});
  } else if (rest == 1) {
    // The one left over with the first takes of the first two triplets (no
    // pair repeats); with four takes there is one triplet to borrow from, and
    // its pair (0, 1) is met twice.
    triplets.push_back({3 * full, 0, full >= 2 ? 3 : 1});
  }
  return triplets;
}

TakeGrouping group_named_takes(const std::vector<std::pair<std::string, std::string>>& takes,
                               const TakeDesign& design) {
  if (design.max_takes != 0 && design.max_takes < kTakesPerTriplet)
    throw_invalid_argument("max_takes must be 0 (every take) or at least 3, got " +
                           std::to_string(design.max_takes));
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::string>> by_movement;
  for (const auto& [file, movement] : takes) {
    auto [it, inserted] = by_movement.try_emplace(movement);
    if (inserted) order.push_back(movement);
    it->second.push_back(file);
  }
  TakeGrouping grouping;
  for (const std::string& name : order) {
    std::vector<std::string> files = by_movement[name];
    const auto count = files.size();
    if (count < kTakesPerTriplet) {
      add_warning(grouping.warnings, "short-movement",
                  "movement has fewer than three takes: skipped",
                  "movements have fewer than three takes: skipped",
                  name + " (" + std::to_string(count) + (count == 1 ? " take)" : " takes)"));
      Movement skipped{name, {}, {}};
      for (const std::string& file : files)
        skipped.skipped.push_back({file, "movement has fewer than three takes"});
      grouping.skipped_movements.push_back(std::move(skipped));
      continue;
    }
    Movement movement{name, {}, {}};
    if (count > kTakesPerTriplet) {
      // The seeded design order: a Fisher-Yates shuffle of the name order.
      std::mt19937_64 rng(design.seed ^ name_hash(name));
      for (std::size_t i = count - 1; i > 0; --i)
        std::swap(files[i], files[uniform_below(rng, i + 1)]);
    }
    const std::size_t kept =
        design.max_takes > 0 ? std::min<std::size_t>(count, design.max_takes) : count;
    for (std::size_t i = kept; i < count; ++i) {
      movement.skipped.push_back({files[i], "beyond max_takes (seeded choice)"});
      add_warning(grouping.warnings, "max-takes", "take left out by max_takes (seeded choice)",
                  "takes left out by max_takes (seeded choice)", file_name(files[i]));
    }
    files.resize(kept);
    movement.takes = std::move(files);
    grouping.movements.push_back(std::move(movement));
  }
  return grouping;
}

TakeGrouping group_takes(const std::vector<std::string>& files,
                         const std::optional<std::string>& group_regex, const TakeDesign& design) {
  std::vector<std::pair<std::string, std::string>> named;
  named.reserve(files.size());
  for (const std::string& file : files)
    named.emplace_back(file, group_regex ? movement_of(file, *group_regex) : movement_of(file));
  return group_named_takes(named, design);
}

}  // namespace motionsim
