/* analysis/verify.c - verification (verify.on): every member is integrated a second time,
 * independently, before its own run: another engine and a 100x tighter tolerance (its
 * check_verify chooses and records them), the same output times, surfaces and analyses. The run
 * is then compared with that reference as it goes:
 *   /verify            at every output time: max |x - x_ref| over the state, |E - E_ref|
 *   /verify_crossings  every crossing of /section and /bifurcation against the reference's
 *                      crossing nearest in time (cl_surface_match): |t - t_ref|, max |x - x_ref|
 *   /verify_lyapunov   each exponent against the reference's, in units of their combined error
 * The trust horizon is the first output time where max |x - x_ref| exceeds verify.threshold (with
 * verify.relative, times the state's scale max(1, max |x_ref|)): on a
 * chaotic orbit the run's own error grows like exp(lambda_1 t), and past the horizon its state is
 * a shadow, not the orbit of its initial condition (the reference's error, ~100x smaller, is the
 * floor of what the comparison can see). */
#include "analysis/analysis.h"
#include "engine/methods.h"
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- its keys: called by the scene's checks (scene/checks.c) with every analysis's, in registry order ---- */

/* verify.method: the reference of a verification, resolved from auto, and its tolerances, 100x
 * tighter than the run's (fixed steps: 1e-13), never below 1e-14 (towards round-off the reference
 * stops improving). auto: the most accurate method that is not the run's own, vern98 (Verner 9(8),
 * ARKODE; on the thesis orbit gamma(0) = 1.4 at 1e-12 it is 6e-10 from a 1e-14 run, GSL's rk8pd
 * 6e-9); for a vern98 run GSL's rk8pd (another library), or dop853 when the scene has crossings
 * (GSL finds them by step-end sign changes and misses pairs inside a step). An implicit run
 * (cvode_bdf) is verified by cvode_bdf at the tighter tolerance: where a problem is stiff, an
 * explicit reference's steps are held to its stability region (|h lambda| <= ~4, Hairer-Wanner II,
 * sec. IV.2), and stiff Van der Pol (mu = 1000) cost vern98 ~10^4x the BDF run's time; BDF's error
 * is set by the tolerance, so 100x tighter is still ~100x more accurate. */
static int implicit(const struct cl_method *m)
{
    return cl_method_can(m, CL_CAP_JACOBIAN); /* Newton iteration: the implicit methods */
}
static int check_verify(struct cl_scene *sc, char *what, size_t wl)
{
    if (!sc->verify) {
        sc->verify_meth = NULL;
        return 0;
    }
    int crossings = sc->has_section || sc->has_bifurcation;
    const char *name = strcmp(sc->verify_method, "auto") != 0 ? sc->verify_method
                       : implicit(sc->meth) ? "cvode_bdf"
                       : strcmp(sc->meth->name, "vern98") != 0 ? "vern98"
                       : crossings ? "dop853" : "gsl_rk8pd";
    const struct cl_method *vm = cl_registry_method(name);
    if (!vm) {
        snprintf(what, wl, "unknown method '%s' (expected auto or one of %s)", sc->verify_method,
                 cl_registry_method_list());
        return -1;
    }
    if (vm == sc->meth && !implicit(vm)) { /* an implicit run: its own method at a tighter tolerance */
        snprintf(what, wl, "%s is integrator.method: the reference must be integrated independently (expected auto "
                 "or another method)", vm->name);
        return -1;
    }
    if (!cl_method_can(vm, CL_CAP_ADAPTIVE) || cl_method_can(vm, CL_CAP_SYMPLECTIC)) {
        snprintf(what, wl, "%s has no error control, and the reference is integrated to a tolerance (expected an "
                 "adaptive method)", vm->name);
        return -1;
    }
    if (crossings && !cl_method_can(vm, CL_CAP_CROSSINGS)) {
        snprintf(what, wl, "%s cannot find crossings, which the scene's section or bifurcation needs (expected "
                 "auto or a method that finds crossings)", vm->name);
        return -1;
    }
    sc->verify_meth = vm;
    char t[32];
    /* to three digits: 1e-10 / 100 is 9.9999999999999998e-13 in binary, the intent is 1e-12 */
    snprintf(t, sizeof t, "%.3g", sc->dt > 0.0 ? 1e-13 : fmax(sc->rtol / 100.0, 1e-14));
    sc->verify_rtol = strtod(t, NULL);
    snprintf(t, sizeof t, "%.3g", sc->dt > 0.0 ? 1e-13 : fmax(sc->atol / 100.0, 1e-14));
    sc->verify_atol = strtod(t, NULL);
    return 0;
}

