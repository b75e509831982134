// `motionsim serve LIBRARY.msidx [--host 127.0.0.1] [--port 8080] ...`: the
// library in the browser and as a JSON API (docs/serve.md). The flags are
// translated into ServeOptions and handed to `run`: in motionsim it starts
// motionsim-serve (serve_exec.cpp), in motionsim-serve it is the server
// (apps/motionsim/serve/), so both parse the one definition below.

#include <memory>

#include "commands.h"

namespace motionsim::cli {

void add_serve_command(CLI::App& app, ServeRunner run) {
  auto options = std::make_shared<serve::ServeOptions>();
  CLI::App* command = app.add_subcommand(
      "serve",
      "Serve a library index to the browser (search by example, aligned viewer) and as a JSON "
      "API (docs/serve.md)");
  command->add_option("LIBRARY", options->index, "Library index (.msidx)")->required();
  command
      ->add_option("--host", options->host,
                   "Address to listen on; anything but loopback is reachable by others, with no "
                   "authentication")
      ->capture_default_str();
  command->add_option("--port", options->port, "Port (0: any free port, printed)")
      ->capture_default_str();
  command
      ->add_option("--threads", options->threads,
                   "Search engine threads per search (0: all cores); results do not depend on it")
      ->capture_default_str();
  command->add_option("--workers", options->workers, "Connections served at once")
      ->capture_default_str();
  command
      ->add_option("--searches", options->searches,
                   "Searches (and motion loads, viewer pages) run at once")
      ->capture_default_str();
  command
      ->add_option("--queue", options->queue,
                   "Searches waiting for a turn; beyond that the server answers 503")
      ->capture_default_str();
  command->add_option("--max-upload-mb", options->max_upload_mb, "Largest request body, in MB")
      ->capture_default_str();
  command
      ->add_option("--request-timeout", options->request_timeout_s,
                   "Seconds a client has to send a request (and to take a response)")
      ->capture_default_str();
  command->add_option("--cors", options->cors_origin,
                      "Allow this origin to call the API from its pages (default: none)");
  command->callback([options, run = std::move(run)] { run(*options); });
}

}  // namespace motionsim::cli
