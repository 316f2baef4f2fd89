/* test_relaxation.c - relaxation Runge-Kutta (integrator.relaxation, integrator_arkode_erk.c) on
 * the spring pendulum: the energy kept to round-off at every output while the same method
 * without relaxation drifts, the method's order kept with fixed steps, and which methods
 * qualify (weights b_i >= 0). */
#include "chaoslab.h"
#include "run.h"
#include "engine/methods.h"
#include "check.h"
#include "model_default.h"

#include <math.h>
#include <string.h>

/* Integrate to T with nout outputs; max |E - E0| / |E0| over them, the state at T. At most 1e6 steps
 * (the runs below take up to 80000): a relaxation that keeps failing shrinks the step without end. */
static int run(const struct cl_model *m0, const char *method, int relax, double rtol, double dt, double T, int nout,
               const double *y0, double *maxde, double *yT)
{
    struct cl_model m = *m0;
    const struct cl_method *meth = cl_registry_method(method);
    const struct cl_engine *eng = meth->engine;
    struct cl_integrator_opts o = {.rtol = rtol, .atol = rtol, .dt = dt, .max_steps = 1000000,
        .exact_outputs = !relax && cl_method_exact_default(meth, dt > 0), .relax = relax};
    struct cl_error e = {CL_OK, ""};
    double y[4], t, E0 = cl_model_energy(&m, y0);
    *maxde = NAN;
    void *s = eng->create(&m, meth, &o, 0.0, y0, &e);
    if (!check_true(s != NULL, "%s relaxation %d: create (%s)", method, relax, e.msg)) {
        return -1;
    }
    double de = 0;
    for (int k = 1; k <= nout; k++) {
        if (eng->advance(s, T * k / nout, &t, y, &e) != CL_OK) {
            check_true(0, "%s relaxation %d: advance to %g: %s", method, relax, T * k / nout, e.msg);
            eng->free(s);
            return -1;
        }
        de = check_max(de, fabs(cl_model_energy(&m, y) - E0) / fabs(E0));
    }
    *maxde = de;
    struct cl_stats st;
    eng->stats(s, &st);
    if (relax) { /* the step ends themselves are relaxed, not only the outputs projected */
        check_true(st.relax_fn_evals > st.steps && st.relax_jac_evals > st.steps && st.projections == nout,
                   "%s dt %g: relaxation at every step (%ld energy, %ld gradient evaluations, %ld steps), %ld of %d "
                   "outputs projected", method, dt, st.relax_fn_evals, st.relax_jac_evals, st.steps, st.projections, nout);
    }
    if (yT) {
        memcpy(yT, y, sizeof y);
    }
    eng->free(s);
    return 0;
}

static const double ic[4] = {1.82, 0, M_PI, 0}; /* thesis Figs 2.4-2.9 */

static double maxdiff(const double *a, const double *b)
{
    double d = 0;
    for (int i = 0; i < 4; i++) {
        d = check_max(d, fabs(a[i] - b[i]));
    }
    return d;
}

int main(void)
{
    struct cl_model m;
    double de_on, de_off;
    model_default(&m);

    /* Fehlberg 7(8) at rtol = atol = 1e-6 over 1000 s, outputs every 0.1 s: relaxation keeps E to
     * round-off at every output (measured 1.2e-15), without it the energy drifts (7e-5 with a stop
     * at every output). */
    run(&m, "fehlberg78", 1, 1e-6, 0, 1000, 10000, ic, &de_on, NULL);
    run(&m, "fehlberg78", 0, 1e-6, 0, 1000, 10000, ic, &de_off, NULL);
    check_le(de_on, 1e-13, "fehlberg78 rtol 1e-6, 1000 s, relaxation: max |dE/E0| over 10000 outputs");
    check_true(de_off > 1e-8, "fehlberg78 rtol 1e-6, 1000 s, no relaxation: the energy drifts (max |dE/E0| = %.3g "
               "> 1e-8)", de_off);

    /* With gravity (a conservative effect: its energy and gradient join the system's). */
    struct cl_model mg = m;
    for (int i = 0; m.sys->effects[i].name; i++) {
        if (strcmp(m.sys->effects[i].name, "gravity") == 0) {
            mg.active[0] = &m.sys->effects[i];
            mg.q[0][0] = 9.81;
            mg.n_active = 1;
        }
    }
    run(&mg, "fehlberg78", 1, 1e-6, 0, 200, 2000, ic, &de_on, NULL);
    /* as without gravity: relaxation leaves the rounding of E, a few eps (7.7e-16 measured); 1e-13 = 450 eps */
    check_le(de_on, 1e-13, "fehlberg78 rtol 1e-6, 200 s, gravity on, relaxation: max |dE/E0| over 2000 outputs");

    /* Fixed steps: relaxation keeps the method's order. Errors at T = 10 s against a tight
     * reference (fehlberg78, rtol 1e-13, no relaxation), dt halved twice; the observed order
     * log2(e(dt) / e(dt/2)) within 0.3 of q (each step is r h with r = 1 + O(h^(q-1))). Steps
     * short enough for the asymptotic range and long enough to stay above the reference's error:
     * Heun at dt = 0.002 hits, near t = 2.32 s, a step where d^T (d^2E) d ~ 0 (the spring's E is not
     * convex), r has no solution in [0.8, 1.2] and fixed steps cannot shrink (ARK_RELAX_FAIL). */
    double ref[4];
    run(&m, "fehlberg78", 0, 1e-13, 0, 10, 1, ic, &de_off, ref);
    static const struct {
        const char *name;
        int q;
        double dt;
    } conv[] = {{"heun", 2, 0.0005}, {"rk4", 4, 0.01}, {"cash_karp54", 5, 0.02}};
    for (size_t c = 0; c < sizeof conv / sizeof conv[0]; c++) {
        double err[3], y[4] = {0};
        for (int i = 0; i < 3; i++) {
            run(&m, conv[c].name, 1, 0, conv[c].dt / (1 << i), 10, 100, ic, &de_on, y);
            err[i] = maxdiff(y, ref);
            /* the rounding of E, a few eps (8.5e-16 measured), as above */
            check_le(de_on, 1e-13, "%s dt %g, relaxation: max |dE/E0| over 100 outputs", conv[c].name,
                     conv[c].dt / (1 << i));
        }
        for (int i = 0; i < 2; i++) {
            double q = log2(err[i] / err[i + 1]);
            check_true(fabs(q - conv[c].q) <= 0.3, "%s with relaxation, fixed dt %g -> %g: observed order %.2f "
                       "(errors %.3g, %.3g; want %d +- 0.3)", conv[c].name, conv[c].dt / (1 << i),
                       conv[c].dt / (2 << i), q, err[i], err[i + 1], conv[c].q);
        }
    }

    /* Which methods qualify: the weights decide (SUNDIALS refuses a negative b_i). */
    static const char *const yes[] = {"fehlberg78", "rk4", "heun", "verner65", "cash_karp54", "bs32"};
    static const char *const no[] = {"dop853", "pd87", "vern98", "fehlberg45", "euler", "cvode_bdf", "gsl_rk8pd"};
    for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++) {
        check_true(cl_method_can(cl_registry_method(yes[i]), CL_CAP_RELAXATION), "%s qualifies for relaxation", yes[i]);
    }
    for (size_t i = 0; i < sizeof no / sizeof no[0]; i++) {
        check_true(!cl_method_can(cl_registry_method(no[i]), CL_CAP_RELAXATION), "%s does not qualify", no[i]);
    }
    return check_summary();
}
