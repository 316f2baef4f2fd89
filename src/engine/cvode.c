/* cvode.c - the CVODE engine: variable-order Adams-Moulton (orders 1-12, fixed-point
 * iteration) for non-stiff problems, BDF (orders 1-5, Newton iteration with the dense direct
 * linear solver and the system's analytic Jacobian) for stiff ones. Always adaptive. Outputs
 * come from CVODE's own interpolant, of the current method order; with exact outputs a stop
 * time is set at every output instead. */
#include "engine/engine.h"
#include "util.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

struct cv {
    struct cl_engine_base b;   /* first: model, options, surfaces, counters, crossing */
    SUNContext ctx;            /* owned */
    void *mem;                 /* CVODE memory, owned */
    N_Vector y;                /* owned */
    SUNMatrix A;               /* BDF only, owned */
    SUNLinearSolver LS;        /* BDF only, owned */
    SUNNonlinearSolver NLS;    /* Adams only, owned */
    char note[160];
    long done[4];              /* CVODE's counters before the last CVodeReInit, which zeroes them:
                                  steps, error-test and convergence failures, Jacobians */
};

/* CVODE's counters since creation (its own ones restart at every CVodeReInit). Returns CV_SUCCESS, or
 * the flag of the getter that failed, named in *call (the counters it reads stay at their old totals). */
static int counters(const struct cv *s, long c[4], const char **call)
{
    long v[4] = {0};
    int flag;
    if ((*call = "CVodeGetNumSteps", flag = CVodeGetNumSteps(s->mem, &v[0])) != CV_SUCCESS ||
        (*call = "CVodeGetNumErrTestFails", flag = CVodeGetNumErrTestFails(s->mem, &v[1])) != CV_SUCCESS ||
        (*call = "CVodeGetNumNonlinSolvConvFails", flag = CVodeGetNumNonlinSolvConvFails(s->mem, &v[2])) != CV_SUCCESS ||
        (s->LS && (*call = "CVodeGetNumJacEvals", flag = CVodeGetNumJacEvals(s->mem, &v[3])) != CV_SUCCESS)) {
        v[0] = v[1] = v[2] = v[3] = 0;
    } else {
        flag = CV_SUCCESS;
    }
    for (int i = 0; i < 4; i++) {
        c[i] = s->done[i] + v[i];
    }
    return flag;
}

static int cv_g(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    return cl_engine_roots(ud, t, NV_DATA_S(y), g) ? -1 : 0;
}

static enum cl_status cv_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct cv *s = p;
    memcpy(NV_DATA_S(s->y), y, (size_t)s->b.m->neq * sizeof(double));
    const char *call;
    int flag = counters(s, s->done, &call); /* CVodeReInit zeroes CVODE's own */
    if (flag != CV_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "%s before the CVodeReInit at t = %.17g failed (%d): %s", call, t, flag,
                            s->b.solver_msg);
    }
    if (CVodeReInit(s->mem, t, s->y) != 0) {
        return cl_error_set(e, CL_ERR_SOLVER, "CVodeReInit at t = %.17g failed: %s", t, s->b.solver_msg);
    }
    return CL_OK;
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    return cl_engine_rhs(ud, t, NV_DATA_S(y), NV_DATA_S(ydot)) ? -1 : 0;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    const struct cl_engine_base *b = ud;
    int n = b->m->neq;
    double Jr[(CL_MAX_DIM + 1) * (CL_MAX_DIM + 1)];
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    if (cl_model_jac(t, NV_DATA_S(y), Jr, b->m) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            SM_ELEMENT_D(J, i, j) = Jr[i * n + j];
        }
    }
    return 0;
}

static void cv_free(void *p)
{
    struct cv *s = p;
    if (!s) {
        return;
    }
    if (s->mem) {
        CVodeFree(&s->mem);
    }
    if (s->LS) {
        SUNLinSolFree(s->LS);
    }
    if (s->A) {
        SUNMatDestroy(s->A);
    }
    if (s->NLS) {
        SUNNonlinSolFree(s->NLS);
    }
    if (s->y) {
        N_VDestroy(s->y);
    }
    if (s->ctx) {
        SUNContext_Free(&s->ctx);
    }
    free(s);
}

