// motionsim serve's API as a client meets it: every route, every error with
// its status, the search document against `motionsim search --json` (the
// same library job), limits, CORS, the warning off loopback and the clean
// stop. A server process per suite, on a free loopback port.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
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

json parse_ok(const CliResult& result) {
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return json::parse(result.out);
}

// The JSON error shape: {"status": S, "error": MESSAGE}, S the HTTP status.
void expect_error(const HttpReply& reply, int status, const std::string& needle = {}) {
  EXPECT_EQ(reply.status, status) << reply.body;
  const json body = json::parse(reply.body, nullptr, false);
  ASSERT_TRUE(body.is_object()) << reply.body;
  EXPECT_EQ(body["status"], status);
  ASSERT_TRUE(body["error"].is_string());
  if (!needle.empty()) {
    EXPECT_NE(body["error"].get<std::string>().find(needle), std::string::npos) << body["error"];
  }
  EXPECT_EQ(reply.header("Content-Type"), "application/json");
}

// 12 synthetic takes (4 movements x 3), indexed; one server for the suite.
class ServeApi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    ASSERT_EQ(run_cli("synth --out " + sh(dir_->path() / "takes") +
                      " --movements 4 --takes 3 --frames 80")
                  .exit_code,
              0);
    index_ = (dir_->path() / "lib.msidx").string();
    ASSERT_EQ(run_cli("index build " + sh(dir_->path() / "takes") + " -o " + sh(index_)).exit_code,
              0);
    server_ = new ServerProcess(index_, {"--max-upload-mb", "1"});
    ASSERT_TRUE(server_->started()) << server_->first_line() << server_->stderr_text();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static HttpClient client() { return HttpClient(server_->port()); }
  static fs::path take(const std::string& stem) { return dir_->path() / "takes" / (stem + ".bvh"); }
  static std::vector<json> all_clips() {
    const json list = json::parse(client().get("/api/clips?limit=1000").body);
    return list["clips"].get<std::vector<json>>();
  }
  static TempDir* dir_;
  static std::string index_;
  static ServerProcess* server_;
};
TempDir* ServeApi::dir_ = nullptr;
std::string ServeApi::index_;
ServerProcess* ServeApi::server_ = nullptr;

TEST_F(ServeApi, PrintsItsLoopbackUrl) {
  EXPECT_NE(server_->first_line().find("http://127.0.0.1:" + std::to_string(server_->port()) + "/"),
            std::string::npos)
      << server_->first_line();
  EXPECT_NE(server_->first_line().find("12 clips"), std::string::npos);
}

TEST_F(ServeApi, Health) {
  const HttpReply reply = client().get("/api/health");
  ASSERT_EQ(reply.status, 200);
  const json body = json::parse(reply.body);
  EXPECT_EQ(body["status"], "ok");
  EXPECT_EQ(body["clips"], 12);
  EXPECT_EQ(body["joints"].size(), 8u);
  EXPECT_EQ(body["rerank_metrics"].size(), 15u);  // 5 parameterisations x 3 correlations
}

