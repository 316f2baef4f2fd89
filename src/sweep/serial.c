/* serial.c - the sweep executor that runs members one after another in this process and
 * hands each back through its packed form (cl_member_pack / cl_member_unpack), exactly as a
 * distributed executor receives members from other processes. The reference for any executor:
 * its files must be byte-identical to this one's. */
#include "sweep/sweep.h"

#include <stdlib.h>
#include <string.h>

/* One member at a time. */
static int serial_in_flight(int threads, int members)
{
    (void)threads;
    (void)members;
    return 1;
}

static enum cl_status serial_run(struct cl_sweep_job *job, struct cl_error *e)
{
    enum cl_status st = CL_OK;
    struct cl_member *mb = malloc(sizeof *mb), *back = malloc(sizeof *back);
    job->threads_used = 1;
    if (!mb || !back) {
        free(mb);
        free(back);
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < job->n && st == CL_OK; i++) {
        memset(mb, 0, sizeof *mb);
        job->run(job->user, i, mb);
        size_t len = cl_member_packed_size(mb);
        unsigned char *buf = malloc(len);
        if (!buf) {
            st = cl_error_set(e, CL_ERR_NOMEM, "out of memory packing sweep member %d", i);
        } else {
            cl_member_pack(mb, buf);
            st = cl_member_unpack(buf, len, back, e);
            free(buf);
        }
        cl_member_free(mb);
        if (st == CL_OK) {
            st = job->collect(job->user, i, back, e);
        }
        cl_member_free(back);
        if (st == CL_OK && job->progress && job->progress((double)(i + 1) / job->n, job->progress_user)) {
            st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted after %d of %d sweep members", i + 1, job->n);
        }
    }
    free(mb);
    free(back);
    return st;
}

const struct cl_executor cl_executor_serial = {
    .name = "serial",
    .doc = "sweep members one after another, each handed back through its packed form (the reference executor)",
    .run = serial_run,
    .in_flight = serial_in_flight,
    .round_trip = 1,
};
