#include "serve/stop_signals.h"

#include <pthread.h>
#include <signal.h>

#include <ctime>

namespace motionsim::cli::serve {
namespace {

sigset_t stop_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

StopSignals::StopSignals(std::function<void(int)> on_stop) {
  signal(SIGPIPE, SIG_IGN);
  const sigset_t set = stop_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this, on_stop = std::move(on_stop)] {
    const sigset_t awaited = stop_set();
    const timespec tick{0, 200'000'000};
    while (!done_) {
      const int signal_number = sigtimedwait(&awaited, nullptr, &tick);
      if (signal_number > 0) {
        on_stop(signal_number);
        return;
      }
    }
  });
}

StopSignals::~StopSignals() {
  done_ = true;
  thread_.join();
}

}  // namespace motionsim::cli::serve
