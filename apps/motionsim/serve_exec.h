#pragma once
// How `motionsim serve` starts the server: it replaces the motionsim process
// with motionsim-serve, found beside the running executable.

namespace motionsim::cli {

// The name of the server executable, installed beside motionsim.
inline constexpr const char* kServeExecutable = "motionsim-serve";

// Runs motionsim-serve from the directory of the running executable
// (/proc/self/exe) with this process's command line (argv[1..]), in this
// process (exec: same pid, standard streams, signals and exit code). Throws
// Error(kNotFound) naming the path when it is missing, Error(kInternal) when
// it cannot be run; returns only by throwing.
[[noreturn]] void exec_serve_executable(char** argv);

}  // namespace motionsim::cli
