/* analysis/lyapunov.c - Lyapunov exponents: the tangent vectors (or the thesis's second
 * trajectory) are integrated with the state (model.c), re-orthonormalised every lyapunov.tau
 * at exact stops (lyapunov.c: QR, accumulated log R_ii), and the exponents with their error
 * estimates are written to /lyapunov, their running estimates to /lyapunov_history. */
#include "analysis/analysis.h"
#include "analysis/lyapunov_qr.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- its keys: called by the scene's checks (scene/checks.c) with every analysis's, in registry order ---- */

static int check_lyap_blocks(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->lyapunov_blocks > 1000) {
        snprintf(what, wl, "%ld is too large (expected 2 .. 1000)", sc->lyapunov_blocks);
        return -1;
    }
    return 0;
}

/* lyapunov.tau, first: the number of re-orthonormalisations stays countable. */
static int check_lyap_count(struct cl_scene *sc, char *what, size_t wl)
{
    double nren = (sc->t_end - sc->t_start) / sc->lyapunov_tau;
    if (sc->lyapunov_exponents > 0 && nren > 1e9) {
        snprintf(what, wl, "%g gives %.3g re-orthonormalisations (expected at most 1e9: a larger tau)", sc->lyapunov_tau, nren);
        return -1;
    }
    return 0;
}

static int check_lyap_exponents(struct cl_scene *sc, char *what, size_t wl)
{
    const struct cl_system *sys = sc->sys;
    int twin = strcmp(sc->lyapunov_method, "two_trajectory") == 0;
    if (sc->lyapunov_exponents <= 0) {
        return 0;
    }
    if (sc->lyapunov_exponents > sys->dim) {
        snprintf(what, wl, "%ld exceeds the state dimension (expected 1 .. %d)", sc->lyapunov_exponents, sys->dim);
        return -1;
    }
    if (twin && sc->lyapunov_exponents != 1) {
        snprintf(what, wl, "two_trajectory gives only the maximal exponent (expected lyapunov.exponents = 1)");
        return -1;
    }
    if (!twin && !sys->jac) {
        snprintf(what, wl, "system %s has no Jacobian for the tangent method (expected lyapunov.method = two_trajectory)",
                 sys->name);
        return -1;
    }
    return 0;
}

/* lyapunov.tau, then: at least one interval fits in the counted time. */
static int check_lyap_tau(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->lyapunov_exponents > 0 && sc->lyapunov_tau > sc->t_end - sc->t_start - sc->transient) {
        snprintf(what, wl, "%g is longer than the counted time %g (expected tau <= time.end - time.start - time.transient)",
                 sc->lyapunov_tau, sc->t_end - sc->t_start - sc->transient);
        return -1;
    }
    return 0;
}

static enum cl_status check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    static const struct {
        const char *key;
        int (*check)(struct cl_scene *sc, char *what, size_t wl);
    } rows[] = {
        {"lyapunov.blocks", check_lyap_blocks},
        {"lyapunov.tau", check_lyap_count},
        {"lyapunov.exponents", check_lyap_exponents},
        {"lyapunov.tau", check_lyap_tau},
    };
    char what[768];
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        if (rows[i].check(sc, what, sizeof what) != 0) {
            return cl_scene_refuse(sc, rd, rows[i].key, what, e);
        }
    }
    return CL_OK;
}

static int wanted(const struct cl_scene *sc)
{
    return sc->lyapunov_exponents > 0;
}

enum { LYAP, HIST };                      /* its tables */
enum { S_T_STOPPED = 2 * CL_MAX_DIM, S_TIME, S_TRACE, S_TRACE_ERR }; /* member scalars after lambda[k], error[k] */
_Static_assert(S_TRACE_ERR < CL_MEMBER_SCALARS, "the Lyapunov analysis's member numbers fit mb->scalars[a]");

