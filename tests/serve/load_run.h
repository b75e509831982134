#pragma once
// A bounded load of mixed requests on a motionsim server: `clients`
// threads, each with one keep-alive connection, for `seconds`, drawing
// searches by clip with random options (k, by, band, rerank) and a few
// listings and motion fetches; the server's memory sampled once a second.

#include <sys/types.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace motionsim::testing {

struct LoadPlan {
  int port = 0;
  pid_t server_pid = -1;  // for its memory; -1: not sampled
  int clients = 32;
  double seconds = 60.0;
  double warmup_seconds = 10.0;  // memory after this is the "warm" baseline
  std::size_t clip_count = 0;
  std::uint32_t seed = 1;
};

struct LoadReport {
  std::int64_t requests = 0;
  std::int64_t searches = 0;
  std::int64_t errors = 0;   // no reply, or a status other than 200
  std::int64_t retried = 0;  // requests sent again after no reply on a reused connection
  // For each retried request: httplib's error, the requests answered on the
  // connection before it, and how long the client had left the connection
  // idle since the last reply (ms): what tells a server-side close apart.
  std::vector<std::string> retry_details;
  std::map<int, std::int64_t> statuses;  // -1: no reply
  double seconds = 0.0;
  double per_second = 0.0;
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  double search_p50_ms = 0.0, search_p99_ms = 0.0;
  long rss_warm_kb = -1;   // server RSS at the end of the warm-up
  long rss_max_kb = -1;    // the largest RSS sampled after it
  long rss_final_kb = -1;  // at the end
  long peak_kb = -1;       // VmHWM at the end
  std::vector<long> rss_samples_kb;
  std::string first_error;  // status and body of the first failure

  std::string json() const;
};

LoadReport run_load(const LoadPlan& plan);

}  // namespace motionsim::testing
