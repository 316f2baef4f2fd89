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

const char *cl_version(void)
{
    return CL_VERSION " (git " CL_GIT_REVISION ")";
}

const char *cl_versions_libs(void)
{
    static char buf[160];
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    snprintf(buf, sizeof buf, "SUNDIALS %s (Debian binary package), GSL %s, HDF5 %u.%u.%u",
             SUNDIALS_VERSION, GSL_VERSION, maj, min, rel);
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
    if (sc->dt > 0.0) {
        return 1;
    }
    return sc->meth->engine == CL_ENGINE_ARKODE_ERK && sc->meth->q - 1 > 5;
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
    struct layout traj, sect, bif, sep, sens;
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
    struct layout *all[] = {&L->traj, &L->sect, &L->bif, &L->sep, &L->sens};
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
    struct cl_stats stats;
    double e0, max_rel, max_bal, max_res;
    long dup, breaks;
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
}

static enum cl_status run_member(const struct cl_scene *sc, double value, const struct layouts *L,
                                 const struct cl_run_opts *o, int is_single, struct member *mb)
{
    struct cl_error *e = &mb->err;
    struct cl_model m;
    struct cl_surface surf[CL_MAX_SURFACES];
    int nsurf = 0, isect = -1, ibif = -1;
    cl_scene_model(sc, &m);
    if (sc->has_section) {
        isect = nsurf;
        surf[nsurf++] = sc->section;
    }
    if (sc->has_bif) {
        ibif = nsurf;
        surf[nsurf++] = sc->bif;
    }
    const struct cl_engine *eng = cl_registry_engine(sc->meth->engine);
    struct cl_integrator_opts io = {sc->rtol, sc->atol, sc->dt, sc->max_steps, want_exact(sc), sc->h0, nsurf, surf};
    int sens = sc->sens_threshold > 0;
    int need_samples = sc->out_trajectory || sens;
    long nout = need_samples ? sc->samples : 2;
    double y[CL_MAX_DIM + 1] = {0}, row[CL_MAX_DIM + 10];
    int off = L->swept;
    row[0] = value;
    memcpy(y, sc->initial, (size_t)sc->sys->dim * sizeof *y);
    double e0 = cl_model_energy(&m, y), t_tr = sc->t_start + sc->transient;
    mb->e0 = e0;
    mb->exact = io.exact_outputs;
    mb->traj.ncol = L->traj.ncol;
    mb->sect.ncol = L->sect.ncol;
    mb->bif.ncol = L->bif.ncol;
    mb->states.ncol = sc->sys->dim + 1;

    void *s = eng->create(&m, sc->meth, &io, sc->t_start, y, e);
    if (!s) {
        return mb->st = e->code;
    }
    snprintf(mb->note, sizeof mb->note, "%s", eng->output_note(s));
    enum cl_status st = CL_OK;
    double t = sc->t_start, span = sc->t_end - sc->t_start;
    int last_dir[CL_MAX_SURFACES] = {0};
    double last_t[CL_MAX_SURFACES] = {0};
    for (long k = 0; k < nout && st == CL_OK; k++) {
        /* Output times from the index, not by accumulation, so the last one is exactly t_end. */
        double tout = k == nout - 1 ? sc->t_end : sc->t_start + span * (double)k / (double)(nout - 1);
        while (k > 0 && (st = eng->advance(s, tout, &t, y, e)) == CL_OK) {
            struct cl_crossing c;
            if (!eng->crossing(s, &c)) {
                break;
            }
            int q = c.surface;
            /* Directions must alternate on a continuous trajectory: the same direction twice at
             * the same time is one crossing reported twice; at different times, one was missed. */
            if (last_dir[q] == c.direction) {
                if (fabs(c.t - last_t[q]) <= 1e-9 * (1.0 + fabs(c.t))) {
                    mb->dup++;
                    continue;
                }
                mb->breaks++;
            }
            last_dir[q] = c.direction;
            last_t[q] = c.t;
            if ((surf[q].direction != 0 && c.direction != surf[q].direction) || c.t < t_tr) {
                continue;
            }
            mb->max_res = fmax(mb->max_res, c.residual);
            if (L->has_energy) { /* crossings lie on the true trajectory: check the energy there too */
                double E = cl_model_energy(&m, c.y);
                double b = L->with_work ? E - e0 - c.y[m.sys->dim] : 0.0;
                mb->max_rel = fmax(mb->max_rel, fabs(e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0));
                mb->max_bal = fmax(mb->max_bal, fabs(b));
            }
            if (q == isect) {
                row[off] = c.t;
                memcpy(row + off + 1, c.y, (size_t)sc->sys->dim * sizeof *row);
                row[off + 1 + sc->sys->dim] = c.direction;
                st = rb_push(&mb->sect, row, e);
            } else if (q == ibif) {
                for (int i = 0; i < sc->bif_nrecord; i++) {
                    row[off + i] = sc->bif_record[i] < sc->sys->dim ? c.y[sc->bif_record[i]] : c.t;
                }
                st = rb_push(&mb->bif, row, e);
            }
            if (st != CL_OK) {
                break;
            }
        }
        if (st != CL_OK || !need_samples || t < t_tr) {
            continue;
        }
        int n = off;
        row[n++] = t;
        for (int i = 0; i < m.sys->dim; i++) {
            row[n++] = y[i];
        }
        if (L->with_work) {
            row[n++] = y[m.sys->dim];
        }
        if (L->has_energy) {
            double E = cl_model_energy(&m, y);
            double err = e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0;
            row[n++] = E;
            row[n++] = err;
            mb->max_rel = fmax(mb->max_rel, fabs(err));
            if (L->with_work) {
                double b = E - e0 - y[m.sys->dim];
                row[n++] = b;
                mb->max_bal = fmax(mb->max_bal, fabs(b));
            }
        }
        if (is_single && o && o->sample) {
            o->sample(row + off, n - off, o->sample_user);
        }
        if (sc->out_trajectory) {
            st = rb_push(&mb->traj, row, e);
        }
        if (st == CL_OK && sens) {
            st = rb_push(&mb->states, row + off, e);
        }
        if (st == CL_OK && is_single && o && o->progress &&
            o->progress((double)k / (double)(nout - 1), o->progress_user)) {
            st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted at t = %.17g", t);
        }
    }
    eng->stats(s, &mb->stats);
    eng->free(s);
    return mb->st = st;
}

