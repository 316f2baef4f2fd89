/* test_section.c - Poincare sections by root finding, bifurcation records and sweeps:
 * points on the surface to 1e-12 in the requested direction; an exact period (the relative
 * angle of a symmetric spring pendulum with M = 0, l0 = 0 is an exact simple pendulum); no
 * missed or doubled crossings against a fine scan of the same trajectory; sweeps identical
 * for 1 and 2 threads; section points agree with an independent integration to 100 x rtol. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <gsl/gsl_sf_ellint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[] = "/tmp/cl_test_section_XXXXXX";

static int run_text(const char *name, const char *text, struct cl_scene *sc, struct cl_run_result *r,
                    int threads, char *h5, size_t h5len)
{
    return scene_run(dir, name, text, NULL, 0, sc, r, threads, h5, h5len);
}

static char *dump(const char *h5, const char *ds, size_t *len)
{
    return dataset_bytes(h5, ds, len);
}

static double *rows_of(const char *h5, const char *ds, int ncol, long *n)
{
    size_t len = 0;
    double *d = (double *)dump(h5, ds, &len);
    *n = (long)(len / sizeof(double) / (size_t)ncol);
    return d;
}

static void test_on_surface(void)
{
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    const char *text = "[initial]\ngamma = 3.1\ntheta = pi\n[time]\nend = 300\n"
                       "[section]\nsurface = gamma - theta/2 = -pi/2\ndirection = down\n";
    if (run_text("surface", text, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "section run");
        return;
    }
    long n;
    double *d = rows_of(h5, "/section", 6, &n);
    double worst = 0;
    int wrong_dir = 0;
    struct cl_model m;
    cl_model_from_scene(&sc, &m);
    for (long i = 0; i < n; i++) {
        const double *x = d + i * 6 + 1, f[4] = {0};
        double s = x[0] - x[2] / 2 + M_PI / 2;
        worst = check_max(worst, fabs(s));
        cl_model_rhs(d[i * 6], x, (double *)f, &m);
        double sdot = f[0] - f[2] / 2;
        wrong_dir += !(sdot < 0) || d[i * 6 + 5] != -1;
    }
    check_true(n > 50, "chaotic run gamma(0) = 3.1, 300 s: %ld downward crossings of gamma - theta/2 = -pi/2", n);
    /* the Henon step lands on the surface to rounding (4.4e-16 measured); a crossing left where the root finder
     * put it is off by its time tolerance times |ds/dt|, ~1e-11 (test_sprk) */
    check_le(worst, 1e-12, "every section point satisfies the surface");
    check_true(wrong_dir == 0, "every section point crosses downwards (%d wrong)", wrong_dir);
    free(d);
    cl_scene_free(&sc);
}

/* With M = 0 and l0 = 0 the potential is V = k/2 (r1^2 + r2^2 - 2 r1 r2 cos(gamma - theta)), so
 * I gamma'' = -k r1 r2 sin(phi) and I theta'' = +k r1 r2 sin(phi) with I = m1 r1^2 = m2 r2^2 and
 * phi = gamma - theta: phi'' = -(2 k r1 r2 / I) sin(phi), an exact simple pendulum with
 * w0^2 = 2 k r1 r2 / I. Started at rest in phi (gamma_dot = theta_dot) with amplitude phi0, its
 * period is T = 4 K(sin(phi0/2)) / w0 (complete elliptic integral of the first kind). */
static void test_exact_period(void)
{
    const double k = 20, r1 = 1, r2 = 2, m1 = 2, m2 = 0.5, phi0 = 2.385; /* I = 2 */
    char text[1024];
    snprintf(text, sizeof text,
             "[parameters]\nk = %g\nm1 = %g\nm2 = %g\nr1 = %g\nr2 = %g\nM = 0\nl0 = 0\n"
             "[initial]\ngamma = %.17g\ngamma_dot = 0.7\ntheta = 0\ntheta_dot = 0.7\n"
             "[integrator]\nrtol = 1e-12\natol = 1e-12\n[time]\nend = 30\n"
             "[section]\nsurface = gamma - theta = 0\ndirection = up\n",
             k, m1, m2, r1, r2, phi0);
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("period", text, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "period run");
        return;
    }
    double I = m1 * r1 * r1, w0 = sqrt(2 * k * r1 * r2 / I);
    double T = 4 * gsl_sf_ellint_Kcomp(sin(phi0 / 2), GSL_PREC_DOUBLE) / w0;
    long n;
    double *d = rows_of(h5, "/section", 6, &n), worst = 0;
    for (long i = 1; i < n; i++) {
        worst = check_max(worst, fabs((d[i * 6] - d[(i - 1) * 6]) - T) / T);
    }
    check_true(n >= 10, "M = 0, l0 = 0, m1 r1^2 = m2 r2^2: %ld upward crossings of gamma - theta = 0 (period %.12g s)", n, T);
    /* rtol 1e-12 over 30 s: the crossing times carry the global error over |ds/dt|, ~1e3 rtol at most
     * (1.9e-12 measured) */
    check_le(worst, 1e-9, "successive crossings are one exact period 4K(sin(phi0/2))/w0 apart (max relative error)");
    free(d);
    cl_scene_free(&sc);
}

