// Running gnuplot on a plot set (docs/post.md "plot"). The files are written into a staging
// folder inside the plot folder, gnuplot runs there, and only when it succeeded and every PNG
// is there are the files renamed into the plot folder (each rename atomic): a failed or
// interrupted plot leaves the earlier plots as they were.
#include "sphworks/core/error.hpp"
#include "sphworks/post/plot.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace sphworks::post {
namespace fs = std::filesystem;

namespace {

constexpr const char* kGnuplot = "gnuplot";
constexpr const char* kLog = "gnuplot.log";

/// Removes the staging folder on every way out.
struct Staging {
  fs::path dir;
  ~Staging() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o << text;
  o.close();
  if (!o) throw Error(path.string() + ": cannot write the file (disk full? permissions?)");
}

/// The first line of gnuplot's log that tells what went wrong, on one line.
std::string first_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line, context, err;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (line.find("line ") != std::string::npos && line.find(':') != std::string::npos) {
      err = line;
      break;
    }
    if (context.empty()) context = line;
  }
  return err.empty() ? context : err;
}

/// Runs gnuplot on the script in `dir` (as its working directory); returns its exit status,
/// or throws when it cannot be started.
int run_gnuplot(const fs::path& dir) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  struct Cleanup {
    posix_spawn_file_actions_t* a;
    ~Cleanup() { posix_spawn_file_actions_destroy(a); }
  } cleanup{&actions};
  // The relative names of the script (data files, PNGs) resolve in the plot folder, as when
  // an engineer reruns it there.
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, kLog, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string script = kPlotScript;
  std::string program = kGnuplot;
  char* argv[] = {program.data(), script.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, kGnuplot, &actions, nullptr, argv, environ);
  if (rc == ENOENT)
    throw Error(
        "sph-post plot: gnuplot not found (it draws the plots); install the Debian package "
        "gnuplot-nox (apt-get install gnuplot-nox, or bash scripts/setup.sh) and run again");
  if (rc != 0)
    throw Error(std::string("sph-post plot: cannot start gnuplot: ") + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(std::string("sph-post plot: waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

std::vector<fs::path> render_plot_set(const PlotSet& set, const fs::path& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir))
    throw InputError(input_message(out_dir.string(), "", "cannot create the plot folder",
                                   "give a writable folder with --out"));
  Staging staging{out_dir / (".plot-staging-" + std::to_string(::getpid()))};
  fs::remove_all(staging.dir, ec);
  fs::create_directories(staging.dir, ec);
  if (ec) throw Error(staging.dir.string() + ": cannot create the staging folder: " + ec.message());
  for (const PlotFile& f : set.files) write_file(staging.dir / f.name, f.text);

  const int status = run_gnuplot(staging.dir);
  if (status != 0)
    throw Error("sph-post plot: gnuplot failed (exit " + std::to_string(status) + ") on " +
                (out_dir / kPlotScript).string() + ": " + first_error(staging.dir / kLog));
  std::vector<fs::path> images;
  for (const Page& p : set.pages) {
    const fs::path png = staging.dir / p.image;
    if (!fs::is_regular_file(png) || fs::file_size(png) == 0)
      throw Error("sph-post plot: gnuplot wrote no " + p.image + ": " +
                  first_error(staging.dir / kLog));
  }
  // All there: move into place, data and script first, then the images.
  for (const PlotFile& f : set.files) fs::rename(staging.dir / f.name, out_dir / f.name);
  for (const Page& p : set.pages) {
    fs::rename(staging.dir / p.image, out_dir / p.image);
    images.push_back(out_dir / p.image);
  }
  return images;
}

}  // namespace sphworks::post