static enum cl_status check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    char what[768];
    return check_verify(sc, what, sizeof what) != 0 ? cl_scene_refuse(sc, rd, "verify.method", what, e) : CL_OK;
}

enum { VER, VCROSS, VLYAP, VSAMP };  /* tables; VSAMP: the reference's samples (internal) */
/* member scalars */
enum { S_HORIZON, S_MAX_X, S_MAX_E, S_END_X, S_MATCHED, S_UNMATCHED, S_CROSS_DT, S_CROSS_DX, S_CROSS_HORIZON,
       S_SIGMA, S_REF_FAILED, S_REF_STEPS, S_REF_RHS, S_REF_WALL, S_SCALE, S_SCALE_I, S_N };
_Static_assert(S_N <= CL_MEMBER_SCALARS, "verify's member numbers fit mb->scalars[a]");

/* Its numbers over the members (C->sum[a]), for the summary and the attributes. */
enum { V_HORIZON, V_PAST, V_MAX_X, V_MAX_E, V_END_X, V_MATCHED, V_UNMATCHED, V_CROSS_DT, V_CROSS_DX,
       V_CROSS_HORIZON, V_SIGMA, V_REF_STEPS, V_REF_RHS, V_REF_WALL, V_REF_FAILED, V_SCALE, V_SCALE_I, V_LREF,
       V_LREF_ERR = V_LREF + CL_MAX_DIM, V_N = V_LREF_ERR + CL_MAX_DIM };
_Static_assert(V_N <= CL_COLLECT_SCALARS, "verify's numbers fit C->sum[a]");

static int wanted(const struct cl_scene *sc)
{
    return sc->verify;
}

static enum cl_status plan(struct cl_plan *P, int a, struct cl_error *e)
{
    (void)e;
    const struct cl_scene *sc = P->sc;
    const struct cl_system *s = sc->sys;
    struct cl_table_spec *t = P->tab[a];
    P->ntab[a] = 4;
    t[VER].dataset = "/verify";
    t[VER].doc = P->has_energy ? "the run against its reference (attribute reference_method) at every output time: "
                                 "max |x - x_ref| over the state, |E - E_ref|"
                               : "the run against its reference (attribute reference_method) at every output time: "
                                 "max |x - x_ref| over the state";
    t[VER].block = 1024;
    t[VER].member_rows = 1;
    cl_plan_swept_cols(P, &t[VER]);
    cl_plan_table_col(&t[VER], s->time_name, P->time_unit);
    cl_plan_table_col(&t[VER], "state_difference", "state units");
    if (P->has_energy) {
        cl_plan_table_col(&t[VER], "energy_difference", cl_system_energy_unit(s));
    }
    /* crossings: only where the scene has them */
    int crossings = sc->has_section || sc->has_strobe || sc->has_bifurcation;
    t[VCROSS].dataset = crossings ? "/verify_crossings" : NULL;
    t[VCROSS].doc = "crossings of the run up to the trust horizon, matched in time with the reference's (source 1: "
                    "/section, 2: /bifurcation): t, t_ref, |t - t_ref|, max |x - x_ref| over the recorded coordinates (a "
                    "bifurcation.record without t: paired in order, t and t_ref are the point's index)";
    t[VCROSS].block = 1024;
    t[VCROSS].member_rows = 1;
    cl_plan_swept_cols(P, &t[VCROSS]);
    cl_plan_table_col(&t[VCROSS], "source", "1");
    cl_plan_table_col(&t[VCROSS], s->time_name, P->time_unit);
    cl_plan_table_col(&t[VCROSS], "time_reference", P->time_unit);
    cl_plan_table_col(&t[VCROSS], "time_difference", P->time_unit);
    cl_plan_table_col(&t[VCROSS], "state_difference", "state units");
    t[VLYAP].dataset = sc->lyapunov_exponents > 0 ? "/verify_lyapunov" : NULL;
    t[VLYAP].doc = "each Lyapunov exponent against the reference's: the difference in units of the combined error "
                   "sqrt(error^2 + error_reference^2)";
    t[VLYAP].block = 64;
    t[VLYAP].member_rows = 1;
    cl_plan_swept_cols(P, &t[VLYAP]);
    cl_plan_table_col(&t[VLYAP], "exponent", "1");
    cl_plan_table_col(&t[VLYAP], "lambda", "1/s");
    cl_plan_table_col(&t[VLYAP], "error", "1/s");
    cl_plan_table_col(&t[VLYAP], "lambda_reference", "1/s");
    cl_plan_table_col(&t[VLYAP], "error_reference", "1/s");
    cl_plan_table_col(&t[VLYAP], "difference", "1/s");
    cl_plan_table_col(&t[VLYAP], "sigmas", "1");
    t[VSAMP].dataset = NULL; /* the reference's t, state, [E] at the outputs */
    t[VSAMP].member_rows = 1;
    cl_plan_table_col(&t[VSAMP], s->time_name, P->time_unit);
    for (int i = 0; i < s->dim; i++) {
        cl_plan_table_col(&t[VSAMP], s->state_names[i], s->state_units[i]);
    }
    if (P->has_energy) {
        cl_plan_table_col(&t[VSAMP], "energy", cl_system_energy_unit(s));
    }
    P->need_samples = 1; /* the two runs are compared at every output time */
    P->keep_rows = 1;    /* and their crossings at the member's end */
    return CL_OK;
}

