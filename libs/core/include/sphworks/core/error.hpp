#pragma once
// Typed errors of sphworks. Libraries throw; each executable's main catches once and maps them
// to exit codes: InputError (bad input or usage, the user can fix it) -> 2, Error -> 1.
#include <stdexcept>
#include <string>

namespace sphworks {

/// A runtime failure: something went wrong that is not the input's fault (exit code 1).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a file, a case key, a command-line value. The message names the file, the place
/// and the fix, on one line (exit code 2).
class InputError : public Error {
 public:
  using Error::Error;
};

/// Marks an error thrown alike on every MPI rank (they agreed on it, docs/parallel.md): the
/// executable prints it once, on rank 0, and every rank exits with its code. An error without
/// the mark may have been thrown on one rank only, which then aborts all ranks.
class CollectiveFailure {
 public:
  virtual ~CollectiveFailure() = default;
};

/// `Base` (Error, InputError, ...) with the CollectiveFailure mark.
template <class Base>
class Collective : public Base, public CollectiveFailure {
 public:
  using Base::Base;
};

/// Builds the one-line message "FILE[:PLACE]: WHAT[; FIX]" used by every InputError.
std::string input_message(const std::string& file, const std::string& place,
                          const std::string& what, const std::string& fix = {});

/// Exit codes shared by every executable.
enum ExitCode : int { kExitOk = 0, kExitRuntime = 1, kExitInput = 2 };

}  // namespace sphworks
