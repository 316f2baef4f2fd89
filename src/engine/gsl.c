/* gsl.c - the GSL odeiv2 engine: rk8pd, rkck, rkf45, rk4, msadams with GSL's own
 * step control (gsl_odeiv2_evolve_apply; the error test is a max norm, |err_i| <= atol + rtol
 * |y_i|, where SUNDIALS uses a WRMS norm, up to sqrt(n) looser) or fixed steps.
 * GSL has no dense output: every advance ends exactly at its target time (the last step is
 * shortened), so outputs are exact and output times change the step sequence.
 * GSL has no root finding either. A crossing is a sign change of the surface function between
 * step ends; its time is found by Brent's method (gsl_root_fsolver_brent) on s(x(t)), where x(t)
 * is one step of the same GSL stepper from the exact step start (no interpolant, so to the
 * method's accuracy), and a final step of Henon's system (s as the independent variable) puts it
 * on the surface. A pair of crossings inside one step shows no sign change and is missed; a sign
 * change of s' = a.f between step ends without one of s flags such a step, and is counted. */
#include "engine/engine.h"
#include "engine/methods.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct gslint {
    struct cl_engine_base b;            /* first: model, options, surfaces, counters, crossing */
    gsl_odeiv2_system sys, hsys;        /* the ODE, and Henon's system for crossings */
    gsl_odeiv2_step *step, *hstep;      /* owned */
    gsl_odeiv2_control *con;            /* owned (adaptive only) */
    gsl_odeiv2_evolve *ev;              /* owned */
    gsl_odeiv2_driver *drv;             /* msadams only: multistep steppers need GSL's driver, owned */
    double t, h;                        /* current time, next step */
    long count_done, failed_done;       /* step attempts and failures before the last reset */
    double y[CL_MAX_NEQ];
    double t_prev, y_prev[CL_MAX_NEQ];  /* the start of the last step */
    gsl_odeiv2_step *bstep;             /* stepper for the Brent search, owned */
    gsl_root_fsolver *brent;            /* owned */
    int hk;                             /* the surface Henon's system uses now */
    double g[2 * CL_MAX_SURFACES];      /* s and s' at the current step end */
    long steps;                         /* steps taken (for integrator.max_steps) */
    char note[200];
};

static const gsl_odeiv2_step_type *step_type(enum cl_gsl_stepper v)
{
    switch (v) {
    case CL_GSL_RK8PD: return gsl_odeiv2_step_rk8pd;
    case CL_GSL_RKCK: return gsl_odeiv2_step_rkck;
    case CL_GSL_RKF45: return gsl_odeiv2_step_rkf45;
    case CL_GSL_RK4: return gsl_odeiv2_step_rk4;
    case CL_GSL_MSADAMS: return gsl_odeiv2_step_msadams;
    case CL_GSL_NONE: break;
    }
    return NULL;
}

static int gslint_rhs(double t, const double y[], double f[], void *ud)
{
    return cl_engine_rhs(ud, t, y, f) ? GSL_EBADFUNC : GSL_SUCCESS;
}

/* Henon's system for the surface hk, integrated by GSL's own stepper (hstep). */
static int gslint_henon(double sv, const double z[], double dz[], void *ud)
{
    struct gslint *s = ud;
    (void)sv;
    return cl_engine_henon_rhs(&s->b, &s->b.surf[s->hk], z, dz, &s->b.fail) ? GSL_EBADFUNC : GSL_SUCCESS;
}

static void gslint_free(void *p)
{
    struct gslint *s = p;
    if (!s) {
        return;
    }
    if (s->drv) {
        gsl_odeiv2_driver_free(s->drv); /* frees its own step, control and evolve */
    }
    if (s->ev) {
        gsl_odeiv2_evolve_free(s->ev);
    }
    if (s->con) {
        gsl_odeiv2_control_free(s->con);
    }
    if (s->step) {
        gsl_odeiv2_step_free(s->step);
    }
    if (s->hstep) {
        gsl_odeiv2_step_free(s->hstep);
    }
    if (s->bstep) {
        gsl_odeiv2_step_free(s->bstep);
    }
    if (s->brent) {
        gsl_root_fsolver_free(s->brent);
    }
    free(s);
}

/* Surface values at the start (t0, or a reset): a start exactly on a surface is no crossing (SUNDIALS
 * reports no root at the initial time), so s = 0 there takes the sign s' gives it. */
