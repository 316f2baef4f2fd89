/* engine.c - the plumbing the four engines (ERKStep, SPRKStep, CVODE, GSL) share (engine.h): their
 * common state, the bodies of the RHS and root callbacks, the acceptance of a crossing (Henon step,
 * tangency rule, counters), the step-budget and RHS-failure messages, and the counters every engine
 * reports.
 *
 * Why two root functions per surface: a step-end sign test misses a pair of crossings inside
 * one step (s dips through zero and back). Between two such crossings s has an extremum, where
 * s' = a . f changes sign; making s' a root function splits the step there, so each part holds
 * at most one sign change of s (docs/sections.md, "Root functions": 531 of 531 crossings instead of 525). */
#include "engine/engine.h"
#include "util.h"

#include <math.h>
#include <sundials/sundials_errors.h>
#include <stdio.h>
#include <string.h>

void cl_engine_base_init(struct cl_engine_base *b, struct cl_model *m, const struct cl_method *meth,
                         const struct cl_integrator_opts *o)
{
    memset(b, 0, sizeof *b);
    b->m = m;
    b->meth = meth;
    b->o = *o;
    b->nrhs0 = m->nrhs;
    if (o->nsurf > 0) {
        b->nsurf = o->nsurf < CL_MAX_SURFACES ? o->nsurf : CL_MAX_SURFACES;
        memcpy(b->surf, o->surf, (size_t)b->nsurf * sizeof *b->surf);
    }
}

int cl_engine_surface_roots(struct cl_engine_base *b, double t, const double *x, double *g)
{
    struct cl_model *m = b->m;
    const struct cl_system *sys = m->sys;
    const struct cl_surface *S = b->surf;
    int n = b->nsurf;
    int kinematic = 1; /* every surface on rows with dy_i/dt = y_j: s' without f */
    for (int k = 0; k < n; k++) {
        kinematic = kinematic && S[k].kinematic;
    }
    double f[CL_MAX_NEQ];
    if (kinematic) {
        if (cl_model_interrupted(m)) {
            return 2;
        }
        for (int i = 0; i < sys->dim; i++) {
            f[i] = sys->rate_of[i] >= 0 ? x[sys->rate_of[i]] : 0.0;
        }
    } else {
        int rc = cl_model_rhs(t, x, f, m);
        if (rc != 0) {
            return rc;
        }
    }
    for (int k = 0; k < n; k++) {
        g[2 * k] = cl_surface_value(&S[k], sys->dim, x);
        g[2 * k + 1] = cl_util_dot(S[k].a, f, sys->dim);
    }
    return 0;
}

int cl_engine_roots(struct cl_engine_base *b, double t, const double *x, double *g)
{
    b->root_evals++;
    int rc = cl_engine_surface_roots(b, t, x, g);
    cl_model_failure_note(&b->fail, rc, t, x, b->m->neq);
    return rc;
}

int cl_engine_which(const int *rootinfo, int nsurf)
{
    for (int k = 0; k < nsurf; k++) {
        if (rootinfo[2 * k] != 0) {
            return k;
        }
    }
    return -1;
}

int cl_engine_henon_rhs(struct cl_engine_base *b, const struct cl_surface *S, const double *z, double *dz,
                        struct cl_rhs_failure *fail)
{
    struct cl_model *m = b->m;
    double f[CL_MAX_NEQ];
    int rc = cl_model_rhs(z[0], z + 1, f, m);
    if (rc != 0) {
        if (fail) {
            cl_model_failure_note(fail, rc, z[0], z + 1, m->neq);
        }
        return -1;
    }
    double sd = cl_util_dot(S->a, f, m->sys->dim);
    if (sd == 0.0 || !isfinite(sd)) {
        return -1;
    }
    dz[0] = 1.0 / sd;
    for (int i = 0; i < m->neq; i++) {
        dz[i + 1] = f[i] / sd;
    }
    return 0;
}

