#include "io/isolated_load.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <mutex>
#include <string_view>
#include <vector>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

// ---- A flat byte encoding of a Motion (same binary on both ends of the pipe).

class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    out_.insert(out_.end(), bytes, bytes + sizeof(T));
  }
  void put_string(std::string_view text) {
    put<std::uint64_t>(text.size());
    out_.insert(out_.end(), text.begin(), text.end());
  }
  void put_doubles(const double* values, std::size_t count) {
    const auto* bytes = reinterpret_cast<const char*>(values);
    out_.insert(out_.end(), bytes, bytes + count * sizeof(double));
  }
  const std::vector<char>& bytes() const { return out_; }

 private:
  std::vector<char> out_;
};

class Reader {
 public:
  Reader(const std::vector<char>& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  template <typename T>
  T get() {
    T value;
    take(&value, sizeof(T));
    return value;
  }
  std::string get_string() {
    const auto size = get<std::uint64_t>();
    if (size > bytes_.size() - at_) broken();
    std::string text(bytes_.data() + at_, size);
    at_ += size;
    return text;
  }
  void get_doubles(double* values, std::size_t count) { take(values, count * sizeof(double)); }

 private:
  void take(void* out, std::size_t size) {
    if (size > bytes_.size() - at_) broken();
    std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  [[noreturn]] void broken() { throw_invalid_input(path_, 0, "the FBX import process returned incomplete data"); }
  const std::vector<char>& bytes_;
  const std::string& path_;
  std::size_t at_ = 0;
};

constexpr char kOk = 'M';
constexpr char kFailed = 'E';

void encode_motion(const Motion& motion, Writer& out) {
  out.put(kOk);
  const Skeleton& skeleton = motion.skeleton();
  out.put(motion.fps());
  out.put(motion.frame_count());
  out.put(motion.has_euler());
  out.put(skeleton.joint_count());
  for (const JointDesc& joint : skeleton.descs()) {
    out.put_string(joint.name);
    out.put(joint.parent);
    out.put_doubles(joint.rest_offset.data(), 3);
    out.put(joint.euler_order);
    out.put_doubles(joint.pre_rotation.coeffs().data(), 4);
    out.put(joint.end_site.has_value());
    const Eigen::Vector3d end = joint.end_site.value_or(Eigen::Vector3d::Zero());
    out.put_doubles(end.data(), 3);
    out.put_string(std::string_view(reinterpret_cast<const char*>(joint.channels.data()), joint.channels.size()));
  }
  for (const Eigen::Quaterniond& q : motion.all_rotations()) out.put_doubles(q.coeffs().data(), 4);
  for (const Eigen::Vector3d& t : motion.all_translations()) out.put_doubles(t.data(), 3);
  for (const EulerAngles& e : motion.all_euler()) out.put_doubles(e.xyz_deg.data(), 3);
}

Motion decode_motion(Reader& in, const std::string& path) {
  const auto fps = in.get<double>();
  const auto frames = in.get<int>();
  const auto has_euler = in.get<bool>();
  const auto joint_count = in.get<int>();
  check_motion_size(frames, joint_count, path);
  std::vector<JointDesc> joints(static_cast<std::size_t>(joint_count));
  for (JointDesc& joint : joints) {
    joint.name = in.get_string();
    joint.parent = in.get<int>();
    in.get_doubles(joint.rest_offset.data(), 3);
    joint.euler_order = in.get<EulerOrder>();
    in.get_doubles(joint.pre_rotation.coeffs().data(), 4);
    const bool has_end = in.get<bool>();
    Eigen::Vector3d end;
    in.get_doubles(end.data(), 3);
    if (has_end) joint.end_site = end;
    const std::string channels = in.get_string();
    for (char c : channels) joint.channels.push_back(static_cast<Channel>(c));
  }
  Motion motion(std::make_shared<const Skeleton>(std::move(joints), path), fps, frames, has_euler);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < joint_count; ++j) in.get_doubles(motion.rotation(f, j).coeffs().data(), 4);
  }
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < joint_count; ++j) in.get_doubles(motion.translation(f, j).data(), 3);
  }
  if (has_euler) {
    for (int f = 0; f < frames; ++f) {
      for (int j = 0; j < joint_count; ++j) in.get_doubles(motion.euler(f, j).xyz_deg.data(), 3);
    }
  }
  return motion;
}

