/* engine.h - what the engines (integrator_*.c) share, internal to them: the state every
 * engine keeps whatever its library (model, options, surfaces, counters, the first RHS failure,
 * the current crossing) and the plumbing around it (callback bodies, crossing acceptance, error
 * messages, counters). engine.c implements it; main.c and the tests do not need it.
 *
 * Each engine's state struct begins with a struct cl_engine_base, so a pointer to the state is a
 * pointer to its base (C11 6.7.2.1) and cl_engine_crossing serves directly as the vtable's
 * crossing(). */
#ifndef CL_ENGINE_H
#define CL_ENGINE_H

#include "chaoslab.h"

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

struct cl_engine_base {
    struct cl_model *m;               /* not owned */
    const struct cl_method *meth;     /* not owned (static table) */
    struct cl_integrator_opts o;      /* copy; o.surf is the caller's: use surf[] */
    struct cl_surface surf[CL_MAX_SURFACES]; /* copies of the surfaces of section */
    int nsurf;                        /* surfaces in use (0: no crossings) */
    struct cl_rhs_failure fail;       /* the first failure of f in a step (not in Henon steps) */
    long nrhs0;                       /* m->nrhs at creation */
    long root_evals;                  /* root-function evaluations by the library's root finder */
    long ncross;                      /* crossings returned */
    long grazing;                     /* roots rejected as tangencies */
    long suspect;                     /* GSL: steps where s' changed sign but s did not */
    int have_crossing;                /* the last advance stopped at a crossing */
    struct cl_crossing crossing;      /* that crossing */
    char solver_msg[512];             /* last message the library reported (SUNDIALS), "" if none */
};

/* Fill b for integrating m with meth and o: copies the options and up to CL_MAX_SURFACES
 * surfaces, zeroes the counters, notes m->nrhs. */
void cl_engine_base_init(struct cl_engine_base *b, struct cl_model *m, const struct cl_method *meth,
                         const struct cl_integrator_opts *o);
/* f at (t, y) into f; a failure is kept in b->fail. Returns cl_model_rhs's code (0: ok). */
static inline int cl_engine_rhs(struct cl_engine_base *b, double t, const double *y, double *f)
{
    int rc = cl_model_rhs(t, y, f, b->m); /* inline: it is on the path of every RHS evaluation */
    if (rc != 0) {
        cl_rhs_failure_note(&b->fail, rc, t, y, b->m->neq);
    }
    return rc;
}
/* The surfaces' root functions at (t, x): g[2k] = a_k . x - c_k (the surface), g[2k+1] = a_k . f
 * (its time derivative, whose roots split steps so that two crossings inside one step are not
 * missed). f is not evaluated when every surface is kinematic. Returns cl_model_rhs's code. */
int cl_engine_surface_roots(struct cl_engine_base *b, double t, const double *x, double *g);
/* The body of a library's root callback: cl_engine_surface_roots, counted in b->root_evals, a
 * failure kept in b->fail. Returns cl_model_rhs's code. */
int cl_engine_roots(struct cl_engine_base *b, double t, const double *x, double *g);
/* The surface whose crossing SUNDIALS reported in rootinfo (2 root functions per surface), or -1
 * when only extrema of surface functions were found. */
int cl_engine_which(const int *rootinfo, int nsurf);
/* Henon's system for surface S: z = (t, x), dz/ds = (1, f) / (a . f). Returns 0, or -1 when f
 * fails (kept in *fail unless fail is NULL) or a . f is 0 or not finite. */
int cl_engine_henon_rhs(struct cl_engine_base *b, const struct cl_surface *S, const double *z, double *dz,
                        struct cl_rhs_failure *fail);
/* Move (t, x), a point on the true trajectory near surface k, exactly onto it with one RK4 step of
 * Henon's system (M. Henon, Physica D 5 (1982) 412): with s = a.x - c as independent variable,
 * dx/ds = f/s', dt/ds = 1/s', one step of size -s(x). Returns 0, or -1 when s' = 0 or f fails. */
int cl_engine_henon(struct cl_engine_base *b, int k, double *t, double *x);
/* The library found a crossing of surface k in direction (+1/-1) at t_root inside a step of size
 * h, and b->crossing.t, .y hold the point there. Henon-step it onto the surface; when that fails or
 * moves the time by more than |h| (s' = 0 at the root: a tangency, not a crossing) count it in
 * b->grazing and return 0; else record it (cl_engine_crossing_record) and return 1. */
