/* lyapunov_qr.h - Lyapunov exponents from re-orthonormalised tangent vectors: QR, accumulators, error
 * estimate (lyapunov_qr.c). */
#ifndef CL_ANALYSIS_LYAPUNOV_QR_H
#define CL_ANALYSIS_LYAPUNOV_QR_H

#include "chaoslab.h"

/* ===== Lyapunov exponents (lyapunov.c) ===== */

struct cl_lyap; /* accumulators and QR workspace */

/* k exponents of a dim-dimensional system; twin = 1: the two-trajectory method (k = 1) with
 * separation delta0. blocks: B for the error estimate. */
struct cl_lyap *cl_lyap_create(int dim, int k, int twin, double delta0, int blocks, struct cl_error *e);
void cl_lyap_free(struct cl_lyap *l);
/* Set the tangent part of y (identity basis, or a random orthonormal one from seed). */
int cl_lyap_init(struct cl_lyap *l, double *y, int random_basis, unsigned long seed);
/* Re-orthonormalise the tangent part of y at t (the previous one was at t_prev); counting = 0
 * during the transient. Returns 0, -1 if the tangent vectors degenerated, -2 out of memory. */
int cl_lyap_renormalize(struct cl_lyap *l, double t_prev, double t, double *y, int counting);
/* Estimates lambda_i and their errors (see lyapunov.c for the error estimate). */
void cl_lyap_estimate(const struct cl_lyap *l, double *lambda, double *err);
double cl_lyap_counted_time(const struct cl_lyap *l);
long cl_lyap_count(const struct cl_lyap *l);
double cl_lyap_history(const struct cl_lyap *l, long j, double *lambda);

#endif /* CL_ANALYSIS_LYAPUNOV_QR_H */
