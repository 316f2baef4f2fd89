/* test_grid.c - sweeps of several keys: the members are the outer product of the keys' values in
 * row-major order (the first swept key of the scene varies slowest); every dataset starts with one
 * column per swept key; a grid member's rows are, bit for bit, those of a single run with --set of
 * its values; every executor gives byte-identical datasets of a grid; the limits (4 keys, the
 * member cap) are refused with messages naming the keys. */
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A 3 x 2 grid of (initial.gamma, parameters.k), every row-producing analysis but sensitivity. */
static const char *grid =
    "system = spring_pendulum\n"
    "[initial]\ngamma = [1.4, 2.5, 3.1]\ntheta = pi\n"
    "[parameters]\nk = range(30, 40, 10)\n"
    "[time]\nend = 20\nsamples = 201\n"
    "[section]\nsurface = theta = pi\ndirection = both\n"
    "[lyapunov]\nexponents = 2\ntau = 0.5\n"
    "[output]\ntrajectory = on\n";
static const double G[3] = {1.4, 2.5, 3.1}, K[2] = {30, 40};

static const char *datasets[] = {"/trajectory", "/section", "/lyapunov", "/lyapunov_history"};
#define NDS (sizeof datasets / sizeof datasets[0])

/* What print(h5, name, out) writes, as a string (malloc'ed; its last newline removed). */
static char *printed(enum cl_status (*print)(const char *, const char *, FILE *, struct cl_error *), const char *h5,
                     const char *name)
{
    char *buf = NULL;
    size_t len = 0;
    struct cl_error e = {CL_OK, ""};
    FILE *m = open_memstream(&buf, &len);
    if (print(h5, name, m, &e) != CL_OK) {
        check_true(0, "%s of %s: %s", name, h5, e.msg);
    }
    fclose(m);
    if (len && buf[len - 1] == '\n') {
        buf[len - 1] = '\0';
    }
    return buf;
}

static int ncols(const char *h5, const char *ds)
{
    char *c = printed(cl_h5_print_columns, h5, ds);
    int n = 0;
    for (char *w = strtok(c, " "); w; w = strtok(NULL, " ")) {
        n++;
    }
    free(c);
    return n;
}

static int load(const char *name, const char *text, const char *const *sets, int nsets, struct cl_scene *sc,
                struct cl_error *e)
{
    return cl_scene_load_text(sc, name, text, strlen(text), sets, nsets, e) == CL_OK ? 0 : -1;
}

static int run(const struct cl_scene *sc, const char *executor, int threads, const char *h5)
{
    struct cl_run_result r;
    struct cl_error e = {CL_OK, ""};
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .threads = threads, .executor = executor};
    enum cl_status st = cl_run_scene(sc, &o, &r, &e);
    check_true(st == CL_OK && r.members == (sc->sweep_n ? sc->sweep_n : 1), "%s executor, %d thread(s): the scene runs, %d member(s) (%s)",
               executor ? executor : "default", threads, r.members, e.msg);
    return st == CL_OK ? 0 : -1;
}

/* Member order and values of the grid, and each member's scene against a single --set run. */
static void check_members(const struct cl_scene *sc)
{
    struct cl_error e = {CL_OK, ""};
    check_true(sc->sweep_nkeys == 2 && sc->sweep_n == 6 && strcmp(sc->sweep_keys[0], "initial.gamma") == 0 &&
                   strcmp(sc->sweep_keys[1], "parameters.k") == 0 && sc->sweep_len[0] == 3 && sc->sweep_len[1] == 2,
               "the grid: keys %s, %s in scene order, 3 x 2 = %d members", sc->sweep_keys[0], sc->sweep_keys[1],
               sc->sweep_n);
    int bad = 0, scenes = 0;
    for (int i = 0; i < sc->sweep_n; i++) {
        double v[CL_SWEEP_KEYS_MAX];
        cl_scene_member_values(sc, i, v);
        bad += v[0] != G[i / 2] || v[1] != K[i % 2]; /* row-major: gamma slowest */
        static struct cl_scene m, one;
        char s1[64], s2[64];
        snprintf(s1, sizeof s1, "initial.gamma=%.17g", G[i / 2]);
        snprintf(s2, sizeof s2, "parameters.k=%.17g", K[i % 2]);
        const char *sets[] = {s1, s2};
        if (cl_scene_member(sc, i, &m, &e) != CL_OK || load("one.ini", grid, sets, 2, &one, &e) != 0) {
            check_true(0, "member %d: %s", i, e.msg);
            continue;
        }
        scenes += one.sweep_n == 0 && memcmp(m.initial, one.initial, sizeof m.initial) == 0 &&
                  memcmp(m.param, one.param, sizeof m.param) == 0;
        cl_scene_free(&one);
    }
    check_true(bad == 0, "member i has gamma = G[i / 2], k = K[i %% 2] (row-major, the first key slowest): %d differ",
               bad);
    check_true(scenes == 6, "each member's scene has the initial state and parameters of a single run with --set of "
               "its two values (%d of 6)", scenes);
}