struct tables {
    struct cl_h5_table *traj, *sect, *bif, *sep, *sens;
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
    a->last_step = b->last_step;
}

/* Fold a finished member into the result and write its rows, in member order. */
static enum cl_status collect(const struct cl_scene *sc, int i, struct member *mb, struct tables *T,
                              struct rowbuf *ref, struct cl_run_result *r, struct cl_error *e)
{
    enum cl_status st;
    if (mb->st != CL_OK) {
        *e = mb->err;
        if (sc->sweep_n) {
            char msg[sizeof e->msg];
            snprintf(msg, sizeof msg, "sweep member %d (%.90s = %.17g): %.800s", i, sc->sweep_key,
                     sc->sweep_values[i], mb->err.msg);
            snprintf(e->msg, sizeof e->msg, "%s", msg);
        }
        return mb->st;
    }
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
    r->rows += mb->traj.n;
    r->section_rows += mb->sect.n;
    r->bif_rows += mb->bif.n;
    if ((st = rb_drain(&mb->traj, T->traj, e)) != CL_OK || (st = rb_drain(&mb->sect, T->sect, e)) != CL_OK ||
        (st = rb_drain(&mb->bif, T->bif, e)) != CL_OK) {
        return st;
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
    struct cl_h5_table *all[] = {T->traj, T->sect, T->bif, T->sep, T->sens};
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
                run_member(msc, sc->sweep_values[i], L, NULL, 0, mb);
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
                                       const struct cl_run_result *r, struct cl_error *e)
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
        {"complete", 1},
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
    double walls[1024];
    struct tables T = {0};

    memset(r, 0, sizeof *r);
    if (repeats > 1024) {
        repeats = 1024;
    }
    if ((st = check_target(out, e)) != CL_OK) {
        return st;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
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
    if ((st = write_provenance(h, sc, r, e)) != CL_OK || (st = write_analysis_attrs(h, sc, r, e)) != CL_OK) {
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
    return CL_OK;
fail:
    close_tables(&T, st, NULL);
    if (h) {
        cl_h5_close(h, NULL);
    }
    unlink(tmp);
    return st;
}
