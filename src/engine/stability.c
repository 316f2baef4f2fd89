/* stability.c - where an explicit Runge-Kutta table is stable, and the largest step the system's
 * Jacobian allows it (engine.h, "Stability").
 *
 * Applied to y' = lambda y, an explicit s-stage table (A strictly lower triangular, weights b)
 * gives y_n+1 = R(h lambda) y_n with the stability polynomial
 *     R(z) = 1 + sum_{j=1..s} gamma_j z^j,   gamma_j = b^T A^(j-1) 1
 * (Hairer, Wanner, Solving ODEs II, 2nd ed., §IV.2; exact, of degree <= s, since A^s = 0). The
 * step is stable where |R(h lambda)| <= 1. Along a ray z = r e^(i phi) into the left half plane
 * the boundary is the first r > 0 where |R| passes 1: with
 *     |R(r e^(i phi))|^2 - 1 = sum_{m=1..2s} c_m r^m,   c_m = sum_{j+k=m} gamma_j gamma_k cos((j-k) phi)
 * (real coefficients: no cancellation of 1 against |R|^2 near r = 0), a march in r of step
 * CL_STAB_DR finds the first sign change, and bisection the root to 1e-15. An excursion out of the
 * region narrower than CL_STAB_DR along a ray would be missed (none in the tables chaoslab ships:
 * test_stability marches 50 times finer and compares with the published boundaries).
 *
 * Each method's region (CL_STAB_RAYS rays) is computed once, 0.05 ms (Euler) to 0.4 ms (16
 * stages), and kept for the process: a fixed table of CL_STAB_CACHE entries behind a mutex, so the
 * sweep executors' threads may ask at once. The per-engine check (cl_stab_*) below evaluates the
 * Jacobian and its eigenvalues only when the limit may be near (engine.h). */
#include "engine/methods.h"
#include "engine/stability.h"

#include <arkode/arkode_butcher_erk.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* Methods whose region is kept (ARKODE's ERK tables and chaoslab's own: about 30). */
#define CL_STAB_CACHE 64

int cl_stability_poly(int s, const double *A, const double *b, double *gamma)
{
    double v[CL_STAB_MAX_STAGES], w[CL_STAB_MAX_STAGES];
    if (s < 1 || s > CL_STAB_MAX_STAGES) {
        return -1;
    }
    gamma[0] = 1.0;
    for (int i = 0; i < s; i++) {
        v[i] = 1.0;
    }
    for (int j = 1; j <= s; j++) { /* gamma_j = b . v with v = A^(j-1) 1 */
        double g = 0.0;
        for (int i = 0; i < s; i++) {
            g += b[i] * v[i];
        }
        gamma[j] = g;
        for (int i = 0; i < s; i++) {
            double a = 0.0;
            for (int k = 0; k < i; k++) { /* strictly lower triangular */
                a += A[i * s + k] * v[k];
            }
            w[i] = a;
        }
        memcpy(v, w, (size_t)s * sizeof *v);
    }
    return 0;
}

