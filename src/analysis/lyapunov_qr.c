/* lyapunov.c - Lyapunov exponents by re-orthonormalisation (Benettin, Galgani, Giorgilli,
 * Strelcyn, Meccanica 15 (1980) 9 and 21). The integrated state carries k tangent vectors
 * V' = J(x) V (the tangent-linear system with the exact Jacobian); every tau the columns of V
 * are replaced by Q of a Householder QR decomposition V = Q R (GSL gsl_linalg_QR_decomp, signs
 * fixed so diag R > 0) and log R_ii is accumulated: lambda_i = (1/T) sum log R_ii.
 * The thesis's method is here too: a second trajectory at distance delta0, renormalised back to
 * delta0 every tau, lambda_1 = (1/T) sum log(d / delta0).
 *
 * Error estimate (for each exponent): the counted time is cut into B equal blocks; lambda(T) is
 * the mean of the B block exponents, so the standard error of that mean estimates its
 * statistical error. Finite-time estimates also converge slowly (like ln T / T on regular
 * orbits), which block fluctuations do not see; the difference |lambda(T) - lambda(T/2)|
 * measures that. The reported error is the larger of the two. */
#include "analysis/lyapunov_qr.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct cl_lyap {
    int dim, k, twin;
    double delta0;       /* two-trajectory separation */
    int blocks;          /* B */
    double t0;           /* start of the counted time (NAN until the first counted renormalisation) */
    double *S;           /* k cumulative sums of log R_ii, owned */
    double *ht, *hS;     /* history: times and k sums at every counted renormalisation, owned */
    long n, cap;
    gsl_matrix *A, *Q, *R; /* dim x k, dim x dim, dim x k */
    gsl_vector *tau;
};

void cl_lyap_free(struct cl_lyap *l)
{
    if (!l) {
        return;
    }
    free(l->S);
    free(l->ht);
    free(l->hS);
    if (l->A) {
        gsl_matrix_free(l->A);
    }
    if (l->Q) {
        gsl_matrix_free(l->Q);
    }
    if (l->R) {
        gsl_matrix_free(l->R);
    }
    if (l->tau) {
        gsl_vector_free(l->tau);
    }
    free(l);
}

struct cl_lyap *cl_lyap_create(int dim, int k, int twin, double delta0, int blocks, struct cl_error *e)
{
    struct cl_lyap *l = calloc(1, sizeof *l);
    if (!l) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return NULL;
    }
    l->dim = dim;
    l->k = twin ? 1 : k;
    l->twin = twin;
    l->delta0 = delta0;
    l->blocks = blocks;
    l->t0 = NAN;
    if (!(l->S = calloc((size_t)l->k, sizeof *l->S)) ||
        (!twin && (!(l->A = gsl_matrix_alloc((size_t)dim, (size_t)k)) ||
                   !(l->Q = gsl_matrix_alloc((size_t)dim, (size_t)dim)) ||
                   !(l->R = gsl_matrix_alloc((size_t)dim, (size_t)k)) ||
                   !(l->tau = gsl_vector_alloc((size_t)(dim < k ? dim : k)))))) {
        cl_lyap_free(l);
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return NULL;
    }
    return l;
}

/* QR of A in place; Q's first k columns (signs fixed so diag R > 0) into V, log R_ii into lr. */
static int qr_step(struct cl_lyap *l, double *V, double *lr)
{
    int n = l->dim, k = l->k;
    for (int c = 0; c < k; c++) {
        for (int i = 0; i < n; i++) {
            gsl_matrix_set(l->A, (size_t)i, (size_t)c, V[c * n + i]);
        }
    }
    if (gsl_linalg_QR_decomp(l->A, l->tau) != 0 || gsl_linalg_QR_unpack(l->A, l->tau, l->Q, l->R) != 0) {
        return -1;
    }
    for (int c = 0; c < k; c++) {
        double r = gsl_matrix_get(l->R, (size_t)c, (size_t)c), sg = r < 0 ? -1.0 : 1.0;
        if (r == 0.0 || !isfinite(r)) {
            return -1;
        }
        if (lr) {
            lr[c] = log(fabs(r));
        }
        for (int i = 0; i < n; i++) {
            V[c * n + i] = sg * gsl_matrix_get(l->Q, (size_t)i, (size_t)c);
        }
    }
    return 0;
}