/* The exact pendulum of test_exact_period started on the surface: phi = gamma - theta = 0 at
 * t = 0 with phi' = v > 0, amplitude phi_max (v^2 = 2 w0^2 (1 - cos phi_max)). phi then vanishes
 * exactly at t = j T/2, alternately downwards (j odd) and upwards. The start is not a crossing
 * (SUNDIALS reports no root at the initial time; every engine must agree), none is reported twice
 * or in the wrong direction, and the times are j T/2 to the accuracy of test_exact_period. The run
 * ends at 19.75 T, between crossings 39 and 40, so the count is 39 for every engine. */
static void test_start_on_surface(void)
{
    const double k = 20, r1 = 1, r2 = 2, m1 = 2, m2 = 0.5, phimax = 2.0, I = m1 * r1 * r1;
    const double w0 = sqrt(2 * k * r1 * r2 / I), v = sqrt(2 * w0 * w0 * (1 - cos(phimax)));
    const double T = 4 * gsl_sf_ellint_Kcomp(sin(phimax / 2), GSL_PREC_DOUBLE) / w0;
    static const char *methods[] = {"vern98", "dop853", "cvode_adams", "gsl_rk8pd", NULL};
    for (int mi = 0; methods[mi]; mi++) {
        char text[1024];
        snprintf(text, sizeof text,
                 "[parameters]\nk = %g\nm1 = %g\nm2 = %g\nr1 = %g\nr2 = %g\nM = 0\nl0 = 0\n"
                 "[initial]\ngamma = 0\ngamma_dot = %.17g\ntheta = 0\ntheta_dot = %.17g\n"
                 "[integrator]\nmethod = %s\nrtol = 1e-12\natol = 1e-12\n[time]\nend = %.17g\n"
                 "[section]\nsurface = gamma - theta = 0\ndirection = both\n",
                 k, m1, m2, r1, r2, 0.7 + v / 2, 0.7 - v / 2, methods[mi], 19.75 * T);
        struct cl_scene sc;
        struct cl_run_result r;
        char h5[600];
        if (run_text("onsurf", text, &sc, &r, 1, h5, sizeof h5) != 0) {
            check_true(0, "%s: start-on-surface run", methods[mi]);
            continue;
        }
        long n;
        double *d = rows_of(h5, "/section", 6, &n), worst = 0;
        int wrong_dir = 0;
        for (long i = 0; i < n; i++) {
            worst = check_max(worst, fabs(d[i * 6] - (double)(i + 1) * T / 2) / T);
            wrong_dir += d[i * 6 + 5] != (i % 2 == 0 ? -1 : 1);
        }
        check_true(n == 39 && wrong_dir == 0 && cl_report_value(&r.report, "duplicates") == 0 && cl_report_value(&r.report, "direction_breaks") == 0,
                   "%s: a start on the surface is no crossing: %ld crossings (want 39), first at t = %.3g, %d in the "
                   "wrong direction, %ld duplicates, %ld direction breaks", methods[mi], n, n ? d[0] : -1.0, wrong_dir,
                   (long)cl_report_value(&r.report, "duplicates"), (long)cl_report_value(&r.report, "direction_breaks"));
        /* as test_exact_period, 1e3 rtol; CVODE's Adams comes nearest (2.6e-10 measured) */
        check_le(worst, 1e-9, "%s: crossing j at j T/2 (max relative error in T)", methods[mi]);
        free(d);
        cl_scene_free(&sc);
    }
}

