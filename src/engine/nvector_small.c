/* nvector_small.c - a SUNDIALS N_Vector for small dense vectors (chaoslab's 1..73 equations).
 *
 * At n = 4 the serial vector's per-call overhead and the store->load chain of its in-place fused
 * LinearCombination (z may alias an X[i], so every sum goes through memory) cost as much as the
 * arithmetic (docs/performance.md, "Small vectors"). Here the data sits right behind the content struct, and the
 * hot operations (linear combination, linear sum, scale, const, prod, div, abs, inv, addconst,
 * min, max norm, WRMS norm) have the length fixed at compile time for n = 4, 5, 8, 12, 16, 20
 * (state, state + work, 1..4 tangent vectors); other lengths and the cold operations use loops
 * over the runtime length.
 *
 * Results are bit-identical to the serial vector with fused operations enabled: each operation
 * does the same floating-point operations per element in the same order, including the serial
 * special cases that round differently (a (x + y) for a == b, a (x - y) for a == -b in LinearSum)
 * and its in-place semantics when the output aliases an input. */
#include "engine/engine.h"

#include <stdio.h>
#include <stdlib.h>
#include <sundials/sundials_math.h>
#include <sundials/sundials_nvector.h>

struct small_content {
    sunrealtype *data;   /* buf, or an array set with N_VSetArrayPointer (not owned) */
    sunindextype n;
    sunrealtype buf[];   /* n entries; absent in CloneEmpty vectors */
};

#define CONTENT(v) ((struct small_content *)(v)->content)
#define D(v) (CONTENT(v)->data)
#define LEN(v) (CONTENT(v)->n)

#define FIXED_MAX 20 /* the largest fixed length (FIXED_OPS at the end) */

#if defined(__GNUC__)
#define KERNEL static inline __attribute__((always_inline))
#else
#define KERNEL static inline
#endif

double *cl_nvector_data(N_Vector v)
{
    return D(v);
}

/* ===== Kernels with the length as a parameter: inlined with a constant n into the fixed-n
 * wrappers below, or with LEN(x) into the generic ones. ===== */

KERNEL void k_linearsum(sunindextype n, sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = D(x), *yd = D(y);
    sunrealtype *zd = D(z);
    /* the serial vector's case analysis, in its order (nvector_serial.c, N_VLinearSum_Serial) */
    if (b == 1.0 && z == y) { /* y <- a x + y */
        if (a == 1.0) {
            for (sunindextype i = 0; i < n; i++) zd[i] += xd[i];
        } else if (a == -1.0) {
            for (sunindextype i = 0; i < n; i++) zd[i] -= xd[i];
        } else {
            for (sunindextype i = 0; i < n; i++) zd[i] += a * xd[i];
        }
        return;
    }
    if (a == 1.0 && z == x) { /* x <- b y + x */
        if (b == 1.0) {
            for (sunindextype i = 0; i < n; i++) zd[i] += yd[i];
        } else if (b == -1.0) {
            for (sunindextype i = 0; i < n; i++) zd[i] -= yd[i];
        } else {
            for (sunindextype i = 0; i < n; i++) zd[i] += b * yd[i];
        }
        return;
    }
    if (a == 1.0 && b == 1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
        return;
    }
    if (a == 1.0 && b == -1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] - yd[i];
        return;
    }
    if (a == -1.0 && b == 1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = yd[i] - xd[i];
        return;
    }
    if (a == 1.0) { /* z = b y + x */
        for (sunindextype i = 0; i < n; i++) zd[i] = (b * yd[i]) + xd[i];
        return;
    }
    if (b == 1.0) { /* z = a x + y */
        for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) + yd[i];
        return;
    }
    if (a == -1.0) { /* z = b y - x */
        for (sunindextype i = 0; i < n; i++) zd[i] = (b * yd[i]) - xd[i];
        return;
    }
    if (b == -1.0) { /* z = a x - y */
        for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) - yd[i];
        return;
    }
    if (a == b) {
        for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
        return;
    }
    if (a == -b) {
        for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
        return;
    }
    for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) + (b * yd[i]);
}

KERNEL void k_const(sunindextype n, sunrealtype c, N_Vector z)
{
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = c;
}

