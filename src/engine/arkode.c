/* arkode.c - what the two ARKODE engines (erk.c, sprk.c) share through ARKODE's generic ARKode* calls: the advance loop with the step budget, root
 * returns and the refinement of each crossing onto the true trajectory, the error messages, the
 * step counters and the clean-up. Each engine supplies its stepper's creation (main and helper)
 * and what is particular to it (the table, relaxation, step controller; the f1/f2 split).
 * Every ARKode* call's flag is checked where it is made: a failed setter or reset on the crossing
 * helper would otherwise show up later as a wrong crossing rather than as an error. */
#include "engine/engine.h"
#include "util.h"

#include <float.h>
#include <math.h>

#include <arkode/arkode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_arkode_got(int flag, const char *call)
{
    if (flag != ARK_SUCCESS) {
        cl_note("%s failed (flag %d): the counters it reads are reported as 0", call, flag);
    }
}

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

/* Re-integrate from the exact start of the step that holds t (y_n from the interpolant at its
 * start, a node) to t with a second stepper of the same method and a stop time: the state at t
 * on the stepper's own steps, not the interpolant's (into a->yh). The size of the step that holds
 * t goes to *hp; what names the caller in messages ("the crossing", "the output"). */
static enum cl_status reintegrate(struct cl_arkode *a, double troot, double *hp, const char *what, struct cl_error *e)
{
    double tcur = 0, h = 0, tr = 0;
    int flag;
    if ((flag = ARKodeGetCurrentTime(a->mem, &tcur)) != ARK_SUCCESS || (flag = ARKodeGetLastStep(a->mem, &h)) != ARK_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "locating %s at t = %.17g: ARKodeGetCurrentTime or "
                            "ARKodeGetLastStep failed (%d): %s", what, troot, flag, a->b.solver_msg);
    }
    *hp = h;
    if (!a->helper) {
        if (!(a->yh = N_VClone(a->y))) {
            return cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator");
        }
        if (!(a->helper = a->helper_create(a, tcur - h, e))) {
            return e->code;
        }
        if ((flag = ARKodeSetMaxNumSteps(a->helper, -1)) != ARK_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "setting up the section helper integrator: ARKodeSetMaxNumSteps "
                                "failed (%d): %s", flag, a->b.solver_msg);
        }
    }
    const char *call = "ARKodeGetDky";
    if ((flag = ARKodeGetDky(a->mem, tcur - h, 0, a->yh)) != ARK_SUCCESS ||
        (call = "ARKodeReset", flag = ARKodeReset(a->helper, tcur - h, a->yh)) != ARK_SUCCESS ||
        (a->b.o.dt > 0.0 && (call = "ARKodeSetFixedStep", flag = ARKodeSetFixedStep(a->helper, a->b.o.dt)) != ARK_SUCCESS) ||
        (troot > tcur - h && (call = "ARKodeSetStopTime", flag = ARKodeSetStopTime(a->helper, troot)) != ARK_SUCCESS)) {
        return cl_error_set(e, CL_ERR_SOLVER, "re-integrating to %s at t = %.17g: %s on the section helper "
                            "failed (%d): %s", what, troot, call, flag, a->b.solver_msg);
    }
    if (troot > tcur - h) {
        flag = ARKodeEvolve(a->helper, troot, a->yh, &tr, ARK_NORMAL);
        if (flag < 0) {
            if (a->b.fail.code) { /* an interrupt, or f undefined: say which, as the advance does */
                return cl_engine_rhs_error(&a->b, troot, a->b.crossing.y, e);
            }
            return cl_error_set(e, CL_ERR_SOLVER, "re-integrating to %s at t = %.17g failed: %s", what,
                                troot, a->b.solver_msg);
        }
    }
    return CL_OK;
}

/* Put a root the stepper reported onto the true trajectory: re-integrate to t_root (reintegrate),
 * then leave the Henon step onto the surface to cl_engine_accept_crossing (docs/sections.md,
 * "Refining the root state"). The root's state goes to a->b.crossing, the size of the step that
 * holds it to *hp. */
