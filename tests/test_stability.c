/* test_stability.c - stability-limited steps of the explicit Runge-Kutta methods (stability.c,
 * integrator_arkode_erk.c; docs/manual/methods.md, "Stability-limited steps").
 *  - the stability polynomials: gamma_j = 1/j! up to each table's order q (R(z) = e^z + O(z^(q+1))
 *    for any table of order q), DOPRI5's R = sum_{j<=5} z^j/j! + z^6/600 (Hairer-Wanner II, §IV.2);
 *  - the boundaries against the published ones: forward Euler and Heun 2 on the real axis and
 *    none on the imaginary axis; classical RK4 2.785 (Hairer-Wanner II, §IV.2) and 2 sqrt 2
 *    (exact: |R(iy)|^2 = 1 - y^6/72 + y^8/576); the 3-stage order-3 tables 2.5127 and sqrt 3
 *    (|R(iy)|^2 = 1 - y^4/12 + y^6/36); DOPRI5 3.31 (Hairer-Wanner II);
 *  - every ray of every table: |R| <= 1 just inside the boundary and > 1 just outside it (complex
 *    arithmetic, not the code's coefficient form), and a march 50 times finer finds the same
 *    boundary (no excursion out of the region was stepped over); between rays h_stab never exceeds
 *    the exact boundary at the eigenvalue's own angle by more than 1e-4;
 *  - a stiff problem, Prothero-Robinson x' = -L (x - cos t) - sin t, L = 1e4 (A. Prothero, A.
 *    Robinson, Math. Comp. 28 (1974) 145; solution cos t), rk45 and dop853 at 1e-6 over 5 s: at
 *    least 99 % of the step sizes set by the stability limit, the mean step cfl r_real / L within
 *    1 %, the solution cos t to 1e-5; the file's attributes say the same; cvode_bdf takes under 1 %
 *    of rk45's steps;
 *  - a sweep over L adds the members' counts, first and last over all of them;
 *  - stiffness that sets in (L growing like t^2): limited from the onset (0.25 .. 2.5 s) to the end;
 *  - a stiff damped oscillator (damping ratio 1/2: eigenvalues at 120 degrees, through GSL's
 *    eigensolver): the mean limited step is cfl h_stab at that angle, not on the real axis;
 *  - the thesis's non-stiff orbits (spring pendulum, gamma(0) = 1.82 and 3.1, theta(0) = pi):
 *    no step limited, the same steps and trajectory as without the check, a Jacobian on at most
 *    one step in 50 and (but at rk45's 1e-3) eigenvalues on few of those;
 *  - integrator.stability resolved (auto) and refused where it cannot check. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "runscene.h"
#include "engine/stability.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[] = "/tmp/cl_test_stability_XXXXXX";

static const struct cl_stab_region *region(const char *name)
{
    const struct cl_method *m = cl_registry_method(name);
    const struct cl_stab_region *R = m ? cl_stability_region(m) : NULL;
    if (!R) {
        check_true(0, "%s: a stability region", name);
    }
    return R;
}

static void test_polynomials(void)
{
    for (const struct cl_method *m = cl_methods; m->name; m++) {
        if (!cl_method_can(m, CL_CAP_ERK_TABLE)) {
            continue;
        }
        const struct cl_stab_region *R = cl_stability_region(m);
        if (!check_true(R != NULL, "%s: a stability region", m->name)) {
            continue;
        }
        double worst = 0, fact = 1;
        for (int j = 1; j <= m->q; j++) {
            fact *= j;
            worst = check_max(worst, fabs(R->gamma[j] * fact - 1));
        }
        /* the tables' 16-17 digit coefficients multiplied over up to 13 stages: ~1e-14 (1.5e-14 at the worst) */
        check_le(worst, 1e-12, "%s: gamma_j = 1/j! for j <= q = %d", m->name, m->q);
        printf("region %s %s: real %.4f imaginary %.4f smallest %.4f\n", m->name, m->alias ? m->alias : "-", R->real,
               R->imag, R->r_min); /* for the table of docs/manual/methods.md (dev/readme-numbers) */
    }
    const struct cl_stab_region *R = region("rk45");
    if (R) {
        /* Hairer, Norsett & Wanner I, II.4: DOPRI5's stability polynomial ends 1/600 z^6; rounding as above */
        check_rel(R->gamma[6], 1.0 / 600, 1e-12, "DOPRI5: gamma_6 = 1/600");
        check_abs(R->gamma[7], 0, 1e-15, "DOPRI5: gamma_7 = 0 (the 7th stage is the FSAL one)");
    }
}