/* time.transient drops the crossings before start + transient and changes nothing else: the
 * section of a run with a 30 % transient is, bit for bit, the tail t >= 90 of the section of the
 * same run without one (the same steps; only the record differs). */
static void test_transient(void)
{
    const char *text = "[initial]\ngamma = 3.1\ntheta = pi\n[time]\nend = 300\n[section]\nsurface = gamma = 0\n";
    const char *sets[] = {"time.transient=30%"};
    struct cl_scene sa, sb;
    struct cl_run_result ra, rb;
    char ha[600], hb[600];
    if (run_text("tr0", text, &sa, &ra, 1, ha, sizeof ha) != 0) {
        check_true(0, "run without transient");
        return;
    }
    if (scene_run(dir, "tr30", text, sets, 1, &sb, &rb, 1, hb, sizeof hb) != 0) {
        check_true(0, "run with transient");
        cl_scene_free(&sa);
        return;
    }
    long na, nb, first = 0;
    double *a = rows_of(ha, "/section", 6, &na), *b = rows_of(hb, "/section", 6, &nb);
    while (first < na && a[first * 6] < 90.0) {
        first++;
    }
    check_true(nb > 50 && nb == na - first && memcmp(a + first * 6, b, (size_t)nb * 6 * sizeof *b) == 0,
               "transient 30 %% of 300 s: the %ld crossings are the %ld of the full run at t >= 90, bit for bit", nb,
               na - first);
    free(a);
    free(b);
    cl_scene_free(&sa);
    cl_scene_free(&sb);
}

/* The root finder against a scan of the same trajectory: same method, same tolerance,
 * interpolated outputs (so the steps are the same) at 1/100 of the mean step; sign changes of
 * gamma counted upwards. */
static void test_no_missed_crossings(void)
{
    const char *text = "[initial]\ngamma = 3.1\ntheta = pi\n[integrator]\noutputs = interpolate\nh0 = 1e-3\n"
                       "[time]\nend = 1000\n[section]\nsurface = gamma = 0\ndirection = up\n";
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("count", text, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "count run");
        return;
    }
    long n;
    double *d = rows_of(h5, "/section", 6, &n);
    int dups = 0;
    for (long i = 1; i < n; i++) {
        dups += d[i * 6] - d[(i - 1) * 6] <= 1e-9 * (1 + d[i * 6]);
    }
    /* the scan */
    struct cl_model m;
    cl_model_from_scene(&sc, &m);
    struct cl_integrator_opts o = {.rtol = sc.rtol, .atol = sc.atol, .max_steps = sc.max_steps, .h0 = 1e-3,
        .controller = sc.ctrl};
    memcpy(o.soderlind, sc.soderlind, sizeof o.soderlind);
    const struct cl_engine *eng = sc.meth->engine;
    struct cl_error e = {CL_OK, ""};
    double y[4], t = 0, prev = sc.initial[0];
    memcpy(y, sc.initial, sizeof y);
    void *s = eng->create(&m, sc.meth, &o, 0.0, y, &e);
    if (!check_true(s != NULL, "scan: create (%s)", e.msg)) {
        free(d);
        cl_scene_free(&sc);
        return;
    }
    long N = 100L * r.stats.steps, scan = 0;
    for (long i = 1; i <= N; i++) {
        if (eng->advance(s, 1000.0 * (double)i / (double)N, &t, y, &e) != CL_OK) {
            check_true(0, "scan: advance to %g: %s", 1000.0 * (double)i / (double)N, e.msg);
            scan = -1;
            break;
        }
        scan += prev < 0 && y[0] >= 0;
        prev = y[0];
    }
    struct cl_stats st;
    eng->stats(s, &st);
    eng->free(s);
    printf("root finding: %ld upward crossings, %ld steps; scan of %ld points (%ld steps): %ld\n", n,
           r.stats.steps, N, st.steps, scan);
    check_true(st.steps == r.stats.steps, "the scan follows the same steps (%ld == %ld)", st.steps, r.stats.steps);
    check_true(n == scan, "chaotic 1000 s run: root finding finds every crossing the 100x finer scan finds (%ld vs %ld)",
               n, scan);
    check_true(dups == 0 && cl_report_value(&r.report, "duplicates") == 0 && cl_report_value(&r.report, "direction_breaks") == 0,
               "no crossing reported twice (%d close pairs, %ld dropped, %ld direction breaks)", dups, (long)cl_report_value(&r.report, "duplicates"),
               (long)cl_report_value(&r.report, "direction_breaks"));
    free(d);
    cl_scene_free(&sc);
}