static enum cl_status plan(struct cl_plan *P, int a, struct cl_error *e)
{
    (void)e;
    static const char *lam[] = {"lambda_1", "lambda_2", "lambda_3", "lambda_4", "lambda_5", "lambda_6", "lambda_7", "lambda_8"};
    static const char *err[] = {"error_1", "error_2", "error_3", "error_4", "error_5", "error_6", "error_7", "error_8"};
    const struct cl_scene *sc = P->sc;
    struct cl_table_spec *t = P->tab[a];
    P->ntab[a] = 2;
    t[LYAP].dataset = "/lyapunov";
    t[LYAP].doc = "Lyapunov exponents lambda_1..k in QR order (largest first in the limit; finite-time estimates of "
                  "nearly equal exponents may swap) and their error estimates, one row per run or sweep member";
    t[LYAP].block = 256;
    t[HIST].dataset = sc->lyapunov_history ? "/lyapunov_history" : NULL;
    t[HIST].doc = "running estimates lambda_i(t) = (1/(t - t0)) sum log R_ii at the re-orthonormalisations";
    t[HIST].block = 1024;
    for (int j = LYAP; j <= HIST; j++) {
        t[j].member_rows = 1;
        cl_plan_swept_cols(P, &t[j]);
    }
    cl_plan_table_col(&t[HIST], sc->sys->time_name, P->time_unit);
    for (int i = 0; i < sc->lyapunov_exponents; i++) {
        cl_plan_table_col(&t[LYAP], lam[i], "1/s");
        cl_plan_table_col(&t[HIST], lam[i], "1/s");
    }
    for (int i = 0; i < sc->lyapunov_exponents; i++) {
        cl_plan_table_col(&t[LYAP], err[i], "1/s");
    }
    t[LYAP].value_col = P->swept; /* the exponents with their errors after them, as verify compares them */
    t[LYAP].nvalue = (int)sc->lyapunov_exponents;
    P->exact_stops = 1; /* re-orthonormalisation needs the exact state at its times */
    return CL_OK;
}

struct lyap_run {
    struct cl_lyap *ly;
    long jren, nren;  /* next re-orthonormalisation (index), their number */
    long check_every; /* check lyapunov.target_error every so many */
    /* The trace of J along the orbit, sampled at the re-orthonormalisations (the exponents' sum is its mean,
     * (1/T) int tr J dt, by Liouville's formula): over the counted intervals, */
    double tr_prev;     /* 1/s, at the previous stop (at time.start before the first) */
    double tr_min, tr_max; /* 1/s, the smallest and largest sample (from the counted intervals' starts) */
    double tr_int;      /* 1, int tr J dt by the trapezoid rule with step tau */
    double tr_span;     /* s, the time those intervals cover */
    double pair_fine, pair_coarse; /* 1, the same over complete pairs of intervals with step tau and 2 tau
                                      (their difference / 3: the trapezoid's error, Richardson) */
    double pair_tr, pair_int, pair_t; /* an open pair: trace at its start, its first interval's part, its start */
    int pair_open;      /* 1: one interval of a pair is in pair_int */
    int tr_any;         /* 1: some interval was counted */
};

static enum cl_status begin(struct cl_member_run *c, int a, struct cl_error *e)
{
    const struct cl_scene *sc = c->sc;
    struct lyap_run *L = calloc(1, sizeof *L);
    c->mb->scalars[a][S_T_STOPPED] = NAN;
    if (!L) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    c->state[a] = L;
    /* the tangent system V' = J V (or the thesis's second trajectory) only for this analysis */
    int twin = strcmp(sc->lyapunov_method, "two_trajectory") == 0;
    if (twin) {
        cl_model_twin_init(&c->m);
    } else if (cl_model_tangent_init(&c->m, (int)sc->lyapunov_exponents) != 0) {
        return cl_error_set(e, CL_ERR_SCENE, "system %s has no Jacobian for the tangent method", sc->sys->name);
    }
    if (!(L->ly = cl_lyap_create(sc->sys->dim, (int)sc->lyapunov_exponents, c->m.twin, sc->lyapunov_delta0, (int)sc->lyapunov_blocks, e))) {
        return e->code;
    }
    if (cl_lyap_init(L->ly, c->y, strcmp(sc->lyapunov_basis, "random") == 0, (unsigned long)sc->lyapunov_seed) != 0) {
        return cl_error_set(e, CL_ERR_SOLVER, "cannot build the initial tangent basis");
    }
    L->jren = 1;
    L->tr_prev = cl_model_trace(c->t, c->y, &c->m);
    L->nren = (long)floor((sc->t_end - sc->t_start) / sc->lyapunov_tau * (1 + 1e-12));
    L->check_every = L->nren / 100 + 1;
    return CL_OK;
}

