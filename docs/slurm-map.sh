#!/bin/bash
# A Slurm batch script for a large sweep over MPI ranks: a map of the maximal Lyapunov exponent
# (Fig 3.6's member: t = 0 .. 100 s, DOP853 at 1e-10, tau = 0.1 s) over 10^6 initial values.
# docs/mpi.md has the scaling model behind the numbers below (about 12.8 ms per member on one
# core, 3.6 core-hours in all; rank 0 stops keeping up beyond about 140 cores while every member
# also writes its 1001-row /lyapunov_history).
#
#   sbatch docs/slurm-map.sh [SCENE [OUT.h5]]
#
# One MPI rank per socket-sized group of cores, OpenMP threads inside it (--threads): 4 nodes x
# 8 ranks x 4 threads = 128 cores. Rank 0 hands out the members and writes OUT.h5; put it on a file
# system rank 0 can write fast (the history alone is ~24 GB for 10^6 members).
#SBATCH --job-name=chaoslab-map
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
#SBATCH --output=chaoslab-map-%j.log
set -euo pipefail

ROOT=${CHAOSLAB_ROOT:-$HOME/chaoslab}
CL=$ROOT/build/chaoslab
SCENE=${1:-$ROOT/data/scenes/fig3_6_mle_sweep.ini}
OUT=${2:-$SLURM_SUBMIT_DIR/map-$SLURM_JOB_ID.h5}
THREADS=${SLURM_CPUS_PER_TASK:-1}

# Systems written in a scene are compiled once into this cache (shared by the ranks: entries are
# renamed into place, so ranks that compile the same system at once do not clash).
export XDG_CACHE_HOME=$SLURM_SUBMIT_DIR/.chaoslab-cache
export OMP_PLACES=cores OMP_PROC_BIND=close

# 10^6 members along gamma(0) (one swept key; a scene with a grid of two keys works the same way).
SETS=(--set 'initial.gamma=range(0.000003, 3.1, 0.0000031)')

# Open MPI's mpirun reads the allocation from Slurm: one rank per task, each bound to its
# --cpus-per-task cores. (With a Slurm built with PMIx: srun --mpi=pmix --cpu-bind=cores "$CL" ...)
mpirun -q --map-by "slot:PE=$THREADS" --bind-to core \
    "$CL" run "$SCENE" -o "$OUT" --threads "$THREADS" "${SETS[@]}"

"$CL" info "$OUT" --attr mpi_ranks
"$CL" info "$OUT" --attr wall_time
