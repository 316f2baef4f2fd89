/* analysis/section.c - crossings of surfaces of section: /section (Poincare section: time, the
 * state on the surface, direction) and /bifurcation (chosen coordinates at each crossing after
 * the transient; with a sweep, a bifurcation diagram). The engines put every crossing on the
 * true trajectory and on the surface (engine.c); the run loop drops repeated ones and those in
 * the wrong direction or in the transient (run.c); these record what is left. */
#include "analysis/analysis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const *const dirs = cl_surface_directions; /* by direction + 1 */

/* ---- its keys: called by the scene's checks (scene/checks.c) with every analysis's, in registry order ---- */

/* Parse a surface with its direction (up|down|both) into S; *has = 1 when one is given. */
static int resolve_surface(const struct cl_scene *sc, const char *text, const char *dir, struct cl_surface *S,
                           int *has, char *what, size_t wl)
{
    if (!text[0]) {
        return 0;
    }
    S->direction = 0;
    for (int d = 0; d < 3; d++) {
        if (strcmp(dir, dirs[d]) == 0) {
            S->direction = d - 1;
        }
    }
    if (cl_surface_parse(sc->sys, text, S, what, wl) != 0) {
        return -1;
    }
    *has = 1;
    return 0;
}

/* section.surface with section.direction into sc->section. */
static enum cl_status section_check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    char what[768];
    if (resolve_surface(sc, sc->section_surface, sc->section_direction, &sc->section, &sc->has_section, what, sizeof what) != 0) {
        return cl_scene_refuse(sc, rd, "section.surface", what, e);
    }
    return CL_OK;
}

/* section.period and section.phase (cl_scene_resolve_strobe); with a sweep, those of every member,
 * before any work. */
static enum cl_status strobe_check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    char what[768];
    const char *key;
    if (cl_scene_resolve_strobe(sc, &key, what, sizeof what) != 0) {
        return cl_scene_refuse(sc, rd, key, what, e);
    }
    if (!sc->has_strobe || !sc->sweep_n) {
        return CL_OK;
    }
    struct cl_scene *m = malloc(sizeof *m); /* large */
    if (!m) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < sc->sweep_n; i++) {
        struct cl_error me = {CL_OK, ""};
        enum cl_status st = cl_scene_member(sc, i, m, &me);
        if (st != CL_OK && st != CL_ERR_SOLVER) { /* CL_ERR_SOLVER: a member without a value, failing when it runs */
            snprintf(what, sizeof what, "%s", me.msg);
            free(m);
            return cl_scene_refuse(sc, rd, "section.period", what, e);
        }
    }
    free(m);
    return CL_OK;
}

/* bifurcation.record: state names (or the time) into sc->bifurcation_record. */
static int check_bif_record(struct cl_scene *sc, char *what, size_t wl)
{
    const struct cl_system *sys = sc->sys;
    sc->bifurcation_nrecord = 0;
    if (!sc->has_bifurcation) {
        if (sc->bifurcation_record_text[0]) {
            snprintf(what, wl, "given without bifurcation.surface (expected a bifurcation surface too)");
            return -1;
        }
        return 0;
    }
    char parts[CL_MAX_DIM + 2][128];
    int m = sc->bifurcation_record_text[0] ? cl_sweep_split(sc->bifurcation_record_text, parts, CL_MAX_DIM + 1) : 0;
    if (m < 0) {
        snprintf(what, wl, "'%s' (expected state names separated by commas)", sc->bifurcation_record_text);
        return -1;
    }
    for (int i = 0; i < m; i++) {
        char *b = parts[i];
        cl_util_trim(b);
        int found = strcmp(b, sys->time_name) == 0 ? sys->dim : -1; /* the time: index dim */
        for (int j = 0; j < sys->dim; j++) {
            if (strcmp(b, sys->state_names[j]) == 0) {
                found = j;
            }
        }
        if (found < 0) {
            snprintf(what, wl, "'%.100s' is not a state of %s (expected some of %s, ...)", b, sys->name,
                     sys->state_names[0]);
            return -1;
        }
        sc->bifurcation_record[sc->bifurcation_nrecord++] = found;
    }
    if (m == 0) {
        for (int j = 0; j < sys->dim; j++) {
            sc->bifurcation_record[sc->bifurcation_nrecord++] = j;
        }
    }
    return 0;
}