static double next_stop(const struct cl_member_run *c, int a)
{
    const struct lyap_run *L = c->state[a];
    return L->jren <= L->nren ? c->sc->t_start + c->sc->lyapunov_tau * (double)L->jren : INFINITY;
}

/* Fold the counted interval [tprev, t] into the trace's integrals (tr: the trace at t). */
static void trace_add(struct lyap_run *L, double tprev, double t, double tr)
{
    double part = (t - tprev) * (L->tr_prev + tr) / 2;
    if (!L->tr_any) {
        L->tr_min = L->tr_max = L->tr_prev;
        L->tr_any = 1;
    }
    L->tr_min = fmin(L->tr_min, tr);
    L->tr_max = fmax(L->tr_max, tr);
    L->tr_int += part;
    L->tr_span += t - tprev;
    if (!L->pair_open) {
        L->pair_tr = L->tr_prev;
        L->pair_int = part;
        L->pair_t = tprev;
    } else {
        L->pair_fine += L->pair_int + part;
        L->pair_coarse += (t - L->pair_t) * (L->pair_tr + tr) / 2;
    }
    L->pair_open = !L->pair_open;
}

static enum cl_status at_stop(struct cl_member_run *c, int a, int *reset, int *halt, struct cl_error *e)
{
    const struct cl_scene *sc = c->sc;
    struct lyap_run *L = c->state[a];
    cl_run_note_energy(c, c->y); /* an exact stop on the true trajectory: check the energy */
    double tprev = sc->t_start + sc->lyapunov_tau * (double)(L->jren - 1);
    int counting = tprev >= c->t_tr - 1e-12 * (1 + fabs(c->t_tr));
    double tr = cl_model_trace(c->t, c->y, &c->m);
    if (counting) {
        trace_add(L, tprev, c->t, tr);
    }
    L->tr_prev = tr;
    int rc = cl_lyap_renormalize(L->ly, tprev, c->t, c->y, counting);
    if (rc != 0) {
        return cl_error_set(e, rc == -2 ? CL_ERR_NOMEM : CL_ERR_SOLVER,
                            "re-orthonormalisation at t = %.17g failed: the tangent vectors degenerated", c->t);
    }
    *reset = 1;
    L->jren++;
    if (counting && sc->lyapunov_target_error > 0 && L->jren % L->check_every == 0 && cl_lyap_count(L->ly) >= 2 * sc->lyapunov_blocks) {
        double lam[CL_MAX_DIM], err[CL_MAX_DIM];
        cl_lyap_estimate(L->ly, lam, err);
        if (err[0] <= sc->lyapunov_target_error) {
            *halt = 1;
            c->mb->scalars[a][S_T_STOPPED] = c->t;
        }
    }
    return CL_OK;
}

/* /lyapunov and the history (every counted re-orthonormalisation, or when there are more than
 * 20000 a log-spaced subset of fewer than 2000: rows_history below counts them). */
/* The mean trace of J over the counted intervals and its error: 0 when the trace is constant (every sample
 * equal to 1e-13 relative: the mean is exact), else the trapezoid's error estimated from step 2 tau. */
static void trace_mean(const struct lyap_run *L, double *mean, double *err)
{
    *mean = *err = NAN;
    if (!L->tr_any || !(L->tr_span > 0)) {
        return;
    }
    *mean = L->tr_int / L->tr_span;
    if (L->tr_max - L->tr_min <= 1e-13 * fmax(1.0, fabs(*mean))) {
        *mean = (L->tr_max + L->tr_min) / 2;
        *err = 0.0;
        return;
    }
    *err = fmax(fabs(L->pair_fine - L->pair_coarse) / 3 / L->tr_span, 1e-16 * fabs(*mean));
}

