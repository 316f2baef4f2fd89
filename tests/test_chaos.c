/* test_chaos.c - the chaos indicators (analysis/chaos.c) against their theory: the harmonic
 * oscillator (isochronous: MEGNO = 0, rotations keep SALI and GALI_2), the pendulum (a torus
 * with shear: MEGNO -> 2, FLI ~ log10 t, GALI_2 ~ t^-2), the spring pendulum's regular orbit
 * (MEGNO -> 2, SALI away from 0, GALI_k ~ t^-2(k-2)) and chaotic orbit (MEGNO ~ lambda t / 2,
 * megno_lambda and FLI against the Lyapunov analysis of the same run, SALI -> 0 like
 * exp(-lambda_1 t)), the identity SALI/sqrt 2 <= GALI_2 <= SALI, a sweep's swept column, and the
 * refusals. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[] = "/tmp/cl_test_chaos_XXXXXX";

struct table {
    double *d;
    long n;
    int ncol;
};

/* Run a scene; its dataset ds (ncol columns) into *t. */
static int run_read(const char *name, const char *text, const char *const *sets, int nsets, struct cl_run_result *r,
                    const char *ds, int ncol, struct table *t)
{
    struct cl_scene sc;
    char h5[600];
    size_t len = 0;
    memset(t, 0, sizeof *t);
    if (scene_run(dir, name, text, sets, nsets, &sc, r, 1, h5, sizeof h5) != 0) {
        check_true(0, "run %s", name);
        return -1;
    }
    cl_scene_free(&sc);
    t->d = (double *)dataset_bytes(h5, ds, &len);
    t->ncol = ncol;
    t->n = (long)(len / ((size_t)ncol * sizeof(double)));
    return t->d && t->n > 0 ? 0 : -1;
}

static double at(const struct table *t, long i, int c)
{
    return t->d[i * t->ncol + c];
}

/* Least-squares slope of y against x over the rows with x >= lo (columns cx, cy; log_x, log_y:
 * take logs first). */
static double slope(const struct table *t, int cx, int cy, double lo, int log_x, int log_y)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
    for (long i = 0; i < t->n; i++) {
        double x = at(t, i, cx), y = at(t, i, cy);
        if (x < lo) {
            continue;
        }
        x = log_x ? log(x) : x;
        y = log_y ? log(y) : y;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        m++;
    }
    return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

/* SALI/sqrt 2 <= GALI_2 <= SALI at every row (GALI_2 = sin phi = SALI max(|u1 + u2|, |u1 - u2|)/2,
 * analysis/chaos.c), to round-off relative to 1 (GALI_2 and SALI are computed independently:
 * QR and the two norms). */
static void check_gali2_sali(const struct table *t, int cs, int cg, const char *what)
{
    double worst = 0;
    for (long i = 0; i < t->n; i++) {
        double s = at(t, i, cs), g = at(t, i, cg);
        worst = check_max(worst, fmax(g - s, s / sqrt(2.0) - g));
    }
    check_le(worst, 1e-12, "%s: SALI/sqrt 2 <= GALI_2 <= SALI at all %ld rows (largest violation)", what, t->n);
}

/* x' = v, v' = -x: the flow is a rotation, so |v_i| stays 1 and the angle between them too:
 * (v.v')/|v|^2 = (v1 v2 - v2 v1)/|v|^2 = 0 exactly, MEGNO = 0 (an isochronous periodic orbit,
 * Cincotta & Simo's "stable periodic" value), FLI = 0, SALI = sqrt 2 and GALI_2 = 1 for the
 * orthonormal start, all to the integration error of the rotation (rtol 1e-10 over 160 periods). */
