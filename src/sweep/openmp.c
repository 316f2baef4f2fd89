/* openmp.c - the sweep executor on one machine: members run on OpenMP threads in chunks of
 * 4 x threads (dynamic schedule, one member at a time), each into its own buffer, and are handed
 * back in member order after each chunk, so the file does not depend on the number of threads
 * or on scheduling. */
#include "sweep/sweep.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

/* A chunk: the members whose rows are held until the chunk is collected. */
static int openmp_in_flight(int threads, int members)
{
    int t = cl_sweep_threads(threads, INT_MAX);
    return 4 * t < members ? 4 * t : members;
}

static enum cl_status openmp_run(struct cl_sweep_job *job, struct cl_error *e)
{
    int n = job->n;
    int threads = cl_sweep_threads(job->threads, n);
    enum cl_status st = CL_OK;
    job->threads_used = threads;
    int chunk = openmp_in_flight(threads, n);
    struct cl_member *mbs = calloc((size_t)chunk, sizeof *mbs);
    if (!mbs) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    for (int c0 = 0; c0 < n && st == CL_OK; c0 += chunk) {
        int c1 = c0 + chunk < n ? c0 + chunk : n;
        memset(mbs, 0, (size_t)chunk * sizeof *mbs);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
        for (int i = c0; i < c1; i++) {
            job->run(job->user, i, &mbs[i - c0]);
        }
        for (int i = c0; i < c1; i++) {
            if (st == CL_OK) {
                st = job->collect(job->user, i, &mbs[i - c0], e);
            }
            cl_member_free(&mbs[i - c0]);
        }
        if (st == CL_OK && job->progress && job->progress((double)c1 / n, job->progress_user)) {
            st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted after %d of %d sweep members", c1, n);
        }
    }
    free(mbs);
    return st;
}

const struct cl_executor cl_executor_openmp = {
    .name = "openmp",
    .doc = "sweep members on the threads of one machine (OpenMP), collected in member order",
    .run = openmp_run,
    .in_flight = openmp_in_flight,
};
