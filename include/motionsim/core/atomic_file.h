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
// temporary file is removed and Error(kOutput) is thrown naming `path`.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_file_atomic(const std::string& path, std::string_view content);

// Throws Error(kUsage) when `output` names the same file as any of `inputs`
// (compared after resolving the paths).
void refuse_overwriting_inputs(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace motionsim
