// Placeholder: replaced by the BVH reader and writer.
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
namespace motionsim {
Motion read_bvh_file(const std::string& path) { throw_invalid_input(path, 0, "BVH reading not available yet"); }
Motion parse_bvh(std::string_view, const std::string& path) { throw_invalid_input(path, 0, "BVH reading not available yet"); }
void write_bvh(const Motion&, std::ostream&) { throw_usage("BVH writing not available yet"); }
void write_bvh_file(const Motion&, const std::string&) { throw_usage("BVH writing not available yet"); }
}  // namespace motionsim
