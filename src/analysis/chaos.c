/* analysis/chaos.c - chaos indicators from the tangent system: MEGNO, FLI, SALI, GALI_k.
 *
 * k deviation vectors v_i are integrated with the state, v_i' = J(x) v_i (model.c), from a random
 * orthonormal set (chaos.seed). Every chaos.tau the integration stops exactly, each v_i is
 * rescaled to unit length (never orthogonalised: SALI and GALI measure how the vectors align)
 * and ln|v_i| is accumulated, so |v_i(t)| = exp(sum of the logs) |v_i| without overflow (the
 * tangent system is linear, so rescaling is exact). The indicators at a time t:
 *   MEGNO, Cincotta & Simo, A&AS 147 (2000) 205: Y(t) = (2/t) int_0^t s (v'.v)/|v|^2 ds and
 *     <Y>(t) = (1/t) int_0^t Y ds (s, t from time.start) for v = v_1; -> 2 on quasi-periodic
 *     orbits (tori with shear), -> 0 on stable isochronous periodic orbits, ~ lambda t / 2 on
 *     chaotic ones. Both integrals are two extra ODE states (the model's extra quadratures:
 *     megno_integrand below), so their error is the integrator's, under the same rtol/atol as the state: no quadrature over
 *     the stop grid. megno_lambda = 2 x the least-squares slope of <Y> against t over the
 *     rescaling times in the second half of the run (since <Y> ~ lambda t / 2).
 *   FLI, Froeschle, Lega & Gonczi, CMDA 67 (1997) 41: the maximum over the rescaling times (and
 *     the end) of max_i log10 |v_i| with |v_i(0)| = 1; grows like log10 t on regular orbits,
 *     like lambda t / ln 10 on chaotic ones.
 *   SALI, Skokos, J. Phys. A 34 (2001) 10029: min(|u_1 + u_2|, |u_1 - u_2|), u_i = v_i/|v_i|,
 *     at the time itself (the series holds its history); tends to a positive constant on
 *     regular orbits of 2-dof Hamiltonians, to 0 like exp(-(lambda_1 - lambda_2) t) on chaotic.
 *   GALI_k, Skokos, Bountis & Antonopoulos, Physica D 231 (2007) 30: the volume of the
 *     parallelepiped of u_1..u_k = the product of the singular values of U = prod |R_ii| of its
 *     QR decomposition. For k = 2 with phi the angle between u_1 and u_2,
 *     GALI_2 = sin phi = SALI max(|u_1 + u_2|, |u_1 - u_2|)/2, so SALI/sqrt 2 <= GALI_2 <= SALI.
 * The indicators count from time.start: time.transient does not apply to them. Written to
 * /chaos (one row per member: the values at the end) and, with chaos.series = on, to
 * /chaos_series at every rescaling and at the end. */
#include "analysis/analysis.h"
#include "analysis/lyapunov_qr.h"
#include "engine/methods.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The bits of sc->chaos_mask, from chaos.indicators. */
enum { CL_CHAOS_MEGNO = 1, CL_CHAOS_FLI = 2, CL_CHAOS_SALI = 4, CL_CHAOS_GALI = 8 }; /* chaos.indicators */

/* ---- its keys: called by the scene's checks (scene/checks.c) with every analysis's, in registry order ---- */

/* chaos.indicators: the list into a mask, and what the indicators need (a Jacobian, tangent
 * columns left beside lyapunov.exponents, two vectors for SALI and GALI). */