static void test_threads(void)
{
    const char *text = "[initial]\ngamma = range(0.3, 3.1, 0.4)\ntheta = pi\n[time]\nend = 60\nsamples = 301\n"
                       "transient = 10%\n[section]\nsurface = gamma = 0\n[bifurcation]\nsurface = theta_dot = 0\n"
                       "record = gamma_dot, gamma\n[output]\ntrajectory = on\n";
    struct cl_scene s1, s2;
    struct cl_run_result r1, r2;
    char h1[600], h2[600];
    if (run_text("threads", text, &s1, &r1, 1, h1, sizeof h1) != 0 ||
        run_text("threads", text, &s2, &r2, 2, h2, sizeof h2) != 0) {
        check_true(0, "sweep runs");
        return;
    }
    static const char *ds[] = {"/trajectory", "/section", "/bifurcation"};
    for (int i = 0; i < 3; i++) {
        size_t l1, l2;
        char *a = dump(h1, ds[i], &l1), *b = dump(h2, ds[i], &l2);
        check_true(l1 > 0 && l1 == l2 && memcmp(a, b, l1) == 0, "sweep of %d members: %s bit-identical for 1 and 2 threads (%zu bytes)",
                   r1.members, ds[i], l1);
        free(a);
        free(b);
    }
    check_true(r2.threads == 2 && r1.threads == 1, "thread counts used: %d and %d", r1.threads, r2.threads);
    long n;
    double *d = rows_of(h1, "/bifurcation", 3, &n);
    int first_ok = 1;
    for (long i = 0; i < n; i++) {
        int found = 0;
        for (int j = 0; j < s1.sweep_n; j++) {
            found |= d[i * 3] == s1.sweep_vals[0][j];
        }
        first_ok &= found;
    }
    check_true(n > 0 && first_ok, "/bifurcation rows start with the member's initial.gamma (%ld rows)", n);
    free(d);
    cl_scene_free(&s1);
    cl_scene_free(&s2);
}

/* Section points against an independent integration: another method (Fehlberg 8(7)) at
 * 1e-13, stopped exactly at each crossing time. */
static void test_independent(void)
{
    const char *text = "[initial]\ngamma = 1.4\ntheta = pi\n[integrator]\nmethod = dop853\nrtol = 1e-10\natol = 1e-10\n"
                       "[time]\nend = 100\n[section]\nsurface = gamma = 0\n";
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("indep", text, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "independent run");
        return;
    }
    long n;
    double *d = rows_of(h5, "/section", 6, &n), worst = 0;
    struct cl_model m;
    cl_model_from_scene(&sc, &m);
    const struct cl_method *ref = cl_registry_method("fehlberg78");
    const struct cl_engine *eng = ref->engine;
    struct cl_integrator_opts o = {.rtol = 1e-13, .atol = 1e-13, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    double y[4], t;
    memcpy(y, sc.initial, sizeof y);
    void *s = eng->create(&m, ref, &o, 0.0, y, &e);
    if (!check_true(s != NULL, "fehlberg78 reference: create (%s)", e.msg)) {
        free(d);
        cl_scene_free(&sc);
        return;
    }
    for (long i = 0; i < n; i++) {
        if (eng->advance(s, d[i * 6], &t, y, &e) != CL_OK) {
            check_true(0, "fehlberg78 reference: advance to crossing %ld: %s", i, e.msg);
            worst = NAN;
            break;
        }
        for (int j = 0; j < 4; j++) {
            worst = check_max(worst, fabs(y[j] - d[i * 6 + 1 + j]));
        }
    }
    eng->free(s);
    /* dop853's global error at rtol 1e-10, C rtol with C = 5 measured (4.6e-10), against a reference 1000 times
     * finer: 100 rtol */
    check_le(worst, 100 * 1e-10, "section points (dop853 1e-10) vs fehlberg78 1e-13 stopped at each crossing: max |dx|");
    check_true(n > 40, "%ld crossings compared", n);
    free(d);
    cl_scene_free(&sc);
}

