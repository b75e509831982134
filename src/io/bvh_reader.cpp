// BVH reader: an own line-based parser (Assimp drops the authored channel
// values). The hierarchy is parsed iteratively with an explicit block stack,
// so nesting depth is bounded by a check, never by the call stack. Every
// count the file declares is validated before anything is allocated for it.

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "io/bvh_channels.h"
#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/skeleton/posed_frames.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{2} << 30;  // 2 GiB

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// A token as shown in a message: printable ASCII only (binary garbage must
// not end up raw in a terminal), cut after 40 characters.
std::string quoted(std::string_view token) {
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > 40) out += "...";
  out += "'";
  return out;
}

// Splits text into lines ending in LF or CRLF, counting them.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool next(std::string_view& out_line) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const std::size_t left = text_.size() - pos_;
    const void* newline = std::memchr(begin, '\n', left);
    std::size_t length =
        newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - begin) : left;
    pos_ += length + (newline ? 1 : 0);
    if (length > 0 && begin[length - 1] == '\r') --length;
    ++line_;
    out_line = std::string_view(begin, length);
    return true;
  }

  // 1-based number of the line last returned (clamped for absurdly long files).
  int line() const { return line_ > INT_MAX ? INT_MAX : static_cast<int>(line_); }
  std::size_t remaining_bytes() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
};

// Whitespace-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}

  std::optional<std::string_view> next() {
    rest_ = trim(rest_);
    if (rest_.empty()) return std::nullopt;
    std::size_t length = 0;
    while (length < rest_.size() && !is_blank(rest_[length])) ++length;
    const std::string_view token = rest_.substr(0, length);
    rest_.remove_prefix(length);
    return token;
  }

  // Everything left on the line, trimmed, and consumed.
  std::string_view take_rest() {
    const std::string_view out = trim(rest_);
    rest_ = {};
    return out;
  }

 private:
  std::string_view rest_;
};

// Larger magnitudes are no motion data; refusing them keeps forward
// kinematics and Euler unwrapping (differences of values) finite.
constexpr double kMaxMagnitude = 1e12;

// A frame line may be cheap text for a large allocation (joints without
// channels take no bytes but a full sample each); refuse claims above this
// many joint samples per byte of frame data, far above real files (about
// one sample per 30 bytes).
constexpr std::int64_t kMaxSamplesPerByte = 16;

enum class NumberStatus { kOk, kNotANumber, kNotFinite, kTooLarge };

