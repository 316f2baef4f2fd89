/* integrator_arkode_erk.c - the ARKODE ERKStep engine: explicit Runge-Kutta tables, adaptive
 * (embedded error estimate, WRMS norm, rtol/atol) or fixed step (integrator.dt).
 * Every table goes through cl_tableau_fsal_fix (the SUNDIALS 6.4.1 false-FSAL bug, methods.c).
 * Outputs: either ERKStep's Hermite interpolant at the maximum degree min(q-1, 5), or, with
 * exact outputs, a stop time at every output and Hermite degree 3 (degrees 4-5 cost extra RHS
 * evaluations that the stop time makes useless; NOTES-SUNDIALS §2). */
#include "chaoslab.h"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <sundials/sundials_nvector.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

struct erk {
    SUNContext ctx;           /* owned */
    void *mem;                /* ERKStep memory, owned */
    N_Vector y;               /* working state, owned */
    struct cl_model *m;       /* not owned */
    const struct cl_method *meth;
    struct cl_integrator_opts o;
    char solver_msg[512];     /* last message ARKODE reported */
    struct cl_rhs_failure fail; /* the first failure of f */
    int fsal_fixed;           /* 1 when the false-FSAL workaround changed the table */
    char note[256];
    struct cl_surface surf[CL_MAX_SURFACES]; /* surfaces of section (copies) */
    int nsurf;
    void *helper;             /* second ERKStep that re-integrates to each crossing, owned */
    N_Vector yh;              /* its vector, owned */
    ARKodeButcherTable table; /* the table both use, owned */
    long root_evals;          /* root-function evaluations */
    long nrhs0;               /* m->nrhs at creation */
    int have_crossing;        /* the last advance stopped at a crossing */
    long ncross;              /* crossings returned */
    long grazing;             /* roots rejected as tangencies */
    struct cl_crossing crossing;
};

static int erk_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    struct erk *s = ud;
    int rc = cl_model_rhs(t, cl_nvector_data(y), cl_nvector_data(ydot), s->m);
    if (rc != 0) {
        cl_rhs_failure_note(&s->fail, rc, t, cl_nvector_data(y), s->m->neq);
        return -1; /* unrecoverable: f is undefined there */
    }
    return 0;
}

/* Error weights 1 / (rtol |y_i| + atol): ARKODE's own (arkEwtSetSS) in one pass instead of four
 * vector operations (abs, scale, add constant, invert), the same floating-point result. */
static int erk_ewt(N_Vector y, N_Vector w, void *ud)
{
    struct erk *s = ud;
    const double *yd = cl_nvector_data(y);
    double *wd = cl_nvector_data(w);
    for (int i = 0; i < s->m->neq; i++) {
        double d = s->o.rtol * fabs(yd[i]) + s->o.atol;
        if (!(d > 0.0)) {
            return -1;
        }
        wd[i] = 1.0 / d;
    }
    return 0;
}

static int erk_g(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    struct erk *s = ud;
    s->root_evals++;
    int rc = cl_surface_roots(s->m, s->surf, s->nsurf, t, cl_nvector_data(y), g);
    cl_rhs_failure_note(&s->fail, rc, t, cl_nvector_data(y), s->m->neq);
    return rc ? -1 : 0;
}

static void erk_errhandler(int code, const char *module, const char *function, char *msg,
                           void *ud)
{
    struct erk *s = ud;
    (void)code;
    (void)module;
    snprintf(s->solver_msg, sizeof s->solver_msg, "%s: %s", function, msg);
}

static void erk_free(void *p)
{
    struct erk *s = p;
    if (!s) {
        return;
    }
    if (s->mem) {
        ERKStepFree(&s->mem);
    }
    if (s->helper) {
        ERKStepFree(&s->helper);
    }
    if (s->table) {
        ARKodeButcherTable_Free(s->table);
    }
    if (s->yh) {
        N_VDestroy(s->yh);
    }
    if (s->y) {
        N_VDestroy(s->y);
    }
    if (s->ctx) {
        SUNContext_Free(&s->ctx);
    }
    free(s);
}