static int check_chaos(struct cl_scene *sc, char *what, size_t wl)
{
    static const struct {
        const char *name;
        int bit;
    } names[] = {{"megno", CL_CHAOS_MEGNO}, {"fli", CL_CHAOS_FLI}, {"sali", CL_CHAOS_SALI}, {"gali", CL_CHAOS_GALI}};
    const struct cl_system *sys = sc->sys;
    char parts[8][128];
    int m = sc->chaos_indicators[0] ? cl_sweep_split(sc->chaos_indicators, parts, 8) : 0;
    sc->chaos_mask = 0;
    if (m < 0) {
        snprintf(what, wl, "'%s' (expected some of megno, fli, sali, gali separated by commas)", sc->chaos_indicators);
        return -1;
    }
    for (int i = 0; i < m; i++) {
        cl_util_trim(parts[i]);
        int bit = 0;
        for (size_t j = 0; j < sizeof names / sizeof names[0]; j++) {
            bit = strcmp(parts[i], names[j].name) == 0 ? names[j].bit : bit;
        }
        if (!bit) {
            snprintf(what, wl, "'%.100s' is not a chaos indicator (expected some of megno, fli, sali, gali; the "
                     "Lyapunov exponents are lyapunov.exponents)", parts[i]);
            return -1;
        }
        sc->chaos_mask |= bit;
    }
    if (!sc->chaos_mask) {
        return 0;
    }
    if (!sys->jac) {
        snprintf(what, wl, "system %s has no Jacobian, and the indicators need the tangent system V' = J V "
                 "(expected a system with a Jacobian, or chaos.indicators = \"\")", sys->name);
        return -1;
    }
    long lk = strcmp(sc->lyapunov_method, "two_trajectory") == 0 ? 0 : sc->lyapunov_exponents;
    if (sc->lyapunov_exponents > 0 && lk == 0) {
        snprintf(what, wl, "cannot be combined with lyapunov.method = two_trajectory, whose second trajectory takes "
                 "the place of the tangent vectors (expected lyapunov.method = tangent)");
        return -1;
    }
    if ((sc->chaos_mask & (CL_CHAOS_SALI | CL_CHAOS_GALI)) && sc->chaos_vectors < 2) {
        snprintf(what, wl, "SALI and GALI need chaos.vectors >= 2 (it is %ld)", sc->chaos_vectors);
        return -1;
    }
    if (sc->chaos_vectors + lk > sys->dim) {
        snprintf(what, wl, "chaos.vectors = %ld%s exceeds the state dimension %d (expected at most %ld)", sc->chaos_vectors,
                 lk ? " with the lyapunov.exponents tangent vectors" : "", sys->dim, sys->dim - lk);
        return -1;
    }
    double span = sc->t_end - sc->t_start;
    if (span / sc->chaos_tau > 1e9 || sc->chaos_tau > span / 4) {
        snprintf(what, wl, "chaos.tau = %g gives %.3g rescalings (expected 4 .. 1e9: megno_lambda fits the second half "
                 "of the run)", sc->chaos_tau, span / sc->chaos_tau);
        return -1;
    }
    if ((sc->chaos_mask & CL_CHAOS_MEGNO) && cl_method_can(sc->meth, CL_CAP_SYMPLECTIC)) {
        snprintf(what, wl, "megno cannot be integrated by the symplectic method %s: its quadratures' rates depend on "
                 "positions and velocities together (expected an explicit method, or fli, sali, gali only)",
                 sc->meth->name);
        return -1;
    }
    return 0;
}

static enum cl_status check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    char what[768];
    return check_chaos(sc, what, sizeof what) != 0 ? cl_scene_refuse(sc, rd, "chaos.indicators", what, e) : CL_OK;
}

enum { CHAOS, SERIES };                                     /* its tables */
enum { I_MEGNO, I_LAMBDA, I_FLI, I_SALI, I_GALI, I_N };     /* indicator values (and member scalars) */

static int wanted(const struct cl_scene *sc)
{
    return sc->chaos_mask != 0;
}

static const char *gali_name(long k)
{
    static const char *names[] = {"gali_0", "gali_1", "gali_2", "gali_3", "gali_4", "gali_5", "gali_6", "gali_7",
                                  "gali_8"};
    return names[k < 0 || k > 8 ? 0 : k];
}

