/* analysis/sensitivity.c - sensitive dependence on the initial state: with a sweep of at least
 * two members, the Euclidean distance in state space of every member to member 0 at every output
 * time (/separation), and per member the first time it passed sensitivity.threshold
 * (/sensitivity). The one analysis that compares members: collect() keeps member 0's samples,
 * which arrive first whatever the executor. */
#include "analysis/analysis.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- its keys: called by the scene's checks (scene/checks.c) with every analysis's, in registry order ---- */

static int check_sensitivity(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->sensitivity_threshold > 0 && sc->sweep_n < 2) {
        snprintf(what, wl, "needs a sweep of at least two initial states to compare (expected e.g. initial.gamma = [1, 1.0001])");
        return -1;
    }
    return 0;
}

static enum cl_status check(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    char what[768];
    return check_sensitivity(sc, what, sizeof what) != 0 ? cl_scene_refuse(sc, rd, "sensitivity.threshold", what, e)
                                                         : CL_OK;
}

static int wanted(const struct cl_scene *sc)
{
    return sc->sensitivity_threshold > 0;
}

enum { STATES, SEP, SENS }; /* its tables */
/* Its numbers over the members (C->sum[a]): members compared, whether and when one first passed. */
enum { R_N, R_REACHED, R_FIRST_T };

static enum cl_status plan(struct cl_plan *P, int a, struct cl_error *e)
{
    (void)e;
    const struct cl_system *s = P->sc->sys;
    struct cl_table_spec *t = P->tab[a];
    P->ntab[a] = 3;
    /* t and the state at every sample, kept for the comparison with member 0 */
    t[STATES].member_rows = 1;
    cl_plan_table_col(&t[STATES], s->time_name, P->time_unit);
    for (int i = 0; i < s->dim; i++) {
        cl_plan_table_col(&t[STATES], s->state_names[i], s->state_units[i]);
    }
    t[SEP].dataset = "/separation";
    t[SEP].doc = "Euclidean distance in state space to member 0 (the first that finished when it failed) at every output time";
    t[SEP].block = 1024;
    t[SENS].dataset = "/sensitivity";
    t[SENS].doc = "per member: initial separation, first time it reached sensitivity.threshold (log-linear "
                  "between output samples; time.end if never), reached (1/0)";
    t[SENS].block = 256;
    for (int j = SEP; j <= SENS; j++) {
        cl_plan_swept_cols(P, &t[j]);
    }
    cl_plan_table_col(&t[SEP], s->time_name, P->time_unit);
    cl_plan_table_col(&t[SEP], "separation", "state units");
    cl_plan_table_col(&t[SENS], "initial_separation", "state units");
    cl_plan_table_col(&t[SENS], "threshold_time", P->time_unit);
    cl_plan_table_col(&t[SENS], "reached", "1");
    P->need_samples = 1;
    return CL_OK;
}

static enum cl_status at_sample(struct cl_member_run *c, int a, const double *full, struct cl_error *e)
{
    return cl_rows_push(&c->mb->rows[a][STATES], full + c->off, e);
}

static enum cl_status collect(struct cl_collect *C, int a, int i, struct cl_member *mb, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    struct cl_rows *ref = &C->ref[a], *me = &mb->rows[a][STATES];
    enum cl_status st;
    if (i == C->lead) { /* the reference: member 0, or the first that finished when it failed */
        *ref = *me;
        me->d = NULL;
        me->n = me->cap = 0;
        return CL_OK;
    }
    int dim = sc->sys->dim, nc = dim + 1;
    double row[CL_SWEEP_KEYS_MAX + 3], tcross = sc->t_end, d0 = 0, prev_d = 0, prev_t = 0;
    int reached = 0;
    for (long j = 0; j < me->n && j < ref->n; j++) {
        const double *x = me->d + j * nc, *x0 = ref->d + j * nc;
        double d2 = 0;
        for (int q = 1; q <= dim; q++) {
            d2 += (x[q] - x0[q]) * (x[q] - x0[q]);
        }
        double d = sqrt(d2);
        if (j == 0) {
            d0 = d;
        }
        if (!reached && d >= sc->sensitivity_threshold) {
            reached = 1;
            tcross = x[0];
            if (j > 0 && prev_d > 0 && d > prev_d) {
                /* separations grow exponentially: interpolate log d linearly between samples */
                double w = (log(sc->sensitivity_threshold) - log(prev_d)) / (log(d) - log(prev_d));
                tcross = prev_t + w * (x[0] - prev_t);
            }
        }
        prev_d = d;
        prev_t = x[0];
        int o = cl_member_lead(mb, row);
        row[o] = x[0];
        row[o + 1] = d;
        if ((st = cl_h5_table_append(C->T[a][SEP], row, e)) != CL_OK) {
            return st;
        }
    }
    int o = cl_member_lead(mb, row);
    row[o] = d0;
    row[o + 1] = tcross;
    row[o + 2] = reached;
    if ((st = cl_h5_table_append(C->T[a][SENS], row, e)) != CL_OK) {
        return st;
    }
    double *r = C->sum[a];
    r[R_N]++;
    if (reached && (!r[R_REACHED] || tcross < r[R_FIRST_T])) {
        r[R_FIRST_T] = tcross;
        r[R_REACHED] = 1;
    }
    return CL_OK;
}

