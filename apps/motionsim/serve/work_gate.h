#pragma once
// The bounded queue in front of the heavy work (searches, motion loads,
// viewer pages): at most `running` at once, at most `waiting` more queued;
// a request beyond that is refused at once (503) instead of holding memory
// and a connection for an unbounded time.

#include <condition_variable>
#include <cstddef>
#include <mutex>

namespace motionsim::cli::serve {

class WorkGate {
 public:
  WorkGate(std::size_t running, std::size_t waiting);

  // A place to run: `admitted()` is false when the queue was full (nothing
  // to release then). Waits while all running places are taken.
  class Ticket {
   public:
    explicit Ticket(WorkGate& gate);
    ~Ticket();
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    bool admitted() const { return admitted_; }

   private:
    WorkGate& gate_;
    bool admitted_ = false;
  };

  std::size_t running() const;
  std::size_t waiting() const;
  std::size_t refused() const;  // since start

 private:
  mutable std::mutex mutex_;
  std::condition_variable free_;
  const std::size_t max_running_, max_waiting_;
  std::size_t running_ = 0, waiting_ = 0, refused_ = 0;
};

}  // namespace motionsim::cli::serve