static void test_harmonic(void)
{
    const char *text = "system = ode\n[equations]\nx = v\nv = -x\n[initial]\nx = 1\nv = 0\n[time]\nend = 1000\n"
                       "[chaos]\nindicators = megno, fli, sali, gali\n";
    struct cl_run_result r;
    struct table t;
    if (run_read("harmonic", text, NULL, 0, &r, "/chaos", 5, &t) != 0) {
        free(t.d);
        return;
    }
    printf("harmonic oscillator, T = 1000: megno %.3g, megno_lambda %.3g, fli %.3g, sali %.17g, gali_2 %.17g\n",
           at(&t, 0, 0), at(&t, 0, 1), at(&t, 0, 2), at(&t, 0, 3), at(&t, 0, 4));
    check_abs(at(&t, 0, 0), 0.0, 1e-12, "harmonic oscillator: MEGNO <Y> = 0 (isochronous)");
    check_abs(at(&t, 0, 1), 0.0, 1e-12, "harmonic oscillator: megno_lambda = 0");
    check_abs(at(&t, 0, 2), 0.0, 1e-8, "harmonic oscillator: FLI = 0 (|v_i| = 1)");
    check_abs(at(&t, 0, 3), sqrt(2.0), 1e-8, "harmonic oscillator: SALI = sqrt 2 (the vectors stay orthogonal)");
    check_abs(at(&t, 0, 4), 1.0, 1e-8, "harmonic oscillator: GALI_2 = 1");
    check_true(cl_report_value(&r.report, "megno") == at(&t, 0, 0) && cl_report_value(&r.report, "gali") == at(&t, 0, 4), "the run result holds member 0's values");
    free(t.d);
}

/* The pendulum at phi(0) = 1 rad: every orbit is periodic, but the period depends on the energy
 * (shear), so a deviation grows linearly, |v| ~ c t. With |v|^2 = 1 + (ct)^2,
 * (v.v')/|v|^2 = c^2 t/(1 + c^2 t^2) and <Y>(T) = 2 - (2/T) int_0^T atan(cs)/(cs) ds
 * = 2 - (pi ln(cT) + O(1))/(cT) (Cincotta & Simo: -> 2 like ln t / t from below). c from the
 * FLI itself: c = 10^FLI / T. FLI grows like log10 t: FLI(T) - FLI(T/2) -> log10 2. With N = 1
 * degree of freedom and k = 2 vectors, GALI_2 ~ t^-2(k-N) = t^-2 (Skokos et al. 2007; here
 * exactly 1/(|v_1||v_2|) by Liouville). */
static void test_pendulum(void)
{
    const char *text = "system = pendulum\n[initial]\nphi = 1\n[time]\nend = 2000\n"
                       "[chaos]\nindicators = megno, fli, sali, gali\nseries = on\n";
    struct cl_run_result r;
    struct table t;
    if (run_read("pendulum", text, NULL, 0, &r, "/chaos_series", 5, &t) != 0) {
        free(t.d);
        return;
    }
    long half = t.n / 2 - 1; /* row j is t = j + 1 */
    double T = at(&t, t.n - 1, 0), y = at(&t, t.n - 1, 1), yh = at(&t, half, 1), fli = at(&t, t.n - 1, 2);
    double c = pow(10.0, fli) / T, bound = (M_PI * log(c * T) + 2.0) / (c * T);
    printf("pendulum phi(0) = 1: <Y>(%g) = %.6f, <Y>(%g) = %.6f, shear c = %.3f, bound %.4f; FLI %.4f, %.4f; "
           "megno_lambda %.2e\n", T / 2, yh, T, y, c, bound, at(&t, half, 2), fli, cl_report_value(&r.report, "megno_lambda"));
    check_true(at(&t, half, 0) == T / 2, "series row %ld is t = T/2", half);
    check_le(2.0 - y, bound, "pendulum: 2 - <Y>(T) within (pi ln(cT) + 2)/(cT)");
    check_true(y < 2.0 && 2.0 - y < 0.7 * (2.0 - yh), "pendulum: <Y> approaches 2 from below, ~ln t/t (%.4f, %.4f)",
               2.0 - yh, 2.0 - y);
    /* <Y> tends to a constant, so the slope megno_lambda is at most O(<Y>/T) = 2/T = 1e-3 (1.7e-5 measured) */
    check_abs(cl_report_value(&r.report, "megno_lambda"), 0.0, 1e-3, "pendulum: megno_lambda ~ 0");
    /* log10 2 + O(1/(cT)^2) (c = 3), and the max over time follows |v|'s oscillation along the orbit in steps:
     * 0.02 is 7 % of log10 2 (9e-5 measured) */
    check_abs(fli - at(&t, half, 2), log10(2.0), 0.02, "pendulum: FLI(T) - FLI(T/2) = log10 2 (linear growth)");
    /* FLI is a maximum over time (Froeschle et al.): never decreasing, though |v| itself oscillates
     * with the orbit (the steps of the series) */
    long drops = 0, flat = 0;
    for (long i = 1; i < t.n; i++) {
        drops += at(&t, i, 2) < at(&t, i - 1, 2);
        flat += at(&t, i, 2) == at(&t, i - 1, 2);
    }
    check_true(drops == 0 && flat > 0, "pendulum: FLI never decreases and is flat where |v| falls back (%ld of %ld rows)",
               flat, t.n);
    /* GALI_2 = 1/(|v_1||v_2|) exactly, |v| = sqrt(1 + (ct)^2) oscillating along the orbit: over t >= 100 the 1 bends
     * the slope by O(1/(ct)^2) = 1e-5, the oscillation by a few 1e-3 (-2.004 measured); 0.05 */
    check_abs(slope(&t, 0, 4, 100, 1, 1), -2.0, 0.05, "pendulum: GALI_2 ~ t^-2 (log-log slope over t >= 100)");
    check_gali2_sali(&t, 3, 4, "pendulum");
    free(t.d);
}

