/* mpi.c - the sweep executor over MPI processes (`mpirun -np N chaoslab run SCENE`), built when
 * CMake finds MPI and defines CL_HAVE_MPI. MPI is initialised only when a launcher (mpirun, srun)
 * started the process (the start hook; otherwise this executor runs on this machine's threads):
 * rank 0 runs the scene and writes the file, the other ranks (is_worker) integrate sweep members
 * it hands out.
 *
 * Rank 0 runs the scene: one of its threads dispatches and collects, the others (--threads) take
 * members one at a time; every other rank asks rank 0 for chunks of member indices when idle,
 * integrates a chunk on its own OpenMP threads and sends each member back in its packed form
 * (cl_member_pack, the form the serial executor round-trips every member through). Rank 0 hands
 * the members to the job's collect in member order, so the file is byte-identical to the serial
 * executor's for any ranks x threads. Chunks shrink as the sweep ends (members differ in cost by
 * orders of magnitude): at most 4 per worker thread, at most remaining / (2 ranks).
 *
 * The protocol every non-zero rank of `chaoslab run` follows, whatever happens to it: it ends by
 * telling rank 0 it is idle (or why it failed: the done hook) and waits until rank 0 releases it
 * (the stop hook), so neither side waits for the other forever.
 *
 * Messages (tags below): a worker sends IDLE (its thread count) to ask for a chunk, RESULT (member
 * index + packed member) for each member, FAIL (status + message) when it cannot go on; rank 0
 * answers each IDLE with one CHUNK (first, end) or, at the end of the command, QUIT. A worker asks
 * for its next chunk as soon as it gets one, so one chunk waits while it computes the other and
 * the round trip is hidden. Rank 0 counts the members each worker owes: after a failure it
 * receives (and drops) them before returning, and it releases a worker only when it owes none. MPI calls
 * are made only by the threads that called MPI_Init_thread (MPI_THREAD_FUNNELED). Waiting sides
 * poll with short sleeps (20 us growing to 1 ms) instead of MPI's busy wait, so an idle rank does
 * not take a core from a computing one. */
#include "sweep/sweep.h"

#include <limits.h>
#include <mpi.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { TAG_IDLE = 1, TAG_FAIL, TAG_RESULT, TAG_CHUNK, TAG_QUIT };

/* Members handed out beyond the first one not yet collected: bounds the members rank 0 holds out
 * of order (a few kB each plus their rows) when an early member is slow. */
#define WINDOW 8192

static struct {
    int active, rank, ranks;
    int released;      /* worker: rank 0 sent QUIT */
    int *waiting;      /* rank 0: worker w is idle and asked for work (1) or failed (2) */
    int *quit;         /* rank 0: worker w was released */
    int *threads;      /* rank 0: the threads worker w said it runs */
    int *owed;         /* rank 0: members handed to worker w and not yet back */
    long got_members;  /* rank 0: members received from other ranks (all jobs of the command) */
    double got_bytes;  /* their packed size */
    double got_time;   /* seconds spent receiving and unpacking them */
    long put_members;  /* rank 0: members collected (written), all jobs */
    double put_time;   /* seconds spent in the job's collect (writing them) */
} M;

static void pause_for(long *us)
{
    struct timespec ts = {0, *us * 1000L};
    nanosleep(&ts, NULL);
    *us = *us < 500 ? 2 * *us : 1000;
}

/* Initialise MPI when a launcher started this process (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK
 * in the environment): 1; 0 when not launched; -1 with e set when MPI could not be initialised. */
static int mpi_start(int *argc, char ***argv, struct cl_error *e)
{
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK") && !getenv("PMI_RANK")) {
        return 0; /* not launched: no MPI (its singleton start costs about 0.4 s) */
    }
    int provided;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        cl_error_set(e, CL_ERR_IO, "MPI could not be initialised");
        return -1;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &M.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &M.ranks);
    M.active = 1;
    if (M.rank == 0) {
        M.waiting = calloc((size_t)M.ranks, sizeof *M.waiting);
        M.quit = calloc((size_t)M.ranks, sizeof *M.quit);
        M.threads = calloc((size_t)M.ranks, sizeof *M.threads);
        M.owed = calloc((size_t)M.ranks, sizeof *M.owed);
        if (!M.waiting || !M.quit || !M.threads || !M.owed) {
            cl_error_set(e, CL_ERR_IO, "MPI could not be initialised");
            return -1;
        }
    }
    return 1;
}