/* Exact boundaries (2, 2 sqrt 2, sqrt 3) to the bisection's 1e-15 (src/engine/stability.c) with room, the absent
 * imaginary intervals to the first step of the march (0 found); the published ones to half their last digit
 * (Hairer & Wanner II, IV.2: 2.785, 3.31; Shu-Osher 2.5127). */
static void test_boundaries(void)
{
    const struct cl_stab_region *R;
    if ((R = region("euler"))) {
        check_abs(R->real, 2, 1e-12, "forward Euler: real boundary 2");
        check_abs(R->imag, 0, 1e-9, "forward Euler: no imaginary interval");
    }
    if ((R = region("heun"))) {
        check_abs(R->real, 2, 1e-12, "Heun: real boundary 2");
        check_abs(R->imag, 0, 1e-9, "Heun: no imaginary interval (|R(iy)|^2 = 1 + y^4/4)");
    }
    if ((R = region("rk4"))) {
        check_abs(R->real, 2.785, 5e-4, "classical RK4: real boundary 2.785 (Hairer-Wanner II)");
        check_rel(R->imag, 2 * sqrt(2), 1e-12, "classical RK4: imaginary boundary 2 sqrt 2");
    }
    if ((R = region("shu_osher32"))) {
        check_abs(R->real, 2.5127, 5e-5, "3-stage order 3 (Shu-Osher): real boundary 2.5127");
        check_rel(R->imag, sqrt(3), 1e-12, "3-stage order 3 (Shu-Osher): imaginary boundary sqrt 3");
    }
    if ((R = region("rk45"))) {
        check_abs(R->real, 3.31, 5e-3, "DOPRI5 (rk45): real boundary 3.31 (Hairer-Wanner II)");
    }
}

static double complex R_at(const struct cl_stab_region *R, double complex z)
{
    double complex p = 0;
    for (int j = R->stages; j >= 0; j--) {
        p = p * z + R->gamma[j];
    }
    return p;
}

static void test_rays(void)
{
    double d0 = asin(CL_STAB_DAMPING_MIN);
    for (const struct cl_method *m = cl_methods; m->name; m++) {
        const struct cl_stab_region *R = cl_method_can(m, CL_CAP_ERK_TABLE) ? cl_stability_region(m) : NULL;
        if (!R) {
            continue;
        }
        double inside = 0, outside = INFINITY, fine = 0;
        for (int k = 0; k < CL_STAB_RAYS; k++) {
            double phi = M_PI / 2 + d0 + (M_PI / 2 - d0) * k / (CL_STAB_RAYS - 1), r = R->r[k];
            double complex e = cexp(I * phi);
            inside = check_max(inside, cabs(R_at(R, r * (1 - 1e-6) * e)));
            outside = fmin(outside, cabs(R_at(R, r * (1 + 1e-6) * e)));
            fine = check_max(fine, fabs(cl_stability_boundary(R->gamma, R->stages, phi, CL_STAB_DR / 50) - r) / r);
        }
        check_le(inside, 1.0, "%s: |R| <= 1 just inside the boundary on all %d rays", m->name, CL_STAB_RAYS);
        check_true(outside > 1.0, "%s: |R| > 1 just outside the boundary on every ray (min %.12g)", m->name, outside);
        /* both bisect to 1e-15 relative; they differ only where |R| - 1 is flat near the root (1.1e-12 at worst) */
        check_le(fine, 1e-9, "%s: a march of step %g finds the same boundaries", m->name, CL_STAB_DR / 50);
        double over = -INFINITY;
        for (int i = 1; i < 2000; i++) { /* eigenvalues of modulus 1 at angles between the rays */
            double delta = d0 + (M_PI / 2 - d0) * i / 2000.0, wr = -sin(delta), wi = cos(delta);
            double exact = cl_stability_boundary(R->gamma, R->stages, M_PI / 2 + delta, CL_STAB_DR / 50);
            over = fmax(over, cl_stability_step(R, &wr, &wi, 1) / exact - 1);
        }
        /* between two rays h_stab takes the smaller boundary; the boundary's own curvature between rays 1 degree
         * apart can still put it a little beyond (7e-5 relative at the worst, ARK548) */
        check_le(over, 1e-4, "%s: h_stab between rays never beyond the boundary at the eigenvalue's angle", m->name);
    }
    double wr[3] = {-1, 0, 2}, wi[3] = {0, 3, 0};
    const struct cl_stab_region *R = region("rk45");
    if (R) {
        /* the eigenvalue -1 alone: h_stab = r_real / 1, to one rounding */
        check_rel(cl_stability_step(R, wr, wi, 3), R->real, 1e-15, "h_stab: the imaginary and the growing eigenvalues do not count");
        check_true(isinf(cl_stability_step(R, wr + 1, wi + 1, 2)), "h_stab: none counts: no limit");
        double ur = -0.009, ui = 1; /* damping ratio 0.009 < CL_STAB_DAMPING_MIN */
        check_true(isinf(cl_stability_step(R, &ur, &ui, 1)), "h_stab: a damping ratio below 1 %% does not count");
    }
}