/* The spring pendulum's regular orbit gamma(0) = 1.4 (2 degrees of freedom, a 2-torus):
 * MEGNO -> 2 like ln t / t; SALI tends to a positive constant (Skokos 2001); GALI_k ~ const
 * for k <= N = 2 and ~ t^-2(k-N) for k > N: GALI_3 ~ t^-2, GALI_4 ~ t^-4 (Skokos, Bountis &
 * Antonopoulos 2007). The measured slopes are -2.00 and -4.00 over t >= 100; the tolerance 0.1
 * allows for the oscillation of the vectors on the torus over the fitted range. */
static void test_regular(void)
{
    static const char *base = "[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 2000\n"
                              "[chaos]\nindicators = megno, fli, sali, gali\nseries = on\n";
    for (int k = 3; k <= 4; k++) {
        char set[32];
        snprintf(set, sizeof set, "chaos.vectors=%d", k);
        const char *sets[] = {set};
        struct cl_run_result r;
        struct table t;
        if (run_read(k == 3 ? "regular3" : "regular4", base, sets, 1, &r, "/chaos_series", 5, &t) != 0) {
            free(t.d);
            return;
        }
        double smin = INFINITY, g = slope(&t, 0, 4, 100, 1, 1);
        for (long i = 0; i < t.n; i++) {
            smin = at(&t, i, 0) >= 100 ? fmin(smin, at(&t, i, 3)) : smin;
        }
        printf("gamma(0) = 1.4, T = 2000, k = %d: <Y> = %.5f, megno_lambda = %.2e, FLI = %.3f, min SALI over t >= 100 "
               "= %.3f, GALI_%d slope %.4f\n", k, cl_report_value(&r.report, "megno"), cl_report_value(&r.report, "megno_lambda"), cl_report_value(&r.report, "fli"), smin, k, g);
        check_abs(g, -2.0 * (k - 2), 0.1, "regular orbit: GALI_%d ~ t^-%d", k, 2 * (k - 2));
        if (k == 3) {
            /* pendulum bound with c ~ 10^FLI/T = 3: 0.015; measured 0.016 (two frequencies) */
            check_abs(cl_report_value(&r.report, "megno"), 2.0, 0.03, "regular orbit: MEGNO <Y>(2000) = 2 within ~ln(cT)/(cT)");
            /* as the pendulum's: at most 2/T = 1e-3 (2.5e-5 measured) */
            check_abs(cl_report_value(&r.report, "megno_lambda"), 0.0, 1e-3, "regular orbit: megno_lambda ~ 0");
            check_le(0.1, smin, "regular orbit: SALI stays away from 0 (min over t >= 100)");
            check_true(cl_report_value(&r.report, "fli") < 5, "regular orbit: FLI = %.3f grows only like log10 t", cl_report_value(&r.report, "fli"));
        }
        free(t.d);
    }
}

/* The chaotic orbit gamma(0) = 3.1 with lyapunov.exponents = 1 in the same run (its tangent
 * vector beside the two of the indicators, one trajectory for both). <Y> ~ lambda t / 2, so
 * 2 <Y>(T)/T -> lambda_1 (offset O(1/T)); megno_lambda = 2 x the slope of <Y> over [T/2, T]
 * measures the stretching of the second half, weighted towards its end: its statistical error
 * is about that of an exponent from T/2 (sqrt 2 x the reported error_1), so they agree within
 * 3 sqrt(1 + 2) error_1. FLI = max log10 |v| ~ lambda_1 t / ln 10. SALI ~ exp(-(lambda_1 -
 * lambda_2) t) with lambda_2 = 0 (2-dof Hamiltonian): below 1e-8 after 100 s, and its decay rate,
 * fitted where 1e-13 < SALI < 1e-2 (about 30 s of the finite-time exponent's fluctuations),
 * within a factor 2 of lambda_1. */
