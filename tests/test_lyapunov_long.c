/* test_lyapunov_long.c (ctest label "long") - renormalisation keeps the tangent vectors finite
 * over T = 1e5 with tau = 10 (growth e^(0.67 * 10) ~ 800 per interval, 10^4 intervals: without
 * it they would overflow after ~1100 s): one history row per interval, the spectrum stays paired. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int main(void)
{
    char dir[] = "/tmp/cl_test_lyap_long_XXXXXX", path[256], h5[256];
    if (!mkdtemp(dir)) {
        return 1;
    }
    snprintf(path, sizeof path, "%s/long.ini", dir);
    snprintf(h5, sizeof h5, "%s/long.h5", dir);
    FILE *f = fopen(path, "w");
    fputs("[initial]\ngamma = 3.1\ntheta = pi\n[time]\nend = 1e5\n[lyapunov]\nexponents = 4\ntau = 10\n", f);
    fclose(f);
    struct cl_scene sc;
    struct cl_run_result r;
    struct cl_error e = {CL_OK, ""};
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .threads = 1};
    if (cl_scene_load(&sc, path, NULL, 0, &e) != CL_OK || cl_run_scene(&sc, &o, &r, &e) != CL_OK) {
        printf("FAIL: %s\n", e.msg);
        return 1;
    }
    /* /lyapunov_history: one row (t, lambda_1..4) per counted re-orthonormalisation. A NaN or an
     * Inf cannot reach it (the writer refuses such rows, and the run fails above), so what is
     * checked is what renormalisation must give: T / tau = 10^4 rows (fewer than 20000: none
     * thinned), at t = 10 j, and the last row the reported exponents. */
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    check_true(cl_h5_dump(h5, "/lyapunov_history", 1, m, &e) == CL_OK, "dump /lyapunov_history (%s)", e.msg);
    fclose(m);
    const double *d = (const double *)buf;
    size_t n = len / sizeof *d / 5, off_grid = 0;
    for (size_t i = 0; i < n; i++) {
        /* 1e-9: the stop times are reached to the rounding of t, 1e4 sums of tau, ~1e4 eps = 2e-12 relative */
        off_grid += !(fabs(d[i * 5] - 10.0 * (double)(i + 1)) <= 1e-9 * d[i * 5]);
    }
    printf("T = 1e5, tau = 10: lambda = %.5f %.5f %.5f %.5f (errors %.1e %.1e %.1e %.1e), %zu history rows\n",
           cl_report_value(&r.report, "lambda_1"), cl_report_value(&r.report, "lambda_2"), cl_report_value(&r.report, "lambda_3"), cl_report_value(&r.report, "lambda_4"), cl_report_value(&r.report, "lambda_err_1"), cl_report_value(&r.report, "lambda_err_2"), cl_report_value(&r.report, "lambda_err_3"),
           cl_report_value(&r.report, "lambda_err_4"), n);
    check_true(n == 10000 && off_grid == 0, "/lyapunov_history: %zu rows (want T/tau = 10000), %zu off the grid t = 10 j",
               n, off_grid);
    double lam[4] = {cl_report_value(&r.report, "lambda_1"), cl_report_value(&r.report, "lambda_2"),
                     cl_report_value(&r.report, "lambda_3"), cl_report_value(&r.report, "lambda_4")};
    check_true(n > 0 && memcmp(d + (n - 1) * 5 + 1, lam, 4 * sizeof *d) == 0,
               "the last history row is the reported spectrum");
    /* docs/lyapunov.md: lambda_1 = 0.6655 +- 0.0043 1/s over T = 1e5 s, tau = 10 s from the same start
     * (fig3_6_convergence.ini). This scene's other tolerances follow another, equally valid trajectory
     * (0.6537 +- 0.0089 measured); +-0.045 is 5 such errors and holds the T = 1000 estimates of every
     * method listed there (0.649 .. 0.682). */
    check_true(fabs(cl_report_value(&r.report, "lambda_1") - 0.6655) <= 0.045, "lambda_1 = %.4f within 0.045 of 0.6655 (docs/lyapunov.md)",
               cl_report_value(&r.report, "lambda_1"));
    check_le(fabs(cl_report_value(&r.report, "lambda_1") + cl_report_value(&r.report, "lambda_4")), cl_report_value(&r.report, "lambda_err_1") + cl_report_value(&r.report, "lambda_err_4"), "pairing lambda_1 + lambda_4 within errors");
    /* lambda_2 = 0 (the flow direction); a finite-time estimate approaches it as ln T / T = 1.2e-4 at T = 1e5:
     * 1e-3 is 10 of that */
    check_le(fabs(cl_report_value(&r.report, "lambda_2")), cl_report_value(&r.report, "lambda_err_2") + 1e-3, "lambda_2 -> 0");
    free(buf);
    unlink(h5);
    unlink(path);
    rmdir(dir);
    cl_scene_free(&sc);
    return check_summary();
}