/* The run of a scene text with --set overrides; 0 or -1. The scene is freed. */
static int run(const char *name, const char *text, const char *const *sets, int nsets, struct cl_run_result *r,
               char *h5, size_t len)
{
    struct cl_scene sc;
    if (scene_run(dir, name, text, sets, nsets, &sc, r, 1, h5, len) != 0) {
        check_true(0, "%s runs", name);
        return -1;
    }
    cl_scene_free(&sc);
    return 0;
}

/* A root attribute of h5 as a number (NAN when missing). */
static double attr(const char *h5, const char *name)
{
    char *buf = NULL;
    size_t len = 0;
    struct cl_error e = {CL_OK, ""};
    FILE *f = open_memstream(&buf, &len);
    double v = NAN;
    if (f && cl_h5_print_attr(h5, name, f, &e) == CL_OK) {
        fflush(f);
        v = strtod(buf, NULL);
    }
    if (f) {
        fclose(f);
    }
    free(buf);
    return v;
}

static const char pr_text[] = "system = ode\n[equations]\nx = -L*(x - cos(t)) - sin(t)\n[parameters]\nL = 1e4\n"
                              "[initial]\nx = 1\n[integrator]\nrtol = 1e-6\natol = 1e-6\n[time]\nend = 5\nsamples = 11\n";

