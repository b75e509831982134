// The existing viewer page (web/viewer/, motionsim::viewer_html) for one
// result beside its query: the result clip is A, DTW-aligned onto the
// query B (the page's timeline), with the search's band and cost: the
// library's view job, as `motionsim view RESULT QUERY --band F --cost BY`
// shows it, so a position search's result is shown on the path that
// position DTW found.

#include <nlohmann/json.hpp>

#include "serve/http_error.h"
#include "serve/routes.h"
#include "serve/search_request.h"
#include "serve/upload.h"

namespace motionsim::cli::serve {
namespace {

void send_viewer(httplib::Response& res, const ViewReport& report) {
  // The page is self-contained: inline styles and data, its modules as
  // data: URLs; it fetches nothing.
  res.set_header("Content-Security-Policy",
                 "default-src 'none'; script-src 'unsafe-inline' data:; style-src "
                 "'unsafe-inline'; img-src data: blob:");
  res.set_content(report.html, "text/html; charset=utf-8");
}

}  // namespace

void add_view_routes(httplib::Server& server, ServeContext& context) {
  // GET /view?clip=ID&query=ID[&band=F][&by=angular|position]
  server.Get(
      "/view", guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] {
          if (!req.has_param("clip") || !req.has_param("query"))
            throw HttpError(400, "/view needs clip=ID and query=ID");
          const std::size_t clip = context.library.clip_id(req.get_param_value("clip"));
          const std::size_t query = context.library.clip_id(req.get_param_value("query"));
          nlohmann::json alignment = nlohmann::json::object();
          if (req.has_param("band")) {
            const std::string band = req.get_param_value("band");
            try {
              std::size_t used = 0;
              alignment["band"] = std::stod(band, &used);
              if (used != band.size()) throw std::invalid_argument("trailing");
            } catch (const std::exception&) {
              throw HttpError(400, "band must be a number, got '" + band.substr(0, 40) + "'",
                              {{"band", "not a number"}});
            }
          }
          if (req.has_param("by")) alignment["by"] = req.get_param_value("by").substr(0, 40);
          const ViewRequest request = view_request(alignment);
          const WorkGate::Ticket ticket(context.gate);
          require_admitted(ticket);
          const Motion query_motion = context.library.source_motion(query);
          send_viewer(
              res, context.library.view(
                       clip, query_motion,
                       std::string(context.library.index().clip_unverified(query).name), request));
        });
      }));
  // POST /view, multipart: `file` (the query), `clip` (the result's id),
  // optional `options` ({"band": ...}, or the whole search's options).
  server.Post(
      "/view", guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
        const std::string query_name = upload_name(req);
        answer(
            res,
            [&] {
              if (!req.is_multipart_form_data())
                throw HttpError(415, "POST /view takes multipart/form-data (file, clip, options)");
              const std::size_t clip = context.library.clip_id(form_text(req, "clip", true));
              const std::string text = form_text(req, "options", false);
              const ViewRequest request =
                  view_request(parse_json_object(text.empty() ? "{}" : text));
              const WorkGate::Ticket ticket(context.gate);
              require_admitted(ticket);
              const Upload upload = read_upload(req);
              context.library.check_query_length(upload.motion);
              send_viewer(res, context.library.view(clip, upload.motion, upload.name, request));
            },
            query_name);
      }));
}

}  // namespace motionsim::cli::serve
