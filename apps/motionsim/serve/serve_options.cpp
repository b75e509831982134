#include "serve/serve_options.h"

#include <arpa/inet.h>

#include "motionsim/core/error.h"

namespace motionsim::cli::serve {
namespace {

void at_least(int value, int minimum, const char* flag) {
  if (value < minimum) {
    throw_invalid_argument(std::string(flag) + " must be at least " + std::to_string(minimum) +
                           ", got " + std::to_string(value));
  }
}

}  // namespace

void check_serve_options(const ServeOptions& options) {
  if (options.port < 0 || options.port > 65535)
    throw_invalid_argument("--port must be 0 (any free port) to 65535, got " +
                           std::to_string(options.port));
  at_least(options.threads, 0, "--threads");
  at_least(options.workers, 1, "--workers");
  at_least(options.searches, 1, "--searches");
  at_least(options.queue, 0, "--queue");
  at_least(options.max_upload_mb, 1, "--max-upload-mb");
  if (options.max_upload_mb > 4096)
    throw_invalid_argument("--max-upload-mb must be at most 4096, got " +
                           std::to_string(options.max_upload_mb));
  at_least(options.request_timeout_s, 1, "--request-timeout");
  if (options.host.empty()) throw_invalid_argument("--host must not be empty");
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  return false;
}

}  // namespace motionsim::cli::serve