KERNEL void k_prod(sunindextype n, N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = D(x), *yd = D(y);
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

KERNEL void k_div(sunindextype n, N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = D(x), *yd = D(y);
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

/* c*x equals the serial vector's copy (c == 1) and negation (c == -1) bit for bit */
KERNEL void k_scale(sunindextype n, sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = D(x);
    sunrealtype *zd = D(z);
    if (c == 1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = xd[i];
    } else {
        for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
    }
}

KERNEL void k_abs(sunindextype n, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = D(x);
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = SUNRabs(xd[i]);
}

KERNEL void k_inv(sunindextype n, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = D(x);
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

KERNEL void k_addconst(sunindextype n, N_Vector x, sunrealtype b, N_Vector z)
{
    const sunrealtype *xd = D(x);
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b;
}

KERNEL sunrealtype k_wsqrsum(sunindextype n, N_Vector x, N_Vector w)
{
    const sunrealtype *xd = D(x), *wd = D(w);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

KERNEL sunrealtype k_wrmsnorm(sunindextype n, N_Vector x, N_Vector w)
{
    return SUNRsqrt(k_wsqrsum(n, x, w) / (sunrealtype)n);
}

KERNEL sunrealtype k_min(sunindextype n, N_Vector x)
{
    const sunrealtype *xd = D(x);
    sunrealtype m = xd[0];
    for (sunindextype i = 1; i < n; i++) {
        if (xd[i] < m) m = xd[i];
    }
    return m;
}

KERNEL sunrealtype k_maxnorm(sunindextype n, N_Vector x)
{
    const sunrealtype *xd = D(x);
    sunrealtype m = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        if (SUNRabs(xd[i]) > m) m = SUNRabs(xd[i]);
    }
    return m;
}

/* z = sum c[i] X[i] with the serial vector's semantics: nvec 1 and 2 are Scale and LinearSum; for
 * nvec >= 3 element j gets c[0] x0[j] + c[1] x1[j] + ... added left to right, and an X[i] (i >= 1)
 * that is z itself contributes the partial sum (the serial kernel updates z in place). */
static int k_lincomb_inplace(sunindextype n, int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    sunrealtype *zd = D(z);
    const sunrealtype *x = D(X[0]);
    if (X[0] == z) {
        if (c[0] != 1.0) {
            for (sunindextype j = 0; j < n; j++) zd[j] *= c[0];
        }
    } else {
        for (sunindextype j = 0; j < n; j++) zd[j] = c[0] * x[j];
    }
    for (int i = 1; i < nvec; i++) {
        const sunrealtype ci = c[i];
        x = D(X[i]);
        for (sunindextype j = 0; j < n; j++) zd[j] += ci * x[j];
    }
    return 0;
}

/* The same for a constant n, the sums in a local array (registers) instead of going through z;
 * z is written last, so the rare z == X[i] (i >= 1) can still switch to the in-place kernel. */
KERNEL int k_lincomb_fixed(sunindextype n, int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    sunrealtype s[FIXED_MAX]; /* n <= FIXED_MAX, a constant here */
    const sunrealtype *x = D(X[0]);
    for (sunindextype j = 0; j < n; j++) s[j] = c[0] * x[j];
    for (int i = 1; i < nvec; i++) {
        if (X[i] == z) {
            return k_lincomb_inplace(n, nvec, c, X, z);
        }
        const sunrealtype ci = c[i];
        x = D(X[i]);
        for (sunindextype j = 0; j < n; j++) s[j] += ci * x[j];
    }
    sunrealtype *zd = D(z);
    for (sunindextype j = 0; j < n; j++) zd[j] = s[j];
    return 0;
}

/* ===== Generic (runtime n) operations ===== */

static N_Vector_ID small_getvectorid(N_Vector v)
{
    (void)v;
    return SUNDIALS_NVEC_CUSTOM;
}

static N_Vector small_alloc(N_Vector w, sunindextype n, int with_data, SUNContext ctx)
{
    N_Vector v = N_VNewEmpty(ctx);
    if (!v) {
        return NULL;
    }
    if (w && N_VCopyOps(w, v) != 0) {
        N_VFreeEmpty(v);
        return NULL;
    }
    size_t bytes = sizeof(struct small_content) + (with_data ? (size_t)n * sizeof(sunrealtype) : 0);
    /* Zeroed: SPRKStep 7.1.1 clones its compensated-sum error vector (SPRKStepSetUseCompensatedSums)
     * and sums into it without setting it first; uninitialised it gave O(1) errors (test_sprk). */
    struct small_content *c = calloc(1, bytes);
    if (!c) {
        N_VFreeEmpty(v);
        return NULL;
    }
    c->n = n;
    c->data = with_data ? c->buf : NULL;
    v->content = c;
    return v;
}

static N_Vector small_cloneempty(N_Vector w)
{
    return w ? small_alloc(w, LEN(w), 0, w->sunctx) : NULL;
}

static N_Vector small_clone(N_Vector w)
{
    return w ? small_alloc(w, LEN(w), 1, w->sunctx) : NULL;
}

static void small_destroy(N_Vector v)
{
    if (!v) {
        return;
    }
    free(v->content); /* the data lives in it (a set array pointer is not owned) */
    v->content = NULL;
    N_VFreeEmpty(v);
}

static void small_space(N_Vector v, sunindextype *lrw, sunindextype *liw)
{
    *lrw = LEN(v);
    *liw = 1;
}

static sunrealtype *small_getarraypointer(N_Vector v)
{
    return D(v);
}

static void small_setarraypointer(sunrealtype *data, N_Vector v)
{
    if (LEN(v) > 0) {
        CONTENT(v)->data = data;
    }
}

static sunindextype small_getlength(N_Vector v)
{
    return LEN(v);
}

static void g_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    k_linearsum(LEN(x), a, x, b, y, z);
}
static void g_const(sunrealtype c, N_Vector z) { k_const(LEN(z), c, z); }
static void g_prod(N_Vector x, N_Vector y, N_Vector z) { k_prod(LEN(x), x, y, z); }
static void g_div(N_Vector x, N_Vector y, N_Vector z) { k_div(LEN(x), x, y, z); }
static void g_scale(sunrealtype c, N_Vector x, N_Vector z) { k_scale(LEN(x), c, x, z); }
static void g_abs(N_Vector x, N_Vector z) { k_abs(LEN(x), x, z); }
static void g_inv(N_Vector x, N_Vector z) { k_inv(LEN(x), x, z); }
static void g_addconst(N_Vector x, sunrealtype b, N_Vector z) { k_addconst(LEN(x), x, b, z); }
static sunrealtype g_wsqrsum(N_Vector x, N_Vector w) { return k_wsqrsum(LEN(x), x, w); }
static sunrealtype g_wrmsnorm(N_Vector x, N_Vector w) { return k_wrmsnorm(LEN(x), x, w); }
static sunrealtype g_min(N_Vector x) { return k_min(LEN(x), x); }
static sunrealtype g_maxnorm(N_Vector x) { return k_maxnorm(LEN(x), x); }

static int g_lincomb(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    if (nvec < 1) return -1;
    if (nvec == 1) {
        g_scale(c[0], X[0], z);
        return 0;
    }
    if (nvec == 2) {
        g_linearsum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    return k_lincomb_inplace(LEN(z), nvec, c, X, z);
}

static sunrealtype small_dotprod(N_Vector x, N_Vector y)
{
    const sunrealtype *xd = D(x), *yd = D(y);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++) sum += xd[i] * yd[i];
    return sum;
}

static sunrealtype small_wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
    const sunrealtype *xd = D(x), *wd = D(w), *idd = D(id);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++) {
        if (idd[i] > 0.0) {
            sunrealtype p = xd[i] * wd[i];
            sum += p * p;
        }
    }
    return sum;
}

