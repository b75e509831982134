// Placeholder: replaced by the FBX reader.
#include "motionsim/core/error.h"
#include "motionsim/io/fbx.h"
namespace motionsim {
Motion read_fbx_file(const std::string& path) { throw_invalid_input(path, 0, "FBX reading not available yet"); }
}  // namespace motionsim
