#pragma once
// `motionsim serve`'s run: opens the index once, binds, prints the URL and
// serves until Ctrl-C or SIGTERM, then finishes the requests in flight.

#include "serve/serve_options.h"

namespace motionsim::cli::serve {

void run_server(const ServeOptions& options);

}  // namespace motionsim::cli::serve
