/* integrator_arkode_sprk.c - the ARKODE SPRKStep engine: symplectic partitioned Runge-Kutta tables
 * (ARKODE_SPRK_*, methods.c) at a fixed step integrator.dt, for separable systems
 * H = T(v) + V(t, q) (struct cl_system.separable).
 *
 * The split (SPRKStep's convention, one step: P_i = P_{i-1} + h ahat_i f1(t, Q_i),
 * Q_{i+1} = Q_i + h a_i f2(t, P_i)): f1 is the velocity rows' rate (the forces, from the model's
 * right-hand side), f2 the position rows' rate (the velocities themselves, rate_of). Each fills its
 * own rows and leaves the others 0. cl_model_split gives the partition of the whole integrated
 * vector, so tangent vectors (dq' = dv, dv' = J_vq(t, q) dq: the Jacobian's blocks) and the second
 * trajectory of the two-trajectory method are integrated by the same symplectic map. The work W is
 * not (its rate depends on t and the velocities together): scene.c refuses output.work with SPRK.
 *
 * Outputs: fixed steps stop at every output (ARKodeSetStopTime; a step that would pass it is
 * shortened, as ERKStep's), or Lagrange interpolation of degree min(q - 1, 5) between step ends.
 * Crossings: ARKODE's root finder on the engine's root functions, then the state re-integrated
 * from the step's start to the root with a second SPRKStep and one Henon step onto the surface, as
 * in integrator_arkode_erk.c. rhs_evals counts f1 (a full right-hand side each); f2 is a copy. */
#include "chaoslab.h"
#include "engine.h"

#include <arkode/arkode_sprk.h>
#include <arkode/arkode_sprkstep.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

struct sprk {
    struct cl_engine_base b;  /* first: model, options, surfaces, counters, crossing */
    int src[CL_MAX_NEQ];      /* cl_model_split: a position row's rate is y[src[r]]; -1 velocity rows */
    SUNContext ctx;           /* owned */
    void *mem;                /* SPRKStep memory, owned */
    N_Vector y;               /* working state, owned */
    char note[256];
    void *helper;             /* second SPRKStep that re-integrates to each crossing, owned */
    N_Vector yh;              /* its vector, owned */
};

/* f1: the velocity rows' rate (forces and their tangent blocks); position rows 0. */
static int sprk_f1(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    struct sprk *s = ud;
    double *f = cl_nvector_data(ydot);
    if (cl_engine_rhs(&s->b, t, cl_nvector_data(y), f) != 0) {
        return -1; /* unrecoverable: f is undefined there, or an interrupt */
    }
    for (int r = 0; r < s->b.m->neq; r++) {
        if (s->src[r] >= 0) {
            f[r] = 0.0;
        }
    }
    return 0;
}

/* f2: the position rows' rate, the velocities (dq/dt = q_dot); velocity rows 0. */
static int sprk_f2(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    (void)t;
    const struct sprk *s = ud;
    const double *yd = cl_nvector_data(y);
    double *f = cl_nvector_data(ydot);
    for (int r = 0; r < s->b.m->neq; r++) {
        f[r] = s->src[r] >= 0 ? yd[s->src[r]] : 0.0;
    }
    return 0;
}

static int sprk_g(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    return cl_engine_roots(ud, t, cl_nvector_data(y), g) ? -1 : 0;
}

