#include "progress.h"

#include <cstdio>

#include "cli_common.h"

namespace motionsim::cli {

ProgressBar::ProgressBar(std::string label, long total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(stderr_is_terminal()) {}

ProgressBar::~ProgressBar() {
  if (!enabled_) return;
  draw(total_);
  std::fputc('\n', stderr);
}

void ProgressBar::advance(long steps) {
  const long done = done_.fetch_add(steps) + steps;
  if (!enabled_) return;
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done);
}

void ProgressBar::draw(long done) {
  constexpr int kWidth = 30;
  const double fraction =
      static_cast<double>(done > total_ ? total_ : done) / static_cast<double>(total_);
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  std::fprintf(stderr, "\r%s [%s] %3d%% (%ld/%ld)", label_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100.0), done, total_);
  std::fflush(stderr);
}

}  // namespace motionsim::cli
