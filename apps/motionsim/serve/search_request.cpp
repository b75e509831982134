#include "serve/search_request.h"

#include <set>
#include <string>

#include "serve/http_error.h"

namespace motionsim::cli::serve {
namespace {

const std::set<std::string, std::less<>> kFields = {"clip",   "k",         "by",         "band",
                                                    "rerank", "shortlist", "subsequence"};

struct Reader {
  const nlohmann::json& body;
  std::vector<FieldProblem> problems;

  const nlohmann::json* field(const char* name) {
    const auto it = body.find(name);
    return it == body.end() || it->is_null() ? nullptr : &*it;
  }
  void wrong(const char* name, const char* expected) {
    problems.push_back({name, std::string(name) + " must be " + expected + ", got " +
                                  body.at(name).dump().substr(0, 40)});
  }
  void integer(const char* name, int& out) {
    if (const nlohmann::json* v = field(name)) {
      if (v->is_number_integer() && *v >= INT32_MIN && *v <= INT32_MAX)
        out = v->get<int>();
      else
        wrong(name, "a whole number");
    }
  }
  void integer(const char* name, std::optional<int>& out) {
    int value = 0;
    const std::size_t before = problems.size();
    if (field(name)) {
      integer(name, value);
      if (problems.size() == before) out = value;
    }
  }
  void number(const char* name, std::optional<double>& out) {
    if (const nlohmann::json* v = field(name)) {
      if (v->is_number())
        out = v->get<double>();
      else
        wrong(name, "a number or null");
    }
  }
  void text(const char* name, std::string& out) {
    if (const nlohmann::json* v = field(name)) {
      if (v->is_string())
        out = v->get<std::string>();
      else
        wrong(name, "a string");
    }
  }
  void text(const char* name, std::optional<std::string>& out) {
    if (const nlohmann::json* v = field(name)) {
      if (v->is_string())
        out = v->get<std::string>();
      else
        wrong(name, "a string or null");
    }
  }
  void flag(const char* name, bool& out) {
    if (const nlohmann::json* v = field(name)) {
      if (v->is_boolean())
        out = v->get<bool>();
      else
        wrong(name, "true or false");
    }
  }
};

void throw_problems(const std::vector<FieldProblem>& problems) {
  if (problems.empty()) return;
  std::string message;
  for (const FieldProblem& p : problems) message += (message.empty() ? "" : "; ") + p.message;
  throw HttpError(400, message, problems);
}

}  // namespace

nlohmann::json parse_json_object(std::string_view text) {
  nlohmann::json body = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (body.is_discarded()) throw HttpError(400, "the body is not valid JSON");
  if (!body.is_object()) throw HttpError(400, "the body must be a JSON object");
  return body;
}

ApiSearch api_search(const nlohmann::json& body, bool clip_allowed, std::size_t clip_count) {
  Reader read{body, {}};
  for (const auto& [key, value] : body.items()) {
    if (!kFields.count(key)) {
      read.problems.push_back({key.substr(0, 40), "unknown field '" + key.substr(0, 40) +
                                                      "' (expected clip, k, by, "
                                                      "band, rerank, shortlist, subsequence)"});
    }
  }
  ApiSearch out;
  if (const nlohmann::json* clip = read.field("clip")) {
    if (!clip_allowed) {
      read.problems.push_back({"clip", "clip cannot be given with an uploaded query file"});
    } else if (!clip->is_number_unsigned() || clip->get<std::uint64_t>() >= clip_count) {
      throw HttpError(404, "no clip with id " + clip->dump().substr(0, 40) + " (ids are 0 to " +
                               std::to_string(clip_count == 0 ? 0 : clip_count - 1) + ")");
    } else {
      out.clip = clip->get<std::size_t>();
    }
  } else if (clip_allowed) {
    read.problems.push_back({"clip", "clip (the query clip's id) is required"});
  }
  SearchRequest& request = out.request;
  read.integer("k", request.k);
  read.text("by", request.by);
  read.number("band", request.band);
  read.text("rerank", request.rerank);
  read.integer("shortlist", request.shortlist);
  read.flag("subsequence", request.subsequence);
  throw_problems(read.problems);

  std::vector<FieldProblem> problems;
  for (const RequestProblem& p : request.validate()) problems.push_back({p.field, p.message});
  if (request.k > kMaxK)
    problems.push_back({"k", "k must be at most " + std::to_string(kMaxK) + " on this server"});
  if (request.shortlist && *request.shortlist > kMaxShortlist) {
    problems.push_back({"shortlist", "shortlist must be at most " + std::to_string(kMaxShortlist) +
                                         " on this server"});
  }
  throw_problems(problems);
  return out;
}

ViewRequest view_request(const nlohmann::json& body) {
  Reader read{body, {}};
  for (const auto& [key, value] : body.items()) {
    if (!kFields.count(key))
      read.problems.push_back({key.substr(0, 40), "unknown field '" + key.substr(0, 40) + "'"});
  }
  ViewRequest request;
  read.number("band", request.band);
  // The search's cost, so that the result is shown aligned as it was found.
  // The view job calls it `cost` and checks it; its problems are reported
  // under the name this route reads it by.
  read.text("by", request.cost);
  throw_problems(read.problems);
  std::vector<FieldProblem> problems;
  for (const RequestProblem& p : request.validate()) {
    if (p.field == "cost")
      problems.push_back({"by", "by: " + p.message});  // as the CLI prefixes its flag
    else
      problems.push_back({p.field, p.message});
  }
  throw_problems(problems);
  return request;
}

}  // namespace motionsim::cli::serve