/* The method's table as a cl_tableau copy (built-in tables are loaded from ARKODE). */
static int load_table(const struct cl_method *meth, struct cl_tableau *t, int *fixed)
{
    if (meth->tab) {
        return cl_tableau_fsal_fix(meth->tab, t, fixed);
    }
    ARKodeButcherTable B = ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)meth->arkode_table);
    if (!B) {
        return -1;
    }
    int s = B->stages;
    double *A = malloc((size_t)(s * s) * sizeof *A);
    if (!A) {
        ARKodeButcherTable_Free(B);
        return -1;
    }
    for (int i = 0; i < s; i++) {
        for (int j = 0; j < s; j++) {
            A[i * s + j] = B->A[i][j];
        }
    }
    struct cl_tableau in = {s, B->q, B->p, B->c, A, B->b, B->p > 0 ? B->d : NULL};
    int rc = cl_tableau_fsal_fix(&in, t, fixed);
    free(A);
    ARKodeButcherTable_Free(B);
    return rc;
}

static void *erk_create(struct cl_model *m, const struct cl_method *meth,
                        const struct cl_integrator_opts *o, double t0, const double *y0,
                        struct cl_error *e)
{
    struct erk *s = calloc(1, sizeof *s);
    struct cl_tableau tab = {0};
    ARKodeButcherTable B = NULL;
    int flag = 0;
    if (!s) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory creating the ARKODE integrator");
        return NULL;
    }
    s->m = m;
    s->nrhs0 = m->nrhs;
    s->meth = meth;
    s->o = *o;
    if (SUNContext_Create(NULL, &s->ctx) != 0 || !(s->y = cl_nvector_new(m->neq, s->ctx))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the SUNDIALS context or vector");
        goto fail;
    }
    memcpy(cl_nvector_data(s->y), y0, (size_t)m->neq * sizeof(double));
    if (!(s->mem = ERKStepCreate(erk_rhs, t0, s->y, s->ctx))) {
        cl_error_set(e, CL_ERR_SOLVER, "ERKStepCreate failed");
        goto fail;
    }
    ERKStepSetErrHandlerFn(s->mem, erk_errhandler, s);
    ERKStepSetUserData(s->mem, s);
    if (load_table(meth, &tab, &s->fsal_fixed) != 0 ||
        !(B = ARKodeButcherTable_Create(tab.s, tab.q, tab.p, (double *)tab.c, (double *)tab.A,
                                        (double *)tab.b, (double *)tab.d))) {
        cl_error_set(e, CL_ERR_SOLVER, "cannot build the Butcher table of %s", meth->name);
        goto fail;
    }
    if ((flag = ERKStepSetTable(s->mem, B)) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "ERKStepSetTable(%s) failed: %s", meth->name, s->solver_msg);
        goto fail;
    }
    if (o->dt > 0.0) {
        flag = ERKStepSetFixedStep(s->mem, o->dt);
    } else if (tab.p <= 0) {
        cl_error_set(e, CL_ERR_SCENE,
                     "method %s has no embedded error estimate, so it cannot adapt its step: "
                     "set integrator.dt for fixed steps",
                     meth->name);
        goto fail;
    } else {
        flag = ERKStepWFtolerances(s->mem, erk_ewt);
    }
    if (flag != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "setting the step mode failed: %s", s->solver_msg);
        goto fail;
    }
    int degree = meth->q - 1 < 5 ? meth->q - 1 : 5;
    if (o->exact_outputs && degree > 3) {
        degree = 3;
    }
    if (degree < 1) {
        degree = 1;
    }
    ERKStepSetInterpolantDegree(s->mem, degree);
    ERKStepSetMaxNumSteps(s->mem, o->max_steps);
    if (o->h0 > 0.0 && o->dt <= 0.0) {
        ERKStepSetInitStep(s->mem, o->h0);
    }
    snprintf(s->note, sizeof s->note, "%s%s, Hermite degree %d",
             o->exact_outputs ? "exact (stop time at every output)" : "interpolated",
             s->fsal_fixed ? "; false-FSAL workaround: one FSAL stage appended" : "", degree);
    if (o->nsurf > 0) {
        int dirs[2 * CL_MAX_SURFACES] = {0};
        s->nsurf = o->nsurf < CL_MAX_SURFACES ? o->nsurf : CL_MAX_SURFACES;
        memcpy(s->surf, o->surf, (size_t)s->nsurf * sizeof *s->surf);
        if (ERKStepRootInit(s->mem, 2 * s->nsurf, erk_g) != 0 ||
            ERKStepSetRootDirection(s->mem, dirs) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "ERKStepRootInit failed: %s", s->solver_msg);
            goto fail;
        }
        ERKStepSetNoInactiveRootWarn(s->mem);
    }
    s->table = B;
    cl_tableau_free(&tab);
    return s;
