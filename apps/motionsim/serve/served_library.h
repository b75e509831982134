#pragma once
// The library a server serves: the index opened once, its clips by id (their
// position in the index, the only way a URL names a clip: no path ever
// reaches the file system from a request), name filtering, and a clip's
// source motion for the viewer.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/jobs/search_job.h"
#include "motionsim/jobs/view_job.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::cli::serve {

// The longest uploaded query searched (about 9 minutes at 30 fps).
inline constexpr int kMaxQueryFrames = 16384;

class ServedLibrary {
 public:
  explicit ServedLibrary(const std::string& path);  // throws as MotionIndex::open

  // The library's search job over the index, opened once for every request.
  const SearchIndex& search_index() const { return search_; }
  const MotionIndex& index() const { return search_.index(); }
  std::size_t size() const { return search_.size(); }

  // The clip of id text `text` (decimal, < size()); HttpError 404 otherwise.
  std::size_t clip_id(std::string_view text) const;

  // {"id", "name", "frames", "fps", "seconds"}; with `details` also the
  // joints (labels and rig names) and whether it has Euler channels.
  nlohmann::json clip_json(std::size_t id, bool details = false) const;
  // Ids of the clips whose name holds every space-separated term of `q`
  // (case-insensitive), in index order.
  std::vector<std::size_t> matching(std::string_view q) const;

  // The clip's source file loaded as the index loaded it (its take); HttpError
  // 410 when the server can no longer read it.
  Motion source_motion(std::size_t id) const;
  // HttpError 413 for an uploaded query longer than kMaxQueryFrames: a
  // search's time grows with the query's length times the library's.
  void check_query_length(const Motion& query) const;

  // The measured joints of the index's selection on two loaded rigs.
  JointPairing pair(const Motion& a, const Motion& b, const std::string& name_a,
                    const std::string& name_b) const;
  // The library's view job (motionsim view RESULT QUERY) on the index's
  // joints and joint map: clip `clip` aligned onto `query`.
  ViewReport view(std::size_t clip, const Motion& query, const std::string& query_name,
                  ViewRequest request) const;

 private:
  SearchIndex search_;
  std::vector<std::string> folded_names_;  // lower-case names, for matching
};

}  // namespace motionsim::cli::serve