int cl_engine_accept_crossing(struct cl_engine_base *b, int k, int direction, double t_root, double h,
                              double *t, double *y);
/* b->crossing.t, .y are on surface k, crossed in direction: set its surface, direction and
 * residual, count it, make the advance report it, and copy it to (*t, y). */
void cl_engine_crossing_record(struct cl_engine_base *b, int k, int direction, double *t, double *y);
/* The vtable's crossing(): 1 and *c filled if the last advance stopped at a crossing. */
int cl_engine_crossing(void *state, struct cl_crossing *c);
/* Steps left of integrator.max_steps after taken steps (<= 0: the budget is spent). */
long cl_engine_steps_left(const struct cl_engine_base *b, long taken);
/* The "step budget exhausted" error at (t, y) (y NULL: state unknown) with step size h; advice
 * ends the message ("; raise integrator.max_steps"). */
enum cl_status cl_engine_budget_error(const struct cl_engine_base *b, double t, double h, const double *y,
                                      const char *advice, struct cl_error *e);
/* The error for the RHS failure kept in b->fail or, when none was kept, for an interrupt at (t, y). */
enum cl_status cl_engine_rhs_error(const struct cl_engine_base *b, double t, const double *y,
                                   struct cl_error *e);
/* A SUNDIALS context for one engine: SUN_COMM_NULL (no MPI), SUNDIALS' own printing to stderr
 * replaced by a handler that keeps each error message in b->solver_msg for the chaoslab message
 * that follows (a user reads chaoslab's one line, not the library's; its logger, which would print
 * warnings itself, is compiled out by dev/build-sundials).
 * Returns 0, or -1 (no context made). */
int cl_engine_context(struct cl_engine_base *b, SUNContext *ctx);
/* The counters every engine keeps: st zeroed, then rhs_evals (since creation), root_evals,
 * crossings, grazing, suspect. */
void cl_engine_stats_base(const struct cl_engine_base *b, struct cl_stats *st);

/* ===== The ARKODE engines (engine_arkode.c): ERKStep and SPRKStep through ARKode* calls ===== */

struct cl_arkode {
    struct cl_engine_base b;  /* first: model, options, surfaces, counters, crossing */
    SUNContext ctx;           /* owned (freed by cl_arkode_free_context, after the engine's own objects) */
    void *mem;                /* the stepper's memory, owned */
    N_Vector y;               /* working state, owned */
    void *helper;             /* a second stepper that re-integrates to each crossing, owned (NULL until needed) */
    N_Vector yh;              /* its vector, owned */
    const char *stepper;      /* "ERKStep", "SPRKStep": named in messages */
    const char *budget_advice; /* ends the step-budget message ("; raise integrator.max_steps") */
    int stop_at_outputs;      /* 1: a stop time at every output (exact outputs) */
    /* The helper: a stepper of the same method, configured like a->mem, at t0 with a->y as template. */
    void *(*helper_create)(struct cl_arkode *a, double t0);
};

/* Advance to tout, or to the next accepted crossing (the engine's advance() contract). */
enum cl_status cl_arkode_advance(struct cl_arkode *a, double tout, double *t, double *y, struct cl_error *e);
/* The counters: steps, attempts, error-test failures, the last step, and the base counters. */
void cl_arkode_stats(const struct cl_arkode *a, struct cl_stats *st);
/* Free the steppers and vectors; then the engine frees its own objects and calls
 * cl_arkode_free_context. */
void cl_arkode_free(struct cl_arkode *a);
void cl_arkode_free_context(struct cl_arkode *a);

/* The smallest adaptive step, in units of DBL_EPSILON |tout|: below it t + h rounds to t. */
#define CL_HMIN_ULPS 4.0