static int mpi_is_worker(void)
{
    return M.active && M.rank > 0;
}

/* Rank 0: the members received from other ranks so far, their packed bytes and the seconds spent
 * receiving and unpacking them (the gather's cost on the rank that collects); the mean seconds
 * collect took per member (writing it into the file). */
static void mpi_stats(struct cl_sweep_processes *s)
{
    s->processes = M.active ? M.ranks : 1;
    s->members = M.got_members;
    s->bytes = M.got_bytes;
    s->seconds = M.got_time;
    s->write_each = M.put_members ? M.put_time / (double)M.put_members : 0.0;
}

/* ---- rank 0 ---- */

struct master {
    struct cl_sweep_job *job;
    struct cl_member **slot; /* finished members not yet collected (NULL: not back yet) */
    int next;                /* next member to hand out */
    int done;                /* members collected (written only by the dispatcher) */
    int stop;                /* 1: hand out nothing more */
    int oom;                 /* 1: a local thread could not allocate a member */
};

/* Take one message from any worker if there is one (1; 0: none; -1: out of memory). */
static int take(int *src, int *tag, unsigned char **buf, int *len, struct cl_error *e)
{
    int flag;
    MPI_Status s;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &s);
    if (!flag) {
        return 0;
    }
    MPI_Get_count(&s, MPI_BYTE, len);
    if (!(*buf = malloc(*len > 0 ? (size_t)*len : 1))) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory receiving %d bytes from MPI rank %d", *len, s.MPI_SOURCE);
        return -1;
    }
    double t0 = cl_util_clock_now();
    MPI_Recv(*buf, *len, MPI_BYTE, s.MPI_SOURCE, s.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (s.MPI_TAG == TAG_RESULT) {
        M.got_time += cl_util_clock_now() - t0;
    }
    *src = s.MPI_SOURCE;
    *tag = s.MPI_TAG;
    return 1;
}

/* The bookkeeping every message needs (also outside a sweep): idle and failed workers. */
static void note_message(int src, int tag, const unsigned char *buf, int len)
{
    if (tag == TAG_IDLE) {
        M.waiting[src] = 1;
        if (len >= (int)sizeof(int)) {
            memcpy(&M.threads[src], buf, sizeof(int));
        }
    } else if (tag == TAG_FAIL) {
        M.waiting[src] = 2;
        M.owed[src] = 0;
    }
}

/* Reserve up to want members from the queue: the first in *first, the count returned. */
static int reserve(struct master *S, int want, int *first)
{
    int got = 0;
#pragma omp critical(cl_mpi_queue)
    {
        int lim = S->done + WINDOW < S->job->n ? S->done + WINDOW : S->job->n;
        if (!S->stop && S->next < lim) {
            got = want < lim - S->next ? want : lim - S->next;
            *first = S->next;
            S->next += got;
        }
    }
    return got;
}

/* Give idle worker w a chunk: 1 if given. */
static int give(struct master *S, int w)
{
    int t = M.threads[w] > 0 ? M.threads[w] : 1, want, ab[2];
    int left = S->job->n - S->next; /* a hint: reserve() decides */
    want = left / (2 * M.ranks);
    want = want > 4 * t ? 4 * t : want < 1 ? 1 : want;
    int got = reserve(S, want, &ab[0]);
    if (!got) {
        return 0;
    }
    ab[1] = ab[0] + got;
    ab[0] += S->job->first; /* scene indices between processes */
    ab[1] += S->job->first;
    M.waiting[w] = 0;
    M.owed[w] += got;
    MPI_Send(ab, 2, MPI_INT, w, TAG_CHUNK, MPI_COMM_WORLD);
    return 1;
}

