// libFuzzer target: the joint-map CSV parser on arbitrary bytes.
//
// A motionsim::Error is the expected answer to bad input; anything else is a
// finding. Accepted maps must only hold known paper joints and non-empty rig
// names, as the header promises.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/joint_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const motionsim::JointMapOverrides map = motionsim::parse_joint_map_csv(text, "fuzz.csv");
    for (const auto& [paper, rig] : map) {
      if (!motionsim::parse_paper_joint(paper) || rig.empty()) {
        std::fprintf(stderr, "fuzz_joint_map: accepted '%s' -> '%s'\n", paper.c_str(), rig.c_str());
        std::abort();
      }
    }
  } catch (const motionsim::Error&) {
    // Expected for bad input.
  }
  return 0;
}
