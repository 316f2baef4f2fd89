/* run.c - the run loop: integrate a scene from output time to output time, compute the energy
 * and its error at each, stream rows into the HDF5 file, and record where every number came
 * from (scene text, resolved configuration, method, tolerances, counters, code and library
 * versions). The file is written under a temporary name beside the target and renamed into
 * place only when everything succeeded, so a failed run never clobbers an existing file. */
#include "chaoslab.h"

#include <errno.h>
#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <libgen.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_config.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef CL_VERSION
#define CL_VERSION "0.0.0"
#endif
#ifndef CL_GIT_REVISION
#define CL_GIT_REVISION "unknown"
#endif
#ifndef CL_SCRIPTS_DIR
#define CL_SCRIPTS_DIR "scripts"
#endif

char cl_run_tmp[CL_PATH_MAX + 32];

const char *cl_version(void)
{
    return CL_VERSION " (git " CL_GIT_REVISION ")";
}

/* CL_SUNDIALS_BUILD (from CMakeLists.txt) says which SUNDIALS build was linked: the optimised
 * one scripts/build-sundials makes from Debian's source package, or the binary package. */
#ifndef CL_SUNDIALS_BUILD
#define CL_SUNDIALS_BUILD "unknown build"
#endif
const char *cl_versions_libs(void)
{
    static char buf[320];
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    snprintf(buf, sizeof buf, "SUNDIALS %s (%s), GSL %s, HDF5 %u.%u.%u", SUNDIALS_VERSION,
             CL_SUNDIALS_BUILD, GSL_VERSION, maj, min, rel);
    return buf;
}

const char *cl_scripts_dir(void)
{
    return CL_SCRIPTS_DIR;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Exact outputs where the interpolant cannot keep up: ERKStep caps Hermite at degree 5, so for
 * methods of order >= 7 it is the interpolant, not the method, that limits output accuracy
 * (NOTES-SUNDIALS §2: DOP853 at 1e-10 3.4e-8 interpolated, 3.4e-12 exact). Fixed steps stop at
 * the outputs too, so a sample is a step end and not a low-order interpolation. */
static int want_exact(const struct cl_scene *sc)
{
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
    const struct cl_engine *eng = cl_registry_engine(meth->engine);
    void *s = eng->create(m, meth, o, t0, y0, e);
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

/* ---- row buffers: streamed into a dataset (single runs) or kept until written (sweeps) ---- */

struct rowbuf {
    double *d;                 /* n x ncol rows, owned */
    long n, cap;
    int ncol;
    struct cl_h5_table *sink;  /* when set, rows go to this dataset in blocks (not owned) */
};

static enum cl_status rb_push(struct rowbuf *b, const double *row, struct cl_error *e)
{
    for (int i = 0; i < b->ncol; i++) {
        if (!isfinite(row[i])) { /* never into a dataset */
            return cl_error_set(e, CL_ERR_SOLVER, "a non-finite value (%g) would be written (column %d of a row "
                                "starting %.17g): stopping", row[i], i, row[0]);
        }
    }
    if (b->sink) {
        return cl_h5_table_append(b->sink, row, e);
    }
    if (b->n == b->cap) {
        long cap = b->cap ? 2 * b->cap : 256;
        double *d = realloc(b->d, (size_t)(cap * b->ncol) * sizeof *d);
        if (!d) {
            return cl_error_set(e, CL_ERR_NOMEM, "out of memory buffering %ld rows", b->n);
        }
        b->d = d;
        b->cap = cap;
    }
    memcpy(b->d + b->n * b->ncol, row, (size_t)b->ncol * sizeof *row);
    b->n++;
    return CL_OK;
}

static enum cl_status rb_drain(struct rowbuf *b, struct cl_h5_table *t, struct cl_error *e)
{
    enum cl_status st = CL_OK;
    for (long i = 0; t && st == CL_OK && i < b->n; i++) {
        st = cl_h5_table_append(t, b->d + i * b->ncol, e);
    }
    free(b->d);
    b->d = NULL;
    b->n = b->cap = 0;
    return st;
}

/* ---- dataset layouts ---- */

struct layout {
    int ncol;
    const char *cols[CL_MAX_DIM + 8];
    const char *units[CL_MAX_DIM + 8];
};

struct layouts {
    struct layout traj, sect, bif, sep, sens, lyap, hist;
    int has_energy, with_work, swept;
};

static void push_col(struct layout *L, const char *name, const char *unit)
{
    L->cols[L->ncol] = name;
    L->units[L->ncol++] = unit;
}

static const char *sweep_unit(const struct cl_scene *sc)
{
    const struct cl_system *s = sc->sys;
    const char *dot = strchr(sc->sweep_key, '.');
    const char *name = dot ? dot + 1 : sc->sweep_key;
    for (int i = 0; strncmp(sc->sweep_key, "initial.", 8) == 0 && i < s->dim; i++) {
        if (strcmp(s->state_names[i], name) == 0) {
            return s->state_units[i];
        }
    }
    for (int i = 0; strncmp(sc->sweep_key, "parameters.", 11) == 0 && s->params[i].name; i++) {
        if (strcmp(s->params[i].name, name) == 0) {
            return s->params[i].unit;
        }
    }
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        if (strcmp(k->name, name) == 0 && strncmp(sc->sweep_key, k->group, strlen(k->group)) == 0) {
            return k->unit[0] ? k->unit : "1";
        }
    }
    return "1";
}

static void make_layouts(const struct cl_scene *sc, const struct cl_model *m, int e0_zero, struct layouts *L)
{
    const struct cl_system *s = m->sys;
    const char *tu = strcmp(s->time_name, "t") == 0 ? "s" : "1";
    memset(L, 0, sizeof *L);
    L->swept = sc->sweep_n > 0;
    L->has_energy = cl_model_has_energy(m);
    L->with_work = m->with_work;
    struct layout *all[] = {&L->traj, &L->sect, &L->bif, &L->sep, &L->sens, &L->lyap, &L->hist};
    for (size_t i = 0; L->swept && i < sizeof all / sizeof all[0]; i++) {
        push_col(all[i], sc->sweep_key, sweep_unit(sc));
    }
    push_col(&L->traj, s->time_name, tu);
    push_col(&L->sect, s->time_name, tu);
    for (int i = 0; i < s->dim; i++) {
        push_col(&L->traj, s->state_names[i], s->state_units[i]);
        push_col(&L->sect, s->state_names[i], s->state_units[i]);
    }
    if (L->with_work) {
        push_col(&L->traj, "work", "J");
    }
    if (L->has_energy) {
        push_col(&L->traj, "energy", "J");
        push_col(&L->traj, e0_zero ? "energy_abs_error" : "energy_rel_error", e0_zero ? "J" : "1");
        if (L->with_work) {
            push_col(&L->traj, "energy_balance_error", "J");
        }
    }
    push_col(&L->sect, "direction", "1");
    for (int i = 0; i < sc->bif_nrecord; i++) {
        int j = sc->bif_record[i];
        push_col(&L->bif, j < s->dim ? s->state_names[j] : s->time_name, j < s->dim ? s->state_units[j] : tu);
    }
    push_col(&L->sep, s->time_name, tu);
    push_col(&L->sep, "separation", "state units");
    push_col(&L->sens, "initial_separation", "state units");
    push_col(&L->sens, "threshold_time", tu);
    push_col(&L->sens, "reached", "1");
    static const char *lam[] = {"lambda_1", "lambda_2", "lambda_3", "lambda_4", "lambda_5", "lambda_6", "lambda_7", "lambda_8"};
    static const char *err[] = {"error_1", "error_2", "error_3", "error_4", "error_5", "error_6", "error_7", "error_8"};
    push_col(&L->hist, s->time_name, tu);
    for (int i = 0; i < sc->lyap_k; i++) {
        push_col(&L->lyap, lam[i], "1/s");
        push_col(&L->hist, lam[i], "1/s");
    }
    for (int i = 0; i < sc->lyap_k; i++) {
        push_col(&L->lyap, err[i], "1/s");
    }
}

/* Target checks that need no integration: a directory, or a directory we cannot write into. */
static enum cl_status check_target(const char *path, struct cl_error *e)
{
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        return cl_error_set(e, CL_ERR_IO, "%s: output path is a directory (expected a file name)", path);
    }
    char dir[CL_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *d = dirname(dir);
    if (stat(d, &st) != 0 || !S_ISDIR(st.st_mode)) {
        return cl_error_set(e, CL_ERR_IO, "%s: output directory %s does not exist", path, d);
    }
    if (access(d, W_OK) != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: output directory %s is not writable: %s", path, d,
                            strerror(errno));
    }
    return CL_OK;
}