static enum cl_status plan(struct cl_plan *P, int a, struct cl_error *e)
{
    (void)e;
    const struct cl_scene *sc = P->sc;
    struct cl_table_spec *t = P->tab[a];
    int mask = sc->chaos_mask;
    P->ntab[a] = sc->chaos_series ? 2 : 1;
    t[CHAOS].dataset = "/chaos";
    t[CHAOS].doc = "chaos indicators at the end of each run or sweep member: MEGNO <Y> and 2 x its slope over the "
                   "second half, FLI (max over time of log10 |v_i|), SALI and GALI_k at the end";
    t[CHAOS].block = 256;
    t[SERIES].dataset = "/chaos_series";
    t[SERIES].doc = "the chaos indicators at every chaos.tau and at the end (FLI: its running maximum)";
    t[SERIES].block = 1024;
    for (int j = 0; j < P->ntab[a]; j++) {
        t[j].member_rows = 1;
        cl_plan_swept_cols(P, &t[j]);
    }
    cl_plan_table_col(&t[SERIES], sc->sys->time_name, P->time_unit);
    if (mask & CL_CHAOS_MEGNO) {
        cl_plan_table_col(&t[CHAOS], "megno", "1");
        cl_plan_table_col(&t[CHAOS], "megno_lambda", "1/s");
        cl_plan_table_col(&t[SERIES], "megno", "1");
    }
    for (int j = 0; j < P->ntab[a]; j++) {
        if (mask & CL_CHAOS_FLI) {
            cl_plan_table_col(&t[j], "fli", "1");
        }
        if (mask & CL_CHAOS_SALI) {
            cl_plan_table_col(&t[j], "sali", "1");
        }
        if (mask & CL_CHAOS_GALI) {
            cl_plan_table_col(&t[j], gali_name(sc->chaos_vectors), "1");
        }
    }
    P->exact_stops = 1; /* the rescalings need the exact state at their times */
    return CL_OK;
}

struct chaos_run {
    int n, k, col0;        /* state dimension, vectors, first tangent column of ours */
    double lsum[CL_MAX_DIM]; /* accumulated ln of the rescalings of each v_i */
    double fli_max;        /* running maximum of max_i log10 |v_i| */
    long j, nstop;         /* next rescaling (index), their number */
    double *ht, *hy;       /* <Y> at the rescalings (for megno_lambda), owned */
    long nh, cap;
    gsl_matrix *A;         /* n x k workspace for the QR of U */
    gsl_vector *tau;
    int megno;             /* 1: the model integrates MEGNO's two quadratures (megno_integrand) */
    double t0;             /* time.start: s = t - t0 */
};

/* MEGNO (Cincotta & Simo, A&AS 147 (2000) 205): I1' = s (d'.d)/|d|^2, the integrand of
 * Y = (2/s) I1 with s = t - t0, and I2' = Y, so <Y>(t) = I2 / t, for d = v_1 (the model's tangent
 * column col0). (d'.d)/|d|^2 does not change when d is rescaled, so the renormalisations at
 * chaos.tau leave both untouched. */
static void megno_integrand(double t, const double *y, const double *dydt, double *dq, const struct cl_model *m,
                            void *ctx)
{
    const struct chaos_run *R = ctx;
    int n = m->sys->dim;
    const double *d = y + n + R->col0 * n, *dd = dydt + n + R->col0 * n, *q = y + n + m->ntan * n;
    double dot = 0.0, d2 = 0.0, ts = t - R->t0;
    for (int i = 0; i < n; i++) {
        dot += dd[i] * d[i];
        d2 += d[i] * d[i];
    }
    dq[0] = d2 > 0.0 ? ts * dot / d2 : 0.0;
    dq[1] = ts > 0.0 ? 2.0 * q[0] / ts : 0.0; /* I1 = O(s^2): Y(0) = 0 */
}