fail:
    if (B) {
        ARKodeButcherTable_Free(B);
    }
    if (tab.c) {
        cl_tableau_free(&tab);
    }
    erk_free(s);
    return NULL;
}

/* Put a root ERKStep reported onto the true trajectory: re-integrate from the exact start of
 * the step that holds it (y_n from the interpolant at tau = -1, exact) to t_root with a second
 * ERKStep and a stop time, then one Henon step onto the surface (NOTES-SUNDIALS §3, recipe B:
 * crossings to 1e-15..1e-12 instead of the interpolant's 1e-10..4e-8). */
static enum cl_status refine(struct erk *s, int k, double troot, int *tangency, struct cl_error *e)
{
    *tangency = 0;
    double tcur = 0, h = 0, tr = 0;
    int neq = s->m->neq;
    ERKStepGetCurrentTime(s->mem, &tcur);
    ERKStepGetLastStep(s->mem, &h);
    if (!s->helper) {
        if (!(s->yh = N_VClone(s->y)) || !(s->helper = ERKStepCreate(erk_rhs, tcur - h, s->y, s->ctx))) {
            return cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator");
        }
        ERKStepSetErrHandlerFn(s->helper, erk_errhandler, s);
        ERKStepSetUserData(s->helper, s);
        ERKStepSetTable(s->helper, s->table);
        if (s->o.dt > 0.0) {
            ERKStepSetFixedStep(s->helper, s->o.dt);
        } else {
            ERKStepSStolerances(s->helper, s->o.rtol, s->o.atol);
        }
        ERKStepSetInterpolantDegree(s->helper, 3);
        ERKStepSetMaxNumSteps(s->helper, -1);
    }
    ERKStepGetDky(s->mem, tcur - h, 0, s->yh);
    ERKStepReset(s->helper, tcur - h, s->yh);
    if (s->o.dt > 0.0) {
        ERKStepSetFixedStep(s->helper, s->o.dt);
    }
    double *yc = s->crossing.y;
    if (troot > tcur - h) {
        ERKStepSetStopTime(s->helper, troot);
        int flag = ERKStepEvolve(s->helper, troot, s->yh, &tr, ARK_NORMAL);
        if (flag < 0) {
            if (s->fail.code) { /* an interrupt, or f undefined: say which, as erk_advance does */
                return cl_model_rhs_error(s->m, s->fail.code, s->fail.t, s->fail.y, e);
            }
            return cl_error_set(e, CL_ERR_SOLVER, "re-integrating to the crossing at t = %.17g failed: %s",
                                troot, s->solver_msg);
        }
    }
    memcpy(yc, cl_nvector_data(s->yh), (size_t)neq * sizeof *yc);
    s->crossing.t = troot;
    if (cl_surface_henon(s->m, &s->surf[k], &s->crossing.t, yc) != 0 || fabs(s->crossing.t - troot) > fabs(h)) {
        /* s' = 0 at the root (a tangency the interpolant took for a crossing): not a crossing */
        s->grazing++;
        *tangency = 1;
        return CL_OK;
    }
    s->crossing.residual = fabs(cl_surface_value(&s->surf[k], s->m->sys->dim, yc));
    s->crossing.surface = k;
    return CL_OK;
}

static int erk_crossing(void *p, struct cl_crossing *c)
{
    struct erk *s = p;
    if (s->have_crossing) {
        *c = s->crossing;
    }
    return s->have_crossing;
}

static enum cl_status erk_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct erk *s = p;
    memcpy(cl_nvector_data(s->y), y, (size_t)s->m->neq * sizeof(double));
    double h = 0;
    ERKStepGetCurrentStep(s->mem, &h); /* keep the step size: a reset would estimate it anew */
    if (ERKStepReset(s->mem, t, s->y) != 0 || (s->o.dt <= 0.0 && h > 0.0 && ERKStepSetInitStep(s->mem, h) != 0)) {
        return cl_error_set(e, CL_ERR_SOLVER, "ERKStepReset at t = %.17g failed: %s", t, s->solver_msg);
    }
    return CL_OK;
}