TEST_F(ServeApi, ClipsListTheIndexInOrderAndPage) {
  // The index's own listing, by the CLI.
  const json info = parse_ok(run_cli("index info " + sh(index_) + " --json"));
  const std::vector<json> clips = all_clips();
  ASSERT_EQ(clips.size(), 12u);
  ASSERT_EQ(info["clips"].size(), 12u) << info.dump();
  for (std::size_t i = 0; i < clips.size(); ++i) {
    EXPECT_EQ(clips[i]["id"], i);
    EXPECT_EQ(clips[i]["name"], info["clips"][i]["name"]);
    EXPECT_EQ(clips[i]["frames"], info["clips"][i]["frames"]);
    EXPECT_DOUBLE_EQ(clips[i]["fps"].get<double>(), info["clips"][i]["fps"].get<double>());
    EXPECT_DOUBLE_EQ(clips[i]["seconds"].get<double>(),
                     (clips[i]["frames"].get<int>() - 1) / clips[i]["fps"].get<double>());
    EXPECT_FALSE(clips[i].contains("path"));  // no server path
  }
  // Pages of 5 cover the list exactly once, in order.
  std::vector<json> paged;
  for (int offset = 0; offset < 15; offset += 5) {
    const json page =
        json::parse(client().get("/api/clips?offset=" + std::to_string(offset) + "&limit=5").body);
    EXPECT_EQ(page["total"], 12);
    EXPECT_EQ(page["offset"], offset);
    for (const json& c : page["clips"]) paged.push_back(c);
  }
  EXPECT_EQ(paged, clips);
  // q: every term, case-insensitive, in the name.
  const json q = json::parse(client().get("/api/clips?q=SQUAT%20_02").body);
  std::vector<json> expected;
  for (const json& c : clips) {
    std::string name = c["name"];
    for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (name.find("squat") != std::string::npos && name.find("_02") != std::string::npos)
      expected.push_back(c);
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(q["total"], expected.size());
  EXPECT_EQ(q["clips"].get<std::vector<json>>(), expected);
}

TEST_F(ServeApi, ClipsRefuseBadPaging) {
  expect_error(client().get("/api/clips?limit=abc"), 400, "limit");
  expect_error(client().get("/api/clips?limit=1001"), 400, "limit");
  expect_error(client().get("/api/clips?offset=-1"), 400, "offset");
  expect_error(client().get("/api/clips?offset=99999999999999999999999"), 400, "offset");
}

TEST_F(ServeApi, ClipMetadataAndUnknownIds) {
  const std::vector<json> clips = all_clips();
  const json clip = json::parse(client().get("/api/clips/3").body);
  for (const char* key : {"id", "name", "frames", "fps", "seconds"})
    EXPECT_EQ(clip[key], clips[3][key]);
  EXPECT_EQ(clip["joints"].size(), 8u);
  EXPECT_EQ(clip["rig_joints"].size(), 8u);
  for (const char* id : {"12", "abc", "-1", "1e3", "99999999999999999999999", "%2e%2e", "0x1"})
    expect_error(client().get(std::string("/api/clips/") + id), 404);
  expect_error(client().get("/api/clips/12/motion"), 404);
}

TEST_F(ServeApi, MotionIsTheViewersClipOfTheSourceFile) {
  const std::vector<json> clips = all_clips();
  const HttpReply reply = client().get("/api/clips/2/motion");
  ASSERT_EQ(reply.status, 200) << reply.body;
  const json motion = json::parse(reply.body);
  EXPECT_EQ(motion["name"], clips[2]["name"]);
  EXPECT_EQ(motion["frames"], clips[2]["frames"]);
  const std::size_t joints = motion["joints"].size();
  EXPECT_EQ(motion["parents"].size(), joints);
  EXPECT_EQ(motion["measured"].size(), 8u);
  // base64 of frames x joints x 3 float32 values: 4 characters per 3 bytes.
  const std::size_t bytes = motion["frames"].get<std::size_t>() * joints * 3 * 4;
  EXPECT_EQ(motion["positions"].get<std::string>().size(), (bytes + 2) / 3 * 4);
}

TEST_F(ServeApi, SearchByClipIsTheCliSearchDocument) {
  const std::vector<json> clips = all_clips();
  const std::string query = fs::absolute(take(clips[4]["name"])).lexically_normal().string();
  for (const std::string options :
       {R"({"clip": 4})", R"({"clip": 4, "k": 3, "by": "position", "band": 0.2})",
        R"({"clip": 4, "k": 2, "rerank": "kendall-displacement", "shortlist": 6})",
        R"({"clip": 4, "k": 4, "subsequence": true})"}) {
    SCOPED_TRACE(options);
    const HttpReply reply = client().post("/api/search", options, "application/json");
    ASSERT_EQ(reply.status, 200) << reply.body;
    json served = json::parse(reply.body);
    const json o = json::parse(options);
    std::string flags = " -k " + std::to_string(o.value("k", 10));
    if (o.contains("by")) flags += " --by " + o["by"].get<std::string>();
    if (o.contains("band")) flags += " --band " + std::to_string(o["band"].get<double>());
    if (o.contains("rerank")) flags += " --rerank " + o["rerank"].get<std::string>();
    if (o.contains("shortlist"))
      flags += " --shortlist " + std::to_string(o["shortlist"].get<int>());
    if (o.value("subsequence", false)) flags += " --subsequence";
    json cli =
        parse_ok(run_cli("search " + sh(query) + " --index " + sh(index_) + flags + " --json"));
    // The same document; of the stats, which depend on the threads and the
    // order candidates met the thresholds (search.h), the candidates.
    EXPECT_EQ(served["stats"]["candidates"], cli["stats"]["candidates"]);
    served.erase("stats");
    cli.erase("stats");
    EXPECT_EQ(served, cli);
    EXPECT_EQ(served["excluded"], clips[4]["name"]);  // the query clip itself is left out
    for (const json& r : served["results"]) EXPECT_NE(r["index_clip"], 4);
  }
}

TEST_F(ServeApi, SearchByUploadIsTheCliSearchOfTheFile) {
  const fs::path file = take("Squat_02");
  const std::string bytes = read_text_file(file);
  const HttpReply reply = client().post_multipart(
      "/api/search", {{"file", bytes, "Squat_02.bvh"}, {"options", R"({"k": 5})", ""}});
  ASSERT_EQ(reply.status, 200) << reply.body;
  json served = json::parse(reply.body);
  // The upload is not a clip of the library: nothing left out, so the
  // file's own clip comes first at distance 0 (as with --include-self).
  json cli = parse_ok(
      run_cli("search " + sh(file) + " --index " + sh(index_) + " -k 5 --include-self --json"));
  EXPECT_EQ(served["query"], "Squat_02.bvh");
  EXPECT_TRUE(served["excluded"].is_null());
  EXPECT_EQ(served["results"], cli["results"]);
  EXPECT_EQ(served["results"][0]["clip"], "Squat_02");
  EXPECT_EQ(served["results"][0]["distance"], 0.0);
}

TEST_F(ServeApi, SearchRefusesBadOptionsByField) {
  const auto fields_of = [](const HttpReply& reply) {
    std::vector<std::string> fields;
    const json body = json::parse(reply.body);
    for (const json& p : body["problems"]) fields.push_back(p["field"]);
    return fields;
  };
  HttpClient c = client();
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {R"({"clip": 0, "k": 0})", {"k"}},
      {R"({"clip": 0, "by": "speed"})", {"by"}},
      {R"({"clip": 0, "band": -0.5})", {"band"}},
      {R"({"clip": 0, "rerank": "angular"})", {"rerank"}},
      {R"({"clip": 0, "shortlist": 12})", {"shortlist"}},
      {R"({"clip": 0, "rerank": "kendall-displacement", "shortlist": 5})", {"shortlist"}},
      {R"({"clip": 0, "subsequence": true, "band": 0.1})", {"band"}},
      {R"({"clip": 0, "k": "ten"})", {"k"}},
      {R"({"clip": 0, "k": 2.5})", {"k"}},
      {R"({"clip": 0, "subsequence": "yes"})", {"subsequence"}},
      {R"({"clip": 0, "threads": 64})", {"threads"}},
      {R"({"clip": 0, "brute_force": true})", {"brute_force"}},
      {R"({"clip": 0, "k": 1001})", {"k"}},
      {R"({"k": 3})", {"clip"}},
  };
  for (const auto& [body, fields] : cases) {
    SCOPED_TRACE(body);
    const HttpReply reply = c.post("/api/search", body, "application/json");
    expect_error(reply, 400);
    EXPECT_EQ(fields_of(reply), fields);
  }
  expect_error(c.post("/api/search", "{", "application/json"), 400, "JSON");
  expect_error(c.post("/api/search", "[1]", "application/json"), 400, "object");
  expect_error(c.post("/api/search", R"({"clip": 12})", "application/json"), 404, "no clip");
  expect_error(c.post("/api/search", R"({"clip": -1})", "application/json"), 404, "no clip");
  expect_error(c.post("/api/search", R"({"clip": 0})", "text/plain"), 415);
  // A multipart options part must not name a clip.
  const std::string bytes = read_text_file(take("Squat_02"));
  const HttpReply both = c.post_multipart(
      "/api/search", {{"file", bytes, "Squat_02.bvh"}, {"options", R"({"clip": 1})", ""}});
  expect_error(both, 400);
  EXPECT_EQ(fields_of(both), std::vector<std::string>{"clip"});
}

