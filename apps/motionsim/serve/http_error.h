#pragma once
// Errors as the API answers them: a JSON body {"status": S, "error":
// MESSAGE[, "problems": [{"field": F, "message": M}, ...]]} with a status
// code that fits, never a stack trace or a server path.

#include <stdexcept>
#include <string>
#include <vector>

#include "serve/http.h"

namespace motionsim::cli::serve {

struct FieldProblem {
  std::string field;
  std::string message;
};

// Thrown by a route for a client error it found itself.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, std::string message, std::vector<FieldProblem> problems = {});
  int status() const { return status_; }
  const std::vector<FieldProblem>& problems() const { return problems_; }

 private:
  int status_;
  std::vector<FieldProblem> problems_;
};

// Writes the error body and status to `res`.
void write_error(httplib::Response& res, int status, const std::string& message,
                 const std::vector<FieldProblem>& problems = {});

// Runs `handler`, turning what it throws into an error response: HttpError
// as given; motionsim::Error by its code (usage 400, unreadable input 422,
// incompatible 422) with its message, unless the message would name a file
// of the server (an index error: 500, logged); anything else 500, logged to
// stderr, with a generic message. `upload_name` is the one file name a
// message may show (the client's own upload).
template <typename Handler>
void answer(httplib::Response& res, Handler&& handler, const std::string& upload_name = {});

void answer_current_exception(httplib::Response& res, const std::string& upload_name);

template <typename Handler>
void answer(httplib::Response& res, Handler&& handler, const std::string& upload_name) {
  try {
    handler();
  } catch (...) {
    answer_current_exception(res, upload_name);
  }
}

}  // namespace motionsim::cli::serve