/* A grid member's rows (after its two key columns) equal a single run's, bit for bit. */
static void check_rows_vs_single(const char *dir, const char *gridh5)
{
    int members_ok = 0;
    for (int i = 0; i < 6; i++) {
        struct cl_scene one;
        struct cl_error e = {CL_OK, ""};
        char s1[64], s2[64], h5[512];
        snprintf(s1, sizeof s1, "initial.gamma=%.17g", G[i / 2]);
        snprintf(s2, sizeof s2, "parameters.k=%.17g", K[i % 2]);
        const char *sets[] = {s1, s2};
        snprintf(h5, sizeof h5, "%s/single_%d.h5", dir, i);
        if (load("one.ini", grid, sets, 2, &one, &e) != 0 || run(&one, NULL, 1, h5) != 0) {
            check_true(0, "single run %d: %s", i, e.msg);
            continue;
        }
        int same = 1;
        for (size_t d = 0; d < NDS; d++) {
            size_t gl, sl;
            int gc = ncols(gridh5, datasets[d]), scn = ncols(h5, datasets[d]);
            double *g = (double *)dataset_bytes(gridh5, datasets[d], &gl), *s = (double *)dataset_bytes(h5, datasets[d], &sl);
            long gn = (long)(gl / sizeof(double)) / gc, sn = (long)(sl / sizeof(double)) / scn, k = 0, diff = 0;
            for (long r = 0; gc == scn + 2 && r < gn; r++) {
                const double *row = g + r * gc;
                if (row[0] != G[i / 2] || row[1] != K[i % 2]) {
                    continue;
                }
                diff += k >= sn || memcmp(row + 2, s + k * scn, (size_t)scn * sizeof *s) != 0;
                k++;
            }
            int ok = gc == scn + 2 && k == sn && sn > 0 && diff == 0;
            if (!ok) {
                check_true(0, "member %d, %s: %ld rows of the grid (%d columns) vs %ld of the single run (%d columns), "
                           "%ld differ", i, datasets[d], k, gc, sn, scn, diff);
            }
            same &= ok;
            free(g);
            free(s);
        }
        members_ok += same;
        unlink(h5);
        cl_scene_free(&one);
    }
    check_true(members_ok == 6, "every member's rows of /trajectory, /section, /lyapunov and /lyapunov_history are a "
               "single run's with --set of its values, bit for bit (%d of 6 members)", members_ok);
}

static void check_attrs(const char *h5)
{
    static const char *cols[NDS] = {"initial.gamma parameters.k t ", "initial.gamma parameters.k t ",
                                    "initial.gamma parameters.k lambda_1", "initial.gamma parameters.k t "};
    for (size_t d = 0; d < NDS; d++) {
        char *c = printed(cl_h5_print_columns, h5, datasets[d]);
        check_true(c && strncmp(c, cols[d], strlen(cols[d])) == 0, "%s: the first two columns are the keys (%s)",
                   datasets[d], c);
        free(c);
    }
    static const struct {
        const char *name, *want;
    } at[] = {{"sweep_key", "initial.gamma x parameters.k"},
              {"sweep_keys", "initial.gamma parameters.k"},
              {"sweep_texts", "[1.4,·2.5,·3.1] range(30,·40,·10)"},
              {"sweep_values", "[1.4, 2.5, 3.1] x range(30, 40, 10)"},
              {"sweep_shape", "3 2"},
              {"sweep_members", "6"}};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        char *v = printed(cl_h5_print_attr, h5, at[i].name);
        check_true(v && strcmp(v, at[i].want) == 0, "root attribute %s = '%s' (want '%s')", at[i].name,
                   v ? v : "(none)", at[i].want);
        free(v);
    }
}

static void check_executors(const struct cl_scene *sc, const char *dir, const char *ref)
{
    const struct {
        const char *ex;
        int threads;
    } runs[] = {{"openmp", 1}, {"openmp", 2}, {"openmp", 3}};
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        char h5[512];
        snprintf(h5, sizeof h5, "%s/%s_%d.h5", dir, runs[k].ex, runs[k].threads);
        if (run(sc, runs[k].ex, runs[k].threads, h5) != 0) {
            continue;
        }
        int same = 0;
        for (size_t d = 0; d < NDS; d++) {
            size_t a, b;
            char *x = dataset_bytes(ref, datasets[d], &a), *y = dataset_bytes(h5, datasets[d], &b);
            same += a == b && a > 0 && memcmp(x, y, a) == 0;
            free(x);
            free(y);
        }
        check_true(same == (int)NDS, "%s executor, %d thread(s): %d of %zu datasets byte-identical to the serial "
                   "executor's", runs[k].ex, runs[k].threads, same, NDS);
        unlink(h5);
    }
}

