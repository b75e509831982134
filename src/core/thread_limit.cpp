#include "motionsim/core/thread_limit.h"

#include <tbb/global_control.h>

#include <optional>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim {

struct ThreadLimit::Impl {
  std::optional<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads < 0) {
    throw_invalid_field("threads",
                        "threads must be 0 (all cores) or more, got " + std::to_string(threads));
  }
  if (threads > 0) {
    impl_->control.emplace(tbb::global_control::max_allowed_parallelism,
                           static_cast<std::size_t>(threads));
  }
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace motionsim
