/* engine_arkode.c - what the two ARKODE engines (integrator_arkode_erk.c, integrator_arkode_sprk.c)
 * share through ARKODE's generic ARKode* calls: the advance loop with the step budget, root
 * returns and the refinement of each crossing onto the true trajectory, the error messages, the
 * step counters and the clean-up. Each engine supplies its stepper's creation (main and helper)
 * and what is particular to it (the table, relaxation, step controller; the f1/f2 split). */
#include "engine/engine.h"

#include <float.h>
#include <math.h>

#include <arkode/arkode.h>
#include <stdlib.h>
#include <string.h>

void cl_arkode_free(struct cl_arkode *a)
{
    if (a->mem) {
        ARKodeFree(&a->mem);
    }
    if (a->helper) {
        ARKodeFree(&a->helper);
    }
    if (a->yh) {
        N_VDestroy(a->yh);
    }
    if (a->y) {
        N_VDestroy(a->y);
    }
    /* the context last: everything above was made with it */
}

void cl_arkode_free_context(struct cl_arkode *a)
{
    if (a->ctx) {
        SUNContext_Free(&a->ctx);
    }
}

/* Put a root the stepper reported onto the true trajectory: re-integrate from the exact start of
 * the step that holds it (y_n from the interpolant at its start, a node) to t_root with a second
 * stepper of the same method and a stop time, then leave the Henon step onto the surface to
 * cl_engine_accept_crossing (docs/sections.md, "Refining the root state"). The root's state goes
 * to a->b.crossing, the size of the step that holds it to *hp. */
static enum cl_status refine(struct cl_arkode *a, double troot, double *hp, struct cl_error *e)
{
    double tcur = 0, h = 0, tr = 0;
    ARKodeGetCurrentTime(a->mem, &tcur);
    ARKodeGetLastStep(a->mem, &h);
    *hp = h;
    if (!a->helper) {
        if (!(a->yh = N_VClone(a->y)) || !(a->helper = a->helper_create(a, tcur - h))) {
            return cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator");
        }
        ARKodeSetMaxNumSteps(a->helper, -1);
    }
    ARKodeGetDky(a->mem, tcur - h, 0, a->yh);
    ARKodeReset(a->helper, tcur - h, a->yh);
    if (a->b.o.dt > 0.0) {
        ARKodeSetFixedStep(a->helper, a->b.o.dt);
    }
    double *yc = a->b.crossing.y;
    if (troot > tcur - h) {
        ARKodeSetStopTime(a->helper, troot);
        int flag = ARKodeEvolve(a->helper, troot, a->yh, &tr, ARK_NORMAL);
        if (flag < 0) {
            if (a->b.fail.code) { /* an interrupt, or f undefined: say which, as the advance does */
                return cl_engine_rhs_error(&a->b, troot, yc, e);
            }
            return cl_error_set(e, CL_ERR_SOLVER, "re-integrating to the crossing at t = %.17g failed: %s",
                                troot, a->b.solver_msg);
        }
    }
    memcpy(yc, cl_nvector_data(a->yh), (size_t)a->b.m->neq * sizeof *yc);
    a->b.crossing.t = troot;
    return CL_OK;
}

/* The step size of a message: the fixed step, else ARKODE's current one. */
static double step_now(const struct cl_arkode *a)
{
    double h = a->b.o.dt;
    if (!(h > 0.0)) {
        ARKodeGetCurrentStep(a->mem, &h);
    }
    return h;
}

