#include "serve/server_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "support/test_data.h"

namespace motionsim::testing {
namespace {

long status_field_kb(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

}  // namespace

ServerProcess::ServerProcess(const std::string& index, const std::vector<std::string>& args) {
  static int counter = 0;
  stderr_path_ =
      (std::filesystem::temp_directory_path() /
       ("motionsim-serve-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".err"))
          .string();
  int out[2];
  if (pipe(out) != 0) return;
  pid_ = fork();
  if (pid_ == 0) {
    dup2(out[1], STDOUT_FILENO);
    const int err = open(stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(err, STDERR_FILENO);
    close(out[0]);
    std::vector<std::string> argv = {cli_path().string(), "serve", index, "--port", "0"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> raw;
    for (std::string& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    execv(raw[0], raw.data());
    _exit(127);
  }
  close(out[1]);
  // The first line, within 20 s.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::string text;
  while (text.find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    pollfd p{out[0], POLLIN, 0};
    if (poll(&p, 1, 200) <= 0) continue;
    char buffer[256];
    const ssize_t n = read(out[0], buffer, sizeof buffer);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(out[0]);
  first_line_ = text.substr(0, text.find('\n'));
  std::smatch match;
  if (std::regex_search(first_line_, match, std::regex(R"(http://[^:/]+:(\d+)/)")))
    port_ = std::stoi(match[1].str());
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  std::error_code ignored;
  std::filesystem::remove(stderr_path_, ignored);
}

int ServerProcess::stop(int seconds) {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
  return -1;
}

std::string ServerProcess::stderr_text() const { return read_text_file(stderr_path_); }
long ServerProcess::rss_kb() const { return status_field_kb(pid_, "VmRSS"); }
long ServerProcess::peak_rss_kb() const { return status_field_kb(pid_, "VmHWM"); }

std::string bandai_dataset_dir() {
  const auto dir = source_dir().parent_path() / "shared" / "data" / "bandai-namco" / "dataset-2";
  return std::filesystem::is_directory(dir) ? dir.string() : std::string();
}

}  // namespace motionsim::testing
