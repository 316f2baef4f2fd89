/* methods.h - the method table as the engines read it (methods.c): struct cl_method and its rows,
 * chaoslab's own Butcher tables, GSL's step types, the step controllers with their SUNDIALS
 * constructors. What the commands print of a method (name, aliases, orders, capabilities) is
 * cl_method_describe and cl_method_can in chaoslab.h. Plain data: the scene reads it too. */
#ifndef CL_ENGINE_METHODS_H
#define CL_ENGINE_METHODS_H

#include "chaoslab.h"

struct cl_engine; /* an engine's hooks (src/engine/engine.h) */

/* An explicit Runge-Kutta table: s stages, order q, embedding order p (0: none). */
struct cl_tableau {
    int s, q, p;
    const double *c; /* s nodes */
    const double *A; /* s x s, row-major, strictly lower triangular */
    const double *b; /* s weights */
    const double *d; /* s embedding weights, or NULL */
};

/* GSL's odeiv2 step type (gsl_odeiv2_step_* in gsl.c): cl_method.variant of the GSL engine's rows. */
enum cl_gsl_stepper { CL_GSL_NONE, CL_GSL_RK8PD, CL_GSL_RKCK, CL_GSL_RKF45, CL_GSL_RK4, CL_GSL_MSADAMS };

struct _generic_SUNAdaptController; /* SUNDIALS' SUNAdaptController and SUNContext, without its headers */
struct SUNContext_;

/* A step controller of ARKODE's adaptive ERK (integrator.controller), by enum cl_controller. */
struct cl_controller_def {
    const char *name; /* scene value integrator.controller */
    /* SUNDIALS' constructor with its default parameters (NULL: ERKStep's own controller, CL_CTRL_NONE) */
    struct _generic_SUNAdaptController *(*make)(struct SUNContext_ *ctx);
    int soderlind;    /* 1: its parameters are integrator.soderlind's k1..k5 (SUNAdaptController_SetParams_Soderlind) */
};

/* One method: a row of cl_methods[] (the commands see it through cl_method_describe, chaoslab.h). */
struct cl_method {
    const char *name;             /* scene value integrator.method: SUNDIALS' or GSL's name, or chaoslab's own */
    const char *alias;            /* short alias, or NULL */
    const char *former;           /* a name the method had before, still accepted (`list`: "alias of
                                     NAME"), or NULL */
    const struct cl_engine *engine; /* the engine that runs it (its name: cl_method_engine_name) */
    int variant;                  /* the engine's own id of the method: ARKODE_ERKTableID (ERKStep's built-in
                                     tables), ARKODE_SPRKMethodID (SPRKStep), CV_ADAMS or CV_BDF (CVODE),
                                     enum cl_gsl_stepper (GSL); -1 for a custom table (tab) */
    const struct cl_tableau *tab; /* custom table (ERKStep), or NULL */
    int q, p, stages;             /* order (multistep: highest), embedding order (0: none), stages */
    int dense_degree;             /* degree of the interpolant at outputs between step ends: ERKStep's
                                     Hermite min(q - 1, 5) (at least 1), CVODE's of the current order
                                     (up to q); 0: no dense output (GSL) */
    unsigned caps;                /* CL_CAP() bits (below) of the capabilities that are not read
                                     off q, p, dense_degree (ask cl_method_can, not this) */
    const char *doc;              /* one line, with the reference */
};

extern const struct cl_method cl_methods[]; /* NULL-name-terminated */

#define CL_CAP(c) (1u << (c)) /* the bit of capability c in cl_method.caps */

/* 1 if integrator.stability = auto checks the steps of m against the stability limit: an ARKODE
 * explicit Runge-Kutta method with adaptive steps on a system with a Jacobian (has_jac). */
int cl_method_stability_auto(const struct cl_method *m, int fixed_step, int has_jac);

/* The controllers by enum cl_controller, NULL-name-terminated. */
extern const struct cl_controller_def cl_controllers[];

/* 1 if outputs are exact (a stop at every output) by default for m, with fixed steps or not:
 * fixed steps stop at the outputs anyway, and where the interpolant's degree is below q - 1 (or
 * there is none) it, not the method, would limit the outputs' accuracy. */
int cl_method_exact_default(const struct cl_method *m, int fixed_step);

#endif /* CL_ENGINE_METHODS_H */
