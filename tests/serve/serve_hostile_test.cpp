// motionsim serve under hostile input, on loopback, bounded in count and
// time: oversized, truncated and malformed uploads, fuzzed JSON bodies
// (seeded), path-like ids and slow clients. The server must answer each
// with a JSON error (never a crash, a 5xx or a hang) and still answer
// normally afterwards.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "serve/http_client.h"
#include "serve/server_process.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string sh(const fs::path& path) { return "'" + path.string() + "'"; }

// A client error with the API's JSON body.
void expect_client_error(const HttpReply& reply, const std::string& what) {
  EXPECT_GE(reply.status, 400) << what << ": " << reply.body;
  EXPECT_LT(reply.status, 500) << what << ": " << reply.body;
  const json body = json::parse(reply.body, nullptr, false);
  EXPECT_TRUE(body.is_object() && body.contains("error")) << what << ": " << reply.body;
}

// A raw loopback connection, for clients that do not behave.
class RawSocket {
 public:
  explicit RawSocket(int port) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  }
  ~RawSocket() { close(fd_); }
  bool connected() const { return connected_; }
  bool send_text(const std::string& text) {
    return ::send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
  }
  // True when the server closed the connection within `ms` (reading and
  // discarding whatever it sent first).
  bool closed_within(int ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    char buffer[4096];
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) return true;
    }
    return false;
  }

 private:
  int fd_;
  bool connected_ = false;
};

class ServeHostile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    ASSERT_EQ(run_cli("synth --out " + sh(dir_->path() / "takes") +
                      " --movements 2 --takes 3 --frames 60")
                  .exit_code,
              0);
    index_ = (dir_->path() / "lib.msidx").string();
    ASSERT_EQ(run_cli("index build " + sh(dir_->path() / "takes") + " -o " + sh(index_)).exit_code,
              0);
    // Two workers and a 2 s request timeout, so slow clients are felt at once.
    server_ = new ServerProcess(
        index_, {"--max-upload-mb", "2", "--workers", "4", "--request-timeout", "2"});
    ASSERT_TRUE(server_->started()) << server_->stderr_text();
  }
  static void TearDownTestSuite() {
    if (server_) {
      // Zero crashes: the process is still there and stops cleanly.
      EXPECT_EQ(server_->stop(), 0) << server_->stderr_text();
    }
    delete server_;
    delete dir_;
  }
  void TearDown() override {
    const HttpReply health = HttpClient(server_->port()).get("/api/health");
    EXPECT_EQ(health.status, 200) << "the server stopped answering";
  }
  static std::string good_bvh() {
    for (const auto& entry : fs::directory_iterator(dir_->path() / "takes"))
      if (entry.path().extension() == ".bvh") return read_text_file(entry.path());
    return {};
  }
  static TempDir* dir_;
  static std::string index_;
  static ServerProcess* server_;
};
TempDir* ServeHostile::dir_ = nullptr;
std::string ServeHostile::index_;
ServerProcess* ServeHostile::server_ = nullptr;

