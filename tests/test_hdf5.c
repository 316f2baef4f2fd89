/* test_hdf5.c - the HDF5 round trip: what `dump` prints (text, 17 digits) and writes (binary)
 * equals the samples the run computed, bit for bit; the file carries its provenance; every file
 * is readable by other programs as h5check.h describes (strings UTF-8 and variable length,
 * numbers scalars, one unit per column), for every dataset a run can write. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "h5check.h"
#include "output/hdf5.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct capture {
    double *rows;
    int ncol;
    long n, cap;
};

static void on_sample(const double *row, int ncol, void *user)
{
    struct capture *c = user;
    if (c->n == c->cap) {
        c->cap = c->cap ? 2 * c->cap : 1024;
        c->rows = realloc(c->rows, (size_t)(c->cap * ncol) * sizeof *c->rows);
    }
    memcpy(c->rows + c->n * ncol, row, (size_t)ncol * sizeof *row);
    c->ncol = ncol;
    c->n++;
}

/* Run text (a scene) into DIR/NAME.h5 with the library; 0 when it ran (or stopped part-way
 * with an incomplete file when incomplete is set). */
static int run_text(const char *dir, const char *name, const char *text, int incomplete, char *out, size_t len)
{
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    struct cl_run_result r;
    snprintf(out, len, "%s/%s.h5", dir, name);
    if (!check_true(cl_scene_load_text(&sc, name, text, strlen(text), NULL, 0, &e) == CL_OK, "%s loads (%s)", name, e.msg)) {
        return -1;
    }
    struct cl_run_opts o = {.out_path = out, .repeats = 1, .threads = 1};
    enum cl_status st = cl_run_scene(&sc, &o, &r, &e);
    cl_scene_free(&sc);
    if (incomplete) {
        snprintf(out, len, "%s/%s.incomplete.h5", dir, name);
        return check_true(st != CL_OK && access(out, F_OK) == 0, "%s stops part-way into %s (%s)", name, out, e.msg) ? 0 : -1;
    }
    return check_true(st == CL_OK, "%s runs (%s)", name, e.msg) ? 0 : -1;
}

/* Every dataset a run writes (one scene asks for all seven), a sweep over an effect parameter
 * whose unit has spaces, and a file kept after a failure: strings, scalars, one unit per column. */
static void test_every_dataset(const char *dir)
{
    const char *all = "[initial]\ngamma = [1.4, 1.4001]\n[time]\nend = 20\n[section]\nsurface = gamma = 0\n"
                      "[bifurcation]\nsurface = theta_dot = 0\nrecord = gamma_dot\n[sensitivity]\nthreshold = 1e-3\n"
                      "[lyapunov]\nexponents = 2\n[effects]\ndamping = on\nc1 = 0.01\n[output]\ntrajectory = on\n";
    const char *unit = "[initial]\ngamma = 1.82\n[effects]\ndamping = on\nc1 = [0.1, 0.2]\n[time]\nend = 1\nsamples = 11\n";
    const char *budget = "[integrator]\nmax_steps = 50\n[time]\nend = 40\n";
    char out[512];
    if (run_text(dir, "all", all, 0, out, sizeof out) == 0) {
        check_true(h5check_file(out, "all analyses") == 7, "all analyses: 7 datasets checked");
        unlink(out);
    }
    if (run_text(dir, "unit", unit, 0, out, sizeof out) == 0) {
        h5check_file(out, "swept c1");
        hid_t fh = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
        char **u = NULL, **c = NULL;
        int nu = 0, nc = 0;
        int ok = fh >= 0 && h5check_read(fh, "/trajectory", "units", 1, &u, &nu) &&
                 h5check_read(fh, "/trajectory", "columns", 1, &c, &nc);
        check_true(ok && nu == nc && nu > 1 && strcmp(c[0], "effects.c1") == 0 && strcmp(u[0], "N m s/rad") == 0 && strcmp(u[1], "s") == 0,
                   "swept c1: column 0 %s has the one unit '%s' (then '%s')", nc ? c[0] : "?", nu ? u[0] : "?",
                   nu > 1 ? u[1] : "?");
        h5check_free(u, nu);
        h5check_free(c, nc);
        if (fh >= 0) {
            H5Fclose(fh);
        }
        /* info prints the units one word per column (a space inside a unit as U+00B7) */
        char *buf = NULL;
        size_t len = 0;
        struct cl_error e = {CL_OK, ""};
        FILE *mem = open_memstream(&buf, &len);
        check_true(cl_h5_info(out, mem, 0, &e) == CL_OK, "info of %s (%s)", out, e.msg);
        fclose(mem);
        check_true(buf && strstr(buf, "\n    columns: effects.c1 t gamma gamma_dot theta theta_dot work energy energy_rel_change "
                                      "energy_balance_error\n"
                                      "    units:   N\xc2\xb7m\xc2\xb7s/rad s rad rad/s rad rad/s J J 1 J\n"),
                   "info: one unit word per column, N m s/rad printed N\xc2\xb7m\xc2\xb7s/rad");
        free(buf);
        unlink(out);
    }
    if (run_text(dir, "budget", budget, 1, out, sizeof out) == 0) {
        h5check_file(out, "incomplete");
        unlink(out);
    }
}