static void *cv_create(struct cl_model *m, const struct cl_method *meth,
                       const struct cl_integrator_opts *o, double t0, const double *y0,
                       struct cl_error *e)
{
    struct cv *s = calloc(1, sizeof *s);
    if (!s) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory creating the CVODE integrator");
        return NULL;
    }
    cl_engine_base_init(&s->b, m, meth, o);
    if (o->dt > 0.0 && !cl_method_can(meth, CL_CAP_FIXED_STEP)) {
        cl_error_set(e, CL_ERR_SCENE,
                     "%s is adaptive only: remove integrator.dt and give rtol/atol", meth->name);
        goto fail;
    }
    if (cl_engine_context(&s->b, &s->ctx) != 0 || !(s->y = N_VNew_Serial(m->neq, s->ctx))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the SUNDIALS context or vector");
        goto fail;
    }
    memcpy(NV_DATA_S(s->y), y0, (size_t)m->neq * sizeof(double));
    if (!(s->mem = CVodeCreate(meth->variant, s->ctx))) { /* CV_ADAMS or CV_BDF (methods.c) */
        cl_error_set(e, CL_ERR_SOLVER, "CVodeCreate failed");
        goto fail;
    }
    if (CVodeInit(s->mem, cv_rhs, t0, s->y) != 0 || CVodeSetUserData(s->mem, &s->b) != 0 ||
        CVodeSStolerances(s->mem, o->rtol, o->atol) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "CVODE set-up failed: %s", s->b.solver_msg);
        goto fail;
    }
    int flag;
    if ((flag = CVodeSetMaxNumSteps(s->mem, o->max_steps)) != CV_SUCCESS ||
        (o->h0 > 0.0 && (flag = CVodeSetInitStep(s->mem, o->h0)) != CV_SUCCESS)) {
        cl_error_set(e, CL_ERR_SOLVER, "CVodeSetMaxNumSteps(%ld) or CVodeSetInitStep(%g) failed (%d): %s", o->max_steps,
                     o->h0, flag, s->b.solver_msg);
        goto fail;
    }
    if (o->max_order > 0 && CVodeSetMaxOrd(s->mem, o->max_order) != 0) {
        cl_error_set(e, CL_ERR_SCENE, "integrator.max_order = %d is not allowed for %s: %s", o->max_order, meth->name,
                     s->b.solver_msg);
        goto fail;
    }
    if (cl_method_can(meth, CL_CAP_JACOBIAN)) { /* BDF: Newton iteration */
        if (!(s->A = SUNDenseMatrix(m->neq, m->neq, s->ctx)) ||
            !(s->LS = SUNLinSol_Dense(s->y, s->A, s->ctx)) ||
            CVodeSetLinearSolver(s->mem, s->LS, s->A) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "CVODE dense linear solver set-up failed: %s",
                         s->b.solver_msg);
            goto fail;
        }
        if (m->sys->jac && !m->ntan && !m->twin && (flag = CVodeSetJacFn(s->mem, cv_jac)) != CV_SUCCESS) {
            cl_error_set(e, CL_ERR_SOLVER, "CVodeSetJacFn failed (%d): %s", flag, s->b.solver_msg);
            goto fail;
        }
    } else {
        if (!(s->NLS = SUNNonlinSol_FixedPoint(s->y, 0, s->ctx)) ||
            CVodeSetNonlinearSolver(s->mem, s->NLS) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "CVODE fixed-point solver set-up failed: %s",
                         s->b.solver_msg);
            goto fail;
        }
    }
    if (s->b.nsurf > 0) {
        int dirs[2 * CL_MAX_SURFACES] = {0};
        if (CVodeRootInit(s->mem, 2 * s->b.nsurf, cv_g) != 0 || CVodeSetRootDirection(s->mem, dirs) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "CVodeRootInit failed: %s", s->b.solver_msg);
            goto fail;
        }
        if ((flag = CVodeSetNoInactiveRootWarn(s->mem)) != CV_SUCCESS) {
            cl_error_set(e, CL_ERR_SOLVER, "CVodeSetNoInactiveRootWarn failed (%d): %s", flag, s->b.solver_msg);
            goto fail;
        }
    }
    snprintf(s->note, sizeof s->note, "%s",
             o->exact_outputs ? "exact (stop time at every output)"
                              : o->stop_final ? "interpolated (CVODE's interpolant of the current order); the last "
                                                "output an exact stop"
                                              : "interpolated (CVODE's interpolant of the current order)");
    if (cl_method_can(meth, CL_CAP_JACOBIAN)) {
        strncat(s->note, m->sys->jac ? "; analytic Jacobian" : "; difference-quotient Jacobian",
                sizeof s->note - strlen(s->note) - 1);
    }
    return s;
fail:
    cv_free(s);
    return NULL;
}

