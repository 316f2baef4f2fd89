/* precision.c - work-precision studies: what accuracy costs in time, for any scene.
 *
 * Each method runs at each tolerance (or fixed step) on the scene's trajectory; repeats are
 * interleaved (round r runs every configuration once before round r + 1), so a noisy machine
 * spreads its noise over all methods instead of one. The error of every run is measured against
 * a reference computed at the tightest tolerance by two different high-order methods
 * (ARKODE DOP853 and GSL rk8pd: two methods and two engines, both with exact outputs): their difference is the reference's own
 * error, and any error below it is marked "not resolved". On chaotic orbits errors grow like
 * e^(lambda t), so errors are measured only up to the horizon where the two references still
 * agree to `ref_agree` (1e-9): beyond it no reference is meaningful.
 *
 * Norm: the error of a run is max over the output times t_j <= horizon and over the state
 * components of |y_i(t_j) - y_ref,i(t_j)| (a max norm, in the state's units), and separately the
 * same at the last output before the horizon ("end"). The floor of a run is its RHS evaluations
 * times the cost of one RHS evaluation measured in a tight loop in the same process. */
#include "run.h"
#include "engine/methods.h"
#include "util.h"
#include "output/output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Integrate the scene's model with meth at tolerance tol (or fixed step dt) through the output
 * times; the states into Y (samples x dim). */
/* Section crossings of one run (the scene's section surface and direction): t and the state. */
struct xings {
    double *d; /* n x (1 + dim) */
    long n, cap;
};

static int xings_push(struct xings *x, double t, const double *y, int dim)
{
    if (x->n == x->cap) {
        long cap = x->cap ? 2 * x->cap : 256;
        double *d = realloc(x->d, (size_t)(cap * (dim + 1)) * sizeof *d);
        if (!d) {
            return -1;
        }
        x->d = d;
        x->cap = cap;
    }
    x->d[x->n * (dim + 1)] = t;
    memcpy(x->d + x->n * (dim + 1) + 1, y, (size_t)dim * sizeof *y);
    x->n++;
    return 0;
}

/* Section points up to time tmax, matched by time (cl_surface_match): the max |dt|, |dx| over the
 * pairs; *count = pairs, *missed = crossings of either run without one. */
static double section_error(const struct xings *R, const struct xings *X, int dim, double tmax, long *count,
                            long *missed)
{
    double worst = 0;
    long *match = malloc((size_t)(R->n > 0 ? R->n : 1) * sizeof *match);
    if (!match) {
        *count = 0;
        *missed = R->n + X->n;
        return INFINITY;
    }
    *count = cl_surface_match(R->d, R->n, X->d, X->n, dim + 1, tmax, match, missed);
    for (long k = 0; k < R->n; k++) {
        for (int i = 0; match[k] >= 0 && i <= dim; i++) {
            worst = fmax(worst, fabs(X->d[match[k] * (dim + 1) + i] - R->d[k * (dim + 1) + i]));
        }
    }
    free(match);
    return worst;
}

/* The model every run of a study integrates: the state, plus the work W where effects do work
 * (the energy is then not conserved, and the balance E - E0 - W is the energy error). */
static void precision_model(const struct cl_scene *sc, struct cl_model *m)
{
    cl_model_from_scene(sc, m);
    m->with_work = !sc->conservative && cl_model_has_energy(m);
    m->neq = sc->sys->dim + m->with_work;
}

