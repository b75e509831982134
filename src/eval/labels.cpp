#include "motionsim/eval/labels.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "motionsim/core/error.h"

namespace motionsim {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxManifestBytes = std::size_t{64} << 20;
constexpr std::size_t kNamesInError = 3;

std::string trim(std::string_view text) {
  std::size_t begin = 0, end = text.size();
  while (begin < end && (text[begin] == ' ' || text[begin] == '\t' || text[begin] == '\r')) ++begin;
  while (end > begin && (text[end - 1] == ' ' || text[end - 1] == '\t' || text[end - 1] == '\r'))
    --end;
  return std::string(text.substr(begin, end - begin));
}

// One CSV record from `text` at `pos` (RFC 4180: quoted fields may hold
// commas, doubled quotes and line breaks). `line` counts the lines consumed.
std::vector<std::string> read_record(std::string_view text, std::size_t& pos, int& line,
                                     const std::string& path) {
  std::vector<std::string> fields;
  std::string field;
  const int first_line = line;
  bool quoted = false, was_quoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') {
          field += '"';
          ++pos;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"' && trim(field).empty()) {
      quoted = true;
      was_quoted = true;
      field.clear();
    } else if (c == ',') {
      fields.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else if (c == '\n') {
      ++line;
      break;
    } else {
      field += c;
    }
  }
  if (quoted) throw_corrupt_input(path, first_line, "unterminated quoted field");
  fields.push_back(was_quoted ? field : trim(field));
  return fields;
}

std::string first_names(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min(names.size(), kNamesInError);
  for (std::size_t i = 0; i < shown; ++i) out += (i > 0 ? ", " : "") + names[i];
  if (names.size() > shown) out += " and " + std::to_string(names.size() - shown) + " more";
  return out;
}

std::string normal_path(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return (ec ? path : absolute).lexically_normal().string();
}

bool is_path(std::string_view file) { return file.find_first_of("/\\") != std::string_view::npos; }

}  // namespace

LabelManifest parse_label_manifest(std::string_view text, const std::string& path,
                                   std::string_view column) {
  if (text.find('\0') != std::string_view::npos)
    throw_corrupt_input(path, 0, "labels manifest is not text");
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
  LabelManifest manifest;
  manifest.path = path;
  manifest.column = std::string(column);
  std::size_t pos = 0;
  int line = 1;
  // The header: the first non-empty line.
  std::vector<std::string> header;
  int header_line = 0;
  while (pos < text.size() && header.empty()) {
    header_line = line;
    std::vector<std::string> record = read_record(text, pos, line, path);
    if (!(record.size() == 1 && record[0].empty())) header = std::move(record);
  }
  if (header.empty()) throw_corrupt_input(path, 0, "labels manifest is empty");
  const auto column_of = [&](std::string_view name) -> std::optional<std::size_t> {
    std::optional<std::size_t> found;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] != name) continue;
      if (found)
        throw_corrupt_input(path, header_line,
                            "column '" + std::string(name) + "' appears twice in the header");
      found = i;
    }
    return found;
  };
  std::string columns;
  for (const std::string& h : header) columns += (columns.empty() ? "" : ", ") + h;
  const std::optional<std::size_t> file_column = column_of("file");
  if (!file_column) {
    throw_corrupt_input(path, header_line,
                        "the header has no 'file' column (columns: " + columns + ")");
  }
  const std::optional<std::size_t> label_column = column_of(column);
  if (!label_column) {
    throw_corrupt_input(
        path, header_line,
        "the header has no '" + std::string(column) + "' column (columns: " + columns + ")");
  }
  const std::size_t needed = std::max(*file_column, *label_column) + 1;
  while (pos < text.size()) {
    const int row_line = line;
    const std::vector<std::string> record = read_record(text, pos, line, path);
    if (record.size() == 1 && record[0].empty()) continue;  // a blank line
    if (record.size() < needed) {
      throw_corrupt_input(path, row_line,
                          "row has " + std::to_string(record.size()) + " fields, the header " +
                              std::to_string(header.size()));
    }
    LabelRow row{record[*file_column], trim(record[*label_column]), row_line};
    if (row.file.empty()) throw_corrupt_input(path, row_line, "empty 'file' cell");
    if (row.label.empty()) {
      throw_corrupt_input(path, row_line,
                          "empty '" + std::string(column) + "' cell for " + row.file);
    }
    manifest.rows.push_back(std::move(row));
  }
  if (manifest.rows.empty()) throw_corrupt_input(path, 0, "labels manifest lists no file");
  return manifest;
}

