#pragma once
// Locating test data: the project's own files under tests/data, and the
// paper's data set in ../shared/data/bcu-mocap relative to the project root.

#include <filesystem>
#include <string>
#include <vector>

namespace motionsim::testing {

std::filesystem::path source_dir();
std::filesystem::path test_data_dir();           // tests/data
std::string test_data(const std::string& name);  // tests/data/<name>
std::filesystem::path cli_path();                // the built motionsim executable

// The folder of the real FBX takes, or empty when it is absent. Use
// MOTIONSIM_REQUIRE_BCU_DATA() at the top of a test that needs it.
std::filesystem::path bcu_fbx_dir();
std::vector<std::filesystem::path> bcu_fbx_files();  // sorted by name
bool running_under_ci();

// A fresh empty temporary directory, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Runs the CLI with `args` (a shell-quoted argument string), capturing
// stdout, stderr and the exit code.
struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
CliResult run_cli(const std::string& args);
// The same with shell commands run first in the CLI's shell (e.g. "ulimit -v
// 2000000; "), applying to the CLI process only.
CliResult run_cli_under(const std::string& shell_prefix, const std::string& args);

std::string read_text_file(const std::filesystem::path& path);
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace motionsim::testing

// Skips the test (outside CI) or fails it (under CI=true) when the real data
// set is absent.
#define MOTIONSIM_REQUIRE_BCU_DATA()                                                         \
  do {                                                                                       \
    if (::motionsim::testing::bcu_fbx_dir().empty()) {                                       \
      if (::motionsim::testing::running_under_ci()) {                                        \
        FAIL() << "CI=true but ../shared/data/bcu-mocap/fbx is missing";                     \
      }                                                                                      \
      GTEST_SKIP() << "../shared/data/bcu-mocap/fbx not found next to the project: skipped"; \
    }                                                                                        \
  } while (0)
