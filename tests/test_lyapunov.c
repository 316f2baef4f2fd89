/* test_lyapunov.c - Lyapunov exponents from the tangent-linear system: Hamiltonian pairing,
 * the damped trace sum rule, ln T / T convergence on a regular orbit, agreement with the
 * thesis's two-trajectory method, bit-identical sweeps for 1 and 2 threads, random bases,
 * the stopping rule. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdlib.h>
#include <string.h>

static char dir[] = "/tmp/cl_test_lyapunov_XXXXXX";

static int run_text(const char *name, const char *text, const char *const *sets, int nsets, struct cl_scene *sc,
                    struct cl_run_result *r, int threads, char *h5, size_t h5len)
{
    return scene_run(dir, name, text, sets, nsets, sc, r, threads, h5, h5len);
}

static const char *chaotic = "[initial]\ngamma = 3.1\ntheta = pi\n[time]\nend = 1000\n[lyapunov]\nexponents = 4\n";

static void test_hamiltonian(void)
{
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("ham", chaotic, NULL, 0, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "hamiltonian run");
        return;
    }
    double l[4], e[4];
    for (int i = 0; i < 4; i++) {
        char name[24];
        snprintf(name, sizeof name, "lambda_%d", i + 1);
        l[i] = cl_report_value(&r.report, name);
        snprintf(name, sizeof name, "lambda_err_%d", i + 1);
        e[i] = cl_report_value(&r.report, name);
    }
    printf("gamma(0) = 3.1, T = 1000: lambda = %.5f %.5f %.5f %.5f, errors %.1e %.1e %.1e %.1e\n", l[0], l[1], l[2],
           l[3], e[0], e[1], e[2], e[3]);
    check_true(l[0] > 0.3 && l[0] > 5 * e[0], "chaotic orbit: lambda_1 = %.4f clearly positive (error %.1e)", l[0], e[0]);
    check_le(fabs(l[0] + l[3]), e[0] + e[3], "Hamiltonian pairing |lambda_1 + lambda_4| within the reported errors");
    check_le(fabs(l[1] + l[2]), e[1] + e[2], "Hamiltonian pairing |lambda_2 + lambda_3| within the reported errors");
    check_le(fmin(fabs(l[1]), fabs(l[2])), fmax(e[1], e[2]), "one exponent is zero (the flow direction) within its error");
    /* the tangent flow's integration error at rtol 1e-10 over 1000 s: 3e-12 with the default (Soderlind)
     * controller, 6e-13 with ERKStep's own; a wrong Jacobian gives ~0.1 */
    check_le(fabs(l[0] + l[1] + l[2] + l[3]), 1e-11, "sum of exponents = 0 to the integration error (trace J = 0)");
    cl_scene_free(&sc);
}

static void test_damped_sum(void)
{
    const double c1 = 0.1, c2 = 0.05, m1 = 2, m2 = 2.385, r1 = 1, r2 = 0.8;
    char text[512];
    snprintf(text, sizeof text,
             "[parameters]\nm2 = %g\nr2 = %g\n[initial]\ngamma = 3.1\ntheta = pi\n[effects]\ndamping = on\nc1 = %g\nc2 = %g\n"
             "[time]\nend = 1000\n[lyapunov]\nexponents = 4\n", m2, r2, c1, c2);
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("damp", text, NULL, 0, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "damped run");
        return;
    }
    double sum = cl_report_value(&r.report, "lambda_1") + cl_report_value(&r.report, "lambda_2") + cl_report_value(&r.report, "lambda_3") + cl_report_value(&r.report, "lambda_4");
    double want = -(c1 / (m1 * r1 * r1) + c2 / (m2 * r2 * r2));
    /* the sum is exactly the time mean of trace J, a constant here: what is left is the integration error of
     * the tangent vectors' volume, ~rtol over T (3e-11 relative measured, the undamped sum 6e-13); 1e-6 */
    check_rel(sum, want, 1e-6, "damping: sum of exponents = trace J = -(c1/(m1 r1^2) + c2/(m2 r2^2)), T = 1000");
    cl_scene_free(&sc);
    /* With a transient the sum rule still holds exactly (Liouville: the volume of the tangent
     * parallelepiped grows like exp(trace J t), trace J constant here), but only over the counted
     * time T - transient: an estimate divided by the whole T would come out at half of it. */
    const char *sets[] = {"time.transient=50%"};
    if (run_text("damp_tr", text, sets, 1, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "damped run with transient");
        return;
    }
    sum = cl_report_value(&r.report, "lambda_1") + cl_report_value(&r.report, "lambda_2") + cl_report_value(&r.report, "lambda_3") + cl_report_value(&r.report, "lambda_4");
    check_rel(sum, want, 1e-6, "damping, transient 50 %%: sum of exponents = trace J over the counted time");
    /* the counted time is a difference of two stop times, each reached to the rounding of t (~1e-13 at 1000 s) */
    check_rel(cl_report_value(&r.report, "lyap_time"), 500, 1e-12, "counted time = T - transient = 500 s");
    cl_scene_free(&sc);
}

