// libFuzzer target: the FBX reader (structure validator, then Assimp) on
// arbitrary bytes, which it can only take as a file.
//
// A motionsim::Error is the expected answer to bad input; anything else is a
// finding. Assimp itself is not instrumented (a system library), so its own
// out-of-bounds reads are only caught where they hit ASan's heap redzones
// through intercepted calls; the validator and our reader are instrumented.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/io/fbx.h"

namespace {

std::string& temp_path() {
  static std::string path;
  return path;
}

void remove_temp_file() {
  if (!temp_path().empty()) ::unlink(temp_path().c_str());
}

void write_all(const std::uint8_t* data, std::size_t size) {
  std::FILE* file = std::fopen(temp_path().c_str(), "wb");
  if (file == nullptr) {
    std::perror("fuzz_fbx: cannot open the temporary file");
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, file) != size) {
    std::perror("fuzz_fbx: cannot write the temporary file");
    std::abort();
  }
  std::fclose(file);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // One file per fuzzing process, kept with the .fbx extension the reader
  // may look at.
  char pattern[] = "/tmp/motionsim-fuzz-XXXXXX.fbx";
  const int fd = ::mkstemps(pattern, 4);
  if (fd < 0) {
    std::perror("fuzz_fbx: mkstemps");
    std::abort();
  }
  ::close(fd);
  temp_path() = pattern;
  std::atexit(remove_temp_file);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  write_all(data, size);
  try {
    const motionsim::Motion motion = motionsim::read_fbx_file(temp_path());
    (void)motion;
  } catch (const motionsim::Error&) {
    // Expected for bad input.
  }
  return 0;
}