static void test_prothero_robinson(void)
{
    const char *methods[] = {"rk45", "dop853"};
    long rk45_steps = 0;
    for (int i = 0; i < 2; i++) {
        char set[64], h5[600];
        snprintf(set, sizeof set, "integrator.method=%s", methods[i]);
        const char *sets[] = {set};
        struct cl_run_result r;
        if (run("pr", pr_text, sets, 1, &r, h5, sizeof h5) != 0) {
            continue;
        }
        const struct cl_stats *s = &r.stats;
        const struct cl_stab_region *R = region(methods[i]);
        double share = (double)s->stab_limited / (double)(s->stab_limited + s->acc_limited);
        check_true(s->stab_checked && s->stab_limited + s->acc_limited == s->attempts,
                   "%s: checked; the two kinds of step sizes sum to the attempts (%ld + %ld = %ld)", methods[i],
                   s->stab_limited, s->acc_limited, s->attempts);
        /* after the first steps (the initial estimate, then growth) accuracy would allow h ~ 0.05 s,
         * 100 times the limit: all later steps are limited */
        check_true(share >= 0.99, "%s: %.4f of the step sizes set by the stability limit (>= 0.99)", methods[i], share);
        /* J = -L exactly: every limited step is cfl r / L; the others (a few) and the last step past
         * t_end shift the mean by < 0.1 % */
        if (R) {
            check_rel(5.0 / (double)s->steps, CL_STAB_CFL * R->real / 1e4, 0.01, "%s: mean step = cfl r_real / L",
                      methods[i]);
        }
        /* the step estimate's ramp to h_stab = 3.3e-4 s takes a few steps (limited from t = 5e-4); 0.01 s = 20 of them */
        check_le(s->stab_first_t, 0.01, "%s: limited from the start (t = %g)", methods[i], s->stab_first_t);
        check_true(s->stab_last_t >= 5 - 1e-3, "%s: limited to the end (t = %g)", methods[i], s->stab_last_t);
        /* the ramp at the start and the last step past t_end, < 0.1 % of 5 s (0.9997 measured): 1 % */
        check_rel(s->stab_time / s->stab_span, 1, 0.01, "%s: limited steps cover the time", methods[i]);
        check_true(attr(h5, "steps_stability_limited") == (double)s->stab_limited &&
                       attr(h5, "steps_accuracy_limited") == (double)s->acc_limited &&
                       attr(h5, "stability_limited_first_t") == s->stab_first_t,
                   "%s: the file's attributes say the same", methods[i]);
        size_t len = 0;
        char *b = dataset_bytes(h5, "/trajectory", &len); /* 11 rows: t, x first */
        if (b && len >= 11 * 2 * sizeof(double)) {
            const double *last = (const double *)b + 10 * (len / sizeof(double) / 11);
            /* x = cos t exactly; rtol = atol = 1e-6 per step on a contracting problem (the error decays at rate L): 1e-5 */
            check_abs(last[1], cos(last[0]), 1e-5, "%s: x(5) = cos 5", methods[i]);
        }
        free(b);
        if (i == 0) {
            rk45_steps = s->steps;
        }
    }
    const char *off[] = {"integrator.method=rk45", "integrator.stability=off"};
    struct cl_run_result r;
    char h5[600];
    if (run("pr_off", pr_text, off, 2, &r, h5, sizeof h5) == 0) {
        check_true(!r.stats.stab_checked && isnan(attr(h5, "steps_stability_limited")),
                   "integrator.stability = off: not checked, no attributes");
    }
    const char *bdf[] = {"integrator.method=cvode_bdf"};
    if (run("pr_bdf", pr_text, bdf, 1, &r, h5, sizeof h5) == 0) {
        check_true(!r.stats.stab_checked, "cvode_bdf: not checked (auto)");
        /* BDF's step is set by accuracy on cos t, ~0.05 s, against rk45's 3.3e-4 s: 150 times fewer, so under 1 % */
        check_le((double)r.stats.steps, 0.01 * (double)rk45_steps, "cvode_bdf: steps set by accuracy alone, under 1 %% of rk45's");
    }
}

/* A sweep adds the members' counts up, first/last over all of them. */
static void test_sweep(void)
{
    const char *one[] = {"integrator.method=rk45", "parameters.L=1e4"}, *two[] = {"integrator.method=rk45", "parameters.L=2e4"};
    const char *both[] = {"integrator.method=rk45", "parameters.L=[1e4, 2e4]"};
    struct cl_run_result a, b, ab;
    char h5[600];
    if (run("pr_a", pr_text, one, 2, &a, h5, sizeof h5) != 0 || run("pr_b", pr_text, two, 2, &b, h5, sizeof h5) != 0 ||
        run("pr_ab", pr_text, both, 2, &ab, h5, sizeof h5) != 0) {
        return;
    }
    check_true(ab.stats.stab_limited == a.stats.stab_limited + b.stats.stab_limited &&
                   ab.stats.acc_limited == a.stats.acc_limited + b.stats.acc_limited &&
                   ab.stats.stab_first_t == fmin(a.stats.stab_first_t, b.stats.stab_first_t) &&
                   ab.stats.stab_last_t == fmax(a.stats.stab_last_t, b.stats.stab_last_t) &&
                   fabs(ab.stats.stab_time - a.stats.stab_time - b.stats.stab_time) <= 1e-9,
               "sweep L = [1e4, 2e4]: %ld limited = %ld + %ld, first/last over the members", ab.stats.stab_limited,
               a.stats.stab_limited, b.stats.stab_limited);
}