static enum cl_status trajectory(const struct cl_scene *sc, const struct cl_precision_opts *po,
                                 const struct cl_method *meth, int ctrl, int relax, double tol, double dt, int exact, double *Y, struct cl_stats *st, double *wall, double *max_de,
                                 struct xings *X, struct cl_error *e)
{
    struct cl_model m;
    precision_model(sc, &m);
    m.interrupt = po->interrupt;
    const struct cl_engine *eng = meth->engine;
    struct cl_integrator_opts o = cl_run_integrator_opts(sc); /* then what the study varies */
    o.rtol = o.atol = tol;
    o.dt = dt;
    o.exact_outputs = exact;
    o.nsurf = sc->has_section ? 1 : 0;
    o.surf = sc->has_section ? &sc->section : NULL;
    o.relax = relax;
    o.controller = ctrl;
    memcpy(o.soderlind, po->soderlind, sizeof o.soderlind);
    o.stability = 0;
    int n = sc->sys->dim;
    double y[CL_MAX_NEQ] = {0}, t = sc->t_start, span = sc->t_end - sc->t_start;
    memcpy(y, sc->initial, (size_t)n * sizeof *y);
    double e0 = cl_model_energy(&m, y);
    double t0 = cl_util_clock_now();
    void *s = eng->create(&m, meth, &o, sc->t_start, y, e);
    if (!s) {
        return e->code;
    }
    enum cl_status rc = CL_OK;
    *max_de = 0;
    memcpy(Y, y, (size_t)n * sizeof *y);
    for (long k = 1; k < sc->samples && rc == CL_OK; k++) {
        double tout = k == sc->samples - 1 ? sc->t_end : sc->t_start + span * (double)k / (double)(sc->samples - 1);
        struct cl_crossing c;
        while ((rc = eng->advance(s, tout, &t, y, e)) == CL_OK && eng->crossing(s, &c)) {
            if ((sc->section.direction == 0 || c.direction == sc->section.direction) &&
                c.t >= sc->t_start + sc->transient && X && xings_push(X, c.t, c.y, n) != 0) {
                rc = cl_error_set(e, CL_ERR_NOMEM, "out of memory for crossings");
            }
        }
        memcpy(Y + k * n, y, (size_t)n * sizeof *y);
        if (!isnan(e0)) { /* |dE/E0| (|dE| when E0 = 0), or the balance |E - E0 - W| [J] */
            double E = cl_model_energy(&m, y);
            *max_de = fmax(*max_de, m.with_work ? fabs(E - e0 - y[n]) : fabs(e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0));
        }
    }
    *wall = cl_util_clock_now() - t0;
    eng->stats(s, st);
    eng->free(s);
    return rc;
}

/* ns per right-hand side evaluation of the scene's model, tight loop along the reference. */
static double rhs_cost(const struct cl_scene *sc, const double *Y)
{
    struct cl_model m;
    precision_model(sc, &m);
    int n = sc->sys->dim;
    double f[CL_MAX_NEQ], yw[CL_MAX_NEQ] = {0}, acc = 0, best = INFINITY;
    long calls = 200000;
    for (int rep = 0; rep < 5; rep++) {
        double t0 = cl_util_clock_now();
        for (long i = 0; i < calls; i++) {
            const double *y = Y + (i % sc->samples) * n;
            if (m.with_work) { /* the state plus W = 0 (Y holds the state only) */
                memcpy(yw, y, (size_t)n * sizeof *yw);
                y = yw;
            }
            cl_model_rhs(sc->t_start, y, f, &m);
            acc += f[1];
        }
        best = fmin(best, (cl_util_clock_now() - t0) / (double)calls);
    }
    if (acc == 12345.678) { /* keep the loop */
        best *= 1.0000001;
    }
    return best * 1e9;
}

/* Over 120 lines: the references, the horizon and the interleaved timed rounds share six buffers and one exit. */
enum cl_status cl_precision_study(const struct cl_scene *sc, const struct cl_precision_opts *po,
                                  struct cl_precision *out, struct cl_error *e)
{
    int n = sc->sys->dim;
    long S = sc->samples;
    memset(out, 0, sizeof *out);
    if (sc->relaxation) { /* its references (DOP853, GSL rk8pd) and most methods cannot relax */
        return cl_error_set(e, CL_ERR_SCENE, "%s: integrator.relaxation: a work-precision study runs its methods "
                            "without relaxation, unless one is named NAME+relaxation (expected integrator.relaxation "
                            "= off; e.g. --methods fehlberg78,fehlberg78+relaxation)", sc->path);
    }
    double *R1 = malloc((size_t)(S * n) * sizeof *R1), *R2 = malloc((size_t)(S * n) * sizeof *R2);
    double *Y = malloc((size_t)(S * n) * sizeof *Y);
    if (!R1 || !R2 || !Y) {
        free(R1);
        free(R2);
        free(Y);
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory for %ld output times", S);
    }
    struct cl_stats st;
    double wall, de;
    enum cl_status rc;
    const struct cl_method *ra = cl_registry_method("dop853"), *rb = cl_registry_method("gsl_rk8pd");
    struct xings XR = {0}, XR2 = {0}, XY = {0};
    if ((rc = trajectory(sc, po, ra, CL_CTRL_NONE, 0, po->ref_tol, 0, 1, R1, &st, &wall, &de, &XR, e)) != CL_OK ||
        (rc = trajectory(sc, po, rb, CL_CTRL_NONE, 0, po->ref_tol, 0, 1, R2, &st, &wall, &de, &XR2, e)) != CL_OK) {
        goto done;
    }
    /* the horizon: the last output before the two references first disagree by ref_agree */
    long horizon = S - 1;
    double ref_err = 0;
    for (long k = 0; k < S; k++) {
        double d = 0;
        for (int i = 0; i < n; i++) {
            d = fmax(d, fabs(R1[k * n + i] - R2[k * n + i]));
        }
        if (d > po->ref_agree) {
            horizon = k > 0 ? k - 1 : 0;
            break;
        }
        ref_err = fmax(ref_err, d);
    }
    out->ref_error = ref_err;
    out->horizon = sc->t_start + (sc->t_end - sc->t_start) * (double)horizon / (double)(S - 1);
    long ref_count = 0, ref_missed = 0;
    out->ref_sect_error = sc->has_section ? section_error(&XR, &XR2, n, out->horizon, &ref_count, &ref_missed) : 0;
    out->ref_sect_missed = ref_missed;
    out->rhs_ns = rhs_cost(sc, R1);
    int nr = po->nruns;
    if (nr > CL_PRECISION_MAX) {
        rc = cl_error_set(e, CL_ERR_USAGE, "at most %d method x tolerance pairs", CL_PRECISION_MAX);
        goto done;
    }
    out->nruns = nr;
    out->by_controller = po->by_controller;
    double walls[CL_PRECISION_MAX][64];
    int reps = po->repeats < 1 ? 1 : (po->repeats > 64 ? 64 : po->repeats);
    for (int round = 0; round < reps; round++) {
        for (int j = 0; j < nr; j++) { /* interleaved: every configuration once per round */
            struct cl_precision_run *p = &out->runs[j];
            const struct cl_method *me = po->methods[j];
            double tol = po->values[j];
            int fixed = po->fixed[j];
            p->method = me;
            snprintf(p->name, sizeof p->name, "%s", po->names[j] ? po->names[j] : me->name);
            p->tol = tol;
            p->fixed = fixed;
            p->controller = po->controllers[j];
            struct cl_error e2 = {CL_OK, ""};
            /* exact outputs for every method, so the interpolant is not what is measured */
            XY.n = 0;
            rc = trajectory(sc, po, me, po->controllers[j], po->relax[j], fixed ? 0 : tol, fixed ? tol : 0, 1, Y, &st, &wall, &de, &XY, &e2);
            if (rc != CL_OK) {
                p->failed = 1;
                snprintf(p->why, sizeof p->why, "%s", e2.msg);
                rc = CL_OK;
                continue;
            }
            walls[j][round] = wall;
            if (round == 0) {
                double emax = 0, eend = 0;
                for (long k = 0; k <= horizon; k++) {
                    double d = 0;
                    for (int i = 0; i < n; i++) {
                        d = fmax(d, fabs(Y[k * n + i] - R1[k * n + i]));
                    }
                    emax = fmax(emax, d);
                    eend = d;
                }
                p->err_max = emax;
                p->err_end = eend;
                p->sect_count = p->sect_missed = 0;
                p->sect_err = sc->has_section
                                  ? section_error(&XR, &XY, n, out->horizon, &p->sect_count, &p->sect_missed)
                                  : 0;
                p->max_de = de;
                p->stats = st;
                p->resolved = emax > ref_err;
            }
        }
        if (po->progress && po->progress((double)(round + 1) / reps, po->progress_user)) {
            rc = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted after %d of %d rounds", round + 1, reps);
            goto done;
        }
    }
    for (int j = 0; j < nr; j++) {
        struct cl_precision_run *p = &out->runs[j];
        if (p->failed) {
            continue;
        }
        p->wall = cl_util_median(walls[j], reps);
        p->wall_min = walls[j][0];
        p->wall_max = walls[j][reps - 1];
        p->floor = (double)p->stats.rhs_evals * out->rhs_ns * 1e-9;
    }
    out->repeats = reps;
done:
    free(XR.d);
    free(XR2.d);
    free(XY.d);
    free(R1);
    free(R2);
    free(Y);
    return rc;
}

const struct cl_column_doc cl_precision_columns_doc[] = {
    {"/precision", "method_index", "1", "the row's method: methods[method_index] (attribute methods, from 0)"},
    {"/precision", "tol_or_dt", "1 or s", "rtol = atol of the run, or its fixed step dt [s] when fixed = 1"},
    {"/precision", "fixed", "1", "1: fixed steps, 0: adaptive"},
    {"/precision", "wall", "s", "the median wall time over the repeats"},
    {"/precision", "wall_min", "s", "the shortest"},
    {"/precision", "wall_max", "s", "the longest"},
    {"/precision", "rhs_evals", "1", "right-hand side evaluations"},
    {"/precision", "steps", "1", "steps taken"},
    {"/precision", "rejected", "1", "steps rejected by the error test"},
    {"/precision", "err_end", "state units", "max_i |y_i - y_ref,i| at the horizon (the last output time up to it)"},
    {"/precision", "err_max", "state units", "the same, largest over the output times up to the horizon"},
    {"/precision", "max_energy_error", "1", "conservative scenes: the largest |E - E0|/|E0| over the outputs (0: no "
                                            "energy)"},
    {"/precision", "max_energy_balance_error", "the energy's", "instead of max_energy_error where effects do work: the "
                                                               "largest |E - E0 - W|"},
    {"/precision", "floor", "s", "rhs_evals x the cost of one RHS evaluation in a tight loop (attribute rhs_ns): the "
                                 "time the RHS alone takes"},
    {"/precision", "resolved", "1", "1: err_max is above the references' own error (attribute reference_error), 0: not "
                                    "resolved"},
    {"/precision", "section_err", "s and state units", "section scenes: the largest |t - t_ref| and |x - x_ref| of the "
                                                       "section points up to the horizon (attribute section_err); else 0"},
    {"/precision", "section_points", "1", "the section points compared"},
    {"/precision", "section_missed", "1", "crossings without a partner in the other run"},
    {"/precision", "controller_index", "1", "the row's step controller: controllers[controller_index] (attribute "
                                            "controllers, from 0)"},
    {NULL, NULL, NULL, NULL},
};

enum cl_status cl_precision_write(const char *path, const struct cl_scene *sc, const struct cl_precision *p,
                                  struct cl_error *e)
{
    const char *cols[] = {"method_index", "tol_or_dt", "fixed", "wall", "wall_min", "wall_max",
                                 "rhs_evals", "steps", "rejected", "err_end", "err_max", "max_energy_error",
                                 "floor", "resolved", "section_err", "section_points", "section_missed",
                                 "controller_index"};
    const char *units[] = {"1", "1 or s", "1", "s", "s", "s", "1", "1", "1", "state units", "state units",
                                  "1", "s", "1", "s and state units", "1", "1", "1"};
    /* where effects do work every run integrated W: column 11 is the balance |E - E0 - W| [J] */
    if (!sc->conservative) {
        cols[11] = "max_energy_balance_error";
        units[11] = cl_system_energy_unit(sc->sys);
    }
    /* the methods as requested, each once in the order of the runs: what method_index indexes */
    const char *methods[CL_PRECISION_MAX];
    int nmethods = 0, index[CL_PRECISION_MAX];
    for (int j = 0; j < p->nruns; j++) {
        int k = 0;
        while (k < nmethods && strcmp(methods[k], p->runs[j].name) != 0) {
            k++;
        }
        if (k == nmethods) {
            methods[nmethods++] = p->runs[j].name;
        }
        index[j] = k;
    }
    /* the controllers of the runs, each once in the order of the runs: what controller_index indexes */
    const char *ctrls[CL_PRECISION_MAX];
    int nctrls = 0, cindex[CL_PRECISION_MAX];
    for (int j = 0; j < p->nruns; j++) {
        const char *c = cl_controller_name(p->runs[j].controller);
        int k = 0;
        while (k < nctrls && strcmp(ctrls[k], c) != 0) {
            k++;
        }
        if (k == nctrls) {
            ctrls[nctrls++] = c;
        }
        cindex[j] = k;
    }
    struct cl_output out;
    if (cl_output_open(&out, path, NULL, 0, e) != CL_OK) {
        return e->code;
    }
    struct cl_h5 *h = out.h;
    struct cl_h5_table *t = cl_h5_table_create(h, "/precision", 18, cols, units,
                                               "one row per method and tolerance (or fixed step): cost and measured error; "
                                               "method_index: the row's method in the attribute methods (0 = the first); "
                                               "controller_index: its step controller in the attribute controllers",
                                               256, e);
    enum cl_status st = t ? CL_OK : e->code;
    for (int j = 0; st == CL_OK && j < p->nruns; j++) {
        const struct cl_precision_run *r = &p->runs[j];
        if (r->failed) {
            continue;
        }
        double row[18] = {index[j], r->tol, r->fixed, r->wall, r->wall_min, r->wall_max, (double)r->stats.rhs_evals,
                          (double)r->stats.steps, (double)r->stats.failed, r->err_end, r->err_max,
                          isnan(r->max_de) ? 0.0 : r->max_de, r->floor, r->resolved, r->sect_err, (double)r->sect_count,
                          (double)r->sect_missed, cindex[j]};
        st = cl_h5_table_append(t, row, e);
    }
    if (t) {
        enum cl_status c = cl_h5_table_close(t, st == CL_OK ? e : NULL);
        st = st == CL_OK ? c : st;
    }
    if (st == CL_OK) {
        if (cl_h5_attr_strings(h, "/precision", "methods", nmethods, methods, e) != CL_OK ||
            cl_h5_attr_strings(h, "/precision", "controllers", nctrls, ctrls, e) != CL_OK ||
            cl_h5_attr_double(h, "/precision", "reference_error", p->ref_error, e) != CL_OK ||
            cl_h5_attr_double(h, "/precision", "reference_section_error", p->ref_sect_error, e) != CL_OK ||
            cl_h5_attr_string(h, "/precision", "section_err",
                              "max over the crossings up to the horizon of |t - t_ref| and |x - x_ref|, each reference "
                              "crossing against the run's nearest in time (within a quarter of the gap to its neighbours); "
                              "section_missed: crossings without such a partner, in either run", e) != CL_OK ||
            cl_h5_attr_double(h, "/precision", "horizon", p->horizon, e) != CL_OK ||
            cl_h5_attr_double(h, "/precision", "rhs_ns", p->rhs_ns, e) != CL_OK ||
            cl_h5_attr_long(h, "/precision", "repeats", p->repeats, e) != CL_OK ||
            cl_h5_attr_string(h, "/precision", "norm",
                              "max over output times up to the horizon and over state components of |y - y_ref|; "
                              "reference: dop853 at the reference tolerance (gsl_rk8pd beside it gives reference_error)",
                              e) != CL_OK ||
            cl_provenance_write(&out, sc, e) != CL_OK) {
            st = e->code;
        }
    }
    if (st == CL_OK && (st = cl_output_commit(&out, e)) == CL_OK) {
        return CL_OK;
    }
    cl_output_discard(&out, e);
    return st;
}
