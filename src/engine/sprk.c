/* sprk.c - the ARKODE SPRKStep engine: symplectic partitioned Runge-Kutta tables
 * (ARKODE_SPRK_*, methods.c) at a fixed step integrator.dt, for separable systems
 * H = T(v) + V(t, q) (struct cl_system.separable).
 *
 * The split (SPRKStep's convention, one step: P_i = P_{i-1} + h ahat_i f1(t, Q_i),
 * Q_{i+1} = Q_i + h a_i f2(t, P_i)): f1 is the velocity rows' rate (the forces, from the model's
 * right-hand side), f2 the position rows' rate (the velocities themselves, rate_of). Each fills its
 * own rows and leaves the others 0. cl_model_split gives the partition of the whole integrated
 * vector, so tangent vectors (dq' = dv, dv' = J_vq(t, q) dq: the Jacobian's blocks) and the second
 * trajectory of the two-trajectory method are integrated by the same symplectic map. The work W is
 * not (its rate depends on t and the velocities together): scene/checks.c refuses output.work with SPRK.
 *
 * Outputs: fixed steps stop at every output (ARKodeSetStopTime; a step that would pass it is
 * shortened, as ERKStep's), or Lagrange interpolation of degree min(q - 1, 5) between step ends.
 * Crossings: ARKODE's root finder on the engine's root functions, then the state re-integrated
 * from the step's start to the root with a second SPRKStep and one Henon step onto the surface, as
 * in erk.c. rhs_evals counts f1 (a full right-hand side each); f2 is a copy. */
#include "engine/engine.h"
#include "engine/methods.h"

#include <arkode/arkode_sprk.h>
#include <arkode/arkode_sprkstep.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

struct sprk {
    struct cl_arkode a;       /* first: the base, SPRKStep, its vector, the crossing helper */
    int src[CL_MAX_NEQ];      /* cl_model_split: a position row's rate is y[src[r]]; -1 velocity rows */
    char note[256];
};

