#pragma once
// The server's routes, registered by area (each in its own file), sharing
// one context.

#include <string>

#include "serve/connection_guard.h"
#include "serve/http.h"
#include "serve/serve_options.h"
#include "serve/served_library.h"
#include "serve/work_gate.h"

namespace motionsim::cli::serve {

struct ServeContext {
  const ServeOptions& options;
  const ServedLibrary& library;
  WorkGate& gate;
  ConnectionGuard& guard;
};

// GET /api/health, /api/clips, /api/clips/{id}, /api/clips/{id}/motion.
void add_clip_routes(httplib::Server& server, ServeContext& context);
// POST /api/search (JSON or multipart with an uploaded query).
void add_search_routes(httplib::Server& server, ServeContext& context);
// GET /view?clip=&query= and POST /view (uploaded query): the viewer page.
void add_view_routes(httplib::Server& server, ServeContext& context);
// GET / and the page's files (web/library/, compiled in).
void add_page_routes(httplib::Server& server, ServeContext& context);

// Shared by the routes.
void send_json(httplib::Response& res, const nlohmann::json& body);
// Refuses the request with 503 when the work queue is full.
void require_admitted(const WorkGate::Ticket& ticket);
// The peer key ConnectionGuard::Answering takes.
std::string peer_of(const httplib::Request& req);

// `handler` run as an answer the connection guard does not cut (the request
// has been read; the work may take long).
template <typename Handler>
httplib::Server::Handler guarded(ServeContext& context, Handler handler) {
  return [&context, handler](const httplib::Request& req, httplib::Response& res) {
    const ConnectionGuard::Answering answering(context.guard, peer_of(req));
    handler(req, res);
  };
}

}  // namespace motionsim::cli::serve
