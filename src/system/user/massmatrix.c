/* massmatrix.c - a Lagrangian with a non-diagonal mass matrix (lagrangian.c's implicit form): the
 * compiled code gives M = d2L/dq_dot2 and the rest b of the Euler-Lagrange equations (cl_u_mb)
 * and their derivatives (cl_u_dmb); each right-hand side call solves M q'' = b here, by Cholesky
 * (GSL: M is symmetric positive definite for T > 0), and the Jacobian uses
 * d(M^-1 b)/dy_k = M^-1 (db/dy_k - dM/dy_k M^-1 b). */
#include "system/user/massmatrix.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <string.h>

#define NC (CL_MAX_DIM / 2) /* most coordinates */

/* Factor M (n x n, in place) by Cholesky; -1 when it is not positive definite. */
static int factor(int n, double *M)
{
    gsl_matrix_view mv = gsl_matrix_view_array(M, (size_t)n, (size_t)n);
    return gsl_linalg_cholesky_decomp1(&mv.matrix) == GSL_SUCCESS ? 0 : -1;
}

/* x = M^-1 x with M factored. */
static void solve(int n, double *M, double *x)
{
    gsl_matrix_view mv = gsl_matrix_view_array(M, (size_t)n, (size_t)n);
    gsl_vector_view xv = gsl_vector_view_array(x, (size_t)n);
    gsl_linalg_cholesky_svx(&mv.matrix, &xv.vector);
}

int cl_massmatrix_rhs(double t, const double *y, double *f, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    int n = u->read.ncoord;
    double M[NC * NC], b[NC];
    if (u->bind.mb(t, y, p, M, b) != 0 || factor(n, M) != 0) {
        return 1;
    }
    solve(n, M, b);
    for (int i = 0; i < n; i++) {
        f[2 * i] = y[2 * i + 1];
        f[2 * i + 1] = b[i];
    }
    return 0;
}

/* J of a = M^-1 v (v = b, or an effect's force g with its derivatives dv): column k is
 * M^-1 (dv/dy_k - dM/dy_k a), into the velocity rows of J (added when add). */
static void accel_jac(const struct cl_user *u, double t, const double *y, const double *p, const double *v,
                      const double *dv, double *J, int add)
{
    int n = u->read.ncoord, dim = u->read.dim;
    double M[NC * NC], b[NC], a[NC], dM[CL_MAX_DIM * NC * NC], db[CL_MAX_DIM * NC], col[NC];
    u->bind.mb(t, y, p, M, b);
    u->bind.dmb(t, y, p, dM, db);
    if (factor(n, M) != 0) {
        return; /* the right-hand side reports it */
    }
    memcpy(a, v ? v : b, sizeof a);
    solve(n, M, a);
    for (int k = 0; k < dim; k++) {
        for (int i = 0; i < n; i++) {
            double s = (dv ? dv : db)[k * n + i];
            for (int j = 0; j < n; j++) {
                s -= dM[k * n * n + i * n + j] * a[j];
            }
            col[i] = s;
        }
        solve(n, M, col);
        for (int i = 0; i < n; i++) {
            double *Jik = &J[(2 * i + 1) * dim + k];
            *Jik = add ? *Jik + col[i] : col[i];
        }
    }
}

void cl_massmatrix_jac(double t, const double *y, double *J, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    int n = u->read.ncoord, dim = u->read.dim;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < dim; k++) {
            J[2 * i * dim + k] = k == 2 * i + 1; /* dq_i/dt = q_dot_i */
        }
    }
    accel_jac(u, t, y, p, NULL, NULL, J, 0);
}

void cl_massmatrix_effect_rhs(double t, const double *y, double *f, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    const struct cl_user *u = x->u;
    int n = u->read.ncoord;
    double M[NC * NC], b[NC], g[NC];
    x->g(t, y, p, q, g);
    if (u->bind.mb(t, y, p, M, b) != 0 || factor(n, M) != 0) {
        return;
    }
    solve(n, M, g);
    for (int i = 0; i < n; i++) {
        f[2 * i + 1] += g[i];
    }
}

void cl_massmatrix_effect_jac(double t, const double *y, double *J, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    double g[NC], dg[CL_MAX_DIM * NC];
    x->g(t, y, p, q, g);
    x->dg(t, y, p, q, dg);
    accel_jac(x->u, t, y, p, g, dg, J, 1);
}