static int start_roots(struct gslint *s)
{
    int rc = cl_engine_surface_roots(&s->b, s->t, s->y, s->g);
    for (int k = 0; rc == 0 && k < s->b.nsurf; k++) {
        if (s->g[2 * k] == 0.0) {
            s->g[2 * k] = s->g[2 * k + 1];
        }
    }
    return rc;
}

static void *gslint_create(struct cl_model *m, const struct cl_method *meth, const struct cl_integrator_opts *o,
                        double t0, const double *y0, struct cl_error *e)
{
    gsl_set_error_handler_off();
    struct gslint *s = calloc(1, sizeof *s);
    const gsl_odeiv2_step_type *T = step_type((enum cl_gsl_stepper)meth->variant);
    if (!s || !T) {
        free(s);
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the GSL integrator");
        return NULL;
    }
    cl_engine_base_init(&s->b, m, meth, o);
    s->sys = (gsl_odeiv2_system){gslint_rhs, NULL, (size_t)m->neq, &s->b};
    s->hsys = (gsl_odeiv2_system){gslint_henon, NULL, (size_t)m->neq + 1, s};
    if ((o->dt > 0.0 && !cl_method_can(meth, CL_CAP_FIXED_STEP)) || (o->nsurf > 0 && !cl_method_can(meth, CL_CAP_CROSSINGS))) {
        cl_error_set(e, CL_ERR_SCENE, "%s runs through GSL's driver: adaptive steps only, and no "
                                      "crossings (expected no integrator.dt and no section/bifurcation)", meth->name);
        free(s);
        return NULL;
    }
    if (cl_method_can(meth, CL_CAP_MULTISTEP)) { /* multistep steppers need GSL's driver */
        if (!(s->drv = gsl_odeiv2_driver_alloc_y_new(&s->sys, T, o->h0 > 0.0 ? o->h0 : 1e-3, o->atol, o->rtol))) {
            cl_error_set(e, CL_ERR_NOMEM, "cannot allocate the GSL driver");
            free(s);
            return NULL;
        }
        if (gsl_odeiv2_driver_set_nmax(s->drv, (unsigned long)o->max_steps) != GSL_SUCCESS) {
            cl_error_set(e, CL_ERR_SOLVER, "gsl_odeiv2_driver_set_nmax(%ld) failed", o->max_steps);
            gslint_free(s);
            return NULL;
        }
        s->t = t0;
        memcpy(s->y, y0, (size_t)m->neq * sizeof *y0);
        snprintf(s->note, sizeof s->note, "exact (GSL driver: stops at every output)");
        return s;
    }
    if (!(s->step = gsl_odeiv2_step_alloc(T, (size_t)m->neq)) || !(s->ev = gsl_odeiv2_evolve_alloc((size_t)m->neq)) ||
        (o->dt <= 0.0 && !(s->con = gsl_odeiv2_control_y_new(o->atol, o->rtol)))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot allocate the GSL %s stepper", gsl_odeiv2_step_name(s->step));
        gslint_free(s);
        return NULL;
    }
    s->t = t0;
    s->h = o->dt > 0.0 ? o->dt : (o->h0 > 0.0 ? o->h0 : 1e-3);
    memcpy(s->y, y0, (size_t)m->neq * sizeof *y0);
    if (s->b.nsurf > 0) { /* the Henon and Brent steps use the method's own (one-step) stepper */
        if (!(s->hstep = gsl_odeiv2_step_alloc(T, (size_t)m->neq + 1)) ||
            !(s->bstep = gsl_odeiv2_step_alloc(T, (size_t)m->neq)) ||
            !(s->brent = gsl_root_fsolver_alloc(gsl_root_fsolver_brent)) ||
            start_roots(s) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "cannot set up crossings for the GSL engine");
            gslint_free(s);
            return NULL;
        }
    }
    snprintf(s->note, sizeof s->note, "exact (GSL has no dense output: the last step before each output is shortened)%s",
             s->b.nsurf ? "; crossings: step-end sign change + Henon step (pairs inside one step are missed)" : "");
    return s;
}

