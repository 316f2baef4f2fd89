#!/bin/bash
# A Slurm batch script for a large sweep over MPI ranks: by default a MEGNO map of the spring
# pendulum over a 1000 x 1000 grid of initial angles (data/scenes/megno_map.ini at t = 0 .. 200 s);
# with a scene argument, its own sweep (e.g. Fig 3.6's maximal-Lyapunov member over 10^6 values).
# A job killed at the end of its time slot (Slurm sends SIGTERM) keeps its finished members in
# OUT.resume: resubmit with RESUME=1 and only the missing members are computed.
# docs/mpi.md has the scaling model behind the numbers below (about 12.8 ms per member on one
# core, 3.6 core-hours in all; rank 0 stops keeping up beyond about 140 cores while every member
# also writes its 1001-row /lyapunov_history).
#
#   sbatch scripts/slurm-map.sh [SCENE [OUT.h5]]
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
SCENE=${1:-$ROOT/data/scenes/megno_map.ini}
OUT=${2:-$SLURM_SUBMIT_DIR/map-$SLURM_JOB_ID.h5}
THREADS=${SLURM_CPUS_PER_TASK:-1}

# Systems written in a scene are compiled once into this cache (shared by the ranks: entries are
# renamed into place, so ranks that compile the same system at once do not clash).
export XDG_CACHE_HOME=$SLURM_SUBMIT_DIR/.chaoslab-cache
export OMP_PLACES=cores OMP_PROC_BIND=close

# 10^6 members: the grid gamma(0) x theta(0), 1000 x 1000 (the first key varies slowest).
SETS=()
if [ -z "${1:-}" ]; then
    SETS=(--set 'initial.gamma=range(0.0031, 3.1, 0.0031)' --set 'initial.theta=range(0.00628, 6.28, 0.00628)')
fi
[ "${RESUME:-0}" = 1 ] && SETS+=(--resume)

# Open MPI's mpirun reads the allocation from Slurm: one rank per task, each bound to its
# --cpus-per-task cores. (With a Slurm built with PMIx: srun --mpi=pmix --cpu-bind=cores "$CL" ...)
mpirun -q --map-by "slot:PE=$THREADS" --bind-to core \
    "$CL" run "$SCENE" -o "$OUT" --threads "$THREADS" "${SETS[@]}"

"$CL" info "$OUT" --attr mpi_ranks
"$CL" info "$OUT" --attr wall_time
