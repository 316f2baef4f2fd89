/* test_energy.c - conservation laws and convergence on the spring pendulum (thesis §2.3):
 * DOP853 keeps the energy, Heun's energy error scales like dt^2, the energy balance
 * E - E0 - W holds with damping and drive, two independent high-order methods agree, and
 * gravity (conservative) keeps the total energy. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "model_default.h"

#include <string.h>

static void enable(struct cl_model *m, const char *name, double q0, double q1)
{
    for (int i = 0; m->sys->effects[i].name; i++) {
        if (strcmp(m->sys->effects[i].name, name) == 0) {
            m->active[m->n_active] = &m->sys->effects[i];
            m->q[m->n_active][0] = q0;
            m->q[m->n_active][1] = q1;
            m->n_active++;
        }
    }
}

/* Max over nout outputs in (0, T] of |E - E0| / |E0| and of |E - E0 - W| / |E0|. */
static int energy_errors(struct cl_model *m, const char *method, double rtol, double dt, double T,
                         int nout, const double *y0, double *rel, double *balance, double *yT)
{
    const struct cl_method *meth = cl_registry_method(method);
    if (!meth) {
        check_true(0, "method %s is registered", method);
        *rel = *balance = NAN;
        return -1;
    }
    const struct cl_engine *eng = meth->engine;
    struct cl_integrator_opts o = {.rtol = rtol, .atol = rtol, .dt = dt, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    double y[5] = {0}, t;
    memcpy(y, y0, 4 * sizeof *y);
    double E0 = cl_model_energy(m, y);
    /* A failed run is a failed check, and leaves NaN (which fails every later bound) rather than
     * the numbers of the previous call. */
    *rel = *balance = NAN;
    if (yT) {
        for (int i = 0; i < 4; i++) {
            yT[i] = NAN;
        }
    }
    void *s = eng->create(m, meth, &o, 0.0, y, &e);
    if (!s) {
        check_true(0, "%s: create: %s", method, e.msg);
        return -1;
    }
    *rel = 0;
    *balance = 0;
    for (int k = 1; k <= nout; k++) {
        if (eng->advance(s, T * k / nout, &t, y, &e) != CL_OK) {
            check_true(0, "%s: advance to t = %g: %s", method, T * k / nout, e.msg);
            *rel = *balance = NAN;
            eng->free(s);
            return -1;
        }
        double E = cl_model_energy(m, y);
        *rel = check_max(*rel, fabs(E - E0) / fabs(E0));
        if (m->with_work) {
            *balance = check_max(*balance, fabs(E - E0 - y[4]) / fabs(E0));
        }
    }
    if (yT) {
        memcpy(yT, y, 4 * sizeof *y);
    }
    eng->free(s);
    return 0;
}

static const double ic26[4] = {1.82, 0, M_PI, 0}; /* thesis Figs 2.4-2.9 */

int main(void)
{
    struct cl_model m;
    double rel, bal, r[3];

    /* DOP853 at 1e-10: the thesis's Fig 2.7 shows ~1e-10; bound 1e-9 over 40 s. */
    model_default(&m);
    energy_errors(&m, "dop853", 1e-10, 0, 40, 1000, ic26, &rel, &bal, NULL);
    check_le(rel, 1e-9, "dop853 rtol=atol=1e-10, 40 s: max |dE/E0|");

    /* Heun at fixed dt: a second-order method's energy error scales like dt^2 once dt is in the
     * asymptotic range. (For dt >= 0.01 the error scales like dt^3 here: the leading energy
     * error of RK2 on the near-linear oscillation is of order (h w)^4 per step, as for the
     * harmonic oscillator, |R(ihw)|^2 = 1 + (hw)^4/4; the dt^2 term takes over below ~0.002.) */
    for (int i = 0; i < 3; i++) {
        energy_errors(&m, "heun", 0, 0.001 / (1 << i), 10, 250, ic26, &r[i], &bal, NULL);
    }
    printf("heun max |dE/E0| over 10 s: dt 0.001 %.3e, 0.0005 %.3e, 0.00025 %.3e\n", r[0], r[1], r[2]);
    /* ratio 2^2 = 4 plus the share of the dt^3 term (above), still ~10 % at dt = 0.001 (4.37 measured); 20 %
     * holds it and fails the neighbouring orders (ratio 2 or 8) */
    check_rel(r[0] / r[1], 4.0, 0.2, "heun: halving dt 0.001 -> 0.0005 divides the energy error by 4");
    check_rel(r[1] / r[2], 4.0, 0.2, "heun: halving dt 0.0005 -> 0.00025 divides the energy error by 4");

    /* Damping and drive: the energy changes, but E - E0 - W stays at the tolerance, and
     * shrinks with it (W integrated as one extra state). */
    double b[2];
    for (int i = 0; i < 2; i++) {
        model_default(&m);
        enable(&m, "damping", 0.3, 0.2);
        enable(&m, "drive", 1.5, 2.385);
        m.with_work = 1;
        m.neq = 5;
        energy_errors(&m, "dop853", i ? 1e-11 : 1e-8, 0, 40, 400, ic26, &rel, &b[i], NULL);
        printf("damping + drive, rtol %g: max |E - E0|/|E0| = %.3e (not conserved), max |E - E0 - W|/|E0| = %.3e\n",
               i ? 1e-11 : 1e-8, rel, b[i]);
        if (i == 0) {
            check_true(rel > 1e-2, "damping + drive change the energy (|dE/E0| = %.2e)", rel);
        }
    }
    /* tolerance proportionality: the global error is C rtol, C the error growth over 40 s of this regular
     * damped orbit, well below 100 (0.014 and 5e-4 measured) */
    check_le(b[0], 100 * 1e-8, "energy balance E - E0 - W at rtol 1e-8, within 100 x rtol");
    check_le(b[1], 100 * 1e-11, "energy balance E - E0 - W at rtol 1e-11, within 100 x rtol");

    /* Gravity is conservative: the total energy (with the gravitational potential) is kept. */
    model_default(&m);
    enable(&m, "gravity", 9.81, 0.3);
    energy_errors(&m, "dop853", 1e-10, 0, 40, 400, ic26, &rel, &bal, NULL);
    check_le(rel, 1e-9, "gravity on: dop853 1e-10 keeps E = T + V + V_g to 1e-9 over 40 s");

    /* Two different high-order methods at 1e-12 agree at t = 10. */
    double ya[4], yb[4], yc[4];
    model_default(&m);
    energy_errors(&m, "dop853", 1e-12, 0, 10, 1, ic26, &rel, &bal, ya);
    energy_errors(&m, "fehlberg78", 1e-12, 0, 10, 1, ic26, &rel, &bal, yb);
    energy_errors(&m, "verner65", 1e-12, 0, 10, 1, ic26, &rel, &bal, yc);
    double dab = 0, dac = 0;
    for (int i = 0; i < 4; i++) {
        dab = check_max(dab, fabs(ya[i] - yb[i]));
        dac = check_max(dac, fabs(ya[i] - yc[i]));
    }
    /* each is within its global error of the exact state: on a regular orbit the ~1e3 local errors of 1e-12
     * add at most linearly, 1e-9; 1e-8 leaves a factor 10 (5e-11 measured) */
    check_le(dab, 1e-8, "dop853 and fehlberg78 at 1e-12 agree at t = 10 (max abs state difference)");
    check_le(dac, 1e-8, "dop853 and verner65 at 1e-12 agree at t = 10 (max abs state difference)");

    /* CVODE: Adams and BDF reach the same state and keep the energy at their tolerance. */
    energy_errors(&m, "cvode_adams", 1e-11, 0, 10, 100, ic26, &rel, &bal, yb);
    /* Adams' variable order keeps its global error at ~50 rtol here (4.8e-10 measured); bound 1000 rtol */
    check_le(rel, 1e-8, "cvode_adams rtol 1e-11: max |dE/E0| over 10 s");
    dab = 0;
    for (int i = 0; i < 4; i++) {
        dab = check_max(dab, fabs(ya[i] - yb[i]));
    }
    /* the state errors of the two, ~the energy error's 1e-9 (3.2e-9 measured): 1e-7 leaves a factor 30 */
    check_le(dab, 1e-7, "cvode_adams 1e-11 agrees with dop853 1e-12 at t = 10");
    energy_errors(&m, "cvode_bdf", 1e-10, 0, 10, 100, ic26, &rel, &bal, yb);
    /* BDF orders 3-5 are not stable on the imaginary axis: an undamped oscillation drifts in energy beyond
     * the tolerance (1.7e-8 measured; 5e-6 for the stiff spring of hard.sh), so 1e4 rtol */
    check_le(rel, 1e-6, "cvode_bdf rtol 1e-10 (analytic Jacobian): max |dE/E0| over 10 s");
    return check_summary();
}