/* A member's reference: its scene with the reference method and tolerances, adaptive steps, the
 * method's own outputs and controller, no relaxation. */
static void reference_scene(const struct cl_scene *sc, struct cl_scene *ref)
{
    *ref = *sc;
    ref->meth = sc->verify_meth;
    snprintf(ref->method, sizeof ref->method, "%s", sc->verify_meth->name);
    ref->rtol = sc->verify_rtol;
    ref->atol = sc->verify_atol;
    ref->dt = 0.0;
    ref->h0 = 0.0;
    ref->max_order = 0;
    ref->compensated = 0;
    ref->relaxation = 0;
    ref->ctrl = CL_CTRL_NONE;
    /* integrator.stability = auto, as a run of the scene with the reference's method would resolve it */
    ref->stab = cl_method_stability_auto(sc->verify_meth, 0, sc->sys->jac != NULL);
    snprintf(ref->stability, sizeof ref->stability, "%s", ref->stab ? "on" : "off");
    snprintf(ref->outputs, sizeof ref->outputs, "auto");
    ref->verify_ref = 1;
}

struct vrun {
    struct cl_member *ref; /* the reference member (its rows: every analysis's, and VSAMP) */
    long k;                /* its next sample */
};

static enum cl_status begin(struct cl_member_run *c, int a, struct cl_error *e)
{
    double *s = c->mb->scalars[a];
    if (c->sc->verify_ref) {
        return CL_OK; /* the reference itself: at_sample keeps its samples */
    }
    struct vrun *V = calloc(1, sizeof *V);
    struct cl_scene *rsc = malloc(sizeof *rsc);
    if (!V || !rsc || !(V->ref = calloc(1, sizeof *V->ref))) {
        free(rsc);
        free(V);
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory for the reference run");
    }
    reference_scene(c->sc, rsc);
    struct cl_run_opts ro = {.interrupt = c->m.interrupt};
    double t0 = cl_util_clock_now();
    c->rerun(c->P, rsc, c->mb->swept, &ro, 0, V->ref);
    free(rsc);
    for (int i = 0; i < S_N; i++) {
        s[i] = 0.0;
    }
    s[S_HORIZON] = s[S_CROSS_HORIZON] = INFINITY;
    s[S_SIGMA] = NAN;
    s[S_MAX_E] = c->P->has_energy ? 0.0 : NAN;
    s[S_REF_WALL] = cl_util_clock_now() - t0;
    s[S_REF_STEPS] = (double)V->ref->stats.steps;
    s[S_REF_RHS] = (double)V->ref->stats.rhs_evals;
    if (V->ref->st == CL_ERR_INTERRUPTED) {
        cl_member_free(V->ref);
        free(V->ref);
        free(V);
        return cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted in the verification's reference run");
    }
    /* A reference that failed is compared up to where it stopped (the warning says so). */
    s[S_REF_FAILED] = V->ref->st != CL_OK;
    /* the state's scale: max |x_ref| over the outputs, and its coordinate (verify.threshold is absolute) */
    const struct cl_rows *R = &V->ref->rows[a][VSAMP];
    for (long k = 0; k < R->n; k++) {
        for (int i = 0; i < c->sc->sys->dim; i++) {
            double x = fabs(R->d[k * R->ncol + 1 + i]);
            if (x > s[S_SCALE]) {
                s[S_SCALE] = x;
                s[S_SCALE_I] = i;
            }
        }
    }
    c->state[a] = V;
    return CL_OK;
}

/* The state difference that ends the trust horizon: verify.threshold, or with verify.relative that
 * times the member's state scale max(1, max |x_ref|). */
static double threshold(const struct cl_scene *sc, const double *s)
{
    return sc->verify_relative ? sc->verify_threshold * fmax(1.0, s[S_SCALE]) : sc->verify_threshold;
}

static enum cl_status at_sample(struct cl_member_run *c, int a, const double *full, struct cl_error *e)
{
    const struct cl_plan *P = c->P;
    int dim = c->sc->sys->dim, off = c->off;
    double row[CL_COLS_MAX];
    if (c->sc->verify_ref) {
        row[0] = full[off];
        memcpy(row + 1, full + off + 1, (size_t)dim * sizeof *row);
        if (P->has_energy) {
            row[1 + dim] = full[off + 1 + dim + P->with_work];
        }
        return cl_rows_push(&c->mb->rows[a][VSAMP], row, e);
    }
    struct vrun *V = c->state[a];
    const struct cl_rows *R = &V->ref->rows[a][VSAMP];
    double t = full[off], *s = c->mb->scalars[a];
    if (V->k >= R->n) {
        return CL_OK; /* past where a failed reference stopped */
    }
    const double *q = R->d + V->k++ * R->ncol;
    if (fabs(q[0] - t) > 1e-12 * (1.0 + fabs(t))) {
        return cl_error_set(e, CL_ERR_SOLVER, "the verification's reference sampled t = %.17g where the run sampled "
                            "t = %.17g", q[0], t);
    }
    double dx = 0.0;
    for (int i = 0; i < dim; i++) {
        dx = fmax(dx, fabs(full[off + 1 + i] - q[1 + i]));
    }
    int n = cl_member_lead(c->mb, row);
    row[n++] = t;
    row[n++] = dx;
    if (P->has_energy) {
        double dE = fabs(full[off + 1 + dim + P->with_work] - q[1 + dim]);
        row[n++] = dE;
        s[S_MAX_E] = fmax(s[S_MAX_E], dE);
    }
    s[S_MAX_X] = fmax(s[S_MAX_X], dx);
    s[S_END_X] = dx;
    if (dx > threshold(c->sc, s) && t < s[S_HORIZON]) {
        s[S_HORIZON] = t;
    }
    return cl_rows_push(&c->mb->rows[a][VER], row, e);
}

/* The crossings of table j of analysis b (its spec: source, time and state columns), run against
 * reference, matched by the time (no time recorded: by order). Only up to the trust horizon: past
 * it the two are on different orbits, and crossings paired by time are not the same points. */
static enum cl_status compare_crossings(struct cl_member_run *c, int a, int b, int j, const struct cl_member *ref,
                                        struct cl_error *e)
{
    const struct cl_table_spec *T = &c->P->tab[b][j];
    const struct cl_rows *X = &c->mb->rows[b][j], *R = &ref->rows[b][j];
    double *s = c->mb->scalars[a], row[CL_COLS_MAX];
    int stride = X->ncol, tc = T->time_col, xc = T->state_col;
    long nr = R->n, *match = malloc((size_t)(nr > 0 ? nr : 1) * sizeof *match), missed = 0;
    enum cl_status st = CL_OK;
    if (!match) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory comparing crossings");
    }
    if (tc >= 0 && nr > 0 && X->n > 0) {
        cl_surface_match(R->d + tc, nr, X->d + tc, X->n, stride, s[S_HORIZON], match, &missed);
    } else {
        for (long k = 0; k < nr; k++) {
            match[k] = k < X->n ? k : -1;
        }
        missed = labs(nr - X->n);
    }
    s[S_UNMATCHED] += (double)missed;
    for (long k = 0; k < nr && st == CL_OK; k++) {
        if (match[k] < 0) {
            continue;
        }
        const double *x = X->d + match[k] * stride, *r = R->d + k * stride;
        double dx = 0.0, t = tc >= 0 ? x[tc] : (double)match[k], tr = tc >= 0 ? r[tc] : (double)k;
        for (int i = 0; i < T->nstate; i++) {
            dx = fmax(dx, fabs(x[xc + i] - r[xc + i]));
        }
        s[S_MATCHED] += 1.0;
        s[S_CROSS_DT] = fmax(s[S_CROSS_DT], fabs(t - tr));
        s[S_CROSS_DX] = fmax(s[S_CROSS_DX], dx);
        if (dx > threshold(c->sc, s) && t < s[S_CROSS_HORIZON]) {
            s[S_CROSS_HORIZON] = t;
        }
        int n = cl_member_lead(c->mb, row);
        row[n++] = T->source;
        row[n++] = t;
        row[n++] = tr;
        row[n++] = fabs(t - tr);
        row[n++] = dx;
        st = cl_rows_push(&c->mb->rows[a][VCROSS], row, e);
    }
    free(match);
    return st;
}

/* The estimates of table j of analysis b (its spec: nvalue values and their errors, the table's
 * last row) against the reference's, in units of their combined error. */
static enum cl_status compare_estimates(struct cl_member_run *c, int a, int b, int j, const struct cl_member *ref,
                                        struct cl_error *e)
{
    const struct cl_table_spec *T = &c->P->tab[b][j];
    const struct cl_rows *X = &c->mb->rows[b][j], *R = &ref->rows[b][j];
    double *s = c->mb->scalars[a], row[CL_COLS_MAX];
    enum cl_status st = CL_OK;
    if (X->n < 1 || R->n < 1) {
        return CL_OK;
    }
    const double *l = X->d + (X->n - 1) * X->ncol + T->value_col, *lr = R->d + (R->n - 1) * R->ncol + T->value_col;
    for (int i = 0; i < T->nvalue && st == CL_OK; i++) {
        double err = l[T->nvalue + i], err_r = lr[T->nvalue + i], d = l[i] - lr[i];
        double comb = sqrt(err * err + err_r * err_r), sig = comb > 0 ? fabs(d) / comb : (d == 0 ? 0 : INFINITY);
        int n = cl_member_lead(c->mb, row);
        s[S_SIGMA] = isnan(s[S_SIGMA]) ? sig : fmax(s[S_SIGMA], sig);
        row[n++] = i + 1;
        row[n++] = l[i];
        row[n++] = err;
        row[n++] = lr[i];
        row[n++] = err_r;
        row[n++] = d;
        row[n++] = isfinite(sig) ? sig : 1e300;
        st = cl_rows_push(&c->mb->rows[a][VLYAP], row, e);
    }
    return st;
}

static enum cl_status end(struct cl_member_run *c, int a, enum cl_status st, struct cl_error *e)
{
    struct vrun *V = c->state[a];
    c->state[a] = NULL;
    if (!V) {
        return st;
    }
    const struct cl_plan *P = c->P;
    /* every other analysis's tables whose specs say what to compare, in plan order */
    for (int b = 0; b < P->n_an && st == CL_OK; b++) {
        for (int j = 0; b != a && j < P->ntab[b] && st == CL_OK; j++) {
            if (P->tab[b][j].source > 0) {
                st = compare_crossings(c, a, b, j, V->ref, e);
            } else if (P->tab[b][j].nvalue > 0 && V->ref->st == CL_OK) {
                st = compare_estimates(c, a, b, j, V->ref, e);
            }
        }
    }
    cl_member_free(V->ref);
    free(V->ref);
    free(V);
    return st;
}

static enum cl_status collect(struct cl_collect *C, int a, int i, struct cl_member *mb, struct cl_error *e)
{
    (void)e;
    double *v = C->sum[a];
    const double *s = mb->scalars[a];
    if (i == C->lead) { /* member 0 unless it failed */
        v[V_HORIZON] = v[V_CROSS_HORIZON] = INFINITY;
        v[V_MAX_E] = s[S_MAX_E];
        v[V_END_X] = s[S_END_X];
        v[V_SIGMA] = s[S_SIGMA];
        for (long k = 0; k < mb->rows[a][VLYAP].n && k < CL_MAX_DIM; k++) {
            const double *row = mb->rows[a][VLYAP].d + k * mb->rows[a][VLYAP].ncol + mb->nswept;
            v[V_LREF + k] = row[3];
            v[V_LREF_ERR + k] = row[4];
        }
    }
    v[V_HORIZON] = fmin(v[V_HORIZON], s[S_HORIZON]);
    v[V_PAST] += isfinite(s[S_HORIZON]);
    v[V_MAX_X] = fmax(v[V_MAX_X], s[S_MAX_X]);
    v[V_MAX_E] = fmax(v[V_MAX_E], s[S_MAX_E]);
    v[V_MATCHED] += (double)(long)s[S_MATCHED];
    v[V_UNMATCHED] += (double)(long)s[S_UNMATCHED];
    v[V_CROSS_DT] = fmax(v[V_CROSS_DT], s[S_CROSS_DT]);
    v[V_CROSS_DX] = fmax(v[V_CROSS_DX], s[S_CROSS_DX]);
    v[V_CROSS_HORIZON] = fmin(v[V_CROSS_HORIZON], s[S_CROSS_HORIZON]);
    v[V_REF_FAILED] += s[S_REF_FAILED] != 0.0;
    v[V_REF_STEPS] += (double)(long)s[S_REF_STEPS];
    v[V_REF_RHS] += (double)(long)s[S_REF_RHS];
    v[V_REF_WALL] += s[S_REF_WALL];
    if (i == 0 || s[S_SCALE] > v[V_SCALE]) {
        v[V_SCALE] = s[S_SCALE];
        v[V_SCALE_I] = s[S_SCALE_I];
    }
    return CL_OK;
}

/* Why this reference: what the summary and the attribute reference_choice say. */
static const char *reference_choice(const struct cl_scene *sc)
{
    if (strcmp(sc->verify_method, "auto") != 0) {
        return "verify.method";
    }
    if (sc->verify_meth == sc->meth) {
        return "auto: the run's own implicit method at a 100x tighter tolerance (an explicit reference's steps are "
               "held to its stability region on a stiff problem)";
    }
    return implicit(sc->verify_meth) ? "auto: an implicit method, as the run's"
                              : "auto: the most accurate explicit method that is not the run's";
}

/* With states of 1e3 and more an absolute threshold of 1e-6 asks for more digits than the run
 * carries (rtol |x|): the summary says the threshold for the same relative difference. */
#define CL_VERIFY_SCALE_NOTE 1e3

static enum cl_status finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    const double *v = C->sum[a];
    if (cl_h5_attr_string(h, "/verify", "reference_method", sc->verify_meth->name, e) != CL_OK ||
        cl_h5_attr_string(h, "/verify", "reference_engine", cl_method_engine_name(sc->verify_meth), e) != CL_OK ||
        cl_h5_attr_double(h, "/verify", "reference_rtol", sc->verify_rtol, e) != CL_OK ||
        cl_h5_attr_double(h, "/verify", "reference_atol", sc->verify_atol, e) != CL_OK ||
        cl_h5_attr_string(h, "/verify", "reference_choice", reference_choice(sc), e) != CL_OK ||
        cl_h5_attr_double(h, "/verify", "threshold", sc->verify_threshold, e) != CL_OK ||
        cl_h5_attr_double(h, "/verify", "state_scale", v[V_SCALE], e) != CL_OK ||
        cl_h5_attr_string(h, "/verify", "threshold_relative", sc->verify_relative ? "on: threshold x max(1, "
                          "state_scale) of each member" : "off: threshold in state units", e) != CL_OK ||
        cl_h5_attr_double(h, "/verify", "max_state_difference", v[V_MAX_X], e) != CL_OK ||
        (C->P->has_energy && cl_h5_attr_double(h, "/verify", "max_energy_difference", v[V_MAX_E], e) != CL_OK) ||
        cl_h5_attr_long(h, "/verify", "reference_steps", (long)v[V_REF_STEPS], e) != CL_OK ||
        cl_h5_attr_long(h, "/verify", "reference_rhs_evals", (long)v[V_REF_RHS], e) != CL_OK ||
        cl_h5_attr_double(h, "/verify", "reference_wall_time", v[V_REF_WALL], e) != CL_OK ||
        cl_h5_attr_long(h, "/verify", "reference_failed_members", (long)v[V_REF_FAILED], e) != CL_OK ||
        cl_h5_attr_long(h, "/verify", "members_past_horizon", (long)v[V_PAST], e) != CL_OK ||
        cl_h5_attr_string(h, "/verify", "trust_horizon_definition",
                          "the first output time where max |x - x_ref| > threshold (times max(1, max |x_ref|) with "
                          "threshold_relative on; the earliest over the members); "
                          "absent when the run and its reference agree to the threshold at every output", e) != CL_OK) {
        return e->code;
    }
    /* the horizon also at the root, where `chaoslab info` and the plots look for it */
    if (isfinite(v[V_HORIZON]) && (cl_h5_attr_double(h, "/verify", "trust_horizon", v[V_HORIZON], e) != CL_OK ||
                                   cl_h5_attr_double(h, "/", "trust_horizon", v[V_HORIZON], e) != CL_OK)) {
        return e->code;
    }
    if (C->P->tab[a][VCROSS].dataset &&
        (cl_h5_attr_long(h, "/verify_crossings", "matched", (long)v[V_MATCHED], e) != CL_OK ||
         cl_h5_attr_long(h, "/verify_crossings", "unmatched", (long)v[V_UNMATCHED], e) != CL_OK ||
         (isfinite(v[V_CROSS_HORIZON]) &&
          cl_h5_attr_double(h, "/verify_crossings", "trust_horizon", v[V_CROSS_HORIZON], e) != CL_OK))) {
        return e->code;
    }
    return CL_OK;
}

/* The reference, the trust horizon, the crossings and exponents compared. */
static void report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    const struct cl_scene *sc = C->P->sc;
    const double *v = C->sum[a];
    int seconds = strcmp(sc->sys->time_name, "t") == 0, members = C->r->members;
    const char *s = seconds ? " s" : "";
    double factor = sc->dt > 0 ? 0 : sc->rtol / sc->verify_rtol;
    char floor[96] = "", text[sizeof rep->line[0].text];
    if (sc->dt == 0 && factor < 99) { /* the 1e-14 floor */
        snprintf(floor, sizeof floor, " (%.3gx tighter: at the 1e-14 floor, near round-off)", factor);
    }
    cl_report_line(rep, "verify", "reference %s (%s), rtol = %g, atol = %g%s: %ld steps, %ld RHS evaluations%s",
                   sc->verify_meth->name, cl_method_engine_name(sc->verify_meth), sc->verify_rtol,
                   sc->verify_atol, floor, (long)v[V_REF_STEPS], (long)v[V_REF_RHS], sc->sweep_n ? " (all members)" : "");
    cl_report_line(rep, "", "reference chosen by %s", reference_choice(sc));
    if (C->lead < 0) {
        cl_report_line(rep, "", "no member finished: nothing compared");
        return;
    }
    if (v[V_SCALE] >= CL_VERIFY_SCALE_NOTE && !sc->verify_relative) {
        int i = (int)v[V_SCALE_I];
        cl_report_line(rep, "", "the state reaches |%s| = %.3g: verify.threshold = %g is absolute, %.2g of that; "
                       "--set verify.relative=on makes it relative to the state's scale (--set verify.threshold=%.2g "
                       "for the same over the whole run)", sc->sys->state_names[i], v[V_SCALE], sc->verify_threshold,
                       sc->verify_threshold / v[V_SCALE], sc->verify_threshold * v[V_SCALE]);
    }
    char thr[96];
    if (sc->verify_relative) {
        snprintf(thr, sizeof thr, "%g x max(1, max |x_ref|)%s", sc->verify_threshold, sc->sweep_n ? " per member" : "");
    } else {
        snprintf(thr, sizeof thr, "%g", sc->verify_threshold);
    }
    if (isfinite(v[V_HORIZON])) {
        cl_report_line(rep, "", "trust horizon %s = %.6g%s (outputs every %.3g%s): from there on max |x - x_ref| > %s "
                       "(verify.threshold)%s; max %.3g over the run", sc->sys->time_name, v[V_HORIZON], s,
                       (sc->t_end - sc->t_start) / (double)(sc->samples - 1), s, thr,
                       sc->sweep_n ? " in the earliest member" : "", v[V_MAX_X]);
        if (sc->sweep_n) {
            cl_report_line(rep, "", "%d of the %d members pass the threshold (/verify)", (int)v[V_PAST], members);
        }
    } else {
        cl_report_line(rep, "", "no trust horizon: max |x - x_ref| = %.3g <= %s (verify.threshold) at every output%s",
                       v[V_MAX_X], thr, sc->sweep_n ? " of every member" : "");
    }
    if (!isnan(v[V_MAX_E])) {
        cl_report_line(rep, "", "max |E - E_ref| = %.3g%s%s over the outputs", v[V_MAX_E],
                       *cl_system_energy_unit(sc->sys) ? " " : "", cl_system_energy_unit(sc->sys));
    }
    if (sc->has_section || sc->has_strobe || sc->has_bifurcation) {
        size_t n = (size_t)snprintf(text, sizeof text, "crossings%s: %ld matched in time (max |t - t_ref| = %.3g%s, "
                                    "max |x - x_ref| = %.3g), %ld without a partner",
                                    isfinite(v[V_HORIZON]) ? " up to the horizon" : "", (long)v[V_MATCHED],
                                    v[V_CROSS_DT], s, v[V_CROSS_DX], (long)v[V_UNMATCHED]);
        if (isfinite(v[V_CROSS_HORIZON]) && n < sizeof text) {
            snprintf(text + n, sizeof text - n, "; |x - x_ref| > %s first at %s = %.6g%s", thr,
                     sc->sys->time_name, v[V_CROSS_HORIZON], s);
        }
        cl_report_line(rep, "", "%s", text);
    }
    if (sc->lyapunov_exponents > 0 && !isnan(v[V_SIGMA])) {
        char who[sizeof text / 2];
        cl_report_member(C, who, sizeof who);
        size_t n = (size_t)snprintf(text, sizeof text, "lyapunov%s: reference", who);
        for (int i = 0; i < sc->lyapunov_exponents && i < CL_MAX_DIM && n < sizeof text; i++) {
            n += (size_t)snprintf(text + n, sizeof text - n, "%s lambda_%d = %+.6f +- %.1e", i ? "," : "", i + 1,
                                  v[V_LREF + i], v[V_LREF_ERR + i]);
        }
        cl_report_line(rep, "", "%s 1/s; largest difference %.2f combined errors%s", text, v[V_SIGMA],
                       v[V_SIGMA] <= 3 ? " (they agree)" : " (they disagree: beyond 3 combined errors)");
    }
    if (v[V_REF_FAILED] > 0) {
        cl_report_line(rep, "", "the reference run failed for %d member%s: compared up to where it stopped",
                       (int)v[V_REF_FAILED], v[V_REF_FAILED] == 1 ? "" : "s");
    }
    rep->inner_wall = v[V_REF_WALL];
    rep->inner_what = "the reference";
    cl_report_set(rep, "trust_horizon", v[V_HORIZON]);
    cl_report_set(rep, "max_state_difference", v[V_MAX_X]);
    cl_report_set(rep, "state_difference_end", v[V_END_X]);
    cl_report_set(rep, "reference_failed_members", v[V_REF_FAILED]);
}

static void warn(const struct cl_collect *C, int a, char *buf, size_t len)
{
    if (C->sum[a][V_REF_FAILED] > 0) {
        snprintf(buf, len, "the verification's reference run (%s) failed for %d member(s): /verify compares up to "
                 "where it stopped\n", C->P->sc->verify_meth->name, (int)C->sum[a][V_REF_FAILED]);
    }
}

/* /verify a row per output time, /verify_crossings one per crossing, /verify_lyapunov one per
 * exponent; the reference's samples (and /verify_crossings, /verify_lyapunov when the scene has
 * none: no rows) are kept. */
static void estimate_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                          struct cl_estimate *r)
{
    (void)member;
    const char *ds = P->tab[a][j].dataset;
    if (ds && strcmp(ds, "/verify_crossings") == 0) {
        cl_plan_rows_crossings(r);
    } else if (ds && strcmp(ds, "/verify_lyapunov") == 0) {
        r->n = (double)msc->lyapunov_exponents;
        snprintf(r->why, sizeof r->why, "lyapunov.exponents = %ld rows per member", msc->lyapunov_exponents);
    } else {
        cl_plan_rows_samples(msc, r);
    }
}

static const struct cl_column_doc columns_doc[] = {
    {"/verify", "t", "s", "the output time"},
    {"/verify", "state_difference", "state units", "max_i |x_i - x_ref,i| over the state, run against reference"},
    {"/verify", "energy_difference", "the energy's", "|E - E_ref| (systems with an energy)"},
    {"/verify_crossings", "source", "1", "whose crossing it is: 1 /section, 2 /bifurcation"},
    {"/verify_crossings", "t", "s", "the run's crossing time, up to the trust horizon (a bifurcation.record without t: "
                                    "the point's index)"},
    {"/verify_crossings", "time_reference", "s", "the paired crossing of the reference: the nearest in time, within a "
                                                 "quarter of the gap to its neighbours (or the index)"},
    {"/verify_crossings", "time_difference", "s", "|t - time_reference|"},
    {"/verify_crossings", "state_difference", "state units", "max |x - x_ref| over the recorded coordinates"},
    {"/verify_lyapunov", "exponent", "1", "i, the exponent's index (1 = lambda_1)"},
    {"/verify_lyapunov", "lambda", "1/s", "the run's lambda_i"},
    {"/verify_lyapunov", "error", "1/s", "the run's error_i"},
    {"/verify_lyapunov", "lambda_reference", "1/s", "the reference's lambda_i"},
    {"/verify_lyapunov", "error_reference", "1/s", "the reference's error_i"},
    {"/verify_lyapunov", "difference", "1/s", "lambda - lambda_reference, signed"},
    {"/verify_lyapunov", "sigmas", "1", "|difference| / sqrt(error^2 + error_reference^2), the combined errors (1e300 "
                                        "when both errors are 0 and the exponents differ)"},
    {NULL, NULL, NULL, NULL},
};

static const struct cl_doc_row outputs_doc[] = {
    {"/verify", "t, max |x - x_ref|, |E - E_ref|; /verify_crossings, /verify_lyapunov: the same for\n"
                "crossings (paired in time) and exponents (in combined errors)"},
    {NULL, NULL},
};

static const struct cl_figure figures[] = {
    {"/verify", "verify.gp", "verify", CL_FIG_ONE_RUN, "the run against its reference, the trust horizon"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_verify = {
    .name = "verify",
    .doc = "/verify, /verify_crossings, /verify_lyapunov: the run against an independent reference, the trust horizon",
    .wanted = wanted,
    .check = check,
    .plan = plan,
    .begin = begin,
    .at_sample = at_sample,
    .end = end,
    .collect = collect,
    .finish = finish,
    .estimate_rows = estimate_rows,
    .report = report,
    .warn = warn,
    .list_doc = "verify.on (run --verify): every member again with an independent reference at a\n"
                "100x tighter tolerance; the difference over time and the trust horizon",
    .outputs_doc = outputs_doc,
    .columns_doc = columns_doc,
    .figures = figures,
};
