#pragma once
// What `motionsim serve` is started with: the flags, translated (defaults
// here, once; the checks in check_serve_options).

#include <string>

namespace motionsim::cli::serve {

struct ServeOptions {
  std::string index;               // the .msidx to serve, opened once
  std::string host = "127.0.0.1";  // loopback unless another address is given
  int port = 8080;                 // 0: any free port (printed)
  int threads = 0;                 // the search engine's threads per search (0: all cores)
  int workers = 32;                // connections served at once
  int searches = 2;                // searches (and motion loads) run at once
  int queue = 32;                  // searches waiting beyond those; more get 503
  int max_upload_mb = 64;          // request bodies above this get 413
  int request_timeout_s = 20;      // to read a request, or to write a response, at most
  std::string cors_origin;         // empty: no CORS headers at all
};

// Throws Error(kInvalidArgument) for a value out of range (flag names: it is the
// CLI's own input).
void check_serve_options(const ServeOptions& options);

// Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool is_loopback_host(const std::string& host);

}  // namespace motionsim::cli::serve