TEST_F(ServeApi, UploadErrors) {
  HttpClient c = client();
  const std::string good = read_text_file(take("Squat_02"));
  expect_error(c.post_multipart("/api/search", {{"options", "{}", ""}}), 400, "'file'");
  expect_error(c.post_multipart("/api/search", {{"file", good, "notes.txt"}}), 415, "notes.txt");
  expect_error(c.post_multipart("/api/search", {{"file", good, "Squat_02"}}), 415);
  // Unreadable motion: 422 naming the upload, never a server path.
  const std::string truncated = read_text_file(test_data("broken_truncated.bvh"));
  const HttpReply bad =
      c.post_multipart("/api/search", {{"file", truncated, "../../secret/broken.bvh"}});
  expect_error(bad, 422, "broken.bvh");
  EXPECT_EQ(bad.body.find("secret"), std::string::npos);
  EXPECT_EQ(bad.body.find(dir_->path().string()), std::string::npos);
  expect_error(c.post_multipart("/api/search", {{"file", std::string(1000, 'x'), "x.fbx"}}), 422,
               "x.fbx");
  expect_error(c.post_multipart("/api/search", {{"file", "", "empty.bvh"}}), 422, "empty.bvh");
  // A rig without the index's joints: 422.
  const std::string two_bone = read_text_file(test_data("two_bone_zxy.bvh"));
  expect_error(c.post_multipart("/api/search", {{"file", two_bone, "two_bone.bvh"}}), 422);
  // Larger than --max-upload-mb 1: 413, and the server still answers.
  expect_error(c.post_multipart("/api/search", {{"file", std::string(1100000, ' '), "big.bvh"}}),
               413);
  EXPECT_EQ(c.get("/api/health").status, 200);
}