/* The writer replaces an attribute written again (strings, numbers, integer lists alike), and the
 * getters read the last values. */
static void test_rewrite(const char *dir)
{
    char path[512], *str = NULL;
    enum cl_status gst;
    struct cl_error e = {CL_OK, ""};
    snprintf(path, sizeof path, "%s/rewrite.h5", dir);
    struct cl_h5 *h = cl_h5_create(path, &e);
    if (!check_true(h != NULL, "create %s (%s)", path, e.msg)) {
        return;
    }
    const long v1[3] = {1, 2, 3}, v2[2] = {4, 5};
    const char *w1[1] = {"x"}, *w2[2] = {"p q", "r"};
    int ok = 1;
    for (int pass = 0; pass < 2; pass++) {
        ok &= cl_h5_attr_string(h, "/", "s", pass ? "b" : "a", &e) == CL_OK;
        ok &= cl_h5_attr_long(h, "/", "n", pass ? 2 : 1, &e) == CL_OK;
        ok &= cl_h5_attr_double(h, "/", "x", pass ? 2.5 : 1.5, &e) == CL_OK;
        ok &= cl_h5_attr_longs(h, "/", "v", pass ? 2 : 3, pass ? v2 : v1, &e) == CL_OK;
        ok &= cl_h5_attr_strings(h, "/", "w", pass ? 2 : 1, pass ? w2 : w1, &e) == CL_OK;
    }
    check_true(ok, "every attribute written twice (%s)", e.msg);
    check_true(cl_h5_close(h, &e) == CL_OK, "close (%s)", e.msg);
    long n = 0, v[4] = {0};
    int nv = 0;
    double x = 0;
    gst = cl_h5_attr_get_string(path, "s", &str, &e);
    check_true(gst == CL_OK && strcmp(str, "b") == 0, "s rewritten: %s",
               str ? str : e.msg);
    free(str);
    str = NULL;
    gst = cl_h5_attr_get_long(path, "n", &n, &e);
    check_true(gst == CL_OK && n == 2, "n rewritten: %ld", n);
    gst = cl_h5_attr_get_double(path, "x", &x, &e);
    check_true(gst == CL_OK && x == 2.5, "x rewritten: %g", x);
    gst = cl_h5_attr_get_longs(path, "v", v, 4, &nv, &e);
    check_true(gst == CL_OK && nv == 2 && v[0] == 4 && v[1] == 5,
               "v rewritten: %d values", nv);
    gst = cl_h5_attr_get_string(path, "w", &str, &e);
    check_true(gst == CL_OK && strcmp(str, "p\xc2\xb7q r") == 0,
               "w rewritten: %s", str ? str : e.msg);
    free(str);
    str = NULL;
    unlink(path);
}