/* The error estimate, recomputed from /lyapunov_history by its definition (lyapunov.c and the
 * /lyapunov error_estimate attribute): max of the standard error of the mean of B = 10 equal-time
 * block exponents and the drift |lambda(T) - lambda(T/2)|. On a regular orbit lambda(T) =
 * (ln T + c)/T, so the drift, (ln T + c - 2 ln 2)/T, is most of the bias that the block
 * fluctuations miss: the estimate must be at least the drift. S(t) = lambda(t) t rebuilt from
 * the file: a few ulps, 1e-9 relative. */
static void check_error_estimate(const char *h5, double T, double lambda, double err)
{
    size_t len = 0;
    double *h = (double *)dataset_bytes(h5, "/lyapunov_history", &len);
    long n = (long)(len / (2 * sizeof *h)), ih = -1;
    if (!check_true(n == (long)T, "history: %ld rows (want T/tau = %g)", n, T)) {
        free(h);
        return;
    }
    for (long j = 0; j < n && h[2 * j] <= T / 2; j++) {
        ih = j;
    }
    double drift = fabs(h[2 * (n - 1) + 1] - h[2 * ih + 1]), sum = 0, sum2 = 0, pt = 0, pS = 0;
    const int B = 10;
    for (int b = 1; b <= B; b++) {
        long j = (long)(T * b / B) - 1; /* row j is t = j + 1 */
        double bt = h[2 * j], bS = h[2 * j + 1] * bt, x = (bS - pS) / (bt - pt);
        sum += x;
        sum2 += x * x;
        pt = bt;
        pS = bS;
    }
    double mean = sum / B, se = sqrt(fmax(sum2 - B * mean * mean, 0) / (B - 1) / B);
    printf("T = %g: lambda_1 = %.3e, error %.3e; from the history: block standard error %.3e, drift %.3e\n", T, lambda,
           err, se, drift);
    /* recomputed here from the 17-digit history: only the rounding of the two sums of squares differs */
    check_rel(err, fmax(se, drift), 1e-9, "error estimate = max(block standard error, |lambda(T) - lambda(T/2)|)");
    check_true(err >= drift && drift > 0, "on a regular orbit the error covers the drift of the ln T / T convergence");
    free(h);
}