static void run_free(struct chaos_run *R)
{
    if (!R) {
        return;
    }
    free(R->ht);
    free(R->hy);
    if (R->A) {
        gsl_matrix_free(R->A);
    }
    if (R->tau) {
        gsl_vector_free(R->tau);
    }
    free(R);
}

/* k random orthonormal vectors into V (column after column): Gaussian columns, then Q of QR. */
static int random_basis(struct chaos_run *R, double *V, unsigned long seed)
{
    int n = R->n, k = R->k;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_matrix *Q = gsl_matrix_alloc((size_t)n, (size_t)n), *Rm = gsl_matrix_alloc((size_t)n, (size_t)k);
    int rc = -1;
    if (rng && Q && Rm) {
        gsl_rng_set(rng, seed);
        for (int c = 0; c < k; c++) {
            for (int i = 0; i < n; i++) {
                gsl_matrix_set(R->A, (size_t)i, (size_t)c, gsl_ran_gaussian(rng, 1.0));
            }
        }
        if (gsl_linalg_QR_decomp(R->A, R->tau) == 0 && gsl_linalg_QR_unpack(R->A, R->tau, Q, Rm) == 0) {
            for (int c = 0; c < k; c++) {
                for (int i = 0; i < n; i++) {
                    V[c * n + i] = gsl_matrix_get(Q, (size_t)i, (size_t)c);
                }
            }
            rc = 0;
        }
    }
    if (rng) {
        gsl_rng_free(rng);
    }
    if (Q) {
        gsl_matrix_free(Q);
    }
    if (Rm) {
        gsl_matrix_free(Rm);
    }
    return rc;
}

static enum cl_status begin(struct cl_member_run *c, int a, struct cl_error *e)
{
    const struct cl_scene *sc = c->sc;
    struct chaos_run *R = calloc(1, sizeof *R);
    if (!R) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    c->state[a] = R;
    R->n = sc->sys->dim;
    R->k = (int)sc->chaos_vectors;
    R->col0 = c->m.ntan; /* after the Lyapunov analysis's tangent vectors (registry order: it begins first) */
    R->fli_max = -INFINITY;
    if (!(R->A = gsl_matrix_alloc((size_t)R->n, (size_t)R->k)) || !(R->tau = gsl_vector_alloc((size_t)R->k))) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if (cl_model_tangent_init(&c->m, R->col0 + R->k) != 0) {
        return cl_error_set(e, CL_ERR_SCENE, "system %s has no Jacobian for the chaos indicators", sc->sys->name);
    }
    double *V = c->y + R->n + R->col0 * R->n;
    if (random_basis(R, V, (unsigned long)sc->chaos_seed) != 0) {
        return cl_error_set(e, CL_ERR_SOLVER, "cannot build the initial deviation vectors");
    }
    if (sc->chaos_mask & CL_CHAOS_MEGNO) {
        R->megno = 1;
        R->t0 = sc->t_start;
        cl_model_quad_init(&c->m, 2, megno_integrand, R);
        c->y[R->n + c->m.ntan * R->n] = 0.0;
        c->y[R->n + c->m.ntan * R->n + 1] = 0.0;
    }
    R->j = 1;
    R->nstop = (long)floor((sc->t_end - sc->t_start) / sc->chaos_tau * (1 + 1e-12));
    return CL_OK;
}

static double next_stop(const struct cl_member_run *c, int a)
{
    const struct chaos_run *R = c->state[a];
    return R->j <= R->nstop ? c->sc->t_start + c->sc->chaos_tau * (double)R->j : INFINITY;
}