TEST_F(ServeApi, ViewerPagesForAClipAndAnUpload) {
  HttpClient c = client();
  const std::vector<json> clips = all_clips();
  const HttpReply page = c.get("/view?clip=1&query=4&band=0.3");
  ASSERT_EQ(page.status, 200) << page.body;
  EXPECT_EQ(page.header("Content-Type"), "text/html; charset=utf-8");
  // The same page as `motionsim view RESULT QUERY --band 0.3 --json` reports.
  TempDir out;
  const json cli =
      parse_ok(run_cli("view " + sh(take(clips[1]["name"])) + " " + sh(take(clips[4]["name"])) +
                       " --band 0.3 -o " + sh(out.file("v.html")) + " --json"));
  const std::string cli_page = read_text_file(out.file("v.html"));
  // The data block is the same (titles differ: names here, file names there).
  const auto data_of = [](const std::string& html) {
    const std::string open = "<script type=\"application/json\" id=\"motionsim-data\">";
    const auto begin = html.find(open) + open.size();
    return html.substr(begin, html.find("</script>", begin) - begin);
  };
  // Everything but the clips' display names (file names there, clip names here).
  const auto same_data = [&](const std::string& html) {
    json served = json::parse(data_of(html)), made = json::parse(data_of(cli_page));
    for (json* d : {&served, &made}) {
      (*d)["a"].erase("name");
      (*d)["b"].erase("name");
    }
    return served == made;
  };
  EXPECT_TRUE(same_data(page.body));
  EXPECT_EQ(cli["frames_b"], clips[4]["frames"]);
  const std::string bytes = read_text_file(take(clips[4]["name"]));
  const HttpReply uploaded = c.post_multipart(
      "/view",
      {{"file", bytes, "query.bvh"}, {"clip", "1", ""}, {"options", R"({"band": 0.3})", ""}});
  ASSERT_EQ(uploaded.status, 200) << uploaded.body;
  EXPECT_TRUE(same_data(uploaded.body));
  // by=position: the path position DTW finds, as `view --cost position` shows it.
  const HttpReply by_position = c.get("/view?clip=1&query=4&band=0.3&by=position");
  ASSERT_EQ(by_position.status, 200) << by_position.body;
  EXPECT_FALSE(same_data(by_position.body));  // another path than the angular one
  parse_ok(run_cli("view " + sh(take(clips[1]["name"])) + " " + sh(take(clips[4]["name"])) +
                   " --band 0.3 --cost position -o " + sh(out.file("v.html")) + " --json"));
  const std::string cli_position = read_text_file(out.file("v.html"));
  const auto without_names = [&](const std::string& html) {
    json d = json::parse(data_of(html));
    d["a"].erase("name");
    d["b"].erase("name");
    return d;
  };
  EXPECT_EQ(without_names(by_position.body), without_names(cli_position));
  const HttpReply uploaded_position =
      c.post_multipart("/view", {{"file", bytes, "query.bvh"},
                                 {"clip", "1", ""},
                                 {"options", R"({"band": 0.3, "by": "position"})", ""}});
  ASSERT_EQ(uploaded_position.status, 200) << uploaded_position.body;
  EXPECT_EQ(without_names(uploaded_position.body), without_names(cli_position));
  expect_error(c.get("/view?clip=1&query=4&by=euclid"), 400, "by");
  expect_error(c.get("/view?clip=1"), 400);
  expect_error(c.get("/view?clip=1&query=99"), 404);
  expect_error(c.get("/view?clip=1&query=2&band=-1"), 400, "band");
  expect_error(c.get("/view?clip=1&query=2&band=wide"), 400, "band");
  expect_error(c.post_multipart("/view", {{"file", bytes, "q.bvh"}}), 400, "'clip'");
}

