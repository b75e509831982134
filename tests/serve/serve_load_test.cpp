// The bounded CI version of the load test (docs/serve.md has the 60 s run
// on the Bandai subset): 32 concurrent clients for 6 s of mixed searches on
// a synthetic library; no errors, every request answered, the server's
// memory flat after the warm-up.

#include <gtest/gtest.h>

#include <iostream>

#include "serve/load_run.h"
#include "serve/server_process.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

std::string sh(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

TEST(ServeLoad, ThirtyTwoClientsOfMixedSearchesWithoutErrors) {
  TempDir dir;
  ASSERT_EQ(
      run_cli("synth --out " + sh(dir.path() / "takes") + " --movements 6 --takes 4 --frames 90")
          .exit_code,
      0);
  const std::string index = dir.file("lib.msidx");
  ASSERT_EQ(run_cli("index build " + sh(dir.path() / "takes") + " -o " + sh(index)).exit_code, 0);
  ServerProcess server(index, {"--threads", "1"});
  ASSERT_TRUE(server.started()) << server.stderr_text();
  LoadPlan plan;
  plan.port = server.port();
  plan.server_pid = server.pid();
  plan.clients = 32;
  plan.seconds = 6.0;
  plan.warmup_seconds = 2.0;
  plan.clip_count = 24;
  const LoadReport report = run_load(plan);
  std::cout << report.json() << "\n";
  EXPECT_EQ(report.errors, 0) << report.first_error;
  // Requests sent again after getting no reply: none expected since the
  // server widened its listen backlog (docs/serve.md); a machine's own
  // network hiccup may still cost one, never more than 1 %.
  EXPECT_LT(report.retried * 100, report.requests) << report.json();
  EXPECT_GT(report.searches, 32);
  EXPECT_EQ(report.statuses.count(-1), 0u);
  // Flat memory after warm-up: no growth beyond allocator noise.
  ASSERT_GT(report.rss_warm_kb, 0);
  EXPECT_LT(report.rss_max_kb, report.rss_warm_kb + 64 * 1024) << report.json();
  EXPECT_EQ(server.stop(), 0);
}

}  // namespace
}  // namespace motionsim::testing
