#include "serve/server.h"

#include <malloc.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "motionsim/core/error.h"
#include "serve/connection_guard.h"
#include "serve/http.h"
#include "serve/http_error.h"
#include "serve/routes.h"
#include "serve/served_library.h"
#include "serve/stop_signals.h"
#include "serve/work_gate.h"

namespace motionsim::cli::serve {
namespace {

// glibc gives each thread that allocates its own malloc arena, up to 8 per
// core: with --workers 32 and the search threads, a server's freed memory
// stayed spread over ~16 arenas and its anonymous memory grew for minutes
// under load (23 -> 108 MB over 180 s of the docs/serve.md load test, still
// rising), with 2 arenas it levels off at about 33 MB after 20 s at the same
// throughput (docs/serve.md, "Under load"). Set before any thread starts.
constexpr int kMallocArenas = 2;

// httplib's pool, telling the connection guard which connections still wait
// for a worker.
class GuardedPool : public httplib::TaskQueue {
 public:
  GuardedPool(std::size_t workers, ConnectionGuard& guard) : pool_(workers), guard_(guard) {}
  void enqueue(std::function<void()> fn) override {
    guard_.queued();
    pool_.enqueue([this, fn = std::move(fn)] {
      guard_.taken();
      fn();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
  ConnectionGuard& guard_;
};

// Every API response says which connection it answered while its handler
// runs (ConnectionGuard), and carries the headers every response should.
void add_common_handling(httplib::Server& server, const ServeOptions& options) {
  httplib::Headers headers = {{"X-Content-Type-Options", "nosniff"},
                              {"Referrer-Policy", "no-referrer"}};
  if (!options.cors_origin.empty()) {
    headers.emplace("Access-Control-Allow-Origin", options.cors_origin);
    headers.emplace("Vary", "Origin");
  }
  server.set_default_headers(headers);
  if (!options.cors_origin.empty()) {
    server.Options(R"(/api/.*)", [](const httplib::Request&, httplib::Response& res) {
      res.set_header("Access-Control-Allow-Methods", "GET, POST, OPTIONS");
      res.set_header("Access-Control-Allow-Headers", "Content-Type");
      res.status = 204;
    });
  }
  // httplib's own refusals (no route 404, body too large 413, bad request
  // 400, ...) come with an empty body: give them the API's JSON.
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const int status = res.status;
    const char* message = status == 404   ? "no such route (see docs/serve.md)"
                          : status == 413 ? "the request body is larger than this server accepts"
                          : status == 405 ? "method not allowed"
                                          : "bad request";
    write_error(res, status, message);
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
        try {
          std::rethrow_exception(error);
        } catch (...) {
          answer_current_exception(res, {});
        }
      });
}

}  // namespace

void run_server(const ServeOptions& options) {
  check_serve_options(options);
  const auto started = std::chrono::steady_clock::now();
#ifdef M_ARENA_MAX
  (void)mallopt(M_ARENA_MAX, kMallocArenas);
#endif
  // Before any thread exists, so every thread inherits the blocked signals.
  std::unique_ptr<httplib::Server> server = std::make_unique<httplib::Server>();
  StopSignals signals([&server](int signal_number) {
    std::cerr << "motionsim serve: " << (signal_number == SIGINT ? "interrupted" : "terminated")
              << ", finishing the requests in flight\n";
    // httplib's stop() does nothing before listen has begun: a signal that
    // comes right after the URL is printed waits for it (at most 5 s).
    for (int i = 0; i < 100 && !server->is_running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    server->stop();
  });

  const ServedLibrary library(options.index);
  if (!is_loopback_host(options.host)) {
    std::cerr << "motionsim serve: warning: listening on " << options.host
              << ", not loopback: anyone who can reach it can read the library and run "
                 "searches (there is no authentication)\n";
  }
  WorkGate gate(static_cast<std::size_t>(options.searches),
                static_cast<std::size_t>(options.queue));

  const time_t timeout = options.request_timeout_s;
  server->set_read_timeout(std::min<time_t>(timeout, 5), 0);
  server->set_write_timeout(std::min<time_t>(timeout, 5), 0);
  server->set_keep_alive_timeout(std::min<time_t>(timeout, 5));
  server->set_keep_alive_max_count(100);
  server->set_payload_max_length(static_cast<std::size_t>(options.max_upload_mb) << 20);
  add_common_handling(*server, options);
  // SO_REUSEADDR only (a restart may bind at once), not httplib's default
  // SO_REUSEPORT, which would let a second server share the port unnoticed.
  // The callback sees the listening socket (httplib calls it for that one
  // only), kept to widen its backlog below.
  socket_t listening = INVALID_SOCKET;
  server->set_socket_options([&listening](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    listening = sock;
  });

  const int port = options.port == 0
                       ? server->bind_to_any_port(options.host)
                       : (server->bind_to_port(options.host, options.port) ? options.port : -1);
  if (port < 0) {
    throw Error(ErrorKind::kInvalidArgument, "cannot listen on " + options.host + ":" +
                                                 std::to_string(options.port) +
                                                 " (in use, or not an address of this machine)");
  }
  // httplib 0.11 listens with a backlog of 5 (CPPHTTPLIB_LISTEN_BACKLOG,
  // compiled into Debian's library): 32 clients connecting at once overflowed
  // it (the kernel's ListenOverflows counter rose by 6 at the start of every
  // load run), and a connection whose handshake the kernel had dropped now
  // and then lost its first request (the load test's "no reply" on a fresh
  // connection). listen() again on a listening socket only resizes its queue.
  if (listening != INVALID_SOCKET) (void)::listen(listening, SOMAXCONN);
  ConnectionGuard guard(port, std::chrono::seconds(options.request_timeout_s));
  const std::size_t workers = static_cast<std::size_t>(options.workers);
  server->new_task_queue = [workers, &guard] { return new GuardedPool(workers, guard); };
  ServeContext context{options, library, gate, guard};
  add_clip_routes(*server, context);
  add_search_routes(*server, context);
  add_view_routes(*server, context);
  add_page_routes(*server, context);

  const bool v6 = options.host.find(':') != std::string::npos;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << "motionsim serve: http://" << (v6 ? "[" : "") << options.host << (v6 ? "]" : "")
            << ":" << port << "/ (" << library.size() << " clips, ready in "
            << static_cast<int>(seconds * 1000) << " ms; Ctrl-C stops)" << std::endl;
  server->listen_after_bind();
  std::cerr << "motionsim serve: stopped (" << guard.cut() << " slow connections cut, "
            << gate.refused() << " requests refused as busy)\n";
}

}  // namespace motionsim::cli::serve
