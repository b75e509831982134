#pragma once
// Structural validation of FBX files before they reach Assimp, plus a small
// reader of the binary record tree.
//
// Assimp 5.2 trusts what a binary FBX claims (record end offsets, array
// lengths, nesting) and can crash, hang or allocate without bound on a
// corrupted file. validate_fbx_file() walks the whole record structure once,
// iteratively and in O(file size), and throws Error(kInvalidInput) naming the
// file and the byte offset of the first inconsistency. The same walk builds an
// FbxDocument, which the loader uses for what Assimp does not expose (rotation
// orders, node types, the take's time span) and the tests use as an
// independent reading of the file.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace motionsim::detail {

// Limits a file must respect to be handed to Assimp.
inline constexpr std::int64_t kMaxFbxFileBytes = std::int64_t{1} << 30;
inline constexpr std::int64_t kMaxFbxArrayBytes = std::int64_t{1} << 30;  // uncompressed
inline constexpr int kMaxFbxDepth = 64;  // Assimp's parser recurses per level
// deflate cannot expand by more than about 1032:1 (RFC 1951 worst case for a
// stream of maximal-length matches); a larger claim is a corrupted length.
inline constexpr std::int64_t kMaxDeflateRatio = 1032;

// FBX's time unit: 1 second = 46,186,158,000 ticks.
inline constexpr std::int64_t kFbxTicksPerSecond = 46186158000;

struct FbxProperty {
  char type = 0;  // FBX type code: Y C I F D L S R, arrays f d l i b
  std::int64_t offset = 0;  // file offset of the type code
  // Scalars (Y C I L, and F D as integers truncated): integer value.
  std::int64_t integer = 0;
  // Scalars F D (and integer types converted): floating value.
  double real = 0.0;
  // S and R: the raw bytes.
  std::string text;
  // Arrays: element count, encoding (0 raw, 1 zlib), bytes in the file and
  // where they start.
  std::uint32_t array_length = 0;
  std::uint32_t encoding = 0;
  std::uint32_t stored_bytes = 0;
  std::int64_t data_offset = 0;

  bool is_array() const { return type == 'f' || type == 'd' || type == 'l' || type == 'i' || type == 'b'; }
};

struct FbxRecord {
  std::string name;
  std::int64_t offset = 0;  // file offset of the record header
  std::vector<FbxProperty> properties;
  std::vector<int> children;  // indices into FbxDocument::records
};

struct FbxDocument {
  std::uint32_t version = 0;
  std::vector<FbxRecord> records;
  std::vector<int> top_level;

  // First direct child of `parent` (-1: top level) named `name`, or -1.
  int child(int parent, std::string_view name) const;
};

// True when `bytes` begins with the binary FBX magic.
bool is_binary_fbx(std::span<const std::uint8_t> bytes);

// Validates a binary FBX and returns its record tree. Throws
// Error(kInvalidInput) naming `path` and the byte offset on any structural
// problem. Array payloads are checked for size only, not decoded.
FbxDocument parse_binary_fbx(std::span<const std::uint8_t> bytes, const std::string& path);

// Basic sanity of an ASCII FBX: bounded size, text only (no NUL or other
// control bytes besides whitespace), balanced braces outside strings.
void validate_ascii_fbx(std::span<const std::uint8_t> bytes, const std::string& path);

// Reads the whole file, refusing files over kMaxFbxFileBytes before reading.
// Throws Error(kInvalidInput) naming `path`.
std::vector<std::uint8_t> read_fbx_bytes(const std::string& path);

// Decodes a raw (encoding 0) numeric array into doubles; returns false for a
// zlib-compressed array (the caller inflates those itself).
bool decode_raw_array(std::span<const std::uint8_t> bytes, const FbxProperty& property,
                      std::vector<double>& out_values);

// Decodes the element bytes of an array property (already inflated when it
// was compressed) into doubles.
void decode_array_elements(std::span<const std::uint8_t> element_bytes, char type,
                           std::vector<double>& out_values);

// Size in bytes of one element of an array type code (0 for non-arrays).
int fbx_array_element_size(char type);

}  // namespace motionsim::detail
