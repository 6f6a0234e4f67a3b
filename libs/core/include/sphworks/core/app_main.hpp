#pragma once
// The one catch of every executable (style lesson 10): runs the program's body and turns
// exceptions into a one-line message on stderr and the exit codes of error.hpp.
#include "sphworks/core/error.hpp"

#include <exception>
#include <iostream>
#include <new>

namespace sphworks {

template <class Body>
int run_guarded(Body&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory; use a coarser dr or a machine with more memory\n";
    return kExitRuntime;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace sphworks