/* Stiffness that sets in: L(t) = 1e4 t^2 / 25 grows from 0, so the cap 0.9 * 3.31 / L(t) is over
 * 0.12 s before t = 0.25, four times rk45's steps at 1e-6 there (18 steps over [0, 0.5] without
 * the check), and 3e-4 s at the end. */
static void test_onset(void)
{
    static const char text[] = "system = ode\n[equations]\nx = -L*t^2/25*(x - cos(t)) - sin(t)\n[parameters]\n"
                               "L = 1e4\n[initial]\nx = 1\n[integrator]\nmethod = rk45\nrtol = 1e-6\natol = 1e-6\n"
                               "[time]\nend = 5\nsamples = 11\n";
    struct cl_run_result r;
    char h5[600];
    if (run("onset", text, NULL, 0, &r, h5, sizeof h5) != 0) {
        return;
    }
    const struct cl_stats *s = &r.stats;
    check_true(s->stab_first_t > 0.25 && s->stab_first_t < 2.5 && s->stab_last_t >= 5 - 1e-3,
               "onset: limited from t = %g (in 0.25 .. 2.5) to %g (the end)", s->stab_first_t, s->stab_last_t);
    /* from the onset on, every step: the limited steps cover [first, 5] */
    check_rel(s->stab_time / s->stab_span, (5 - s->stab_first_t) / 5, 0.02, "onset: limited steps cover t = first .. 5");
}

static void test_damped_oscillator(void)
{
    static const char text[] = "system = ode\n[equations]\nx = v\nv = -w^2*x - 2*zeta*w*v\n[parameters]\nw = 1e4\n"
                               "zeta = 0.5\n[initial]\nx = 1\nv = 0\n[integrator]\nmethod = rk45\nrtol = 1e-6\n"
                               "atol = 1e-6\n[time]\nend = 1\nsamples = 11\n";
    struct cl_run_result r;
    char h5[600];
    const struct cl_stab_region *R = region("rk45");
    if (!R || run("osc", text, NULL, 0, &r, h5, sizeof h5) != 0) {
        return;
    }
    const struct cl_stats *s = &r.stats;
    double wr[2] = {-0.5e4, -0.5e4}, wi[2] = {0.5e4 * sqrt(3), -0.5e4 * sqrt(3)}, h = cl_stability_step(R, wr, wi, 2);
    check_true(s->stab_limited > 0.9 * (double)s->attempts, "damped oscillator: %ld of %ld step sizes limited",
               s->stab_limited, s->attempts);
    /* after the decay (~1e-3 s) every step is limited: the same cfl h_stab each (J is constant) */
    check_rel(s->stab_time / (double)s->stab_limited, CL_STAB_CFL * h, 0.01,
              "damped oscillator: mean limited step = cfl r(120 deg) / |lambda|");
    check_true(fabs(h * 1e4 / R->real - 1) > 0.02, "the 120-degree boundary (%.4f) differs from the real one (%.4f)",
               h * 1e4, R->real);
}