static enum cl_status rows(struct cl_member_run *c, int a, struct cl_lyap *ly, struct cl_error *e)
{
    struct cl_member *mb = c->mb;
    int k = (int)c->sc->lyapunov_exponents, off = c->off;
    double row[CL_COLS_MAX], lam[CL_MAX_DIM], *lambda = mb->scalars[a], *lerr = mb->scalars[a] + CL_MAX_DIM;
    enum cl_status st = CL_OK;
    cl_lyap_estimate(ly, lambda, lerr);
    mb->scalars[a][S_TIME] = cl_lyap_counted_time(ly);
    cl_member_lead(mb, row);
    for (int i = 0; i < k; i++) {
        row[off + i] = lambda[i];
        row[off + k + i] = lerr[i];
    }
    if ((st = cl_rows_push(&mb->rows[a][LYAP], row, e)) != CL_OK) {
        return st;
    }
    long n = cl_lyap_count(ly);
    double next = -INFINITY, t0 = n ? cl_lyap_history(ly, 0, lam) : 0, t1 = n ? cl_lyap_history(ly, n - 1, lam) : 0;
    double factor = n > 20000 && t0 > 0 ? pow(t1 / t0, 1.0 / 2000.0) : 0.0;
    for (long j = 0; c->sc->lyapunov_history && j < n && st == CL_OK; j++) {
        double t = cl_lyap_history(ly, j, lam);
        if (factor > 0.0 && t < next && j != n - 1) {
            continue;
        }
        next = t * factor;
        row[off] = t;
        memcpy(row + off + 1, lam, (size_t)k * sizeof *lam);
        st = cl_rows_push(&mb->rows[a][HIST], row, e);
    }
    return st;
}

static enum cl_status end(struct cl_member_run *c, int a, enum cl_status st, struct cl_error *e)
{
    struct lyap_run *L = c->state[a];
    if (L && L->ly && st == CL_OK) {
        trace_mean(L, &c->mb->scalars[a][S_TRACE], &c->mb->scalars[a][S_TRACE_ERR]);
        st = rows(c, a, L->ly, e);
    }
    if (L) {
        cl_lyap_free(L->ly);
        free(L);
    }
    c->state[a] = NULL;
    return st;
}

/* Its numbers over the members (C->sum[a]): the lead member's exponents and errors, counted time
 * and stop (member 0's unless it failed), and lambda_1's range with the member of its largest. */
enum { R_LAMBDA, R_ERR = R_LAMBDA + CL_MAX_DIM, R_TIME = R_ERR + CL_MAX_DIM, R_STOPPED, R_MIN, R_MAX, R_ARGMAX, R_TRACE,
       R_TRACE_ERR };
_Static_assert(R_TRACE_ERR < CL_COLLECT_SCALARS, "the Lyapunov analysis's numbers fit C->sum[a]");

static enum cl_status collect(struct cl_collect *C, int a, int i, struct cl_member *mb, struct cl_error *e)
{
    (void)e;
    double *r = C->sum[a];
    const double *s = mb->scalars[a];
    if (i == C->lead || s[0] > r[R_MAX]) {
        r[R_MAX] = s[0];
        r[R_ARGMAX] = i;
    }
    if (i == C->lead || s[0] < r[R_MIN]) {
        r[R_MIN] = s[0];
    }
    if (i == C->lead) {
        memcpy(r + R_LAMBDA, s, CL_MAX_DIM * sizeof *r);
        memcpy(r + R_ERR, s + CL_MAX_DIM, CL_MAX_DIM * sizeof *r);
        r[R_TIME] = s[S_TIME];
        r[R_STOPPED] = s[S_T_STOPPED];
        r[R_TRACE] = s[S_TRACE];
        r[R_TRACE_ERR] = s[S_TRACE_ERR];
    }
    return CL_OK;
}

