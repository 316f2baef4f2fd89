/* erk.c - the ARKODE ERKStep engine: explicit Runge-Kutta tables, adaptive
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
 * Step control: SUNDIALS' SUNAdaptController named by integrator.controller (its constructor is a row
 * of cl_controllers[], methods.c; made with the engine's context, owned and freed by the engine), or
 * ERKStep's built-in one; the section helper below keeps
 * the built-in one (it only re-integrates the piece of one step).
 * Stability (integrator.stability; engine.h "Stability", README "Stability-limited steps"): a
 * stability function gives ARKODE the step the table's stability region allows for the eigenvalues
 * of the system's Jacobian (stability.c), ARKODE caps each step at CL_STAB_CFL times it and counts
 * the steps it capped; erk_stab below also notes when and for how long (first, last, time). */
#include "engine/methods.h"
#include "engine/stability.h"

#include <arkode/arkode_butcher_erk.h>
#include <float.h>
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
    struct cl_arkode a;       /* first: the base, ERKStep, its vector, the crossing helper */
    char note[256];
    ARKodeButcherTable table; /* the table both steppers use, owned */
    double e0;                /* J, energy at the initial state: the level outputs are projected onto
                                 under relaxation (default NAN: no relaxation) */
    long projections, projection_iters; /* outputs projected, Newton steps (default 0) */
    SUNAdaptController ctrl;  /* step controller (integrator.controller), owned; NULL: ERKStep's own */
    struct cl_stab stab;      /* the stability check (integrator.stability); stab.R NULL when off */
    long stab_seen;           /* ARKodeGetNumExpSteps at the last call of the stability function */
    int stab_bound;           /* 1: that call returned a limit (ARKODE may have taken it) */
    int stab_open;            /* 1: ARKODE's hold band is closed (fixed-step bounds 1, 1) near the limit */
    double stab_t;            /* s, the end of the last accepted step that function saw */
    double stab_h;            /* s, its size (0: none yet) */
    double stab_span;         /* s, the time all accepted steps it saw cover (steps redone after a reset
                                 count again, in both) */
    double stab_first, stab_last; /* s, start of the first and end of the last accepted step whose size
                                     the stability limit set (NAN: none yet) */
    double stab_time;         /* s, the time those steps cover (default 0) */
};

/* SUNDIALS' controller c (a row of cl_controllers[]) with its default parameters, Soderlind's set to
 * k[0..4]; NULL for CL_CTRL_NONE or when SUNDIALS fails (with the failed call in why). */
