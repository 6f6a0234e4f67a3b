#!/bin/bash
# A cluster run of sph-solve under Slurm (docs/scaling.md): N nodes x R ranks per node x T
# OpenMP threads per rank. Submit from the repository with
#     sbatch --nodes=32 --ntasks-per-node=32 --cpus-per-task=1 scripts/cluster/sph-solve.slurm \
#            cases/spheric-test2/case.toml --variant paper
# The run folder must be on a file system every node sees (Lustre, GPFS, NFS): the snapshots and
# checkpoints are single HDF5 files written by all ranks through MPI-IO. Prepare the inputs
# first, on one node (sph-mesh2particles and sph-wall are not MPI programs):
#     build/apps/sph-mesh2particles/sph-mesh2particles CASE --variant V
#     build/apps/sph-wall/sph-wall CASE --variant V
#SBATCH --job-name=sph-solve
#SBATCH --time=24:00:00
#SBATCH --output=sph-solve-%j.log
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: sbatch [slurm options] scripts/cluster/sph-solve.slurm CASE.toml [sph-solve options]" >&2
  exit 2
fi
# One thread per core given to each rank; threads never call MPI (MPI_THREAD_FUNNELED).
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
export OMP_PLACES=cores OMP_PROC_BIND=close
sph_solve="${SPH_SOLVE:-$PWD/build/apps/sph-solve/sph-solve}"
# A run that reached its time limit resumes from out/checkpoint.h5 (written every
# output.checkpoint_every steps) when resubmitted with --restart, on any number of ranks.
srun --mpi=pmix --cpu-bind=cores "$sph_solve" "$@" --set "solver.threads=$OMP_NUM_THREADS"
