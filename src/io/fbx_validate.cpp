#include "io/fbx_validate.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

constexpr std::array<char, 21> kMagic = {'K', 'a', 'y', 'd', 'a', 'r', 'a', ' ', 'F', 'B', 'X',
                                         ' ', 'B', 'i', 'n', 'a', 'r', 'y', ' ', ' ', '\0'};
constexpr std::int64_t kHeaderBytes = 27;  // magic, 0x1A 0x00, uint32 version
constexpr std::uint32_t kMinVersion = 7100;
constexpr std::uint32_t kMaxVersion = 7700;
constexpr std::uint32_t kFirstWideVersion = 7500;  // 64-bit record offsets from here on

[[noreturn]] void fail_at(const std::string& path, std::int64_t offset, const std::string& reason) {
  throw_corrupt_input(path, 0,
                      "corrupted binary FBX at byte " + std::to_string(offset) + ": " + reason);
}

template <typename T>
T load(std::span<const std::uint8_t> bytes, std::int64_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;  // FBX is little-endian, as is every platform we build on
}

// One open record whose children are being read.
struct OpenRecord {
  int index;
  std::int64_t children_end;  // where the null sentinel record starts
  std::int64_t end;
};

class BinaryWalker {
 public:
  BinaryWalker(std::span<const std::uint8_t> bytes, const std::string& path)
      : bytes_(bytes), path_(path) {}

  FbxDocument run() {
    const auto size = static_cast<std::int64_t>(bytes_.size());
    if (size > kMaxFbxFileBytes) throw_resource_limit(path_, "FBX file larger than 1 GiB");
    if (size < kHeaderBytes || !is_binary_fbx(bytes_))
      fail_at(path_, 0, "missing 'Kaydara FBX Binary' header");
    doc_.version = load<std::uint32_t>(bytes_, 23);
    if (doc_.version < kMinVersion || doc_.version > kMaxVersion) {
      throw_unsupported(path_, "unsupported FBX version " + std::to_string(doc_.version) +
                                   " (expected 7100 to 7700)");
    }
    wide_ = doc_.version >= kFirstWideVersion;
    record_header_ = wide_ ? 25 : 13;

    std::int64_t pos = kHeaderBytes;
    std::vector<OpenRecord> open;
    while (true) {
      if (open.empty()) {
        // Top level: records until a null record; the footer after it is ignored.
        if (size - pos < record_header_)
          fail_at(path_, pos, "file ends before the closing null record");
        if (read_offset(pos) == 0) break;
        pos = read_record(pos, size, -1, open);
        continue;
      }
      const OpenRecord& top = open.back();
      if (pos == top.children_end) {
        for (std::int64_t i = pos; i < top.end; ++i) {
          if (bytes_[i] != 0) fail_at(path_, i, "nested record list not closed by a null record");
        }
        pos = top.end;
        open.pop_back();
        continue;
      }
      if (top.children_end - pos < record_header_) fail_at(path_, pos, "truncated nested record");
      if (read_offset(pos) == 0) fail_at(path_, pos, "null record inside a nested record list");
      pos = read_record(pos, top.children_end, top.index, open);
    }
    return std::move(doc_);
  }

 private:
  std::uint64_t read_offset(std::int64_t pos) const {
    return wide_ ? load<std::uint64_t>(bytes_, pos) : load<std::uint32_t>(bytes_, pos);
  }