double cl_stability_boundary(const double *gamma, int s, double phi, double dr)
{
    double c[2 * CL_STAB_MAX_STAGES + 1] = {0}, cosk[CL_STAB_MAX_STAGES + 1];
    for (int k = 0; k <= s; k++) {
        cosk[k] = cos(k * phi);
    }
    for (int j = 0; j <= s; j++) {
        for (int k = 0; k <= s; k++) {
            c[j + k] += gamma[j] * gamma[k] * cosk[abs(j - k)];
        }
    }
    /* q(r) = (|R|^2 - 1) / r: its sign decides, and it has no factor r that vanishes at 0. */
#define Q_AT(r, out)                                                                               \
    do {                                                                                           \
        double q_ = 0.0;                                                                           \
        for (int m_ = 2 * s; m_ >= 1; m_--) {                                                      \
            q_ = q_ * (r) + c[m_];                                                                 \
        }                                                                                          \
        (out) = q_;                                                                                \
    } while (0)
    /* A cap on the march: the real interval of an s-stage explicit method is at most 2 s^2 (the
     * Chebyshev bound; Hairer-Wanner II, §IV.2), and the shipped tables' boundaries lie below 7 on
     * every ray. */
    double rmax = 2.0 * s * s + 2.0, lo = 0.0, hi = 0.0, q = 0.0;
    for (int k = 1;; k++) {
        hi = k * dr;
        Q_AT(hi, q);
        if (q > 0.0 || hi >= rmax) {
            break;
        }
        lo = hi;
    }
    if (!(q > 0.0)) {
        return rmax;
    }
    for (int it = 0; it < 60 && hi - lo > 1e-15 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        Q_AT(mid, q);
        if (q > 0.0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
#undef Q_AT
    return 0.5 * (lo + hi);
}

/* The angle of ray k from the imaginary axis: CL_STAB_DAMPING_MIN's angle, then evenly spaced up
 * to pi/2 (the negative real axis). */
static double ray_delta(int k)
{
    double d0 = asin(CL_STAB_DAMPING_MIN);
    return d0 + (M_PI / 2 - d0) * k / (CL_STAB_RAYS - 1);
}

static int region_fill(struct cl_stab_region *R, int s, const double *A, const double *b)
{
    if (cl_stability_poly(s, A, b, R->gamma) != 0) {
        return -1;
    }
    R->stages = s;
    R->r_min = INFINITY;
    for (int k = 0; k < CL_STAB_RAYS; k++) {
        R->r[k] = cl_stability_boundary(R->gamma, s, M_PI / 2 + ray_delta(k), CL_STAB_DR);
        R->r_min = fmin(R->r_min, R->r[k]);
    }
    R->real = R->r[CL_STAB_RAYS - 1];
    R->imag = cl_stability_boundary(R->gamma, s, M_PI / 2, CL_STAB_DR);
    return 0;
}

/* The table of a method the stability limit applies to (methods.c): chaoslab's own, or ARKODE's by its ID. */
static int region_of(const struct cl_method *meth, struct cl_stab_region *R)
{
    if (!cl_method_can(meth, CL_CAP_STABILITY_LIMIT)) {
        return -1;
    }
    if (meth->tab) {
        return region_fill(R, meth->tab->s, meth->tab->A, meth->tab->b);
    }
    ARKodeButcherTable B = ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)meth->variant);
    if (!B || B->stages > CL_STAB_MAX_STAGES) {
        ARKodeButcherTable_Free(B);
        return -1;
    }
    int s = B->stages;
    double A[CL_STAB_MAX_STAGES * CL_STAB_MAX_STAGES];
    for (int i = 0; i < s; i++) {
        for (int j = 0; j < s; j++) {
            A[i * s + j] = j < i ? B->A[i][j] : 0.0; /* an explicit table: only the strict lower part */
        }
    }
    int rc = region_fill(R, s, A, B->b);
    ARKodeButcherTable_Free(B);
    return rc;
}

const struct cl_stab_region *cl_stability_region(const struct cl_method *meth)
{
    static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
    static struct {
        const struct cl_method *meth;
        struct cl_stab_region R;
    } cache[CL_STAB_CACHE];
    static int n;
    const struct cl_stab_region *found = NULL;
    pthread_mutex_lock(&lock);
    for (int i = 0; i < n && !found; i++) {
        if (cache[i].meth == meth) {
            found = &cache[i].R;
        }
    }
    if (!found && n < CL_STAB_CACHE && region_of(meth, &cache[n].R) == 0) {
        cache[n].meth = meth;
        found = &cache[n++].R;
    }
    pthread_mutex_unlock(&lock);
    return found;
}

double cl_stability_step(const struct cl_stab_region *R, const double *wr, const double *wi, int n)
{
    double d0 = asin(CL_STAB_DAMPING_MIN), h = INFINITY;
    for (int i = 0; i < n; i++) {
        double mod = hypot(wr[i], wi[i]);
        if (!(wr[i] < -CL_STAB_DAMPING_MIN * mod)) {
            continue; /* growing, undamped or nearly undamped: accuracy's concern (engine.h) */
        }
        /* the ray's angle from the imaginary axis, in units of the rays' spacing */
        double delta = atan2(-wr[i], fabs(wi[i]));
        double x = fmax(0.0, (delta - d0) / (M_PI / 2 - d0)) * (CL_STAB_RAYS - 1);
        int k = (int)x;
        if (k >= CL_STAB_RAYS - 1) {
            k = CL_STAB_RAYS - 2;
        }
        double r = x - k < 1e-9 ? R->r[k] : fmin(R->r[k], R->r[k + 1]);
        h = fmin(h, r / mod);
    }
    return h;
}

/* ---- the per-engine check ---- */