static enum cl_status refine(struct cl_arkode *a, double troot, double *hp, struct cl_error *e)
{
    enum cl_status st = reintegrate(a, troot, hp, "the crossing", e);
    if (st != CL_OK) {
        return st;
    }
    memcpy(a->b.crossing.y, cl_nvector_data(a->yh), (size_t)a->b.m->neq * sizeof *a->b.crossing.y);
    a->b.crossing.t = troot;
    return CL_OK;
}

void cl_arkode_interp_check_init(struct cl_arkode *a, double t0)
{
    a->interp_check = a->b.o.stop_final && a->b.o.t_final > t0;
    a->interp_every = (a->b.o.t_final - t0) / CL_INTERP_CHECKS;
    a->interp_next = t0 + a->interp_every;
}

/* An interpolated output y at tout against the state a re-integration with a stop at tout gives
 * (the helper's, from the start of the step that holds tout): what the interpolant costs there. */
static enum cl_status interp_check(struct cl_arkode *a, double tout, const double *y, struct cl_error *e)
{
    double h = 0;
    enum cl_status st = reintegrate(a, tout, &h, "the output", e);
    if (st != CL_OK) {
        return st;
    }
    const double *x = cl_nvector_data(a->yh);
    for (int i = 0; i < a->b.m->sys->dim; i++) {
        double d = fabs(y[i] - x[i]);
        a->interp_err = fmax(a->interp_err, d);
        if (a->b.o.dt <= 0.0) {
            a->interp_tols = fmax(a->interp_tols, d / (a->b.o.rtol * fabs(x[i]) + a->b.o.atol));
        }
    }
    a->interp_checks++;
    while (a->interp_next <= tout) {
        a->interp_next += a->interp_every;
    }
    return CL_OK;
}

/* The step size of a message: the fixed step, else ARKODE's current one. */
static double step_now(const struct cl_arkode *a)
{
    double h = a->b.o.dt;
    if (!(h > 0.0) && ARKodeGetCurrentStep(a->mem, &h) != ARK_SUCCESS) {
        h = NAN; /* (only for a message: "step nan") */
    }
    return h;
}

