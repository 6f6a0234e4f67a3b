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
  bool version = false;
};

inline void add_common_flags(CLI::App& app, CommonFlags& f) {
  app.add_flag("--quiet,-q", f.quiet, "print warnings and errors only");
  app.add_flag("--version", f.version, "print the version and exit");
}

/// `--record FILE`: after a successful run, the stage writes the case keys it read, with their
/// values, to FILE (io::write_key_record). sph-run compares them on its next run to decide
/// whether the stage must run again (docs/sph-run.md).
inline void add_record_option(CLI::App& app, std::string& record) {
  app.add_option("--record", record, "write the case keys this stage read to FILE (for sph-run)");
}

/// Parses; returns an exit code when the program should stop now (help, version, bad usage).
inline std::optional<int> parse_command_line(CLI::App& app, const CommonFlags& f, int argc,
                                             char** argv) {
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": " << e.what() << " (try --help)\n";
    return kExitInput;
  }
  if (f.version) {
    std::cout << name << " " << version() << " (" << revision() << ")\n";
    return kExitOk;
  }
  return std::nullopt;
}

/// The run folder of a case: `given` when not empty, else io::default_run_dir.
inline std::filesystem::path run_dir_of(const io::CaseConfig& config, const std::string& variant,
                                        const std::filesystem::path& given) {
  return given.empty() ? io::default_run_dir(config, variant) : given;
}

}  // namespace sphworks::apps
