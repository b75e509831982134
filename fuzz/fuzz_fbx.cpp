// libFuzzer target: the FBX reader on arbitrary bytes, in process (record
// walk or ASCII parse, object graph, curves, node transform, Motion builder).
// Seeded with the binary corpus (and the real takes at fuzz time, see
// scripts/fuzz.sh); inputs without the binary magic take the ASCII path,
// which fuzz_fbx_ascii covers in depth.
//
// A motionsim::Error is the expected answer to bad input; anything else
// (a crash, a sanitizer report, another exception) is a finding.

#include <cstddef>
#include <cstdint>
#include <span>

#include "io/fbx_reader.h"
#include "motionsim/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const motionsim::Motion motion =
        motionsim::detail::read_fbx_memory(std::span(data, size), "fuzz.fbx", {});
    (void)motion;
  } catch (const motionsim::Error&) {
    // Expected for bad input.
  }
  return 0;
}