/* The indicators at (c->t, c->y) into v[I_*] (y is not changed); norms[i] = |v_i|. */
static int measure(struct cl_member_run *c, struct chaos_run *R, double *v, double *norms)
{
    const struct cl_scene *sc = c->sc;
    int n = R->n, k = R->k;
    const double *V = c->y + n + R->col0 * n;
    double fli = -INFINITY;
    for (int i = 0; i < I_N; i++) {
        v[i] = NAN;
    }
    for (int i = 0; i < k; i++) {
        double s = 0;
        for (int r = 0; r < n; r++) {
            s += V[i * n + r] * V[i * n + r];
        }
        norms[i] = sqrt(s);
        if (!(norms[i] > 0.0) || !isfinite(norms[i])) {
            return -1;
        }
        fli = fmax(fli, (R->lsum[i] + log(norms[i])) / M_LN10);
    }
    R->fli_max = fmax(R->fli_max, fli);
    v[I_FLI] = R->fli_max;
    if (R->megno) {
        double s = c->t - sc->t_start;
        v[I_MEGNO] = s > 0 ? c->y[n + c->m.ntan * n + 1] / s : 0.0;
    }
    if (k >= 2) {
        double dp = 0, dm = 0;
        for (int r = 0; r < n; r++) {
            double u1 = V[r] / norms[0], u2 = V[n + r] / norms[1];
            dp += (u1 + u2) * (u1 + u2);
            dm += (u1 - u2) * (u1 - u2);
        }
        v[I_SALI] = sqrt(fmin(dp, dm));
        for (int i = 0; i < k; i++) {
            for (int r = 0; r < n; r++) {
                gsl_matrix_set(R->A, (size_t)r, (size_t)i, V[i * n + r] / norms[i]);
            }
        }
        if (gsl_linalg_QR_decomp(R->A, R->tau) != 0) {
            return -1;
        }
        double g = 1.0;
        for (int i = 0; i < k; i++) {
            g *= fabs(gsl_matrix_get(R->A, (size_t)i, (size_t)i));
        }
        v[I_GALI] = g;
    }
    return 0;
}

/* One row of the asked indicators (after the swept column and, for the series, t). */
static int fill(const struct cl_scene *sc, const double *v, double *row, int at, int with_lambda)
{
    int mask = sc->chaos_mask;
    if (mask & CL_CHAOS_MEGNO) {
        row[at++] = v[I_MEGNO];
        if (with_lambda) {
            row[at++] = v[I_LAMBDA];
        }
    }
    if (mask & CL_CHAOS_FLI) {
        row[at++] = v[I_FLI];
    }
    if (mask & CL_CHAOS_SALI) {
        row[at++] = v[I_SALI];
    }
    if (mask & CL_CHAOS_GALI) {
        row[at++] = v[I_GALI];
    }
    return at;
}

static enum cl_status series_row(struct cl_member_run *c, int a, const double *v, struct cl_error *e)
{
    double row[CL_COLS_MAX];
    if (!c->sc->chaos_series) {
        return CL_OK;
    }
    cl_member_lead(c->mb, row);
    row[c->off] = c->t;
    fill(c->sc, v, row, c->off + 1, 0);
    return cl_rows_push(&c->mb->rows[a][SERIES], row, e);
}

/* Keep (t, <Y>) for megno_lambda. */
static int keep(struct chaos_run *R, double t, double y)
{
    if (R->nh == R->cap) {
        long cap = R->cap ? 2 * R->cap : 1024;
        double *ht = realloc(R->ht, (size_t)cap * sizeof *ht);
        if (!ht) {
            return -1;
        }
        R->ht = ht;
        double *hy = realloc(R->hy, (size_t)cap * sizeof *hy);
        if (!hy) {
            return -1;
        }
        R->hy = hy;
        R->cap = cap;
    }
    R->ht[R->nh] = t;
    R->hy[R->nh++] = y;
    return 0;
}

