#pragma once
// Starting a stage executable as a child process: its output copied to the terminal and to a
// log file, SIGINT and SIGTERM sent to sph-run passed on to it.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sphworks::pipeline {

struct ChildOutcome {
  int exit_code = 0;     ///< the child's exit status; 128 + N when killed by signal N
  int signal = 0;        ///< the signal that killed it, 0 when it exited
  double seconds = 0.0;  ///< wall-clock time
};

/// Runs argv (argv[0] a path to an executable, or a name looked up in PATH) and waits for it. Its stdout and stderr go to
/// `log_file` (appended) and, unless `quiet`, to this process's stderr. `on_start` is called
/// with the child's pid once it runs. A SIGINT or SIGTERM that reaches this process meanwhile
/// is sent on to the child (interrupted() then says so). Throws sphworks::Error when the child
/// cannot be started.
ChildOutcome run_child(const std::vector<std::string>& argv, const std::filesystem::path& log_file,
                       bool quiet, const std::function<void(pid_t)>& on_start);

/// The first SIGINT or SIGTERM received while a child ran (0: none).
int interrupted();

/// The command line as one shell-quoted string, for logs and the manifest.
std::string shell_join(const std::vector<std::string>& argv);

}  // namespace sphworks::pipeline