int main(void)
{
    char dir[] = "/tmp/cl_test_hdf5_XXXXXX", scene[256], out[256];
    if (!mkdtemp(dir)) {
        return 1;
    }
    snprintf(scene, sizeof scene, "%s/roundtrip.ini", dir);
    snprintf(out, sizeof out, "%s/roundtrip.h5", dir);
    const char *text = "# round trip\n[initial]\ngamma = 2.385\ntheta = 3*pi/4\n"
                       "[integrator]\nmethod = rk45\nrtol = 1e-9\natol = 1e-9\n"
                       "[time]\nend = 7.5\nsamples = 2500\n[effects]\ndamping = on\nc1 = 0.05\n"
                       "[output]\nwork = on\n";
    FILE *f = fopen(scene, "w");
    fputs(text, f);
    fclose(f);

    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    struct capture cap = {0};
    if (!check_true(cl_scene_load(&sc, scene, NULL, 0, &e) == CL_OK, "scene loads (%s)", e.msg)) {
        return check_summary();
    }
    struct cl_run_opts o = {.out_path = out, .repeats = 1, .threads = 1, .sample = on_sample, .sample_user = &cap};
    struct cl_run_result r;
    if (!check_true(cl_run_scene(&sc, &o, &r, &e) == CL_OK, "run succeeds (%s)", e.msg)) {
        return check_summary();
    }
    check_true(cap.n == 2500 && cap.ncol == 9, "captured %ld rows of %d columns (want 2500 x 9)", cap.n, cap.ncol);

    /* The energy columns are what their names say: energy_rel_change = (E - E0)/|E0| and
     * energy_balance_error = E - E0 - W, E0 the energy of row 0 (t = 0, the initial state), to a
     * few ulps of the computed quotient; the summary's maximum is the column's. */
    if (cap.n == 2500 && cap.ncol == 9) {
        double E0 = cap.rows[6], worst_rel = 0, worst_bal = 0, colmax = 0;
        for (long i = 0; i < cap.n; i++) {
            const double *w = cap.rows + i * 9;
            double rel = (w[6] - E0) / fabs(E0), bal = w[6] - E0 - w[5];
            worst_rel = check_max(worst_rel, fabs(w[7] - rel));
            worst_bal = check_max(worst_bal, fabs(w[8] - bal));
            colmax = check_max(colmax, fabs(w[7]));
        }
        check_true(cap.rows[0] == 0 && cap.rows[5] == 0 && cap.rows[7] == 0 && fabs(E0) > 1,
                   "row 0: t = 0, W = 0, error 0, E0 = %g", E0);
        /* 1e-15 = 4.5 eps of the column's largest value: both quotients round E - E0 and the division (<= 0
         * when the column is all 0, which check_le accepts) */
        check_le(worst_rel, 1e-15 * colmax, "energy_rel_change = (E - E0)/|E0| in every row");
        check_le(worst_bal, 4 * 2.2e-16 * fabs(E0), "energy_balance_error = E - E0 - W in every row");
        check_true(r.max_rel_energy_error == colmax, "the run's max relative energy error %.3e is the column's %.3e",
                   r.max_rel_energy_error, colmax);
    }

    /* text dump */
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    check_true(cl_h5_dump(out, "/trajectory", 0, mem, &e) == CL_OK, "text dump (%s)", e.msg);
    fclose(mem);
    char *line = strtok(buf, "\n");
    check_true(line && strcmp(line, "# t gamma gamma_dot theta theta_dot work energy energy_rel_change "
                                    "energy_balance_error") == 0,
               "dump header names the columns: %s", line ? line : "(none)");
    long row = 0, mismatches = 0;
    for (line = strtok(NULL, "\n"); line; line = strtok(NULL, "\n"), row++) {
        char *p = line;
        for (int j = 0; j < cap.ncol; j++) {
            double v = strtod(p, &p);
            if (row >= cap.n || memcmp(&v, &cap.rows[row * cap.ncol + j], sizeof v) != 0) {
                mismatches++;
            }
        }
    }
    check_true(row == cap.n && mismatches == 0, "text dump equals the computed samples bit for bit (%ld rows, %ld mismatches)",
               row, mismatches);
    free(buf);

    /* binary dump */
    buf = NULL;
    mem = open_memstream(&buf, &len);
    check_true(cl_h5_dump(out, "trajectory", 1, mem, &e) == CL_OK, "binary dump (%s)", e.msg);
    fclose(mem);
    check_true(len == (size_t)(cap.n * cap.ncol) * sizeof(double) && memcmp(buf, cap.rows, len) == 0,
               "binary dump equals the computed samples bit for bit (%zu bytes)", len);
    free(buf);

    /* provenance */
    hid_t fh = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (!check_true(fh >= 0, "the output file opens with HDF5")) {
        return check_summary();
    }
    char s[4096] = "";
    long nfe = 0, complete = 0;
    double rtol = 0;
    check_true(h5check_string(fh, "/", "scene_text", s, sizeof s) && strcmp(s, text) == 0, "root attribute scene_text is the scene file's text");
    check_true(h5check_string(fh, "/", "method", s, sizeof s) && strcmp(s, "ARKODE_DORMAND_PRINCE_7_4_5") == 0, "method attribute names the SUNDIALS table (%s)", s);
    check_true(H5LTget_attribute_long(fh, "/", "rhs_evals", &nfe) >= 0 && nfe == r.stats.rhs_evals && nfe > 0, "rhs_evals attribute = the run's counter (%ld)", nfe);
    check_true(H5LTget_attribute_double(fh, "/", "rtol", &rtol) >= 0 && rtol == 1e-9, "rtol attribute = 1e-9");
    check_true(H5LTget_attribute_long(fh, "/", "complete", &complete) >= 0 && complete == 1, "file marked complete");
    static char cfg[16384];
    check_true(h5check_string(fh, "/", "config", cfg, sizeof cfg) && strstr(cfg, "initial.theta = 2.3561944901923448") != NULL && strstr(cfg, "effects.c1 = 0.050000000000000003"),
               "config attribute holds every resolved key (theta = 3*pi/4 evaluated)");
    /* numbers are true scalars (h5py reads a number, not a 1-element array) */
    const char *nums[] = {"rtol", "rhs_evals", "complete", "wall_time", "energy_initial"};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
        hid_t a = H5Aopen(fh, nums[i], H5P_DEFAULT), sp = a >= 0 ? H5Aget_space(a) : -1;
        check_true(sp >= 0 && H5Sget_simple_extent_type(sp) == H5S_SCALAR, "attribute %s is a scalar", nums[i]);
        if (sp >= 0) {
            H5Sclose(sp);
        }
        if (a >= 0) {
            H5Aclose(a);
        }
    }
    H5Fclose(fh);
    check_true(h5check_file(out, "round trip") == 1, "round trip: the file has one dataset");

    /* the getters read the attributes the run wrote, each by its own name and type */
    char *str = NULL;
    enum cl_status gst;
    long lv = 0, lvs[4] = {0};
    int nl = 0;
    double dv = 0;
    gst = cl_h5_attr_get_string(out, "method", &str, &e);
    check_true(gst == CL_OK && strcmp(str, "ARKODE_DORMAND_PRINCE_7_4_5") == 0,
               "get_string method: %s", str ? str : e.msg);
    free(str);
    str = NULL;
    gst = cl_h5_attr_get_long(out, "rhs_evals", &lv, &e);
    check_true(gst == CL_OK && lv == r.stats.rhs_evals,
               "get_long rhs_evals: %ld (the run's %ld)", lv, r.stats.rhs_evals);
    gst = cl_h5_attr_get_longs(out, "complete", lvs, 4, &nl, &e);
    check_true(gst == CL_OK && nl == 1 && lvs[0] == 1,
               "get_longs complete: %d value(s), %ld", nl, lvs[0]);
    gst = cl_h5_attr_get_double(out, "rtol", &dv, &e);
    check_true(gst == CL_OK && dv == 1e-9, "get_double rtol: %g", dv);
    gst = cl_h5_attr_get_double(out, "rhs_evals", &dv, &e);
    check_true(gst == CL_OK && dv == (double)r.stats.rhs_evals,
               "get_double of an integer converts it: %g", dv);
    gst = cl_h5_attr_get_text(out, "rtol", &str, &e);
    check_true(gst == CL_OK && strcmp(str, "1.0000000000000001e-09") == 0,
               "get_text rtol: %s", str ? str : e.msg);
    free(str);
    str = NULL;
    gst = cl_h5_attr_get_string(out, "/trajectory/units", &str, &e);
    check_true(gst == CL_OK &&
               strcmp(str, "s rad rad/s rad rad/s J J 1 J") == 0, "get_string /trajectory/units: %s", str ? str : e.msg);
    free(str);
    str = NULL;
    gst = cl_h5_columns(out, "/trajectory", &str, &e);
    check_true(gst == CL_OK &&
               strcmp(str, "t gamma gamma_dot theta theta_dot work energy energy_rel_change energy_balance_error") == 0,
               "columns /trajectory: %s", str ? str : e.msg);
    free(str);
    str = NULL;
    gst = cl_h5_attr_get_string(out, "no_such", &str, &e);
    check_true(gst == CL_ERR_USAGE && !str, "no attribute: CL_ERR_USAGE");
    gst = cl_h5_attr_get_string(out, "/nowhere/x", &str, &e);
    check_true(gst == CL_ERR_USAGE && strstr(e.msg, "no dataset /nowhere"),
               "no dataset: CL_ERR_USAGE (%s)", e.msg);
    gst = cl_h5_attr_get_string(out, "rtol", &str, &e);
    check_true(gst == CL_ERR_IO && !str, "a number is not a string");
    gst = cl_h5_attr_get_long(out, "method", &lv, &e);
    check_true(gst == CL_ERR_IO, "a string is not an integer");
    gst = cl_h5_attr_get_double(out, "method", &dv, &e);
    check_true(gst == CL_ERR_IO, "a string is not a number");

    /* the temporary file is gone */
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
    check_true(access(tmp, F_OK) != 0, "no temporary file left behind");
    unlink(out);
    unlink(scene);
    free(cap.rows);
    cl_scene_free(&sc);
    test_every_dataset(dir);
    test_rewrite(dir);
    rmdir(dir);
    return check_summary();
}