static SUNAdaptController make_controller(int c, const double *k, SUNContext ctx, char *why, size_t wl)
{
    if (c <= CL_CTRL_NONE || c > CL_CTRL_SODERLIND || !cl_controllers[c].make) {
        snprintf(why, wl, "no such controller");
        return NULL;
    }
    SUNAdaptController C = cl_controllers[c].make(ctx);
    if (!C) {
        snprintf(why, wl, "its SUNAdaptController constructor failed");
        return NULL;
    }
    SUNErrCode flag;
    if (cl_controllers[c].soderlind &&
        (flag = SUNAdaptController_SetParams_Soderlind(C, k[0], k[1], k[2], k[3], k[4])) != SUN_SUCCESS) {
        snprintf(why, wl, "SUNAdaptController_SetParams_Soderlind failed (%d)", (int)flag);
        SUNAdaptController_Destroy(C);
        return NULL;
    }
    return C;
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

/* ARKODE's stability function (ARKodeSetStabilityFn). ARKODE calls it once per step attempt,
 * after the error test, with the attempt's end (t = t_n + h) when the step passed and the old
 * t_n when it failed (arkCheckTemporalError, arkode.c in SUNDIALS 7.1.1), and then counts the
 * attempt's decision in ARKodeGetNumExpSteps or ARKodeGetNumAccSteps. So the decision taken
 * here at the previous call shows now: if NumExpSteps grew, the step just attempted got its size
 * from the stability limit, and if it passed (t moved), it goes into first / last / time. After
 * a call that returned no limit (0) the decision was the error estimate's, and nothing is asked:
 * on most steps this costs a comparison or two. */
static int erk_stab(N_Vector y, sunrealtype t, sunrealtype *hstab, void *ud)
{
    struct erk *s = ud;
    long nexp = s->stab_seen;
    if (s->stab_bound && ARKodeGetNumExpSteps(s->a.mem, &nexp) != ARK_SUCCESS) {
        snprintf(s->a.b.solver_msg, sizeof s->a.b.solver_msg, "ARKodeGetNumExpSteps failed in the stability function");
        return -1;
    }
    int limited = nexp > s->stab_seen; /* the attempt just judged had the size the limit set */
    s->stab_seen = nexp;
    int first = s->stab_h == 0.0; /* no step passed yet: ARKODE may grow the next one 1e4-fold */
    double h = fabs(t - s->stab_t);
    if (h > 0.0) { /* the attempt passed: the step [stab_t, t] */
        if (limited) {
            if (isnan(s->stab_first)) {
                s->stab_first = s->stab_t;
            }
            s->stab_last = t;
            s->stab_time += h;
        }
        s->stab_span += h;
        s->stab_t = t;
        s->stab_h = h;
    } else if (ARKodeGetCurrentStep(s->a.mem, &h) != ARK_SUCCESS) { /* a failed attempt (rare): its size */
        snprintf(s->a.b.solver_msg, sizeof s->a.b.solver_msg, "ARKodeGetCurrentStep failed in the stability function");
        return -1;
    }
    double hs = cl_stab_skip(&s->stab, h, first) ? 0.0 : cl_stab_step(&s->stab, t, cl_nvector_data(y), h, first);
    /* ARKODE keeps the step when the new one is 1 to 1.5 times it (ARKodeSetFixedStepBounds, there
     * for implicit methods' Jacobian reuse), so a step below the cap by less than that would never
     * grow to it: with the cap inside that band, the band is closed (1, 1) until it is not. */
    int open = hs > 0.0 && CL_STAB_CFL * hs < CL_STAB_HOLD * h;
    if (open != s->stab_open && ARKodeSetFixedStepBounds(s->a.mem, 1.0, open ? 1.0 : CL_STAB_HOLD) == 0) {
        s->stab_open = open;
    }
    s->stab_bound = hs > 0.0;
    *hstab = hs;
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
    const struct cl_model *m = s->a.b.m;
    int n = m->sys->dim;
    s->projections++;
    for (int it = 0; it < 4; it++) {
        double dE = cl_model_energy(m, y) - s->e0, g[CL_MAX_DIM] = {0}, g2 = 0;
        if (!(fabs(dE) > 4.0 * DBL_EPSILON * fabs(s->e0)) || cl_model_energy_grad(m, y, g) != 0) {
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
    cl_arkode_free(&s->a);
    if (s->table) {
        ARKodeButcherTable_Free(s->table);
    }
    if (s->ctrl) { /* ARKODE does not free a controller it was given */
        SUNAdaptController_Destroy(s->ctrl);
    }
    cl_stab_free(&s->stab);
    cl_arkode_free_context(&s->a);
    free(s);
}

/* The method's Butcher table: chaoslab's own (methods.c) or one of ARKODE's, by its ID. */
static ARKodeButcherTable load_table(const struct cl_method *meth)
{
    const struct cl_tableau *t = meth->tab;
    if (!t) {
        return ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)meth->variant);
    }
    return ARKodeButcherTable_Create(t->s, t->q, t->p, (sunrealtype *)t->c, (sunrealtype *)t->A, (sunrealtype *)t->b,
                                     (sunrealtype *)t->d);
}

static void *erk_helper(struct cl_arkode *a, double t0, struct cl_error *e);

/* The step controller and the stability check of o (adaptive steps only): 0, or -1 with e filled. */
static int erk_set_controls(struct erk *s, struct cl_model *m, const struct cl_method *meth,
                            const struct cl_integrator_opts *o, double t0, struct cl_error *e)
{
    int flag = 0;
    if (o->controller != CL_CTRL_NONE) {
        if (o->dt > 0.0) { /* the scene refuses this too; here for other callers */
            cl_error_set(e, CL_ERR_SCENE, "a step controller with fixed steps: fixed steps have no step control");
            return -1;
        }
        char why[128];
        if (!(s->ctrl = make_controller(o->controller, o->soderlind, s->a.ctx, why, sizeof why))) {
            cl_error_set(e, CL_ERR_SOLVER, "cannot set the step controller %s: %s", cl_controller_name(o->controller),
                         why);
            return -1;
        }
        if ((flag = ARKodeSetAdaptController(s->a.mem, s->ctrl)) != ARK_SUCCESS) {
            cl_error_set(e, CL_ERR_SOLVER, "cannot set the step controller %s: ARKodeSetAdaptController failed (%d): %s",
                         cl_controller_name(o->controller), flag, s->a.b.solver_msg);
            return -1;
        }
    }
    /* The stability check: adaptive steps only (a fixed step has no size to choose). */
    if (o->stability && o->dt <= 0.0) {
        if (cl_stab_init(&s->stab, m, meth, CL_STAB_CFL, e) != CL_OK) {
            return -1;
        }
        if (ARKodeSetStabilityFn(s->a.mem, erk_stab, s) != 0 || ARKodeSetCFLFraction(s->a.mem, CL_STAB_CFL) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "cannot set the stability function: %s", s->a.b.solver_msg);
            return -1;
        }
        s->stab_t = t0;
    }
    return 0;
}

