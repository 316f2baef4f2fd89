/* test_precision.c - work-precision study and the GSL engine: every adaptive method's measured
 * error falls with the tolerance at the rate its order predicts, the reference checks itself,
 * GSL rk8pd and ARKODE DOP853 agree. */
#include "chaoslab.h"
#include "run.h"
#include "engine/methods.h"
#include "check.h"
#include "model_default.h"
#include "h5check.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A study of the scene text: every method in names (NULL-terminated) at every tolerance, one
 * repeat, reference at 1e-13, horizon at 1e-9 agreement. Returns 0, or -1 after a failed check. */
static int study(const char *file, const char *text, const char *const *names, const double *tols, int ntols,
                 struct cl_scene *sc, struct cl_precision *res)
{
    static struct cl_precision_opts po;
    struct cl_error e = {CL_OK, ""};
    if (cl_scene_load_text(sc, file, text, strlen(text), NULL, 0, &e) != CL_OK) {
        check_true(0, "scene %s: %s", file, e.msg);
        return -1;
    }
    memset(&po, 0, sizeof po);
    for (int i = 0; names[i]; i++) {
        for (int j = 0; j < ntols; j++) {
            po.methods[po.nruns] = cl_registry_method(names[i]);
            po.values[po.nruns++] = tols[j];
        }
    }
    po.repeats = 1;
    po.ref_tol = 1e-13;
    po.ref_agree = 1e-9;
    if (cl_precision_study(sc, &po, res, &e) != CL_OK) {
        check_true(0, "study %s: %s", file, e.msg);
        cl_scene_free(sc);
        return -1;
    }
    /* a run that failed carries no error to compare: each one is a check of its own */
    int failed = 0;
    for (int i = 0; i < res->nruns; i++) {
        if (res->runs[i].failed) {
            failed++;
            check_true(0, "study %s: %s at %g failed: %s", file, res->runs[i].method->name, res->runs[i].tol,
                       res->runs[i].why);
        }
    }
    check_true(res->nruns == po.nruns && failed == 0, "study %s: all %d runs completed", file, po.nruns);
    return 0;
}

static const char *fig26 = "[initial]\ngamma = 1.82\ntheta = pi\n[time]\nend = 10\nsamples = 2\n";

/* With error-per-step control and an embedding of order p, the controller picks h ~ tol^(1/(p+1))
 * and the order-q solution's global error goes like h^q ~ tol^(q/(p+1)) (1 for p = q - 1; 8/6 for
 * DOP853, whose single 5th-order embedding ARKODE treats as order 5). GSL scales its steps with
 * the method's order (slope 1), CVODE's variable order gives no single rate (checked loosely). */
static void test_rates(void)
{
    static const char *names[] = {"dop853", "pd87", "vern98", "rk45", "verner65", "fehlberg78", "bs32", "cash_karp54",
                                  "rk8pd", "rkck", "rkf45", "cvode_adams", NULL};
    const double tols[5] = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
    struct cl_scene sc;
    static struct cl_precision res;
    if (study("fig26.ini", fig26, names, tols, 5, &sc, &res) != 0) {
        return;
    }
    /* two 8th-order methods of two libraries at 1e-13 over 10 s: each within ~1e3 steps x 1e-13 = 1e-10 of the
     * exact state on this regular orbit (2.5e-13 measured) */
    check_le(res.ref_error, 1e-10, "reference self-check: |dop853 - gsl_rk8pd| at 1e-13 over 10 s");
    check_true(res.horizon == 10.0, "regular orbit: the references agree over the whole run (horizon %g)", res.horizon);
    for (int i = 0; names[i]; i++) {
        const struct cl_method *m = cl_registry_method(names[i]);
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (int j = 0; j < 5; j++) {
            double x = log10(tols[j]), y = log10(res.runs[i * 5 + j].err_end);
            sx += x, sy += y, sxx += x * x, sxy += x * y;
        }
        double slope = (5 * sxy - sx * sy) / (5 * sxx - sx * sx);
        double want = cl_method_can(m, CL_CAP_ERK_TABLE) ? (double)m->q / (m->p + 1) : 1.0;
        /* The rate is asymptotic; before it, the next error term (a higher power of tol) steepens
         * the slope, most for Verner's pair, whose principal error coefficients are minimised
         * (vern98: 1.2): 0.2 below, 0.3 above. CVODE's variable order: 0.3 both ways. */
        double lo = cl_method_can(m, CL_CAP_MULTISTEP) ? 0.3 : 0.2, hi = 0.3;
        check_true(slope >= want - lo && slope <= want + hi,
                   "%s: error falls like tol^%.2f (log-log slope %.3f over 1e-5..1e-9, in [-%.1f, +%.1f])",
                   m->name, want, slope, lo, hi);
    }
    cl_scene_free(&sc);
}