TEST_F(ServeApi, PageAndItsFilesOnly) {
  HttpClient c = client();
  const HttpReply page = c.get("/");
  ASSERT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<script type=\"module\" src=\"/library/main.js\">"), std::string::npos);
  EXPECT_NE(page.header("Content-Security-Policy").find("connect-src 'self'"), std::string::npos);
  for (const char* file : {"main.js", "api.js", "library.css", "index.html"})
    EXPECT_EQ(c.get(std::string("/library/") + file).status, 200) << file;
  EXPECT_EQ(c.get("/library/main.js").header("Content-Type"), "text/javascript; charset=utf-8");
  // Nothing else is served: no files from disk, whatever the path says.
  for (const char* path :
       {"/library/missing.js", "/library/..%2F..%2Fetc%2Fpasswd", "/library/../../etc/passwd",
        "/etc/passwd", "/api/clips/..%2F0", "/api/clips/0/../../../etc/passwd", "/api"}) {
    SCOPED_TRACE(path);
    const HttpReply reply = c.get(path);
    EXPECT_TRUE(reply.status == 404 || reply.status == 400) << reply.status;
    EXPECT_EQ(reply.body.find("root:"), std::string::npos);
  }
  expect_error(c.get("/nothing/here"), 404);
}

TEST_F(ServeApi, NoCorsUnlessAsked) {
  EXPECT_EQ(client().get("/api/health").header("Access-Control-Allow-Origin"), "");
  ServerProcess cors(index_, {"--cors", "http://tools.example"});
  ASSERT_TRUE(cors.started()) << cors.stderr_text();
  HttpClient c(cors.port());
  EXPECT_EQ(c.get("/api/health").header("Access-Control-Allow-Origin"), "http://tools.example");
  const HttpReply preflight = c.options("/api/search");
  EXPECT_EQ(preflight.status, 204);
  EXPECT_NE(preflight.header("Access-Control-Allow-Methods").find("POST"), std::string::npos);
  EXPECT_EQ(cors.stop(), 0);
}

