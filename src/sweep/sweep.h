/* sweep.h - sweep executors: what an executor runs (struct cl_sweep_job), the executor table and
 * the hooks through which the rest of chaoslab uses it (sweep.c walks cl_executors[] for them):
 * the memory a sweep holds (in_flight) and, for an executor that spans processes, their life
 * cycle (start, stop, is_worker, done, stats). No file outside src/sweep/ names an executor. */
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
    /* Member i's finished buffer, in member order (0, 1, ...); returns the first failure. NULL on
     * a worker process: the executor sends the member to the process that collects. */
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
    /* Members whose rows this process holds at once, for threads (0: all cores) and members > 0
     * (the cost estimate's memory). */
    int (*in_flight)(int threads, int members);
    int round_trip;              /* 1: every member is packed and unpacked again in this process
                                    (its packed form is held twice; default 0) */
    /* The life cycle of an executor that spans processes; NULL (all five) for one that runs in
     * this process. start: join the processes a launcher started with this one: 1 when it did
     * (this executor then runs every `run` of the command, see cl_sweep_started), 0 when this
     * process was not launched so, -1 with e set when it failed. */
    int (*start)(int *argc, char ***argv, struct cl_error *e);
    void (*stop)(void);          /* release the other processes (the collecting one), then leave */
    int (*is_worker)(void);      /* 1: this process integrates members another one hands out */
    /* A worker that has finished (e NULL) or cannot go on (e: sent to the collecting process,
     * which stops the sweep with it): say so and wait to be released. */
    void (*done)(const struct cl_error *e);
    void (*stats)(struct cl_sweep_processes *s); /* what the processes exchanged so far */
};

extern const struct cl_executor cl_executor_openmp; /* sweep/openmp.c */
extern const struct cl_executor cl_executor_serial; /* sweep/serial.c */
#ifdef CL_HAVE_MPI
extern const struct cl_executor cl_executor_mpi;    /* sweep/mpi.c (built with MPI) */
#endif
extern const struct cl_executor *const cl_executors[]; /* registry.c, NULL-terminated; [0] the default */
const struct cl_executor *cl_registry_executor(const char *name); /* NULL: unknown */

/* The executor of a sweep by name (NULL: the default, cl_executors[0]); NULL when unknown. */
const struct cl_executor *cl_sweep_executor(const char *name);
/* Threads a sweep of members runs on when threads were asked (0: all cores), at most members
 * (INT_MAX: no bound). */
int cl_sweep_threads(int threads, int members);

#endif /* CL_SWEEP_H */