LabelManifest load_label_manifest(const std::string& path, std::string_view column) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw_unsupported(path, "labels manifest is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_not_found(path, "cannot open labels manifest");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxManifestBytes)
    throw_resource_limit(path, "labels manifest is larger than 64 MiB");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_label_manifest(buffer.str(), path, column);
}

LabelledTakes label_takes(const LabelManifest& manifest, const std::vector<std::string>& files,
                          bool ignore_unlabelled) {
  const fs::path folder = fs::path(manifest.path).parent_path();
  // Inputs by normalised path and by file name.
  std::map<std::string, std::size_t> by_path;
  std::map<std::string, std::vector<std::size_t>> by_name;
  for (std::size_t i = 0; i < files.size(); ++i) {
    by_path.emplace(normal_path(files[i]), i);
    by_name[fs::path(files[i]).filename().string()].push_back(i);
  }
  std::vector<std::optional<std::string>> label(files.size());
  std::vector<std::string> not_found, duplicate;
  for (const LabelRow& row : manifest.rows) {
    std::optional<std::size_t> input;
    if (is_path(row.file)) {
      fs::path listed(row.file);
      if (listed.is_relative()) listed = folder / listed;
      const auto it = by_path.find(normal_path(listed));
      if (it != by_path.end()) input = it->second;
    } else {
      const auto it = by_name.find(row.file);
      if (it != by_name.end()) {
        if (it->second.size() > 1) {
          throw_corrupt_input(manifest.path, row.line,
                              "file name " + row.file + " matches " +
                                  std::to_string(it->second.size()) +
                                  " inputs: give its path relative to the manifest");
        }
        input = it->second.front();
      }
    }
    if (!input) {
      not_found.push_back(row.file);
    } else if (label[*input]) {
      duplicate.push_back(row.file + " (line " + std::to_string(row.line) + ")");
    } else {
      label[*input] = row.label;
    }
  }
  std::vector<std::string> unlisted;
  LabelledTakes out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (label[i]) {
      out.takes.emplace_back(files[i], *label[i]);
    } else {
      unlisted.push_back(fs::path(files[i]).filename().string());
    }
  }
  struct Kind {
    std::vector<std::string>* names;
    const char* key;
    const char* singular;
    const char* plural;
  };
  const Kind kinds[] = {
      {&not_found, "unmatched-label", "file listed in the labels matches no input",
       "files listed in the labels match no input"},
      {&unlisted, "unlisted-input", "input is not listed in the labels",
       "inputs are not listed in the labels"},
      {&duplicate, "duplicate-label", "file is listed twice in the labels",
       "files are listed twice in the labels"},
  };
  std::string problems;
  for (const Kind& kind : kinds) {
    if (kind.names->empty()) continue;
    if (ignore_unlabelled) {
      for (std::string& name : *kind.names)
        add_warning(out.warnings, kind.key, kind.singular, kind.plural, std::move(name));
    } else {
      problems += std::string(problems.empty() ? "" : "; ") + std::to_string(kind.names->size()) +
                  " " + (kind.names->size() == 1 ? kind.singular : kind.plural) + ": " +
                  first_names(*kind.names);
    }
  }
  if (!problems.empty()) {
    // The field that would turn these into warnings: a front end names it.
    throw Error(ErrorKind::kCorruptInput,
                problems + " (ignoring unlabelled inputs turns these into warnings)", manifest.path,
                0, "ignore_unlabelled");
  }
  if (out.takes.empty()) throw_corrupt_input(manifest.path, 0, "no input is labelled");
  return out;
}

}  // namespace motionsim