/* ===== Stability of explicit Runge-Kutta steps (stability.c; README "Stability-limited steps") =====
 *
 * An explicit table applied to y' = lambda y multiplies y by R(h lambda), R its stability
 * polynomial; the step is stable where |R| <= 1. For the system's Jacobian J at the current state,
 * h_stab = min over its eigenvalues lambda of r(arg lambda) / |lambda|, r(phi) the distance from 0
 * to the boundary of that region along the ray at angle phi. ARKODE (arkAdapt, arkode_adapt.c in
 * SUNDIALS 7.1.1) calls the stability function once per step attempt, after the error test, and
 * takes h = min(h_acc, cfl h_stab); it counts the attempts where cfl h_stab was the smaller
 * (ARKodeGetNumExpSteps) and the others (ARKodeGetNumAccSteps; the two sum to the attempts; its
 * own default stability function returns 0, "none", so every run counts as accuracy-limited).
 * ERKStepSetStabilityFn, ERKStepSetCFLFraction and ERKStepGetNum{Exp,Acc}Steps are 7.1's
 * deprecated names for the same calls (arkode_erkstep.h); the counters are zeroed only on
 * creation, not by ARKodeReset. Ties (h_acc = cfl h_stab) count as stability-limited.
 *
 * Which eigenvalues count: those with Re lambda < -CL_STAB_DAMPING_MIN |lambda|, damped modes.
 * Growing ones (Re lambda > 0: a saddle, chaos) are the physics, which accuracy must follow; no
 * step makes them decay, nor should it. Undamped ones (the imaginary pairs of a conservative
 * system, whose computed real parts are rounding) and nearly undamped ones are oscillations the
 * error test already controls: near the imaginary axis |R(i w h)| - 1 is the method's amplitude
 * error, O((w h)^(q+1)), part of the local error the tolerance bounds; and the tables without an
 * imaginary interval (order 1, 2: Heun's R = 1 + z + z^2/2) have r -> 0 there, so counting a
 * pendulum with a trace of friction would call every step stability-limited. */

#define CL_STAB_MAX_STAGES 16  /* largest table checked (Verner 9(8): 16 stages) */
/* Rays from CL_STAB_DAMPING_MIN's angle to the negative real axis, about 1 degree apart. Between
 * two rays the smaller boundary is taken: never above the true one where r is monotone between
 * them (test_stability: at most 1e-4 above on 20000 angles of every table; below by up to 4 %
 * beyond 10 degrees from the imaginary axis, more only on Heun's and Euler's steep slopes near it
 * and at the thin spike along the real axis of ARK4(3)7L[2]SA). */
#define CL_STAB_RAYS 91
/* Step of the march along a ray: the boundaries of the shipped tables lie 0.4 to 7 from 0, and an
 * excursion out of the region narrower than this would be missed (test_stability finds none
 * against a march 50 times finer, on every ray of every table). */
#define CL_STAB_DR 0.05
/* Smallest damping ratio -Re lambda / |lambda| of an eigenvalue that counts (1 %: the mode loses
 * 6 % of its amplitude per period; below, an oscillation). */
#define CL_STAB_DAMPING_MIN 0.01
/* A limit found at least CL_STAB_SLACK times beyond the current step is "far": the check returns
 * no limit, and trusts that for the next 1, 2, 4, ... up to CL_STAB_REUSE_MAX steps without a
 * Jacobian (about one RHS evaluation) or eigenvalues (about ten), as long as the step stays
 * CL_STAB_SLACK times below it and each look finds it far again; one look that finds it near
 * makes every step look. The spectrum moves with the solution, which the steps resolve: it does
 * not grow fourfold between two looks. What this can miss: the onset of a stability limit, by at
 * most CL_STAB_REUSE_MAX steps, and a step that grows more than fourfold at once past the limit
 * (it goes uncapped that once; ARKODE's error test judges it, as without the check). */
#define CL_STAB_REUSE_MAX 256
#define CL_STAB_SLACK 4.0
/* ARKODE's CFL fraction: a step is at most cfl h_stab (ARKodeSetCFLFraction). Not ARKODE's
 * default 0.5, which doubles the work of a stiff run: measured on Prothero-Robinson (README
 * "Stability-limited steps"; RHS evaluations against the same run without the cap, whose
 * controller hunts along the boundary, rejecting steps), 0.9 costs rk45 +9 %, bs32 +10 %,
 * verner65 +8 % and saves vern98 1 %, dop853 41 %; 0.5 costs +97 %, +98 %, +94 %, +78 % and +6 %.
 * The 10 % left covers the change of J within a step and the eigenvalues' rounding. */
#define CL_STAB_CFL 0.9
/* ARKODE keeps the step when the controller's new one is 1 to CL_STAB_HOLD times it (its default
 * fixed-step bounds, HFIXED_LB 1 and HFIXED_UB 1.5); near the limit the ERK engine closes that band. */
#define CL_STAB_HOLD 1.5