/* A message during the sweep: a result into its slot, a failure into e. */
static enum cl_status on_message(struct master *S, int src, int tag, const unsigned char *buf, int len,
                                 struct cl_error *e)
{
    note_message(src, tag, buf, len);
    if (tag == TAG_FAIL) {
        int code = CL_ERR_IO;
        if (len >= (int)sizeof(int)) {
            memcpy(&code, buf, sizeof code);
        }
        int n = len - (int)sizeof(int);
        return cl_error_set(e, code == CL_OK ? CL_ERR_IO : (enum cl_status)code, "MPI rank %d: %.*s", src,
                            n > 0 ? n : 0, n > 0 ? (const char *)buf + sizeof(int) : "failed");
    }
    if (tag != TAG_RESULT) {
        return CL_OK;
    }
    int64_t i = -1;
    if (len >= (int)sizeof i) {
        memcpy(&i, buf, sizeof i);
        i -= S->job->first; /* the job's index of the scene's member */
    }
    if (i < 0 || i >= S->job->n || S->slot[i] || M.owed[src] <= 0) {
        return cl_error_set(e, CL_ERR_IO, "MPI rank %d sent member %lld, which it was not given", src, (long long)i);
    }
    M.owed[src]--;
    double t0 = cl_util_clock_now();
    struct cl_member *mb = malloc(sizeof *mb);
    if (!mb) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory receiving sweep member %lld", (long long)i);
    }
    enum cl_status st = cl_member_unpack(buf + sizeof i, (size_t)len - sizeof i, mb, e);
    if (st != CL_OK) {
        free(mb);
        return st;
    }
#pragma omp critical(cl_mpi_queue)
    S->slot[i] = mb;
    M.got_time += cl_util_clock_now() - t0;
    M.got_members++;
    M.got_bytes += len;
    return CL_OK;
}

/* Run one member on this thread into its slot. */
static void run_local(struct master *S, int i)
{
    struct cl_member *mb = calloc(1, sizeof *mb);
    if (mb) {
        S->job->run(S->job->user, i, mb);
    }
#pragma omp critical(cl_mpi_queue)
    {
        if (mb) {
            S->slot[i] = mb;
        } else {
            S->oom = S->stop = 1;
        }
    }
}

/* Rank 0's dispatcher: messages, idle workers, members collected in order; then, after a
 * failure, the members still owed (discarded). nt: threads in the region (1: it computes too). */
static enum cl_status dispatch(struct master *S, int nt, struct cl_error *e)
{
    struct cl_sweep_job *job = S->job;
    enum cl_status st = CL_OK;
    long us = 20;
    while (st == CL_OK && S->done < job->n) {
        int busy = 0, src, tag, len, got;
        unsigned char *buf;
        while (st == CL_OK && (got = take(&src, &tag, &buf, &len, e)) > 0) {
            st = on_message(S, src, tag, buf, len, e);
            free(buf);
            busy = 1;
        }
        if (st == CL_OK && got < 0) {
            st = e->code;
        }
        for (int w = 1; w < M.ranks && st == CL_OK; w++) {
            if (M.waiting[w] == 1 && !M.quit[w]) {
                busy |= give(S, w);
            }
        }
        while (st == CL_OK && S->done < job->n) {
            struct cl_member *mb;
#pragma omp critical(cl_mpi_queue)
            {
                mb = S->slot[S->done];
                S->slot[S->done] = NULL;
                if (S->oom) {
                    st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
                }
            }
            if (!mb || st != CL_OK) {
                if (mb) {
                    cl_member_free(mb);
                    free(mb);
                }
                break;
            }
            double t0 = cl_util_clock_now();
            st = job->collect(job->user, S->done, mb, e);
            M.put_time += cl_util_clock_now() - t0;
            M.put_members++;
            cl_member_free(mb);
            free(mb);
#pragma omp critical(cl_mpi_queue)
            S->done++;
            busy = 1;
            if (st == CL_OK && job->progress && job->progress((double)S->done / job->n, job->progress_user)) {
                st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted after %d of %d sweep members", S->done, job->n);
            }
        }
        if (st == CL_OK && nt == 1 && !busy) {
            int i;
            if (reserve(S, 1, &i)) {
                run_local(S, i);
                busy = 1;
            }
        }
        if (busy) {
            us = 20;
        } else {
            pause_for(&us);
        }
    }
#pragma omp critical(cl_mpi_queue)
    S->stop = 1;
    /* Members still owed after a failure: received and dropped, so none is left for the next
     * repeat or the release. */
    for (;;) {
        int owed = 0, src, tag, len, got;
        unsigned char *buf;
        for (int w = 1; w < M.ranks; w++) {
            owed += M.owed[w];
        }
        if (!owed) {
            break;
        }
        struct cl_error e2 = {CL_OK, ""};
        if ((got = take(&src, &tag, &buf, &len, &e2)) > 0) {
            note_message(src, tag, buf, len);
            if (tag == TAG_RESULT && M.owed[src] > 0) {
                M.owed[src]--;
            }
            free(buf);
            us = 20;
        } else {
            pause_for(&us);
        }
    }
    return st;
}

