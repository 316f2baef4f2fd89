/* sweep.h - sweep executors: what an executor runs (struct cl_sweep_job) and the executor table. */
#ifndef CL_SWEEP_H
#define CL_SWEEP_H

#include "analysis/analysis.h"

/* ===== Sweep executors ===== */

/* What an executor runs: n members, each into its own struct cl_member, handed back in member
 * order. */
struct cl_sweep_job {
    int n;                       /* members */
    int threads;                 /* threads the executor may use (0: all cores) */
    int threads_used;            /* set by the executor */
    /* Integrate member i into mb (zeroed by the executor); the status is kept in mb->st. */
    void (*run)(void *user, int i, struct cl_member *mb);
    /* Member i's finished buffer, in member order (0, 1, ...); returns the first failure. */
    enum cl_status (*collect)(void *user, int i, struct cl_member *mb, struct cl_error *e);
    void *user;
    cl_progress_fn progress;     /* fraction of members collected; may be NULL */
    void *progress_user;
    int first;                   /* the scene's index of member 0 (members before it were resumed from the
                                    journal): processes exchange scene indices, member i of the job is
                                    first + i (default 0) */
};

struct cl_executor {
    const char *name;
    const char *doc;
    /* Run every member of the job; stops at the first member whose collect fails. Frees every
     * member buffer it made. */
    enum cl_status (*run)(struct cl_sweep_job *job, struct cl_error *e);
};

extern const struct cl_executor cl_executor_openmp; /* sweep_openmp.c */
extern const struct cl_executor cl_executor_serial; /* sweep_serial.c */
#ifdef CL_HAVE_MPI
extern const struct cl_executor cl_executor_mpi;    /* sweep_mpi.c (built with MPI) */
#endif
extern const struct cl_executor *const cl_executors[]; /* registry.c, NULL-terminated; [0] the default */
const struct cl_executor *cl_registry_executor(const char *name); /* NULL: unknown */

#endif /* CL_SWEEP_H */