static sunrealtype small_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
    return SUNRsqrt(small_wsqrsummask(x, w, id) / (sunrealtype)LEN(x));
}

static sunrealtype small_wl2norm(N_Vector x, N_Vector w)
{
    return SUNRsqrt(g_wsqrsum(x, w));
}

static sunrealtype small_l1norm(N_Vector x)
{
    const sunrealtype *xd = D(x);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++) sum += SUNRabs(xd[i]);
    return sum;
}

static void small_compare(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = D(x);
    sunrealtype *zd = D(z);
    for (sunindextype i = 0; i < LEN(x); i++) zd[i] = (SUNRabs(xd[i]) >= c) ? 1.0 : 0.0;
}

static sunbooleantype small_invtest(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = D(x);
    sunrealtype *zd = D(z);
    sunbooleantype ok = SUNTRUE;
    for (sunindextype i = 0; i < LEN(x); i++) {
        if (xd[i] == 0.0) {
            ok = SUNFALSE;
        } else {
            zd[i] = 1.0 / xd[i];
        }
    }
    return ok;
}

static sunbooleantype small_constrmask(N_Vector c, N_Vector x, N_Vector m)
{
    const sunrealtype *cd = D(c), *xd = D(x);
    sunrealtype *md = D(m);
    int violated = 0;
    for (sunindextype i = 0; i < LEN(x); i++) {
        md[i] = 0.0;
        if (cd[i] == 0.0) {
            continue;
        }
        if ((SUNRabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) || (SUNRabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0)) {
            md[i] = 1.0;
            violated = 1;
        }
    }
    return violated ? SUNFALSE : SUNTRUE;
}

