// MpiSession: initialise MPI once per process, finalise only what we initialised.
#include "sphworks/solver/mpi_session.hpp"

#include "sphworks/core/error.hpp"

#include <string>

namespace sphworks::solver {

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (finalised)
    throw Error("MpiSession: MPI was already finalised in this process; it cannot start again");
  if (!initialised) {
    int provided = MPI_THREAD_SINGLE;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      throw Error("MpiSession: MPI_Init_thread failed");
    owns_ = true;
    // OpenMP threads run between MPI calls of the main thread: FUNNELED is the least that
    // makes that legal. Refuse a library that offers less rather than run on undefined ground.
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      owns_ = false;
      throw Error("MpiSession: the MPI library provides thread level " + std::to_string(provided) +
                  ", below MPI_THREAD_FUNNELED, which OpenMP inside a rank needs");
    }
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (!owns_) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

}  // namespace sphworks::solver
