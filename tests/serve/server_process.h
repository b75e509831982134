#pragma once
// A `motionsim serve` process for the API tests: started on a free loopback
// port (--port 0), its URL read from its first line of output, stopped by
// SIGTERM (or killed when a test failed first). Its stderr goes to a file
// the tests read.

#include <sys/types.h>

#include <string>
#include <vector>

namespace motionsim::testing {

class ServerProcess {
 public:
  // Starts `motionsim serve INDEX ARGS...` and waits (at most 20 s) for its URL.
  ServerProcess(const std::string& index, const std::vector<std::string>& args = {});
  ~ServerProcess();  // SIGKILL when still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  bool started() const { return port_ > 0; }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  const std::string& first_line() const { return first_line_; }

  // SIGTERM, then waits at most `seconds`; the exit status (-1: had to kill).
  int stop(int seconds = 20);
  std::string stderr_text() const;
  // The server's resident and peak memory now (kB), from /proc.
  long rss_kb() const;
  long peak_rss_kb() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string first_line_;
  std::string stderr_path_;
};

// The Bandai Namco subset (dataset-2) next to the project, or empty.
std::string bandai_dataset_dir();

}  // namespace motionsim::testing

// Skips outside CI, fails under CI=true, when the Bandai subset is absent.
#define MOTIONSIM_REQUIRE_BANDAI_DATA()                                                      \
  do {                                                                                       \
    if (::motionsim::testing::bandai_dataset_dir().empty()) {                                \
      if (::motionsim::testing::running_under_ci())                                          \
        FAIL() << "CI=true but ../shared/data/bandai-namco/dataset-2 is missing";            \
      GTEST_SKIP() << "../shared/data/bandai-namco/dataset-2 not found next to the project"; \
    }                                                                                        \
  } while (0)
