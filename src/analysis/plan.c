/* plan.c - the plan of a scene: which analyses it asks for (in registry order), their tables with
 * their columns and units (the swept keys' columns first), the surfaces of section, and what the
 * analyses need of the integration. Built once per scene; the run, the cost estimate and the
 * journal read it. */
#include "analysis/analysis.h"
#include "system/model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_plan_table_col(struct cl_table_spec *t, const char *name, const char *unit)
{
    if (t->ncol < CL_COLS_MAX) {
        t->cols[t->ncol] = name;
        t->units[t->ncol++] = unit;
    }
}

void cl_plan_table_state(struct cl_table_spec *t, const struct cl_system *s, int i)
{
    if (t->ncol < CL_COLS_MAX) {
        t->angle[t->ncol] = cl_system_angle(s, i) != CL_ANGLE_NONE;
    }
    cl_plan_table_col(t, s->state_names[i], s->state_units[i]);
}

struct unit_of {
    const char *key;  /* the full key looked for */
    const char *unit; /* its unit, when found */
};

static int unit_of_key(const struct cl_syskey *k, void *user)
{
    struct unit_of *u = user;
    if (strcmp(k->name, u->key) != 0) {
        return 0;
    }
    u->unit = k->unit;
    return 1;
}

const char *cl_plan_sweep_unit(const struct cl_scene *sc, int j)
{
    const char *key = sc->sweep_keys[j];
    struct unit_of u = {key, NULL};
    if (cl_system_keys(sc->sys, unit_of_key, &u) && u.unit && u.unit[0]) {
        return u.unit; /* initial.*, parameters.*, effect parameters */
    }
    const char *dot = strchr(key, '.');
    const char *name = dot ? dot + 1 : key;
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        if (strcmp(k->name, name) == 0 && strncmp(key, k->group, strlen(k->group)) == 0) {
            return k->unit[0] ? k->unit : "1";
        }
    }
    return "1";
}

void cl_plan_swept_cols(const struct cl_plan *P, struct cl_table_spec *t)
{
    for (int k = 0; k < P->swept; k++) {
        cl_plan_table_col(t, P->sc->sweep_keys[k], cl_plan_sweep_unit(P->sc, k));
    }
}

enum cl_status cl_plan_make(const struct cl_scene *sc, struct cl_plan *P, struct cl_error *e)
{
    struct cl_model m;
    memset(P, 0, sizeof *P);
    P->sc = sc;
    P->swept = sc->sweep_n ? sc->sweep_nkeys : 0;
    /* The energy error column is relative unless some member starts with E0 = 0. */
    for (int i = 0; i < (sc->sweep_n ? sc->sweep_n : 1); i++) {
        struct cl_scene *msc = malloc(sizeof *msc);
        enum cl_status st = msc ? cl_scene_member(sc, i, msc, e) : CL_ERR_NOMEM;
        if (st == CL_ERR_SOLVER) { /* a member without a value for a key: it fails when it runs */
            free(msc);
            continue;
        }
        if (st != CL_OK) {
            free(msc);
            return msc ? e->code : cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        }
        cl_model_from_scene(msc, &m);
        double y0[CL_MAX_DIM] = {0};
        memcpy(y0, msc->initial, sizeof y0);
        P->e0_zero |= cl_model_energy(&m, y0) == 0.0;
        free(msc);
    }
    cl_model_from_scene(sc, &m);
    P->has_energy = cl_model_has_energy(&m);
    P->with_work = m.with_work;
    P->time_unit = strcmp(sc->sys->time_name, "t") == 0 ? "s" : "1";
    P->sample_ncol = 1 + sc->sys->dim + P->with_work + (P->has_energy ? 2 + P->with_work : 0);
    for (int i = 0; cl_analyses[i]; i++) {
        if (!cl_analyses[i]->wanted(sc)) {
            continue;
        }
        if (P->n_an == CL_ANALYSES_MAX) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: more than %d analyses", sc->path, CL_ANALYSES_MAX);
        }
        int a = P->n_an++;
        P->an[a] = cl_analyses[i];
        enum cl_status st = P->an[a]->plan ? P->an[a]->plan(P, a, e) : CL_OK;
        if (st != CL_OK) {
            return st;
        }
    }
    return CL_OK;
}

/* ---- the rows shared by several analyses' estimates ---- */

/* Output times at or after the transient (run.c: a sample is taken when t >= time.start +
 * time.transient; output k is at time.start + span k/(samples - 1), the last exactly time.end). */
static double samples_kept(const struct cl_scene *sc)
{
    long nout = sc->samples;
    double span = sc->t_end - sc->t_start, t_tr = sc->t_start + sc->transient;
    if (nout < 2 || sc->transient <= 0) {
        return (double)(nout < 2 ? 0 : nout);
    }
#define TOUT(k) ((k) == nout - 1 ? sc->t_end : sc->t_start + span * (double)(k) / (double)(nout - 1))
    double g = ceil(sc->transient * (double)(nout - 1) / span);
    long k0 = g < 0 ? 0 : g > (double)nout ? nout : (long)g;
    while (k0 > 0 && TOUT(k0 - 1) >= t_tr) {
        k0--;
    }
    while (k0 < nout && TOUT(k0) < t_tr) {
        k0++;
    }
#undef TOUT
    return (double)(nout - k0);
}

void cl_plan_rows_samples(const struct cl_scene *sc, struct cl_estimate *r)
{
    r->n = samples_kept(sc);
    snprintf(r->why, sizeof r->why, "time.samples = %ld output times%s", sc->samples,
             r->n < (double)sc->samples ? " (those in time.transient dropped)" : "");
}

void cl_plan_rows_crossings(struct cl_estimate *r)
{
    r->n = 0;
    r->kind = CL_COST_UNKNOWN;
    snprintf(r->why, sizeof r->why, "one row per crossing: not known before the integration");
}

long cl_plan_collect_rows(const struct cl_collect *C, const char *ds)
{
    for (int a = 0; a < C->P->n_an; a++) {
        for (int j = 0; j < C->P->ntab[a]; j++) {
            if (C->P->tab[a][j].dataset && strcmp(C->P->tab[a][j].dataset, ds) == 0) {
                return C->nrows[a][j];
            }
        }
    }
    return -1;
}