static sunrealtype small_minquotient(N_Vector num, N_Vector denom)
{
    const sunrealtype *nd = D(num), *dd = D(denom);
    int first = 1;
    sunrealtype m = SUN_BIG_REAL;
    for (sunindextype i = 0; i < LEN(num); i++) {
        if (dd[i] == 0.0) {
            continue;
        }
        if (first) {
            m = nd[i] / dd[i];
            first = 0;
        } else {
            m = SUNMIN(m, nd[i] / dd[i]);
        }
    }
    return m;
}

/* Z[i] = a[i] x + Y[i]: every special case of the serial vector (axpy in place, x + y, y - x)
 * rounds exactly like a x + y, so one formula serves (also in place, element by element). */
static int small_scaleaddmulti(int nvec, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    if (nvec < 1) return -1;
    const sunrealtype *xd = D(x);
    sunindextype n = LEN(x);
    for (int i = 0; i < nvec; i++) {
        const sunrealtype *yd = D(Y[i]);
        sunrealtype *zd = D(Z[i]);
        for (sunindextype j = 0; j < n; j++) zd[j] = a[i] * xd[j] + yd[j];
    }
    return 0;
}

static int small_dotprodmulti(int nvec, N_Vector x, N_Vector *Y, sunrealtype *dots)
{
    if (nvec < 1) return -1;
    const sunrealtype *xd = D(x);
    for (int i = 0; i < nvec; i++) {
        const sunrealtype *yd = D(Y[i]);
        sunrealtype sum = 0.0;
        for (sunindextype j = 0; j < LEN(x); j++) sum += xd[j] * yd[j];
        dots[i] = sum;
    }
    return 0;
}

/* Vector arrays: each vector goes through its own (possibly fixed-n) operation; the serial
 * vector's array kernels do the same arithmetic per element. */
static int small_linearsumvectorarray(int nvec, sunrealtype a, N_Vector *X, sunrealtype b, N_Vector *Y, N_Vector *Z)
{
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; i++) {
        Z[i]->ops->nvlinearsum(a, X[i], b, Y[i], Z[i]);
    }
    return 0;
}

static int small_scalevectorarray(int nvec, sunrealtype *c, N_Vector *X, N_Vector *Z)
{
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; i++) {
        Z[i]->ops->nvscale(c[i], X[i], Z[i]);
    }
    return 0;
}

static int small_constvectorarray(int nvec, sunrealtype c, N_Vector *Z)
{
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; i++) {
        Z[i]->ops->nvconst(c, Z[i]);
    }
    return 0;
}

static int small_wrmsnormvectorarray(int nvec, N_Vector *X, N_Vector *W, sunrealtype *nrm)
{
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; i++) {
        nrm[i] = X[i]->ops->nvwrmsnorm(X[i], W[i]);
    }
    return 0;
}

static int small_wrmsnormmaskvectorarray(int nvec, N_Vector *X, N_Vector *W, N_Vector id, sunrealtype *nrm)
{
    if (nvec < 1) return -1;
    for (int i = 0; i < nvec; i++) {
        nrm[i] = small_wrmsnormmask(X[i], W[i], id);
    }
    return 0;
}

