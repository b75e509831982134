#pragma once
// Ctrl-C and SIGTERM stop the server cleanly: the signals are blocked in
// every thread (so none is interrupted mid-request) and awaited by one
// thread, which calls `on_stop` once. SIGPIPE is ignored: a client that
// disconnects mid-response must not end the process.

#include <atomic>
#include <functional>
#include <thread>

namespace motionsim::cli::serve {

class StopSignals {
 public:
  // Call before any other thread is started, so all inherit the mask.
  explicit StopSignals(std::function<void(int signal)> on_stop);
  ~StopSignals();  // stops waiting (when no signal came) and joins
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace motionsim::cli::serve
