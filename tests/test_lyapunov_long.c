/* test_lyapunov_long.c (ctest label "long") - renormalisation keeps the tangent vectors finite
 * over T = 1e5 with tau = 10 (growth e^(0.64 * 10) ~ 600 per interval, 10^4 intervals: without
 * it they would overflow after ~1100 s): no NaN or Inf anywhere, the spectrum stays paired. */
#include "chaoslab.h"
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
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    cl_h5_dump(h5, "/lyapunov_history", 1, m, &e);
    fclose(m);
    const double *d = (const double *)buf;
    size_t n = len / sizeof *d, bad = 0;
    for (size_t i = 0; i < n; i++) {
        bad += !isfinite(d[i]);
    }
    printf("T = 1e5, tau = 10: lambda = %.5f %.5f %.5f %.5f (errors %.1e %.1e %.1e %.1e), %zu history values\n",
           r.lambda[0], r.lambda[1], r.lambda[2], r.lambda[3], r.lambda_err[0], r.lambda_err[1], r.lambda_err[2],
           r.lambda_err[3], n);
    check_true(n > 1000 && bad == 0, "no NaN or Inf in /lyapunov_history (%zu of %zu)", bad, n);
    check_true(r.lambda[0] > 0.5 && r.lambda[0] < 0.8, "lambda_1 = %.4f stays in the chaotic range", r.lambda[0]);
    check_le(fabs(r.lambda[0] + r.lambda[3]), r.lambda_err[0] + r.lambda_err[3], "pairing lambda_1 + lambda_4 within errors");
    check_le(fabs(r.lambda[1]), r.lambda_err[1] + 1e-3, "lambda_2 -> 0");
    free(buf);
    unlink(h5);
    unlink(path);
    rmdir(dir);
    cl_scene_free(&sc);
    return check_summary();
}
