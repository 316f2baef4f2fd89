/* test_sweep.c - the sweep seam: every executor gives byte-identical datasets, whatever the
 * number of threads, and a member survives its packed form (what a distributed executor sends).
 * The scene runs every analysis at once on a 5-member sweep, so each member fills every kind of
 * row buffer: trajectory, section, bifurcation, Lyapunov (and its history), sensitivity. */
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *scene =
    "system = spring_pendulum\n"
    "[initial]\ngamma = [1.4, 1.40001, 2.5, 3.1, 0.5]\ntheta = pi\n"
    "[time]\nend = 30\nsamples = 301\n"
    "[section]\nsurface = theta = pi\ndirection = both\n"
    "[bifurcation]\nsurface = theta_dot = 0\nrecord = gamma, t\n"
    "[lyapunov]\nexponents = 2\ntau = 0.5\n"
    "[sensitivity]\nthreshold = 1e-3\n"
    "[output]\ntrajectory = on\n";

static const char *datasets[] = {"/trajectory", "/section", "/bifurcation", "/lyapunov", "/lyapunov_history",
                                 "/separation", "/sensitivity"};
#define NDS (sizeof datasets / sizeof datasets[0])

static int run(const struct cl_scene *sc, const char *executor, int threads, const char *h5)
{
    struct cl_run_result r;
    struct cl_error e = {CL_OK, ""};
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .threads = threads, .executor = executor};
    enum cl_status st = cl_run_scene(sc, &o, &r, &e);
    check_true(st == CL_OK, "%s executor, %d thread(s): the sweep runs (%s)", executor, threads, e.msg);
    check_true(r.members == 5, "%s executor: 5 members reported (got %d)", executor, r.members);
    return st == CL_OK ? 0 : -1;
}

int main(void)
{
    char dir[] = "/tmp/cl_test_sweep_XXXXXX", path[256], ref[256], h5[256];
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    if (!mkdtemp(dir)) {
        return 1;
    }
    snprintf(path, sizeof path, "%s/sweep.ini", dir);
    FILE *f = fopen(path, "w");
    fputs(scene, f);
    fclose(f);
    if (!check_true(cl_scene_load(&sc, path, NULL, 0, &e) == CL_OK, "scene loads (%s)", e.msg)) {
        return check_summary();
    }
    snprintf(ref, sizeof ref, "%s/serial.h5", dir);
    if (run(&sc, "serial", 1, ref) != 0) {
        return check_summary();
    }
    size_t rlen[NDS];
    char *rb[NDS];
    for (size_t d = 0; d < NDS; d++) {
        rb[d] = dataset_bytes(ref, datasets[d], &rlen[d]);
        /* not vacuous: every dataset holds rows of every member but member 0 (/separation) */
        check_true(rlen[d] >= 4 * sizeof(double) * 3, "serial: %s holds %zu bytes (expected rows)", datasets[d], rlen[d]);
    }
    const struct {
        const char *ex;
        int threads;
    } runs[] = {{"openmp", 1}, {"openmp", 2}, {"openmp", 3}};
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        snprintf(h5, sizeof h5, "%s/%s_%d.h5", dir, runs[k].ex, runs[k].threads);
        if (run(&sc, runs[k].ex, runs[k].threads, h5) != 0) {
            continue;
        }
        for (size_t d = 0; d < NDS; d++) {
            size_t len;
            char *b = dataset_bytes(h5, datasets[d], &len);
            check_true(len == rlen[d] && memcmp(b, rb[d], len) == 0, "%s executor, %d thread(s): %s byte-identical "
                       "to the serial executor's (%zu vs %zu bytes)", runs[k].ex, runs[k].threads, datasets[d], len,
                       rlen[d]);
            free(b);
        }
        unlink(h5);
    }
    struct cl_run_result r;
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .executor = "nonesuch"};
    check_true(cl_run_scene(&sc, &o, &r, &e) == CL_ERR_USAGE && strstr(e.msg, "nonesuch"),
               "an unknown executor is refused by name (%s)", e.msg);

    /* The packed form: a member with rows in several buffers comes back identical. */
    struct cl_member mb, back;
    memset(&mb, 0, sizeof mb);
    mb.nswept = 2;
    mb.swept[0] = 2.385;
    mb.swept[1] = -7.5;
    mb.stats.steps = 12345;
    mb.scalars[3][7] = -0.125;
    snprintf(mb.err.msg, sizeof mb.err.msg, "member note");
    double row[3] = {1.5, -2.25, 3.0625};
    mb.rows[0][0].ncol = 3;
    mb.rows[2][1].ncol = 2;
    for (int i = 0; i < 1000; i++) {
        row[0] = i;
        cl_rows_push(&mb.rows[0][0], row, &e);
        if (i % 3 == 0) {
            cl_rows_push(&mb.rows[2][1], row, &e);
        }
    }
    size_t len = cl_member_packed_size(&mb);
    unsigned char *buf = malloc(len);
    cl_member_pack(&mb, buf);
    check_true(cl_member_unpack(buf, len, &back, &e) == CL_OK, "a packed member unpacks (%s)", e.msg);
    check_true(back.rows[0][0].n == 1000 && back.rows[2][1].n == 334 &&
               memcmp(back.rows[0][0].d, mb.rows[0][0].d, 3000 * sizeof(double)) == 0 &&
               memcmp(back.rows[2][1].d, mb.rows[2][1].d, 668 * sizeof(double)) == 0 && back.nswept == 2 &&
               back.swept[0] == 2.385 && back.swept[1] == -7.5 &&
               back.stats.steps == 12345 && back.scalars[3][7] == -0.125 && strcmp(back.err.msg, "member note") == 0,
               "the unpacked member has the same rows and numbers");
    cl_member_free(&back);
    check_true(cl_member_unpack(buf, len - 8, &back, &e) == CL_ERR_IO, "a truncated packed member is refused (%s)",
               e.msg);
    free(buf);
    cl_member_free(&mb);
    cl_member_free(&back);
    for (size_t d = 0; d < NDS; d++) {
        free(rb[d]);
    }
    unlink(ref);
    unlink(path);
    rmdir(dir);
    cl_scene_free(&sc);
    return check_summary();
}
