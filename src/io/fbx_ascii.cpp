#include "io/fbx_ascii.h"

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

bool is_name_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '|' || c == '-' || c == '.';
}

bool starts_number(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.'; }

class AsciiParser {
 public:
  AsciiParser(std::span<const std::uint8_t> bytes, const std::string& path)
      : text_(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path_(path) {}

  FbxDocument run() {
    if (static_cast<std::int64_t>(text_.size()) > kMaxFbxFileBytes)
      fail("FBX file larger than 1 GiB");
    if (text_.empty()) throw_corrupt_input(path_, 0, "empty FBX file");
    doc_.ascii = true;
    for (const char c : text_) check_char(c);
    std::vector<int> open;  // records whose '{' block is being read
    while (true) {
      skip_space(true);
      if (at_ >= text_.size()) break;
      if (text_[at_] == '}') {
        if (open.empty()) fail("unbalanced '}' in ASCII FBX");
        open.pop_back();
        ++at_;
        continue;
      }
      const int index = read_record(open.empty() ? -1 : open.back());
      if (has_block_) {
        if (open.size() >= static_cast<std::size_t>(kMaxFbxDepth))
          fail("ASCII FBX blocks nested too deeply");
        open.push_back(index);
      }
    }
    if (!open.empty()) fail("ASCII FBX ends inside a block (missing '}')");
    check_version();
    return std::move(doc_);
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw_corrupt_input(path_, line_, reason);
  }

  void check_char(char c) const {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\t' && c != '\r' && c != '\n') {
      fail("not an FBX file (neither the binary FBX header nor text)");
    }
  }

  // Skips blanks and comments; newlines too when `newlines`.
  void skip_space(bool newlines) {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++at_;
      } else if (c == '\n' && newlines) {
        ++line_;
        ++at_;
      } else if (c == ';') {
        while (at_ < text_.size() && text_[at_] != '\n') {
          check_char(text_[at_]);
          ++at_;
        }
      } else {
        check_char(c);
        return;
      }
    }
  }

  std::string_view read_name() {
    const std::size_t begin = at_;
    while (at_ < text_.size() && is_name_char(text_[at_])) ++at_;
    return text_.substr(begin, at_ - begin);
  }

  // Reads NAME: properties [{]; sets has_block_ when a '{' block opens.
  int read_record(int parent) {
    FbxRecord record;
    record.offset = static_cast<std::int64_t>(at_);
    const std::string_view name = read_name();
    if (name.empty()) fail(std::string("expected a record name, found '") + text_[at_] + "'");
    if (at_ >= text_.size() || text_[at_] != ':')
      fail("expected ':' after '" + std::string(name) + "'");
    ++at_;
    record.name.assign(name);
    has_block_ = false;
    skip_space(false);
    bool first = true;
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n' || c == '}') break;
      if (c == '{') {
        ++at_;
        has_block_ = true;
        break;
      }
      if (c == ',') {  // (a leading ',' stands for an empty first value, as in "Content: ,")
        ++at_;
        skip_space(true);
      } else if (!first) {
        fail(std::string("expected ',' between properties of '") + record.name + "', found '" + c +
             "'");
      }
      first = false;
      read_property(record);
      skip_space(false);
    }
    const int index = static_cast<int>(doc_.records.size());
    doc_.records.push_back(std::move(record));
    if (parent < 0) {
      doc_.top_level.push_back(index);
    } else {
      doc_.records[parent].children.push_back(index);
    }
    return index;
  }

  void read_property(FbxRecord& record) {
    if (at_ >= text_.size()) fail("file ends inside the properties of '" + record.name + "'");
    FbxProperty property;
    property.offset = static_cast<std::int64_t>(at_);
    const char c = text_[at_];
    if (c == '"') {
      const std::size_t end = text_.find('"', at_ + 1);
      if (end == std::string_view::npos) fail("unterminated string");
      for (std::size_t i = at_ + 1; i < end; ++i) {
        if (text_[i] == '\n') fail("string runs past the end of its line");
        check_char(text_[i]);
      }
      property.type = 'S';
      property.text.assign(text_.substr(at_ + 1, end - at_ - 1));
      at_ = end + 1;
    } else if (c == '*') {
      read_array(record, property);
    } else if (starts_number(c)) {
      read_number(property);
    } else if (is_name_char(c)) {
      property.type = 'S';
      property.text.assign(read_name());
    } else {
      fail(std::string("unexpected character '") + c + "' in the properties of '" + record.name +
           "'");
    }
    record.properties.push_back(std::move(property));
  }

  // A number token; integers stay exact (type 'L'), others are 'D'.
  bool parse_number(double& out_real, std::int64_t& out_integer, bool& out_is_integer) {
    std::size_t end = at_;
    if (end < text_.size() && (text_[end] == '+' || text_[end] == '-')) ++end;
    bool integer = true;
    while (end < text_.size()) {
      const char d = text_[end];
      if (d >= '0' && d <= '9') {
        ++end;
      } else if (d == '.' || d == 'e' || d == 'E' ||
                 ((d == '+' || d == '-') && (text_[end - 1] == 'e' || text_[end - 1] == 'E'))) {
        integer = false;
        ++end;
      } else {
        break;
      }
    }
    std::size_t begin = at_;
    if (begin < end && text_[begin] == '+') ++begin;  // from_chars takes no '+'
    const char* first = text_.data() + begin;
    const char* last = text_.data() + end;
    if (first == last) return false;
    out_is_integer = false;
    if (integer) {
      const auto [ptr, ec] = std::from_chars(first, last, out_integer);
      if (ec == std::errc() && ptr == last) {
        out_is_integer = true;
        out_real = static_cast<double>(out_integer);
        at_ = end;
        return true;
      }
    }
    const auto [ptr, ec] = std::from_chars(first, last, out_real);
    if (ec != std::errc() || ptr != last) return false;
    out_integer = std::isfinite(out_real) && std::abs(out_real) < 9.2e18
                      ? static_cast<std::int64_t>(out_real)
                      : 0;
    at_ = end;
    return true;
  }

  void read_number(FbxProperty& property) {
    double real = 0.0;
    std::int64_t integer = 0;
    bool is_integer = false;
    if (!parse_number(real, integer, is_integer)) fail("malformed number");
    property.type = is_integer ? 'L' : 'D';
    property.real = real;
    property.integer = integer;
  }

  // *N { a: v, v, ... }
  void read_array(const FbxRecord& record, FbxProperty& property) {
    ++at_;  // '*'
    double declared_real = 0.0;
    std::int64_t declared = 0;
    bool is_integer = false;
    if (!parse_number(declared_real, declared, is_integer) || !is_integer || declared < 0) {
      fail("malformed array length in '" + record.name + "'");
    }
    skip_space(true);
    if (at_ >= text_.size() || text_[at_] != '{')
      fail("expected '{' after the array length of '" + record.name + "'");
    ++at_;
    skip_space(true);
    std::vector<double> values;
    // Nothing is reserved from the declared count: the values are counted as read.
    if (at_ < text_.size() && text_[at_] != '}') {
      if (read_name() != "a" || at_ >= text_.size() || text_[at_] != ':') {
        fail("expected 'a:' in the array of '" + record.name + "'");
      }
      ++at_;
      skip_space(true);
      while (at_ < text_.size() && text_[at_] != '}') {
        double real = 0.0;
        std::int64_t integer = 0;
        bool value_is_integer = false;
        if (!parse_number(real, integer, value_is_integer))
          fail("malformed number in the array of '" + record.name + "'");
        values.push_back(real);
        skip_space(true);
        if (at_ < text_.size() && text_[at_] == ',') {
          ++at_;
          skip_space(true);
        } else if (at_ < text_.size() && text_[at_] != '}') {
          fail("expected ',' or '}' in the array of '" + record.name + "'");
        }
      }
    }
    if (at_ >= text_.size())
      fail("ASCII FBX ends inside the array of '" + record.name + "' (missing '}')");
    ++at_;  // '}'
    if (static_cast<std::int64_t>(values.size()) != declared) {
      fail("array of '" + record.name + "' declares " + std::to_string(declared) +
           " values but holds " + std::to_string(values.size()));
    }
    property.type = 'd';
    property.encoding = kInlineArray;
    property.array_length = static_cast<std::uint32_t>(values.size());
    property.data_offset = static_cast<std::int64_t>(doc_.inline_arrays.size());
    doc_.inline_arrays.push_back(std::move(values));
  }

  void check_version() {
    const int header = doc_.child(-1, "FBXHeaderExtension");
    const int version = header < 0 ? -1 : doc_.child(header, "FBXVersion");
    if (version < 0 || doc_.records[version].properties.empty()) return;
    const std::int64_t value = doc_.records[version].properties[0].integer;
    doc_.version = value > 0 && value < 100000 ? static_cast<std::uint32_t>(value) : 0;
    if (value < 7000 || value >= 8000) {
      throw_unsupported(
          path_, "ASCII FBX version " + std::to_string(value) + " is not supported (expected 7.x)");
    }
  }

  std::string_view text_;
  const std::string& path_;
  std::size_t at_ = 0;
  int line_ = 1;
  bool has_block_ = false;
  FbxDocument doc_;
};

}  // namespace

FbxDocument parse_ascii_fbx(std::span<const std::uint8_t> text, const std::string& path) {
  return AsciiParser(text, path).run();
}

}  // namespace motionsim::detail