/* ---- one member: one integration from one initial state ---- */

struct member {
    struct rowbuf traj, sect, bif, states; /* states: t and the state at every sample (sensitivity) */
    struct rowbuf lyap, hist;              /* /lyapunov row, /lyapunov_history rows */
    struct cl_stats stats;
    double e0, max_rel, max_bal, max_res;
    long dup, breaks;
    double lambda[CL_MAX_DIM], lambda_err[CL_MAX_DIM], lyap_time, t_stopped;
    double t_reached;          /* last time the integration reached */
    char note[256];
    int exact;
    enum cl_status st;
    struct cl_error err;
};

static void member_free(struct member *mb)
{
    free(mb->traj.d);
    free(mb->sect.d);
    free(mb->bif.d);
    free(mb->states.d);
    free(mb->lyap.d);
    free(mb->hist.d);
}

/* What one member's integration loop works with. */
struct runctx {
    const struct cl_scene *sc;
    const struct layouts *L;
    struct member *mb;
    const struct cl_engine *eng;
    void *s;                                 /* engine state */
    struct cl_model m;
    struct cl_surface surf[CL_MAX_SURFACES];
    int nsurf, isect, ibif;
    int last_dir[CL_MAX_SURFACES];
    double last_t[CL_MAX_SURFACES];
    double y[CL_MAX_NEQ], row[CL_MAX_DIM + 10], t, e0, t_tr;
    int off;                                 /* 1 with a sweep: column 0 is the swept value */
};

/* Record one crossing (or drop it: duplicate, wrong direction, in the transient). */
static enum cl_status on_crossing(struct runctx *c, const struct cl_crossing *x)
{
    struct member *mb = c->mb;
    int q = x->surface, dim = c->sc->sys->dim;
    /* Directions must alternate on a continuous trajectory: the same direction twice at the same
     * time is one crossing reported twice; at different times, one was missed. */
    if (c->last_dir[q] == x->direction) {
        if (fabs(x->t - c->last_t[q]) <= 1e-9 * (1.0 + fabs(x->t))) {
            mb->dup++;
            return CL_OK;
        }
        mb->breaks++;
    }
    c->last_dir[q] = x->direction;
    c->last_t[q] = x->t;
    if ((c->surf[q].direction != 0 && x->direction != c->surf[q].direction) || x->t < c->t_tr) {
        return CL_OK;
    }
    mb->max_res = fmax(mb->max_res, x->residual);
    if (c->L->has_energy) { /* crossings lie on the true trajectory: check the energy there too */
        double E = cl_model_energy(&c->m, x->y), e0 = c->e0;
        double b = c->L->with_work ? E - e0 - x->y[dim] : 0.0;
        mb->max_rel = fmax(mb->max_rel, fabs(e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0));
        mb->max_bal = fmax(mb->max_bal, fabs(b));
    }
    double *row = c->row;
    if (q == c->isect) {
        row[c->off] = x->t;
        memcpy(row + c->off + 1, x->y, (size_t)dim * sizeof *row);
        row[c->off + 1 + dim] = x->direction;
        return rb_push(&mb->sect, row, &mb->err);
    }
    for (int i = 0; i < c->sc->bif_nrecord; i++) {
        row[c->off + i] = c->sc->bif_record[i] < dim ? x->y[c->sc->bif_record[i]] : x->t;
    }
    return rb_push(&mb->bif, row, &mb->err);
}

