// libFuzzer target: the joint resolver (names, topology) on whatever the
// BVH reader accepts from arbitrary bytes. A motionsim::Error from the
// reader is the expected answer to bad input; a crash, a sanitizer report
// or a broken promise of the resolution (fuzz_joint_resolver_harness.h) is
// a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz_joint_resolver_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    motionsim::fuzzing::check_joint_resolution(text, [](const char* what) {
      std::fprintf(stderr, "fuzz_joint_resolver: %s\n", what);
      std::abort();
    });
  } catch (const motionsim::Error&) {
    // Expected for bad input.
  }
  return 0;
}
