#include "serve/http_error.h"

#include <iostream>
#include <new>
#include <nlohmann/json.hpp>

#include "motionsim/core/error.h"

namespace motionsim::cli::serve {

HttpError::HttpError(int status, std::string message, std::vector<FieldProblem> problems)
    : std::runtime_error(std::move(message)), status_(status), problems_(std::move(problems)) {}

void write_error(httplib::Response& res, int status, const std::string& message,
                 const std::vector<FieldProblem>& problems) {
  nlohmann::json body;
  body["status"] = status;
  body["error"] = message;
  if (!problems.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const FieldProblem& p : problems)
      list.push_back({{"field", p.field}, {"message", p.message}});
    body["problems"] = list;
  }
  res.status = status;
  // Invalid UTF-8 in a message (from a client's bytes) is replaced, not thrown on.
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

void answer_current_exception(httplib::Response& res, const std::string& upload_name) {
  try {
    throw;
  } catch (const HttpError& e) {
    write_error(res, e.status(), e.what(), e.problems());
  } catch (const Error& e) {
    // A motionsim error names its file: the client's upload is theirs to
    // see, any other path (the index, a clip's source) is the server's.
    const bool server_file = !e.path().empty() && e.path() != upload_name;
    if (server_file) {
      std::cerr << "motionsim serve: " << e.what() << "\n";
      write_error(res, 500, "the server could not read its library for this request");
      return;
    }
    const int status = e.kind() == ErrorKind::kInvalidArgument ? 400 : 422;
    write_error(res, status, e.what());
  } catch (const std::bad_alloc&) {
    std::cerr << "motionsim serve: out of memory in a request\n";
    write_error(res, 503, "the server is out of memory for this request");
  } catch (const std::exception& e) {
    std::cerr << "motionsim serve: internal error: " << e.what() << "\n";
    write_error(res, 500, "internal error");
  } catch (...) {
    std::cerr << "motionsim serve: internal error\n";
    write_error(res, 500, "internal error");
  }
}

}  // namespace motionsim::cli::serve
