#include "serve/http_client.h"

#include <httplib.h>
#include <strings.h>

namespace motionsim::testing {
namespace {

HttpReply reply_of(const httplib::Result& result) {
  HttpReply reply;
  if (!result) return reply;
  reply.status = result->status;
  reply.body = result->body;
  for (const auto& [name, value] : result->headers) reply.headers.emplace_back(name, value);
  return reply;
}

httplib::Client make_client(int port, int timeout_s) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(5, 0);
  client.set_read_timeout(timeout_s, 0);
  client.set_write_timeout(timeout_s, 0);
  return client;
}

}  // namespace

std::string HttpReply::header(const std::string& name) const {
  for (const auto& [key, value] : headers) {
    if (strcasecmp(key.c_str(), name.c_str()) == 0) return value;
  }
  return {};
}

HttpClient::HttpClient(int port, int timeout_s) : port_(port), timeout_s_(timeout_s) {}

HttpReply HttpClient::get(const std::string& path) {
  httplib::Client client = make_client(port_, timeout_s_);
  return reply_of(client.Get(path));
}

HttpReply HttpClient::options(const std::string& path) {
  httplib::Client client = make_client(port_, timeout_s_);
  return reply_of(client.Options(path));
}

HttpReply HttpClient::post(const std::string& path, const std::string& body,
                           const std::string& type) {
  httplib::Client client = make_client(port_, timeout_s_);
  return reply_of(client.Post(path, body, type));
}

HttpReply HttpClient::post_multipart(const std::string& path, const std::vector<FormPart>& parts) {
  httplib::Client client = make_client(port_, timeout_s_);
  httplib::MultipartFormDataItems items;
  for (const FormPart& part : parts) {
    items.push_back({part.name, part.content, part.filename,
                     part.filename.empty() ? "" : "application/octet-stream"});
  }
  return reply_of(client.Post(path, items));
}

}  // namespace motionsim::testing