enum cl_status cl_arkode_advance(struct cl_arkode *a, double tout, double *t, double *y, struct cl_error *e)
{
    long nst = 0;
    ARKodeGetNumSteps(a->mem, &nst);
    long left = cl_engine_steps_left(&a->b, nst);
    if (left <= 0) { /* the budget is spent: not one step more (ARKODE's limit is per call) */
        double tcur = 0;
        ARKodeGetCurrentTime(a->mem, &tcur);
        ARKodeGetDky(a->mem, tcur, 0, a->y);
        *t = tcur;
        return cl_engine_budget_error(&a->b, tcur, step_now(a), cl_nvector_data(a->y), a->budget_advice, e);
    }
    ARKodeSetMaxNumSteps(a->mem, left);
    sunrealtype tret = 0, tstart = 0;
    ARKodeGetCurrentTime(a->mem, &tstart); /* where this advance starts: a failure reports no earlier time */
    int flag;
    a->b.have_crossing = 0;
    /* No step below the resolution of t near tout (t + h would round to t): where the solution
     * runs into a singularity (x' = -1/x at x -> 0) the steps shrink to nothing without f ever
     * being non-finite; the run then stops with ARKODE's hmin failure instead of spending the
     * whole step budget. */
    double hmin = CL_HMIN_ULPS * DBL_EPSILON * fabs(tout);
    if (a->b.o.dt <= 0.0) {
        ARKodeSetMinStep(a->mem, hmin);
    }
    for (;;) {
        if (a->stop_at_outputs) {
            ARKodeSetStopTime(a->mem, tout);
        }
        flag = ARKodeEvolve(a->mem, tout, a->y, &tret, ARK_NORMAL);
        if (flag != ARK_ROOT_RETURN) {
            break;
        }
        int rf[2 * CL_MAX_SURFACES] = {0};
        ARKodeGetRootInfo(a->mem, rf);
        int k = cl_engine_which(rf, a->b.nsurf);
        if (k < 0) {
            continue; /* an extremum of a surface function: it only splits the step */
        }
        double h;
        enum cl_status st = refine(a, tret, &h, e);
        if (st != CL_OK) {
            return st;
        }
        if (cl_engine_accept_crossing(&a->b, k, rf[2 * k] > 0 ? 1 : -1, tret, h, t, y)) {
            return CL_OK;
        }
    }
    *t = tret;
    if (flag < 0) {
        char st[512], *name = ARKodeGetReturnFlagName(flag);
        double tcur = tret, h = step_now(a);
        ARKodeGetCurrentTime(a->mem, &tcur);
        if (!isfinite(tcur)) {
            tcur = tstart; /* a first step made of NaN (f overflowed at the start) */
        }
        *t = tcur; /* where the integration got to (tret may be left at an earlier time) */
        enum cl_status rc = CL_ERR_SOLVER;
        if (a->b.fail.code) {
            rc = cl_engine_rhs_error(&a->b, tcur, cl_nvector_data(a->y), e);
        } else if (flag == ARK_TOO_MUCH_WORK) {
            ARKodeGetDky(a->mem, tcur, 0, a->y);
            cl_engine_budget_error(&a->b, tcur, h, cl_nvector_data(a->y), a->budget_advice, e);
        } else {
            ARKodeGetDky(a->mem, tcur, 0, a->y);
            cl_model_format_state(a->b.m, cl_nvector_data(a->y), st, sizeof st);
            int collapsed = a->b.o.dt <= 0.0 && fabs(h) <= 2.0 * hmin;
            cl_error_set(e, CL_ERR_SOLVER, "%s failed with %s at t = %.17g, step %.3g (%s)%s%s%s", a->stepper,
                         name ? name : "?", tcur, h, st, a->b.solver_msg[0] ? ": " : "", a->b.solver_msg,
                         collapsed ? "; the step fell to the resolution of t: the solution is singular there "
                                     "(or too stiff for an explicit method)" : "");
        }
        free(name);
        return rc;
    }
    memcpy(y, cl_nvector_data(a->y), (size_t)a->b.m->neq * sizeof(double));
    return CL_OK;
}

void cl_arkode_stats(const struct cl_arkode *a, struct cl_stats *st)
{
    long v = 0;
    cl_engine_stats_base(&a->b, st); /* rhs_evals: every evaluation, steps, roots, helper */
    ARKodeGetNumSteps(a->mem, &v);
    st->steps = v;
    ARKodeGetNumStepAttempts(a->mem, &v);
    st->attempts = v;
    v = 0; /* (none with fixed steps) */
    ARKodeGetNumErrTestFails(a->mem, &v);
    st->failed = v;
    sunrealtype h = 0;
    ARKodeGetLastStep(a->mem, &h);
    st->last_step = h;
}
