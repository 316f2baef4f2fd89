/* test_hard.c (ctest label "hard") - numerical hard cases, each with its expectation:
 * exact equilibrium and 1e-12 perturbations, rescaled units, E0 = 0, a zero-length spring, a
 * surface never crossed, a one-member sweep. */
#include "chaoslab.h"
#include "run.h"
#include "../check.h"
#include "../runscene.h"

#include <string.h>
#include <unistd.h>

static char dir[] = "/tmp/cl_test_hard_XXXXXX";

static long rows(const char *h5, const char *ds, int ncol, double **d)
{
    size_t len = 0;
    *d = (double *)dataset_bytes(h5, ds, &len);
    return (long)(len / sizeof(double) / (size_t)ncol);
}

/* At rest at gamma = 0, theta = pi the spring has its rest length: f(x*) = 0 exactly (cos pi
 * is exactly -1 in double, so l = 1 and F = 0). Expect the state to stay there to round-off. */
static void test_equilibrium(void)
{
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    const char *text = "[initial]\ntheta = pi\n[time]\nend = 1000\n";
    if (scene_run(dir, "eq", text, NULL, 0, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "equilibrium run");
        return;
    }
    double *d, dev = 0;
    long n = rows(h5, "/trajectory", 7, &d);
    for (long i = 0; i < n; i++) {
        dev = check_max(dev, check_max(fabs(d[i * 7 + 1]), fabs(d[i * 7 + 3] - M_PI)));
        dev = check_max(dev, check_max(fabs(d[i * 7 + 2]), fabs(d[i * 7 + 4])));
    }
    check_true(n == 1001, "equilibrium: %ld trajectory rows (want the 1001 default samples)", n);
    /* f(x*) = 0 exactly, so every step returns x* itself; 4e-16 is below one ulp of pi (4.4e-16),
     * so only a state that left x* fails */
    check_le(dev, 4e-16, "exact equilibrium (rest at gamma = 0, theta = pi): max deviation over 1000 s");
    check_true(r.e0 == 0.0, "E0 = 0 there");
    free(d);
    cl_scene_free(&sc);
}

/* Near that equilibrium the spring force is second order in the angles and the accelerations
 * third order, so the linearisation is free motion: J = [[0,1,0,0],[0,0,0,0],[0,0,0,1],[0,0,0,0]]
 * and a perturbation grows at most linearly, |dx(t)| <= |dx(0)| (1 + t) (here 1e-12 (1 + 1000)),
 * with nonlinear corrections of order (1e-9)^3. */
static void test_perturbation(void)
{
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    const char *text = "[initial]\ngamma = 1e-12\ngamma_dot = 1e-12\ntheta = pi\ntheta_dot = -1e-12\n"
                       "[time]\nend = 1000\n";
    if (scene_run(dir, "pert", text, NULL, 0, &sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "perturbation run");
        return;
    }
    double *d, worst = 0;
    long n = rows(h5, "/trajectory", 7, &d);
    if (!check_true(n == 1001, "perturbation: %ld trajectory rows (want 1001)", n)) {
        free(d);
        cl_scene_free(&sc);
        return;
    }
    for (long i = 0; i < n; i++) {
        double t = d[i * 7], dx = 0;
        double dev[4] = {d[i * 7 + 1], d[i * 7 + 2], d[i * 7 + 3] - M_PI, d[i * 7 + 4]};
        for (int j = 0; j < 4; j++) {
            dx += dev[j] * dev[j];
        }
        worst = check_max(worst, sqrt(dx) / (sqrt(4e-24) * (1 + t)));
    }
    double gam = d[(n - 1) * 7 + 1];
    printf("perturbation 1e-12: gamma(1000) = %.6e (free motion: 1e-12 + 1e-12 * 1000 = %.6e)\n", gam, 1.001e-9);
    /* slack over the bound 1: the nonlinear terms are relative O(|dx|^2) = 1e-18, the rounding of the
     * ratio 1e-16 */
    check_le(worst, 1.0 + 1e-12, "1e-12 perturbation grows no faster than |dx0| (1 + t) (the linearisation's bound)");
    /* a Runge-Kutta step integrates free motion (a line) exactly; the cubic accelerations, |dx|^3 =
     * 1e-27 rad/s^2 over 1000 s, move gamma by 5e-22 rad (5e-13 relative), rounding of t ~1e-13 */
    check_rel(gam, 1.001e-9, 1e-10, "gamma(1000) follows free motion gamma0 + gamma_dot0 t");
    free(d);
    cl_scene_free(&sc);
}

