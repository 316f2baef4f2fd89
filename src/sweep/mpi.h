/* sweep_mpi.h - the process side of the MPI sweep executor (sweep_mpi.c, built when CMake finds
 * MPI and defines CL_HAVE_MPI): MPI is initialised only when a launcher (mpirun, srun) started the
 * process, rank 0 runs the scene and writes the file, the other ranks integrate sweep members it
 * hands out. Without CL_HAVE_MPI, or when not launched, a process is rank 0 of 1.
 *
 * The protocol every non-zero rank of `chaoslab run` follows, whatever happens to it: it ends by
 * telling rank 0 it is idle (or why it failed) and waits until rank 0 releases it, so neither side
 * waits for the other forever. */
#ifndef CL_SWEEP_MPI_H
#define CL_SWEEP_MPI_H

#include "chaoslab.h"

#ifdef CL_HAVE_MPI
/* Initialise MPI when a launcher started this process (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK
 * in the environment); a no-op otherwise. 0 on success. */
int cl_mpi_start(int *argc, char ***argv);
/* Rank 0: release every rank still waiting; then (every rank) finalise MPI. No-op when not started. */
void cl_mpi_stop(void);
int cl_mpi_active(void); /* 1: MPI is initialised (launched) */
int cl_mpi_rank(void);   /* this process's rank (0 when not active) */
int cl_mpi_ranks(void);  /* processes of the run (1 when not active) */
/* Rank 0: the members received from other ranks so far, their packed bytes and the seconds spent
 * receiving and unpacking them (the gather's cost on the rank that collects); the mean seconds
 * collect took per member (writing it into the file). */
void cl_mpi_gather_stats(long *members, double *bytes, double *seconds, double *write_each);
/* A non-zero rank that cannot take part (its scene did not load, ...): send e to rank 0, which
 * stops the sweep with it, and wait to be released. Without e (NULL): report idle. */
void cl_mpi_worker_done(const struct cl_error *e);
#else
static inline int cl_mpi_start(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return 0;
}
static inline void cl_mpi_stop(void) {}
static inline int cl_mpi_active(void) { return 0; }
static inline int cl_mpi_rank(void) { return 0; }
static inline int cl_mpi_ranks(void) { return 1; }
static inline void cl_mpi_gather_stats(long *members, double *bytes, double *seconds, double *write_each)
{
    *members = 0;
    *bytes = *seconds = *write_each = 0;
}
static inline void cl_mpi_worker_done(const struct cl_error *e) { (void)e; }
#endif

/* The worker side of a distributed sweep (run_scene.c): plan the scene and give its members to
 * executor o->executor without collecting them (the executor sends them to the rank that does). */
enum cl_status cl_run_scene_serve(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_error *e);

#endif /* CL_SWEEP_MPI_H */
