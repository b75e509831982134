// The existing viewer page (web/viewer/, motionsim::viewer_html) for one
// result beside its query: the result clip is A, DTW-aligned onto the
// query B (the page's timeline), with the search's DTW cost and band, as
// `motionsim view RESULT QUERY --band F` shows it.

#include <nlohmann/json.hpp>

#include "motionsim/view/viewer_data.h"
#include "motionsim/view/viewer_page.h"
#include "serve/http_error.h"
#include "serve/routes.h"
#include "serve/search_request.h"
#include "serve/upload.h"

namespace motionsim::cli::serve {
namespace {

void send_viewer(httplib::Response& res, const ServeContext& context, std::size_t clip,
                 const Motion& query, const std::string& query_name, const ViewerOptions& options) {
  const Motion result = context.library.source_motion(clip);
  const std::string name(context.library.index().clip_unverified(clip).name);
  const JointPairing joints = context.library.pair(result, query, name, query_name);
  const ViewerData data = build_viewer_data(result, query, joints, options, name, query_name);
  // The page is self-contained: inline styles and data, its modules as
  // data: URLs; it fetches nothing.
  res.set_header("Content-Security-Policy",
                 "default-src 'none'; script-src 'unsafe-inline' data:; style-src "
                 "'unsafe-inline'; img-src data: blob:");
  res.set_content(viewer_html(data, name + " aligned to " + query_name), "text/html; charset=utf-8");
}

}  // namespace

void add_view_routes(httplib::Server& server, ServeContext& context) {
  // GET /view?clip=ID&query=ID[&by=angular|position][&band=F]
  server.Get("/view", guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] {
      if (!req.has_param("clip") || !req.has_param("query"))
        throw HttpError(400, "/view needs clip=ID and query=ID");
      const std::size_t clip = context.library.clip_id(req.get_param_value("clip"));
      const std::size_t query = context.library.clip_id(req.get_param_value("query"));
      nlohmann::json alignment = nlohmann::json::object();
      if (req.has_param("by")) alignment["by"] = req.get_param_value("by");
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
      const ViewerOptions options = viewer_options(alignment);
      const WorkGate::Ticket ticket(context.gate);
      require_admitted(ticket);
      const Motion query_motion = context.library.source_motion(query);
      send_viewer(res, context, clip, query_motion,
                  std::string(context.library.index().clip_unverified(query).name), options);
    });
  }));
  // POST /view, multipart: `file` (the query), `clip` (the result's id),
  // optional `options` ({"by": ..., "band": ...}, as the search's).
  server.Post("/view", guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
    const std::string query_name = upload_name(req);
    answer(
        res,
        [&] {
          if (!req.is_multipart_form_data())
            throw HttpError(415, "POST /view takes multipart/form-data (file, clip, options)");
          const std::size_t clip = context.library.clip_id(form_text(req, "clip", true));
          const std::string text = form_text(req, "options", false);
          const ViewerOptions options = viewer_options(parse_json_object(text.empty() ? "{}" : text));
          const WorkGate::Ticket ticket(context.gate);
          require_admitted(ticket);
          const Upload upload = read_upload(req);
          context.library.check_query_length(upload.motion);
          send_viewer(res, context, clip, upload.motion, upload.name, options);
        },
        query_name);
  }));
}

}  // namespace motionsim::cli::serve