enum cl_status cl_arkode_advance(struct cl_arkode *a, double tout, double *t, double *y, struct cl_error *e)
{
    long nst = 0;
    int flag;
    if ((flag = ARKodeGetNumSteps(a->mem, &nst)) != ARK_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "%s: ARKodeGetNumSteps failed (%d): %s", a->stepper, flag, a->b.solver_msg);
    }
    long left = cl_engine_steps_left(&a->b, nst);
    if (left <= 0) { /* the budget is spent: not one step more (ARKODE's limit is per call) */
        double tcur = 0;
        if ((flag = ARKodeGetCurrentTime(a->mem, &tcur)) != ARK_SUCCESS ||
            (flag = ARKodeGetDky(a->mem, tcur, 0, a->y)) != ARK_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "%s: the state where the step budget ran out: ARKodeGetCurrentTime or "
                                "ARKodeGetDky failed (%d): %s", a->stepper, flag, a->b.solver_msg);
        }
        *t = tcur;
        return cl_engine_budget_error(&a->b, tcur, step_now(a), cl_nvector_data(a->y), a->budget_advice, e);
    }
    sunrealtype tret = 0, tstart = 0;
    /* tstart: where this advance starts: a failure reports no earlier time */
    if ((flag = ARKodeSetMaxNumSteps(a->mem, left)) != ARK_SUCCESS ||
        (flag = ARKodeGetCurrentTime(a->mem, &tstart)) != ARK_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "%s: ARKodeSetMaxNumSteps or ARKodeGetCurrentTime failed (%d): %s",
                            a->stepper, flag, a->b.solver_msg);
    }
    a->b.have_crossing = 0;
    /* No step below the resolution of t near tout (t + h would round to t): where the solution
     * runs into a singularity (x' = -1/x at x -> 0) the steps shrink to nothing without f ever
     * being non-finite; the run then stops with ARKODE's hmin failure instead of spending the
     * whole step budget. */
    double hmin = CL_HMIN_ULPS * DBL_EPSILON * fabs(tout);
    if (a->b.o.dt <= 0.0 && (flag = ARKodeSetMinStep(a->mem, hmin)) != ARK_SUCCESS) {
        return cl_error_set(e, CL_ERR_SOLVER, "%s: ARKodeSetMinStep(%g) failed (%d): %s", a->stepper, hmin, flag,
                            a->b.solver_msg);
    }
    /* The last output is never interpolated: its time is a stop from the start, so that no step passes it
     * while earlier outputs are interpolated. */
    int final = a->b.o.stop_final && tout == a->b.o.t_final;
    double tstop = a->stop_at_outputs ? tout : a->b.o.stop_final && tout <= a->b.o.t_final ? a->b.o.t_final : NAN;
    for (;;) {
        if (!isnan(tstop) && (flag = ARKodeSetStopTime(a->mem, tstop)) != ARK_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "%s: ARKodeSetStopTime(%.17g) failed (%d): %s", a->stepper, tstop, flag,
                                a->b.solver_msg);
        }
        flag = ARKodeEvolve(a->mem, tout, a->y, &tret, ARK_NORMAL);
        if (flag != ARK_ROOT_RETURN) {
            break;
        }
        int rf[2 * CL_MAX_SURFACES] = {0};
        if ((flag = ARKodeGetRootInfo(a->mem, rf)) != ARK_SUCCESS) {
            return cl_error_set(e, CL_ERR_SOLVER, "%s: ARKodeGetRootInfo failed (%d): %s", a->stepper, flag,
                                a->b.solver_msg);
        }
        int k = cl_engine_which(rf, a->b.nsurf);
        if (k < 0) {
            continue; /* an extremum of a surface function: it only splits the step */
        }
        double h = 0;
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
        if (ARKodeGetCurrentTime(a->mem, &tcur) != ARK_SUCCESS) {
            tcur = tret;
        }
        if (!isfinite(tcur)) {
            tcur = tstart; /* a first step made of NaN (f overflowed at the start) */
        }
        *t = tcur; /* where the integration got to (tret may be left at an earlier time) */
        enum cl_status rc = CL_ERR_SOLVER;
        if (a->b.fail.code) {
            rc = cl_engine_rhs_error(&a->b, tcur, cl_nvector_data(a->y), e);
        } else if (flag == ARK_TOO_MUCH_WORK) {
            int got = ARKodeGetDky(a->mem, tcur, 0, a->y) == ARK_SUCCESS; /* else: the state is unknown */
            cl_engine_budget_error(&a->b, tcur, h, got ? cl_nvector_data(a->y) : NULL, a->budget_advice, e);
        } else {
            if (ARKodeGetDky(a->mem, tcur, 0, a->y) == ARK_SUCCESS) {
                cl_model_format_state(a->b.m, cl_nvector_data(a->y), st, sizeof st);
            } else {
                snprintf(st, sizeof st, "state unknown: ARKodeGetDky failed");
            }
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
    if (a->interp_check && !a->stop_at_outputs && !final && tout >= a->interp_next) {
        return interp_check(a, tout, y, e);
    }
    return CL_OK;
}

void cl_arkode_stats(const struct cl_arkode *a, struct cl_stats *st)
{
    long v = 0;
    cl_engine_stats_base(&a->b, st); /* rhs_evals: every evaluation, steps, roots, helper */
    cl_arkode_got(ARKodeGetNumSteps(a->mem, &v), "ARKodeGetNumSteps");
    st->steps = v;
    v = 0;
    cl_arkode_got(ARKodeGetNumStepAttempts(a->mem, &v), "ARKodeGetNumStepAttempts");
    st->attempts = v;
    v = 0; /* (none with fixed steps) */
    cl_arkode_got(ARKodeGetNumErrTestFails(a->mem, &v), "ARKodeGetNumErrTestFails");
    st->failed = v;
    sunrealtype h = 0;
    cl_arkode_got(ARKodeGetLastStep(a->mem, &h), "ARKodeGetLastStep");
    st->last_step = h;
    st->interp_checks = a->interp_checks;
    st->interp_err = a->interp_err;
    st->interp_tols = a->interp_tols;
}
