#pragma once
// A progress bar on stderr with an estimate of the time left, drawn only
// when stderr is a terminal. Safe to advance from several threads.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace motionsim::cli {

// The time part of a bar: "3m05s left" extrapolated from the rate so far,
// the elapsed time once done, "" before there is anything to go on.
std::string progress_time_left(long done, long total, double elapsed_seconds);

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
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace motionsim::cli