/* Scenes: the order of the keys, three and four keys, the limits. */
static void check_scenes(void)
{
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    const char *swapped = "[parameters]\nk = [30, 40]\n[initial]\ngamma = [1.4, 2.5, 3.1]\n[time]\nend = 1\n";
    if (check_true(load("swapped.ini", swapped, NULL, 0, &sc, &e) == 0, "keys in the other order load (%s)", e.msg)) {
        double v[CL_SWEEP_KEYS_MAX];
        cl_scene_member_values(&sc, 1, v);
        check_true(strcmp(sc.sweep_keys[0], "parameters.k") == 0 && v[0] == 30 && v[1] == 2.5,
                   "the scene's order decides: parameters.k first, member 1 = (k 30, gamma 2.5), got (%g, %g)", v[0],
                   v[1]);
        cl_scene_free(&sc);
    }
    const char *three = "[initial]\ngamma = [1, 2]\ntheta = [0, 0.5, 1]\n[parameters]\nk = range(10, 20, 10)\n"
                        "[time]\nend = 1\n";
    if (check_true(load("three.ini", three, NULL, 0, &sc, &e) == 0, "a third swept key loads (%s)", e.msg)) {
        double v[CL_SWEEP_KEYS_MAX];
        cl_scene_member_values(&sc, 9, v); /* 9 = 1 * 6 + 1 * 2 + 1 */
        check_true(sc.sweep_nkeys == 3 && sc.sweep_n == 12 && v[0] == 2 && v[1] == 0.5 && v[2] == 20,
                   "2 x 3 x 2 = %d members; member 9 = (gamma 2, theta 0.5, k 20), got (%g, %g, %g)", sc.sweep_n,
                   v[0], v[1], v[2]);
        cl_scene_free(&sc);
    }
    const char *four_sets[] = {"parameters.M=[1, 2]"};
    if (check_true(load("four.ini", three, four_sets, 1, &sc, &e) == 0, "a fourth swept key (--set) loads (%s)",
                   e.msg)) {
        check_true(sc.sweep_nkeys == 4 && sc.sweep_n == 24 && strcmp(sc.sweep_keys[3], "parameters.M") == 0,
                   "four keys: %d members, the --set key last (%s)", sc.sweep_n, sc.sweep_keys[3]);
        cl_scene_free(&sc);
    }
    const char *five_sets[] = {"parameters.M=[1, 2]", "initial.theta_dot=[0, 1]"};
    check_true(load("five.ini", three, five_sets, 2, &sc, &e) != 0 && strstr(e.msg, "initial.theta_dot") &&
                   strstr(e.msg, "at most 4 swept keys"),
               "a fifth swept key is refused by name (%s)", e.msg);
    const char *bad_key[] = {"time.end=[1, 2]"};
    check_true(load("badkey.ini", three, bad_key, 1, &sc, &e) != 0 && strstr(e.msg, "time.end: cannot be swept"),
               "a key that cannot be swept is refused in a grid too (%s)", e.msg);
    const char *big = "[initial]\ngamma = range(1, 2, 0.001)\n[parameters]\nk = range(1, 1000, 1)\n[time]\nend = 1\n";
    check_true(load("big.ini", big, NULL, 0, &sc, &e) != 0 &&
                   strstr(e.msg, "initial.gamma x parameters.k has 1001 x 1000 = 1001000 members (expected at most 1000000)"),
               "a grid over the member cap is refused naming both keys (%s)", e.msg);
    e = (struct cl_error){CL_OK, ""};
    const char *at_cap = "[initial]\ngamma = range(1, 2, 0.001)\n[parameters]\nk = range(1, 999, 1)\n[time]\nend = 1\n";
    if (check_true(load("cap.ini", at_cap, NULL, 0, &sc, &e) == 0, "1001 x 999 = 999999 members load (%s)", e.msg)) {
        cl_scene_free(&sc);
    }
}

int main(void)
{
    char dir[] = "/tmp/cl_test_grid_XXXXXX", ref[512];
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    if (!mkdtemp(dir)) {
        return 1;
    }
    check_scenes();
    if (!check_true(load("grid.ini", grid, NULL, 0, &sc, &e) == 0, "the grid loads (%s)", e.msg)) {
        return check_summary();
    }
    check_members(&sc);
    snprintf(ref, sizeof ref, "%s/serial.h5", dir);
    if (run(&sc, "serial", 1, ref) == 0) {
        check_attrs(ref);
        check_rows_vs_single(dir, ref);
        check_executors(&sc, dir, ref);
        unlink(ref);
    }
    cl_scene_free(&sc);
    rmdir(dir);
    return check_summary();
}
