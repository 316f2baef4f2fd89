/* model.h - a system with parameter values and the enabled effects: the integrated right-hand side, its
 * Jacobian and energy, the tangent, two-trajectory and quadrature extensions (model.c). */
#ifndef CL_SYSTEM_MODEL_H
#define CL_SYSTEM_MODEL_H

#include "chaoslab.h"

/* Largest integrated state: the state plus dim tangent vectors and the two MEGNO quadratures, or
 * plus the work W. */
#define CL_MAX_NEQ (CL_MAX_DIM * (CL_MAX_DIM + 1) + 2)

/* ===== Model: a system with parameter values and the enabled effects (model.c) ===== */

struct cl_model;
/* The integrands of a model's extra quadratures (an analysis's, cl_model_quad_init): dq[0 .. nquad)
 * at t, from y (the integrals so far at y[dim + ntan*dim ..]) and dydt, which already holds the
 * rates of the state and the tangent vectors; ctx is the one given with it. */
typedef void (*cl_model_quad_fn)(double t, const double *y, const double *dydt, double *dq,
                                 const struct cl_model *m, void *ctx);

struct cl_model {
    const struct cl_system *sys;                      /* not owned */
    double p[CL_MAX_PARAMS];                          /* system parameter values */
    int n_active;                                     /* number of enabled effects */
    const struct cl_effect *active[CL_MAX_EFFECTS];   /* the enabled effects, not owned */
    double q[CL_MAX_EFFECTS][CL_MAX_EFFECT_PARAMS];   /* their parameter values */
    int with_work;  /* 1: y[dim] is W, the work done by non-conservative effects (default 0) */
    int ntan;       /* tangent vectors integrated with the state, V' = J(x) V, stored column after
                       column in y[dim + j*dim ...] (default 0: none) */
    int twin;       /* 1: y[dim .. 2 dim) is a second trajectory (two-trajectory Lyapunov method) */
    int nquad;      /* extra quadratures after the tangent vectors, y[dim + ntan*dim ..], whose integrands
                       quad gives (default 0: none) */
    cl_model_quad_fn quad;  /* their integrands (not owned; set by an analysis, e.g. analysis/chaos.c) */
    void *quad_ctx; /* what quad gets as ctx (not owned) */
    int neq;        /* equations integrated: dim + with_work + ntan*dim + twin*dim + nquad */
    int jac_nnz;    /* structural nonzeros of J (tangent mode), found by cl_model_tangent_init */
    unsigned char jac_i[CL_MAX_DIM * CL_MAX_DIM], jac_j[CL_MAX_DIM * CL_MAX_DIM];
    long nrhs;      /* right-hand side evaluations counted by cl_model_rhs */
    const volatile sig_atomic_t *interrupt; /* nonzero *interrupt stops the integration at the next
                                               RHS evaluation (set by the caller; NULL: never) */
};

/* Prepare tangent integration with k vectors: the sparsity pattern of J, neq. Returns -1 if the
 * system has no Jacobian. */
int cl_model_tangent_init(struct cl_model *m, int k);
/* After cl_model_tangent_init: integrate n quadratures after the tangent vectors, dq = fn(..., ctx)
 * (neq grows by n; call again after a later cl_model_tangent_init). */
void cl_model_quad_init(struct cl_model *m, int n, cl_model_quad_fn fn, void *ctx);
/* Prepare the two-trajectory method: a second copy of the state after the first. */
void cl_model_twin_init(struct cl_model *m);

/* f of the integrated system: conservative part, enabled effects, and dW/dt when with_work.
 * Returns 0, 1 where the system is singular, 2 when an interrupt was requested. */
int cl_model_rhs(double t, const double *y, double *dydt, struct cl_model *m);
/* 1 when the caller asked the integration of m to stop (m->interrupt). */
int cl_model_interrupted(const struct cl_model *m);
/* The first failure of f in a run, which each engine keeps for its error message. */
struct cl_rhs_failure {
    int code;              /* cl_model_rhs's return value; 0: none (default) */
    double t;              /* s, where */
    double y[CL_MAX_NEQ];  /* state units, the state there */
};
/* Keep (t, y) if code != 0 and no failure is kept yet. */
void cl_model_failure_note(struct cl_rhs_failure *f, int code, double t, const double *y, int neq);
/* The error for an RHS failure (code from cl_model_rhs) at (t, y). */
enum cl_status cl_model_rhs_error(const struct cl_model *m, int code, double t, const double *y,
                                  struct cl_error *e);
/* Whether m (the system and its enabled effects) is separable, as the symplectic methods need:
 * 1, or 0 with the reason in why[len] ("effects.damping makes ..., so the system is not
 * separable" or "system thesis_ivp ..."). */
int cl_model_separable(const struct cl_model *m, char *why, size_t len);
/* The partition of the integrated state for a separable m (SPRKStep): src[r] = the row whose
 * value is row r's rate for the position rows (the state's, the tangent vectors', the second
 * trajectory's), -1 for the velocity rows, r < m->neq. Returns 0, or -1 when m is not separable
 * or integrates the work W (whose rate depends on t and the velocities together). */
int cl_model_split(const struct cl_model *m, int *src);
/* The trace of the system's Jacobian (its dim x dim block, with the enabled effects) at (t, y), whatever else
 * is integrated with the state (tangent vectors); NAN when the system has no Jacobian. */
double cl_model_trace(double t, const double *y, const struct cl_model *m);
/* Jacobian of the integrated system (row-major neq x neq); -1 when the system has none. */
int cl_model_jac(double t, const double *y, double *J, const struct cl_model *m);
/* Energy including conservative effects; NAN if the system has none. */
double cl_model_energy(const struct cl_model *m, const double *y);
int cl_model_has_energy(const struct cl_model *m);
/* Gradient of cl_model_energy over the system's dim state components into g; -1 (g untouched)
 * when the system or an enabled effect with energy has no gradient, or there is no energy. */
int cl_model_energy_grad(const struct cl_model *m, const double *y, double *g);
/* "gamma = 1.5, gamma_dot = ..." for error messages. */
void cl_model_format_state(const struct cl_model *m, const double *y, char *buf, size_t len);
/* Build the model the scene describes: the system, its parameters, the enabled effects and the
 * work W when output.work is on (analyses extend it: tangent vectors, a second trajectory). */
void cl_model_from_scene(const struct cl_scene *sc, struct cl_model *m);

#endif /* CL_SYSTEM_MODEL_H */
