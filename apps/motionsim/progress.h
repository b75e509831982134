#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal. Safe to
// advance from several threads.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace motionsim::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, long total);
  ~ProgressBar();  // finishes the line
  void advance(long steps = 1);

 private:
  void draw(long done);
  std::string label_;
  long total_;
  bool enabled_;
  std::atomic<long> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace motionsim::cli
