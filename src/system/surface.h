/* surface.h - linear surfaces of section over the state and the crossings found on them (surface.c). */
#ifndef CL_SYSTEM_SURFACE_H
#define CL_SYSTEM_SURFACE_H

#include "system/model.h"

#define CL_MAX_SURFACES 2 /* surfaces of section one integration tracks at most */

/* One crossing found by an engine: on the true trajectory and on the surface. */
struct cl_crossing {
    int surface;                /* index into the surfaces the engine was given */
    int direction;              /* +1 up, -1 down */
    double t;                   /* crossing time */
    double y[CL_MAX_NEQ];       /* state there (neq entries) */
    double residual;            /* |a . y - c| after refinement */
};

/* The crossing directions' names by direction + 1 (-1 down, 0 both, +1 up), as the scene's
 * section.direction and bifurcation.direction give them and the result file records them. */
extern const char *const cl_surface_directions[3];

/* Parse "gamma - theta = 0", "2*gamma = pi", "theta_dot = 0" over sys's state names.
 * Returns 0, or -1 with a reason in why. */
int cl_surface_parse(const struct cl_system *sys, const char *text, struct cl_surface *S, char *why,
                     size_t why_len);
/* The surface function s(x) = a . x - c over the system's dim state components. (The engines'
 * root functions and Henon's step onto the surface: src/engine.h.) */
double cl_surface_value(const struct cl_surface *S, int dim, const double *x);
/* Crossings of two runs matched by time (precision.c, analysis/verify.c): each of the reference's nr
 * rows R (stride doubles each, the time first) against the row of X (nx rows, the same layout)
 * nearest in time within a quarter of the gap to the reference's neighbours: a pair of crossings one
 * run resolves and the other misses would shift every later index. Rows after tmax are left out.
 * match[k] = the index in X of R's row k, or -1. Returns the pairs; *missed = the rows of either
 * run without a partner (before tmax). */
long cl_surface_match(const double *R, long nr, const double *X, long nx, int stride, double tmax, long *match,
                      long *missed);

#endif /* CL_SYSTEM_SURFACE_H */