static enum cl_status master_run(struct cl_sweep_job *job, struct cl_error *e)
{
    int n = job->n;
    int threads = cl_sweep_threads(job->threads, n);
    enum cl_status st = CL_OK;
    job->threads_used = threads;
    struct master S = {job, calloc((size_t)n, sizeof(struct cl_member *)), 0, 0, 0, 0};
    if (!S.slot) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    /* Thread 0 (the one that initialised MPI) dispatches; threads 1..threads integrate. */
#pragma omp parallel num_threads(threads + 1)
    {
        int nt = omp_get_num_threads();
        if (omp_get_thread_num() == 0) {
            st = dispatch(&S, nt, e);
        } else {
            long us = 20;
            for (;;) {
                int i, over;
                if (reserve(&S, 1, &i)) {
                    run_local(&S, i);
                    us = 20;
                    continue;
                }
#pragma omp critical(cl_mpi_queue)
                over = S.stop || S.next >= n;
                if (over) {
                    break;
                }
                pause_for(&us); /* the window is full: wait for the collector */
            }
        }
    }
    for (int i = 0; i < n; i++) {
        if (S.slot[i]) {
            cl_member_free(S.slot[i]);
            free(S.slot[i]);
        }
    }
    free(S.slot);
    return st;
}

/* ---- the other ranks ---- */

/* Wait (polling with sleeps) for a message from rank 0; its tag. */
static int wait_rank0(void)
{
    long us = 10;
    MPI_Status s;
    for (;;) {
        int flag;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &s);
        if (flag) {
            return s.MPI_TAG;
        }
        pause_for(&us);
    }
}

static void send_fail(const struct cl_error *e)
{
    char buf[sizeof(int) + sizeof e->msg];
    int code = e->code;
    size_t n = strnlen(e->msg, sizeof e->msg);
    memcpy(buf, &code, sizeof code);
    memcpy(buf + sizeof code, e->msg, n);
    MPI_Send(buf, (int)(sizeof code + n), MPI_BYTE, 0, TAG_FAIL, MPI_COMM_WORLD);
}

static enum cl_status send_member(int64_t i, const struct cl_member *mb, struct cl_error *e)
{
    size_t len = sizeof i + cl_member_packed_size(mb);
    if (len > INT_MAX) {
        return cl_error_set(e, CL_ERR_IO, "sweep member %lld packs into %zu bytes, more than one MPI message holds",
                            (long long)i, len);
    }
    unsigned char *buf = malloc(len);
    if (!buf) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory packing sweep member %lld", (long long)i);
    }
    memcpy(buf, &i, sizeof i);
    cl_member_pack(mb, buf + sizeof i);
    MPI_Send(buf, (int)len, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    free(buf);
    return CL_OK;
}

