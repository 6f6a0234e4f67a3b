#pragma once
// Command-line handling shared by the executables: the common flags (--quiet, --version) and
// the mapping of CLI11's outcomes onto sphworks' exit codes.
#include "sphworks/core/error.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/io/case_file.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

namespace sphworks::apps {

struct CommonFlags {
  bool quiet = false;
};

inline void add_common_flags(CLI::App& app, CommonFlags& f) {
  app.add_flag("--quiet,-q", f.quiet, "print warnings and errors only");
  // CLI11's version flag: it answers before the required arguments are checked, so
  // `sph-run --version` works without a case file.
  const std::string name = app.get_name();
  app.set_version_flag(
      "--version",
      [name] { return name + " " + std::string(version()) + " (" + std::string(revision()) + ")"; },
      "print the version and exit");
}

/// `--record FILE`: after a successful run, the stage writes the case keys it read, with their
/// values, to FILE (io::write_key_record). sph-run compares them on its next run to decide
/// whether the stage must run again (docs/sph-run.md).
inline void add_record_option(CLI::App& app, std::string& record) {
  app.add_option("--record", record, "write the case keys this stage read to FILE (for sph-run)");
}

/// Parses; returns an exit code when the program should stop now (help, version, bad usage).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << " (try --help)\n";
    return kExitInput;
  }
  return std::nullopt;
}

/// The run folder of a case: `given` when not empty, else io::default_run_dir.
inline std::filesystem::path run_dir_of(const io::CaseConfig& config, const std::string& variant,
                                        const std::filesystem::path& given) {
  return given.empty() ? io::default_run_dir(config, variant) : given;
}

}  // namespace sphworks::apps
