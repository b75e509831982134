// motionsim_serve_load: the load test of docs/serve.md, against a running
// server (loopback only):
//   motionsim_serve_load PORT SERVER_PID CLIP_COUNT [CLIENTS=32] [SECONDS=60]
// prints the report as JSON (throughput, latency percentiles, statuses,
// the server's memory once a second).

#include <cstdlib>
#include <iostream>

#include "serve/load_run.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: motionsim_serve_load PORT SERVER_PID CLIP_COUNT [CLIENTS] [SECONDS]\n";
    return 1;
  }
  motionsim::testing::LoadPlan plan;
  plan.port = std::atoi(argv[1]);
  plan.server_pid = std::atoi(argv[2]);
  plan.clip_count = static_cast<std::size_t>(std::atol(argv[3]));
  if (argc > 4) plan.clients = std::atoi(argv[4]);
  if (argc > 5) plan.seconds = std::atof(argv[5]);
  if (plan.port <= 0 || plan.clip_count == 0 || plan.clients < 1 || plan.clients > 256 ||
      !(plan.seconds > 0.0 && plan.seconds <= 600.0)) {
    std::cerr << "motionsim_serve_load: bad arguments (clients 1-256, seconds up to 600)\n";
    return 1;
  }
  const motionsim::testing::LoadReport report = motionsim::testing::run_load(plan);
  std::cout << report.json() << "\n";
  return report.errors == 0 ? 0 : 2;
}
