#include "motionsim/eval/takes.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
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
    if (ec || !fs::exists(status)) throw_invalid_input(path, 0, "no such file or folder");
    if (fs::is_directory(status)) {
      const std::size_t before = files.size();
      for (const fs::directory_entry& entry : fs::directory_iterator(path, ec)) {
        if (entry.is_regular_file(ec) && is_motion_file(entry.path()))
          files.push_back(entry.path());
      }
      if (ec) throw_invalid_input(path, 0, "cannot list folder: " + ec.message());
      // A folder named on the command line that holds no take is a mistake
      // worth stopping for (a typo, or a file path that is really a folder).
      if (files.size() == before)
        throw_invalid_input(path, 0, "folder holds no .bvh or .fbx takes");
    } else if (fs::is_regular_file(status)) {
      if (!is_motion_file(path)) throw_invalid_input(path, 0, "not a .bvh or .fbx file");
      files.emplace_back(path);
    } else {
      throw_invalid_input(path, 0, "neither a file nor a folder");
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
    throw_usage("--group: invalid regular expression '" + group_regex + "': " + e.what());
  }
  const std::string stem = stem_of(path);
  std::smatch match;
  if (!std::regex_search(stem, match, pattern)) {
    throw_invalid_input(std::string(path), 0,
                        "file name does not match --group '" + group_regex + "'");
  }
  std::string movement = match.size() > 1 ? match[1].str() : match[0].str();
  if (movement.empty()) {
    throw_invalid_input(std::string(path), 0,
                        "--group '" + group_regex + "' matched an empty movement name");
  }
  return movement;
}

TakeGrouping group_takes(const std::vector<std::string>& files,
                         const std::optional<std::string>& group_regex) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::string>> by_movement;
  for (const std::string& file : files) {
    const std::string movement = group_regex ? movement_of(file, *group_regex) : movement_of(file);
    auto [it, inserted] = by_movement.try_emplace(movement);
    if (inserted) order.push_back(movement);
    it->second.push_back(file);
  }
  TakeGrouping grouping;
  for (const std::string& name : order) {
    const std::vector<std::string>& takes = by_movement[name];
    const auto count = takes.size();
    if (count < 3) {
      grouping.warnings.push_back("movement '" + name + "' has " + std::to_string(count) +
                                  (count == 1 ? " take" : " takes") + ", needs three: skipped");
      continue;
    }
    if (count > 3) {
      std::string left_out;
      for (std::size_t i = 3; i < count; ++i)
        left_out += (i > 3 ? ", " : "") + fs::path(takes[i]).filename().string();
      grouping.warnings.push_back("movement '" + name + "' has " + std::to_string(count) +
                                  " takes: using the first three, leaving out " + left_out);
    }
    grouping.movements.push_back({name, {takes.begin(), takes.begin() + 3}});
  }
  return grouping;
}

}  // namespace motionsim