static void test_chaotic(void)
{
    const char *text = "[initial]\ngamma = 3.1\ntheta = pi\n[time]\nend = 2000\n[lyapunov]\nexponents = 1\n"
                       "[chaos]\nindicators = megno, fli, sali, gali\ntau = 0.5\nseries = on\n";
    struct cl_run_result r;
    struct table t;
    if (run_read("chaotic", text, NULL, 0, &r, "/chaos_series", 5, &t) != 0) {
        free(t.d);
        return;
    }
    double T = 2000, l1 = cl_report_value(&r.report, "lambda_1"), err = cl_report_value(&r.report, "lambda_err_1"), smax = 0;
    printf("gamma(0) = 3.1, T = 2000: lambda_1 = %.4f +- %.4f; <Y> = %.2f (2<Y>/T = %.4f), megno_lambda = %.4f, "
           "FLI ln10/T = %.4f, SALI %.2e, GALI_2 %.2e\n", l1, err, cl_report_value(&r.report, "megno"), 2 * cl_report_value(&r.report, "megno") / T, cl_report_value(&r.report, "megno_lambda"),
           cl_report_value(&r.report, "fli") * M_LN10 / T, cl_report_value(&r.report, "sali"), cl_report_value(&r.report, "gali"));
    check_le(fabs(2 * cl_report_value(&r.report, "megno") / T - l1), 2 * err + 10 / T, "chaotic: 2<Y>/T = lambda_1 within 2 error_1 + O(1/T)");
    check_le(fabs(cl_report_value(&r.report, "megno_lambda") - l1), 3 * sqrt(3.0) * err, "chaotic: megno_lambda = lambda_1 within 3 sqrt 3 error_1");
    check_le(fabs(cl_report_value(&r.report, "fli") * M_LN10 / T - l1), 2 * err + 10 / T, "chaotic: FLI ln 10 / T = lambda_1");
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
    for (long i = 0; i < t.n; i++) {
        double ti = at(&t, i, 0), s = at(&t, i, 3);
        smax = ti >= 100 ? fmax(smax, s) : smax;
        if (s < 1e-2 && s > 1e-13 && ti < 200) {
            sx += ti;
            sy += log(s);
            sxx += ti * ti;
            sxy += ti * log(s);
            m++;
        }
    }
    double rate = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
    printf("chaotic: SALI decay rate %.3f 1/s from %g points; max SALI over t >= 100 = %.2e\n", rate, m, smax);
    /* SALI ~ e^(-(lambda_1 - lambda_2) t) = e^(-65) at 100 s: far below 1e-8, which only asks that it fell to
     * the rounding of the aligned vectors and stayed there */
    check_le(smax, 1e-8, "chaotic: SALI < 1e-8 for t >= 100 s");
    check_true(rate > 0.5 * l1 && rate < 2 * l1, "chaotic: SALI ~ exp(-lambda_1 t) (rate %.3f, lambda_1 %.3f)", rate, l1);
    check_gali2_sali(&t, 3, 4, "chaotic");
    free(t.d);
}

