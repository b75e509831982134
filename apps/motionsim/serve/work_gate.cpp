#include "serve/work_gate.h"

namespace motionsim::cli::serve {

WorkGate::WorkGate(std::size_t running, std::size_t waiting)
    : max_running_(running), max_waiting_(waiting) {}

WorkGate::Ticket::Ticket(WorkGate& gate) : gate_(gate) {
  std::unique_lock lock(gate_.mutex_);
  if (gate_.running_ >= gate_.max_running_ && gate_.waiting_ >= gate_.max_waiting_) {
    ++gate_.refused_;
    return;
  }
  ++gate_.waiting_;
  gate_.free_.wait(lock, [&] { return gate_.running_ < gate_.max_running_; });
  --gate_.waiting_;
  ++gate_.running_;
  admitted_ = true;
}

WorkGate::Ticket::~Ticket() {
  if (!admitted_) return;
  {
    std::lock_guard lock(gate_.mutex_);
    --gate_.running_;
  }
  gate_.free_.notify_one();
}

std::size_t WorkGate::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}
std::size_t WorkGate::waiting() const {
  std::lock_guard lock(mutex_);
  return waiting_;
}
std::size_t WorkGate::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

}  // namespace motionsim::cli::serve
