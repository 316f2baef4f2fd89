/* integrator_arkode_erk.c - the ARKODE ERKStep engine: explicit Runge-Kutta tables, adaptive
 * (embedded error estimate, WRMS norm, rtol/atol) or fixed step (integrator.dt).
 * Outputs: either ERKStep's Hermite interpolant at the maximum degree min(q-1, 5), or, with
 * exact outputs, a stop time at every output and Hermite degree 3 (degrees 4-5 cost extra RHS
 * evaluations that the stop time makes useless; docs/accuracy.md, "Outputs").
 * Relaxation (integrator.relaxation; Ketcheson, SINUM 57 (2019) 2850; Ranocha et al., SISC 42
 * (2020) A612): ARKODE scales each step by r so that E(y_n+1) = E(y_n) (ARKodeSetRelaxFn with
 * the model's energy and analytic gradient). Its step ends move off any stop time, so outputs
 * are never stops: the interpolant at the output time, projected back onto E = E0 along grad E
 * by Newton steps (project below; docs/relaxation.md).
 *
 * Step control: SUNDIALS' SUNAdaptController named by integrator.controller (made with the engine's
 * context, owned and freed by the engine), or ERKStep's built-in one; the section helper below keeps
 * the built-in one (it only re-integrates the piece of one step). */
#include "chaoslab.h"
#include "engine.h"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <sundials/sundials_nvector.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunadaptcontroller/sunadaptcontroller_imexgus.h>
#include <sunadaptcontroller/sunadaptcontroller_soderlind.h>

struct erk {
    struct cl_engine_base b;  /* first: model, options, surfaces, counters, crossing */
    SUNContext ctx;           /* owned */
    void *mem;                /* ERKStep memory, owned */
    N_Vector y;               /* working state, owned */
    char note[256];
    void *helper;             /* second ERKStep that re-integrates to each crossing, owned */
    N_Vector yh;              /* its vector, owned */
    ARKodeButcherTable table; /* the table both use, owned */
    double e0;                /* J, energy at the initial state: the level outputs are projected onto
                                 under relaxation (default NAN: no relaxation) */
    long projections, projection_iters; /* outputs projected, Newton steps (default 0) */
    SUNAdaptController ctrl;  /* step controller (integrator.controller), owned; NULL: ERKStep's own */
};

const char *const cl_controller_names[] = {"default", "pid", "pi", "i", "expgus", "impgus", "imexgus", "soderlind",
                                           NULL};

