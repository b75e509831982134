#include "progress.h"

#include <cstdio>
#include <string>

#include "cli_common.h"

namespace motionsim::cli {

namespace {

// "42s", "3m05s", "1h02m".
std::string short_duration(double seconds) {
  char text[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s < 60) {
    std::snprintf(text, sizeof text, "%lds", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return text;
}

}  // namespace

std::string progress_time_left(long done, long total, double elapsed_seconds) {
  // Extrapolated from the rate so far; nothing to go on before the first
  // step or in the first half second.
  if (done <= 0 || elapsed_seconds < 0.5) return "";
  if (done >= total) return short_duration(elapsed_seconds);
  const double left =
      elapsed_seconds * static_cast<double>(total - done) / static_cast<double>(done);
  return short_duration(left) + " left";
}

ProgressBar::ProgressBar(std::string label, long total)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      enabled_(stderr_is_terminal()),
      start_(std::chrono::steady_clock::now()) {}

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
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string time = progress_time_left(done, total_, elapsed);
  // Padded so a shorter estimate overwrites a longer one.
  std::fprintf(stderr, "\r%s [%s] %3d%% (%ld/%ld) %-12s", label_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100.0), done, total_, time.c_str());
  std::fflush(stderr);
}

}  // namespace motionsim::cli