int cl_lyap_init(struct cl_lyap *l, double *y, int random_basis, unsigned long seed)
{
    int n = l->dim;
    gsl_rng *rng = NULL;
    if (random_basis) {
        rng = gsl_rng_alloc(gsl_rng_mt19937);
        if (!rng) {
            return -1;
        }
        gsl_rng_set(rng, seed);
    }
    if (l->twin) {
        double u[CL_MAX_DIM], norm = 0;
        for (int i = 0; i < n; i++) {
            u[i] = rng ? gsl_ran_gaussian(rng, 1.0) : (i == 0);
            norm += u[i] * u[i];
        }
        norm = sqrt(norm);
        for (int i = 0; i < n; i++) {
            y[n + i] = y[i] + l->delta0 * u[i] / norm;
        }
    } else {
        double *V = y + n;
        for (int c = 0; c < l->k; c++) {
            for (int i = 0; i < n; i++) {
                V[c * n + i] = rng ? gsl_ran_gaussian(rng, 1.0) : (i == c);
            }
        }
        if (rng && qr_step(l, V, NULL) != 0) {
            gsl_rng_free(rng);
            return -1;
        }
    }
    if (rng) {
        gsl_rng_free(rng);
    }
    return 0;
}

int cl_lyap_renormalize(struct cl_lyap *l, double t_prev, double t, double *y, int counting)
{
    int n = l->dim;
    double lr[CL_MAX_DIM];
    if (l->twin) {
        double d2 = 0;
        for (int i = 0; i < n; i++) {
            d2 += (y[n + i] - y[i]) * (y[n + i] - y[i]);
        }
        double d = sqrt(d2);
        if (!(d > 0.0) || !isfinite(d)) {
            return -1;
        }
        lr[0] = log(d / l->delta0);
        for (int i = 0; i < n; i++) {
            y[n + i] = y[i] + (l->delta0 / d) * (y[n + i] - y[i]);
        }
    } else if (qr_step(l, y + n, lr) != 0) {
        return -1;
    }
    if (!counting) {
        return 0;
    }
    if (isnan(l->t0)) {
        l->t0 = t_prev;
    }
    for (int c = 0; c < l->k; c++) {
        l->S[c] += lr[c];
    }
    if (l->n == l->cap) {
        long cap = l->cap ? 2 * l->cap : 1024;
        double *ht = realloc(l->ht, (size_t)cap * sizeof *ht);
        if (!ht) {
            return -2;
        }
        l->ht = ht;
        double *hS = realloc(l->hS, (size_t)(cap * l->k) * sizeof *hS);
        if (!hS) {
            return -2;
        }
        l->hS = hS;
        l->cap = cap;
    }
    l->ht[l->n] = t;
    memcpy(l->hS + l->n * l->k, l->S, (size_t)l->k * sizeof *l->S);
    l->n++;
    return 0;
}

/* Index of the last history entry with time <= t (-1: none). */
static long at_or_before(const struct cl_lyap *l, double t)
{
    long lo = -1, hi = l->n - 1;
    while (lo < hi) {
        long mid = (lo + hi + 1) / 2;
        if (l->ht[mid] <= t * (1 + 1e-14) + 1e-14) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    return lo;
}

void cl_lyap_estimate(const struct cl_lyap *l, double *lambda, double *err)
{
    int k = l->k;
    if (l->n == 0) {
        for (int c = 0; c < k; c++) {
            lambda[c] = 0.0;
            err[c] = 0.0;
        }
        return;
    }
    double T = l->ht[l->n - 1] - l->t0;
    long ih = at_or_before(l, l->t0 + 0.5 * T);
    int B = l->blocks;
    if (l->n < 2L * B) {
        B = (int)(l->n / 2);
    }
    for (int c = 0; c < k; c++) {
        lambda[c] = l->S[c] / T;
        double half = ih >= 0 && l->ht[ih] > l->t0 ? l->hS[ih * k + c] / (l->ht[ih] - l->t0) : lambda[c];
        double drift = fabs(lambda[c] - half), se = 0.0;
        if (B >= 2) {
            double sum = 0, sum2 = 0, prev_t = l->t0, prev_S = 0;
            for (int b = 1; b <= B; b++) {
                long j = b == B ? l->n - 1 : at_or_before(l, l->t0 + T * b / B);
                double bt = l->ht[j], bS = l->hS[j * k + c];
                double x = bt > prev_t ? (bS - prev_S) / (bt - prev_t) : 0.0;
                sum += x;
                sum2 += x * x;
                prev_t = bt;
                prev_S = bS;
            }
            double mean = sum / B, var = (sum2 - B * mean * mean) / (B - 1);
            se = sqrt(var > 0 ? var / B : 0.0);
        } else {
            se = fabs(lambda[c]);
        }
        err[c] = se > drift ? se : drift;
    }
}

double cl_lyap_counted_time(const struct cl_lyap *l)
{
    return l->n ? l->ht[l->n - 1] - l->t0 : 0.0;
}

long cl_lyap_count(const struct cl_lyap *l)
{
    return l->n;
}

/* History row j: time and the running estimates S_c(t_j) / (t_j - t0). */
double cl_lyap_history(const struct cl_lyap *l, long j, double *lambda)
{
    double dt = l->ht[j] - l->t0;
    for (int c = 0; c < l->k; c++) {
        lambda[c] = dt > 0 ? l->hS[j * l->k + c] / dt : 0.0;
    }
    return l->ht[j];
}