/* f1: the velocity rows' rate (forces and their tangent blocks); position rows 0. */
static int sprk_f1(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    struct sprk *s = ud;
    double *f = cl_nvector_data(ydot);
    if (cl_engine_rhs(&s->a.b, t, cl_nvector_data(y), f) != 0) {
        return -1; /* unrecoverable: f is undefined there, or an interrupt */
    }
    for (int r = 0; r < s->a.b.m->neq; r++) {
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
    for (int r = 0; r < s->a.b.m->neq; r++) {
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
    cl_arkode_free(&s->a);
    cl_arkode_free_context(&s->a);
    free(s);
}

/* The settings the main integrator and the crossing helper share: the table by its SUNDIALS name
 * (the row's name, methods.c), the fixed step, compensated sums, Lagrange interpolation. Returns 0,
 * or ARKODE's flag with the failed call in *call. */
static int setup(struct sprk *s, void *mem, const char **call)
{
    int flag;
    if ((*call = "SPRKStepSetMethodName", flag = SPRKStepSetMethodName(mem, s->a.b.meth->name)) != 0 ||
        (*call = "ARKodeSetUserData", flag = ARKodeSetUserData(mem, s)) != 0 ||
        (*call = "ARKodeSetFixedStep", flag = ARKodeSetFixedStep(mem, s->a.b.o.dt)) != 0 ||
        (*call = "SPRKStepSetUseCompensatedSums",
         flag = SPRKStepSetUseCompensatedSums(mem, s->a.b.o.compensated ? SUNTRUE : SUNFALSE)) != 0 ||
        (*call = "ARKodeSetInterpolantType", flag = ARKodeSetInterpolantType(mem, ARK_INTERP_LAGRANGE)) != 0) {
        return flag;
    }
    return 0;
}

static void *sprk_helper(struct cl_arkode *a, double t0, struct cl_error *e);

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
    cl_engine_base_init(&s->a.b, m, meth, o);
    s->a.stepper = "SPRKStep";
    s->a.budget_advice = "; raise integrator.max_steps";
    s->a.stop_at_outputs = o->exact_outputs;
    s->a.helper_create = sprk_helper;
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
    if (cl_engine_context(&s->a.b, &s->a.ctx) != 0 || !(s->a.y = cl_nvector_new(m->neq, s->a.ctx))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the SUNDIALS context or vector");
        goto fail;
    }
    memcpy(cl_nvector_data(s->a.y), y0, (size_t)m->neq * sizeof(double));
    if (!(s->a.mem = SPRKStepCreate(sprk_f1, sprk_f2, t0, s->a.y, s->a.ctx))) {
        cl_error_set(e, CL_ERR_SOLVER, "SPRKStepCreate failed");
        goto fail;
    }
    const char *call = "";
    if ((flag = setup(s, s->a.mem, &call)) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "setting up SPRKStep with %s failed (%s, flag %d): %s", meth->name, call, flag,
                     s->a.b.solver_msg);
        goto fail;
    }
    ARKodeSPRKTable tab = NULL;
    if (SPRKStepGetCurrentMethod(s->a.mem, &tab) != 0 || !tab || tab->q != meth->q || tab->stages != meth->stages) {
        cl_error_set(e, CL_ERR_SOLVER, "SPRKStep's table %s is not of order %d with %d stages", meth->name, meth->q,
                     meth->stages);
        goto fail;
    }
    if ((flag = ARKodeSetInterpolantDegree(s->a.mem, meth->dense_degree)) != ARK_SUCCESS ||
        (flag = ARKodeSetMaxNumSteps(s->a.mem, o->max_steps)) != ARK_SUCCESS) {
        cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetInterpolantDegree(%d) or ARKodeSetMaxNumSteps(%ld) failed (%d): %s",
                     meth->dense_degree, o->max_steps, flag, s->a.b.solver_msg);
        goto fail;
    }
    if (o->exact_outputs) {
        snprintf(s->note, sizeof s->note, "exact (stop time at every output)%s",
                 o->compensated ? ", compensated sums" : "");
    } else {
        if (cl_method_exact_default(meth, o->dt > 0.0)) { /* where auto would stop: measure what it costs */
            cl_arkode_interp_check_init(&s->a, t0);
        }
        snprintf(s->note, sizeof s->note, "interpolated (SPRKStep's Lagrange interpolant, degree %d, for a method of "
                 "order %d)%s%s", meth->dense_degree, meth->q, o->stop_final ? "; the last output an exact stop" : "",
                 o->compensated ? ", compensated sums" : "");
    }
    if (s->a.b.nsurf > 0) {
        int dirs[2 * CL_MAX_SURFACES] = {0};
        if (ARKodeRootInit(s->a.mem, 2 * s->a.b.nsurf, sprk_g) != 0 ||
            ARKodeSetRootDirection(s->a.mem, dirs) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "ARKodeRootInit failed: %s", s->a.b.solver_msg);
            goto fail;
        }
        if ((flag = ARKodeSetNoInactiveRootWarn(s->a.mem)) != ARK_SUCCESS) {
            cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetNoInactiveRootWarn failed (%d): %s", flag, s->a.b.solver_msg);
            goto fail;
        }
    }
    return s;
fail:
    sprk_free(s);
    return NULL;
}

/* The crossing helper (arkode.c): a second SPRKStep with the same table and settings; its
 * Lagrange interpolant's nodes are step ends, so the step start it restarts from is exact. */
static void *sprk_helper(struct cl_arkode *a, double t0, struct cl_error *e)
{
    struct sprk *s = (struct sprk *)a;
    void *mem = SPRKStepCreate(sprk_f1, sprk_f2, t0, a->y, a->ctx);
    const char *call = "";
    int flag;
    if (!mem) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator: SPRKStepCreate failed");
        return NULL;
    }
    if ((flag = setup(s, mem, &call)) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "setting up the section helper integrator: %s failed (%d): %s", call, flag,
                     a->b.solver_msg);
        ARKodeFree(&mem);
    }
    return mem;
}

static enum cl_status sprk_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct sprk *s = p;
    memcpy(cl_nvector_data(s->a.y), y, (size_t)s->a.b.m->neq * sizeof(double));
    if (ARKodeReset(s->a.mem, t, s->a.y) != 0 || ARKodeSetFixedStep(s->a.mem, s->a.b.o.dt) != 0) {
        return cl_error_set(e, CL_ERR_SOLVER, "ARKodeReset at t = %.17g failed: %s", t, s->a.b.solver_msg);
    }
    return CL_OK;
}

static enum cl_status sprk_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    return cl_arkode_advance(p, tout, t, y, e);
}

static void sprk_stats(void *p, struct cl_stats *st)
{
    cl_arkode_stats(p, st); /* rhs_evals: every f1 (and root) evaluation, helper included */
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
