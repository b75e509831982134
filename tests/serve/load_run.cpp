#include "serve/load_run.h"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

namespace motionsim::testing {
namespace {

using Clock = std::chrono::steady_clock;

long rss_kb(pid_t pid, const char* field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(std::string(field).size()));
  }
  return -1;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t i = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(i, values.size() - 1)];
}

// One random search body: the options a user of the page would vary.
std::string search_body(std::mt19937& rng, std::size_t clips) {
  nlohmann::json body;
  body["clip"] = std::uniform_int_distribution<std::size_t>(0, clips - 1)(rng);
  body["k"] = std::uniform_int_distribution<int>(1, 20)(rng);
  body["by"] = rng() % 2 ? "angular" : "position";
  switch (rng() % 3) {
    case 0:
      break;
    case 1:
      body["band"] = 0.1;
      break;
    default:
      body["band"] = 0.3;
  }
  if (rng() % 5 == 0) body["rerank"] = "kendall-displacement";
  return body.dump();
}

}  // namespace

std::string LoadReport::json() const {
  nlohmann::json out;
  out["requests"] = requests;
  out["searches"] = searches;
  out["errors"] = errors;
  out["retried"] = retried;
  out["retry_details"] = retry_details;
  nlohmann::json by_status = nlohmann::json::object();
  for (const auto& [status, count] : statuses) by_status[std::to_string(status)] = count;
  out["statuses"] = by_status;
  out["seconds"] = seconds;
  out["requests_per_second"] = per_second;
  out["latency_ms"] = {{"p50", p50_ms}, {"p99", p99_ms}, {"max", max_ms}};
  out["search_latency_ms"] = {{"p50", search_p50_ms}, {"p99", search_p99_ms}};
  out["server_rss_kb"] = {{"after_warmup", rss_warm_kb},
                          {"max_after_warmup", rss_max_kb},
                          {"final", rss_final_kb},
                          {"peak_hwm", peak_kb},
                          {"samples", rss_samples_kb}};
  if (!first_error.empty()) out["first_error"] = first_error;
  return out.dump(2);
}

LoadReport run_load(const LoadPlan& plan) {
  LoadReport report;
  std::mutex mutex;
  std::vector<double> latencies, search_latencies;
  const Clock::time_point start = Clock::now();
  const Clock::time_point end = start + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(plan.seconds));
  std::atomic<bool> done{false};
  std::thread sampler([&] {
    if (plan.server_pid <= 0) return;
    bool warm = false;
    while (!done) {
      std::this_thread::sleep_for(std::chrono::seconds(1));
      const long rss = rss_kb(plan.server_pid, "VmRSS:");
      const double t = std::chrono::duration<double>(Clock::now() - start).count();
      std::lock_guard lock(mutex);
      report.rss_samples_kb.push_back(rss);
      if (t >= plan.warmup_seconds) {
        if (!warm) report.rss_warm_kb = rss;
        warm = true;
        report.rss_max_kb = std::max(report.rss_max_kb, rss);
      }
    }
  });
  std::vector<std::thread> clients;
  for (int c = 0; c < plan.clients; ++c) {
    clients.emplace_back([&, c] {
      std::mt19937 rng(plan.seed * 7919u + static_cast<std::uint32_t>(c));
      httplib::Client client("127.0.0.1", plan.port);
      client.set_keep_alive(true);
      client.set_read_timeout(120, 0);
      std::vector<double> mine, my_searches;
      std::map<int, std::int64_t> statuses;
      std::int64_t my_retries = 0;
      std::vector<std::string> my_details;
      int on_connection = 0;  // replies on the current connection
      Clock::time_point last_reply = Clock::now();
      std::string first_error;
      while (Clock::now() < end) {
        const unsigned kind = rng() % 10;
        const Clock::time_point t0 = Clock::now();
        const std::string body = search_body(rng, plan.clip_count);
        const std::string get =
            kind == 8 ? "/api/clips?limit=50&q=" + std::to_string(rng() % 10)
                      : "/api/clips/" + std::to_string(rng() % plan.clip_count) + "/motion";
        const auto send = [&] {
          return kind < 8 ? client.Post("/api/search", body, "application/json") : client.Get(get);
        };
        const double idle_ms =
            std::chrono::duration<double, std::milli>(Clock::now() - last_reply).count();
        httplib::Result result = send();
        // A request that gets no reply at all is sent again once on a new
        // connection, as browsers do, and counted with what httplib said
        // and where it happened (retry_details). The drops seen before were
        // first requests on fresh connections whose handshake had overflowed
        // httplib's listen backlog of 5 (docs/serve.md); the server now
        // widens it.
        if (!result) {
          ++my_retries;
          my_details.push_back(httplib::to_string(result.error()) + " after " +
                               std::to_string(on_connection) + " replies, idle " +
                               std::to_string(static_cast<int>(idle_ms)) + " ms");
          on_connection = 0;
          result = send();
        }
        last_reply = Clock::now();
        ++on_connection;
        if (result && result->get_header_value("Connection") == "close") on_connection = 0;
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        const int status = result ? result->status : -1;
        ++statuses[status];
        mine.push_back(ms);
        if (kind < 8) my_searches.push_back(ms);
        if (status != 200 && first_error.empty()) {
          first_error = std::to_string(status) + " " +
                        (result ? result->body.substr(0, 300) : httplib::to_string(result.error()));
        }
      }
      std::lock_guard lock(mutex);
      latencies.insert(latencies.end(), mine.begin(), mine.end());
      search_latencies.insert(search_latencies.end(), my_searches.begin(), my_searches.end());
      for (const auto& [status, count] : statuses) {
        report.statuses[status] += count;
        if (status != 200) report.errors += count;
      }
      report.retried += my_retries;
      report.retry_details.insert(report.retry_details.end(), my_details.begin(), my_details.end());
      if (report.first_error.empty()) report.first_error = first_error;
    });
  }
  for (std::thread& t : clients) t.join();
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  done = true;
  sampler.join();
  report.requests = static_cast<std::int64_t>(latencies.size());
  report.searches = static_cast<std::int64_t>(search_latencies.size());
  report.per_second = static_cast<double>(report.requests) / report.seconds;
  report.p50_ms = percentile(latencies, 0.50);
  report.p99_ms = percentile(latencies, 0.99);
  report.max_ms = latencies.empty() ? 0.0 : *std::max_element(latencies.begin(), latencies.end());
  report.search_p50_ms = percentile(search_latencies, 0.50);
  report.search_p99_ms = percentile(search_latencies, 0.99);
  if (plan.server_pid > 0) {
    report.rss_final_kb = rss_kb(plan.server_pid, "VmRSS:");
    report.peak_kb = rss_kb(plan.server_pid, "VmHWM:");
  }
  return report;
}

}  // namespace motionsim::testing
