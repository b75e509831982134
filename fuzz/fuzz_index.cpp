// libFuzzer target: the .msidx index reader on arbitrary bytes, as they are
// and with their checksums repaired (fuzz_index_harness.h).
//
// The reader maps a file, so each input is written to an in-memory file
// (memfd) and opened through /proc/self/fd: no disk traffic per run.

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_index_harness.h"

namespace {

int memory_file() {
  static const int fd = [] {
    const int created = ::memfd_create("fuzz_index", 0);
    if (created < 0) motionsim::fuzzing::index_fuzz_failure("memfd_create failed");
    return created;
  }();
  return fd;
}

void exercise_bytes(const std::string& bytes) {
  const int fd = memory_file();
  if (::ftruncate(fd, 0) != 0) motionsim::fuzzing::index_fuzz_failure("ftruncate failed");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t written =
        ::pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
    if (written <= 0) motionsim::fuzzing::index_fuzz_failure("pwrite failed");
    done += static_cast<std::size_t>(written);
  }
  motionsim::fuzzing::exercise_index("/proc/self/fd/" + std::to_string(fd));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  exercise_bytes(bytes);
  motionsim::fuzzing::repair_index_checksums(bytes);
  exercise_bytes(bytes);
  return 0;
}
