/* engine.h - what the engines (erk.c, sprk.c, cvode.c, gsl.c) share, internal to them: the state every
 * engine keeps whatever its library (model, options, surfaces, counters, the first RHS failure,
 * the current crossing) and the plumbing around it (callback bodies, crossing acceptance, error
 * messages, counters). engine.c implements it; main.c and the tests do not need it.
 *
 * Each engine's state struct begins with a struct cl_engine_base, so a pointer to the state is a
 * pointer to its base (C11 6.7.2.1) and cl_engine_crossing serves directly as the vtable's
 * crossing(). */
#ifndef CL_ENGINE_H
#define CL_ENGINE_H

#include "engine/methods.h"
#include "system/system.h"

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

struct cl_integrator_opts {
    double rtol, atol;  /* relative, absolute tolerance (adaptive mode) */
    double dt;          /* fixed step [time unit]; 0 selects adaptive steps */
    long max_steps;     /* limit on steps over the whole run */
    int exact_outputs;  /* 1: stop exactly at every output time; 0: interpolate */
    int stop_final;     /* 1: t_final is an exact stop even when interpolating (the run's last output:
                           the final state is never an interpolant's; default 0: no such stop) */
    double t_final;     /* [time unit], the run's last output time, with stop_final */
    double h0;          /* initial step; 0: the integrator estimates it (default 0) */
    int max_order;      /* CVODE: highest order (0: the method's own maximum) */
    int nsurf;          /* number of surfaces to find crossings of (0: none) */
    const struct cl_surface *surf; /* nsurf surfaces, not owned */
    int compensated;    /* SPRK methods: 1 = compensated summation of the increments
                           (SPRKStepSetUseCompensatedSums; default 0) */
    int relax;          /* 1: relaxation RK, the energy kept at every step end and output (ERKStep
                           only; needs cl_model_energy_grad; default 0) */
    int controller;     /* ARKODE ERK, adaptive: enum cl_controller (CL_CTRL_NONE: ERKStep's own) */
    double soderlind[5]; /* CL_CTRL_SODERLIND: its parameters k1..k5 */
    int stability;      /* ARKODE ERK, adaptive: 1 = cap each step at the stability limit of the system's
                           Jacobian and count the steps it sized (needs sys->jac; default 0 = off) */
};

struct cl_engine {
    const char *name;
    const char *doc;
    /* Set up integration of m from (t0, y0). Returns NULL with e filled on failure. */
    void *(*create)(struct cl_model *m, const struct cl_method *meth,
                    const struct cl_integrator_opts *o, double t0, const double *y0,
                    struct cl_error *e);
    /* Advance to tout; on success *t == tout and y holds the state there, or, when surfaces
     * were given, the advance may stop earlier at a crossing (then crossing() returns 1 and
     * the next advance continues towards tout). */
    enum cl_status (*advance)(void *s, double tout, double *t, double *y, struct cl_error *e);
    /* 1 and *c filled if the last advance stopped at a crossing, else 0. */
    int (*crossing)(void *s, struct cl_crossing *c);
    /* Continue from a modified state (t, y) (after re-orthonormalising tangent vectors). */
    enum cl_status (*reset)(void *s, double t, const double *y, struct cl_error *e);
    void (*stats)(void *s, struct cl_stats *st);
    void (*free)(void *s);
    /* Interpolation and exactness this engine gives at outputs for meth (for the summary). */
    const char *(*output_note)(void *s);
};

extern const struct cl_engine cl_engine_arkode_erk;
extern const struct cl_engine cl_engine_cvode;
extern const struct cl_engine cl_engine_gsl;
extern const struct cl_engine cl_engine_arkode_sprk;

struct _generic_N_Vector; /* SUNDIALS' N_Vector and SUNContext, without its headers */
struct SUNContext_;
/* A SUNDIALS N_Vector of n doubles for small systems (nvector_small.c), NULL on failure. */
struct _generic_N_Vector *cl_nvector_new(int n, struct SUNContext_ *ctx);
/* The data array of a cl_nvector_new vector or of any of its clones. */
double *cl_nvector_data(struct _generic_N_Vector *v);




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
        cl_model_failure_note(&b->fail, rc, t, y, b->m->neq);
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

/* ===== The ARKODE engines (arkode.c): ERKStep and SPRKStep through ARKode* calls ===== */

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
    int interp_check;         /* 1: interpolated outputs are checked against a re-integration to them
                                 (with the helper) at CL_INTERP_CHECKS outputs spread over the run;
                                 needs o.stop_final (default 0) */
    double interp_next;       /* [time unit], the next output time to check at or after */
    double interp_every;      /* [time unit], (t_final - t0) / CL_INTERP_CHECKS */
    long interp_checks;       /* outputs checked (default 0) */
    double interp_err;        /* [state units], max |x_interp - x_stop| over the state at those outputs */
    double interp_tols;       /* 1, the same in tolerances: max |dx_i| / (rtol |x_i| + atol) (fixed steps: 0) */
    /* The helper: a stepper of the same method, configured like a->mem, at t0 with a->y as template;
     * NULL with e filled (naming the failed call) on failure. */
    void *(*helper_create)(struct cl_arkode *a, double t0, struct cl_error *e);
};

/* Interpolated outputs checked against a re-integration to them, at this many outputs over a run. */
#define CL_INTERP_CHECKS 16
/* Turn on the check of interpolated outputs for a run from t0 (a->b.o.stop_final set). */
void cl_arkode_interp_check_init(struct cl_arkode *a, double t0);

/* Advance to tout, or to the next accepted crossing (the engine's advance() contract); tout =
 * o.t_final (with o.stop_final) is an exact stop. */
enum cl_status cl_arkode_advance(struct cl_arkode *a, double tout, double *t, double *y, struct cl_error *e);
/* The counters: steps, attempts, error-test failures, the last step, and the base counters. */
void cl_arkode_stats(const struct cl_arkode *a, struct cl_stats *st);
/* Free the steppers and vectors; then the engine frees its own objects and calls
 * cl_arkode_free_context. */
void cl_arkode_free(struct cl_arkode *a);
void cl_arkode_free_context(struct cl_arkode *a);
/* A counter getter's flag, in the stats hook that cannot return an error: a note naming call when
 * it is not ARK_SUCCESS (the counter keeps the 0 it was given). */
void cl_arkode_got(int flag, const char *call);

/* The smallest adaptive step, in units of DBL_EPSILON |tout|: below it t + h rounds to t. */
#define CL_HMIN_ULPS 4.0

#endif /* CL_ENGINE_H */