TEST_F(ServeApi, WarnsOffLoopback) {
  ServerProcess open(index_, {"--host", "0.0.0.0"});
  ASSERT_TRUE(open.started()) << open.stderr_text();
  EXPECT_EQ(open.stop(), 0);
  EXPECT_NE(open.stderr_text().find("no authentication"), std::string::npos) << open.stderr_text();
  EXPECT_EQ(server_->stderr_text().find("no authentication"), std::string::npos);
}

TEST_F(ServeApi, RefusesBadStartsWithOneLine) {
  const CliResult missing = run_cli("serve " + sh(dir_->path() / "missing.msidx") + " --port 0");
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("missing.msidx"), std::string::npos);
  const CliResult port = run_cli("serve " + sh(index_) + " --port 70000");
  EXPECT_EQ(port.exit_code, 1) << port.err;
  const CliResult taken =
      run_cli("serve " + sh(index_) + " --port " + std::to_string(server_->port()));
  EXPECT_EQ(taken.exit_code, 1) << taken.err;
  EXPECT_NE(taken.err.find("cannot listen"), std::string::npos) << taken.err;
}

// Busy: with one search running at once and no queue, concurrent searches
// beyond the first are refused with 503, never queued without bound; each
// answer is either the search or the 503 error.
TEST_F(ServeApi, BusyIs503) {
  TempDir long_takes;
  ASSERT_EQ(run_cli("synth --out " + sh(long_takes.path() / "takes") +
                    " --movements 2 --takes 3 --frames 1500")
                .exit_code,
            0);
  const std::string index = long_takes.file("long.msidx");
  ASSERT_EQ(
      run_cli("index build " + sh(long_takes.path() / "takes") + " -o " + sh(index)).exit_code, 0);
  ServerProcess busy(index, {"--searches", "1", "--queue", "0"});
  ASSERT_TRUE(busy.started()) << busy.stderr_text();
  std::vector<int> statuses(12, 0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < statuses.size(); ++i) {
    threads.emplace_back([&, i] {
      HttpClient c(busy.port());
      const HttpReply reply =
          c.post("/api/search", R"({"clip": 0, "k": 5, "by": "position"})", "application/json");
      statuses[i] = reply.status;
      if (reply.status == 503) expect_error(reply, 503, "busy");
    });
  }
  for (std::thread& t : threads) t.join();
  const auto count = [&](int s) { return std::count(statuses.begin(), statuses.end(), s); };
  EXPECT_GE(count(200), 1);
  EXPECT_GE(count(503), 1);
  EXPECT_EQ(count(200) + count(503), static_cast<long>(statuses.size()));
  EXPECT_EQ(busy.stop(), 0);
}

// SIGTERM while a search runs: the search is answered, then the process
// exits 0 having said so.
TEST_F(ServeApi, StopsCleanlyFinishingRequestsInFlight) {
  TempDir long_takes;
  ASSERT_EQ(run_cli("synth --out " + sh(long_takes.path() / "takes") +
                    " --movements 2 --takes 3 --frames 2500")
                .exit_code,
            0);
  const std::string index = long_takes.file("long.msidx");
  ASSERT_EQ(
      run_cli("index build " + sh(long_takes.path() / "takes") + " -o " + sh(index)).exit_code, 0);
  ServerProcess server(index, {"--threads", "1"});
  ASSERT_TRUE(server.started()) << server.stderr_text();
  HttpReply reply;
  std::thread search([&] {
    HttpClient c(server.port());
    reply = c.post("/api/search", R"({"clip": 0, "k": 5, "by": "position"})", "application/json");
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  kill(server.pid(), SIGTERM);
  search.join();
  EXPECT_EQ(reply.status, 200) << reply.body;
  EXPECT_EQ(server.stop(), 0);
  EXPECT_NE(server.stderr_text().find("stopped"), std::string::npos) << server.stderr_text();
}

}  // namespace
}  // namespace motionsim::testing