TEST_F(ServeHostile, OversizedBodiesAre413) {
  HttpClient c(server_->port());
  const HttpReply big =
      c.post_multipart("/api/search", {{"file", std::string(3 << 20, 'x'), "big.bvh"}});
  EXPECT_EQ(big.status, 413) << big.body;
  const HttpReply json_big =
      c.post("/api/search", std::string(100000, ' ') + "{}", "application/json");
  EXPECT_EQ(json_big.status, 413) << json_big.body;
  // A Content-Length far beyond the limit is refused before any body is read.
  RawSocket raw(server_->port());
  ASSERT_TRUE(raw.connected());
  ASSERT_TRUE(
      raw.send_text("POST /api/search HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                    "Content-Length: 99999999999\r\n\r\n"));
  EXPECT_TRUE(raw.closed_within(5000));
}

TEST_F(ServeHostile, TruncatedAndMalformedUploadsAre422) {
  HttpClient c(server_->port());
  const std::string bvh = good_bvh();
  ASSERT_FALSE(bvh.empty());
  int refused = 0;
  for (int i = 1; i < 20; ++i) {
    const std::string cut = bvh.substr(0, bvh.size() * static_cast<std::size_t>(i) / 20);
    const HttpReply reply = c.post_multipart("/api/search", {{"file", cut, "cut.bvh"}});
    EXPECT_TRUE(reply.status == 422 || reply.status == 200) << i << ": " << reply.body;
    if (reply.status == 422) {
      ++refused;
      expect_client_error(reply, "cut " + std::to_string(i));
      EXPECT_NE(reply.body.find("cut.bvh"), std::string::npos) << reply.body;
    }
  }
  EXPECT_GE(refused, 15);  // a cut inside the MOTION block is a short file: refused
  std::mt19937 rng(7);
  for (int i = 0; i < 20; ++i) {
    std::string noise(static_cast<std::size_t>(rng() % 5000), '\0');
    for (char& ch : noise) ch = static_cast<char>(rng());
    for (const char* name : {"noise.bvh", "noise.fbx"}) {
      const HttpReply reply = c.post_multipart("/api/search", {{"file", noise, name}});
      EXPECT_EQ(reply.status, 422) << name << ": " << reply.body;
      expect_client_error(reply, name);
    }
  }
  // Binary FBX magic followed by garbage, and a header claiming huge sizes.
  std::string fbx =
      std::string("Kaydara FBX Binary  \x00\x1a\x00", 23) + std::string("\xe8\x1c\x00\x00", 4);
  fbx += std::string(64, '\xff');
  expect_client_error(c.post_multipart("/api/search", {{"file", fbx, "magic.fbx"}}), "magic.fbx");
  std::string huge = bvh;
  const auto frames = huge.find("Frames:");
  ASSERT_NE(frames, std::string::npos);
  huge.replace(frames, huge.find('\n', frames) - frames, "Frames: 2000000000");
  expect_client_error(c.post_multipart("/api/search", {{"file", huge, "huge.bvh"}}), "huge.bvh");
}

TEST_F(ServeHostile, FuzzedJsonBodiesNeverCrash) {
  HttpClient c(server_->port());
  const std::string seed_body =
      R"({"clip": 1, "k": 3, "by": "angular", "band": 0.2, "rerank": null, "shortlist": null, "subsequence": false})";
  std::mt19937 rng(20261221);
  const std::string alphabet = "{}[]\":,0123456789.-+eE truefalsnul\\u\x01\xff\xc3";
  int ok = 0;
  for (int i = 0; i < 300; ++i) {
    std::string body = seed_body;
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % (body.size() + 1);
      switch (rng() % 4) {
        case 0:
          body.insert(at, 1, alphabet[rng() % alphabet.size()]);
          break;
        case 1:
          if (at < body.size()) body.erase(at, 1);
          break;
        case 2:
          if (at < body.size()) body[at] = alphabet[rng() % alphabet.size()];
          break;
        default:
          body.insert(at, std::to_string(static_cast<long long>(rng()) * 1000003LL));
      }
    }
    const HttpReply reply = c.post("/api/search", body, "application/json");
    ASSERT_NE(reply.status, -1) << "no reply to " << body;
    EXPECT_LT(reply.status, 500) << body << " -> " << reply.body;
    if (reply.status == 200) {
      ++ok;
    } else {
      expect_client_error(reply, body);
    }
  }
  // Bodies of one kind each: deep nesting, huge numbers, wrong types, duplicates.
  for (const std::string& body :
       {std::string(20000, '[') + std::string(20000, ']'),
        std::string("{\"clip\":") + std::string(5000, '9') + "}", std::string(R"({"clip": 1e400})"),
        std::string(R"({"clip": 1, "k": -2147483649})"),
        std::string(R"({"clip": 1, "band": "NaN"})"), std::string(R"({"clip": 1, "clip": 2})"),
        std::string(R"({"clip": [1]})"), std::string(R"({"clip": {"$gt": 0}})"),
        std::string("null"), std::string("\"clip\""), std::string(""),
        std::string("\xef\xbb\xbf{\"clip\": 1}")}) {
    const HttpReply reply = c.post("/api/search", body, "application/json");
    EXPECT_NE(reply.status, -1);
    EXPECT_LT(reply.status, 500) << body.substr(0, 80) << " -> " << reply.body;
  }
  RecordProperty("fuzzed_bodies_answered_200", ok);
}

TEST_F(ServeHostile, PathLikeIdsAreNotFound) {
  HttpClient c(server_->port());
  for (const char* path :
       {"/api/clips/../../../../etc/passwd", "/api/clips/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
        "/api/clips/..%5c..%5cwindows", "/api/clips/0%00", "/api/clips/0;ls", "/api/clips/ 0",
        "/api/clips//etc/passwd/motion", "/api/clips/%252e%252e/motion", "/view?clip=../x&query=0",
        "/view?clip=0&query=/etc/passwd", "/library/%2e%2e/%2e%2e/etc/passwd",
        "/library/....//....//etc/passwd"}) {
    const HttpReply reply = c.get(path);
    EXPECT_TRUE(reply.status == 404 || reply.status == 400) << path << " -> " << reply.status;
    EXPECT_EQ(reply.body.find("root:"), std::string::npos) << path;
    EXPECT_EQ(reply.body.find(dir_->path().string()), std::string::npos) << path;
  }
}

// Slow clients: connections that send their headers (or body) a byte at a
// time, or nothing, are cut after --request-timeout (2 s here), so they
// cannot hold the workers: a normal request is answered meanwhile, and
// once they are cut.
TEST_F(ServeHostile, SlowClientsAreCut) {
  std::vector<std::unique_ptr<RawSocket>> slow;
  for (int i = 0; i < 6; ++i) {
    slow.push_back(std::make_unique<RawSocket>(server_->port()));
    ASSERT_TRUE(slow.back()->connected());
  }
  slow[0]->send_text("GET /api/health HTTP/1.1\r\nHo");  // half a header, then silence
  slow[1]->send_text(
      "POST /api/search HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Content-Length: 1000\r\n\r\n{\"cl");  // a body that never comes
  // (2-5: connected, nothing sent.) Dribble a byte every 300 ms into 0.
  const auto start = std::chrono::steady_clock::now();
  std::thread dribble([&] {
    for (int i = 0; i < 20; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      if (!slow[0]->send_text("X")) return;
    }
  });
  // With 4 workers and 6 slow connections, a normal request still gets through.
  const HttpReply health = HttpClient(server_->port(), 20).get("/api/health");
  EXPECT_EQ(health.status, 200);
  for (auto& s : slow) EXPECT_TRUE(s->closed_within(8000)) << "a slow connection was never cut";
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 9.0);
  dribble.join();
}

}  // namespace
}  // namespace motionsim::testing
