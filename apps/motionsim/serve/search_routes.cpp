// POST /api/search: the library's search job (motionsim/jobs/search_job.h)
// over the served index, answered with its JSON document, exactly
// `motionsim search --json`'s.
//   JSON body: {"clip": ID, ...options}: query by an index clip, the clip
//     itself left out as the CLI leaves out the query's own clip;
//   multipart body: a `file` part (BVH/FBX, read in memory) and an optional
//     `options` part with the same JSON without "clip".

#include "serve/http_error.h"
#include "serve/routes.h"
#include "serve/search_request.h"
#include "serve/upload.h"

namespace motionsim::cli::serve {
namespace {

// JSON bodies are a few hundred bytes; anything much larger is not a search.
constexpr std::size_t kMaxJsonBody = 64 * 1024;

void send_report(httplib::Response& res, const SearchReport& report) {
  res.set_content(search_report_json(report), "application/json");
}

}  // namespace

void add_search_routes(httplib::Server& server, ServeContext& context) {
  server.Post(
      "/api/search",
      guarded(context, [&context](const httplib::Request& req, httplib::Response& res) {
        const std::string query_name = upload_name(req);
        answer(
            res,
            [&] {
              const SearchIndex& index = context.library.search_index();
              if (req.is_multipart_form_data()) {
                const std::string text = form_text(req, "options", false);
                ApiSearch search = api_search(parse_json_object(text.empty() ? "{}" : text),
                                              /*clip_allowed=*/false, index.size());
                // An upload is not a clip of the library, whatever its name.
                search.request.exclude_self = false;
                search.request.threads = context.options.threads;
                const WorkGate::Ticket ticket(context.gate);
                require_admitted(ticket);
                const Upload upload = read_upload(req);
                context.library.check_query_length(upload.motion);
                send_report(res,
                            index.search(index.query(upload.motion, upload.name), search.request));
                return;
              }
              const std::string type = req.get_header_value("Content-Type");
              if (type.rfind("application/json", 0) != 0) {
                throw HttpError(415,
                                "POST /api/search takes application/json ({\"clip\": ID, ...}) or "
                                "multipart/form-data (file, options)");
              }
              if (req.body.size() > kMaxJsonBody)
                throw HttpError(413, "a JSON search body is at most 64 KB");
              ApiSearch search =
                  api_search(parse_json_object(req.body), /*clip_allowed=*/true, index.size());
              search.request.exclude_self = true;
              search.request.threads = context.options.threads;
              const WorkGate::Ticket ticket(context.gate);
              require_admitted(ticket);
              send_report(res, index.search(index.query_clip(*search.clip), search.request));
            },
            query_name);
      }));
}

}  // namespace motionsim::cli::serve
