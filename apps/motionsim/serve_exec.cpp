#include "serve_exec.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "motionsim/core/error.h"

namespace motionsim::cli {

void exec_serve_executable(char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) {
    throw Error(ErrorKind::kInternal, "cannot find the running executable to start " +
                                          std::string(kServeExecutable) +
                                          " beside it: /proc/self/exe: " + ec.message());
  }
  const std::string server = (self.parent_path() / kServeExecutable).string();
  if (::access(server.c_str(), X_OK) != 0) {
    const int reason = errno;
    throw Error(ErrorKind::kNotFound,
                std::string(reason == ENOENT ? "not found" : std::strerror(reason)) +
                    "; `motionsim serve` runs this server executable, installed beside "
                    "motionsim (reinstall motionsim, or build the target motionsim_serve)",
                server);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  argv[0] = const_cast<char*>(server.c_str());
  ::execv(server.c_str(), argv);
  const int reason = errno;
  throw Error(ErrorKind::kInternal, std::string("cannot run it: ") + std::strerror(reason), server);
}

}  // namespace motionsim::cli