static enum cl_status finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    if (cl_h5_attr_string(h, "/lyapunov", "method", sc->lyapunov_method, e) != CL_OK ||
        cl_h5_attr_double(h, "/lyapunov", "tau", sc->lyapunov_tau, e) != CL_OK ||
        cl_h5_attr_string(h, "/lyapunov", "basis", sc->lyapunov_basis, e) != CL_OK ||
        cl_h5_attr_long(h, "/lyapunov", "seed", sc->lyapunov_seed, e) != CL_OK ||
        cl_h5_attr_double(h, "/lyapunov", "delta0", strcmp(sc->lyapunov_method, "two_trajectory") == 0 ? sc->lyapunov_delta0 : NAN, e) != CL_OK ||
        cl_h5_attr_double(h, "/lyapunov", "transient", sc->transient, e) != CL_OK ||
        cl_h5_attr_double(h, "/lyapunov", "counted_time_member0", C->sum[a][R_TIME], e) != CL_OK ||
        cl_h5_attr_string(h, "/lyapunov", "error_estimate",
                          "max of (a) the standard error of the mean of lyapunov.blocks equal-time block exponents "
                          "(lambda(T) is their mean) and (b) |lambda(T) - lambda(T/2)|, which shows the slow "
                          "ln T / T convergence that block fluctuations miss", e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

/* The significant digits of v that its error err leaves meaningful: down to err's leading digit
 * (at least 2, at most 17). */
static int sig_digits(double v, double err)
{
    if (!(err > 0) || !isfinite(err) || v == 0) {
        return 2;
    }
    double d = floor(log10(fabs(v))) - floor(log10(err)) + 1;
    return d < 2 ? 2 : d > 17 ? 17 : (int)d;
}

/* The summary's line of the exponents' sum against the mean trace of J (Liouville: equal up to the integration's
 * error). Both with the digits that resolve their combined error sqrt(difference^2 + the trace's own error^2)
 * (0 for a constant trace), with round-off's 1e-15 of max |lambda_i| as its floor. */
static void report_sum(struct cl_report *rep, double sum, double amax, double tr, double tr_err)
{
    cl_report_set(rep, "lyap_sum", sum);
    cl_report_set(rep, "trace_mean", tr);
    cl_report_set(rep, "trace_error", tr_err);
    if (isnan(tr)) {
        cl_report_line(rep, "", "sum = %+.3e 1/s (the mean trace of J)", sum);
        return;
    }
    double diff = fabs(sum - tr), comb = fmax(sqrt(diff * diff + tr_err * tr_err), 1e-15 * amax);
    int d = sig_digits(fabs(sum) > fabs(tr) ? sum : tr, comb);
    char trs[64], how[96];
    snprintf(trs, sizeof trs, tr == 0 ? "0" : "%+.*e", d - 1, tr);
    if (tr_err == 0) {
        snprintf(how, sizeof how, "constant");
    } else {
        snprintf(how, sizeof how, "its mean along the orbit, +- %.1e (trapezoid over tau)", tr_err);
    }
    cl_report_line(rep, "", "sum = %+.*e 1/s against the trace of J, %s: %s 1/s; difference %.1e", d - 1, sum, how, trs,
                   diff);
}

static void report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    const struct cl_scene *sc = C->P->sc;
    const double *r = C->sum[a];
    char text[sizeof rep->line[0].text], name[24], who[sizeof rep->line[0].text / 2];
    size_t n = 0;
    cl_report_member(C, who, sizeof who);
    if (C->lead < 0) {
        cl_report_line(rep, "lyapunov", "%s, tau = %g s, %s basis%s", sc->lyapunov_method, sc->lyapunov_tau,
                       sc->lyapunov_basis, who);
        return;
    }
    cl_report_line(rep, "lyapunov", "%s, tau = %g s, %s basis%s, counted %.6g s%s:", sc->lyapunov_method, sc->lyapunov_tau,
                   sc->lyapunov_basis, who, r[R_TIME], isnan(r[R_STOPPED]) ? "" : " (stopped early: target error reached)");
    double sum = 0, amax = 0;
    text[0] = '\0';
    for (int i = 0; i < sc->lyapunov_exponents && n < sizeof text; i++) {
        n += (size_t)snprintf(text + n, sizeof text - n, "%slambda_%d = %+.6f +- %.1e", i ? ", " : "", i + 1,
                              r[R_LAMBDA + i], r[R_ERR + i]);
        sum += r[R_LAMBDA + i];
        amax = fmax(amax, fabs(r[R_LAMBDA + i]));
        snprintf(name, sizeof name, "lambda_%d", i + 1);
        cl_report_set(rep, name, r[R_LAMBDA + i]);
        snprintf(name, sizeof name, "lambda_err_%d", i + 1);
        cl_report_set(rep, name, r[R_ERR + i]);
    }
    cl_report_line(rep, "", "%s 1/s", text);
    if (sc->lyapunov_exponents == sc->sys->dim) {
        report_sum(rep, sum, amax, r[R_TRACE], r[R_TRACE_ERR]);
    }
    if (sc->sweep_n) {
        char at[CL_SWEEP_KEYS_MAX * 130];
        double v[CL_SWEEP_KEYS_MAX];
        size_t m = 0;
        at[0] = '\0';
        cl_scene_member_values(sc, (int)r[R_ARGMAX], v);
        for (int k = 0; k < sc->sweep_nkeys && m < sizeof at; k++) {
            m += (size_t)snprintf(at + m, sizeof at - m, "%s%s = %.6g", k ? ", " : "", sc->sweep_keys[k], v[k]);
        }
        cl_report_line(rep, "", "lambda_1 over the %d members: %+.6f .. %+.6f 1/s (largest at %s); see /lyapunov",
                       C->r->members, r[R_MIN], r[R_MAX], at);
    }
    cl_report_set(rep, "lyap_time", r[R_TIME]);
    cl_report_set(rep, "t_stopped", r[R_STOPPED]);
    cl_report_set(rep, "lyap1_min", r[R_MIN]);
    cl_report_set(rep, "lyap1_max", r[R_MAX]);
    cl_report_set(rep, "lyap1_argmax", r[R_ARGMAX]);
}

/* Re-orthonormalisations counted (analysis/lyapunov.c: every tau, those starting after the
 * transient): jren = *first .. nren, at t = time.start + tau jren. */
static double lyap_counted(const struct cl_scene *sc, long *first)
{
    long nren = (long)floor((sc->t_end - sc->t_start) / sc->lyapunov_tau * (1 + 1e-12));
    double t_tr = sc->t_start + sc->transient, eps = 1e-12 * (1 + fabs(t_tr));
    long j = 1;
    if (sc->transient > 0) { /* the first j with tprev = t_start + tau (j - 1) >= t_tr - eps */
        double g = floor((t_tr - eps - sc->t_start) / sc->lyapunov_tau);
        j = g < 0 ? 1 : g > (double)nren ? nren + 1 : (long)g + 1;
        while (j > 1 && sc->t_start + sc->lyapunov_tau * (double)(j - 2) >= t_tr - eps) {
            j--;
        }
        while (j <= nren && sc->t_start + sc->lyapunov_tau * (double)(j - 1) < t_tr - eps) {
            j++;
        }
    }
    if (first) {
        *first = j;
    }
    return (double)(nren - j + 1);
}

/* The history keeps every counted one, or when there are more than 20000, a log-spaced subset
 * (analysis/lyapunov.c rows()): the first, then each at or after factor x the last kept
 * (factor^2000 = t_last/t_first), and the last. Found here by jumping from kept to kept: at
 * most 2002 steps. */
static void rows_history(const struct cl_scene *sc, struct cl_estimate *r)
{
    long j0;
    double n = lyap_counted(sc, &j0);
#define HIST_T(m) (sc->t_start + sc->lyapunov_tau * (double)(j0 + (m)))
    double t0 = n > 0 ? HIST_T(0) : 0, t1 = n > 0 ? HIST_T((long)n - 1) : 0;
    double factor = n > 20000 && t0 > 0 ? pow(t1 / t0, 1.0 / 2000.0) : 0.0;
    r->n = n;
    if (factor > 0.0) {
        long m = 0, last = (long)n - 1, kept = 1;
        while (m < last) {
            double next = HIST_T(m) * factor;
            double g = ceil((next - sc->t_start) / sc->lyapunov_tau) - (double)j0;
            long k = g < (double)(m + 1) ? m + 1 : g > (double)last ? last : (long)g;
            while (k > m + 1 && HIST_T(k - 1) >= next) {
                k--;
            }
            while (k < last && HIST_T(k) < next) {
                k++;
            }
            m = k;
            kept++;
        }
        r->n = (double)kept;
    }
#undef HIST_T
    r->kind = sc->lyapunov_target_error > 0 ? CL_COST_AT_MOST : CL_COST_EXACT;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/lyapunov.tau = %.6g re-orthonormalisations%s%s", n,
             r->n < n ? ", log-spaced" : "", sc->lyapunov_target_error > 0 ? " (fewer when lyapunov.target_error stops it)" : "");
}

