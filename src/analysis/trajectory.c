/* analysis/trajectory.c - /trajectory: the state at every output time, with the energy and its
 * error, or its change where effects do work (then the work W and the balance E - E0 - W, the
 * error, when output.work is on). Only when the scene
 * asks for it (output.trajectory; auto: on unless the scene has a crossing analysis). */
#include "analysis/analysis.h"

#include <stdio.h>

static int wanted(const struct cl_scene *sc)
{
    return sc->trajectory;
}

static enum cl_status plan(struct cl_plan *P, int a, struct cl_error *e)
{
    (void)e;
    const struct cl_system *s = P->sc->sys;
    struct cl_table_spec *t = &P->tab[a][P->ntab[a]++];
    t->dataset = "/trajectory";
    int cons = P->sc->conservative; /* else the energy changes: its change is no error, the balance is */
    t->doc = !P->has_energy ? "state at the output times"
             : cons         ? "state at the output times, energy and its error"
             : P->with_work ? "state at the output times, work W, energy, its change and the balance E - E0 - W"
                            : "state at the output times, energy and its change (no error measure: output.work is off)";
    t->block = 1024;
    t->member_rows = 1;
    cl_plan_swept_cols(P, t);
    cl_plan_table_col(t, s->time_name, P->time_unit);
    for (int i = 0; i < s->dim; i++) {
        cl_plan_table_state(t, s, i); /* angles marked, never wrapped: the integration state */
    }
    if (P->with_work) {
        cl_plan_table_col(t, "work", cl_system_energy_unit(s));
    }
    if (P->has_energy) {
        cl_plan_table_col(t, "energy", cl_system_energy_unit(s));
        cl_plan_table_col(t, P->e0_zero ? (cons ? "energy_abs_error" : "energy_abs_change")
                                   : (cons ? "energy_rel_error" : "energy_rel_change"),
                     P->e0_zero ? cl_system_energy_unit(s) : "1");
        if (P->with_work) {
            cl_plan_table_col(t, "energy_balance_error", cl_system_energy_unit(s));
        }
    }
    P->need_samples = 1;
    return CL_OK;
}

static enum cl_status at_sample(struct cl_member_run *c, int a, const double *full, struct cl_error *e)
{
    return cl_rows_push(&c->mb->rows[a][0], full, e);
}

static enum cl_status finish(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e)
{
    C->r->rows = C->nrows[a][0];
    if (C->P->with_work &&
        cl_h5_attr_string(h, "/trajectory", "work",
                          "W(t): the work done on the system by the non-conservative effects since t0 (damping removes "
                          "energy, W < 0; the drive can add it, W > 0), so E - E0 - W = 0 up to the integration error "
                          "(column energy_balance_error)", e) != CL_OK) {
        return e->code;
    }
    if (C->P->e0_zero &&
        cl_h5_attr_string(h, "/trajectory", C->P->sc->conservative ? "energy_error" : "energy_change",
                          "absolute E - E0: the relative one is undefined because E0 = 0", e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

/* A row at every output time after the transient. */
static void estimate_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                          struct cl_estimate *r)
{
    (void)P, (void)a, (void)j, (void)member;
    cl_plan_rows_samples(msc, r);
}

static const struct cl_doc_row outputs_doc[] = {
    {"/trajectory", "t, state, energy, energy_rel_error at time.samples times; where damping or drive\n"
                    "do work: t, state, work, energy, energy_rel_change, energy_balance_error"},
    {NULL, NULL},
};

static const struct cl_figure figures[] = {
    {"/trajectory", "timeseries.gp", "timeseries", CL_FIG_ONE_RUN, "the state against time"},
    {"/trajectory", "phase.gp", "phase", CL_FIG_ONE_RUN, "phase portraits"},
    {"/trajectory", "geometry.gp", "geometry", CL_FIG_ONE_RUN | CL_FIG_DRAWING, "the system drawn at the first output, its values"},
    {"/trajectory", "energy.gp", "energy", CL_FIG_ONE_RUN | CL_FIG_ENERGY, "energy error (or balance), log and linear"},
    {"/trajectory", "phase_panels.gp", "panels", CL_FIG_SWEEP, "a phase portrait per member"},
    {NULL, NULL, NULL, 0, NULL},
};

const struct cl_analysis cl_analysis_trajectory = {
    .name = "trajectory",
    .doc = "/trajectory: state, energy and its error at every output time",
    .wanted = wanted,
    .plan = plan,
    .at_sample = at_sample,
    .finish = finish,
    .estimate_rows = estimate_rows,
    .outputs_doc = outputs_doc,
    .figures = figures,
    .exact_points = "outputs",
};