/* Advance to target, handling every crossing on the way. */
static enum cl_status advance_to(struct runctx *c, double target)
{
    enum cl_status st;
    while ((st = c->eng->advance(c->s, target, &c->t, c->y, &c->mb->err)) == CL_OK) {
        struct cl_crossing x;
        if (!c->eng->crossing(c->s, &x)) {
            break;
        }
        if ((st = on_crossing(c, &x)) != CL_OK) {
            break;
        }
    }
    return st;
}

/* One output sample at the current time. */
static enum cl_status sample(struct runctx *c, const struct cl_run_opts *o, int is_single, double frac)
{
    struct member *mb = c->mb;
    const struct layouts *L = c->L;
    double *row = c->row, *y = c->y;
    int n = c->off, dim = c->sc->sys->dim;
    enum cl_status st = CL_OK;
    row[n++] = c->t;
    for (int i = 0; i < dim; i++) {
        row[n++] = y[i];
    }
    if (L->with_work) {
        row[n++] = y[dim];
    }
    if (L->has_energy) {
        double E = cl_model_energy(&c->m, y), e0 = c->e0;
        double err = e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0;
        row[n++] = E;
        row[n++] = err;
        mb->max_rel = fmax(mb->max_rel, fabs(err));
        if (L->with_work) {
            double b = E - e0 - y[dim];
            row[n++] = b;
            mb->max_bal = fmax(mb->max_bal, fabs(b));
        }
    }
    if (is_single && o && o->sample) {
        o->sample(row + c->off, n - c->off, o->sample_user);
    }
    if (c->sc->out_trajectory) {
        st = rb_push(&mb->traj, row, &mb->err);
    }
    if (st == CL_OK && c->sc->sens_threshold > 0) {
        st = rb_push(&mb->states, row + c->off, &mb->err);
    }
    if (st == CL_OK && is_single && o && o->progress && o->progress(frac, o->progress_user)) {
        st = cl_error_set(&mb->err, CL_ERR_INTERRUPTED, "interrupted at t = %.17g", c->t);
    }
    return st;
}

/* Lyapunov rows of a finished member: /lyapunov and the history (every counted
 * re-orthonormalisation, or about 2000 log-spaced ones when there are more than 20000). */
static enum cl_status lyap_rows(struct runctx *c, struct cl_lyap *ly, double value)
{
    struct member *mb = c->mb;
    int k = (int)c->sc->lyap_k, off = c->off;
    double row[2 * CL_MAX_DIM + 2], lam[CL_MAX_DIM];
    enum cl_status st = CL_OK;
    cl_lyap_estimate(ly, mb->lambda, mb->lambda_err);
    mb->lyap_time = cl_lyap_counted_time(ly);
    row[0] = value;
    for (int i = 0; i < k; i++) {
        row[off + i] = mb->lambda[i];
        row[off + k + i] = mb->lambda_err[i];
    }
    if ((st = rb_push(&mb->lyap, row, &mb->err)) != CL_OK) {
        return st;
    }
    long n = cl_lyap_count(ly);
    double next = -INFINITY, t0 = n ? cl_lyap_history(ly, 0, lam) : 0, t1 = n ? cl_lyap_history(ly, n - 1, lam) : 0;
    double factor = n > 20000 && t0 > 0 ? pow(t1 / t0, 1.0 / 2000.0) : 0.0;
    for (long j = 0; j < n && st == CL_OK; j++) {
        double t = cl_lyap_history(ly, j, lam);
        if (factor > 0.0 && t < next && j != n - 1) {
            continue;
        }
        next = t * factor;
        row[off] = t;
        memcpy(row + off + 1, lam, (size_t)k * sizeof *lam);
        st = rb_push(&mb->hist, row, &mb->err);
    }
    return st;
}

static enum cl_status run_member(const struct cl_scene *sc, double value, const struct layouts *L,
                                 const struct cl_run_opts *o, int is_single, struct member *mb)
{
    struct runctx c;
    struct cl_error *e = &mb->err;
    struct cl_lyap *ly = NULL;
    memset(&c, 0, sizeof c);
    c.sc = sc;
    c.L = L;
    c.mb = mb;
    c.isect = c.ibif = -1;
    cl_scene_model(sc, &c.m);
    c.m.interrupt = o ? o->interrupt : NULL;
    if (sc->has_section) {
        c.isect = c.nsurf;
        c.surf[c.nsurf++] = sc->section;
    }
    if (sc->has_bif) {
        c.ibif = c.nsurf;
        c.surf[c.nsurf++] = sc->bif;
    }
    c.eng = cl_registry_engine(sc->meth->engine);
    /* Re-orthonormalisation needs the exact state at its times: stop there, like at outputs. */
    struct cl_integrator_opts io = {sc->rtol, sc->atol, sc->dt, sc->max_steps, want_exact(sc) || sc->lyap_k > 0,
                                    sc->h0, (int)sc->max_order, c.nsurf, c.surf};
    int need_samples = sc->out_trajectory || sc->sens_threshold > 0;
    long nout = need_samples ? sc->samples : 2;
    c.off = L->swept;
    c.row[0] = value;
    memcpy(c.y, sc->initial, (size_t)sc->sys->dim * sizeof *c.y);
    c.e0 = cl_model_energy(&c.m, c.y);
    c.t_tr = sc->t_start + sc->transient;
    mb->e0 = c.e0;
    mb->exact = io.exact_outputs;
    mb->t_stopped = NAN;
    mb->traj.ncol = L->traj.ncol;
    mb->sect.ncol = L->sect.ncol;
    mb->bif.ncol = L->bif.ncol;
    mb->lyap.ncol = L->lyap.ncol;
    mb->hist.ncol = L->hist.ncol;
    mb->states.ncol = sc->sys->dim + 1;
    if (sc->lyap_k > 0) {
        if (!(ly = cl_lyap_create(sc->sys->dim, (int)sc->lyap_k, c.m.twin, sc->lyap_delta0, (int)sc->lyap_blocks, e))) {
            return mb->st = e->code;
        }
        if (cl_lyap_init(ly, c.y, strcmp(sc->lyap_basis, "random") == 0, (unsigned long)sc->lyap_seed) != 0) {
            cl_lyap_free(ly);
            return mb->st = cl_error_set(e, CL_ERR_SOLVER, "cannot build the initial tangent basis");
        }
    }
    if (!(c.s = c.eng->create(&c.m, sc->meth, &io, sc->t_start, c.y, e))) {
        cl_lyap_free(ly);
        return mb->st = e->code;
    }
    snprintf(mb->note, sizeof mb->note, "%s", c.eng->output_note(c.s));
    enum cl_status st = CL_OK;
    double span = sc->t_end - sc->t_start, tau = sc->lyap_tau;
    long jren = 1, nren = ly ? (long)floor(span / tau * (1 + 1e-12)) : 0, check_every = nren / 100 + 1;
    int stop = 0;
    c.t = sc->t_start;
    for (long k = 0; k < nout && st == CL_OK && !stop; k++) {
        /* Output times from the index, not by accumulation, so the last one is exactly t_end. */
        double tout = k == nout - 1 ? sc->t_end : sc->t_start + span * (double)k / (double)(nout - 1);
        /* Re-orthonormalisations up to tout (times from the index too). */
        while (k > 0 && st == CL_OK && jren <= nren) {
            double tr = sc->t_start + tau * (double)jren;
            if (tr > tout * (1 + 1e-15) + 1e-300) {
                break;
            }
            if ((st = advance_to(&c, tr)) != CL_OK) {
                break;
            }
            if (L->has_energy) { /* an exact stop on the true trajectory: check the energy */
                double E = cl_model_energy(&c.m, c.y);
                mb->max_rel = fmax(mb->max_rel, fabs(c.e0 != 0.0 ? (E - c.e0) / fabs(c.e0) : E - c.e0));
            }
            double tprev = sc->t_start + tau * (double)(jren - 1);
            int counting = tprev >= c.t_tr - 1e-12 * (1 + fabs(c.t_tr));
            int rc = cl_lyap_renormalize(ly, tprev, c.t, c.y, counting);
            if (rc != 0) {
                st = cl_error_set(e, rc == -2 ? CL_ERR_NOMEM : CL_ERR_SOLVER,
                                  "re-orthonormalisation at t = %.17g failed: the tangent vectors degenerated", c.t);
                break;
            }
            st = c.eng->reset(c.s, c.t, c.y, e);
            jren++;
            if (st == CL_OK && counting && sc->lyap_target > 0 && jren % check_every == 0 &&
                cl_lyap_count(ly) >= 2 * sc->lyap_blocks) {
                double lam[CL_MAX_DIM], err[CL_MAX_DIM];
                cl_lyap_estimate(ly, lam, err);
                if (err[0] <= sc->lyap_target) {
                    stop = 1;
                    mb->t_stopped = c.t;
                    break;
                }
            }
        }
        if (st != CL_OK || stop) {
            break;
        }
        if (k > 0 && c.t < tout && (st = advance_to(&c, tout)) != CL_OK) {
            break;
        }
        if (need_samples && c.t >= c.t_tr) {
            st = sample(&c, o, is_single, (double)k / (double)(nout - 1));
        }
    }
    if (st == CL_OK && ly) {
        st = lyap_rows(&c, ly, value);
    }
    c.eng->stats(c.s, &mb->stats);
    c.eng->free(c.s);
    cl_lyap_free(ly);
    mb->t_reached = c.t;
    return mb->st = st;
}

struct tables {
    struct cl_h5_table *traj, *sect, *bif, *sep, *sens, *lyap, *hist;
};

static void add_stats(struct cl_stats *a, const struct cl_stats *b)
{
    a->steps += b->steps;
    a->attempts += b->attempts;
    a->failed += b->failed;
    a->conv_failed += b->conv_failed;
    a->rhs_evals += b->rhs_evals;
    a->jac_evals += b->jac_evals;
    a->root_evals += b->root_evals;
    a->crossings += b->crossings;
    a->grazing += b->grazing;
    a->suspect += b->suspect;
    a->last_step = b->last_step;
}

/* Fold a finished member into the result and write its rows, in member order. */
static enum cl_status collect(const struct cl_scene *sc, int i, struct member *mb, struct tables *T,
                              struct rowbuf *ref, struct cl_run_result *r, struct cl_error *e)
{
    enum cl_status st;
    r->t_reached = fmax(r->t_reached, mb->t_reached);
    add_stats(&r->stats, &mb->stats);
    if (i == 0) {
        r->e0 = mb->e0;
        snprintf(r->output_note, sizeof r->output_note, "%s", mb->note);
        r->exact_outputs = mb->exact;
    }
    r->max_rel_energy_error = fmax(r->max_rel_energy_error, mb->max_rel);
    r->max_balance_error = fmax(r->max_balance_error, mb->max_bal);
    r->max_residual = fmax(r->max_residual, mb->max_res);
    r->duplicates += mb->dup;
    r->direction_breaks += mb->breaks;
    if (mb->st != CL_OK) {
        *e = mb->err;
        if (sc->sweep_n) {
            char msg[sizeof e->msg];
            snprintf(msg, sizeof msg, "sweep member %d (%.90s = %.17g): %.800s", i, sc->sweep_key,
                     sc->sweep_values[i], mb->err.msg);
            snprintf(e->msg, sizeof e->msg, "%s", msg);
        }
        /* keep the failed member's rows up to its failure too */
        struct cl_error e2 = {CL_OK, ""};
        rb_drain(&mb->traj, T->traj, &e2);
        rb_drain(&mb->sect, T->sect, &e2);
        rb_drain(&mb->bif, T->bif, &e2);
        rb_drain(&mb->hist, T->hist, &e2);
        return mb->st;
    }
    r->rows += mb->traj.n;
    r->section_rows += mb->sect.n;
    r->bif_rows += mb->bif.n;
    if ((st = rb_drain(&mb->traj, T->traj, e)) != CL_OK || (st = rb_drain(&mb->sect, T->sect, e)) != CL_OK ||
        (st = rb_drain(&mb->bif, T->bif, e)) != CL_OK || (st = rb_drain(&mb->lyap, T->lyap, e)) != CL_OK ||
        (st = rb_drain(&mb->hist, T->hist, e)) != CL_OK) {
        return st;
    }
    if (sc->lyap_k > 0 && (i == 0 || mb->lambda[0] > r->lyap1_max)) {
        r->lyap1_max = mb->lambda[0];
        r->lyap1_argmax = i;
    }
    if (sc->lyap_k > 0 && (i == 0 || mb->lambda[0] < r->lyap1_min)) {
        r->lyap1_min = mb->lambda[0];
    }
    if (i == 0) {
        memcpy(r->lambda, mb->lambda, sizeof r->lambda);
        memcpy(r->lambda_err, mb->lambda_err, sizeof r->lambda_err);
        r->lyap_time = mb->lyap_time;
        r->t_stopped = mb->t_stopped;
    }
    if (sc->sens_threshold > 0) {
        if (i == 0) {
            *ref = mb->states;
            mb->states.d = NULL;
            return CL_OK;
        }
        int dim = sc->sys->dim, nc = dim + 1;
        double row[4], tcross = sc->t_end, d0 = 0, prev_d = 0, prev_t = 0;
        int reached = 0;
        for (long j = 0; j < mb->states.n && j < ref->n; j++) {
            const double *a = mb->states.d + j * nc, *b = ref->d + j * nc;
            double d2 = 0;
            for (int q = 1; q <= dim; q++) {
                d2 += (a[q] - b[q]) * (a[q] - b[q]);
            }
            double d = sqrt(d2);
            if (j == 0) {
                d0 = d;
            }
            if (!reached && d >= sc->sens_threshold) {
                reached = 1;
                tcross = a[0];
                if (j > 0 && prev_d > 0 && d > prev_d) {
                    /* separations grow exponentially: interpolate log d linearly between samples */
                    double w = (log(sc->sens_threshold) - log(prev_d)) / (log(d) - log(prev_d));
                    tcross = prev_t + w * (a[0] - prev_t);
                }
            }
            prev_d = d;
            prev_t = a[0];
            row[0] = sc->sweep_values[i];
            row[1] = a[0];
            row[2] = d;
            if ((st = cl_h5_table_append(T->sep, row, e)) != CL_OK) {
                return st;
            }
        }
        row[0] = sc->sweep_values[i];
        row[1] = d0;
        row[2] = tcross;
        row[3] = reached;
        if ((st = cl_h5_table_append(T->sens, row, e)) != CL_OK) {
            return st;
        }
        r->sens_n++;
        if (reached && (isnan(r->sens_first_t) || tcross < r->sens_first_t)) {
            r->sens_first_t = tcross;
        }
        free(mb->states.d);
        mb->states.d = NULL;
    }
    return CL_OK;
}

static enum cl_status create_tables(struct cl_h5 *h, const struct cl_scene *sc, const struct layouts *L,
                                    struct tables *T, struct cl_error *e)
{
    memset(T, 0, sizeof *T);
    if (sc->out_trajectory &&
        !(T->traj = cl_h5_table_create(h, "/trajectory", L->traj.ncol, L->traj.cols, L->traj.units,
                                       L->has_energy ? "state at the output times, energy and its error"
                                                     : "state at the output times", 1024, e))) {
        return e->code;
    }
    if (sc->has_section &&
        !(T->sect = cl_h5_table_create(h, "/section", L->sect.ncol, L->sect.cols, L->sect.units,
                                       "crossings of the section surface: time, state on the surface, direction (+1 up, -1 down)",
                                       1024, e))) {
        return e->code;
    }
    if (sc->has_bif &&
        !(T->bif = cl_h5_table_create(h, "/bifurcation", L->bif.ncol, L->bif.cols, L->bif.units,
                                      "recorded coordinates at each crossing of the bifurcation surface after the transient",
                                      1024, e))) {
        return e->code;
    }
    if (sc->lyap_k > 0 &&
        (!(T->lyap = cl_h5_table_create(h, "/lyapunov", L->lyap.ncol, L->lyap.cols, L->lyap.units,
                                        "Lyapunov exponents lambda_1..k in QR order (largest first in the limit; finite-time estimates of nearly equal exponents may swap) and their error estimates, one row per run or sweep member",
                                        256, e)) ||
         !(T->hist = cl_h5_table_create(h, "/lyapunov_history", L->hist.ncol, L->hist.cols, L->hist.units,
                                        "running estimates lambda_i(t) = (1/(t - t0)) sum log R_ii at the re-orthonormalisations",
                                        1024, e)))) {
        return e->code;
    }
    if (sc->sens_threshold > 0 &&
        (!(T->sep = cl_h5_table_create(h, "/separation", L->sep.ncol, L->sep.cols, L->sep.units,
                                       "Euclidean distance in state space to member 0 at every output time", 1024, e)) ||
         !(T->sens = cl_h5_table_create(h, "/sensitivity", L->sens.ncol, L->sens.cols, L->sens.units,
                                        "per member: initial separation, first time it reached sensitivity.threshold (log-linear between output samples; time.end if never), reached (1/0)",
                                        256, e)))) {
        return e->code;
    }
    return CL_OK;
}

static enum cl_status close_tables(struct tables *T, enum cl_status st, struct cl_error *e)
{
    struct cl_h5_table *all[] = {T->traj, T->sect, T->bif, T->sep, T->sens, T->lyap, T->hist};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        enum cl_status cst = cl_h5_table_close(all[i], st == CL_OK ? e : NULL);
        if (st == CL_OK) {
            st = cst;
        }
    }
    memset(T, 0, sizeof *T);
    return st;
}

/* All members of the scene (one without a sweep), in parallel for sweeps. Members run into
 * their own buffers and are written in member order, so the file does not depend on the
 * number of threads or on scheduling. */
static enum cl_status integrate_all(const struct cl_scene *sc, const struct cl_run_opts *o, const struct layouts *L,
                                    struct tables *T, struct cl_run_result *r, struct cl_error *e)
{
    int n = sc->sweep_n ? sc->sweep_n : 1;
    int threads = o && o->threads > 0 ? o->threads : omp_get_max_threads();
    enum cl_status st = CL_OK;
    struct rowbuf ref = {0};
    if (threads > n) {
        threads = n;
    }
    r->members = n;
    r->threads = threads;
    r->sens_first_t = NAN;
    if (!sc->sweep_n) {
        struct member mb;
        memset(&mb, 0, sizeof mb);
        mb.traj.sink = T->traj;
        mb.sect.sink = T->sect;
        mb.bif.sink = T->bif;
        mb.hist.sink = T->hist;
        run_member(sc, 0.0, L, o, 1, &mb);
        st = collect(sc, 0, &mb, T, &ref, r, e);
        member_free(&mb);
        return st;
    }
    int chunk = 4 * threads;
    struct member *mbs = calloc((size_t)chunk, sizeof *mbs);
    if (!mbs) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    for (int c0 = 0; c0 < n && st == CL_OK; c0 += chunk) {
        int c1 = c0 + chunk < n ? c0 + chunk : n;
        memset(mbs, 0, (size_t)chunk * sizeof *mbs);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
        for (int i = c0; i < c1; i++) {
            struct cl_scene *msc = malloc(sizeof *msc);
            struct member *mb = &mbs[i - c0];
            if (!msc) {
                mb->st = cl_error_set(&mb->err, CL_ERR_NOMEM, "out of memory");
                continue;
            }
            if ((mb->st = cl_scene_member(sc, i, msc, &mb->err)) == CL_OK) {
                run_member(msc, sc->sweep_values[i], L, o, 0, mb);
            }
            free(msc);
        }
        for (int i = c0; i < c1; i++) {
            if (st == CL_OK) {
                st = collect(sc, i, &mbs[i - c0], T, &ref, r, e);
            }
            member_free(&mbs[i - c0]);
        }
        if (st == CL_OK && o && o->progress && o->progress((double)c1 / n, o->progress_user)) {
            st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted after %d of %d sweep members", c1, n);
        }
    }
    free(mbs);
    free(ref.d);
    return st;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static enum cl_status write_provenance(struct cl_h5 *h, const struct cl_scene *sc,
                                       const struct cl_run_result *r, int complete, struct cl_error *e)
{
    const struct cl_method *mt = sc->meth;
    char buf[256];
    time_t tt = time(NULL);
    struct tm tmv;
    gmtime_r(&tt, &tmv);
    strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tmv);
    struct {
        const char *name, *value;
    } strs[] = {
        {"scene_path", sc->path},
        {"scene_text", sc->text ? sc->text : ""},
        {"config", sc->config},
        {"chaoslab_version", CL_VERSION},
        {"git_revision", CL_GIT_REVISION},
        {"libraries", cl_versions_libs()},
        {"sundials_version", SUNDIALS_VERSION},
        {"sundials_build", CL_SUNDIALS_BUILD},
        {"gsl_version", GSL_VERSION},
        {"created_utc", buf},
        {"system", sc->sys->name},
        {"method", mt->name},
        {"method_alias", mt->alias ? mt->alias : ""},
        {"engine", cl_registry_engine_name(mt->engine)},
        {"step_mode", sc->dt > 0.0 ? "fixed" : "adaptive"},
        {"outputs", r->output_note},
    };
    for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++) {
        if (cl_h5_attr_string(h, "/", strs[i].name, strs[i].value, e) != CL_OK) {
            return e->code;
        }
    }
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    snprintf(buf, sizeof buf, "%u.%u.%u", maj, min, rel);
    if (cl_h5_attr_string(h, "/", "hdf5_version", buf, e) != CL_OK) {
        return e->code;
    }
    struct {
        const char *name;
        double v;
    } dbl[] = {
        {"rtol", sc->dt > 0.0 ? NAN : sc->rtol},
        {"atol", sc->dt > 0.0 ? NAN : sc->atol},
        {"dt", sc->dt},
        {"wall_time", r->wall},
        {"wall_time_min", r->wall_min},
        {"wall_time_max", r->wall_max},
        {"energy_initial", r->e0},
        {"max_energy_error", r->max_rel_energy_error},
        {"max_energy_balance_error", sc->out_work ? r->max_balance_error : NAN},
    };
    for (size_t i = 0; i < sizeof dbl / sizeof dbl[0]; i++) {
        if (isnan(dbl[i].v)) {
            continue; /* not applicable (no tolerances with fixed steps, no energy, no work) */
        }
        if (cl_h5_attr_double(h, "/", dbl[i].name, dbl[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    struct {
        const char *name;
        long v;
    } lng[] = {
        {"order", mt->q},
        {"embedded_order", mt->p},
        {"stages", mt->stages},
        {"steps", r->stats.steps},
        {"step_attempts", r->stats.attempts},
        {"failed_steps", r->stats.failed},
        {"rhs_evals", r->stats.rhs_evals},
        {"root_evals", r->stats.root_evals},
        {"crossings_found", r->stats.crossings},
        {"members", r->members},
        {"jac_evals", r->stats.jac_evals},
        {"repeats", r->repeats},
        {"complete", complete},
    };
    for (size_t i = 0; i < sizeof lng / sizeof lng[0]; i++) {
        if (cl_h5_attr_long(h, "/", lng[i].name, lng[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    return CL_OK;
}

/* Attributes of the analysis datasets. */
static enum cl_status write_analysis_attrs(struct cl_h5 *h, const struct cl_scene *sc,
                                           const struct cl_run_result *r, struct cl_error *e)
{
    static const char *dirs[] = {"down", "both", "up"};
    if (sc->has_section &&
        (cl_h5_attr_string(h, "/section", "surface", sc->section.text, e) != CL_OK ||
         cl_h5_attr_string(h, "/section", "direction", dirs[sc->section.direction + 1], e) != CL_OK)) {
        return e->code;
    }
    if (sc->has_bif &&
        (cl_h5_attr_string(h, "/bifurcation", "surface", sc->bif.text, e) != CL_OK ||
         cl_h5_attr_string(h, "/bifurcation", "direction", dirs[sc->bif.direction + 1], e) != CL_OK ||
         cl_h5_attr_double(h, "/bifurcation", "transient", sc->transient, e) != CL_OK)) {
        return e->code;
    }
    if (sc->has_section || sc->has_bif) {
        const char *obj = sc->has_section ? "/section" : "/bifurcation";
        if (cl_h5_attr_double(h, obj, "max_residual", r->max_residual, e) != CL_OK ||
            cl_h5_attr_long(h, obj, "duplicates_dropped", r->duplicates, e) != CL_OK ||
            cl_h5_attr_long(h, obj, "direction_breaks", r->direction_breaks, e) != CL_OK ||
            cl_h5_attr_long(h, obj, "tangencies_rejected", r->stats.grazing, e) != CL_OK ||
            (!cl_method_can(sc->meth, CL_CAP_ROOT_FINDING) &&
             cl_h5_attr_long(h, obj, "steps_that_may_hide_a_pair", r->stats.suspect, e) != CL_OK) ||
            cl_h5_attr_string(h, obj, "accuracy",
                              "each crossing re-integrated from the exact start of its step to the root "
                              "time, then one Henon step onto the surface; max_residual = max |surface(x)|",
                              e) != CL_OK) {
            return e->code;
        }
    }
    if (sc->sens_threshold > 0 &&
        cl_h5_attr_double(h, "/sensitivity", "threshold", sc->sens_threshold, e) != CL_OK) {
        return e->code;
    }
    if (sc->lyap_k > 0 &&
        (cl_h5_attr_string(h, "/lyapunov", "method", sc->lyap_method, e) != CL_OK ||
         cl_h5_attr_double(h, "/lyapunov", "tau", sc->lyap_tau, e) != CL_OK ||
         cl_h5_attr_string(h, "/lyapunov", "basis", sc->lyap_basis, e) != CL_OK ||
         cl_h5_attr_long(h, "/lyapunov", "seed", sc->lyap_seed, e) != CL_OK ||
         cl_h5_attr_double(h, "/lyapunov", "delta0", strcmp(sc->lyap_method, "two_trajectory") == 0 ? sc->lyap_delta0 : NAN, e) != CL_OK ||
         cl_h5_attr_double(h, "/lyapunov", "transient", sc->transient, e) != CL_OK ||
         cl_h5_attr_double(h, "/lyapunov", "counted_time_member0", r->lyap_time, e) != CL_OK ||
         cl_h5_attr_string(h, "/lyapunov", "error_estimate",
                           "max of (a) the standard error of the mean of lyapunov.blocks equal-time block exponents "
                           "(lambda(T) is their mean) and (b) |lambda(T) - lambda(T/2)|, which shows the slow "
                           "ln T / T convergence that block fluctuations miss", e) != CL_OK)) {
        return e->code;
    }
    if (sc->sweep_n &&
        (cl_h5_attr_string(h, "/", "sweep_key", sc->sweep_key, e) != CL_OK ||
         cl_h5_attr_string(h, "/", "sweep_values", sc->sweep_text, e) != CL_OK ||
         cl_h5_attr_long(h, "/", "sweep_members", sc->sweep_n, e) != CL_OK)) {
        return e->code;
    }
    return cl_h5_attr_long(h, "/", "threads", r->threads, e);
}

enum cl_status cl_run_scene(const struct cl_scene *sc, const struct cl_run_opts *o,
                            struct cl_run_result *r, struct cl_error *e)
{
    const char *out = o && o->out_path ? o->out_path : sc->out_file;
    int repeats = o && o->repeats > 0 ? o->repeats : 1;
    char tmp[CL_PATH_MAX + 32];
    enum cl_status st;
    double walls[1024] = {0};
    struct tables T = {0};

    memset(r, 0, sizeof *r);
    if (repeats > 1024) {
        repeats = 1024;
    }
    if ((st = check_target(out, e)) != CL_OK) {
        return st;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
    snprintf(cl_run_tmp, sizeof cl_run_tmp, "%s", tmp);
    /* The energy error column is relative unless some member starts with E0 = 0. */
    struct cl_model m;
    int e0_zero = 0;
    for (int i = 0; i < (sc->sweep_n ? sc->sweep_n : 1); i++) {
        struct cl_scene *msc = malloc(sizeof *msc);
        if (!msc || cl_scene_member(sc, i, msc, e) != CL_OK) {
            free(msc);
            return msc ? e->code : cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        }
        cl_scene_model(msc, &m);
        double y0[CL_MAX_DIM] = {0};
        memcpy(y0, msc->initial, sizeof y0);
        e0_zero |= cl_model_energy(&m, y0) == 0.0;
        free(msc);
    }
    cl_scene_model(sc, &m);
    struct layouts L;
    make_layouts(sc, &m, e0_zero, &L);

    struct cl_h5 *h = NULL;
    for (int rep = 0; rep < repeats; rep++) {
        if (h) {
            cl_h5_close(h, NULL);
        }
        memset(r, 0, sizeof *r);
        if (!(h = cl_h5_create(tmp, e))) {
            st = e->code;
            goto fail;
        }
        if ((st = create_tables(h, sc, &L, &T, e)) != CL_OK) {
            goto fail;
        }
        double t0 = now();
        st = integrate_all(sc, o, &L, &T, r, e);
        walls[rep] = now() - t0;
        if (T.traj) {
            r->rows = cl_h5_table_rows(T.traj);
        }
        if (T.sect) {
            r->section_rows = cl_h5_table_rows(T.sect);
        }
        if (T.bif) {
            r->bif_rows = cl_h5_table_rows(T.bif);
        }
        if ((st = close_tables(&T, st, e)) != CL_OK) {
            goto fail;
        }
    }
    r->repeats = repeats;
    qsort(walls, (size_t)repeats, sizeof walls[0], cmp_double);
    r->wall_min = walls[0];
    r->wall_max = walls[repeats - 1];
    r->wall = repeats % 2 ? walls[repeats / 2] : 0.5 * (walls[repeats / 2 - 1] + walls[repeats / 2]);
    if ((st = write_provenance(h, sc, r, 1, e)) != CL_OK || (st = write_analysis_attrs(h, sc, r, e)) != CL_OK) {
        goto fail;
    }
    if (e0_zero && sc->out_trajectory &&
        (st = cl_h5_attr_string(h, "/trajectory", "energy_error",
                                "absolute E - E0: the relative error is undefined because E0 = 0", e)) != CL_OK) {
        goto fail;
    }
    st = cl_h5_close(h, e);
    h = NULL;
    if (st != CL_OK) {
        goto fail;
    }
    if (rename(tmp, out) != 0) {
        st = cl_error_set(e, CL_ERR_IO, "%s: cannot move the finished file into place: %s", out,
                          strerror(errno));
        goto fail;
    }
    cl_run_tmp[0] = '\0';
    return CL_OK;
fail:
    close_tables(&T, st, NULL); /* flushes what was computed */
    if (h && (st == CL_ERR_SOLVER || st == CL_ERR_INTERRUPTED)) {
        /* The run stopped part-way: keep what it computed, beside the target and marked
         * incomplete; an existing file at the target stays as it was. */
        char inc[CL_PATH_MAX + 32];
        struct cl_error e2 = {CL_OK, ""};
        size_t n = strlen(out);
        snprintf(inc, sizeof inc, "%.*s.incomplete.h5", (int)(n > 3 && strcmp(out + n - 3, ".h5") == 0 ? n - 3 : n), out);
        r->repeats = 1;
        r->wall = r->wall_min = r->wall_max = walls[0];
        if (write_provenance(h, sc, r, 0, &e2) == CL_OK && write_analysis_attrs(h, sc, r, &e2) == CL_OK &&
            cl_h5_attr_string(h, "/", "error", e->msg, &e2) == CL_OK &&
            cl_h5_attr_double(h, "/", "t_reached", r->t_reached, &e2) == CL_OK && cl_h5_close(h, &e2) == CL_OK &&
            rename(tmp, inc) == 0) {
            size_t len = strlen(e->msg);
            if (sc->sweep_n) {
                snprintf(e->msg + len, sizeof e->msg - len,
                         "; the members before it, and this one up to its failure, are in %s (marked incomplete)", inc);
            } else {
                snprintf(e->msg + len, sizeof e->msg - len, "; what was computed up to t = %.10g is in %s (marked incomplete)",
                         r->t_reached, inc);
            }
            cl_run_tmp[0] = '\0';
            return st;
        }
        h = NULL;
    }
    if (h) {
        cl_h5_close(h, NULL);
    }
    unlink(tmp);
    cl_run_tmp[0] = '\0';
    char *at = strstr(e->msg, tmp);
    if (at) { /* name the target, not the temporary file that no longer exists */
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "%.*s%s%s", (int)(at - e->msg), e->msg, out, at + strlen(tmp));
        snprintf(e->msg, sizeof e->msg, "%s", msg);
    }
    return st;
}
