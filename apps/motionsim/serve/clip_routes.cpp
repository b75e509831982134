// The library's clips: listing, metadata and the motion the viewer draws.

#include <charconv>

#include "motionsim/metrics/metric.h"
#include "motionsim/view/viewer_data.h"
#include "motionsim/view/viewer_page.h"
#include "serve/http_error.h"
#include "serve/routes.h"

namespace motionsim::cli::serve {
namespace {

constexpr std::size_t kDefaultLimit = 100;
constexpr std::size_t kMaxLimit = 1000;

std::size_t count_parameter(const httplib::Request& req, const char* name, std::size_t fallback,
                            std::size_t maximum) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value > maximum) {
    throw HttpError(400,
                    std::string(name) + " must be a whole number from 0 to " +
                        std::to_string(maximum) + ", got '" + text.substr(0, 40) + "'",
                    {{name, "not a whole number in range"}});
  }
  return value;
}

// The correlation metrics a search may rerank by, for the page's choice.
std::vector<std::string> rerank_metrics() {
  std::vector<std::string> names;
  for (const Metric& metric : Metric::all()) {
    if (metric.is_correlation()) names.push_back(metric.name());
  }
  return names;
}

}  // namespace

void send_json(httplib::Response& res, const nlohmann::json& body) {
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

void require_admitted(const WorkGate::Ticket& ticket) {
  if (!ticket.admitted())
    throw HttpError(503, "the server is busy (its queue of searches is full): retry shortly");
}

std::string peer_of(const httplib::Request& req) {
  return req.remote_addr + ":" + std::to_string(req.remote_port);
}

void add_clip_routes(httplib::Server& server, ServeContext& context) {
  server.Get("/api/health",
             guarded(context, [&context](const httplib::Request&, httplib::Response& res) {
               const MotionIndex& index = context.library.index();
               send_json(res, {{"status", "ok"},
                               {"clips", index.clip_count()},
                               {"joints", index.metadata().joint_labels},
                               {"joint_selection", index.metadata().joint_selection},
                               {"rerank_metrics", rerank_metrics()},
                               {"searches_running", context.gate.running()},
                               {"searches_waiting", context.gate.waiting()}});
             }));
  server.Get(
      "/api/clips",
      guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
          const std::size_t offset = count_parameter(req, "offset", 0, context.library.size());
          const std::size_t limit = count_parameter(req, "limit", kDefaultLimit, kMaxLimit);
          const std::string q = req.has_param("q") ? req.get_param_value("q") : std::string();
          if (q.size() > 200)
            throw HttpError(400, "q is longer than 200 characters", {{"q", "too long"}});
          const std::vector<std::size_t> ids = context.library.matching(q);
          nlohmann::json clips = nlohmann::json::array();
          for (std::size_t i = offset; i < ids.size() && i < offset + limit; ++i)
            clips.push_back(context.library.clip_json(ids[i]));
          send_json(res, {{"total", ids.size()}, {"offset", offset}, {"clips", clips}});
        });
      }));
  server.Get(R"(/api/clips/([^/]+))",
             guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
               answer(res, [&] {
                 send_json(res, context.library.clip_json(
                                    context.library.clip_id(req.matches[1].str()), true));
               });
             }));
  server.Get(R"(/api/clips/([^/]+)/motion)",
             guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
               answer(res, [&] {
                 const std::size_t id = context.library.clip_id(req.matches[1].str());
                 const WorkGate::Ticket ticket(context.gate);
                 require_admitted(ticket);
                 const Motion motion = context.library.source_motion(id);
                 const std::string name(context.library.index().clip_unverified(id).name);
                 const JointPairing joints = context.library.pair(motion, motion, name, name);
                 res.set_content(
                     viewer_clip_json(make_viewer_clip(motion, name, joints.a, joints.root_a)),
                     "application/json");
               });
             }));
}

}  // namespace motionsim::cli::serve