/* A sweep: /chaos starts with the swept key's column, one row per member in member order. */
static void test_sweep(void)
{
    const char *text = "[initial]\ngamma = [1.4, 3.1]\ntheta = pi\n[time]\nend = 300\n[chaos]\nindicators = megno, sali\n";
    struct cl_run_result r;
    struct table t;
    if (run_read("sweep", text, NULL, 0, &r, "/chaos", 4, &t) != 0) {
        free(t.d);
        return;
    }
    check_true(t.n == 2 && at(&t, 0, 0) == 1.4 && at(&t, 1, 0) == 3.1, "sweep: 2 rows, gamma first (%g, %g)", at(&t, 0, 0),
               t.n > 1 ? at(&t, 1, 0) : NAN);
    check_true(t.n == 2 && fabs(at(&t, 0, 1) - 2) < 0.3 && at(&t, 1, 1) > 30,
               "sweep: MEGNO %.3f (regular) and %.1f (chaotic)", at(&t, 0, 1), t.n > 1 ? at(&t, 1, 1) : NAN);
    check_true(t.n == 2 && at(&t, 0, 3) > 0.01 && at(&t, 1, 3) < 1e-8, "sweep: SALI %.2e (regular), %.2e (chaotic)",
               at(&t, 0, 3), t.n > 1 ? at(&t, 1, 3) : NAN);
    free(t.d);
    /* members on two threads: the same bytes (each member's integration is independent) */
    struct cl_scene sc;
    char h1[600], h2[600];
    const char *sets[] = {"chaos.series=on"};
    if (scene_run(dir, "sweep_t", text, sets, 1, &sc, &r, 1, h1, sizeof h1) == 0) {
        cl_scene_free(&sc);
        if (scene_run(dir, "sweep_t", text, sets, 1, &sc, &r, 2, h2, sizeof h2) == 0) {
            cl_scene_free(&sc);
            for (int i = 0; i < 2; i++) {
                const char *ds = i ? "/chaos_series" : "/chaos";
                size_t l1 = 0, l2 = 0;
                char *x = dataset_bytes(h1, ds, &l1), *y = dataset_bytes(h2, ds, &l2);
                check_true(x && y && l1 == l2 && l1 > 0 && memcmp(x, y, l1) == 0, "sweep: %s identical on 1 and 2 threads "
                           "(%zu bytes)", ds, l1);
                free(x);
                free(y);
            }
        }
    }
}

/* What cannot be: the message names the key and says why. */
static void test_refusals(void)
{
    static const struct {
        const char *text, *want;
    } bad[] = {
        {"[time]\nend = 10\n[chaos]\nindicators = megno, lyap\n", "chaos.indicators: 'lyap' is not a chaos indicator"},
        {"[time]\nend = 10\n[chaos]\nindicators = sali\nvectors = 1\n", "SALI and GALI need chaos.vectors >= 2"},
        {"[time]\nend = 10\n[chaos]\nindicators = gali\nvectors = 4\n[lyapunov]\nexponents = 1\n",
         "exceeds the state dimension 4"},
        {"[time]\nend = 10\n[chaos]\nindicators = fli\n[lyapunov]\nexponents = 1\nmethod = two_trajectory\n",
         "cannot be combined with lyapunov.method = two_trajectory"},
        {"[time]\nend = 10\n[integrator]\nmethod = leapfrog\ndt = 0.01\n[chaos]\nindicators = megno\n",
         "megno cannot be integrated by the symplectic method"},
        {"[time]\nend = 10\n[chaos]\nindicators = megno\ntau = 5\n", "chaos.tau = 5 gives 2 rescalings"},
        {"[time]\nend = 10\n[integrator]\nmethod = verner65\nrelaxation = on\n[chaos]\nindicators = fli\n",
         "chaos.indicators cannot be combined with relaxation"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct cl_scene sc;
        struct cl_error e = {CL_OK, ""};
        int ok = cl_scene_load_text(&sc, "t.ini", bad[i].text, strlen(bad[i].text), NULL, 0, &e) != CL_OK &&
                 strstr(e.msg, bad[i].want) != NULL;
        check_true(ok, "refused: %s (%s)", bad[i].want, e.msg);
        if (e.code == CL_OK) {
            cl_scene_free(&sc);
        }
    }
    /* the symplectic method is fine without megno: FLI, SALI and GALI need the tangent vectors only */
    const char *sprk = "[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 100\n[integrator]\nmethod = mclachlan4\n"
                       "dt = 0.005\n[chaos]\nindicators = fli, sali\n";
    struct cl_run_result r;
    struct table t;
    if (run_read("sprk", sprk, NULL, 0, &r, "/chaos", 2, &t) == 0) {
        check_true(at(&t, 0, 1) > 0.01 && at(&t, 0, 0) > 0 && at(&t, 0, 0) < 4, "SPRK: FLI %.3f, SALI %.3f on the regular orbit",
                   at(&t, 0, 0), at(&t, 0, 1));
    }
    free(t.d);
}

int main(void)
{
    char cache[sizeof dir + 8];
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    snprintf(cache, sizeof cache, "%s/cache", dir);
    setenv("XDG_CACHE_HOME", cache, 1);
    test_harmonic();
    test_pendulum();
    test_regular();
    test_chaotic();
    test_sweep();
    test_refusals();
    char cmd[sizeof dir + 16];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        printf("cannot remove %s\n", dir);
    }
    return check_summary();
}