static enum cl_status at_stop(struct cl_member_run *c, int a, int *reset, int *halt, struct cl_error *e)
{
    (void)halt;
    struct chaos_run *R = c->state[a];
    double v[I_N], norms[CL_MAX_DIM];
    int n = R->n;
    cl_run_note_energy(c, c->y); /* an exact stop on the true trajectory: check the energy */
    if (measure(c, R, v, norms) != 0) {
        return cl_error_set(e, CL_ERR_SOLVER, "chaos indicators at t = %.17g: a deviation vector degenerated", c->t);
    }
    double *V = c->y + n + R->col0 * n;
    for (int i = 0; i < R->k; i++) {
        R->lsum[i] += log(norms[i]);
        for (int r = 0; r < n; r++) {
            V[i * n + r] /= norms[i];
        }
    }
    *reset = 1;
    R->j++;
    if (R->megno && keep(R, c->t, v[I_MEGNO]) != 0) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    return series_row(c, a, v, e);
}

/* 2 x the least-squares slope of <Y>(t) over the kept times in the second half of [t0, t1]. */
static double megno_lambda(const struct chaos_run *R, double t0, double t1)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0, half = t0 + 0.5 * (t1 - t0);
    for (long j = 0; j < R->nh; j++) {
        if (R->ht[j] >= half * (1 - 1e-15)) {
            double x = R->ht[j] - half, y = R->hy[j];
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            m++;
        }
    }
    double d = m * sxx - sx * sx;
    return m >= 2 && d > 0 ? 2.0 * (m * sxy - sx * sy) / d : 0.0;
}

static enum cl_status end(struct cl_member_run *c, int a, enum cl_status st, struct cl_error *e)
{
    struct chaos_run *R = c->state[a];
    struct cl_member *mb = c->mb;
    if (R && R->A && st == CL_OK) {
        double v[I_N], norms[CL_MAX_DIM], row[CL_COLS_MAX];
        long last = R->j - 1; /* rescalings done */
        double t_last = c->sc->t_start + c->sc->chaos_tau * (double)last;
        if (measure(c, R, v, norms) != 0) {
            st = cl_error_set(e, CL_ERR_SOLVER, "chaos indicators at t = %.17g: a deviation vector degenerated", c->t);
        } else {
            int new_time = last == 0 || c->t > t_last * (1 + 1e-14) + 1e-14;
            if (R->megno && new_time && keep(R, c->t, v[I_MEGNO]) != 0) {
                st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
            }
            v[I_LAMBDA] = R->megno ? megno_lambda(R, c->sc->t_start, c->t) : NAN;
            memcpy(mb->scalars[a], v, sizeof v);
            cl_member_lead(mb, row);
            fill(c->sc, v, row, c->off, 1);
            if (st == CL_OK && new_time) {
                st = series_row(c, a, v, e);
            }
            if (st == CL_OK) {
                st = cl_rows_push(&mb->rows[a][CHAOS], row, e);
            }
        }
    }
    run_free(R);
    c->state[a] = NULL;
    return st;
}

/* Its numbers (C->sum[a]): the lead member's indicators (member 0's unless it failed), NAN where not
 * asked, and whether it was collected. */
enum { R_MEGNO, R_LAMBDA, R_FLI, R_SALI, R_GALI, R_SET };

static enum cl_status collect(struct cl_collect *C, int a, int i, struct cl_member *mb, struct cl_error *e)
{
    (void)e;
    if (i == C->lead) {
        const double *s = mb->scalars[a];
        int mask = C->P->sc->chaos_mask;
        double *r = C->sum[a];
        r[R_MEGNO] = mask & CL_CHAOS_MEGNO ? s[I_MEGNO] : NAN;
        r[R_LAMBDA] = mask & CL_CHAOS_MEGNO ? s[I_LAMBDA] : NAN;
        r[R_FLI] = mask & CL_CHAOS_FLI ? s[I_FLI] : NAN;
        r[R_SALI] = mask & CL_CHAOS_SALI ? s[I_SALI] : NAN;
        r[R_GALI] = mask & CL_CHAOS_GALI ? s[I_GALI] : NAN;
        r[R_SET] = 1;
    }
    return CL_OK;
}

