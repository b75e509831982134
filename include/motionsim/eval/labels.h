#pragma once
// Movement labels from a manifest beside the takes (CMU's index, AMASS and
// HumanML3D annotations, Bandai's content/style): a CSV file with a header
// row, a `file` column and a label column (`movement` unless named).
//
// A row's `file` is either a path (it holds a '/' or '\'), relative to the
// manifest's folder unless absolute, or a bare file name matched against the
// inputs' file names. Listed files that match no input, inputs that no row
// lists, and inputs listed twice are errors naming the count and the first
// few files; with `ignore_unlabelled` they are warnings (unlisted inputs are
// left out, rows that match nothing are ignored, the first of duplicate
// rows wins).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motionsim/eval/warnings.h"

namespace motionsim {

inline constexpr std::string_view kDefaultLabelColumn = "movement";

struct LabelRow {
  std::string file;   // as written in the manifest
  std::string label;  // the label column's value (trimmed, non-empty)
  int line = 0;       // 1-based line of the row in the manifest
};

struct LabelManifest {
  std::string path;    // the manifest file
  std::string column;  // the label column read
  std::vector<LabelRow> rows;
};

// Parses manifest text (RFC 4180 CSV: comma separated, fields may be quoted
// with "", a quote doubled inside). Throws Error(kCorruptInput) naming `path`
// and the line for a missing header column, a row with too few fields, an
// empty file or label cell, an unterminated quote, and for text that is not
// text (NUL bytes) or that holds no row.
LabelManifest parse_label_manifest(std::string_view text, const std::string& path,
                                   std::string_view column = kDefaultLabelColumn);
// Reads and parses a manifest file: Error(kNotFound) when it cannot be
// opened, Error(kUnsupported) for a folder, Error(kResourceLimit) over 64 MiB.
LabelManifest load_label_manifest(const std::string& path,
                                  std::string_view column = kDefaultLabelColumn);

struct LabelledTakes {
  // (input file, label), in the order of `files`.
  std::vector<std::pair<std::string, std::string>> takes;
  std::vector<EvaluationWarning> warnings;  // only with ignore_unlabelled
};

// Labels each input file from the manifest (see the top of this file).
// Throws Error(kCorruptInput) naming the manifest for each kind of mismatch
// unless `ignore_unlabelled` (its field() is "ignore_unlabelled", the switch
// that makes them warnings), and for a bare file name that two inputs share.
LabelledTakes label_takes(const LabelManifest& manifest, const std::vector<std::string>& files,
                          bool ignore_unlabelled = false);

}  // namespace motionsim