static void test_chaotic_horizon(void)
{
    const char *text = "[initial]\ngamma = 3.1\ntheta = pi\n[time]\nend = 200\nsamples = 201\n";
    static const char *names[] = {"dop853", NULL};
    const double tol = 1e-8;
    struct cl_scene sc;
    static struct cl_precision res;
    if (study("chaos.ini", text, names, &tol, 1, &sc, &res) != 0) {
        return;
    }
    printf("chaotic gamma(0) = 3.1: references agree to 1e-9 up to t = %g of 200\n", res.horizon);
    check_true(res.horizon > 5 && res.horizon < 200, "chaotic orbit: the reference horizon is finite (%g s)", res.horizon);
    check_true(res.runs[0].resolved && res.runs[0].err_max > 0, "errors are measured only up to it (%.2e)", res.runs[0].err_max);
    cl_scene_free(&sc);
}

/* GSL rk8pd and ARKODE DOP853 at 1e-12 from the Fig 2.6 state agree at t = 10 to 1e-9. */
static void test_gsl_agrees(void)
{
    struct cl_model m;
    model_default(&m);
    double y0[4] = {1.82, 0, M_PI, 0}, a[4], b[4];
    struct cl_integrator_opts o = {.rtol = 1e-12, .atol = 1e-12, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    struct cl_stats st;
    if (!check_true(cl_run_integrate(&m, cl_registry_method("dop853"), &o, 0, y0, 10, a, &st, &e) == CL_OK,
                    "dop853 integrates to t = 10 (%s)", e.msg) ||
        !check_true(cl_run_integrate(&m, cl_registry_method("gsl_rk8pd"), &o, 0, y0, 10, b, &st, &e) == CL_OK,
                    "gsl_rk8pd integrates to t = 10 (%s)", e.msg)) {
        return;
    }
    double d = 0;
    for (int i = 0; i < 4; i++) {
        d = check_max(d, fabs(a[i] - b[i]));
    }
    /* as above at 1e-12: ~1e3 steps x 1e-12 (1.2e-12 measured) */
    check_le(d, 1e-9, "gsl_rk8pd and dop853 at 1e-12 agree at t = 10 (max |dy|)");
}

/* Section points are compared by time, not by index: GSL's step-end sign test misses a grazing
 * pair now and then (Fig 3.8's orbit over 1000 s), which shifted every later index (errors of
 * order 1 before); matched by time its points are as accurate as the trajectory. */
static void test_section_matching(void)
{
    const char *text = "[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 1000\nsamples = 101\n"
                       "[section]\nsurface = gamma = 0\n";
    static const char *names[] = {"gsl_rk8pd", "vern98", NULL};
    const double tol = 1e-12;
    struct cl_scene sc;
    static struct cl_precision res;
    if (study("sect.ini", text, names, &tol, 1, &sc, &res) != 0) {
        return;
    }
    for (int i = 0; i < 2; i++) {
        const struct cl_precision_run *r = &res.runs[i];
        check_true(r->sect_count > 50 && r->sect_err <= 1e-6,
                   "%s 1e-12: %ld section points within %.2e of the reference's (%ld unmatched), bound 1e-6",
                   names[i], r->sect_count, r->sect_err, r->sect_missed);
    }
    cl_scene_free(&sc);
}

/* The written file: /precision's attribute methods lists the methods as requested (an alias as
 * the alias, one method typed two ways twice), column method_index indexes it from 0, so
 * methods[method_index[i]] is the method requested for row i; likewise the attribute controllers and
 * column controller_index name each row's step controller (ERK rows at two, others "default");
 * strings and units as h5check.h says. */
static void test_written_file(void)
{
    static const char *typed[] = {"rk8pd", "ARKODE_DORMAND_PRINCE_7_4_5", "rk45", "rk4"};
    const double tols[2] = {1e-6, 1e-8}, dt = 0.01;
    static struct cl_precision_opts po;
    static struct cl_precision res;
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    char dir[] = "/tmp/cl_test_precision_XXXXXX", path[256];
    if (!mkdtemp(dir) || cl_scene_load_text(&sc, "file.ini", fig26, strlen(fig26), NULL, 0, &e) != CL_OK) {
        check_true(0, "written file: scene and directory (%s)", e.msg);
        return;
    }
    snprintf(path, sizeof path, "%s/study.h5", dir);
    memset(&po, 0, sizeof po);
    for (int i = 0; i < 4; i++) {
        const struct cl_method *m = cl_registry_method(typed[i]);
        int fixed = !cl_method_can(m, CL_CAP_EMBEDDED);
        for (int j = 0; j < (fixed ? 1 : 2); j++) {
            po.methods[po.nruns] = m;
            po.names[po.nruns] = typed[i];
            po.fixed[po.nruns] = fixed;
            po.controllers[po.nruns] = cl_method_can(m, CL_CAP_CONTROLLER) && !fixed
                                           ? (j ? CL_CTRL_IMPGUS : CL_CTRL_PI) : CL_CTRL_NONE;
            po.values[po.nruns++] = fixed ? dt : tols[j];
        }
    }
    po.repeats = 1;
    po.ref_tol = 1e-13;
    po.ref_agree = 1e-9;
    if (!check_true(cl_precision_study(&sc, &po, &res, &e) == CL_OK && cl_precision_write(path, &sc, &res, &e) == CL_OK,
                    "written file: study of %d runs written to %s (%s)", po.nruns, path, e.msg)) {
        cl_scene_free(&sc);
        return;
    }
    h5check_file(path, "precision file");
    hid_t fh = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = fh >= 0 ? H5Dopen2(fh, "/precision", H5P_DEFAULT) : -1, sp = ds >= 0 ? H5Dget_space(ds) : -1;
    hsize_t dims[2] = {0, 0};
    char **methods = NULL, **ctrls = NULL;
    int nm = 0, nc = 0;
    int ok = sp >= 0 && H5Sget_simple_extent_dims(sp, dims, NULL) == 2 && dims[1] == 18 &&
             h5check_read(fh, "/precision", "methods", 1, &methods, &nm) &&
             h5check_read(fh, "/precision", "controllers", 1, &ctrls, &nc);
    double *rows = ok ? malloc(dims[0] * dims[1] * sizeof *rows) : NULL;
    ok = ok && rows && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows) >= 0;
    check_true(ok && nm == 4 && (long)dims[0] == po.nruns, "written file: %d rows (want %d), methods has %d names (want 4)",
               ok ? (int)dims[0] : -1, po.nruns, nm);
    for (int i = 0; ok && nm == 4 && i < po.nruns && i < (int)dims[0]; i++) {
        double mi = rows[i * 18], ci = rows[i * 18 + 17];
        int k = (int)mi, c = (int)ci;
        check_true(mi == k && k >= 0 && k < nm && strcmp(methods[k], po.names[i]) == 0 && rows[i * 18 + 1] == po.values[i],
                   "row %d: methods[method_index = %g] = %s, requested %s at %g", i, mi, k >= 0 && k < nm ? methods[k] : "?",
                   po.names[i], po.values[i]);
        check_true(ci == c && c >= 0 && c < nc && strcmp(ctrls[c], cl_controllers[po.controllers[i]].name) == 0,
                   "row %d: controllers[controller_index = %g] = %s, requested %s", i, ci, c >= 0 && c < nc ? ctrls[c] : "?",
                   cl_controllers[po.controllers[i]].name);
    }
    check_true(nc == 3, "written file: controllers has %d names (want 3: default, pi, impgus)", nc);
    free(rows);
    h5check_free(methods, nm);
    h5check_free(ctrls, nc);
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (ds >= 0) {
        H5Dclose(ds);
    }
    if (fh >= 0) {
        H5Fclose(fh);
    }
    unlink(path);
    rmdir(dir);
    cl_scene_free(&sc);
}

int main(void)
{
    test_rates();
    test_chaotic_horizon();
    test_gsl_agrees();
    test_section_matching();
    test_written_file();
    return check_summary();
}