static void sprk_free(void *p)
{
    struct sprk *s = p;
    if (!s) {
        return;
    }
    if (s->mem) {
        ARKodeFree(&s->mem);
    }
    if (s->helper) {
        ARKodeFree(&s->helper);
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

/* The settings the main integrator and the crossing helper share: the table by its SUNDIALS name,
 * the fixed step, compensated sums. Returns 0 or ARKODE's flag. */
static int setup(struct sprk *s, void *mem)
{
    int flag;
    if ((flag = SPRKStepSetMethodName(mem, s->b.meth->name)) != 0 || (flag = ARKodeSetUserData(mem, s)) != 0 ||
        (flag = ARKodeSetFixedStep(mem, s->b.o.dt)) != 0 ||
        (flag = SPRKStepSetUseCompensatedSums(mem, s->b.o.compensated ? SUNTRUE : SUNFALSE)) != 0) {
        return flag;
    }
    return 0;
}

static void *sprk_create(struct cl_model *m, const struct cl_method *meth,
                         const struct cl_integrator_opts *o, double t0, const double *y0,
                         struct cl_error *e)
{
    struct sprk *s = calloc(1, sizeof *s);
    char why[512];
    int flag = 0;
    if (!s) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory creating the SPRKStep integrator");
        return NULL;
    }
    cl_engine_base_init(&s->b, m, meth, o);
    if (!(o->dt > 0.0)) {
        cl_error_set(e, CL_ERR_SCENE, "method %s is symplectic: SPRK methods are fixed-step (expected integrator.dt > 0)",
                     meth->name);
        goto fail;
    }
    if (!cl_model_separable(m, why, sizeof why)) {
        cl_error_set(e, CL_ERR_SCENE, "%s: symplectic methods need H = T(v) + V(t, q) (expected a non-SPRK method)", why);
        goto fail;
    }
    if (cl_model_split(m, s->src) != 0) {
        cl_error_set(e, CL_ERR_SCENE, "the work W cannot be integrated by a symplectic method (expected output.work = off)");
        goto fail;
    }
    if (cl_engine_context(&s->b, &s->ctx) != 0 || !(s->y = cl_nvector_new(m->neq, s->ctx))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the SUNDIALS context or vector");
        goto fail;
    }
    memcpy(cl_nvector_data(s->y), y0, (size_t)m->neq * sizeof(double));
    if (!(s->mem = SPRKStepCreate(sprk_f1, sprk_f2, t0, s->y, s->ctx))) {
        cl_error_set(e, CL_ERR_SOLVER, "SPRKStepCreate failed");
        goto fail;
    }
    if ((flag = setup(s, s->mem)) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "setting up SPRKStep with %s failed (flag %d): %s", meth->name, flag,
                     s->b.solver_msg);
        goto fail;
    }
    ARKodeSPRKTable tab = NULL;
    if (SPRKStepGetCurrentMethod(s->mem, &tab) != 0 || !tab || tab->q != meth->q || tab->stages != meth->stages) {
        cl_error_set(e, CL_ERR_SOLVER, "SPRKStep's table %s is not of order %d with %d stages", meth->name, meth->q,
                     meth->stages);
        goto fail;
    }
    ARKodeSetInterpolantType(s->mem, ARK_INTERP_LAGRANGE);
    ARKodeSetInterpolantDegree(s->mem, meth->dense_degree);
    ARKodeSetMaxNumSteps(s->mem, o->max_steps);
    snprintf(s->note, sizeof s->note, "%s, Lagrange degree %d%s",
             o->exact_outputs ? "exact (stop time at every output)" : "interpolated", meth->dense_degree,
             o->compensated ? ", compensated sums" : "");
    if (s->b.nsurf > 0) {
        int dirs[2 * CL_MAX_SURFACES] = {0};
        if (ARKodeRootInit(s->mem, 2 * s->b.nsurf, sprk_g) != 0 ||
            ARKodeSetRootDirection(s->mem, dirs) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "ARKodeRootInit failed: %s", s->b.solver_msg);
            goto fail;
        }
        ARKodeSetNoInactiveRootWarn(s->mem);
    }
    return s;
fail:
    sprk_free(s);
    return NULL;
}

/* Put a root onto the true trajectory: re-integrate from the exact start of the step that holds
 * it (y_n, a node of the Lagrange interpolant) to t_root with a second SPRKStep and a stop time
 * (one shortened step), leaving the Henon step onto the surface to cl_engine_accept_crossing.
 * This puts the root's state in s->b.crossing, and the size of the step that holds it in *hp. */
static enum cl_status refine(struct sprk *s, double troot, double *hp, struct cl_error *e)
{
    double tcur = 0, h = 0, tr = 0;
    int neq = s->b.m->neq;
    ARKodeGetCurrentTime(s->mem, &tcur);
    ARKodeGetLastStep(s->mem, &h);
    *hp = h;
    if (!s->helper) {
        if (!(s->yh = N_VClone(s->y)) || !(s->helper = SPRKStepCreate(sprk_f1, sprk_f2, tcur - h, s->y, s->ctx)) ||
            setup(s, s->helper) != 0) {
            return cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator");
        }
        ARKodeSetInterpolantType(s->helper, ARK_INTERP_LAGRANGE);
        ARKodeSetMaxNumSteps(s->helper, -1);
    }
    ARKodeGetDky(s->mem, tcur - h, 0, s->yh);
    ARKodeReset(s->helper, tcur - h, s->yh);
    ARKodeSetFixedStep(s->helper, s->b.o.dt);
    double *yc = s->b.crossing.y;
    if (troot > tcur - h) {
        ARKodeSetStopTime(s->helper, troot);
        int flag = ARKodeEvolve(s->helper, troot, s->yh, &tr, ARK_NORMAL);
        if (flag < 0) {
            if (s->b.fail.code) {
                return cl_engine_rhs_error(&s->b, troot, yc, e);
            }
            return cl_error_set(e, CL_ERR_SOLVER, "re-integrating to the crossing at t = %.17g failed: %s",
                                troot, s->b.solver_msg);
        }
    }
    memcpy(yc, cl_nvector_data(s->yh), (size_t)neq * sizeof *yc);
    s->b.crossing.t = troot;
    return CL_OK;
}

