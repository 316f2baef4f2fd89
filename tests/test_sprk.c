/* test_sprk.c - the symplectic partitioned Runge-Kutta methods (SPRKStep, integrator_arkode_sprk.c).
 *  - every ARKODE_SPRK_* table reaches its nominal order (observed order from fixed steps h, h/2:
 *    log2(e(h)/e(h/2)), within 0.2) on the harmonic oscillator x'' = -w^2 x (exact solution; a
 *    separable system defined here) and on the spring pendulum against vern98 at rtol 1e-13;
 *  - leapfrog's energy error stays bounded (dt = 0.01, IC [1.82, 0, pi, 0]: the largest |dE/E0|
 *    over 0-1000 s is less than twice that over 0-100 s) while Heun's, same dt, grows by more;
 *  - the separability declarations (damping breaks it; the thesis IVP is not separable);
 *  - a section run with leapfrog finds its crossings on the surface;
 *  - tangent vectors split like the state: the exponents sum to 0 (a symplectic map preserves
 *    volume) and lambda_1 agrees with the two-trajectory method on the same map;
 *  - compensated sums change the result by round-off only. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "model_default.h"
#include "runscene.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

/* ===== the harmonic oscillator x'' = -w^2 x, w = 1.385, as a separable system ===== */
#define HO_W 1.385
static const char *const ho_names[] = {"x", "v"};
static const char *const ho_units[] = {"m", "m/s"};
static const double ho_initial[] = {0.9, 0.4};
static const struct cl_param ho_params[] = {{NULL, 0, NULL, CL_ANY, NULL}};
static const int ho_rate_of[] = {1, -1};
static int ho_rhs(double t, const double *y, double *dydt, const double *p, const void *ctx)
{
    (void)t, (void)p, (void)ctx;
    dydt[0] = y[1];
    dydt[1] = -HO_W * HO_W * y[0];
    return 0;
}
static void ho_exact(double t, double *y, const double *p, const void *ctx)
{
    (void)p, (void)ctx;
    y[0] = ho_initial[0] * cos(HO_W * t) + ho_initial[1] / HO_W * sin(HO_W * t);
    y[1] = -ho_initial[0] * HO_W * sin(HO_W * t) + ho_initial[1] * cos(HO_W * t);
}
static const struct cl_system ho = {
    .name = "harmonic", .doc = "x'' = -w^2 x", .dim = 2, .state_names = ho_names, .state_units = ho_units,
    .initial = ho_initial, .params = ho_params, .time_name = "t", .rhs = ho_rhs, .exact = ho_exact,
    .rate_of = ho_rate_of, .separable = 1,
};

/* Checkpoints: errors are the largest over K equally spaced times up to t1 (one time could sit
 * where the error's oscillation passes through 0 and fake a high order). */
#define K 8

/* Max-norm error of meth with nsteps fixed steps over [0, t1] (a multiple of K) at the K
 * checkpoints t1 k / K against want[k][] (k = 1 .. K). */