static enum cl_status worker_run(struct cl_sweep_job *job, struct cl_error *e)
{
    int threads = cl_sweep_threads(job->threads, INT_MAX);
    enum cl_status st = CL_OK;
    job->threads_used = threads;
    MPI_Send(&threads, 1, MPI_INT, 0, TAG_IDLE, MPI_COMM_WORLD);
    while (st == CL_OK && !M.released) {
        if (wait_rank0() == TAG_QUIT) {
            MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_QUIT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            M.released = 1;
            break;
        }
        int ab[2];
        MPI_Recv(ab, 2, MPI_INT, 0, TAG_CHUNK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        MPI_Send(&threads, 1, MPI_INT, 0, TAG_IDLE, MPI_COMM_WORLD); /* the next one, meanwhile */
        int m = ab[1] - ab[0];
        struct cl_member *mbs = calloc((size_t)m, sizeof *mbs);
        if (!mbs) {
            return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        }
#pragma omp parallel for num_threads(threads < m ? threads : m) schedule(dynamic, 1)
        for (int k = 0; k < m; k++) {
            job->run(job->user, ab[0] + k, &mbs[k]);
        }
        for (int k = 0; k < m; k++) {
            if (st == CL_OK) {
                st = send_member(ab[0] + k, &mbs[k], e);
            }
            cl_member_free(&mbs[k]);
        }
        free(mbs);
    }
    return st;
}

/* A non-zero rank that cannot take part (its scene did not load, ...): send e to rank 0, which
 * stops the sweep with it, and wait to be released. Without e (NULL): report idle. */
static void mpi_done(const struct cl_error *e)
{
    if (!M.active || M.rank == 0 || M.released) {
        return;
    }
    if (e) {
        send_fail(e);
    } else {
        int one = 1;
        MPI_Send(&one, 1, MPI_INT, 0, TAG_IDLE, MPI_COMM_WORLD);
    }
    for (;;) {
        int tag = wait_rank0();
        if (tag == TAG_QUIT) {
            MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_QUIT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            M.released = 1;
            return;
        }
        int ab[2]; /* work for a rank that has no sweep: refuse it */
        MPI_Recv(ab, 2, MPI_INT, 0, TAG_CHUNK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        struct cl_error no = {CL_ERR_IO, ""};
        cl_error_set(&no, CL_ERR_IO, "rank %d has no sweep to run members %d..%d of", M.rank, ab[0], ab[1] - 1);
        send_fail(e ? e : &no);
    }
}

/* Rank 0: release every rank still waiting; then (every rank) finalise MPI. No-op when not started. */
static void mpi_stop(void)
{
    if (!M.active) {
        return;
    }
    if (M.rank == 0) {
        long us = 20;
        for (;;) {
            int left = 0, src, tag, len;
            unsigned char *buf;
            for (int w = 1; w < M.ranks; w++) {
                if (!M.quit[w] && M.waiting[w] && !M.owed[w]) {
                    MPI_Send(NULL, 0, MPI_BYTE, w, TAG_QUIT, MPI_COMM_WORLD);
                    M.quit[w] = 1;
                }
                left += !M.quit[w];
            }
            if (!left) {
                break;
            }
            struct cl_error e = {CL_OK, ""};
            if (take(&src, &tag, &buf, &len, &e) > 0) {
                note_message(src, tag, buf, len);
                if (tag == TAG_RESULT && M.owed[src] > 0) {
                    M.owed[src]--; /* a member of a sweep that stopped: dropped */
                }
                free(buf);
                us = 20;
            } else {
                pause_for(&us);
            }
        }
        free(M.waiting);
        free(M.quit);
        free(M.threads);
        free(M.owed);
    } else {
        mpi_done(NULL);
    }
    MPI_Finalize();
    M.active = 0;
}

/* ---- the executor ---- */

/* Rank 0's memory counted as the OpenMP executor's (its threads each hold a member; the members
 * that wait out of order for an early slow one, up to WINDOW, are not counted). */
static int mpi_in_flight(int threads, int members)
{
    return cl_executor_openmp.in_flight(threads, members);
}

static enum cl_status mpi_run(struct cl_sweep_job *job, struct cl_error *e)
{
    if (!M.active) {
        return cl_executor_openmp.run(job, e); /* not launched by mpirun: this machine's threads */
    }
    return M.rank == 0 ? master_run(job, e) : worker_run(job, e);
}

const struct cl_executor cl_executor_mpi = {
    .name = "mpi",
    .doc = "sweep members over MPI ranks (mpirun), chunks handed out on demand by rank 0, each rank on its "
           "threads; collected in member order by rank 0, which writes the file",
    .run = mpi_run,
    .in_flight = mpi_in_flight,
    .start = mpi_start,
    .stop = mpi_stop,
    .is_worker = mpi_is_worker,
    .done = mpi_done,
    .stats = mpi_stats,
};