static enum cl_status erk_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    struct erk *s = p;
    long nst = 0;
    ERKStepGetNumSteps(s->mem, &nst);
    long left = s->o.max_steps - nst;
    if (left <= 0) {
        left = 1; /* let ERKStep report ARK_TOO_MUCH_WORK with its context */
    }
    ERKStepSetMaxNumSteps(s->mem, left);
    sunrealtype tret = 0;
    int flag;
    s->have_crossing = 0;
    for (;;) {
        if (s->o.exact_outputs) {
            ERKStepSetStopTime(s->mem, tout); /* one-shot in 6.4.1: set before every call */
        }
        flag = ERKStepEvolve(s->mem, tout, s->y, &tret, ARK_NORMAL);
        if (flag != ARK_ROOT_RETURN) {
            break;
        }
        int rf[2 * CL_MAX_SURFACES] = {0};
        ERKStepGetRootInfo(s->mem, rf);
        int k = cl_surface_which(rf, s->nsurf);
        if (k < 0) {
            continue; /* an extremum of a surface function: it only splits the step */
        }
        int tangency;
        enum cl_status st = refine(s, k, tret, &tangency, e);
        if (st != CL_OK) {
            return st;
        }
        if (tangency) {
            continue;
        }
        s->crossing.direction = rf[2 * k] > 0 ? 1 : -1;
        s->have_crossing = 1;
        s->ncross++;
        *t = s->crossing.t;
        memcpy(y, s->crossing.y, (size_t)s->m->neq * sizeof(double));
        return CL_OK;
    }
    *t = tret;
    if (flag < 0) {
        char st[512], *name = ERKStepGetReturnFlagName(flag);
        double tcur = tret, h = 0;
        ERKStepGetCurrentTime(s->mem, &tcur);
        ERKStepGetCurrentStep(s->mem, &h);
        enum cl_status rc = CL_ERR_SOLVER;
        if (s->fail.code) {
            rc = cl_model_rhs_error(s->m, s->fail.code, s->fail.t, s->fail.y, e);
        } else if (flag == ARK_TOO_MUCH_WORK) {
            ERKStepGetDky(s->mem, tcur, 0, s->y);
            cl_model_format_state(s->m, cl_nvector_data(s->y), st, sizeof st);
            cl_error_set(e, CL_ERR_SOLVER,
                         "step budget exhausted: integrator.max_steps = %ld steps taken, the run got to t = %.17g "
                         "with step size %.3g (%s); if that step is tiny for this problem it is stiff for an "
                         "explicit method: try integrator.method = cvode_bdf (or raise integrator.max_steps)",
                         s->o.max_steps, tcur, h, st);
        } else {
            ERKStepGetDky(s->mem, tcur, 0, s->y);
            cl_model_format_state(s->m, cl_nvector_data(s->y), st, sizeof st);
            cl_error_set(e, CL_ERR_SOLVER, "ERKStep failed with %s at t = %.17g, step %.3g (%s)%s%s",
                         name ? name : "?", tcur, h, st, s->solver_msg[0] ? ": " : "", s->solver_msg);
        }
        free(name);
        return rc;
    }
    memcpy(y, cl_nvector_data(s->y), (size_t)s->m->neq * sizeof(double));
    return CL_OK;
}

static void erk_stats(void *p, struct cl_stats *st)
{
    struct erk *s = p;
    long v = 0;
    memset(st, 0, sizeof *st);
    ERKStepGetNumSteps(s->mem, &v);
    st->steps = v;
    ERKStepGetNumStepAttempts(s->mem, &v);
    st->attempts = v;
    ERKStepGetNumErrTestFails(s->mem, &v);
    st->failed = v;
    st->rhs_evals = s->m->nrhs - s->nrhs0; /* every evaluation: steps, roots, helper */
    st->root_evals = s->root_evals;
    st->crossings = s->ncross;
    st->grazing = s->grazing;
    sunrealtype h = 0;
    ERKStepGetLastStep(s->mem, &h);
    st->last_step = h;
}

static const char *erk_note(void *p)
{
    return ((struct erk *)p)->note;
}

const struct cl_engine cl_engine_arkode_erk = {
    .name = "arkode_erk",
    .doc = "SUNDIALS ARKODE ERKStep, explicit Runge-Kutta",
    .create = erk_create,
    .advance = erk_advance,
    .crossing = erk_crossing,
    .reset = erk_reset,
    .stats = erk_stats,
    .free = erk_free,
    .output_note = erk_note,
};