/* CVODE finds the same crossings on a regular orbit. */
static void test_cvode(void)
{
    const char *t1 = "[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 100\n[section]\nsurface = gamma = 0\n";
    const char *t2 = "[initial]\ngamma = 1.4\ntheta = pi\n[integrator]\nmethod = cvode_adams\nrtol = 1e-11\natol = 1e-11\n"
                     "[time]\nend = 100\n[section]\nsurface = gamma = 0\n";
    struct cl_scene a, b;
    struct cl_run_result ra, rb;
    char ha[600], hb[600];
    if (run_text("cv1", t1, &a, &ra, 1, ha, sizeof ha) != 0 || run_text("cv2", t2, &b, &rb, 1, hb, sizeof hb) != 0) {
        check_true(0, "cvode runs");
        return;
    }
    long na, nb;
    double *da = rows_of(ha, "/section", 6, &na), *db = rows_of(hb, "/section", 6, &nb), worst = 0;
    for (long i = 0; i < na && i < nb; i++) {
        for (int j = 0; j < 5; j++) {
            worst = check_max(worst, fabs(da[i * 6 + j] - db[i * 6 + j]));
        }
    }
    check_true(na == nb && na > 40, "cvode_adams finds the same crossings as dop853 (%ld vs %ld)", nb, na);
    /* CVODE Adams' global error at rtol 1e-11 grows to ~1e-7 over 100 s on this orbit (it is
     * 3e-9 at t = 10 in test_energy): the bound is that error, not the section refinement. */
    check_le(worst, 1e-6, "cvode_adams 1e-11 section points agree with dop853 1e-10 (max |dt|, |dx|)");
    check_le(cl_report_value(&rb.report, "max_residual"), 1e-12, "cvode_adams crossings lie on the surface after the Henon step");
    free(da);
    free(db);
    cl_scene_free(&a);
    cl_scene_free(&b);
}

/* Peak RSS [KiB] of a child process that runs a section scene over `end` seconds. */
static long section_rss(double end, long *rows)
{
    char text[512];
    struct child_result c;
    snprintf(text, sizeof text, "[initial]\ngamma = 3.1\ntheta = pi\n[integrator]\nrtol = 1e-8\natol = 1e-8\n"
                                "[time]\nend = %g\n[section]\nsurface = gamma = 0\ndirection = both\n", end);
    long rss = child_peak_rss(dir, "rss", text, &c);
    *rows = c.ok ? c.section_rows : -1;
    return rss;
}

/* Crossings stream into the file: memory does not grow with the length of the run. */
static void test_memory_flat(void)
{
    long r1, r2;
    long a = section_rss(2000, &r1), b = section_rss(20000, &r2);
    printf("peak RSS: %ld KiB for 2000 s (%ld crossings), %ld KiB for 20000 s (%ld crossings)\n", a, r1, b, r2);
    check_true(r2 > 5 * r1 && r1 > 0, "the long run records %ld crossings (short: %ld)", r2, r1);
    check_le((double)b / (double)a, 1.10, "peak RSS of a 10x longer section run grows by at most 10 %%");
}

/* Constant expressions with named variables (the base of the surface parser). */
static void test_expr_vars(void)
{
    static const char *const names[] = {"gamma", "theta", "e"};
    static const double values[] = {2.385, -0.5, 10.0};
    double x = 0;
    char why[256];
    check_true(cl_expr_eval_vars("2*gamma - theta/2", names, values, 2, &x, why, sizeof why) == 0 &&
                   x == 2 * 2.385 - -0.5 / 2,
               "2*gamma - theta/2 at gamma = 2.385, theta = -0.5 gives %.17g", x);
    check_true(cl_expr_eval_vars("e", names, values, 3, &x, why, sizeof why) == 0 && x == 10.0,
               "a variable shadows the constant e");
    check_true(cl_expr_eval_vars("sqrt(gamma^2)", names, values, 1, &x, why, sizeof why) == 0 && x == 2.385,
               "variables inside functions and powers");
    check_true(cl_expr_eval_vars("gamma + phi", names, values, 2, &x, why, sizeof why) == -1 &&
                   strstr(why, "unknown name (known: gamma, theta, pi, e, sqrt") && strstr(why, "column 9"),
               "an unknown name lists the variables: %s", why);
    check_true(cl_expr_eval_vars("gamma / (theta + 0.5)", names, values, 2, &x, why, sizeof why) == -1 &&
                   strstr(why, "not finite"),
               "a non-finite value is an error: %s", why);
    check_true(cl_expr_eval_vars("gamma *", names, values, 2, &x, why, sizeof why) == -1 &&
                   strstr(why, "unexpected end"),
               "a syntax error: %s", why);
    check_true(cl_expr_eval("gamma", &x, why, sizeof why) == -1 &&
                   strcmp(why, "unknown name (known: pi, e, sqrt, sin, cos, tan, exp, log, abs) at column 1") == 0,
               "without variables the message is as before: %s", why);
    double a[3], c;
    char term[64];
    check_true(cl_expr_linear("3*pi/4*gamma - theta/7 + 1", names, 2, a, &c, term, sizeof term, why, sizeof why) == 0 &&
                   a[0] == 3 * M_PI / 4 && a[1] == -1.0 / 7 && c == 1.0,
               "linear form: coefficients and constant exact");
    check_true(cl_expr_linear("1 + gamma*(theta + 1)", names, 2, a, &c, term, sizeof term, why, sizeof why) == -2 &&
                   strcmp(term, "gamma*(theta + 1)") == 0,
               "not linear: the offending term is named ('%s')", term);
}

