#pragma once
// The FBX record tree: the binary record walker (with its structural
// validation) and the document both file kinds are read into.
//
// parse_binary_fbx() walks the whole record structure of a binary FBX once,
// iteratively and in O(file size), trusting nothing the file claims (record
// end offsets, array lengths, nesting), and throws Error(kCorruptInput)
// naming the file and the byte offset of the first inconsistency. The ASCII
// parser (fbx_ascii.h) builds the same FbxDocument from text. The object
// graph (fbx_scene.h) is read from the document; the tests' reference reader
// uses the binary walk as its own starting point.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace motionsim::detail {

// Limits a file must respect to be read.
inline constexpr std::int64_t kMaxFbxFileBytes = std::int64_t{1} << 30;
inline constexpr std::int64_t kMaxFbxArrayBytes = std::int64_t{1} << 30;  // uncompressed
inline constexpr int kMaxFbxDepth = 64;                                   // nesting of records
// deflate cannot expand by more than about 1032:1 (RFC 1951 worst case for a
// stream of maximal-length matches); a larger claim is a corrupted length.
inline constexpr std::int64_t kMaxDeflateRatio = 1032;

// FBX's time unit: 1 second = 46,186,158,000 ticks.
inline constexpr std::int64_t kFbxTicksPerSecond = 46186158000;

struct FbxProperty {
  char type = 0;  // FBX type code: Y C I F D L S R, arrays f d l i b c (any lower-case letter)
  std::int64_t offset = 0;  // file offset of the type code
  // Scalars (Y C I L, and F D as integers truncated): integer value.
  std::int64_t integer = 0;
  // Scalars F D (and integer types converted): floating value.
  double real = 0.0;
  // S and R: the raw bytes.
  std::string text;
  // Arrays: element count, encoding (0 raw, 1 zlib, kInlineArray: ASCII, the
  // values in FbxDocument::inline_arrays[data_offset]), bytes in the file and
  // where they start.
  std::uint32_t array_length = 0;
  std::uint32_t encoding = 0;
  std::uint32_t stored_bytes = 0;
  std::int64_t data_offset = 0;

  bool is_array() const { return type >= 'a' && type <= 'z'; }
};

inline constexpr std::uint32_t kInlineArray = 2;

inline bool is_array_type_code(char type) { return type >= 'a' && type <= 'z'; }

struct FbxRecord {
  std::string name;
  std::int64_t offset = 0;  // file offset of the record header
  std::vector<FbxProperty> properties;
  std::vector<int> children;  // indices into FbxDocument::records
};

struct FbxDocument {
  std::uint32_t version = 0;
  bool ascii = false;
  // ASCII arrays, already parsed (binary arrays stay in the file's bytes).
  std::vector<std::vector<double>> inline_arrays;
  std::vector<FbxRecord> records;
  std::vector<int> top_level;

  // First direct child of `parent` (-1: top level) named `name`, or -1.
  int child(int parent, std::string_view name) const;
};

// True when `bytes` begins with the binary FBX magic.
bool is_binary_fbx(std::span<const std::uint8_t> bytes);

// Validates a binary FBX and returns its record tree. Throws
// Error(kCorruptInput) naming `path` and the byte offset on any structural
// problem. Array payloads are checked for size only, not decoded.
FbxDocument parse_binary_fbx(std::span<const std::uint8_t> bytes, const std::string& path);

// Reads the whole file, refusing files over kMaxFbxFileBytes before reading.
// Throws Error(kCorruptInput) naming `path`.
std::vector<std::uint8_t> read_fbx_bytes(const std::string& path);

// Decodes a raw (encoding 0) numeric array into doubles; returns false for a
// zlib-compressed array (the caller inflates those itself).
bool decode_raw_array(std::span<const std::uint8_t> bytes, const FbxProperty& property,
                      std::vector<double>& out_values);

// Decodes the element bytes of an array property (already inflated when it
// was compressed) into doubles.
void decode_array_elements(std::span<const std::uint8_t> element_bytes, char type,
                           std::vector<double>& out_values);

// Size in bytes of one element of an array type code (0 for non-arrays and
// for array types this reader does not know, whose bytes are skipped).
int fbx_array_element_size(char type);

}  // namespace motionsim::detail