/* The same physics in other units: masses x 1e-6, lengths x 1e3, k x 1e-6 (k/m, hence the
 * frequencies, unchanged; the angles obey the same equations). Expect the same angles to the
 * tolerance and the same relative energy error: tolerances act on angles, the singularity
 * threshold is relative to l0. */
static void test_scales(void)
{
    const char *a = "[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 50\nsamples = 501\n";
    const char *b = "[parameters]\nk = 20e-6\nm1 = 2e-6\nm2 = 2e-6\nr1 = 1e3\nr2 = 1e3\nl0 = 1e3\nM = 3e3\n"
                    "[initial]\ngamma = 1.4\ntheta = pi\n[time]\nend = 50\nsamples = 501\n";
    struct cl_scene sa, sb;
    struct cl_run_result ra, rb;
    char ha[600], hb[600];
    if (scene_run(dir, "unit1", a, NULL, 0, &sa, &ra, 1, ha, sizeof ha) != 0 ||
        scene_run(dir, "unit2", b, NULL, 0, &sb, &rb, 1, hb, sizeof hb) != 0) {
        check_true(0, "scale runs");
        return;
    }
    double *da, *db, worst = 0;
    long na = rows(ha, "/trajectory", 7, &da), nb = rows(hb, "/trajectory", 7, &db);
    for (long i = 0; i < na && i < nb; i++) {
        for (int j = 1; j <= 4; j++) {
            worst = check_max(worst, fabs(da[i * 7 + j] - db[i * 7 + j]));
        }
    }
    printf("rescaled units: E0 = %.6g J vs %.6g J; steps %ld vs %ld\n", ra.e0, rb.e0, ra.stats.steps, rb.stats.steps);
    check_true(na == 501 && na == nb && labs(ra.stats.steps - rb.stats.steps) <= ra.stats.steps / 20,
               "the same outputs, and steps within 5 %% (rounding of the rescaled right-hand side differs)");
    /* regular orbit: a difference of rounding size grows only linearly; bound 100 x rtol */
    check_le(worst, 1e-8, "angles agree over 50 s in rescaled units (regular orbit, rtol 1e-10)");
    /* Both errors are vern98's truncation error (1.4e-10 at rtol 1e-10, not rounding: neither is 0), which
     * scales as h^9: step counts within 5 % (above) allow a ratio up to 1.05^9 = 1.55. */
    double lo = fmin(ra.max_rel_energy_error, rb.max_rel_energy_error);
    double hi = fmax(ra.max_rel_energy_error, rb.max_rel_energy_error);
    check_true(lo > 0 && hi <= 1.55 * lo, "the relative energy error is the same in both unit systems to 1.05^9 = 1.55 "
               "(%.4g vs %.4g)", ra.max_rel_energy_error, rb.max_rel_energy_error);
    free(da);
    free(db);
    cl_scene_free(&sa);
    cl_scene_free(&sb);
}