/* One step of the stepper from the step start to time tau: the state there, in x. */
static int from_start(struct gslint *s, double tau, double *x)
{
    double err[CL_MAX_NEQ];
    memcpy(x, s->y_prev, (size_t)s->b.m->neq * sizeof *x);
    if (tau == s->t_prev) {
        return 0;
    }
    if (gsl_odeiv2_step_reset(s->bstep) != GSL_SUCCESS) {
        return -1;
    }
    return gsl_odeiv2_step_apply(s->bstep, s->t_prev, tau - s->t_prev, x, err, NULL, NULL, &s->sys) == GSL_SUCCESS ? 0 : -1;
}

static double s_at(double tau, void *ud)
{
    struct gslint *s = ud;
    double x[CL_MAX_NEQ];
    if (from_start(s, tau, x) != 0) {
        return NAN;
    }
    return cl_surface_value(&s->b.surf[s->hk], s->b.m->sys->dim, x);
}

/* A crossing of surface k in the last step [t_prev, t]: its time by Brent's method, then one
 * Henon step for the last residual. */
static enum cl_status henon_back(struct gslint *s, int k, struct cl_error *e)
{
    double z[CL_MAX_NEQ + 1], err[CL_MAX_NEQ + 1];
    s->hk = k;
    gsl_function F = {s_at, s};
    double lo = s->t_prev, hi = s->t, tr = hi;
    if (gsl_root_fsolver_set(s->brent, &F, lo, hi) == GSL_SUCCESS) {
        for (int it = 0; it < 100; it++) {
            if (gsl_root_fsolver_iterate(s->brent) != GSL_SUCCESS) {
                break;
            }
            tr = gsl_root_fsolver_root(s->brent);
            lo = gsl_root_fsolver_x_lower(s->brent);
            hi = gsl_root_fsolver_x_upper(s->brent);
            if (gsl_root_test_interval(lo, hi, 0.0, 4 * 2.2e-16) == GSL_SUCCESS) {
                break;
            }
        }
    }
    z[0] = tr;
    /* when f failed or an interrupt arrived, say which (the RHS's own message, as the main loop
     * does), not that the refinement failed */
    if (from_start(s, tr, z + 1) != 0) {
        if (s->b.fail.code || cl_model_interrupted(s->b.m)) {
            return cl_engine_rhs_error(&s->b, s->t, s->y, e);
        }
        return cl_error_set(e, CL_ERR_SOLVER, "GSL: locating the crossing near t = %.17g failed", s->t);
    }
    double sv = cl_surface_value(&s->b.surf[k], s->b.m->sys->dim, z + 1);
    double ds = -sv;
    if (gsl_odeiv2_step_reset(s->hstep) != GSL_SUCCESS ||
        (ds != 0.0 && gsl_odeiv2_step_apply(s->hstep, sv, ds, z, err, NULL, NULL, &s->hsys) != GSL_SUCCESS)) {
        if (s->b.fail.code || cl_model_interrupted(s->b.m)) {
            return cl_engine_rhs_error(&s->b, s->t, s->y, e);
        }
        return cl_error_set(e, CL_ERR_SOLVER, "GSL: the Henon step onto the surface failed at t = %.17g", s->t);
    }
    s->b.crossing.t = z[0];
    memcpy(s->b.crossing.y, z + 1, (size_t)s->b.m->neq * sizeof *z);
    return CL_OK;
}

