/* sweep.c - what the rest of chaoslab asks of the sweep executors, through the table
 * (cl_executors[]): the executor of a run by name, the threads of a sweep, and the life cycle of
 * the one executor whose launcher started this process (it spans processes: start, stop,
 * is_worker, done, stats). */
#include "sweep/sweep.h"

#include <omp.h>

/* The executor cl_sweep_start started (NULL: none, this process is the whole run). */
static const struct cl_executor *started;

const struct cl_executor *cl_sweep_executor(const char *name)
{
    return name ? cl_registry_executor(name) : cl_executors[0];
}

int cl_sweep_threads(int threads, int members)
{
    int t = threads > 0 ? threads : omp_get_max_threads();
    return t > members ? members : t;
}

enum cl_status cl_sweep_start(int *argc, char ***argv, struct cl_error *e)
{
    for (int i = 0; cl_executors[i] && !started; i++) {
        const struct cl_executor *x = cl_executors[i];
        int r = x->start ? x->start(argc, argv, e) : 0;
        if (r == 1) {
            started = x;
        } else if (r != 0) {
            return e->code;
        }
    }
    return CL_OK;
}

void cl_sweep_stop(void)
{
    if (started) {
        started->stop();
        started = NULL;
    }
}

const char *cl_sweep_started(void)
{
    return started ? started->name : NULL;
}

int cl_sweep_is_worker(void)
{
    return started && started->is_worker();
}

void cl_sweep_done(const struct cl_error *e)
{
    if (started) {
        started->done(e);
    }
}

void cl_sweep_stats(struct cl_sweep_processes *s)
{
    /* One process: nothing exchanged. The names stay those of the files and summaries written
     * since the executor over MPI ranks was the first to span processes. */
    *s = (struct cl_sweep_processes){.processes = 1, .processes_name = "MPI ranks", .processes_attr = "mpi_ranks"};
    if (started) {
        started->stats(s);
    }
}