enum cl_status cl_stab_init(struct cl_stab *c, const struct cl_model *m, const struct cl_method *meth,
                            double cfl, struct cl_error *e)
{
    memset(c, 0, sizeof *c);
    c->m = m;
    c->n = m->sys->dim;
    c->cfl = cfl;
    if (!m->sys->jac) {
        return cl_error_set(e, CL_ERR_SCENE, "system %s has no Jacobian, so the stability of the steps cannot be "
                            "checked (expected integrator.stability = auto or off)", m->sys->name);
    }
    if (!(c->R = cl_stability_region(meth))) {
        return cl_error_set(e, CL_ERR_SCENE, "no stability region for %s (an explicit Runge-Kutta table of at "
                            "most %d stages)", meth->name, CL_STAB_MAX_STAGES);
    }
    if (c->n > 1) {
        gsl_set_error_handler_off(); /* a QR iteration that does not converge is a return code */
        if (!(c->w = gsl_eigen_nonsymm_alloc((size_t)c->n)) || !(c->ev = gsl_vector_complex_alloc((size_t)c->n))) {
            cl_stab_free(c);
            return cl_error_set(e, CL_ERR_NOMEM, "out of memory for the stability check");
        }
        gsl_eigen_nonsymm_params(0, 1, c->w); /* eigenvalues only; balance (J's rows differ in scale) */
    }
    return CL_OK;
}

void cl_stab_free(struct cl_stab *c)
{
    if (c->w) {
        gsl_eigen_nonsymm_free(c->w);
    }
    if (c->ev) {
        gsl_vector_complex_free(c->ev);
    }
    c->w = NULL;
    c->ev = NULL;
}

/* rho(J) <= ||J^k||^(1/k) for any induced norm: the infinity norms of J and J^2. For a mechanical
 * system, J = [[0, I], [K, 0]] in blocks, ||J|| ~ ||K|| while ||J^2||^(1/2) = ||K||^(1/2) ~ |lambda|. */
static double spectral_bound(const double *J, int n)
{
    double n1 = 0.0, n2 = 0.0;
    for (int i = 0; i < n; i++) {
        double r1 = 0.0, r2 = 0.0;
        for (int j = 0; j < n; j++) {
            double p = 0.0;
            for (int k = 0; k < n; k++) {
                p += J[i * n + k] * J[k * n + j];
            }
            r1 += fabs(J[i * n + j]);
            r2 += fabs(p);
        }
        n1 = fmax(n1, r1);
        n2 = fmax(n2, r2);
    }
    return fmin(n1, sqrt(n2));
}

double cl_stab_step(struct cl_stab *c, double t, const double *y, double h, int first)
{
    const struct cl_model *m = c->m;
    int n = c->n;
    double far = CL_STAB_SLACK * fabs(h); /* a limit beyond this one is not near */
    double J[CL_MAX_DIM * CL_MAX_DIM];
    m->sys->jac(t, y, J, m->p, m->sys->ctx); /* the system's block: tangent vectors and W add none */
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->jac) {
            m->active[i]->jac(t, y, J, m->p, m->q[i], m->active[i]->ctx);
        }
    }
    c->jac_evals++;
    c->since = 0;
    double rho = spectral_bound(J, n);
    if (!isfinite(rho)) {
        c->h_lim = 0.0;
        return 0.0; /* f is about to fail there: the run reports that, not a stability limit */
    }
    /* every eigenvalue that counts lies on a ray whose boundary is >= r_min, and |lambda| <= rho */
    c->h_lim = c->cfl * c->R->r_min / rho;
    if (!first && far <= c->h_lim) {
        c->reuse = c->reuse ? (c->reuse < CL_STAB_REUSE_MAX ? 2 * c->reuse : c->reuse) : 1;
        return 0.0;
    }
    double wr[CL_MAX_DIM], wi[CL_MAX_DIM];
    c->eigen_solves++;
    if (n == 1) {
        wr[0] = J[0];
        wi[0] = 0.0;
    } else {
        gsl_matrix_view Jv = gsl_matrix_view_array(J, (size_t)n, (size_t)n);
        if (gsl_eigen_nonsymm(&Jv.matrix, c->ev, c->w) != GSL_SUCCESS) {
            c->h_lim = 0.0;
            return 0.0; /* QR did not converge (never seen): no limit this step, try again next */
        }
        for (int i = 0; i < n; i++) {
            gsl_complex z = gsl_vector_complex_get(c->ev, (size_t)i);
            wr[i] = GSL_REAL(z);
            wi[i] = GSL_IMAG(z);
        }
    }
    double hs = cl_stability_step(c->R, wr, wi, n);
    c->h_lim = c->cfl * hs;
    if (far <= c->h_lim) { /* far after all: look less often, as long as it stays so */
        c->reuse = c->reuse ? (c->reuse < CL_STAB_REUSE_MAX ? 2 * c->reuse : c->reuse) : 1;
    } else {
        c->reuse = 0; /* near: every step */
    }
    return isfinite(hs) ? hs : 0.0;
}
