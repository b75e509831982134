#include "motionsim/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include "motionsim/core/error.h"

namespace motionsim {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kWriteBufferBytes = std::size_t{1} << 20;

fs::path temporary_sibling(const fs::path& target) {
  std::random_device device;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                std::to_string(device()));
}

[[noreturn]] void throw_output(const std::string& path, const std::string& reason) {
  throw Error(ErrorKind::kOutputNotWritable, "cannot write output: " + reason, path);
}

}  // namespace

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw_output(path, "it is a directory");
  const fs::path temporary = temporary_sibling(target);
  try {
    {
      // A large buffer: big outputs (long BVH takes, thousands of synthetic
      // files) otherwise cost one system call per 8 KiB.
      const std::unique_ptr<char[]> buffer(new char[kWriteBufferBytes]);
      std::ofstream out;
      out.rdbuf()->pubsetbuf(buffer.get(), static_cast<std::streamsize>(kWriteBufferBytes));
      out.open(temporary, std::ios::binary | std::ios::trunc);
      if (!out) throw_output(path, std::strerror(errno));
      write(out);
      out.flush();
      if (!out) throw_output(path, "write failed");
    }
    fs::rename(temporary, target, ec);
    if (ec) throw_output(path, ec.message());
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
}

void write_file_atomic(const std::string& path, std::string_view content) {
  write_file_atomic(path, [&](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

void refuse_overwriting_inputs(const std::string& output, const std::vector<std::string>& inputs) {
  if (output.empty()) return;
  std::error_code ec;
  const fs::path out_path = fs::weakly_canonical(fs::absolute(output, ec), ec);
  const bool out_resolved = !ec;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    std::error_code input_ec;
    const fs::path in_path = fs::weakly_canonical(fs::absolute(input, input_ec), input_ec);
    const bool same_name = out_resolved && !input_ec && out_path == in_path;
    std::error_code exists_ec;
    const bool same_file =
        fs::exists(output, exists_ec) && fs::equivalent(output, input, exists_ec) && !exists_ec;
    if (same_name || same_file) {
      throw Error(ErrorKind::kInvalidArgument,
                  "refusing to overwrite input file " + input + " with an output");
    }
  }
}

void ensure_output_folder(const std::string& dir, std::string_view not_a_folder,
                          std::string_view folder_name) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(ErrorKind::kOutputNotWritable, std::string(not_a_folder), dir);
  fs::create_directories(dir, ec);
  if (ec)
    throw Error(ErrorKind::kOutputNotWritable,
                "cannot create " + std::string(folder_name) + ": " + ec.message(), dir);
}

}  // namespace motionsim
