#include "support/test_data.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace motionsim::testing {

namespace fs = std::filesystem;

fs::path source_dir() { return fs::path(MOTIONSIM_SOURCE_DIR); }
fs::path test_data_dir() { return source_dir() / "tests" / "data"; }
std::string test_data(const std::string& name) { return (test_data_dir() / name).string(); }
fs::path cli_path() { return fs::path(MOTIONSIM_CLI_PATH); }

bool running_under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

fs::path bcu_fbx_dir() {
  const fs::path dir = source_dir().parent_path() / "shared" / "data" / "bcu-mocap" / "fbx";
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return dir;
  return {};
}

std::vector<fs::path> bcu_fbx_files() {
  std::vector<fs::path> files;
  const fs::path dir = bcu_fbx_dir();
  if (dir.empty()) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".fbx") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TempDir::TempDir() {
  std::random_device device;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path candidate = fs::temp_directory_path() / ("motionsim-test-" + std::to_string(device()));
    if (fs::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

CliResult run_cli_under(const std::string& shell_prefix, const std::string& args) {
  TempDir dir;
  const std::string out_path = dir.file("stdout");
  const std::string err_path = dir.file("stderr");
  const std::string script = shell_prefix + "exec '" + cli_path().string() + "' " + args + " >'" +
                             out_path + "' 2>'" + err_path + "' </dev/null";
  // The script runs under sh -c so that a prefix (ulimit ...) applies to it only.
  std::string quoted = "'";
  for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const int status = std::system(("sh -c " + quoted).c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_text_file(out_path);
  result.err = read_text_file(err_path);
  return result;
}

CliResult run_cli(const std::string& args) { return run_cli_under("", args); }

}  // namespace motionsim::testing