static enum cl_status finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    (void)a;
    const struct cl_scene *sc = C->P->sc;
    if (cl_h5_attr_string(h, "/chaos", "indicators", sc->chaos_indicators, e) != CL_OK ||
        cl_h5_attr_double(h, "/chaos", "tau", sc->chaos_tau, e) != CL_OK ||
        cl_h5_attr_long(h, "/chaos", "vectors", sc->chaos_vectors, e) != CL_OK ||
        cl_h5_attr_long(h, "/chaos", "seed", sc->chaos_seed, e) != CL_OK ||
        cl_h5_attr_string(h, "/chaos", "definitions",
                          "from time.start, v_i' = J v_i from random orthonormal v_i(0), u_i = v_i/|v_i|; "
                          "megno: <Y>(T) = (1/T) int Y dt, Y(t) = (2/t) int s (v_1'.v_1)/|v_1|^2 ds (Cincotta & Simo 2000; "
                          "two extra ODE states); megno_lambda: 2 x least-squares slope of <Y> against t at the "
                          "chaos.tau times in [T/2, T]; fli: max over the chaos.tau times and T of max_i log10 |v_i| "
                          "(Froeschle, Lega & Gonczi 1997); sali: min(|u_1 + u_2|, |u_1 - u_2|) at T (Skokos 2001); "
                          "gali_k: |u_1 ^ ... ^ u_k| = prod |R_ii| of the QR of [u_1 .. u_k] at T (Skokos, Bountis & "
                          "Antonopoulos 2007)", e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

/* The lead member's indicators (member 0's unless it failed), those the scene asks for. */
static void report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    static const char *names[] = {"megno", "megno_lambda", "fli", "sali", "gali"};
    const struct cl_scene *sc = C->P->sc;
    const double *r = C->sum[a];
    char text[sizeof rep->line[0].text], who[sizeof rep->line[0].text / 2];
    size_t n = 0;
    text[0] = '\0';
    cl_report_member(C, who, sizeof who);
    cl_report_line(rep, "chaos", "%ld deviation vectors, chaos.tau = %g s%s%s", sc->chaos_vectors, sc->chaos_tau, who,
                   r[R_SET] ? ":" : "");
    for (int i = 0; i < 5; i++) {
        double v = r[R_SET] ? r[i] : NAN;
        cl_report_set(rep, names[i], v);
        if (isnan(v) || n >= sizeof text) {
            continue;
        }
        if (i == R_GALI) {
            n += (size_t)snprintf(text + n, sizeof text - n, "%sgali_%ld = %.6g", n ? ", " : "", sc->chaos_vectors, v);
        } else {
            n += (size_t)snprintf(text + n, sizeof text - n, "%s%s = %.6g", n ? ", " : "", names[i], v);
        }
    }
    if (r[R_SET]) {
        cl_report_line(rep, "", "%s%s", text, sc->sweep_n ? "; see /chaos" : "");
    } else { /* no member finished: the header says so */
        cl_report_line(rep, "", "no indicators (sweep.on_failure = record: /failures says why each member failed)");
    }
}

/* /chaos one row per member; /chaos_series a row at every rescaling and one at the end unless it falls on the last. */
static void estimate_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *sc, int member,
                          struct cl_estimate *r)
{
    (void)member;
    if (strcmp(P->tab[a][j].dataset, "/chaos") == 0) {
        r->n = 1;
        snprintf(r->why, sizeof r->why, "one row per member");
        return;
    }
    long nstop = (long)floor((sc->t_end - sc->t_start) / sc->chaos_tau * (1 + 1e-12));
    double t_last = sc->t_start + sc->chaos_tau * (double)nstop;
    int end_row = nstop == 0 || sc->t_end > t_last * (1 + 1e-14) + 1e-14;
    r->n = (double)nstop + end_row;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/chaos.tau = %ld rescalings%s", nstop,
             end_row ? " and the end" : "");
}