static enum cl_status finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    (void)a;
    return cl_h5_attr_double(h, "/sensitivity", "threshold", C->P->sc->sensitivity_threshold, e);
}

static void report(const struct cl_collect *C, int a, struct cl_report *rep)
{
    const struct cl_scene *sc = C->P->sc;
    const double *r = C->sum[a];
    char who[sizeof rep->line[0].text / 2] = ""; /* the reference, when member 0 failed */
    if (C->lead != 0) {
        cl_report_member(C, who, sizeof who);
    }
    if (!r[R_REACHED]) {
        cl_report_line(rep, "separation", "never reached %g for %d member(s) (see /sensitivity)%s",
                       sc->sensitivity_threshold, (int)r[R_N], who);
    } else {
        cl_report_line(rep, "separation", "passed %g first at t = %.6g s (%d member(s) compared; /separation, "
                       "/sensitivity)%s", sc->sensitivity_threshold, r[R_FIRST_T], (int)r[R_N], who);
    }
    cl_report_set(rep, "sens_n", r[R_N]);
    cl_report_set(rep, "sens_first_t", r[R_REACHED] ? r[R_FIRST_T] : NAN);
}

/* Member 0's states (kept, compared with every other), /separation a row per output time and
 * /sensitivity one row per member, both but for member 0 (the reference). */
static void estimate_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                          struct cl_estimate *r)
{
    const char *ds = P->tab[a][j].dataset;
    if (!ds) {
        cl_plan_rows_samples(msc, r);
    } else if (strcmp(ds, "/separation") == 0) {
        cl_plan_rows_samples(msc, r);
        r->n = member == 0 ? 0 : r->n;
        snprintf(r->why, sizeof r->why, "time.samples = %ld output times per member but member 0", msc->samples);
    } else {
        r->n = member == 0 ? 0 : 1;
        snprintf(r->why, sizeof r->why, "one row per member but member 0");
    }
}

static const struct cl_column_doc columns_doc[] = {
    {"/separation", "t", "s", "the output time"},
    {"/separation", "separation", "state units", "the Euclidean distance in state space of the member to member 0 at t"},
    {"/sensitivity", "initial_separation", "state units", "that distance at the first output time"},
    {"/sensitivity", "threshold_time", "s", "the first time it reached sensitivity.threshold (log-linear between output "
                                            "samples); time.end if never"},
    {"/sensitivity", "reached", "1", "1: the threshold was reached, 0: not"},
    {NULL, NULL, NULL, NULL},
};

static const struct cl_doc_row outputs_doc[] = {
    {"/separation", "t, |x_i(t) - x_0(t)| per sweep member; /sensitivity: when it passed the threshold"},
    {NULL, NULL},
};

static const struct cl_figure figures[] = {
    {"/sensitivity", "sensitivity.gp", "sensitivity", CL_FIG_SWEEP, "separation from member 0"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_sensitivity = {
    .name = "sensitivity",
    .doc = "/separation, /sensitivity: distance of every sweep member to member 0 over time",
    .wanted = wanted,
    .traits = CL_AN_RESULT,
    .key = "sensitivity.threshold",
    .check = check,
    .plan = plan,
    .at_sample = at_sample,
    .collect = collect,
    .finish = finish,
    .estimate_rows = estimate_rows,
    .report = report,
    .list_doc = "sensitivity.threshold with a sweep of initial states: separation from member 0",
    .outputs_doc = outputs_doc,
    .columns_doc = columns_doc,
    .figures = figures,
};