int cl_engine_henon(struct cl_engine_base *b, int k, double *t, double *x)
{
    struct cl_model *m = b->m;
    const struct cl_surface *S = &b->surf[k];
    int n = m->neq + 1;
    double z[CL_MAX_NEQ + 1], k1[CL_MAX_NEQ + 1], k2[CL_MAX_NEQ + 1], k3[CL_MAX_NEQ + 1],
        k4[CL_MAX_NEQ + 1], w[CL_MAX_NEQ + 1];
    z[0] = *t;
    memcpy(z + 1, x, (size_t)m->neq * sizeof *x);
    double h = -cl_surface_value(S, m->sys->dim, x);
    if (h == 0.0) {
        return 0;
    }
    if (cl_engine_henon_rhs(b, S, z, k1, NULL) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        w[i] = z[i] + 0.5 * h * k1[i];
    }
    if (cl_engine_henon_rhs(b, S, w, k2, NULL) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        w[i] = z[i] + 0.5 * h * k2[i];
    }
    if (cl_engine_henon_rhs(b, S, w, k3, NULL) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        w[i] = z[i] + h * k3[i];
    }
    if (cl_engine_henon_rhs(b, S, w, k4, NULL) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    *t = z[0];
    memcpy(x, z + 1, (size_t)m->neq * sizeof *x);
    return 0;
}

int cl_engine_accept_crossing(struct cl_engine_base *b, int k, int direction, double t_root, double h,
                              double *t, double *y)
{
    struct cl_crossing *c = &b->crossing;
    if (cl_engine_henon(b, k, &c->t, c->y) != 0 || fabs(c->t - t_root) > fabs(h)) {
        b->grazing++; /* s' = 0 at the root (a tangency the interpolant took for a crossing) */
        return 0;
    }
    cl_engine_crossing_record(b, k, direction, t, y);
    return 1;
}

void cl_engine_crossing_record(struct cl_engine_base *b, int k, int direction, double *t, double *y)
{
    struct cl_crossing *c = &b->crossing;
    c->residual = fabs(cl_surface_value(&b->surf[k], b->m->sys->dim, c->y));
    c->surface = k;
    c->direction = direction;
    b->have_crossing = 1;
    b->ncross++;
    *t = c->t;
    memcpy(y, c->y, (size_t)b->m->neq * sizeof *y);
}

int cl_engine_crossing(void *state, struct cl_crossing *c)
{
    const struct cl_engine_base *b = state;
    if (b->have_crossing) {
        *c = b->crossing;
    }
    return b->have_crossing;
}

long cl_engine_steps_left(const struct cl_engine_base *b, long taken)
{
    return b->o.max_steps - taken;
}

enum cl_status cl_engine_budget_error(const struct cl_engine_base *b, double t, double h, const double *y,
                                      const char *advice, struct cl_error *e)
{
    char st[512] = "";
    if (y) {
        cl_model_format_state(b->m, y, st, sizeof st);
    }
    return cl_error_set(e, CL_ERR_SOLVER,
                        "step budget exhausted: integrator.max_steps = %ld steps taken, the run got to t = %.17g "
                        "with step size %.3g (%s)%s",
                        b->o.max_steps, t, h, st, advice);
}

static int all_finite(double t, const double *y, int n)
{
    int ok = isfinite(t);
    for (int i = 0; i < n; i++) {
        ok = ok && isfinite(y[i]);
    }
    return ok;
}

enum cl_status cl_engine_rhs_error(const struct cl_engine_base *b, double t, const double *y,
                                   struct cl_error *e)
{
    int n = b->m->neq;
    if (b->fail.code == 1 && !all_finite(b->fail.t, b->fail.y, n) && isfinite(t) && (!y || !all_finite(t, y, n))) {
        return cl_error_set(e, CL_ERR_SOLVER, "%s: a step from t = %.17g reached values that are not finite (the "
                            "right-hand side overflowed: are the parameters far too large?)", b->m->sys->name, t);
    }
    if (b->fail.code == 1 && !all_finite(b->fail.t, b->fail.y, n) && y && all_finite(t, y, n)) {
        /* f failed at a point made of NaN or Inf: not a state of the run, but a trial step from (t, y)
         * after f overflowed. Say where the run was and what f is there. */
        char st[512];
        double f[CL_MAX_NEQ];
        int rc = cl_model_rhs(t, y, f, b->m), bad = -1;
        for (int i = 0; i < n && rc == 0 && bad < 0; i++) {
            bad = isfinite(f[i]) ? -1 : i;
        }
        cl_model_format_state(b->m, y, st, sizeof st);
        if (bad >= 0 && bad < b->m->sys->dim) {
            return cl_error_set(e, CL_ERR_SOLVER, "%s: the right-hand side is not finite at t = %.17g (%s): d %s/dt = "
                                "%g (beyond the range of a double: are the parameters far too large?)", b->m->sys->name,
                                t, st, b->m->sys->state_names[bad], f[bad]);
        }
        return cl_error_set(e, CL_ERR_SOLVER, "%s: a step from t = %.17g (%s) reached values that are not finite "
                            "(the right-hand side overflowed; are the parameters far too large?)", b->m->sys->name, t, st);
    }
    if (b->fail.code) {
        return cl_model_rhs_error(b->m, b->fail.code, b->fail.t, b->fail.y, e);
    }
    return cl_model_rhs_error(b->m, 2, t, y, e); /* 2: interrupted (cl_model_rhs) */
}

static void errhandler(int line, const char *func, const char *file, const char *msg, SUNErrCode code, void *base,
                       SUNContext ctx)
{
    struct cl_engine_base *b = base;
    (void)line;
    (void)file;
    (void)code;
    (void)ctx;
    snprintf(b->solver_msg, sizeof b->solver_msg, "%s: %s", func, msg);
}

int cl_engine_context(struct cl_engine_base *b, SUNContext *ctx)
{
    *ctx = NULL;
    /* (SUNDIALS' logger is compiled out: dev/build-sundials, SUNDIALS_LOGGING_LEVEL=0) */
    if (SUNContext_Create(SUN_COMM_NULL, ctx) != SUN_SUCCESS || SUNContext_ClearErrHandlers(*ctx) != SUN_SUCCESS ||
        SUNContext_PushErrHandler(*ctx, errhandler, b) != SUN_SUCCESS) {
        if (*ctx) {
            SUNContext_Free(ctx);
        }
        return -1;
    }
    return 0;
}

void cl_engine_stats_base(const struct cl_engine_base *b, struct cl_stats *st)
{
    memset(st, 0, sizeof *st);
    st->rhs_evals = b->m->nrhs - b->nrhs0;
    st->root_evals = b->root_evals;
    st->crossings = b->ncross;
    st->grazing = b->grazing;
    st->suspect = b->suspect;
}