/* The spring pendulum's thesis orbits: never limited, and the check changes nothing. */
static void test_thesis_orbits(void)
{
    static const char text[] = "system = spring_pendulum\n[initial]\ngamma = 1.82\ngamma_dot = 0\ntheta = pi\n"
                               "theta_dot = 0\n[time]\nend = 200\n";
    static const struct {
        const char *name, *sets[3];
        int nsets;
    } cases[] = {
        {"default method (vern98, 1e-10)", {NULL}, 0},
        {"rk45 at 1e-3", {"integrator.method=rk45", "integrator.rtol=1e-3", "integrator.atol=1e-6"}, 3},
        {"dop853 at 1e-13, gamma(0) = 3.1", {"integrator.method=dop853", "integrator.rtol=1e-13", "initial.gamma=3.1"}, 3},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct cl_run_result on, off;
        char h5on[600], h5off[600];
        const char *sets[4];
        int n = cases[i].nsets;
        memcpy(sets, cases[i].sets, (size_t)n * sizeof *sets);
        if (run("orbit_on", text, sets, n, &on, h5on, sizeof h5on) != 0) {
            continue;
        }
        sets[n] = "integrator.stability=off";
        if (run("orbit_off", text, sets, n + 1, &off, h5off, sizeof h5off) != 0) {
            continue;
        }
        const struct cl_stats *s = &on.stats;
        check_true(s->stab_checked && s->stab_limited == 0, "thesis orbit, %s: %ld of %ld step sizes limited",
                   cases[i].name, s->stab_limited, s->attempts);
        size_t la = 0, lb = 0;
        char *a = dataset_bytes(h5on, "/trajectory", &la), *b = dataset_bytes(h5off, "/trajectory", &lb);
        check_true(s->steps == off.stats.steps && s->attempts == off.stats.attempts && a && b && la == lb &&
                       memcmp(a, b, la) == 0,
                   "thesis orbit, %s: the same steps (%ld) and trajectory as without the check", cases[i].name,
                   s->steps);
        free(a);
        free(b);
        /* a limit found CL_STAB_SLACK = 4 times beyond the step is trusted for 1, 2, 4 .. 256 steps (src/engine/engine.h):
         * a far limit costs a few Jacobians per doubling run, 1 in 60 .. 230 measured; 1 in 50 */
        check_le((double)s->stab_jac_evals, 0.02 * (double)s->attempts,
                 "thesis orbit, %s: a Jacobian on at most one step in 50 (%ld of %ld)", cases[i].name, s->stab_jac_evals,
                 s->attempts);
        if (i != 1) { /* at 1e-3 rk45's steps come near enough to need the eigenvalues */
            check_le((double)s->stab_eigen_solves, 1 + 0.1 * (double)s->stab_jac_evals,
                     "thesis orbit, %s: the spectral bound settles the looks (%ld eigenvalue solves of %ld)",
                     cases[i].name, s->stab_eigen_solves, s->stab_jac_evals);
        }
    }
}

static void test_keys(void)
{
    static const struct {
        const char *sets[2];
        int nsets, ok, stab;
        const char *msg;
    } cases[] = {
        {{"integrator.method=rk45"}, 1, 1, 1, NULL},
        {{"integrator.method=cvode_bdf"}, 1, 1, 0, NULL},
        {{"integrator.method=rk4", "integrator.dt=0.01"}, 2, 1, 0, NULL},
        {{"integrator.method=cvode_bdf", "integrator.stability=on"}, 2, 0, 0, "explicit Runge-Kutta"},
        {{"integrator.dt=0.01", "integrator.stability=on"}, 2, 0, 0, "fixed steps"},
    };
    static const char text[] = "system = spring_pendulum\n[time]\nend = 1\n";
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct cl_scene sc;
        struct cl_error e = {CL_OK, ""};
        enum cl_status st = cl_scene_load_text(&sc, "keys.ini", text, sizeof text - 1, cases[i].sets, cases[i].nsets, &e);
        if (cases[i].ok) {
            check_true(st == CL_OK && sc.stab == cases[i].stab &&
                           strcmp(sc.stability, cases[i].stab ? "on" : "off") == 0 &&
                           strstr(sc.config, cases[i].stab ? "integrator.stability = on" : "integrator.stability = off"),
                       "%s: auto resolves to %s", cases[i].sets[0], cases[i].stab ? "on" : "off");
        } else {
            check_true(st == CL_ERR_SCENE && strstr(e.msg, "integrator.stability") && strstr(e.msg, cases[i].msg),
                       "%s, %s: refused (%s)", cases[i].sets[0], cases[i].sets[1], e.msg);
        }
        if (st == CL_OK) {
            cl_scene_free(&sc);
        }
    }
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
    test_polynomials();
    test_boundaries();
    test_rays();
    test_prothero_robinson();
    test_sweep();
    test_onset();
    test_damped_oscillator();
    test_thesis_orbits();
    test_keys();
    char cmd[sizeof dir + 16];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        printf("cannot remove %s\n", dir);
    }
    return check_summary();
}