  // Reads the record at `pos` that must end by `limit`; returns where reading continues.
  std::int64_t read_record(std::int64_t pos, std::int64_t limit, int parent,
                           std::vector<OpenRecord>& open) {
    const int field = wide_ ? 8 : 4;
    const std::uint64_t end = read_offset(pos);
    const std::uint64_t property_count = read_offset(pos + field);
    const std::uint64_t property_bytes = read_offset(pos + 2 * field);
    const std::uint8_t name_length = bytes_[pos + 3 * field];
    const std::int64_t name_at = pos + record_header_;
    if (end > static_cast<std::uint64_t>(limit)) {
      fail_at(path_, pos,
              "record end offset " + std::to_string(end) + " beyond its enclosing block (ends at " +
                  std::to_string(limit) + ")");
    }
    const auto end_at = static_cast<std::int64_t>(end);
    if (name_length > end_at - name_at) fail_at(path_, pos, "record name runs past the record end");
    const std::int64_t properties_at = name_at + name_length;
    if (property_bytes > static_cast<std::uint64_t>(end_at - properties_at)) {
      fail_at(
          path_, pos,
          "property list length " + std::to_string(property_bytes) + " runs past the record end");
    }
    const std::int64_t properties_end = properties_at + static_cast<std::int64_t>(property_bytes);
    // Every property takes at least two bytes, so this bounds the loop below.
    if (property_count > property_bytes / 2 + 1) {
      fail_at(path_, pos,
              "property count " + std::to_string(property_count) + " exceeds the property list");
    }
    if (open.size() >= static_cast<std::size_t>(kMaxFbxDepth))
      fail_at(path_, pos, "records nested too deeply");

    FbxRecord record;
    record.name.assign(reinterpret_cast<const char*>(bytes_.data() + name_at), name_length);
    record.offset = pos;
    record.properties.reserve(static_cast<std::size_t>(property_count));
    std::int64_t at = properties_at;
    for (std::uint64_t i = 0; i < property_count; ++i)
      at = read_property(at, properties_end, record);
    if (at != properties_end)
      fail_at(path_, at, "property list length does not match its properties");

    const int index = static_cast<int>(doc_.records.size());
    doc_.records.push_back(std::move(record));
    if (parent < 0) {
      doc_.top_level.push_back(index);
    } else {
      doc_.records[parent].children.push_back(index);
    }
    if (end_at == properties_end) return end_at;
    if (end_at - properties_end < record_header_)
      fail_at(path_, properties_end, "nested block without room for its null record");
    open.push_back({index, end_at - record_header_, end_at});
    return properties_end;
  }

  std::int64_t read_property(std::int64_t at, std::int64_t end, FbxRecord& record) {
    if (at >= end) fail_at(path_, at, "property list ends before its declared property count");
    FbxProperty property;
    property.type = static_cast<char>(bytes_[at]);
    property.offset = at;
    const std::int64_t value_at = at + 1;
    const std::int64_t room = end - value_at;
    auto need = [&](std::int64_t n) {
      if (room < n)
        fail_at(path_, at,
                std::string("property '") + property.type + "' runs past the property list");
    };
    std::int64_t next = 0;
    switch (property.type) {
      case 'Y':
        need(2);
        property.integer = load<std::int16_t>(bytes_, value_at);
        next = value_at + 2;
        break;
      case 'C':
        need(1);
        property.integer = bytes_[value_at];
        next = value_at + 1;
        break;
      case 'I':
        need(4);
        property.integer = load<std::int32_t>(bytes_, value_at);
        next = value_at + 4;
        break;
      case 'L':
        need(8);
        property.integer = load<std::int64_t>(bytes_, value_at);
        next = value_at + 8;
        break;
      case 'F':
        need(4);
        property.real = load<float>(bytes_, value_at);
        next = value_at + 4;
        break;
      case 'D':
        need(8);
        property.real = load<double>(bytes_, value_at);
        next = value_at + 8;
        break;
      case 'S':
      case 'R': {
        need(4);
        const std::uint32_t length = load<std::uint32_t>(bytes_, value_at);
        if (length > room - 4)
          fail_at(path_, at,
                  "string length " + std::to_string(length) + " runs past the property list");
        property.text.assign(reinterpret_cast<const char*>(bytes_.data() + value_at + 4), length);
        next = value_at + 4 + length;
        break;
      }
      default: {
        if (!is_array_type_code(property.type)) {
          const auto code = static_cast<unsigned>(bytes_[at]);
          fail_at(path_, at, "unknown property type code " + std::to_string(code));
        }
        need(12);
        property.array_length = load<std::uint32_t>(bytes_, value_at);
        property.encoding = load<std::uint32_t>(bytes_, value_at + 4);
        property.stored_bytes = load<std::uint32_t>(bytes_, value_at + 8);
        property.data_offset = value_at + 12;
        // An array type this reader does not know (e.g. 'c', bytes): its
        // element size is unknown, so its stored bytes are skipped unchecked.
        const int element_size = fbx_array_element_size(property.type);
        const std::int64_t element_bytes =
            static_cast<std::int64_t>(property.array_length) * element_size;
        if (property.stored_bytes > room - 12) {
          fail_at(path_, at,
                  "array data length " + std::to_string(property.stored_bytes) +
                      " runs past the property list");
        }
        if (element_bytes > kMaxFbxArrayBytes)
          fail_at(path_, at, "array of " + std::to_string(element_bytes) + " bytes exceeds 1 GiB");
        if (property.encoding == 0) {
          if (element_size > 0 && element_bytes != property.stored_bytes) {
            fail_at(path_, at,
                    "raw array of " + std::to_string(property.array_length) +
                        " elements stored in " + std::to_string(property.stored_bytes) + " bytes");
          }
        } else if (property.encoding == 1) {
          if (element_bytes > kMaxDeflateRatio * property.stored_bytes + 64) {
            fail_at(path_, at,
                    "compressed array claims " + std::to_string(element_bytes) + " bytes from " +
                        std::to_string(property.stored_bytes) + " stored bytes");
          }
        } else {
          fail_at(path_, at, "unknown array encoding " + std::to_string(property.encoding));
        }
        next = property.data_offset + property.stored_bytes;
        break;
      }
    }
    if (property.type != 'F' && property.type != 'D')
      property.real = static_cast<double>(property.integer);
    record.properties.push_back(std::move(property));
    return next;
  }

