#pragma once
// The caller's thread count for the library's parallel work (oneTBB): while
// a ThreadLimit lives, at most `threads` worker threads run (0: all cores).
// Every job that takes a `threads` field applies it through this, so the
// front ends never build their own limit.

#include <memory>

namespace motionsim {

class ThreadLimit {
 public:
  // Throws Error(kInvalidArgument) for threads < 0 ("threads must be 0 (all cores) or
  // more, got N").
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionsim
