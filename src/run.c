/* run.c - one member's integration loop: from output time to output time, stopping exactly
 * where an analysis asks (re-orthonormalisations), handing every output sample and every
 * crossing to the analyses that want it. What is computed and written is the analyses' business
 * (analysis_*.c); how members are scheduled is the executor's (sweep_*.c); the file is
 * run_scene.c's and output/file.c's. */
#include "run.h"
#include "engine/methods.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

/* Exact outputs where the interpolant cannot keep up: ERKStep caps Hermite at degree 5, so for
 * methods of order >= 7 it is the interpolant, not the method, that limits output accuracy
 * (test_integrators: DOP853 at 1e-10 is 2.3e-8 off interpolated, 5.4e-12 exact; docs/accuracy.md).
 * Fixed steps stop at the outputs too, so a sample is a step end, not a low-order interpolation. */
static int want_exact(const struct cl_scene *sc)
{
    if (sc->relaxation) {
        return 0; /* stops collapse the step under relaxation: interpolate and project instead */
    }
    if (strcmp(sc->outputs, "exact") == 0) {
        return 1;
    }
    if (strcmp(sc->outputs, "interpolate") == 0) {
        return 0;
    }
    return cl_method_exact_default(sc->meth, sc->dt > 0.0);
}

enum cl_status cl_run_integrate(struct cl_model *m, const struct cl_method *meth,
                                const struct cl_integrator_opts *o, double t0,
                                const double *y0, double t1, double *y1,
                                struct cl_stats *st, struct cl_error *e)
{
    const struct cl_engine *eng = meth->engine;
    struct cl_integrator_opts oe = *o;
    oe.stop_final = 1; /* the end state is the steps', never an interpolant's */
    oe.t_final = t1;
    void *s = eng->create(m, meth, &oe, t0, y0, e);
    if (!s) {
        return e->code;
    }
    double t = t0;
    enum cl_status rc = eng->advance(s, t1, &t, y1, e);
    if (st) {
        eng->stats(s, st);
    }
    eng->free(s);
    return rc;
}

/* ---- the loop ---- */

void cl_run_note_energy(struct cl_member_run *c, const double *y)
{
    if (!c->P->has_energy) {
        return;
    }
    double E = cl_model_energy(&c->m, y), e0 = c->e0;
    c->mb->max_rel = fmax(c->mb->max_rel, fabs(e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0));
    if (c->P->with_work) {
        c->mb->max_bal = fmax(c->mb->max_bal, fabs(E - e0 - y[c->P->sc->sys->dim]));
    }
}

struct loop {
    struct cl_member_run c;
    const struct cl_engine *eng;
    void *s;                            /* engine state */
    const struct cl_run_opts *o;        /* its progress callback, for the only member (single = 1) */
    int single;
    int last_dir[CL_MAX_SURFACES];      /* direction of the last crossing of each surface */
    double last_t[CL_MAX_SURFACES];     /* its time */
};

/* Progress of the only member at its current time, between output samples (crossings, stops): a
 * run without samples reports too. Nonzero from the callback interrupts. */
static enum cl_status progress_between(struct loop *L, struct cl_error *e)
{
    const struct cl_scene *sc = L->c.sc;
    double span = sc->t_end - sc->t_start;
    if (!L->single || !L->o || !L->o->progress || L->c.P->need_samples || !(span > 0)) {
        return CL_OK;
    }
    if (L->o->progress((L->c.t - sc->t_start) / span, L->o->progress_user)) {
        return cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted at t = %.17g", L->c.t);
    }
    return CL_OK;
}

/* One crossing: drop it (reported twice, wrong direction, in the transient) or hand it to the
 * analysis that owns the surface. */
static enum cl_status on_crossing(struct loop *L, const struct cl_crossing *x, struct cl_error *e)
{
    struct cl_member_run *c = &L->c;
    struct cl_member *mb = c->mb;
    int q = x->surface;
    /* Directions must alternate on a continuous trajectory: the same direction twice at the same
     * time is one crossing reported twice; at different times, one was missed. */
    if (L->last_dir[q] == x->direction) {
        if (fabs(x->t - L->last_t[q]) <= 1e-9 * (1.0 + fabs(x->t))) {
            mb->dup++;
            return CL_OK;
        }
        mb->breaks++;
    }
    L->last_dir[q] = x->direction;
    L->last_t[q] = x->t;
    if ((c->P->surf[q].direction != 0 && x->direction != c->P->surf[q].direction) || x->t < c->t_tr) {
        return CL_OK;
    }
    mb->max_res = fmax(mb->max_res, x->residual);
    cl_run_note_energy(c, x->y); /* crossings lie on the true trajectory: check the energy there too */
    int a = c->P->surf_owner[q];
    return c->P->an[a]->at_crossing(c, a, x, e);
}

/* Advance to target, handling every crossing on the way. */
static enum cl_status advance_to(struct loop *L, double target, struct cl_error *e)
{
    enum cl_status st;
    while ((st = L->eng->advance(L->s, target, &L->c.t, L->c.y, e)) == CL_OK) {
        struct cl_crossing x;
        if (!L->eng->crossing(L->s, &x)) {
            break;
        }
        if ((st = on_crossing(L, &x, e)) != CL_OK || (st = progress_between(L, e)) != CL_OK) {
            break;
        }
    }
    return st;
}

/* One output sample at the current time: t, state, [work], [energy, its error, [balance]]. */
static enum cl_status sample(struct loop *L, const struct cl_run_opts *o, int is_single, double frac,
                             struct cl_error *e)
{
    struct cl_member_run *c = &L->c;
    const struct cl_plan *P = c->P;
    double row[CL_COLS_MAX], *y = c->y;
    int n = cl_member_lead(c->mb, row), dim = c->sc->sys->dim;
    enum cl_status st = CL_OK;
    row[n++] = c->t;
    for (int i = 0; i < dim; i++) {
        row[n++] = y[i];
    }
    if (P->with_work) {
        row[n++] = y[dim];
    }
    if (P->has_energy) {
        double E = cl_model_energy(&c->m, y), e0 = c->e0;
        double err = e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0;
        row[n++] = E;
        row[n++] = err;
        c->mb->max_rel = fmax(c->mb->max_rel, fabs(err));
        if (P->with_work) {
            double b = E - e0 - y[dim];
            row[n++] = b;
            c->mb->max_bal = fmax(c->mb->max_bal, fabs(b));
        }
    }
    if (is_single && o && o->sample) {
        o->sample(row + c->off, n - c->off, o->sample_user);
    }
    for (int a = 0; a < P->n_an && st == CL_OK; a++) {
        if (P->an[a]->at_sample) {
            st = P->an[a]->at_sample(c, a, row, e);
        }
    }
    if (st == CL_OK && is_single && o && o->progress && o->progress(frac, o->progress_user)) {
        st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted at t = %.17g", c->t);
    }
    return st;
}

/* The stops the analyses ask for up to tout, in time order. */
static enum cl_status stops_until(struct loop *L, double tout, int *halt, struct cl_error *e)
{
    struct cl_member_run *c = &L->c;
    const struct cl_plan *P = c->P;
    enum cl_status st = CL_OK;
    while (st == CL_OK && !*halt) {
        int who = -1;
        double ts = INFINITY;
        for (int a = 0; a < P->n_an; a++) {
            double t = P->an[a]->next_stop ? P->an[a]->next_stop(c, a) : INFINITY;
            if (t < ts) {
                ts = t;
                who = a;
            }
        }
        if (who < 0 || ts > tout * (1 + 1e-15) + 1e-300) {
            break;
        }
        int reset = 0;
        if ((ts > c->t && (st = advance_to(L, ts, e)) != CL_OK) ||
            (st = P->an[who]->at_stop(c, who, &reset, halt, e)) != CL_OK) {
            break;
        }
        if (reset) {
            st = L->eng->reset(L->s, c->t, c->y, e);
        }
        if (st == CL_OK) {
            st = progress_between(L, e);
        }
    }
    return st;
}

struct cl_integrator_opts cl_run_integrator_opts(const struct cl_scene *sc)
{
    struct cl_integrator_opts o = {
        .rtol = sc->rtol,
        .atol = sc->atol,
        .dt = sc->dt,
        .max_steps = sc->max_steps,
        .exact_outputs = 0,
        .stop_final = 1, /* the last output time is a stop: the final state is never interpolated */
        .t_final = sc->t_end,
        .h0 = sc->h0,
        .max_order = (int)sc->max_order,
        .nsurf = 0,
        .surf = NULL,
        .compensated = sc->compensated,
        .relax = sc->relaxation,
        .controller = sc->ctrl,
        .stability = sc->stab,
    };
    memcpy(o.soderlind, sc->soderlind, sizeof o.soderlind);
    return o;
}

void cl_run_member(const struct cl_plan *P, const struct cl_scene *sc, const double *swept,
                   const struct cl_run_opts *o, int is_single, struct cl_member *mb)
{
    struct loop L;
    struct cl_member_run *c = &L.c;
    struct cl_error *e = &mb->err;
    enum cl_status st = CL_OK;
    int begun = 0;
    memset(&L, 0, sizeof L);
    L.o = o;
    L.single = is_single;
    c->P = P;
    c->sc = sc;
    c->mb = mb;
    c->rerun = cl_run_member;
    cl_model_from_scene(sc, &c->m);
    c->m.interrupt = o ? o->interrupt : NULL;
    L.eng = sc->meth->engine;
    struct cl_integrator_opts io = cl_run_integrator_opts(sc);
    io.exact_outputs = want_exact(sc) || P->exact_stops;
    io.nsurf = P->nsurf;
    io.surf = P->surf;
    long nout = P->need_samples ? sc->samples : 2;
    c->off = mb->nswept = P->swept;
    if (P->swept) {
        memcpy(mb->swept, swept, (size_t)P->swept * sizeof *swept);
    }
    memcpy(c->y, sc->initial, (size_t)sc->sys->dim * sizeof *c->y);
    c->e0 = cl_model_energy(&c->m, c->y);
    c->t_tr = sc->t_start + sc->transient;
    mb->e0 = c->e0;
    mb->exact = io.exact_outputs;
    for (int a = 0; a < P->n_an; a++) {
        for (int j = 0; j < P->ntab[a]; j++) {
            mb->rows[a][j].ncol = P->tab[a][j].ncol;
        }
    }
    for (; begun < P->n_an && st == CL_OK; begun++) {
        if (P->an[begun]->begin) {
            st = P->an[begun]->begin(c, begun, e);
        }
    }
    if (st == CL_OK && !(L.s = L.eng->create(&c->m, sc->meth, &io, sc->t_start, c->y, e))) {
        st = e->code;
    }
    if (st != CL_OK) {
        goto end;
    }
    snprintf(mb->note, sizeof mb->note, "%s", L.eng->output_note(L.s));
    double span = sc->t_end - sc->t_start;
    int halt = 0;
    c->t = sc->t_start;
    for (long k = 0; k < nout && st == CL_OK && !halt; k++) {
        /* Output times from the index, not by accumulation, so the last one is exactly t_end. */
        double tout = k == nout - 1 ? sc->t_end : sc->t_start + span * (double)k / (double)(nout - 1);
        if (k > 0 && ((st = stops_until(&L, tout, &halt, e)) != CL_OK || halt)) {
            break;
        }
        if (k > 0 && c->t < tout && (st = advance_to(&L, tout, e)) != CL_OK) {
            break;
        }
        if (P->need_samples && c->t >= c->t_tr) {
            st = sample(&L, o, is_single, (double)k / (double)(nout - 1), e);
        }
    }
    L.eng->stats(L.s, &mb->stats);
    L.eng->free(L.s);
end:
    for (int a = 0; a < begun; a++) {
        if (P->an[a]->end) {
            struct cl_error e2 = {CL_OK, ""};
            enum cl_status st2 = P->an[a]->end(c, a, st, st == CL_OK ? e : &e2);
            st = st == CL_OK ? st2 : st;
        }
    }
    mb->t_reached = c->t;
    mb->st = st;
}
