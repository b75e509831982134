#pragma once
// Writing outputs safely: a temporary file in the same folder, renamed into
// place once complete, so a failing run never leaves a partial file.

#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace motionsim {

// Calls `write` with a stream on a temporary file beside `path`, then renames
// it to `path`. On any failure (including an exception from `write`) the
// temporary file is removed and Error(kOutputNotWritable) is thrown naming `path`.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_file_atomic(const std::string& path, std::string_view content);

// Throws Error(kInvalidArgument) when `output` names the same file as any of `inputs`
// (compared after resolving the paths).
void refuse_overwriting_inputs(const std::string& output, const std::vector<std::string>& inputs);

// Creates the output folder `dir` (and its parents) unless it exists.
// Throws Error(kOutputNotWritable) naming `dir`: with `not_a_folder` as the message when
// `dir` exists but is not a folder, "cannot create <folder_name>: <reason>"
// when it cannot be created.
void ensure_output_folder(const std::string& dir, std::string_view not_a_folder,
                          std::string_view folder_name);

}  // namespace motionsim