static enum cl_status gslint_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    struct gslint *s = p;
    int status;
    s->b.have_crossing = 0;
    if (s->drv) {
        status = gsl_odeiv2_driver_apply(s->drv, &s->t, tout, s->y);
        if (status != GSL_SUCCESS) {
            char st[512];
            if (s->b.fail.code) {
                return cl_engine_rhs_error(&s->b, s->t, s->y, e);
            }
            cl_model_format_state(s->b.m, s->y, st, sizeof st);
            return cl_error_set(e, CL_ERR_SOLVER, "GSL msadams failed (%s) at t = %.17g (%s)%s", gsl_strerror(status),
                                s->t, st, status == GSL_EMAXITER ? "; integrator.max_steps reached" : "");
        }
        *t = s->t;
        memcpy(y, s->y, (size_t)s->b.m->neq * sizeof *y);
        return CL_OK;
    }
    while (s->t < tout) {
        if (cl_engine_steps_left(&s->b, s->steps) <= 0) {
            return cl_engine_budget_error(&s->b, s->t, s->h, s->y,
                                          "; if that step is tiny the problem is stiff: try integrator.method = cvode_bdf", e);
        }
        double gprev[2 * CL_MAX_SURFACES];
        memcpy(gprev, s->g, sizeof gprev);
        s->t_prev = s->t;
        memcpy(s->y_prev, s->y, (size_t)s->b.m->neq * sizeof *s->y);
        if (s->b.o.dt > 0.0) {
            double h = fmin(s->b.o.dt, tout - s->t);
            status = gsl_odeiv2_evolve_apply_fixed_step(s->ev, NULL, s->step, &s->sys, &s->t, h, s->y);
        } else {
            status = gsl_odeiv2_evolve_apply(s->ev, s->con, s->step, &s->sys, &s->t, tout, &s->h, s->y);
        }
        if (status != GSL_SUCCESS) {
            if (s->b.fail.code) {
                return cl_engine_rhs_error(&s->b, s->t, s->y, e);
            }
            char st[512];
            cl_model_format_state(s->b.m, s->y, st, sizeof st);
            return cl_error_set(e, CL_ERR_SOLVER, "GSL %s failed (%s) at t = %.17g, step %.3g (%s)",
                                gsl_odeiv2_step_name(s->step), gsl_strerror(status), s->t, s->h, st);
        }
        s->steps++;
        if (s->b.nsurf) {
            int rc = cl_engine_surface_roots(&s->b, s->t, s->y, s->g);
            if (rc != 0) {
                return cl_model_rhs_error(s->b.m, rc, s->t, s->y, e);
            }
            for (int k = 0; k < s->b.nsurf; k++) {
                int crossed = (gprev[2 * k] <= 0.0) != (s->g[2 * k] <= 0.0);
                if (!crossed && (gprev[2 * k + 1] > 0.0) != (s->g[2 * k + 1] > 0.0)) {
                    s->b.suspect++; /* s has an extremum in this step: it may have dipped through 0 and back */
                }
                if (crossed) {
                    enum cl_status st = henon_back(s, k, e);
                    if (st != CL_OK) {
                        return st;
                    }
                    /* s went from <= 0 to > 0: up */
                    cl_engine_crossing_record(&s->b, k, s->g[2 * k] > 0 ? 1 : -1, t, y);
                    return CL_OK; /* the integrator already stands at the step end */
                }
            }
        }
    }
    *t = s->t;
    memcpy(y, s->y, (size_t)s->b.m->neq * sizeof *y);
    return CL_OK;
}

static enum cl_status gslint_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct gslint *s = p;
    const gsl_odeiv2_evolve *ev = s->drv ? s->drv->e : s->ev;
    s->count_done += (long)ev->count; /* GSL's reset zeroes its counters */
    s->failed_done += (long)ev->failed_steps;
    s->t = t;
    memcpy(s->y, y, (size_t)s->b.m->neq * sizeof *y);
    if (s->drv) {
        if (gsl_odeiv2_driver_reset(s->drv) != GSL_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "gsl_odeiv2_driver_reset at t = %.17g failed", t);
        }
        return CL_OK;
    }
    if (gsl_odeiv2_evolve_reset(s->ev) != GSL_SUCCESS || gsl_odeiv2_step_reset(s->step) != GSL_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "gsl_odeiv2_evolve_reset or gsl_odeiv2_step_reset at t = %.17g failed", t);
    }
    int rc = s->b.nsurf ? start_roots(s) : 0;
    return rc ? cl_model_rhs_error(s->b.m, rc, s->t, s->y, e) : CL_OK;
}

static void gslint_stats(void *p, struct cl_stats *st)
{
    struct gslint *s = p;
    cl_engine_stats_base(&s->b, st);
    const gsl_odeiv2_evolve *ev = s->drv ? s->drv->e : s->ev;
    st->attempts = s->count_done + (long)ev->count;
    st->failed = s->failed_done + (long)ev->failed_steps;
    st->steps = st->attempts - st->failed;
    st->last_step = s->h;
}

static const char *gslint_note(void *p)
{
    return ((struct gslint *)p)->note;
}

const struct cl_engine cl_engine_gsl = {
    .name = "gsl",
    .doc = "GSL odeiv2 (evolve/control/step), max-norm error test, no dense output, no root finding",
    .create = gslint_create,
    .advance = gslint_advance,
    .crossing = cl_engine_crossing,
    .reset = gslint_reset,
    .stats = gslint_stats,
    .free = gslint_free,
    .output_note = gslint_note,
};