/* Surfaces: coefficients exactly as written, messages for bad ones. */
static void test_surface_parse(void)
{
    const struct cl_system *sys = cl_registry_system("spring_pendulum");
    static const struct {
        const char *text;
        double a[4], c;
        int kinematic;
    } good[] = {
        {"gamma = 0", {1, 0, 0, 0}, 0, 1},
        {"gamma - theta = 0", {1, 0, -1, 0}, 0, 1},
        {"2*gamma = pi", {2, 0, 0, 0}, M_PI, 1},
        {"theta_dot = 0", {0, 0, 0, 1}, 0, 0},
        {"gamma - theta/2 = -pi/2", {1, 0, -0.5, 0}, -M_PI / 2, 1},
        {"-gamma = 1", {-1, 0, 0, 0}, 1, 1},
        {"0.1*gamma + 0.2 = 0.3 - theta*0.7", {0.1, 0, 0.7, 0}, 0.3 - 0.2, 1},
        {"gamma/3*2 + gamma_dot = 0", {1.0 / 3 * 2, 1, 0, 0}, 0, 0},
    };
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        struct cl_surface S = {0};
        char why[512] = "";
        int rc = cl_surface_parse(sys, good[i].text, &S, why, sizeof why);
        int same = rc == 0 && S.c == good[i].c && S.kinematic == good[i].kinematic;
        for (int k = 0; k < 4; k++) {
            same = same && S.a[k] == good[i].a[k] && !signbit(S.a[k]) == !signbit(good[i].a[k] + 0.0);
        }
        check_true(same, "surface '%s': a = (%g, %g, %g, %g), c = %.17g exactly %s", good[i].text, S.a[0], S.a[1],
                   S.a[2], S.a[3], S.c, why);
    }
    static const struct {
        const char *text, *msg;
    } bad[] = {
        {"gamma*theta = 0", "term 'gamma*theta' is not linear (expected a linear equation in gamma, gamma_dot, theta, "
                            "theta_dot, e.g. \"gamma = 0\")"},
        {"sin(gamma) = 0", "term 'sin(gamma)' is not linear"},
        {"1 = 0", "'1 = 0' involves no state variable"},
        {"gamma", "'gamma' is not an equation"},
        {"gamma/0 = 0", "'gamma/0 = 0': the coefficient of gamma is not finite"},
        {"2*gamma - theta/0 = pi", "the coefficient of theta is not finite"},
        {"phi = 0", "'phi' is not a state of spring_pendulum (expected a linear equation in gamma, gamma_dot, theta, theta_dot"},
        {"t = 0", "'t' is the time, which a surface of section cannot use (expected a linear equation in gamma, gamma_dot, "
                  "theta, theta_dot, e.g. \"gamma = 0\"; for the state at fixed times, a stroboscopic section: section.period"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct cl_surface S = {0};
        char why[512] = "";
        int rc = cl_surface_parse(sys, bad[i].text, &S, why, sizeof why);
        check_true(rc == -1 && strstr(why, bad[i].msg) != NULL, "surface '%s' rejected: %s", bad[i].text, why);
    }
}

