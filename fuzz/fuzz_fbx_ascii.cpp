// libFuzzer target: the ASCII FBX path (text parser, object graph, curves,
// node transform, Motion builder), in process. Inputs starting with the
// binary magic are skipped, so every execution exercises the text parser.

#include <cstddef>
#include <cstdint>
#include <span>

#include "io/fbx_reader.h"
#include "io/fbx_validate.h"
#include "motionsim/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  if (motionsim::detail::is_binary_fbx(bytes)) return 0;
  try {
    const motionsim::Motion motion = motionsim::detail::read_fbx_memory(bytes, "fuzz.fbx", {});
    (void)motion;
  } catch (const motionsim::Error&) {
    // Expected for bad input.
  }
  return 0;
}
