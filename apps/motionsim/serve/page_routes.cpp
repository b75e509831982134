// The library page: index.html at /, its modules and styles under
// /library/NAME, served from the compiled-in table only (a name that is not
// in it is 404: nothing is read from disk).

#include "serve/http_error.h"
#include "serve/page_assets.h"
#include "serve/routes.h"

namespace motionsim::cli::serve {
namespace {

const char* content_type(std::string_view name) {
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  return "text/html; charset=utf-8";
}

const page::WebAsset* find_asset(std::string_view name) {
  for (const page::WebAsset& asset : page::web_assets()) {
    if (asset.name == name) return &asset;
  }
  return nullptr;
}

void send_asset(httplib::Response& res, const page::WebAsset& asset) {
  // Same-origin only: the page talks to this server and nothing else.
  res.set_header("Content-Security-Policy",
                 "default-src 'none'; script-src 'self'; style-src 'self'; connect-src 'self'; "
                 "img-src 'self' data:; frame-ancestors 'none'; base-uri 'none'; form-action "
                 "'self'");
  res.set_header("Cache-Control", "no-cache");
  res.set_content(std::string(asset.content), content_type(asset.name));
}

}  // namespace

void add_page_routes(httplib::Server& server, ServeContext&) {
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    send_asset(res, *find_asset("index.html"));
  });
  server.Get(R"(/library/([A-Za-z0-9_.-]+))",
             [](const httplib::Request& req, httplib::Response& res) {
               const page::WebAsset* asset = find_asset(req.matches[1].str());
               if (!asset) {
                 write_error(res, 404, "no such page file");
                 return;
               }
               send_asset(res, *asset);
             });
}

}  // namespace motionsim::cli::serve