/* On a regular (quasi-periodic) orbit tangent vectors grow linearly, so lambda_1(T) = (ln T + c)/T. */
static void test_regular(void)
{
    double T[3] = {100, 1000, 10000}, lam[3], a[3];
    for (int i = 0; i < 3; i++) {
        char set[64];
        snprintf(set, sizeof set, "time.end=%g", T[i]);
        const char *sets[] = {set, "lyapunov.exponents=1", "initial.gamma=1.4"};
        struct cl_scene sc;
        struct cl_run_result r;
        char h5[600];
        if (run_text("regular", chaotic, sets, 3, &sc, &r, 1, h5, sizeof h5) != 0) {
            check_true(0, "regular run");
            return;
        }
        lam[i] = cl_report_value(&r.report, "lambda_1");
        a[i] = lam[i] * T[i] / log(T[i]);
        if (i == 2) {
            check_error_estimate(h5, T[i], cl_report_value(&r.report, "lambda_1"), cl_report_value(&r.report, "lambda_err_1"));
        }
        cl_scene_free(&sc);
    }
    /* least-squares slope of log lambda against log(ln T / T) */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < 3; i++) {
        double x = log(log(T[i]) / T[i]), y = log(lam[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
    printf("gamma(0) = 1.4: lambda_1(T) = %.3e, %.3e, %.3e for T = 1e2, 1e3, 1e4; lambda T / ln T = %.3f, %.3f, %.3f\n",
           lam[0], lam[1], lam[2], a[0], a[1], a[2]);
    /* lambda_1(T) = (ln T + c)/T: against ln T / T the slope is 1 + O(c / ln T), c of order 1 (docs/lyapunov.md:
     * lambda T / ln T = 0.90 .. 1.07), so 0.1 (0.993 measured) */
    check_abs(slope, 1.0, 0.1, "regular orbit: lambda_1 falls like ln T / T (log-log slope over T = 1e2..1e4)");
    check_true(lam[0] > lam[1] && lam[1] > lam[2] && lam[2] > 0, "and decreases towards 0");
}

static void test_two_methods(void)
{
    const char *s1[] = {"time.end=3000", "lyapunov.exponents=1", "lyapunov.tau=0.5"};
    const char *s2[] = {"time.end=3000", "lyapunov.exponents=1", "lyapunov.tau=0.5", "lyapunov.method=two_trajectory"};
    struct cl_scene a, b;
    struct cl_run_result ra, rb;
    char h1[600], h2[600];
    if (run_text("tan", chaotic, s1, 3, &a, &ra, 1, h1, sizeof h1) != 0 ||
        run_text("twin", chaotic, s2, 4, &b, &rb, 1, h2, sizeof h2) != 0) {
        check_true(0, "two-method runs");
        return;
    }
    printf("T = 3000, tau = 0.5: tangent %.4f +- %.1e, two-trajectory %.4f +- %.1e\n", cl_report_value(&ra.report, "lambda_1"), cl_report_value(&ra.report, "lambda_err_1"),
           cl_report_value(&rb.report, "lambda_1"), cl_report_value(&rb.report, "lambda_err_1"));
    check_le(fabs(cl_report_value(&ra.report, "lambda_1") - cl_report_value(&rb.report, "lambda_1")), cl_report_value(&ra.report, "lambda_err_1") + cl_report_value(&rb.report, "lambda_err_1"),
             "tangent-linear and two-trajectory MLE agree within their combined errors");
    cl_scene_free(&a);
    cl_scene_free(&b);
}

/* The same with damping and a drive (the twin trajectory must feel the effects too): on this
 * driven damped orbit both methods estimate the same lambda_1, within their combined errors. */
static void test_two_methods_effects(void)
{
    const char *text = "[initial]\ngamma = 3.1\ntheta = pi\n[effects]\ndamping = on\nc1 = 0.05\nc2 = 0.05\ndrive = on\n"
                       "drive_amplitude = 3\ndrive_omega = 2.385\n[time]\nend = 1000\n[lyapunov]\nexponents = 1\ntau = 0.5\n";
    const char *s2[] = {"lyapunov.method=two_trajectory"};
    struct cl_scene a, b;
    struct cl_run_result ra, rb;
    char h1[600], h2[600];
    if (run_text("tan_fx", text, NULL, 0, &a, &ra, 1, h1, sizeof h1) != 0) {
        check_true(0, "tangent run with effects");
        return;
    }
    if (run_text("twin_fx", text, s2, 1, &b, &rb, 1, h2, sizeof h2) != 0) {
        check_true(0, "two-trajectory run with effects");
        cl_scene_free(&a);
        return;
    }
    check_le(fabs(cl_report_value(&ra.report, "lambda_1") - cl_report_value(&rb.report, "lambda_1")), cl_report_value(&ra.report, "lambda_err_1") + cl_report_value(&rb.report, "lambda_err_1"),
             "damping + drive: tangent (%.4f) and two-trajectory (%.4f) MLE agree within their combined errors",
             cl_report_value(&ra.report, "lambda_1"), cl_report_value(&rb.report, "lambda_1"));
    cl_scene_free(&a);
    cl_scene_free(&b);
}

static void test_threads_and_basis(void)
{
    const char *text = "[initial]\ngamma = range(0.5, 3.0, 0.5)\ntheta = pi\n[time]\nend = 200\n"
                       "[lyapunov]\nexponents = 2\nbasis = random\nseed = 2385\n";
    struct cl_scene a, b;
    struct cl_run_result ra, rb;
    char h1[600], h2[600];
    if (run_text("sweep", text, NULL, 0, &a, &ra, 1, h1, sizeof h1) != 0 ||
        run_text("sweep", text, NULL, 0, &b, &rb, 2, h2, sizeof h2) != 0) {
        check_true(0, "sweep runs");
        return;
    }
    static const char *ds[] = {"/lyapunov", "/lyapunov_history"};
    for (int i = 0; i < 2; i++) {
        size_t lx = 0, ly = 0;
        char *x = dataset_bytes(h1, ds[i], &lx), *y = dataset_bytes(h2, ds[i], &ly);
        check_true(lx > 0 && lx == ly && memcmp(x, y, lx) == 0, "sweep of %d members: %s bit-identical for 1 and 2 threads",
                   ra.members, ds[i]);
        free(x);
        free(y);
    }
    hid_t f = H5Fopen(h1, H5F_ACC_RDONLY, H5P_DEFAULT);
    long seed = 0;
    int rc = f >= 0 ? H5LTget_attribute_long(f, "/lyapunov", "seed", &seed) : -1;
    if (f >= 0) {
        H5Fclose(f);
    }
    check_true(rc >= 0 && seed == 2385, "the seed of the random basis is in the file (%ld)", seed);
    cl_scene_free(&a);
    cl_scene_free(&b);
    /* random and identity bases give the same exponents within the errors */
    const char *si[] = {"time.end=1000", "lyapunov.exponents=2", "lyapunov.basis=identity"};
    const char *sr[] = {"time.end=1000", "lyapunov.exponents=2", "lyapunov.basis=random", "lyapunov.seed=7"};
    if (run_text("basis_i", chaotic, si, 3, &a, &ra, 1, h1, sizeof h1) == 0 &&
        run_text("basis_r", chaotic, sr, 4, &b, &rb, 1, h2, sizeof h2) == 0) {
        check_le(fabs(cl_report_value(&ra.report, "lambda_1") - cl_report_value(&rb.report, "lambda_1")), cl_report_value(&ra.report, "lambda_err_1") + cl_report_value(&rb.report, "lambda_err_1"),
                 "identity and random initial basis: lambda_1 agree within the errors");
        cl_scene_free(&a);
        cl_scene_free(&b);
    } else {
        check_true(0, "identity and random basis runs");
    }
}

static void test_stop_rule(void)
{
    const char *sets[] = {"time.end=20000", "lyapunov.exponents=1", "lyapunov.target_error=0.05"};
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    if (run_text("stop", chaotic, sets, 3, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "stop run");
        return;
    }
    check_true(!isnan(cl_report_value(&r.report, "t_stopped")) && cl_report_value(&r.report, "t_stopped") < 20000, "target error 0.05 reached: stopped at t = %g of 20000",
               cl_report_value(&r.report, "t_stopped"));
    check_le(cl_report_value(&r.report, "lambda_err_1"), 0.05, "the reported error at the stop is within the target");
    cl_scene_free(&sc);
}

int main(void)
{
    if (!mkdtemp(dir)) {
        return 1;
    }
    test_hamiltonian();
    test_damped_sum();
    test_regular();
    test_two_methods();
    test_two_methods_effects();
    test_threads_and_basis();
    test_stop_rule();
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        printf("could not remove %s\n", dir);
    }
    return check_summary();
}