int cl_controller_find(const char *name)
{
    for (int i = 0; cl_controller_names[i]; i++) {
        if (strcmp(cl_controller_names[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

/* SUNDIALS' controller c with its default parameters (Soderlind: k[0..4]); NULL for CL_CTRL_NONE. */
static SUNAdaptController make_controller(int c, const double *k, SUNContext ctx)
{
    SUNAdaptController C = NULL;
    switch (c) {
    case CL_CTRL_PID:
        return SUNAdaptController_PID(ctx);
    case CL_CTRL_PI:
        return SUNAdaptController_PI(ctx);
    case CL_CTRL_I:
        return SUNAdaptController_I(ctx);
    case CL_CTRL_EXPGUS:
        return SUNAdaptController_ExpGus(ctx);
    case CL_CTRL_IMPGUS:
        return SUNAdaptController_ImpGus(ctx);
    case CL_CTRL_IMEXGUS:
        return SUNAdaptController_ImExGus(ctx);
    case CL_CTRL_SODERLIND:
        if ((C = SUNAdaptController_Soderlind(ctx)) &&
            SUNAdaptController_SetParams_Soderlind(C, k[0], k[1], k[2], k[3], k[4]) != SUN_SUCCESS) {
            SUNAdaptController_Destroy(C);
            C = NULL;
        }
        return C;
    default:
        return NULL;
    }
}

static int erk_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    /* -1: unrecoverable, f is undefined there */
    return cl_engine_rhs(ud, t, cl_nvector_data(y), cl_nvector_data(ydot)) ? -1 : 0;
}

/* Error weights 1 / (rtol |y_i| + atol): ARKODE's own (arkEwtSetSS) in one pass instead of four
 * vector operations (abs, scale, add constant, invert), the same floating-point result. */
static int erk_ewt(N_Vector y, N_Vector w, void *ud)
{
    const struct cl_engine_base *b = ud;
    const double *yd = cl_nvector_data(y);
    double *wd = cl_nvector_data(w);
    for (int i = 0; i < b->m->neq; i++) {
        double d = b->o.rtol * fabs(yd[i]) + b->o.atol;
        if (!(d > 0.0)) {
            return -1;
        }
        wd[i] = 1.0 / d;
    }
    return 0;
}

static int erk_g(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    return cl_engine_roots(ud, t, cl_nvector_data(y), g) ? -1 : 0;
}

/* Relaxation's invariant and its gradient (relaxation runs only on the plain state, neq = dim). */
static int erk_relax_fn(N_Vector y, sunrealtype *r, void *ud)
{
    const struct cl_engine_base *b = ud;
    *r = cl_model_energy(b->m, cl_nvector_data(y));
    return isfinite(*r) ? 0 : 1; /* > 0: recoverable, ARKODE retries with a smaller step */
}

static int erk_relax_jac(N_Vector y, N_Vector J, void *ud)
{
    const struct cl_engine_base *b = ud;
    return cl_model_energy_grad(b->m, cl_nvector_data(y), cl_nvector_data(J)) == 0 ? 0 : -1;
}

/* Put y back onto E(y) = e0 along grad E: y <- y - (E(y) - e0) grad E / |grad E|^2, until
 * |E - e0| <= 4 eps |e0| (one or two steps from the interpolant's 1e-4..1e-8; at most 4). The
 * correction is of the size of the interpolation error, so the state stays as accurate as the
 * interpolant was while the energy error drops to round-off. */
static void project(struct erk *s, double *y)
{
    const struct cl_model *m = s->b.m;
    int n = m->sys->dim;
    s->projections++;
    for (int it = 0; it < 4; it++) {
        double dE = cl_model_energy(m, y) - s->e0, g[CL_MAX_DIM] = {0}, g2 = 0;
        if (!(fabs(dE) > 4.0 * 2.220446049250313e-16 * fabs(s->e0)) || cl_model_energy_grad(m, y, g) != 0) {
            return;
        }
        for (int i = 0; i < n; i++) {
            g2 += g[i] * g[i];
        }
        if (!(g2 > 0.0)) {
            return;
        }
        for (int i = 0; i < n; i++) {
            y[i] -= dE * g[i] / g2;
        }
        s->projection_iters++;
    }
}

static void erk_free(void *p)
{
    struct erk *s = p;
    if (!s) {
        return;
    }
    if (s->mem) {
        ARKodeFree(&s->mem);
    }
    if (s->helper) {
        ARKodeFree(&s->helper);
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
    if (s->ctrl) { /* ARKODE does not free a controller it was given */
        SUNAdaptController_Destroy(s->ctrl);
    }
    if (s->ctx) {
        SUNContext_Free(&s->ctx);
    }
    free(s);
}

/* The method's Butcher table: chaoslab's own (methods.c) or one of ARKODE's, by its ID. */
static ARKodeButcherTable load_table(const struct cl_method *meth)
{
    const struct cl_tableau *t = meth->tab;
    if (!t) {
        return ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)meth->arkode_table);
    }
    return ARKodeButcherTable_Create(t->s, t->q, t->p, (sunrealtype *)t->c, (sunrealtype *)t->A, (sunrealtype *)t->b,
                                     (sunrealtype *)t->d);
}

static void *erk_create(struct cl_model *m, const struct cl_method *meth,
                        const struct cl_integrator_opts *o, double t0, const double *y0,
                        struct cl_error *e)
{
    struct erk *s = calloc(1, sizeof *s);
    ARKodeButcherTable B = NULL;
    int flag = 0;
    if (!s) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory creating the ARKODE integrator");
        return NULL;
    }
    cl_engine_base_init(&s->b, m, meth, o);
    s->e0 = NAN;
    if (cl_engine_context(&s->b, &s->ctx) != 0 || !(s->y = cl_nvector_new(m->neq, s->ctx))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the SUNDIALS context or vector");
        goto fail;
    }
    memcpy(cl_nvector_data(s->y), y0, (size_t)m->neq * sizeof(double));
    if (!(s->mem = ERKStepCreate(erk_rhs, t0, s->y, s->ctx))) {
        cl_error_set(e, CL_ERR_SOLVER, "ERKStepCreate failed");
        goto fail;
    }
    ARKodeSetUserData(s->mem, &s->b);
    if (!(B = load_table(meth))) {
        cl_error_set(e, CL_ERR_SOLVER, "cannot build the Butcher table of %s", meth->name);
        goto fail;
    }
    if ((flag = ERKStepSetTable(s->mem, B)) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "ERKStepSetTable(%s) failed: %s", meth->name, s->b.solver_msg);
        goto fail;
    }
    if (o->dt > 0.0) {
        flag = ARKodeSetFixedStep(s->mem, o->dt);
    } else if (!cl_method_can(meth, CL_CAP_ADAPTIVE)) {
        cl_error_set(e, CL_ERR_SCENE,
                     "method %s has no embedded error estimate, so it cannot adapt its step: "
                     "set integrator.dt for fixed steps",
                     meth->name);
        goto fail;
    } else {
        flag = ARKodeWFtolerances(s->mem, erk_ewt);
    }
    if (flag != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "setting the step mode failed: %s", s->b.solver_msg);
        goto fail;
    }
    if (o->controller != CL_CTRL_NONE) {
        if (o->dt > 0.0) { /* the scene refuses this too; here for other callers */
            cl_error_set(e, CL_ERR_SCENE, "a step controller with fixed steps: fixed steps have no step control");
            goto fail;
        }
        if (!(s->ctrl = make_controller(o->controller, o->soderlind, s->ctx)) ||
            ARKodeSetAdaptController(s->mem, s->ctrl) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "cannot set the step controller %s: %s",
                         o->controller > 0 && o->controller <= CL_CTRL_SODERLIND ? cl_controller_names[o->controller] : "?",
                         s->b.solver_msg);
            goto fail;
        }
    }
    if (o->relax) {
        double g[CL_MAX_DIM];
        if (m->neq != m->sys->dim || cl_model_energy_grad(m, y0, g) != 0) {
            cl_error_set(e, CL_ERR_SCENE, "relaxation needs the system's energy and its gradient and the plain state "
                         "(no work, tangent vectors or second trajectory)");
            goto fail;
        }
        s->e0 = cl_model_energy(m, y0);
        /* ARKODE's Newton iteration for r stops when the residual F(r) = E(y_n + r d) - E(y_n) -
         * r h sum b_i grad E(z_i) . f(z_i) is below res_tol or the update below rel_tol |r|. F is
         * computed to a few eps |E| and F'(1) = O(h^2 |E|), so the defaults (4 eps absolute, 4 eps
         * relative) cannot be met once |E| >> 1 or h is short: from rest the first steps are ~1e-8 s,
         * every failed relaxation shrinks the step, and it collapses to t + h = t (fixed steps fail
         * with ARK_RELAX_FAIL). So: 8 eps max(|E0|, 1) for F, and sqrt(eps) for the update (Newton
         * converges quadratically: the error after an update below 1.5e-8 is ~1e-16). */
        double eps = 2.220446049250313e-16;
        if ((flag = ARKodeSetRelaxFn(s->mem, erk_relax_fn, erk_relax_jac)) != 0 ||
            (flag = ARKodeSetRelaxResTol(s->mem, 8.0 * eps * fmax(fabs(s->e0), 1.0))) != 0 ||
            (flag = ARKodeSetRelaxTol(s->mem, 1.5e-8, 1e-14)) != 0) {
            cl_error_set(e, CL_ERR_SCENE, "relaxation with %s failed: %s", meth->name, s->b.solver_msg);
            goto fail;
        }
    }
    int exact = o->exact_outputs && !o->relax; /* a stop under relaxation collapses the step */
    int degree = meth->dense_degree;
    if (exact && degree > 3) {
        degree = 3;
    }
    ARKodeSetInterpolantDegree(s->mem, degree);
    ARKodeSetMaxNumSteps(s->mem, o->max_steps);
    if (o->h0 > 0.0 && o->dt <= 0.0) {
        ARKodeSetInitStep(s->mem, o->h0);
    }
    if (o->relax) {
        snprintf(s->note, sizeof s->note, "relaxation at every step; outputs interpolated (Hermite degree %d) and "
                 "projected onto E = E0 along grad E", degree);
    } else {
        snprintf(s->note, sizeof s->note, "%s, Hermite degree %d",
                 exact ? "exact (stop time at every output)" : "interpolated", degree);
    }
    if (s->b.nsurf > 0) {
        int dirs[2 * CL_MAX_SURFACES] = {0};
        if (ARKodeRootInit(s->mem, 2 * s->b.nsurf, erk_g) != 0 ||
            ARKodeSetRootDirection(s->mem, dirs) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "ARKodeRootInit failed: %s", s->b.solver_msg);
            goto fail;
        }
        ARKodeSetNoInactiveRootWarn(s->mem);
    }
    s->table = B;
    return s;