/* The stability region of one table, along rays z = r e^(i phi), phi = pi/2 + delta. */
struct cl_stab_region {
    int stages;                              /* s: R has degree <= s */
    double gamma[CL_STAB_MAX_STAGES + 1];    /* R(z) = sum_j gamma[j] z^j, gamma[0] = 1 */
    double r[CL_STAB_RAYS];                  /* boundary along ray k (delta from asin(CL_STAB_DAMPING_MIN),
                                                evenly spaced, to pi/2) */
    double r_min;                            /* smallest r[k]: |z| below it is stable on every ray that counts */
    double real;                             /* boundary on the negative real axis (r[last]) */
    double imag;                             /* on the imaginary axis (0: none, as Heun's) */
};

/* R's coefficients gamma[0..s] of the s-stage explicit table (A row-major s x s, only its strict
 * lower triangle read; weights b): gamma_0 = 1, gamma_j = b^T A^(j-1) 1. 0, or -1 if s is out of
 * 1 .. CL_STAB_MAX_STAGES. */
int cl_stability_poly(int s, const double *A, const double *b, double *gamma);
/* The first r > 0 where |R(r e^(i phi))| passes 1 (0 when it does at once), R = sum gamma_j z^j
 * of degree s: a march of step dr (CL_STAB_DR for the regions), then bisection to 1e-15 relative. */
double cl_stability_boundary(const double *gamma, int s, double phi, double dr);
/* The region of an ARKODE ERK method (meth->tab or ARKODE's table by ID), computed on the first
 * call and kept for the process (thread-safe; not owned by the caller). NULL for other engines
 * or tables over CL_STAB_MAX_STAGES stages. */
const struct cl_stab_region *cl_stability_region(const struct cl_method *meth);
/* h_stab = min r(arg lambda) / |lambda| over the n eigenvalues (wr + i wi) that count (above);
 * INFINITY when none does. Between rays: the smaller of the two neighbours' r. */
double cl_stability_step(const struct cl_stab_region *R, const double *wr, const double *wi, int n);

/* One engine's check: its model's Jacobian, GSL's eigenvalue workspace, counters. */
struct cl_stab {
    const struct cl_stab_region *R;  /* the method's region (cached, not owned) */
    const struct cl_model *m;        /* not owned */
    int n;                           /* the system's dim: J's block that matters */
    double cfl;                      /* ARKODE's CFL fraction (the gate uses it) */
    void *w;                         /* gsl_eigen_nonsymm_workspace (dim > 1), owned */
    void *ev;                        /* gsl_vector_complex of the eigenvalues, owned */
    double h_lim;                    /* s, cfl h_stab (or its lower bound) at the last Jacobian (default 0) */
    int since;                       /* steps since that Jacobian */
    int reuse;                       /* steps that may pass without one (0: every step; doubles while far) */
    long jac_evals;                  /* Jacobians evaluated by the check */
    long eigen_solves;               /* of those, the ones the spectral bound did not settle */
};
/* Set up c for m (needs the system's Jacobian) and meth, with ARKODE's CFL fraction cfl. CL_OK,
 * or CL_ERR_SCENE (no Jacobian, no region) / CL_ERR_NOMEM with e filled. */
enum cl_status cl_stab_init(struct cl_stab *c, const struct cl_model *m, const struct cl_method *meth,
                            double cfl, struct cl_error *e);
void cl_stab_free(struct cl_stab *c);
/* h_stab at (t, y) for the stability function, h > 0 the step just attempted, first = 1 before
 * the first step passed (ARKODE may grow it 1e4-fold: always the eigenvalues). 0 for "no limit"
 * when J's spectral bound min(||J||, ||J^2||^(1/2)) puts the limit far (every boundary is >=
 * r_min), else h_stab from J's eigenvalues (gsl_eigen_nonsymm, balanced; dim 1: J itself). Call
 * it when cl_stab_skip says no. */
double cl_stab_step(struct cl_stab *c, double t, const double *y, double h, int first);
/* 1 (and counted) when the last look found the limit far and its trust still holds for step h,
 * so that cl_stab_step would return 0 without looking: inline, it is on the path of every step. */
static inline int cl_stab_skip(struct cl_stab *c, double h, int first)
{
    if (!first && c->since < c->reuse && CL_STAB_SLACK * h <= c->h_lim) {
        c->since++;
        return 1;
    }
    return 0;
}

#endif /* CL_ENGINE_H */