static int small_scaleaddmultivectorarray(int nvec, int nsum, sunrealtype *a, N_Vector *X, N_Vector **Y,
                                          N_Vector **Z)
{
    if (nvec < 1 || nsum < 1) return -1;
    for (int i = 0; i < nvec; i++) {
        sunindextype n = LEN(X[i]);
        const sunrealtype *xd = D(X[i]);
        for (int j = 0; j < nsum; j++) {
            const sunrealtype *yd = D(Y[j][i]);
            sunrealtype *zd = D(Z[j][i]);
            for (sunindextype k = 0; k < n; k++) zd[k] = a[j] * xd[k] + yd[k];
        }
    }
    return 0;
}

static int small_lincombvectorarray(int nvec, int nsum, sunrealtype *c, N_Vector **X, N_Vector *Z)
{
    if (nvec < 1 || nsum < 1) return -1;
    N_Vector col[nsum];
    for (int j = 0; j < nvec; j++) {
        for (int i = 0; i < nsum; i++) col[i] = X[i][j];
        Z[j]->ops->nvlinearcombination(nsum, c, col, Z[j]);
    }
    return 0;
}

static int small_bufsize(N_Vector x, sunindextype *size)
{
    if (!x) return -1;
    *size = LEN(x) * (sunindextype)sizeof(sunrealtype);
    return 0;
}

static int small_bufpack(N_Vector x, void *buf)
{
    if (!x || !buf) return -1;
    sunrealtype *b = buf;
    for (sunindextype i = 0; i < LEN(x); i++) b[i] = D(x)[i];
    return 0;
}

static int small_bufunpack(N_Vector x, void *buf)
{
    if (!x || !buf) return -1;
    const sunrealtype *b = buf;
    for (sunindextype i = 0; i < LEN(x); i++) D(x)[i] = b[i];
    return 0;
}

static void small_printfile(N_Vector x, FILE *f)
{
    for (sunindextype i = 0; i < LEN(x); i++) fprintf(f, "%19.16e\n", D(x)[i]);
    fprintf(f, "\n");
}

static void small_print(N_Vector x)
{
    small_printfile(x, stdout);
}

/* ===== Fixed-n hot operations ===== */

#define FIXED_OPS(N)                                                                                         \
    static void linearsum_##N(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)                    \
    {                                                                                                        \
        k_linearsum(N, a, x, b, y, z);                                                                       \
    }                                                                                                        \
    static void const_##N(sunrealtype c, N_Vector z) { k_const(N, c, z); }                                     \
    static void prod_##N(N_Vector x, N_Vector y, N_Vector z) { k_prod(N, x, y, z); }                        \
    static void div_##N(N_Vector x, N_Vector y, N_Vector z) { k_div(N, x, y, z); }                          \
    static void scale_##N(sunrealtype c, N_Vector x, N_Vector z) { k_scale(N, c, x, z); }                      \
    static void abs_##N(N_Vector x, N_Vector z) { k_abs(N, x, z); }                                         \
    static void inv_##N(N_Vector x, N_Vector z) { k_inv(N, x, z); }                                         \
    static void addconst_##N(N_Vector x, sunrealtype b, N_Vector z) { k_addconst(N, x, b, z); }                \
    static sunrealtype wsqrsum_##N(N_Vector x, N_Vector w) { return k_wsqrsum(N, x, w); }                      \
    static sunrealtype wrmsnorm_##N(N_Vector x, N_Vector w) { return k_wrmsnorm(N, x, w); }                    \
    static sunrealtype min_##N(N_Vector x) { return k_min(N, x); }                                             \
    static sunrealtype maxnorm_##N(N_Vector x) { return k_maxnorm(N, x); }                                     \
    static int lincomb_##N(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)                                  \
    {                                                                                                        \
        if (nvec < 1) return -1;                                                                             \
        if (nvec == 1) {                                                                                     \
            k_scale(N, c[0], X[0], z);                                                                       \
            return 0;                                                                                        \
        }                                                                                                    \
        if (nvec == 2) {                                                                                     \
            k_linearsum(N, c[0], X[0], c[1], X[1], z);                                                       \
            return 0;                                                                                        \
        }                                                                                                    \
        return k_lincomb_fixed(N, nvec, c, X, z);                                                            \
    }                                                                                                        \
    static void set_ops_##N(N_Vector_Ops o)                                                                  \
    {                                                                                                        \
        o->nvlinearsum = linearsum_##N;                                                                      \
        o->nvconst = const_##N;                                                                              \
        o->nvprod = prod_##N;                                                                                \
        o->nvdiv = div_##N;                                                                                  \
        o->nvscale = scale_##N;                                                                              \
        o->nvabs = abs_##N;                                                                                  \
        o->nvinv = inv_##N;                                                                                  \
        o->nvaddconst = addconst_##N;                                                                        \
        o->nvwrmsnorm = wrmsnorm_##N;                                                                        \
        o->nvwsqrsumlocal = wsqrsum_##N;                                                                     \
        o->nvmin = min_##N;                                                                                  \
        o->nvminlocal = min_##N;                                                                             \
        o->nvmaxnorm = maxnorm_##N;                                                                          \
        o->nvmaxnormlocal = maxnorm_##N;                                                                     \
        o->nvlinearcombination = lincomb_##N;                                                                \
    }