fail:
    if (B) {
        ARKodeButcherTable_Free(B);
    }
    erk_free(s);
    return NULL;
}

/* Put a root ERKStep reported onto the true trajectory: re-integrate from the exact start of
 * the step that holds it (y_n from the interpolant at tau = -1, exact) to t_root with a second
 * ERKStep and a stop time, then one Henon step onto the surface (docs/sections.md, "Refining the root state":
 * crossings to 1e-15..1e-12 instead of the interpolant's 1e-10..4e-8). This puts the root's
 * state in s->b.crossing, and the size of the step that holds it in *hp. */
static enum cl_status refine(struct erk *s, double troot, double *hp, struct cl_error *e)
{
    double tcur = 0, h = 0, tr = 0;
    int neq = s->b.m->neq;
    ARKodeGetCurrentTime(s->mem, &tcur);
    ARKodeGetLastStep(s->mem, &h);
    *hp = h;
    if (!s->helper) {
        if (!(s->yh = N_VClone(s->y)) || !(s->helper = ERKStepCreate(erk_rhs, tcur - h, s->y, s->ctx))) {
            return cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator");
        }
        ARKodeSetUserData(s->helper, &s->b);
        ERKStepSetTable(s->helper, s->table);
        if (s->b.o.dt > 0.0) {
            ARKodeSetFixedStep(s->helper, s->b.o.dt);
        } else {
            ARKodeSStolerances(s->helper, s->b.o.rtol, s->b.o.atol);
        }
        ARKodeSetInterpolantDegree(s->helper, 3);
        ARKodeSetMaxNumSteps(s->helper, -1);
    }
    ARKodeGetDky(s->mem, tcur - h, 0, s->yh);
    ARKodeReset(s->helper, tcur - h, s->yh);
    if (s->b.o.dt > 0.0) {
        ARKodeSetFixedStep(s->helper, s->b.o.dt);
    }
    double *yc = s->b.crossing.y;
    if (troot > tcur - h) {
        ARKodeSetStopTime(s->helper, troot);
        int flag = ARKodeEvolve(s->helper, troot, s->yh, &tr, ARK_NORMAL);
        if (flag < 0) {
            if (s->b.fail.code) { /* an interrupt, or f undefined: say which, as erk_advance does */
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

static enum cl_status erk_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct erk *s = p;
    memcpy(cl_nvector_data(s->y), y, (size_t)s->b.m->neq * sizeof(double));
    double h = 0;
    ARKodeGetCurrentStep(s->mem, &h); /* keep the step size: a reset would estimate it anew */
    if (ARKodeReset(s->mem, t, s->y) != 0 || (s->b.o.dt <= 0.0 && h > 0.0 && ARKodeSetInitStep(s->mem, h) != 0)) {
        return cl_error_set(e, CL_ERR_SOLVER, "ARKodeReset at t = %.17g failed: %s", t, s->b.solver_msg);
    }
    return CL_OK;
}

static enum cl_status erk_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    struct erk *s = p;
    long nst = 0;
    ARKodeGetNumSteps(s->mem, &nst);
    long left = cl_engine_steps_left(&s->b, nst);
    if (left <= 0) { /* the budget is spent: not one step more (ERKStep's limit is per call) */
        double tcur = 0, h = 0;
        ARKodeGetCurrentTime(s->mem, &tcur);
        ARKodeGetCurrentStep(s->mem, &h);
        ARKodeGetDky(s->mem, tcur, 0, s->y);
        *t = tcur;
        return cl_engine_budget_error(&s->b, tcur, h, cl_nvector_data(s->y),
                                      "; if that step is tiny for this problem it is stiff for an explicit method: "
                                      "try integrator.method = cvode_bdf (or raise integrator.max_steps)", e);
    }
    ARKodeSetMaxNumSteps(s->mem, left);
    sunrealtype tret = 0;
    int flag;
    s->b.have_crossing = 0;
    for (;;) {
        if (s->b.o.exact_outputs && !s->b.o.relax) {
            ARKodeSetStopTime(s->mem, tout); /* one-shot in 6.4.1: set before every call */
        }
        flag = ARKodeEvolve(s->mem, tout, s->y, &tret, ARK_NORMAL);
        if (flag != ARK_ROOT_RETURN) {
            break;
        }
        int rf[2 * CL_MAX_SURFACES] = {0};
        ARKodeGetRootInfo(s->mem, rf);
        int k = cl_engine_which(rf, s->b.nsurf);
        if (k < 0) {
            continue; /* an extremum of a surface function: it only splits the step */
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
        double tcur = tret, h = 0;
        ARKodeGetCurrentTime(s->mem, &tcur);
        ARKodeGetCurrentStep(s->mem, &h);
        enum cl_status rc = CL_ERR_SOLVER;
        if (s->b.fail.code) {
            rc = cl_engine_rhs_error(&s->b, tcur, cl_nvector_data(s->y), e);
        } else if (flag == ARK_TOO_MUCH_WORK) {
            ARKodeGetDky(s->mem, tcur, 0, s->y);
            cl_engine_budget_error(&s->b, tcur, h, cl_nvector_data(s->y),
                                   "; if that step is tiny for this problem it is stiff for an explicit method: "
                                   "try integrator.method = cvode_bdf (or raise integrator.max_steps)", e);
        } else {
            ARKodeGetDky(s->mem, tcur, 0, s->y);
            cl_model_format_state(s->b.m, cl_nvector_data(s->y), st, sizeof st);
            cl_error_set(e, CL_ERR_SOLVER, "ERKStep failed with %s at t = %.17g, step %.3g (%s)%s%s",
                         name ? name : "?", tcur, h, st, s->b.solver_msg[0] ? ": " : "", s->b.solver_msg);
        }
        free(name);
        return rc;
    }
    if (s->b.o.relax) {
        project(s, cl_nvector_data(s->y)); /* the output only: ERKStep keeps its own state */
    }
    memcpy(y, cl_nvector_data(s->y), (size_t)s->b.m->neq * sizeof(double));
    return CL_OK;
}

static void erk_stats(void *p, struct cl_stats *st)
{
    struct erk *s = p;
    long v = 0;
    cl_engine_stats_base(&s->b, st); /* rhs_evals: every evaluation, steps, roots, helper */
    ARKodeGetNumSteps(s->mem, &v);
    st->steps = v;
    ARKodeGetNumStepAttempts(s->mem, &v);
    st->attempts = v;
    ARKodeGetNumErrTestFails(s->mem, &v);
    st->failed = v;
    sunrealtype h = 0;
    ARKodeGetLastStep(s->mem, &h);
    st->last_step = h;
    if (s->b.o.relax) {
        ARKodeGetNumRelaxFnEvals(s->mem, &st->relax_fn_evals);
        ARKodeGetNumRelaxJacEvals(s->mem, &st->relax_jac_evals);
        ARKodeGetNumRelaxFails(s->mem, &st->relax_fails);
        ARKodeGetNumRelaxBoundFails(s->mem, &st->relax_bound_fails);
        ARKodeGetNumRelaxSolveFails(s->mem, &st->relax_solve_fails);
        ARKodeGetNumRelaxSolveIters(s->mem, &st->relax_solve_iters);
        st->projections = s->projections;
        st->projection_iters = s->projection_iters;
    }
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
    .crossing = cl_engine_crossing,
    .reset = erk_reset,
    .stats = erk_stats,
    .free = erk_free,
    .output_note = erk_note,
};