/* (t, <Y>) at every rescaling and the end, for MEGNO. */
static void estimate_held(const struct cl_plan *P, int a, const struct cl_scene *sc, struct cl_estimate *r)
{
    (void)P, (void)a;
    double nstop = floor((sc->t_end - sc->t_start) / sc->chaos_tau * (1 + 1e-12));
    r->n = sc->chaos_mask & CL_CHAOS_MEGNO ? nstop + 1 : 0;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/chaos.tau = %.6g rescalings", nstop);
    r->name = "MEGNO history in memory";
    r->ncol = 2;
}

static const struct cl_column_doc columns_doc[] = {
    {"/chaos", "megno", "1", "MEGNO <Y>(T), the time average of Y(t) = (2/t) int_0^t s (v_1'.v_1)/|v_1|^2 ds"},
    {"/chaos", "megno_lambda", "1/s", "2 x the least-squares slope of <Y> against t at the chaos.tau times in [T/2, T] "
                                      "(about lambda_1 on a chaotic orbit)"},
    {"/chaos", "fli", "1", "FLI: the largest max_i log10 |v_i| over the chaos.tau times and T"},
    {"/chaos", "sali", "1", "SALI: min(|u_1 + u_2|, |u_1 - u_2|) at T, u_i = v_i/|v_i|"},
    {"/chaos", "gali_K", "1", "GALI_k at T (k = chaos.vectors): |u_1 ^ ... ^ u_k|, the product of the |R_ii| of the QR "
                              "of [u_1 ... u_k]"},
    {"/chaos_series", "t", "s", "chaos.series = on: a rescaling time (every chaos.tau) or T"},
    {"/chaos_series", "megno", "1", "<Y>(t)"},
    {"/chaos_series", "fli", "1", "the FLI's running maximum up to t"},
    {"/chaos_series", "sali", "1", "SALI at t"},
    {"/chaos_series", "gali_K", "1", "GALI_k at t"},
    {NULL, NULL, NULL, NULL},
};

static const struct cl_doc_row outputs_doc[] = {
    {"/chaos", "megno, megno_lambda, fli, sali, gali_k per member; /chaos_series: at every chaos.tau"},
    {NULL, NULL},
};

static const struct cl_figure figures[] = {
    {"/chaos", "chaos.gp", "chaos", CL_FIG_SWEEP, "MEGNO, FLI, SALI, GALI vs swept value"},
    {"/chaos_series", "chaos.gp", "chaos", CL_FIG_ONE_RUN, "MEGNO, FLI, SALI, GALI against time"},
    {"/chaos", "chaos_map.gp", "chaos_map", CL_FIG_GRID2, "a chaos indicator over the plane of two swept keys"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_chaos = {
    .name = "chaos",
    .doc = "/chaos, /chaos_series: MEGNO, FLI, SALI, GALI_k from the tangent system (chaos.indicators)",
    .wanted = wanted,
    .traits = CL_AN_RESULT | CL_AN_NO_TRAJECTORY | CL_AN_TANGENT,
    .key = "chaos.indicators",
    .noun = "a chaos-indicator analysis",
    .check = check,
    .plan = plan,
    .begin = begin,
    .next_stop = next_stop,
    .at_stop = at_stop,
    .end = end,
    .collect = collect,
    .finish = finish,
    .estimate_rows = estimate_rows,
    .estimate_held = estimate_held,
    .report = report,
    .list_doc = "chaos.indicators = megno, fli, sali, gali (any of them): MEGNO <Y> and its slope,\n"
                "FLI, SALI, GALI_k from chaos.vectors deviation vectors rescaled every chaos.tau",
    .outputs_doc = outputs_doc,
    .columns_doc = columns_doc,
    .figures = figures,
    .exact_points = "rescalings",
    .without_work = "chaos indicators",
};
