// libFuzzer target: the BVH text parser on arbitrary bytes.
//
// A motionsim::Error is the expected answer to bad input; anything else
// (another exception, a sanitizer report, an out-of-memory) is a finding.
// When a parse succeeds the clip is written and read back, because the
// writer promises that whatever the reader accepts round-trips.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string_view>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_bvh: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const motionsim::Motion motion = motionsim::parse_bvh(text, "fuzz.bvh");
    std::ostringstream written;
    motionsim::write_bvh(motion, written);
    try {
      const motionsim::Motion again = motionsim::parse_bvh(written.str(), "rewritten.bvh");
      if (again.joint_count() != motion.joint_count()) fail("round trip changed the joint count");
      if (again.frame_count() != motion.frame_count()) fail("round trip changed the frame count");
    } catch (const motionsim::Error& e) {
      std::fprintf(stderr, "fuzz_bvh: %s\n", e.what());
      fail("write_bvh produced text parse_bvh refuses");
    }
  } catch (const motionsim::Error&) {
    // Expected for bad input.
  }
  return 0;
}