/* /lyapunov one row per member, /lyapunov_history one per counted re-orthonormalisation. */
static void estimate_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                          struct cl_estimate *r)
{
    (void)member;
    const char *ds = P->tab[a][j].dataset;
    if (!ds) { /* lyapunov.history = off: no history rows */
        r->kind = CL_COST_UNKNOWN;
        snprintf(r->why, sizeof r->why, "lyapunov.history = off: no history rows");
    } else if (strcmp(ds, "/lyapunov") == 0) {
        r->n = 1;
        snprintf(r->why, sizeof r->why, "one row per member");
    } else {
        rows_history(msc, r);
    }
}

/* The time and the k sums at every counted re-orthonormalisation (lyapunov_qr.c). */
static void estimate_held(const struct cl_plan *P, int a, const struct cl_scene *sc, struct cl_estimate *r)
{
    (void)a;
    r->n = lyap_counted(sc, NULL);
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/lyapunov.tau = %.6g re-orthonormalisations", r->n);
    r->name = "Lyapunov history in memory";
    r->ncol = 1 + (int)P->sc->lyapunov_exponents;
}

static const struct cl_column_doc columns_doc[] = {
    {"/lyapunov", "lambda_I", "1/s", "exponent i, i = 1 .. lyapunov.exponents, in QR order (largest first in the "
                                     "limit), over the counted time"},
    {"/lyapunov", "error_I", "1/s", "its error estimate: the larger of the standard error of lyapunov.blocks block "
                                    "means and |lambda_i(T) - lambda_i(T/2)|"},
    {"/lyapunov_history", "t", "s", "the time of a counted re-orthonormalisation (all of them, or when there are more "
                                    "than 20000 a log-spaced subset)"},
    {"/lyapunov_history", "lambda_I", "1/s", "the running estimate (1/(t - t0)) sum log R_ii at t"},
    {NULL, NULL, NULL, NULL},
};