/* A stroboscopic section records the state at t = t0 + phase + k T exactly: on the thesis IVP
 * y' = y x^2 - y (exact solution y = exp((x^3 - 3x + 2)/3)) every record's time is that formula
 * to the bit and its state the exact solution to the integration's accuracy, for every engine:
 * rtol 1e-12 keeps the global error of this short, smooth run within 10 rtol for the one-step
 * methods (rk45 measured 1.4e-13; read from its degree-4 interpolant instead of an exact stop,
 * 1.4e-11) and 100 rtol for CVODE's multistep Adams (2.3e-11). The transient drops earlier records. */
static void test_strobe_exact(void)
{
    static const char *const methods[] = {"vern98", "rk45", "bs32", "cvode_adams", "gsl_rk8pd", "rk4"};
    for (size_t mi = 0; mi < sizeof methods / sizeof methods[0]; mi++) {
        char text[512];
        int fixed = strcmp(methods[mi], "rk4") == 0;
        snprintf(text, sizeof text,
                 "system = thesis_ivp\n[integrator]\nmethod = %s\nrtol = 1e-12\natol = 1e-12\n%s"
                 "[time]\nstart = 1\nend = 2\ntransient = 0.3\n[section]\nperiod = 0.1\nphase = 0.05\n",
                 methods[mi], fixed ? "dt = 1e-4\n" : "");
        struct cl_scene sc;
        struct cl_run_result r;
        char h5[600];
        if (run_text("strobe", text, &sc, &r, 1, h5, sizeof h5) != 0) {
            check_true(0, "%s: stroboscopic run", methods[mi]);
            continue;
        }
        long n;
        double *d = rows_of(h5, "/section", 2, &n), worst = 0;
        int times = 0;
        for (long i = 0; i < n; i++) {
            double t = 1 + 0.05 + (double)(i + 3) * 0.1, y = exp((t * t * t - 3 * t + 2) / 3);
            times += d[i * 2] == t;
            worst = check_max(worst, fabs(d[i * 2 + 1] - y) / y);
        }
        check_true(n == 7 && times == 7, "%s: 7 records at x = 1 + 0.05 + k 0.1, k = 3 .. 9, to the bit (%ld records, "
                   "%d times exact)", methods[mi], n, times);
        check_le(worst, fixed ? 1e-12 : strcmp(methods[mi], "cvode_adams") == 0 ? 1e-10 : 1e-11,
                 "%s: each record is the exact solution at its time", methods[mi]);
        check_true(cl_report_value(&r.report, "section_rows") == n, "%s: the result counts the records", methods[mi]);
        free(d);
        cl_scene_free(&sc);
    }
}

/* The period is an expression of the parameters, evaluated for each sweep member: with the drive
 * swept, member i records every 2 pi / omega_i; a system parameter works too. */
static void test_strobe_sweep(void)
{
    const char *text = "[effects]\ndrive = on\ndrive_omega = [1, 2.5]\n[time]\nend = 40\n"
                       "[section]\nperiod = 2*pi/drive_omega + 0*k\nphase = pi/drive_omega/2\n";
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("strobe_sweep", text, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "stroboscopic sweep run");
        return;
    }
    long n;
    double *d = rows_of(h5, "/section", 6, &n);
    long count[2] = {0, 0};
    int bad = 0;
    for (long i = 0; i < n; i++) {
        int m = d[i * 6] == 1 ? 0 : 1;
        double w = m == 0 ? 1 : 2.5, T = 2 * M_PI / w;
        bad += d[i * 6 + 1] != T / 4 + (double)count[m] * T;
        count[m]++;
    }
    check_true(count[0] == 7 && count[1] == 16 && bad == 0,
               "sweep drive_omega = [1, 2.5]: 7 and 16 records, at pi/(2 w) + k 2 pi/w (%ld, %ld; %d off)", count[0],
               count[1], bad);
    free(d);
    cl_scene_free(&sc);
}

int main(void)
{
    if (!mkdtemp(dir)) {
        return 1;
    }
    test_expr_vars();
    test_surface_parse();
    test_strobe_exact();
    test_strobe_sweep();
    test_on_surface();
    test_exact_period();
    test_start_on_surface();
    test_transient();
    test_no_missed_crossings();
    test_threads();
    test_independent();
    test_cvode();
    test_memory_flat();
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        printf("could not remove %s\n", dir);
    }
    return check_summary();
}