/* bifurcation.surface with bifurcation.direction into sc->bifurcation, then bifurcation.record. */
static enum cl_status bif_check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    char what[768];
    if (resolve_surface(sc, sc->bifurcation_surface, sc->bifurcation_direction, &sc->bifurcation, &sc->has_bifurcation, what, sizeof what) != 0) {
        return cl_scene_refuse(sc, rd, "bifurcation.surface", what, e);
    }
    if (check_bif_record(sc, what, sizeof what) != 0) {
        return cl_scene_refuse(sc, rd, "bifurcation.record", what, e);
    }
    return CL_OK;
}

static void lead_cols(struct cl_plan *P, struct cl_table_spec *t)
{
    cl_plan_swept_cols(P, t);
}

static enum cl_status add_surface(struct cl_plan *P, int a, const struct cl_surface *S, struct cl_error *e)
{
    if (P->nsurf >= CL_MAX_SURFACES) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: more than %d surfaces of section", P->sc->path, CL_MAX_SURFACES);
    }
    P->surf_owner[P->nsurf] = a;
    P->surf[P->nsurf++] = *S;
    return CL_OK;
}

/* The accuracy attributes of the crossings, on the first crossing dataset of the scene. */
static enum cl_status crossing_attrs(struct cl_h5 *h, const char *obj, const struct cl_scene *sc,
                                     const struct cl_collect *C, struct cl_error *e)
{
    const struct cl_run_result *r = C->r;
    if (cl_h5_attr_double(h, obj, "max_residual", C->max_res, e) != CL_OK ||
        cl_h5_attr_long(h, obj, "duplicates_dropped", C->dup, e) != CL_OK ||
        cl_h5_attr_long(h, obj, "direction_breaks", C->breaks, e) != CL_OK ||
        cl_h5_attr_long(h, obj, "tangencies_rejected", r->stats.grazing, e) != CL_OK ||
        (!cl_method_can(sc->meth, CL_CAP_ROOT_FINDING) &&
         cl_h5_attr_long(h, obj, "steps_that_may_hide_a_pair", r->stats.suspect, e) != CL_OK) ||
        cl_h5_attr_string(h, obj, "accuracy",
                          "each crossing re-integrated from the exact start of its step to the root "
                          "time, then one Henon step onto the surface; max_residual = max |surface(x)|",
                          e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

/* The summary's crossings (section.surface, bifurcation.surface, one block for both): how many,
 * how accurately. Given by the first of the scene's crossing analyses. */
static void crossings_report(const struct cl_collect *C, struct cl_report *rep)
{
    const struct cl_scene *sc = C->P->sc;
    const struct cl_stats *t = &C->r->stats;
    long ns = cl_plan_collect_rows(C, "/section"), nb = cl_plan_collect_rows(C, "/bifurcation");
    char text[sizeof rep->line[0].text];
    /* a sweep's count is the total over its members (as the counters line's) */
    size_t n = sc->sweep_n ? (size_t)snprintf(text, sizeof text, "%ld found over all %d members", t->crossings, C->r->members)
                           : (size_t)snprintf(text, sizeof text, "%ld found", t->crossings);
    if (sc->has_section) {
        n += (size_t)snprintf(text + n, sizeof text - n, "; /section %ld (%s, %s)", ns, sc->section.text, sc->section_direction);
    }
    if (sc->has_bifurcation && n < sizeof text) {
        snprintf(text + n, sizeof text - n, "; /bifurcation %ld (%s, %s)", nb, sc->bifurcation.text, sc->bifurcation_direction);
    }
    cl_report_line(rep, "crossings", "%s", text);
    cl_report_line(rep, "", "max |surface(x)| = %.1e after refinement; %ld duplicates dropped, %ld direction breaks, "
                   "%ld tangencies rejected", C->max_res, C->dup, C->breaks, t->grazing);
    if (!cl_method_can(sc->meth, CL_CAP_ROOT_FINDING)) {
        cl_report_line(rep, "", "GSL: crossings by step-end sign changes; %ld steps had an extremum of the surface "
                       "function", t->suspect);
        cl_report_line(rep, "", "without a sign change and may hide a pair of crossings (ARKODE methods split such "
                       "steps)");
    }
}

/* The crossings' quality and /section's rows, by name (every crossing analysis). */
static void crossing_values(const struct cl_collect *C, struct cl_report *rep)
{
    long ns = cl_plan_collect_rows(C, "/section"), nb = cl_plan_collect_rows(C, "/bifurcation");
    if (ns >= 0) {
        cl_report_set(rep, "section_rows", (double)ns);
    }
    if (nb >= 0) {
        cl_report_set(rep, "bif_rows", (double)nb);
    }
    cl_report_set(rep, "max_residual", C->max_res);
    cl_report_set(rep, "duplicates", (double)C->dup);
    cl_report_set(rep, "direction_breaks", (double)C->breaks);
}

/* /section of either kind: [swept key], the time, the state (the caller adds more columns). */
static struct cl_table_spec *section_table(struct cl_plan *P, int a, const char *doc)
{
    const struct cl_system *s = P->sc->sys;
    struct cl_table_spec *t = &P->tab[a][P->ntab[a]++];
    t->dataset = "/section";
    t->doc = doc;
    t->block = 1024;
    t->member_rows = 1;
    lead_cols(P, t);
    cl_plan_table_col(t, s->time_name, P->time_unit);
    for (int i = 0; i < s->dim; i++) {
        cl_plan_table_state(t, s, i);
    }
    t->wrap = strcmp(P->sc->wrap_angles, "on") == 0; /* the angles wrapped as they are written (the rows keep them) */
    t->source = 1; /* verify: matched by the time, the state compared */
    t->time_col = P->swept;
    t->state_col = P->swept + 1;
    t->nstate = s->dim;
    return t;
}

/* Push a /section row: [swept values], t, the state, then direction when with_dir. */
static enum cl_status section_row(struct cl_member_run *c, int a, double t, const double *y, int with_dir,
                                  double dir, struct cl_error *e)
{
    double row[CL_COLS_MAX];
    int dim = c->sc->sys->dim;
    cl_member_lead(c->mb, row);
    row[c->off] = t;
    memcpy(row + c->off + 1, y, (size_t)dim * sizeof *row);
    if (with_dir) {
        row[c->off + 1 + dim] = dir;
    }
    return cl_rows_push(&c->mb->rows[a][0], row, e);
}

/* ---- /section ---- */

static int section_wanted(const struct cl_scene *sc)
{
    return sc->has_section;
}

static enum cl_status section_plan(struct cl_plan *P, int a, struct cl_error *e)
{
    struct cl_table_spec *t =
        section_table(P, a, "crossings of the section surface: time, state on the surface, direction (+1 up, -1 down)");
    cl_plan_table_col(t, "direction", "1");
    return add_surface(P, a, &P->sc->section, e);
}

static enum cl_status section_crossing(struct cl_member_run *c, int a, const struct cl_crossing *x,
                                       struct cl_error *e)
{
    return section_row(c, a, x->t, x->y, 1, x->direction, e);
}

static enum cl_status section_finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    (void)a;
    if (cl_h5_attr_string(h, "/section", "kind", "surface", e) != CL_OK ||
        cl_h5_attr_string(h, "/section", "surface", sc->section.text, e) != CL_OK ||
        cl_h5_attr_string(h, "/section", "direction", dirs[sc->section.direction + 1], e) != CL_OK) {
        return e->code;
    }
    return crossing_attrs(h, "/section", sc, C, e);
}

static void section_report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    (void)a;
    crossings_report(C, rep);
    crossing_values(C, rep);
}

/* One row per crossing: not known before the run. */
static void crossings_estimate(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                               struct cl_estimate *r)
{
    (void)P, (void)a, (void)j, (void)msc, (void)member;
    cl_plan_rows_crossings(r);
}

static const struct cl_doc_row section_outputs[] = {
    {"/section", "t, state, direction (+1/-1) at each recorded crossing; stroboscopic: t, state"},
    {NULL, NULL},
};

static const struct cl_figure section_figures[] = {
    {"/section", "section.gp", "section", 0, "Poincare or stroboscopic section"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_section = {
    .name = "section",
    .doc = "/section: Poincare section, every crossing of section.surface on the true trajectory",
    .wanted = section_wanted,
    .traits = CL_AN_RESULT | CL_AN_NO_TRAJECTORY | CL_AN_CROSSINGS,
    .key = "section.surface",
    .check = section_check,
    .plan = section_plan,
    .at_crossing = section_crossing,
    .finish = section_finish,
    .estimate_rows = crossings_estimate,
    .report = section_report,
    .list_doc = "section.surface = \"gamma = 0\", section.direction = up|down|both: Poincare\n"
                "crossings by ARKODE/CVODE root finding, refined onto the true trajectory",
    .outputs_doc = section_outputs,
    .figures = section_figures,
    .exact_points = "crossings",
};

/* ---- /section, stroboscopic: the state once per period, t = t0 + phase + k period ---- */

static int strobe_wanted(const struct cl_scene *sc)
{
    return sc->has_strobe;
}

static enum cl_status strobe_plan(struct cl_plan *P, int a, struct cl_error *e)
{
    (void)e;
    section_table(P, a, "stroboscopic section: the state at t = time.start + phase + k*period, k = 0, 1, ... (exact stops)");
    P->exact_stops = 1; /* the engine ends a step on every record time: no interpolation */
    return CL_OK;
}

struct strobe {
    long k; /* index of the next record */
};

/* The record time of index k, from the index (not by accumulation). */
static double strobe_time(const struct cl_scene *sc, long k)
{
    return sc->t_start + sc->section_phase + (double)k * sc->section_period;
}

static enum cl_status strobe_begin(struct cl_member_run *c, int a, struct cl_error *e)
{
    const struct cl_scene *sc = c->sc;
    struct strobe *S = calloc(1, sizeof *S);
    if (!S) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    /* the first record after the transient */
    double k0 = ceil((c->t_tr - sc->t_start - sc->section_phase) / sc->section_period);
    S->k = k0 > 0 ? (long)k0 : 0;
    while (S->k > 0 && strobe_time(sc, S->k - 1) >= c->t_tr) {
        S->k--;
    }
    while (strobe_time(sc, S->k) < c->t_tr) {
        S->k++;
    }
    c->state[a] = S;
    return CL_OK;
}

static double strobe_next(const struct cl_member_run *c, int a)
{
    const struct strobe *S = c->state[a];
    double t = strobe_time(c->sc, S->k);
    return t <= c->sc->t_end ? t : INFINITY;
}

static enum cl_status strobe_stop(struct cl_member_run *c, int a, int *reset, int *halt, struct cl_error *e)
{
    (void)reset;
    (void)halt;
    struct strobe *S = c->state[a];
    S->k++;
    cl_run_note_energy(c, c->y);
    return section_row(c, a, c->t, c->y, 0, 0.0, e);
}

static enum cl_status strobe_end(struct cl_member_run *c, int a, enum cl_status st, struct cl_error *e)
{
    (void)st;
    (void)e;
    free(c->state[a]);
    c->state[a] = NULL;
    return CL_OK;
}

static enum cl_status strobe_finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    (void)a;
    if (cl_h5_attr_string(h, "/section", "kind", "stroboscopic", e) != CL_OK ||
        cl_h5_attr_string(h, "/section", "period_expression", sc->section_period_text, e) != CL_OK ||
        cl_h5_attr_string(h, "/section", "phase_expression", sc->section_phase_text, e) != CL_OK ||
        (!C->P->swept && (cl_h5_attr_double(h, "/section", "period", sc->section_period, e) != CL_OK ||
                          cl_h5_attr_double(h, "/section", "phase", sc->section_phase, e) != CL_OK)) ||
        cl_h5_attr_string(h, "/section", "accuracy",
                          "every record at an exact stop of the integration (a step ends there): the state at "
                          "that time to the integrator's tolerance, no interpolation or root finding",
                          e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

/* The crossings block first when the scene also has a bifurcation, then the records. */
static void strobe_report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    (void)a;
    const struct cl_scene *sc = C->P->sc;
    char t0[32], T[32];
    if (sc->has_bifurcation && !sc->has_section) {
        crossings_report(C, rep);
    }
    cl_report_line(rep, "section", "/section %ld records, stroboscopic at t = %s + k*%s s (section.period = %s; exact "
                   "stops)", cl_plan_collect_rows(C, "/section"), cl_expr_format(sc->t_start + sc->section_phase, t0, sizeof t0),
                   cl_expr_format(sc->section_period, T, sizeof T), sc->section_period_text);
    crossing_values(C, rep);
}

/* Records at t_start + phase + k period from the first after the transient
 * up to time.end. */
static void strobe_estimate(const struct cl_plan *P, int a, int j, const struct cl_scene *sc, int member,
                            struct cl_estimate *r)
{
    (void)P, (void)a, (void)j, (void)member;
    double T = sc->section_period, t0 = sc->t_start + sc->section_phase, t_tr = sc->t_start + sc->transient;
#define STROBE(k) (sc->t_start + sc->section_phase + (double)(k) * T)
    double g0 = ceil((t_tr - t0) / T), g1 = floor((sc->t_end - t0) / T);
    long k0 = g0 > 0 ? (long)g0 : 0, k1 = g1 > -1 ? (long)g1 : -1;
    while (k0 > 0 && STROBE(k0 - 1) >= t_tr) {
        k0--;
    }
    while (STROBE(k0) < t_tr) {
        k0++;
    }
    while (STROBE(k1 + 1) <= sc->t_end) {
        k1++;
    }
    while (k1 >= 0 && STROBE(k1) > sc->t_end) {
        k1--;
    }
#undef STROBE
    r->n = k1 >= k0 ? (double)(k1 - k0 + 1) : 0;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/section.period = %.6g records", r->n);
}


const struct cl_analysis cl_analysis_strobe = {
    .name = "strobe",
    .doc = "/section: stroboscopic section, the state at t = time.start + section.phase + k*section.period",
    .wanted = strobe_wanted,
    .traits = CL_AN_RESULT | CL_AN_NO_TRAJECTORY | CL_AN_CROSSINGS,
    .key = "section.period",
    .check = strobe_check,
    .plan = strobe_plan,
    .begin = strobe_begin,
    .next_stop = strobe_next,
    .at_stop = strobe_stop,
    .end = strobe_end,
    .finish = strobe_finish,
    .estimate_rows = strobe_estimate,
    .report = strobe_report,
    .list_doc = "section.period = \"2*pi/drive_omega\", section.phase: stroboscopic section, the\n"
                "state at t = time.start + phase + k*period, at exact stops of the integration",
    .exact_points = "stroboscopic records",
};

/* ---- /bifurcation ---- */

static int bif_wanted(const struct cl_scene *sc)
{
    return sc->has_bifurcation;
}

static enum cl_status bif_plan(struct cl_plan *P, int a, struct cl_error *e)
{
    const struct cl_scene *sc = P->sc;
    const struct cl_system *s = sc->sys;
    struct cl_table_spec *t = &P->tab[a][P->ntab[a]++];
    t->dataset = "/bifurcation";
    t->doc = "recorded coordinates at each crossing of the bifurcation surface after the transient";
    t->block = 1024;
    t->member_rows = 1;
    lead_cols(P, t);
    t->source = 2; /* verify: the recorded coordinates, matched by the time among them or in order */
    t->wrap = strcmp(sc->wrap_angles, "on") == 0; /* the angles wrapped as they are written */
    t->time_col = -1;
    t->state_col = P->swept;
    t->nstate = sc->bifurcation_nrecord;
    for (int i = 0; i < sc->bifurcation_nrecord; i++) {
        int j = sc->bifurcation_record[i]; /* j = dim: the time */
        if (j < s->dim) {
            cl_plan_table_state(t, s, j);
        } else {
            cl_plan_table_col(t, s->time_name, P->time_unit);
        }
        t->time_col = j == s->dim ? P->swept + i : t->time_col;
    }
    return add_surface(P, a, &sc->bifurcation, e);
}

static enum cl_status bif_crossing(struct cl_member_run *c, int a, const struct cl_crossing *x, struct cl_error *e)
{
    const struct cl_scene *sc = c->sc;
    double row[CL_COLS_MAX];
    cl_member_lead(c->mb, row);
    for (int i = 0; i < sc->bifurcation_nrecord; i++) {
        row[c->off + i] = sc->bifurcation_record[i] < sc->sys->dim ? x->y[sc->bifurcation_record[i]] : x->t;
    }
    return cl_rows_push(&c->mb->rows[a][0], row, e);
}

static enum cl_status bif_finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    (void)a;
    if (cl_h5_attr_string(h, "/bifurcation", "surface", sc->bifurcation.text, e) != CL_OK ||
        cl_h5_attr_string(h, "/bifurcation", "direction", dirs[sc->bifurcation.direction + 1], e) != CL_OK ||
        cl_h5_attr_double(h, "/bifurcation", "transient", sc->transient, e) != CL_OK) {
        return e->code;
    }
    return sc->has_section ? CL_OK : crossing_attrs(h, "/bifurcation", sc, C, e);
}

/* The crossings block, unless /section's analysis (either kind) gave it. */
static void bif_report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    (void)a;
    if (!C->P->sc->has_section && !C->P->sc->has_strobe) {
        crossings_report(C, rep);
    }
    crossing_values(C, rep);
}


static const struct cl_doc_row bif_outputs[] = {
    {"/bifurcation", "recorded coordinates at each crossing of the bifurcation surface"},
    {NULL, NULL},
};

static const struct cl_figure bif_figures[] = {
    {"/bifurcation", "bifurcation.gp", "bifurcation", CL_FIG_SWEEP, "recorded points vs swept value"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_bifurcation = {
    .name = "bifurcation",
    .doc = "/bifurcation: chosen coordinates at every crossing of bifurcation.surface after the transient",
    .wanted = bif_wanted,
    .traits = CL_AN_RESULT | CL_AN_NO_TRAJECTORY | CL_AN_CROSSINGS,
    .key = "bifurcation.surface",
    .check = bif_check,
    .plan = bif_plan,
    .at_crossing = bif_crossing,
    .finish = bif_finish,
    .estimate_rows = crossings_estimate,
    .report = bif_report,
    .list_doc = "bifurcation.surface, .direction, .record: coordinates at every crossing after\n"
                "time.transient, one row per crossing, the swept value first",
    .outputs_doc = bif_outputs,
    .figures = bif_figures,
    .exact_points = "crossings",
};