static enum cl_status cv_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    struct cv *s = p;
    long c[4];
    const char *call;
    int flag = counters(s, c, &call);
    if (flag != CV_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "CVODE: %s failed (%d): %s", call, flag, s->b.solver_msg);
    }
    long left = cl_engine_steps_left(&s->b, c[0]); /* over the whole run, across re-initialisations */
    if (left <= 0) { /* the budget is spent: not one step more (CVODE's limit is per call) */
        double tcur = 0, h = 0;
        N_Vector yc = NULL;
        if ((flag = CVodeGetCurrentTime(s->mem, &tcur)) != CV_SUCCESS || (flag = CVodeGetCurrentStep(s->mem, &h)) != CV_SUCCESS ||
            (flag = CVodeGetCurrentState(s->mem, &yc)) != CV_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "CVODE: the state where the step budget ran out: CVodeGetCurrentTime, "
                                "CVodeGetCurrentStep or CVodeGetCurrentState failed (%d): %s", flag, s->b.solver_msg);
        }
        *t = tcur;
        return cl_engine_budget_error(&s->b, tcur, h, yc ? NV_DATA_S(yc) : NULL,
                                      s->A ? "; raise integrator.max_steps"
                                           : "; if that step is tiny the problem is stiff: try integrator.method = cvode_bdf",
                                      e);
    }
    if ((flag = CVodeSetMaxNumSteps(s->mem, left)) != CV_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "CVODE: CVodeSetMaxNumSteps(%ld) failed (%d): %s", left, flag,
                            s->b.solver_msg);
    }
    sunrealtype tret = 0;
    s->b.have_crossing = 0;
    for (;;) {
        /* the last output is never interpolated: a stop from the start, so that no step passes it */
        double tstop = s->b.o.exact_outputs ? tout : s->b.o.stop_final && tout <= s->b.o.t_final ? s->b.o.t_final : NAN;
        if (!isnan(tstop) && (flag = CVodeSetStopTime(s->mem, tstop)) != CV_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "CVODE: CVodeSetStopTime(%.17g) failed (%d): %s", tstop, flag,
                                s->b.solver_msg);
        }
        flag = CVode(s->mem, tout, s->y, &tret, CV_NORMAL);
        if (flag != CV_ROOT_RETURN) {
            break;
        }
        int rf[2 * CL_MAX_SURFACES] = {0};
        if ((flag = CVodeGetRootInfo(s->mem, rf)) != CV_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "CVODE: CVodeGetRootInfo failed (%d): %s", flag, s->b.solver_msg);
        }
        int k = cl_engine_which(rf, s->b.nsurf);
        if (k < 0) {
            continue;
        }
        /* CVODE's root state comes from its interpolant of the current order (accurate to about
         * the tolerance); one Henon step puts it on the surface. */
        s->b.crossing.t = tret;
        memcpy(s->b.crossing.y, NV_DATA_S(s->y), (size_t)s->b.m->neq * sizeof(double));
        double hl = 0;
        if ((flag = CVodeGetLastStep(s->mem, &hl)) != CV_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "CVODE: CVodeGetLastStep failed (%d): %s", flag, s->b.solver_msg);
        }
        if (cl_engine_accept_crossing(&s->b, k, rf[2 * k] > 0 ? 1 : -1, tret, hl, t, y)) {
            return CL_OK;
        }
    }
    *t = tret;
    if (flag < 0) {
        char *name = CVodeGetReturnFlagName(flag);
        double tcur = tret, h = NAN; /* (NAN: "step nan" if CVODE cannot say) */
        if (CVodeGetCurrentTime(s->mem, &tcur) != CV_SUCCESS) {
            tcur = tret;
        }
        if (CVodeGetCurrentStep(s->mem, &h) != CV_SUCCESS) {
            h = NAN;
        }
        char st[512] = "";
        N_Vector yc = NULL;
        if (CVodeGetCurrentState(s->mem, &yc) == 0 && yc) {
            cl_model_format_state(s->b.m, NV_DATA_S(yc), st, sizeof st);
        }
        enum cl_status rc = CL_ERR_SOLVER;
        if (s->b.fail.code) {
            rc = cl_engine_rhs_error(&s->b, tcur, NULL, e);
        } else if (flag == CV_TOO_MUCH_WORK) {
            cl_engine_budget_error(&s->b, tcur, h, yc ? NV_DATA_S(yc) : NULL,
                                   s->A ? "; raise integrator.max_steps"
                                        : "; if that step is tiny the problem is stiff: try integrator.method = cvode_bdf",
                                   e);
        } else {
            cl_error_set(e, CL_ERR_SOLVER, "CVODE failed with %s at t = %.17g, step %.3g (%s)%s%s",
                         name ? name : "?", tcur, h, st, s->b.solver_msg[0] ? ": " : "", s->b.solver_msg);
        }
        free(name);
        return rc;
    }
    memcpy(y, NV_DATA_S(s->y), (size_t)s->b.m->neq * sizeof(double));
    return CL_OK;
}

static void cv_stats(void *p, struct cl_stats *st)
{
    struct cv *s = p;
    long c[4];
    const char *call;
    cl_engine_stats_base(&s->b, st); /* rhs_evals: every evaluation, steps, Newton, roots */
    int flag = counters(s, c, &call);
    if (flag != CV_SUCCESS) {
        cl_note("%s failed (flag %d): the counters it reads are reported as 0", call, flag);
    }
    st->steps = c[0];
    st->failed = c[1];
    st->conv_failed = c[2];
    st->attempts = st->steps + st->failed + st->conv_failed;
    st->jac_evals = c[3]; /* rhs_evals already holds the difference-quotient Jacobian's evaluations */
    sunrealtype h = 0;
    if ((flag = CVodeGetLastStep(s->mem, &h)) != CV_SUCCESS) {
        cl_note("CVodeGetLastStep failed (flag %d): the last step is reported as 0", flag);
    }
    st->last_step = h;
}

static const char *cv_note(void *p)
{
    return ((struct cv *)p)->note;
}

const struct cl_engine cl_engine_cvode = {
    .name = "cvode",
    .doc = "SUNDIALS CVODE, variable-order Adams or BDF",
    .create = cv_create,
    .advance = cv_advance,
    .crossing = cl_engine_crossing,
    .reset = cv_reset,
    .stats = cv_stats,
    .free = cv_free,
    .output_note = cv_note,
};