FIXED_OPS(4)
FIXED_OPS(5)
FIXED_OPS(8)
FIXED_OPS(12)
FIXED_OPS(16)
FIXED_OPS(20)

N_Vector cl_nvector_new(int n, SUNContext ctx)
{
    if (n < 1) {
        return NULL;
    }
    N_Vector v = small_alloc(NULL, n, 1, ctx);
    if (!v) {
        return NULL;
    }
    N_Vector_Ops o = v->ops;
    o->nvgetvectorid = small_getvectorid;
    o->nvclone = small_clone;
    o->nvcloneempty = small_cloneempty;
    o->nvdestroy = small_destroy;
    o->nvspace = small_space;
    o->nvgetarraypointer = small_getarraypointer;
    o->nvsetarraypointer = small_setarraypointer;
    o->nvgetlength = small_getlength;
    o->nvgetlocallength = small_getlength;

    o->nvlinearsum = g_linearsum;
    o->nvconst = g_const;
    o->nvprod = g_prod;
    o->nvdiv = g_div;
    o->nvscale = g_scale;
    o->nvabs = g_abs;
    o->nvinv = g_inv;
    o->nvaddconst = g_addconst;
    o->nvdotprod = small_dotprod;
    o->nvmaxnorm = g_maxnorm;
    o->nvwrmsnorm = g_wrmsnorm;
    o->nvwrmsnormmask = small_wrmsnormmask;
    o->nvmin = g_min;
    o->nvwl2norm = small_wl2norm;
    o->nvl1norm = small_l1norm;
    o->nvcompare = small_compare;
    o->nvinvtest = small_invtest;
    o->nvconstrmask = small_constrmask;
    o->nvminquotient = small_minquotient;

    o->nvlinearcombination = g_lincomb;
    o->nvscaleaddmulti = small_scaleaddmulti;
    o->nvdotprodmulti = small_dotprodmulti;
    o->nvlinearsumvectorarray = small_linearsumvectorarray;
    o->nvscalevectorarray = small_scalevectorarray;
    o->nvconstvectorarray = small_constvectorarray;
    o->nvwrmsnormvectorarray = small_wrmsnormvectorarray;
    o->nvwrmsnormmaskvectorarray = small_wrmsnormmaskvectorarray;
    o->nvscaleaddmultivectorarray = small_scaleaddmultivectorarray;
    o->nvlinearcombinationvectorarray = small_lincombvectorarray;

    o->nvdotprodlocal = small_dotprod;
    o->nvmaxnormlocal = g_maxnorm;
    o->nvminlocal = g_min;
    o->nvl1normlocal = small_l1norm;
    o->nvinvtestlocal = small_invtest;
    o->nvconstrmasklocal = small_constrmask;
    o->nvminquotientlocal = small_minquotient;
    o->nvwsqrsumlocal = g_wsqrsum;
    o->nvwsqrsummasklocal = small_wsqrsummask;
    o->nvdotprodmultilocal = small_dotprodmulti;

    o->nvbufsize = small_bufsize;
    o->nvbufpack = small_bufpack;
    o->nvbufunpack = small_bufunpack;
    o->nvprint = small_print;
    o->nvprintfile = small_printfile;

    switch (n) {
    case 4: set_ops_4(o); break;
    case 5: set_ops_5(o); break;
    case 8: set_ops_8(o); break;
    case 12: set_ops_12(o); break;
    case 16: set_ops_16(o); break;
    case 20: set_ops_20(o); break;
    default: break;
    }
    return v;
}
