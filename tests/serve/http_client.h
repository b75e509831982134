#pragma once
// A loopback HTTP client for the serve tests (cpp-httplib's Client), with
// replies as plain values; status -1 when no reply came.

#include <string>
#include <vector>

namespace motionsim::testing {

struct HttpReply {
  int status = -1;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string header(const std::string& name) const;  // "" when absent
};

struct FormPart {
  std::string name;
  std::string content;
  std::string filename;  // empty: a plain field
};

class HttpClient {
 public:
  explicit HttpClient(int port, int timeout_s = 120);
  HttpReply get(const std::string& path);
  HttpReply options(const std::string& path);
  HttpReply post(const std::string& path, const std::string& body, const std::string& type);
  HttpReply post_multipart(const std::string& path, const std::vector<FormPart>& parts);

 private:
  int port_;
  int timeout_s_;
};

}  // namespace motionsim::testing