NumberStatus parse_double(std::string_view token, double& out) {
  // from_chars rejects a leading '+', which some exporters write.
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+')
    token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  if (ec == std::errc::invalid_argument || ptr != end) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    // Overflow is an error; underflow (1e-400) is a legitimate tiny value,
    // which strtod rounds to zero or a denormal.
    const std::string copy(token);
    out = std::strtod(copy.c_str(), nullptr);
  }
  if (!std::isfinite(out)) return NumberStatus::kNotFinite;
  return std::abs(out) <= kMaxMagnitude ? NumberStatus::kOk : NumberStatus::kTooLarge;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& path) : text_(text), path_(path), lines_(text) {}

  Motion run() {
    if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF")
      lines_ = LineReader(text_.substr(3));
    parse_hierarchy();
    return parse_motion();
  }

 private:
  // One open '{' ... '}' block: a joint or an End Site.
  struct Block {
    int joint = 0;
    bool end_site = false;
    bool has_offset = false;
    bool has_channels = false;
  };
  enum class Pending { kNone, kJoint, kEndSite };

  [[noreturn]] void fail(const std::string& message) const {
    throw_corrupt_input(path_, lines_.line(), message);
  }

  std::string joint_label(int joint) const { return "joint '" + joints_[joint].name + "'"; }

  double number(std::string_view token, const char* what) const {
    double value = 0.0;
    const NumberStatus status = parse_double(token, value);
    if (status != NumberStatus::kOk) fail_number(status, token, what);
    return value;
  }

  [[noreturn]] void fail_number(NumberStatus status, std::string_view token,
                                const std::string& what) const {
    const char* reason = status == NumberStatus::kNotFinite ? " is not finite"
                         : status == NumberStatus::kTooLarge
                             ? " is out of range (magnitude above 1e12)"
                             : " is not a number";
    fail(what + ": " + quoted(token) + reason);
  }

  void parse_hierarchy() {
    std::string_view line;
    while (lines_.next(line)) {
      Tokens tokens(line);
      while (const auto token = tokens.next()) {
        if (handle_token(*token, tokens)) return;  // MOTION reached
      }
    }
    if (!seen_hierarchy_) throw_corrupt_input(path_, 0, "file is empty");
    if (pending_ != Pending::kNone) fail("file ends where '{' was expected");
    if (!stack_.empty()) {
      fail("file ends inside " + joint_label(stack_.back().joint) + " (missing '}')");
    }
    if (joints_.empty()) fail("file ends before ROOT");
    fail("file ends before MOTION");
  }

  // Returns true once the MOTION keyword has been consumed.
  bool handle_token(std::string_view token, Tokens& tokens) {
    if (pending_ != Pending::kNone) {
      if (token != "{") {
        fail("expected '{' after " +
             (pending_ == Pending::kEndSite ? std::string("End Site")
                                            : joint_label(static_cast<int>(joints_.size()) - 1)) +
             ", found " + quoted(token));
      }
      open_block();
      return false;
    }
    if (!seen_hierarchy_) {
      if (token != "HIERARCHY") fail("not a BVH file: expected HIERARCHY, found " + quoted(token));
      seen_hierarchy_ = true;
      return false;
    }
    if (stack_.empty()) {
      if (joints_.empty()) {
        if (token != "ROOT") fail("expected ROOT, found " + quoted(token));
        add_joint(-1, tokens, "ROOT");
        return false;
      }
      if (token == "ROOT") fail("a second ROOT: files with several skeletons are not supported");
      if (token != "MOTION") fail("expected MOTION after the hierarchy, found " + quoted(token));
      if (const auto extra = tokens.next()) fail("unexpected " + quoted(*extra) + " after MOTION");
      return true;
    }
    Block& top = stack_.back();
    if (token == "JOINT") {
      if (top.end_site) fail("an End Site cannot contain a JOINT");
      add_joint(top.joint, tokens, "JOINT");
    } else if (token == "End") {
      const auto site = tokens.next();
      if (!site || *site != "Site") fail("expected 'End Site'");
      if (top.end_site) fail("an End Site cannot contain another End Site");
      if (joints_[top.joint].end_site) fail(joint_label(top.joint) + " has a second End Site");
      pending_ = Pending::kEndSite;
    } else if (token == "OFFSET") {
      parse_offset(top, tokens);
    } else if (token == "CHANNELS") {
      parse_channels(top, tokens);
    } else if (token == "}") {
      if (!top.has_offset) {
        fail((top.end_site ? "End Site of " : std::string()) + joint_label(top.joint) +
             " has no OFFSET");
      }
      stack_.pop_back();
    } else if (token == "{") {
      fail("unexpected '{' (a block must follow JOINT or End Site)");
    } else if (token == "ROOT") {
      fail("ROOT inside a joint (expected JOINT)");
    } else if (token == "MOTION") {
      fail("MOTION inside " + joint_label(top.joint) + " (missing '}')");
    } else {
      fail("unknown keyword " + quoted(token));
    }
    return false;
  }

  void add_joint(int parent, Tokens& tokens, const char* keyword) {
    std::string_view name = tokens.take_rest();
    // "JOINT Hips {" puts the brace on the name's line.
    bool brace = false;
    if (!name.empty() && name.back() == '{') {
      name = trim(name.substr(0, name.size() - 1));
      brace = true;
    }
    if (name.empty()) fail(std::string(keyword) + " without a name");
    for (const char c : name) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte < 0x20 || byte == 0x7f)
        fail("joint name " + quoted(name) + " contains a control character");
    }
    if (static_cast<int>(joints_.size()) >= detail::kBvhMaxJoints) {
      fail("more than " + std::to_string(detail::kBvhMaxJoints) + " joints");
    }
    if (!names_.insert(std::string(name)).second)
      fail("joint name " + quoted(name) + " is used twice");
    JointDesc joint;
    joint.name = std::string(name);
    joint.parent = parent;
    joints_.push_back(std::move(joint));
    pending_ = Pending::kJoint;
    if (brace) open_block();
  }

  void open_block() {
    // An End Site cannot nest further, so it may sit one level below the limit.
    if (pending_ == Pending::kJoint && static_cast<int>(stack_.size()) >= detail::kBvhMaxDepth) {
      fail("hierarchy nested deeper than " + std::to_string(detail::kBvhMaxDepth) + " levels");
    }
    Block block;
    block.end_site = pending_ == Pending::kEndSite;
    block.joint = block.end_site ? stack_.back().joint : static_cast<int>(joints_.size()) - 1;
    stack_.push_back(block);
    pending_ = Pending::kNone;
  }

  void parse_offset(Block& top, Tokens& tokens) {
    if (top.has_offset) fail("a second OFFSET in " + joint_label(top.joint));
    Eigen::Vector3d offset;
    for (int axis = 0; axis < 3; ++axis) {
      const auto token = tokens.next();
      if (!token) fail("OFFSET needs 3 numbers on its line");
      offset[axis] = number(*token, "OFFSET");
    }
    if (const auto extra = tokens.next()) fail("OFFSET has more than 3 numbers: " + quoted(*extra));
    top.has_offset = true;
    if (top.end_site) {
      joints_[top.joint].end_site = offset;
    } else {
      joints_[top.joint].rest_offset = offset;
    }
  }

  void parse_channels(Block& top, Tokens& tokens) {
    if (top.end_site) fail("an End Site cannot have CHANNELS");
    if (top.has_channels) fail("a second CHANNELS in " + joint_label(top.joint));
    const auto count_token = tokens.next();
    if (!count_token) fail("CHANNELS needs a count");
    int count = -1;
    const char* end = count_token->data() + count_token->size();
    const auto [ptr, ec] = std::from_chars(count_token->data(), end, count);
    if (ec != std::errc() || ptr != end || count < 0 || count > 6) {
      fail("CHANNELS count must be 0 to 6, found " + quoted(*count_token));
    }
    std::vector<Channel>& channels = joints_[top.joint].channels;
    bool seen[6] = {false, false, false, false, false, false};
    for (int i = 0; i < count; ++i) {
      const auto name = tokens.next();
      if (!name)
        fail("CHANNELS announces " + std::to_string(count) + " channels but lists " +
             std::to_string(i));
      const auto channel = detail::parse_bvh_channel(*name);
      if (!channel) fail("unknown channel " + quoted(*name));
      if (seen[static_cast<int>(*channel)]) fail("channel " + quoted(*name) + " listed twice");
      seen[static_cast<int>(*channel)] = true;
      channels.push_back(*channel);
    }
    if (const auto extra = tokens.next()) {
      fail("CHANNELS announces " + std::to_string(count) +
           " channels but lists more: " + quoted(*extra));
    }
    top.has_channels = true;
  }

  // The next non-blank line, or fails with `what_missing`.
  std::string_view next_nonblank(const std::string& what_missing) {
    std::string_view line;
    while (lines_.next(line)) {
      if (!trim(line).empty()) return trim(line);
    }
    fail("file ends before " + what_missing + " (truncated MOTION block)");
  }

  // Matches "<words>:" at the start of `line` (words separated by blanks,
  // optional blanks before the colon) and returns what follows.
  static std::optional<std::string_view> after_label(
      std::string_view line, std::initializer_list<std::string_view> words) {
    bool first = true;
    for (const std::string_view word : words) {
      if (!first) {
        if (line.empty() || !is_blank(line.front())) return std::nullopt;
        line = trim(line);
      }
      first = false;
      if (line.substr(0, word.size()) != word) return std::nullopt;
      line.remove_prefix(word.size());
    }
    line = trim(line);
    if (line.empty() || line.front() != ':') return std::nullopt;
    return trim(line.substr(1));
  }

  Motion parse_motion() {
    int total_channels = 0;
    for (const JointDesc& joint : joints_)
      total_channels += static_cast<int>(joint.channels.size());
    if (total_channels == 0)
      fail("the hierarchy declares no channels, so frames cannot hold any values");

    const std::string_view frames_line = next_nonblank("'Frames:'");
    const auto frames_text = after_label(frames_line, {"Frames"});
    if (!frames_text) fail("expected 'Frames: <count>' after MOTION, found " + quoted(frames_line));
    std::int64_t frame_count = 0;
    {
      const char* end = frames_text->data() + frames_text->size();
      const auto [ptr, ec] = std::from_chars(frames_text->data(), end, frame_count);
      if (ec == std::errc::result_out_of_range)
        fail("frame count " + quoted(*frames_text) + " is out of range");
      if (ec != std::errc() || ptr != end)
        fail("frame count " + quoted(*frames_text) + " is not an integer");
    }
    if (frame_count == 0) fail("the file has zero frames");
    if (frame_count < 0) fail("frame count must be positive, found " + std::to_string(frame_count));
    const int frames_line_number = lines_.line();
    try {
      check_motion_size(frame_count, static_cast<std::int64_t>(joints_.size()), path_);
    } catch (const Error& error) {
      fail(error.message());
    }

    const std::string_view time_line = next_nonblank("'Frame Time:'");
    const auto time_text = after_label(time_line, {"Frame", "Time"});
    if (!time_text) fail("expected 'Frame Time: <seconds>', found " + quoted(time_line));
    const double frame_time = number(*time_text, "Frame Time");
    if (!(frame_time > 0.0)) fail("Frame Time must be positive, found " + quoted(*time_text));
    if (frame_time > 1e6)
      fail("Frame Time " + quoted(*time_text) + " is out of range (above 1e6 seconds)");
    const double fps = 1.0 / frame_time;
    if (!std::isfinite(fps)) fail("Frame Time " + quoted(*time_text) + " is too small");

    // Every value needs at least one character and one separator (the last
    // line may lack its newline): refuse counts the file cannot hold before
    // allocating for them.
    const std::int64_t bytes_per_frame = 2 * static_cast<std::int64_t>(total_channels);
    const auto remaining = static_cast<std::int64_t>(lines_.remaining_bytes());
    if (frame_count > (remaining + 1) / bytes_per_frame) {
      throw_corrupt_input(path_, frames_line_number,
                          "file announces " + std::to_string(frame_count) + " frames of " +
                              std::to_string(total_channels) + " values but only " +
                              std::to_string(remaining) + " bytes follow, too few to hold them");
    }
    const auto joint_count = static_cast<std::int64_t>(joints_.size());
    if (frame_count * joint_count > kMaxSamplesPerByte * remaining + (std::int64_t{1} << 16)) {
      throw_corrupt_input(path_, frames_line_number,
                          "file announces " + std::to_string(frame_count) + " frames of " +
                              std::to_string(joint_count) + " joints, more than " +
                              std::to_string(remaining) +
                              " bytes of frame data can plausibly describe");
    }

    auto skeleton = std::make_shared<const Skeleton>(finish_joints(), path_);
    Motion motion(skeleton, fps, static_cast<int>(frame_count), true);
    read_frames(motion, total_channels, frames_line_number);
    motion.unwrap_euler_curves();
    attach_posed_frames(motion);  // for the joint resolver's topology rule
    return motion;
  }

  std::vector<JointDesc> finish_joints() {
    for (JointDesc& joint : joints_)
      joint.euler_order = detail::euler_order_from_channels(joint.channels);
    return joints_;
  }

  void read_frames(Motion& motion, int total_channels, int frames_line_number) {
    const int frame_count = motion.frame_count();
    std::vector<double> row(static_cast<std::size_t>(total_channels));
    std::string_view line;
    int frame = 0;
    while (lines_.next(line)) {
      if (trim(line).empty()) continue;
      if (frame == frame_count) {
        fail("more frame lines than the " + std::to_string(frame_count) +
             " announced by 'Frames:' on line " + std::to_string(frames_line_number));
      }
      parse_row(line, row, frame);
      apply_row(motion, frame, row);
      ++frame;
    }
    if (frame < frame_count) {
      fail("file ends after " + std::to_string(frame) + " of the " + std::to_string(frame_count) +
           " frames announced by 'Frames:' on line " + std::to_string(frames_line_number));
    }
  }

  void parse_row(std::string_view line, std::vector<double>& row, int frame) const {
    Tokens tokens(line);
    std::size_t count = 0;
    while (const auto token = tokens.next()) {
      if (count < row.size()) {
        const NumberStatus status = parse_double(*token, row[count]);
        if (status != NumberStatus::kOk)
          fail_number(status, *token, "frame " + std::to_string(frame + 1));
      }
      ++count;
    }
    if (count != row.size()) {
      fail("frame " + std::to_string(frame + 1) + " has " + std::to_string(count) +
           " values, expected " + std::to_string(row.size()) + " (one per channel)");
    }
  }

  void apply_row(Motion& motion, int frame, const std::vector<double>& row) const {
    std::size_t column = 0;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const JointDesc& joint = joints_[j];
      Eigen::Vector3d translation = joint.rest_offset;
      EulerAngles angles;
      bool has_position = false;
      for (const Channel channel : joint.channels) {
        const double value = row[column++];
        if (detail::is_position(channel)) {
          // Absolute: the channel replaces the OFFSET component.
          translation[detail::channel_axis(channel)] = value;
          has_position = true;
        } else {
          angles.xyz_deg[detail::channel_axis(channel)] = value;
        }
      }
      const int joint_index = static_cast<int>(j);
      if (has_position) motion.translation(frame, joint_index) = translation;
      motion.set_euler(frame, joint_index, angles);
    }
  }

  std::string_view text_;
  const std::string& path_;
  LineReader lines_;
  bool seen_hierarchy_ = false;
  Pending pending_ = Pending::kNone;
  std::vector<Block> stack_;
  std::vector<JointDesc> joints_;
  std::unordered_set<std::string> names_;
};

}  // namespace

Motion parse_bvh(std::string_view text, const std::string& path_for_errors) {
  return Parser(text, path_for_errors).run();
}

Motion read_bvh_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw_not_found(path, "cannot open: no such file");
  if (fs::is_directory(status)) throw_unsupported(path, "cannot open: is a directory");
  if (!fs::is_regular_file(status)) throw_unsupported(path, "cannot open: not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw_not_found(path, "cannot open: " + ec.message());
  if (size > kMaxFileBytes) {
    throw_resource_limit(
        path, "file of " + std::to_string(size) + " bytes is larger than the 2 GiB limit");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_not_found(path, std::string("cannot open: ") + std::strerror(errno));
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size))
    throw_corrupt_input(path, 0, "read failed");
  return parse_bvh(text, path);
}

}  // namespace motionsim