  std::span<const std::uint8_t> bytes_;
  const std::string& path_;
  FbxDocument doc_;
  bool wide_ = false;
  std::int64_t record_header_ = 13;
};

}  // namespace

int FbxDocument::child(int parent, std::string_view name) const {
  const std::vector<int>& list = parent < 0 ? top_level : records[parent].children;
  for (int index : list) {
    if (records[index].name == name) return index;
  }
  return -1;
}

int fbx_array_element_size(char type) {
  switch (type) {
    case 'f':
    case 'i':
      return 4;
    case 'd':
    case 'l':
      return 8;
    case 'b':
    case 'c':
      return 1;
    default:
      return 0;
  }
}

bool is_binary_fbx(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= kMagic.size() &&
         std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) == 0;
}

FbxDocument parse_binary_fbx(std::span<const std::uint8_t> bytes, const std::string& path) {
  return BinaryWalker(bytes, path).run();
}

std::vector<std::uint8_t> read_fbx_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw_not_found(path, "cannot open file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw_corrupt_input(path, 0, "cannot determine the file size");
  if (size > kMaxFbxFileBytes) throw_resource_limit(path, "FBX file larger than 1 GiB");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw_corrupt_input(path, 0, "cannot read file");
  return bytes;
}

void decode_array_elements(std::span<const std::uint8_t> element_bytes, char type,
                           std::vector<double>& out_values) {
  const int size = fbx_array_element_size(type);
  out_values.clear();
  if (size == 0) return;
  const std::size_t count = element_bytes.size() / static_cast<std::size_t>(size);
  out_values.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto at = static_cast<std::int64_t>(i) * size;
    switch (type) {
      case 'f':
        out_values.push_back(load<float>(element_bytes, at));
        break;
      case 'd':
        out_values.push_back(load<double>(element_bytes, at));
        break;
      case 'l':
        out_values.push_back(static_cast<double>(load<std::int64_t>(element_bytes, at)));
        break;
      case 'i':
        out_values.push_back(load<std::int32_t>(element_bytes, at));
        break;
      default:
        out_values.push_back(element_bytes[at]);
        break;  // 'b', 'c'
    }
  }
}

bool decode_raw_array(std::span<const std::uint8_t> bytes, const FbxProperty& property,
                      std::vector<double>& out_values) {
  if (!property.is_array() || property.encoding != 0) return false;
  decode_array_elements(
      bytes.subspan(static_cast<std::size_t>(property.data_offset), property.stored_bytes),
      property.type, out_values);
  return true;
}

}  // namespace motionsim::detail