static enum cl_status sprk_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct sprk *s = p;
    memcpy(cl_nvector_data(s->y), y, (size_t)s->b.m->neq * sizeof(double));
    if (ARKodeReset(s->mem, t, s->y) != 0 || ARKodeSetFixedStep(s->mem, s->b.o.dt) != 0) {
        return cl_error_set(e, CL_ERR_SOLVER, "ARKodeReset at t = %.17g failed: %s", t, s->b.solver_msg);
    }
    return CL_OK;
}

static enum cl_status sprk_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    struct sprk *s = p;
    long nst = 0;
    ARKodeGetNumSteps(s->mem, &nst);
    long left = cl_engine_steps_left(&s->b, nst);
    if (left <= 0) { /* the budget is spent: not one step more */
        double tcur = 0;
        ARKodeGetCurrentTime(s->mem, &tcur);
        ARKodeGetDky(s->mem, tcur, 0, s->y);
        *t = tcur;
        return cl_engine_budget_error(&s->b, tcur, s->b.o.dt, cl_nvector_data(s->y), "; raise integrator.max_steps", e);
    }
    ARKodeSetMaxNumSteps(s->mem, left);
    sunrealtype tret = 0;
    int flag;
    s->b.have_crossing = 0;
    for (;;) {
        if (s->b.o.exact_outputs) {
            ARKodeSetStopTime(s->mem, tout);
        }
        flag = ARKodeEvolve(s->mem, tout, s->y, &tret, ARK_NORMAL);
        if (flag != ARK_ROOT_RETURN) {
            break;
        }
        int rf[2 * CL_MAX_SURFACES] = {0};
        ARKodeGetRootInfo(s->mem, rf);
        int k = cl_engine_which(rf, s->b.nsurf);
        if (k < 0) {
            continue; /* an extremum of a surface function: it only splits the search */
        }
        double h;
        enum cl_status st = refine(s, tret, &h, e);
        if (st != CL_OK) {
            return st;
        }
        if (cl_engine_accept_crossing(&s->b, k, rf[2 * k] > 0 ? 1 : -1, tret, h, t, y)) {
            return CL_OK;
        }
    }
    *t = tret;
    if (flag < 0) {
        char st[512], *name = ARKodeGetReturnFlagName(flag);
        double tcur = tret;
        ARKodeGetCurrentTime(s->mem, &tcur);
        enum cl_status rc = CL_ERR_SOLVER;
        if (s->b.fail.code) {
            rc = cl_engine_rhs_error(&s->b, tcur, cl_nvector_data(s->y), e);
        } else if (flag == ARK_TOO_MUCH_WORK) {
            ARKodeGetDky(s->mem, tcur, 0, s->y);
            cl_engine_budget_error(&s->b, tcur, s->b.o.dt, cl_nvector_data(s->y), "; raise integrator.max_steps", e);
        } else {
            ARKodeGetDky(s->mem, tcur, 0, s->y);
            cl_model_format_state(s->b.m, cl_nvector_data(s->y), st, sizeof st);
            cl_error_set(e, CL_ERR_SOLVER, "SPRKStep failed with %s at t = %.17g, step %.3g (%s)%s%s",
                         name ? name : "?", tcur, s->b.o.dt, st, s->b.solver_msg[0] ? ": " : "", s->b.solver_msg);
        }
        free(name);
        return rc;
    }
    memcpy(y, cl_nvector_data(s->y), (size_t)s->b.m->neq * sizeof(double));
    return CL_OK;
}

static void sprk_stats(void *p, struct cl_stats *st)
{
    struct sprk *s = p;
    long v = 0;
    cl_engine_stats_base(&s->b, st); /* rhs_evals: every f1 (and root) evaluation, helper included */
    ARKodeGetNumSteps(s->mem, &v);
    st->steps = v;
    ARKodeGetNumStepAttempts(s->mem, &v);
    st->attempts = v;
    sunrealtype h = 0;
    ARKodeGetLastStep(s->mem, &h);
    st->last_step = h;
}

static const char *sprk_note(void *p)
{
    return ((struct sprk *)p)->note;
}

const struct cl_engine cl_engine_arkode_sprk = {
    .name = "arkode_sprk",
    .doc = "SUNDIALS ARKODE SPRKStep, symplectic partitioned Runge-Kutta (fixed step, separable systems)",
    .create = sprk_create,
    .advance = sprk_advance,
    .crossing = cl_engine_crossing,
    .reset = sprk_reset,
    .stats = sprk_stats,
    .free = sprk_free,
    .output_note = sprk_note,
};
