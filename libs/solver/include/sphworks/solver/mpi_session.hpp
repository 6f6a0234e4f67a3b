#pragma once
// The MPI lifetime of one process (design §3: sph-solve runs under mpirun). An executable's main
// holds one MpiSession for its whole run; libraries never initialise MPI themselves.
//
// The thread level is MPI_THREAD_FUNNELED: OpenMP threads inside a rank never call MPI, only
// the thread that initialised it does. Run without mpiexec, Open MPI starts as a singleton (one
// rank; about half a second).
#include <mpi.h>

namespace sphworks::solver {

class MpiSession {
 public:
  /// Initialises MPI (MPI_Init_thread, MPI_THREAD_FUNNELED) unless it is initialised already;
  /// argc/argv may be null. Throws sphworks::Error when MPI was finalised before (it cannot be
  /// initialised twice), when MPI_Init_thread fails, or when the library cannot provide
  /// MPI_THREAD_FUNNELED.
  explicit MpiSession(int* argc = nullptr, char*** argv = nullptr);
  /// Finalises MPI only if this session initialised it (and nobody finalised it since).
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }  ///< rank in MPI_COMM_WORLD
  int size() const { return size_; }  ///< ranks in MPI_COMM_WORLD
  /// True when this session called MPI_Init_thread (and will finalise).
  bool owns_mpi() const { return owns_; }

 private:
  bool owns_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace sphworks::solver