static const struct cl_doc_row outputs_doc[] = {
    {"/lyapunov", "lambda_1..k and error_1..k per member; /lyapunov_history: running estimates"},
    {NULL, NULL},
};

static const struct cl_figure figures[] = {
    {"/lyapunov", "lyapunov.gp", "lyapunov", CL_FIG_SWEEP, "lambda_1 vs swept value"},
    {"/lyapunov", "lyapunov_spectrum.gp", "spectrum", CL_FIG_SWEEP | CL_FIG_SPECTRUM, "all exponents vs swept value"},
    {"/lyapunov_history", "lyapunov_convergence.gp", "convergence", 0, "lambda_i(t) (sweep: last member)"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_lyapunov = {
    .name = "lyapunov",
    .doc = "/lyapunov, /lyapunov_history: Lyapunov exponents from the tangent system (or two trajectories)",
    .wanted = wanted,
    .traits = CL_AN_RESULT | CL_AN_NO_TRAJECTORY | CL_AN_TANGENT,
    .key = "lyapunov.exponents",
    .noun = "a Lyapunov analysis",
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
    .list_doc = "lyapunov.exponents = k (tangent-linear system, QR every lyapunov.tau) or\n"
                "lyapunov.method = two_trajectory (the thesis's method): exponents with errors",
    .outputs_doc = outputs_doc,
    .columns_doc = columns_doc,
    .figures = figures,
    .exact_points = "re-orthonormalisations",
    .without_work = "a Lyapunov analysis",
};