// ---- The child: run the loader, write the result, leave without running
// any of the parent's exit handlers.

[[noreturn]] void run_child(int out_fd, const std::function<Motion()>& load) {
  // A crash here must not leave a core file behind.
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  // Assimp prints its own assertion text before aborting; the parent reports
  // the failure as one line of its own, so the child's stderr is silenced.
  const int null_fd = ::open("/dev/null", O_WRONLY);
  if (null_fd >= 0) {
    ::dup2(null_fd, STDERR_FILENO);
    ::close(null_fd);
  }
  Writer out;
  try {
    encode_motion(load(), out);
  } catch (const Error& e) {
    out = Writer();
    out.put(kFailed);
    out.put(static_cast<int>(e.code()));
    out.put(e.line());
    out.put_string(e.message());
  } catch (const std::exception& e) {
    out = Writer();
    out.put(kFailed);
    out.put(static_cast<int>(ErrorCode::kInvalidInput));
    out.put(0);
    out.put_string(std::string("cannot read the FBX file: ") + e.what());
  }
  const std::vector<char>& bytes = out.bytes();
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(out_fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);
    written += static_cast<std::size_t>(n);
  }
  _exit(0);
}

// ---- The parent: collect everything the child writes, within the timeout.

bool read_all(int fd, std::vector<char>& out, std::chrono::steady_clock::time_point deadline) {
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd waiting{fd, POLLIN, 0};
    const int ready = ::poll(&waiting, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return false;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;  // end of data (or an error: the exit status tells)
    out.insert(out.end(), buffer, buffer + n);
  }
}

}  // namespace

Motion load_in_child_process(const std::string& path, const std::function<Motion()>& load,
                             std::chrono::milliseconds timeout) {
  // One child at a time: two loads forking at once would each copy the
  // other's half-finished state into their child.
  static std::mutex fork_mutex;
  std::lock_guard lock(fork_mutex);
  int fds[2];
  if (::pipe(fds) != 0) throw_invalid_input(path, 0, std::string("cannot start the FBX import: ") + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw_invalid_input(path, 0, std::string("cannot start the FBX import: ") + std::strerror(errno));
  }
  if (child == 0) {
    ::close(fds[0]);
    run_child(fds[1], load);
  }
  ::close(fds[1]);
  std::vector<char> bytes;
  const bool finished = read_all(fds[0], bytes, std::chrono::steady_clock::now() + timeout);
  ::close(fds[0]);
  if (!finished) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!finished) {
    throw_invalid_input(path, 0,
                        "the FBX import did not finish within " + std::to_string(timeout.count() / 1000) +
                            " s; the file is probably corrupted");
  }
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    throw_invalid_input(path, 0,
                        "the FBX importer (Assimp) crashed on this file (signal " + std::to_string(signal) + ", " +
                            strsignal(signal) + "); the file is probably corrupted");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.empty()) {
    throw_invalid_input(path, 0, "the FBX import process failed without a result");
  }
  Reader in(bytes, path);
  const char kind = in.get<char>();
  if (kind == kFailed) {
    const auto code = static_cast<ErrorCode>(in.get<int>());
    const int line = in.get<int>();
    const std::string message = in.get_string();
    throw Error(code, message, path, line);
  }
  if (kind != kOk) throw_invalid_input(path, 0, "the FBX import process returned unreadable data");
  return decode_motion(in, path);
}

}  // namespace motionsim::detail