/* Relaxation (o->relax): the energy kept at every step end: 0, or -1 with e filled. */
static int erk_set_relaxation(struct erk *s, struct cl_model *m, const struct cl_method *meth,
                              const struct cl_integrator_opts *o, const double *y0, struct cl_error *e)
{
    int flag = 0;
    if (o->relax) {
        double g[CL_MAX_DIM];
        if (m->neq != m->sys->dim || cl_model_energy_grad(m, y0, g) != 0) {
            cl_error_set(e, CL_ERR_SCENE, "relaxation needs the system's energy and its gradient and the plain state "
                         "(no work, tangent vectors or second trajectory)");
            return -1;
        }
        s->e0 = cl_model_energy(m, y0);
        /* ARKODE's Newton iteration for r stops when the residual F(r) = E(y_n + r d) - E(y_n) -
         * r h sum b_i grad E(z_i) . f(z_i) is below res_tol or the update below rel_tol |r|. F is
         * computed to a few eps |E| and F'(1) = O(h^2 |E|), so the defaults (4 eps absolute, 4 eps
         * relative) cannot be met once |E| >> 1 or h is short: from rest the first steps are ~1e-8 s,
         * every failed relaxation shrinks the step, and it collapses to t + h = t (fixed steps fail
         * with ARK_RELAX_FAIL). So: 8 eps max(|E0|, 1) for F, and sqrt(eps) for the update (Newton
         * converges quadratically: the error after an update below 1.5e-8 is ~1e-16). */
        double eps = DBL_EPSILON;
        if ((flag = ARKodeSetRelaxFn(s->a.mem, erk_relax_fn, erk_relax_jac)) != 0 ||
            (flag = ARKodeSetRelaxResTol(s->a.mem, 8.0 * eps * fmax(fabs(s->e0), 1.0))) != 0 ||
            (flag = ARKodeSetRelaxTol(s->a.mem, 1.5e-8, 1e-14)) != 0) {
            cl_error_set(e, CL_ERR_SCENE, "relaxation with %s failed: %s", meth->name, s->a.b.solver_msg);
            return -1;
        }
    }
    return 0;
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
    cl_engine_base_init(&s->a.b, m, meth, o);
    s->a.stepper = "ERKStep";
    s->a.budget_advice = "; if that step is tiny for this problem it is stiff for an explicit method: "
                         "try integrator.method = cvode_bdf (or raise integrator.max_steps)";
    s->a.stop_at_outputs = o->exact_outputs && !o->relax; /* a stop under relaxation collapses the step */
    s->a.helper_create = erk_helper;
    s->e0 = NAN;
    if (cl_engine_context(&s->a.b, &s->a.ctx) != 0 || !(s->a.y = cl_nvector_new(m->neq, s->a.ctx))) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the SUNDIALS context or vector");
        goto fail;
    }
    memcpy(cl_nvector_data(s->a.y), y0, (size_t)m->neq * sizeof(double));
    if (!(s->a.mem = ERKStepCreate(erk_rhs, t0, s->a.y, s->a.ctx))) {
        cl_error_set(e, CL_ERR_SOLVER, "ERKStepCreate failed");
        goto fail;
    }
    if ((flag = ARKodeSetUserData(s->a.mem, &s->a.b)) != ARK_SUCCESS) {
        cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetUserData failed (%d): %s", flag, s->a.b.solver_msg);
        goto fail;
    }
    if (!(B = load_table(meth))) {
        cl_error_set(e, CL_ERR_SOLVER, "cannot build the Butcher table of %s", meth->name);
        goto fail;
    }
    if ((flag = ERKStepSetTable(s->a.mem, B)) != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "ERKStepSetTable(%s) failed: %s", meth->name, s->a.b.solver_msg);
        goto fail;
    }
    if (o->dt > 0.0) {
        flag = ARKodeSetFixedStep(s->a.mem, o->dt);
    } else if (!cl_method_can(meth, CL_CAP_ADAPTIVE)) {
        cl_error_set(e, CL_ERR_SCENE,
                     "method %s has no embedded error estimate, so it cannot adapt its step: "
                     "set integrator.dt for fixed steps",
                     meth->name);
        goto fail;
    } else {
        flag = ARKodeWFtolerances(s->a.mem, erk_ewt);
    }
    if (flag != 0) {
        cl_error_set(e, CL_ERR_SOLVER, "setting the step mode failed: %s", s->a.b.solver_msg);
        goto fail;
    }
    if (erk_set_controls(s, m, meth, o, t0, e) != 0) {
        goto fail;
    }
    s->stab_first = s->stab_last = NAN;
    if (erk_set_relaxation(s, m, meth, o, y0, e) != 0) {
        goto fail;
    }
    int exact = o->exact_outputs && !o->relax; /* a stop under relaxation collapses the step */
    int degree = meth->dense_degree;
    if (exact && degree > 3) {
        degree = 3;
    }
    if ((flag = ARKodeSetInterpolantDegree(s->a.mem, degree)) != ARK_SUCCESS) {
        cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetInterpolantDegree(%d) failed (%d): %s", degree, flag, s->a.b.solver_msg);
        goto fail;
    }
    if ((flag = ARKodeSetMaxNumSteps(s->a.mem, o->max_steps)) != ARK_SUCCESS) {
        cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetMaxNumSteps(%ld) failed (%d): %s", o->max_steps, flag, s->a.b.solver_msg);
        goto fail;
    }
    if (o->h0 > 0.0 && o->dt <= 0.0 && (flag = ARKodeSetInitStep(s->a.mem, o->h0)) != ARK_SUCCESS) {
        cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetInitStep(%g) failed (%d): %s", o->h0, flag, s->a.b.solver_msg);
        goto fail;
    }
    if (o->relax) {
        s->a.b.o.stop_final = 0; /* a stop under relaxation collapses the step: the end is projected too */
        snprintf(s->note, sizeof s->note, "relaxation at every step; outputs interpolated (Hermite degree %d) and "
                 "projected onto E = E0 along grad E", degree);
    } else if (exact) { /* what produced the outputs: the steps (degree 3 serves only the crossing helper) */
        snprintf(s->note, sizeof s->note, "exact (stop time at every output)");
    } else {
        if (cl_method_exact_default(meth, o->dt > 0.0)) { /* where auto would stop: measure what it costs */
            cl_arkode_interp_check_init(&s->a, t0);
        }
        snprintf(s->note, sizeof s->note, "interpolated (ERKStep's Hermite interpolant, degree %d, for a method of "
                 "order %d)%s", degree, meth->q, s->a.b.o.stop_final ? "; the last output an exact stop" : "");
    }
    if (s->a.b.nsurf > 0) {
        int dirs[2 * CL_MAX_SURFACES] = {0};
        if (ARKodeRootInit(s->a.mem, 2 * s->a.b.nsurf, erk_g) != 0 ||
            ARKodeSetRootDirection(s->a.mem, dirs) != 0) {
            cl_error_set(e, CL_ERR_SOLVER, "ARKodeRootInit failed: %s", s->a.b.solver_msg);
            goto fail;
        }
        if ((flag = ARKodeSetNoInactiveRootWarn(s->a.mem)) != ARK_SUCCESS) {
            cl_error_set(e, CL_ERR_SOLVER, "ARKodeSetNoInactiveRootWarn failed (%d): %s", flag, s->a.b.solver_msg);
            goto fail;
        }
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

/* The crossing helper (arkode.c): a second ERKStep with the same table and step mode, with
 * ERKStep's built-in controller (it only re-integrates the piece of one step), Hermite degree 3. */
static void *erk_helper(struct cl_arkode *a, double t0, struct cl_error *e)
{
    struct erk *s = (struct erk *)a;
    void *mem = ERKStepCreate(erk_rhs, t0, a->y, a->ctx);
    if (!mem) {
        cl_error_set(e, CL_ERR_NOMEM, "cannot create the section helper integrator: ERKStepCreate failed");
        return NULL;
    }
    int flag;
    const char *call = "ARKodeSetUserData";
    if ((flag = ARKodeSetUserData(mem, &a->b)) != ARK_SUCCESS ||
        (call = "ERKStepSetTable", flag = ERKStepSetTable(mem, s->table)) != ARK_SUCCESS ||
        (a->b.o.dt > 0.0 ? (call = "ARKodeSetFixedStep", flag = ARKodeSetFixedStep(mem, a->b.o.dt))
                         : (call = "ARKodeSStolerances", flag = ARKodeSStolerances(mem, a->b.o.rtol, a->b.o.atol))) !=
            ARK_SUCCESS ||
        (call = "ARKodeSetInterpolantDegree", flag = ARKodeSetInterpolantDegree(mem, 3)) != ARK_SUCCESS) {
        cl_error_set(e, CL_ERR_SOLVER, "setting up the section helper integrator: %s failed (%d): %s", call, flag,
                     a->b.solver_msg);
        ARKodeFree(&mem);
        return NULL;
    }
    return mem;
}

static enum cl_status erk_reset(void *p, double t, const double *y, struct cl_error *e)
{
    struct erk *s = p;
    memcpy(cl_nvector_data(s->a.y), y, (size_t)s->a.b.m->neq * sizeof(double));
    double h = 0;
    if (ARKodeGetCurrentStep(s->a.mem, &h) != ARK_SUCCESS) { /* keep the step size: a reset would estimate it anew */
        return cl_error_set(e, CL_ERR_SOLVER, "ARKodeGetCurrentStep before the reset at t = %.17g failed: %s", t,
                            s->a.b.solver_msg);
    }
    if (ARKodeReset(s->a.mem, t, s->a.y) != 0 || (s->a.b.o.dt <= 0.0 && h > 0.0 && ARKodeSetInitStep(s->a.mem, h) != 0)) {
        return cl_error_set(e, CL_ERR_SOLVER, "ARKodeReset at t = %.17g failed: %s", t, s->a.b.solver_msg);
    }
    s->stab_t = t; /* the next step starts here */
    return CL_OK;
}

static enum cl_status erk_advance(void *p, double tout, double *t, double *y, struct cl_error *e)
{
    struct erk *s = p;
    enum cl_status st = cl_arkode_advance(&s->a, tout, t, y, e);
    if (st == CL_OK && !s->a.b.have_crossing && s->a.b.o.relax) {
        project(s, y); /* the output only: ERKStep keeps its own state */
    }
    return st;
}

static void erk_stats(void *p, struct cl_stats *st)
{
    struct erk *s = p;
    cl_arkode_stats(&s->a, st);
    if (s->a.b.o.relax) {
        cl_arkode_got(ARKodeGetNumRelaxFnEvals(s->a.mem, &st->relax_fn_evals), "ARKodeGetNumRelaxFnEvals");
        cl_arkode_got(ARKodeGetNumRelaxJacEvals(s->a.mem, &st->relax_jac_evals), "ARKodeGetNumRelaxJacEvals");
        cl_arkode_got(ARKodeGetNumRelaxFails(s->a.mem, &st->relax_fails), "ARKodeGetNumRelaxFails");
        cl_arkode_got(ARKodeGetNumRelaxBoundFails(s->a.mem, &st->relax_bound_fails), "ARKodeGetNumRelaxBoundFails");
        cl_arkode_got(ARKodeGetNumRelaxSolveFails(s->a.mem, &st->relax_solve_fails), "ARKodeGetNumRelaxSolveFails");
        cl_arkode_got(ARKodeGetNumRelaxSolveIters(s->a.mem, &st->relax_solve_iters), "ARKodeGetNumRelaxSolveIters");
        st->projections = s->projections;
        st->projection_iters = s->projection_iters;
    }
    if (s->stab.R) {
        st->stab_checked = 1;
        cl_arkode_got(ARKodeGetNumExpSteps(s->a.mem, &st->stab_limited), "ARKodeGetNumExpSteps");
        cl_arkode_got(ARKodeGetNumAccSteps(s->a.mem, &st->acc_limited), "ARKodeGetNumAccSteps");
        st->stab_first_t = s->stab_first;
        st->stab_last_t = s->stab_last;
        st->stab_time = s->stab_time;
        st->stab_span = s->stab_span;
        st->stab_jac_evals = s->stab.jac_evals;
        st->stab_eigen_solves = s->stab.eigen_solves;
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