static double run_error(struct cl_model *m, const struct cl_method *meth, double t1, int nsteps, const double *y0,
                        double want[][CL_MAX_DIM])
{
    struct cl_integrator_opts o = {.dt = t1 / nsteps, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    double y[CL_MAX_NEQ], err = 0;
    memcpy(y, y0, (size_t)m->sys->dim * sizeof *y);
    for (int k = 1; k <= K; k++) {
        if (cl_run_integrate(m, meth, &o, t1 * (k - 1) / K, y, t1 * k / K, y, NULL, &e) != CL_OK) {
            printf("  %s N=%d: %s\n", meth->name, nsteps, e.msg);
            return NAN;
        }
        for (int i = 0; i < m->sys->dim; i++) {
            err = fmax(err, fabs(y[i] - want[k][i]));
        }
    }
    return err;
}

/* Halve the step from N = K until the error falls below floor_; the order of the last pair with
 * both errors in [floor_, 1e-2], the most asymptotic pair still clear of round-off. */
static double observed_order(struct cl_model *m, const struct cl_method *meth, double t1, const double *y0,
                             double want[][CL_MAX_DIM], double floor_, double *err_lo, int *n_lo)
{
    double prev = NAN, order = NAN;
    for (int n = K; n <= 1 << 16; n *= 2) {
        double err = run_error(m, meth, t1, n, y0, want);
        if (!isfinite(err)) {
            return NAN;
        }
        if (isfinite(prev) && prev <= 1e-2 && err >= floor_) {
            order = log2(prev / err);
            *err_lo = err;
            *n_lo = n;
        }
        if (err < floor_) {
            break;
        }
        prev = err;
    }
    return order;
}

static void test_orders(void)
{
    struct cl_model ho_m = {.sys = &ho, .neq = 2};
    double ho_want[K + 1][CL_MAX_DIM];
    for (int k = 1; k <= K; k++) {
        ho_exact(10.0 * k / K, ho_want[k], NULL, NULL);
    }

    struct cl_model sp;
    model_default(&sp);
    const double sp_y0[4] = {1.4, 0.0, M_PI, 0.0}, T = 2.0;
    double sp_ref[K + 1][CL_MAX_DIM];
    struct cl_integrator_opts ro = {.rtol = 1e-13, .atol = 1e-13, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    memcpy(sp_ref[0], sp_y0, sizeof sp_y0);
    for (int k = 1; k <= K; k++) {
        if (cl_run_integrate(&sp, cl_registry_method("vern98"), &ro, T * (k - 1) / K, sp_ref[k - 1], T * k / K,
                             sp_ref[k], NULL, &e) != CL_OK) {
            check_true(0, "vern98 reference: %s", e.msg);
            return;
        }
    }
    int n = 0;
    for (const struct cl_method *meth = cl_methods; meth->name; meth++) {
        if (!cl_method_can(meth, CL_CAP_SYMPLECTIC)) {
            continue;
        }
        n++;
        double elo = NAN;
        int nlo = 0;
        double q = observed_order(&ho_m, meth, 10.0, ho_initial, ho_want, 1e-12, &elo, &nlo);
        /* as test_integrators: the fitted order is q + O(h) from the next error term; 0.2 tells q from q - 1 */
        check_abs(q, meth->q, 0.2, "%s observed order on the harmonic oscillator (t = 10, N = %d, error %.2g)",
                  meth->name, nlo, elo);
        q = observed_order(&sp, meth, T, sp_y0, sp_ref, 2e-12, &elo, &nlo);
        if (meth->q < 10) {
            check_abs(q, meth->q, 0.2, "%s observed order on the spring pendulum against vern98 1e-13 (t = 2, N = %d, "
                      "error %.2g)", meth->name, nlo, elo);
        } else {
            /* Order 10's error falls from pre-asymptotic (1e-6 at N = 8, 1e-9 at N = 16) to the
             * reference's own (~1e-13 at N = 32) within one halving: only "at least q" is
             * measurable here; the harmonic oscillator above resolves the order itself. */
            check_true(q >= meth->q - 0.2, "%s observed order %.3g >= %d - 0.2 on the spring pendulum against vern98 "
                       "1e-13 (t = 2, N = %d, error %.2g; pre-asymptotic before the reference's floor)",
                       meth->name, q, meth->q, nlo, elo);
        }
    }
    check_true(n == 12, "12 SPRK tables in the method table (%d)", n);
    const char *alias[][2] = {{"leapfrog", "ARKODE_SPRK_LEAPFROG_2_2"}, {"mclachlan4", "ARKODE_SPRK_MCLACHLAN_4_4"},
                              {"yoshida6", "ARKODE_SPRK_YOSHIDA_6_8"}, {"suzuki8", "ARKODE_SPRK_SUZUKI_UMENO_8_16"},
                              {"sofroniou10", "ARKODE_SPRK_SOFRONIOU_10_36"}};
    for (size_t i = 0; i < sizeof alias / sizeof alias[0]; i++) {
        const struct cl_method *mm = cl_registry_method(alias[i][0]);
        check_true(mm && strcmp(mm->name, alias[i][1]) == 0, "alias %s is %s", alias[i][0], alias[i][1]);
    }
}

/* Largest |E - E0| / |E0| at outputs every 0.1 s up to t1a and up to t1b. */
static void energy_growth(const char *method, double *worst_a, double t1a, double *worst_b, double t1b)
{
    struct cl_model m;
    model_default(&m);
    const struct cl_method *meth = cl_registry_method(method);
    const struct cl_engine *eng = meth->engine;
    struct cl_integrator_opts o = {.dt = 0.01, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    double y[4] = {1.82, 0.0, M_PI, 0.0}, t = 0;
    double e0 = cl_model_energy(&m, y);
    void *s = eng->create(&m, meth, &o, 0.0, y, &e);
    *worst_a = *worst_b = NAN;
    if (!s) {
        check_true(0, "%s: %s", method, e.msg);
        return;
    }
    double worst = 0;
    for (long k = 1; k <= (long)(t1b * 10 + 0.5); k++) {
        if (eng->advance(s, 0.1 * (double)k, &t, y, &e) != CL_OK) {
            check_true(0, "%s at t = %g: %s", method, t, e.msg);
            break;
        }
        worst = fmax(worst, fabs(cl_model_energy(&m, y) - e0) / fabs(e0));
        if (k == (long)(t1a * 10 + 0.5)) {
            *worst_a = worst;
        }
    }
    *worst_b = worst;
    eng->free(s);
}

static void test_energy(void)
{
    double l100, l1000, h100, h1000;
    energy_growth("leapfrog", &l100, 100, &l1000, 1000);
    energy_growth("heun", &h100, 100, &h1000, 1000);
    printf("  leapfrog dt = 0.01: max |dE/E0| %.3g over 0-100 s, %.3g over 0-1000 s (ratio %.3g)\n", l100, l1000,
           l1000 / l100);
    printf("  heun     dt = 0.01: max |dE/E0| %.3g over 0-100 s, %.3g over 0-1000 s (ratio %.3g)\n", h100, h1000,
           h1000 / h100);
    check_le(l1000 / l100, 2.0, "leapfrog's energy error over 0-1000 s is below twice that over 0-100 s (bounded)");
    check_true(h1000 / h100 > l1000 / l100 && h1000 / h100 > 2.0,
               "Heun's energy error grows by more (ratio %.3g against leapfrog's %.3g)", h1000 / h100, l1000 / l100);
}

static void test_separable(void)
{
    char why[512];
    struct cl_model m = {0};
    m.sys = cl_registry_system("spring_pendulum");
    check_true(cl_model_separable(&m, why, sizeof why) == 1, "the spring pendulum is separable");
    for (int i = 0; m.sys->effects[i].name; i++) {
        m.n_active = 1;
        m.active[0] = &m.sys->effects[i];
        int sep = cl_model_separable(&m, why, sizeof why);
        int want = strcmp(m.sys->effects[i].name, "damping") != 0;
        check_true(sep == want, "spring pendulum with effects.%s: separable = %d (%s)", m.sys->effects[i].name, sep,
                   sep ? "" : why);
    }
    m.n_active = 0;
    m.sys = cl_registry_system("pendulum");
    check_true(cl_model_separable(&m, why, sizeof why) == 1, "the simple pendulum is separable");
    m.sys = cl_registry_system("thesis_ivp");
    check_true(cl_model_separable(&m, why, sizeof why) == 0 && strstr(why, "thesis_ivp"),
               "the thesis IVP is not separable: %s", why);
    /* the split of a tangent-mode state: positions take their rates from their own block */
    m.sys = cl_registry_system("spring_pendulum");
    m.ntan = 2;
    m.neq = 12;
    int src[CL_MAX_NEQ];
    static const int want[12] = {1, -1, 3, -1, 5, -1, 7, -1, 9, -1, 11, -1};
    int ok = cl_model_split(&m, src) == 0;
    for (int r = 0; ok && r < 12; r++) {
        ok = src[r] == want[r];
    }
    check_true(ok, "the split of the state with 2 tangent vectors: each block's positions from its velocities");
    m.ntan = 0;
    m.neq = 5;
    m.with_work = 1;
    check_true(cl_model_split(&m, src) != 0, "no split with the work W integrated");
}

static void test_section(const char *dir)
{
    const char *text = "system = spring_pendulum\n[initial]\ngamma = 1.4\ntheta = pi\n[integrator]\nmethod = leapfrog\n"
                       "dt = 0.005\n[time]\nend = 300\n[section]\nsurface = gamma = 0\ndirection = up\n";
    const char *ref_set[] = {"integrator.method=vern98", "integrator.dt=0"};
    struct cl_scene sc, sr;
    struct cl_run_result r, rr;
    char h5[512], hr[512];
    if (scene_run(dir, "sprk_section", text, NULL, 0, &sc, &r, 1, h5, sizeof h5) != 0 ||
        scene_run(dir, "sprk_section_ref", text, ref_set, 2, &sr, &rr, 1, hr, sizeof hr) != 0) {
        check_true(0, "section runs");
        return;
    }
    printf("  leapfrog dt = 0.005, gamma(0) = 1.4, 300 s: %ld crossings of gamma = 0 (vern98: %ld), max |s(x*)| %.2g\n",
           (long)cl_report_value(&r.report, "section_rows"), (long)cl_report_value(&rr.report, "section_rows"), cl_report_value(&r.report, "max_residual"));
    check_true((long)cl_report_value(&r.report, "section_rows") > 10, "leapfrog finds section crossings (%ld)", (long)cl_report_value(&r.report, "section_rows"));
    /* the Henon step lands on s = 0 to its rounding (1.7e-21 measured); without it a crossing keeps the
     * root finder's residual, about its time tolerance (~100 eps t = 7e-12 s at t = 300 s) times |ds/dt| ~ 1/s:
     * 1e-12 lies between */
    check_le(cl_report_value(&r.report, "max_residual"), 1e-12, "leapfrog's crossings lie on the surface after refinement");
    check_true(labs((long)cl_report_value(&r.report, "section_rows") - (long)cl_report_value(&rr.report, "section_rows")) <= 1, "leapfrog finds the crossings vern98 finds (%ld, %ld)",
               (long)cl_report_value(&r.report, "section_rows"), (long)cl_report_value(&rr.report, "section_rows"));
    cl_scene_free(&sc);
    cl_scene_free(&sr);
}

static void test_lyapunov(const char *dir)
{
    const char *text = "system = spring_pendulum\n[initial]\ngamma = 3.1\ntheta = pi\n[integrator]\n"
                       "method = mclachlan4\ndt = 0.005\n[time]\nend = 300\n[lyapunov]\nexponents = 4\n";
    const char *twin_set[] = {"lyapunov.method=two_trajectory", "lyapunov.exponents=1"};
    struct cl_scene sc, st;
    struct cl_run_result r, rt;
    char h5[512], ht[512];
    if (scene_run(dir, "sprk_lyap", text, NULL, 0, &sc, &r, 1, h5, sizeof h5) != 0 ||
        scene_run(dir, "sprk_lyap_twin", text, twin_set, 2, &st, &rt, 1, ht, sizeof ht) != 0) {
        check_true(0, "Lyapunov runs");
        return;
    }
    double sum = cl_report_value(&r.report, "lambda_1") + cl_report_value(&r.report, "lambda_2") + cl_report_value(&r.report, "lambda_3") + cl_report_value(&r.report, "lambda_4");
    printf("  mclachlan4 dt = 0.005, gamma(0) = 3.1, 300 s: tangent lambda_1 %.6f, two-trajectory %.6f, sum of the 4 "
           "exponents %.2g 1/s\n", cl_report_value(&r.report, "lambda_1"), cl_report_value(&rt.report, "lambda_1"), sum);
    /* sum = mean log det of the step map's Jacobian = 0 for a symplectic map; per interval the QR's
     * rounding, ~4 eps = 1e-15: 1e-12 is a thousand times that */
    check_le(fabs(sum), 1e-12, "mclachlan4 tangent exponents sum to 0 (the symplectic map preserves volume)");
    /* docs/lyapunov.md: lambda_1 = 0.65 .. 0.68 1/s on this orbit; at T = 300 the estimate's error is ~0.05, so
     * 0.3 asks only for clearly positive */
    check_true(cl_report_value(&r.report, "lambda_1") > 0.3, "a positive lambda_1 on the chaotic orbit gamma(0) = 3.1 (%g)", cl_report_value(&r.report, "lambda_1"));
    /* Fixed steps: both follow the same trajectory and differ only by the two-trajectory method's finite
     * separation, O(delta0 e^(lambda tau)) = O(1e-8) per interval times the curvature of f (4e-7 measured);
     * 1e-5 leaves a factor 25 (another trajectory would differ by ~0.01, docs/lyapunov.md). */
    check_abs(cl_report_value(&r.report, "lambda_1"), cl_report_value(&rt.report, "lambda_1"), 1e-5, "mclachlan4 tangent lambda_1 against the two-trajectory method");
    cl_scene_free(&sc);
    cl_scene_free(&st);
}

static void test_compensated(void)
{
    struct cl_model m = {.sys = &ho, .neq = 2};
    const struct cl_method *meth = cl_registry_method("yoshida6");
    double y1[2], y2[2], want[2];
    ho_exact(50.0, want, NULL, NULL);
    struct cl_integrator_opts o = {.dt = 1e-3, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    int ok = cl_run_integrate(&m, meth, &o, 0.0, ho_initial, 50.0, y1, NULL, &e) == CL_OK;
    o.compensated = 1;
    ok = ok && cl_run_integrate(&m, meth, &o, 0.0, ho_initial, 50.0, y2, NULL, &e) == CL_OK;
    check_true(ok, "yoshida6 with and without compensated sums (%s)", e.msg);
    double d1 = fmax(fabs(y1[0] - want[0]), fabs(y1[1] - want[1]));
    double d2 = fmax(fabs(y2[0] - want[0]), fabs(y2[1] - want[1]));
    printf("  yoshida6 dt = 1e-3, 50000 steps: error %.3g plain, %.3g compensated\n", d1, d2);
    /* yoshida6's truncation error, dt^6 T = 5e-17, is below rounding: plain sums round N = 5e4 times, up to
     * N eps = 1.1e-11 (4.6e-11 measured: several roundings a step); compensated ones leave the increments' own
     * rounding, ~eps T |f| = 1e-14 (4.9e-15 measured) */
    check_le(d2, 1e-13, "compensated sums: the error stays at round-off level");
    check_le(fabs(y1[0] - y2[0]), 1e-10, "compensated sums change x by round-off only (10 N eps)");
}

int main(void)
{
    char dir[] = "/tmp/cl_test_sprk_XXXXXX";
    if (!mkdtemp(dir)) {
        return 1;
    }
    test_orders();
    test_energy();
    test_separable();
    test_section(dir);
    test_lyapunov(dir);
    test_compensated();
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) {
        printf("cannot remove %s\n", dir);
    }
    return check_summary();
}
