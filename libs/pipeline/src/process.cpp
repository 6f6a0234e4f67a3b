#include "sphworks/pipeline/process.hpp"

#include "sphworks/core/error.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>

namespace sphworks::pipeline {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile pid_t g_child = 0;

extern "C" void forward_signal(int sig) {
  if (g_signal == 0) g_signal = sig;
  if (g_child > 0) ::kill(g_child, sig);
}

// Installs the forwarding handlers for the life of one child, and restores the old ones.
class SignalForwarding {
 public:
  SignalForwarding() {
    struct sigaction sa {};
    sa.sa_handler = forward_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a blocked read returns EINTR and the loop goes on
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalForwarding() {
    g_child = 0;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalForwarding(const SignalForwarding&) = delete;
  SignalForwarding& operator=(const SignalForwarding&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

int interrupted() { return g_signal; }

std::string shell_join(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN"
                                                        "OPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                                         std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

ChildOutcome run_child(const std::vector<std::string>& argv, const std::filesystem::path& log_file,
                       bool quiet, const std::function<void(pid_t)>& on_start) {
  if (argv.empty()) throw Error("run_child: empty command");
  std::ofstream log(log_file, std::ios::app | std::ios::binary);
  if (!log) throw InputError(log_file.string() + ": cannot write the stage log; check the folder");
  log << "$ " << shell_join(argv) << "\n" << std::flush;

  int fds[2];
  if (::pipe(fds) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  SignalForwarding forwarding;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Its own process group: a Ctrl-C at the terminal reaches sph-run alone, which passes it
    // on once (sph-solve takes a second signal as "stop now, no checkpoint").
    ::setpgid(0, 0);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execvp(args[0], args.data());  // a bare name is looked up in PATH (gnuplot)
    const std::string msg = std::string("error: cannot start ") + args[0] + ": " +
                            std::strerror(errno) + "\n";
    [[maybe_unused]] const auto w = ::write(STDERR_FILENO, msg.data(), msg.size());
    ::_exit(127);
  }
  g_child = pid;
  if (g_signal) ::kill(pid, g_signal);  // a signal that came before the child was known
  ::close(fds[1]);
  if (on_start) on_start(pid);

  char buf[8192];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    log.write(buf, n);
    log.flush();
    if (!quiet) {
      [[maybe_unused]] const auto w = ::write(STDERR_FILENO, buf, static_cast<size_t>(n));
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ChildOutcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFSIGNALED(status)) {
    out.signal = WTERMSIG(status);
    out.exit_code = 128 + out.signal;
  } else {
    out.exit_code = WEXITSTATUS(status);
  }
  return out;
}

}  // namespace sphworks::pipeline