static void test_divisions(void)
{
    struct cl_scene sc;
    struct cl_run_result r;
    char h5[600];
    /* E0 = 0 in motion: gravity g = 1.5 m/s^2 upwards (gravity_angle = pi) gives V_g = -6 g = -9 J at
     * gamma = 0, theta = pi (spring at rest length), cancelled by T = m1 r1^2 gamma_dot^2 / 2 = 9 J at
     * gamma_dot = 3: E0 = 9 - 9 = 0 exactly in double. Member 0 of the sweep starts there; its error column is
     * absolute (E - E0, the relative one is undefined) and says so. */
    const char *e0 = "[effects]\ngravity = on\ng = 1.5\ngravity_angle = pi\n"
                     "[initial]\ngamma_dot = [3, 2]\ntheta = pi\n[time]\nend = 10\n";
    if (scene_run(dir, "e0", e0, NULL, 0, &sc, &r, 1, h5, sizeof h5) == 0) {
        char buf[256];
        FILE *m = fmemopen(buf, sizeof buf, "w");
        struct cl_error e = {CL_OK, ""};
        cl_h5_print_columns(h5, "/trajectory", m, &e);
        fclose(m);
        check_true(strstr(buf, "energy_abs_error") != NULL, "a member with E0 = 0: the error column is absolute (%.60s)", buf);
        /* The bound E0 = 0 makes necessary: the terms that cancel are 9 J each, and a regular orbit at
         * rtol 1e-10 keeps the energy to 1e-9 of their size (the band of the l0 = 0 case below), so
         * |E - E0| <= 1e-9 * 9 J. A column divided by |E0| (or |E0| + tiny) would be far beyond it. */
        double *d, worst = 0;
        long n = rows(h5, "/trajectory", 8, &d), n0 = 0;
        for (long i = 0; i < n; i++) {
            if (d[i * 8] == 3.0) {
                worst = check_max(worst, fabs(d[i * 8 + 7]));
                n0++;
            }
        }
        check_true(r.e0 == 0.0 && n0 == 1001, "member 0 starts at E0 = %g J exactly (%ld rows)", r.e0, n0);
        check_le(worst, 9e-9, "and its absolute error |E - E0| in J stays within 1e-9 of the 9 J that cancel");
        free(d);
        cl_scene_free(&sc);
    } else {
        check_true(0, "E0 = 0 sweep run");
    }
    /* l0 = 0: F = k, regular everywhere. Bound 10 x rtol (1e-10): a regular orbit over 40 s keeps
     * the energy to a few rtol (2e-12 measured). */
    const char *l0 = "[parameters]\nl0 = 0\n[initial]\ngamma = 1.82\ntheta = pi\n[time]\nend = 40\n";
    if (scene_run(dir, "l0", l0, NULL, 0, &sc, &r, 1, h5, sizeof h5) == 0) {
        check_le(r.max_rel_energy_error, 1e-9, "zero-length spring (l0 = 0): runs, energy kept");
        cl_scene_free(&sc);
    } else {
        check_true(0, "l0 = 0 run");
    }
    /* A surface the trajectory never crosses: /section exists with no rows. */
    const char *never = "[initial]\ngamma = 0.1\ntheta = pi\n[time]\nend = 20\n[section]\nsurface = gamma = 2\n";
    if (scene_run(dir, "never", never, NULL, 0, &sc, &r, 1, h5, sizeof h5) == 0) {
        size_t len = 99;
        char *d = dataset_bytes(h5, "/section", &len);
        check_true(len == 0 && (long)cl_report_value(&r.report, "section_rows") == 0, "a surface never crossed: /section is there with 0 rows");
        free(d);
        cl_scene_free(&sc);
    } else {
        check_true(0, "never-crossed run");
    }
    /* A sweep of one member. */
    const char *one = "[initial]\ngamma = range(1.5, 1.5, 0.1)\ntheta = pi\n[time]\nend = 5\nsamples = 11\n";
    if (scene_run(dir, "one", one, NULL, 0, &sc, &r, 1, h5, sizeof h5) == 0) {
        double *d;
        long n = rows(h5, "/trajectory", 8, &d);
        check_true(sc.sweep_n == 1 && n == 11 && d[0] == 1.5, "a one-member sweep: %ld rows, first column initial.gamma = %g",
                   n, n ? d[0] : -1.0);
        free(d);
        cl_scene_free(&sc);
    } else {
        check_true(0, "one-member sweep");
    }
}

int main(void)
{
    if (!mkdtemp(dir)) {
        return 1;
    }
    test_equilibrium();
    test_perturbation();
    test_scales();
    test_divisions();
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        printf("could not remove %s\n", dir);
    }
    return check_summary();
}
