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

struct layout {
    int ncol;
    const char *cols[CL_MAX_DIM + 8];
    const char *units[CL_MAX_DIM + 8];
    int has_energy, with_work;
};

static void make_layout(const struct cl_model *m, int e0_zero, struct layout *L)
{
    const struct cl_system *s = m->sys;
    int n = 0;
    L->cols[n] = s->time_name;
    L->units[n++] = strcmp(s->time_name, "t") == 0 ? "s" : "1";
    for (int i = 0; i < s->dim; i++) {
        L->cols[n] = s->state_names[i];
        L->units[n++] = s->state_units[i];
    }
    L->has_energy = cl_model_has_energy(m);
    L->with_work = m->with_work;
    if (L->with_work) {
        L->cols[n] = "work";
        L->units[n++] = "J";
    }
    if (L->has_energy) {
        L->cols[n] = "energy";
        L->units[n++] = "J";
        L->cols[n] = e0_zero ? "energy_abs_error" : "energy_rel_error";
        L->units[n++] = e0_zero ? "J" : "1";
        if (L->with_work) {
            L->cols[n] = "energy_balance_error";
            L->units[n++] = "J";
        }
    }
    L->ncol = n;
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

struct one_run {
    struct cl_h5 *h;
    struct cl_h5_table *traj;
};

/* One integration from the scene's initial state, writing rows into r->traj when non-NULL. */
static enum cl_status integrate_once(const struct cl_scene *sc, const struct cl_run_opts *o,
                                     struct cl_h5_table *traj, struct cl_run_result *res,
                                     struct cl_error *e)
{
    struct cl_model m;
    cl_scene_model(sc, &m);
    const struct cl_engine *eng = cl_registry_engine(sc->meth->engine);
    struct cl_integrator_opts io = {sc->rtol, sc->atol, sc->dt, sc->max_steps, want_exact(sc)};
    double y[CL_MAX_DIM + 1] = {0}, row[CL_MAX_DIM + 8];
    memcpy(y, sc->initial, (size_t)sc->sys->dim * sizeof *y);
    double e0 = cl_model_energy(&m, y);
    struct layout L;
    make_layout(&m, e0 == 0.0, &L);
    res->e0 = e0;
    res->max_rel_energy_error = 0.0;
    res->max_balance_error = 0.0;
    res->exact_outputs = io.exact_outputs;

    double t0 = now();
    void *s = eng->create(&m, sc->meth, &io, sc->t_start, y, e);
    if (!s) {
        return e->code;
    }
    snprintf(res->output_note, sizeof res->output_note, "%s", eng->output_note(s));
    enum cl_status st = CL_OK;
    double t = sc->t_start, span = sc->t_end - sc->t_start;
    for (long k = 0; k < sc->samples; k++) {
        /* Output times from the index, not by accumulation, so the last one is exactly t_end. */
        double tout = k == sc->samples - 1 ? sc->t_end
                                           : sc->t_start + span * (double)k / (double)(sc->samples - 1);
        if (k > 0 && (st = eng->advance(s, tout, &t, y, e)) != CL_OK) {
            break;
        }
        res->t_reached = t;
        int n = 0;
        row[n++] = t;
        for (int i = 0; i < m.sys->dim; i++) {
            row[n++] = y[i];
        }
        if (L.with_work) {
            row[n++] = y[m.sys->dim];
        }
        if (L.has_energy) {
            double E = cl_model_energy(&m, y);
            double err = e0 != 0.0 ? (E - e0) / fabs(e0) : E - e0;
            row[n++] = E;
            row[n++] = err;
            if (fabs(err) > res->max_rel_energy_error) {
                res->max_rel_energy_error = fabs(err);
            }
            if (L.with_work) {
                double b = E - e0 - y[m.sys->dim];
                row[n++] = b;
                if (fabs(b) > res->max_balance_error) {
                    res->max_balance_error = fabs(b);
                }
            }
        }
        if (o && o->sample) {
            o->sample(row, n, o->sample_user);
        }
        if (traj && (st = cl_h5_table_append(traj, row, e)) != CL_OK) {
            break;
        }
        if (o && o->progress &&
            o->progress((double)k / (double)(sc->samples - 1), o->progress_user)) {
            st = cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted at t = %.17g", t);
            break;
        }
    }
    if (st == CL_OK && traj) {
        st = cl_h5_table_flush(traj, e);
    }
    res->wall = now() - t0;
    eng->stats(s, &res->stats);
    eng->free(s);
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
        {"jac_evals", r->stats.jac_evals},
        {"repeats", r->repeats},
        {"complete", 1},
    };
    for (size_t i = 0; i < sizeof lng / sizeof lng[0]; i++) {
        if (cl_h5_attr_long(h, "/", lng[i].name, lng[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    if (r->e0 == 0.0 && cl_h5_attr_string(h, "/trajectory", "energy_error",
                                           "absolute E - E0: the relative error is undefined because E0 = 0", e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

enum cl_status cl_run_scene(const struct cl_scene *sc, const struct cl_run_opts *o,
                            struct cl_run_result *r, struct cl_error *e)
{
    const char *out = o && o->out_path ? o->out_path : sc->out_file;
    int repeats = o && o->repeats > 0 ? o->repeats : 1;
    char tmp[CL_PATH_MAX + 32];
    enum cl_status st;
    double walls[1024];

    memset(r, 0, sizeof *r);
    if (repeats > 1024) {
        repeats = 1024;
    }
    if ((st = check_target(out, e)) != CL_OK) {
        return st;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", out, (long)getpid());
    struct cl_model m;
    cl_scene_model(sc, &m);
    double y0[CL_MAX_DIM] = {0};
    memcpy(y0, sc->initial, sizeof y0);
    struct layout L;
    make_layout(&m, cl_model_energy(&m, y0) == 0.0, &L);

    struct cl_h5 *h = NULL;
    for (int rep = 0; rep < repeats; rep++) {
        struct cl_h5_table *traj = NULL;
        if (h) {
            cl_h5_close(h, NULL);
        }
        if (!(h = cl_h5_create(tmp, e))) {
            st = e->code;
            goto fail;
        }
        if (sc->out_trajectory &&
            !(traj = cl_h5_table_create(h, "/trajectory", L.ncol, L.cols, L.units,
                                        L.has_energy ? "state at the output times, energy and its error"
                                                     : "state at the output times", 1024, e))) {
            st = e->code;
            goto fail;
        }
        st = integrate_once(sc, o, traj, r, e);
        enum cl_status cst = cl_h5_table_close(traj, st == CL_OK ? e : NULL);
        if (st == CL_OK) {
            st = cst;
        }
        if (st != CL_OK) {
            goto fail;
        }
        walls[rep] = r->wall;
    }
    r->repeats = repeats;
    qsort(walls, (size_t)repeats, sizeof walls[0], cmp_double);
    r->wall_min = walls[0];
    r->wall_max = walls[repeats - 1];
    r->wall = repeats % 2 ? walls[repeats / 2] : 0.5 * (walls[repeats / 2 - 1] + walls[repeats / 2]);
    r->rows = sc->out_trajectory ? sc->samples : 0;
    if ((st = write_provenance(h, sc, r, e)) != CL_OK) {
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
    if (h) {
        cl_h5_close(h, NULL);
    }
    unlink(tmp);
    return st;
}
