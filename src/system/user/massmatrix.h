/* massmatrix.h - the callbacks of a Lagrangian system with a non-diagonal mass matrix
 * (massmatrix.c), which lagrangian.c hands to cl_user_finish as its struct cl_user_ops. */
#ifndef CL_MASSMATRIX_H
#define CL_MASSMATRIX_H

#include "system/user/user.h"

/* f and J by solving with M each call (ctx: the struct cl_user). f is left undefined (1 returned)
 * where M is not positive definite or the compiled M, b are not finite. */
int cl_massmatrix_rhs(double t, const double *y, double *f, const double *p, const void *ctx);
void cl_massmatrix_jac(double t, const double *y, double *J, const double *p, const void *ctx);
/* An effect's contribution M^-1 Q (added to the velocity rows of f) and its Jacobian (ctx: the
 * effect's struct cl_user_effect). */
void cl_massmatrix_effect_rhs(double t, const double *y, double *f, const double *p, const double *q, const void *ctx);
void cl_massmatrix_effect_jac(double t, const double *y, double *J, const double *p, const double *q, const void *ctx);

#endif
