/* run_scene.c - a scene from start to file: the plan (analysis/plan.c), the cost check, the
 * members (one streams straight into the file; a sweep goes through an executor and is collected
 * in member order), the provenance written with the run's counters (output/provenance.c) and the
 * output-file policy (output/file.c: temporary file, rename on success, OUT.incomplete.h5 when
 * stopped part-way). */
#include "run.h"
#include "engine/methods.h"
#include "util.h"
#include "output/output.h"
#include "sweep/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- datasets ---- */

/* A dataset's angles: the attribute angle_columns names its columns that are angles (when it has any),
 * and where t->wrap says so (/section, /bifurcation, output.wrap_angles = on) they are wrapped to
 * (-pi, pi] as they are written, named by wrapped_columns (empty otherwise: the values as integrated);
 * /trajectory keeps them. */
static enum cl_status angle_attrs(struct cl_h5 *h, const struct cl_table_spec *t, struct cl_h5_table *T,
                                  struct cl_error *e)
{
    const char *names[CL_COLS_MAX];
    int n = 0, wrap[CL_COLS_MAX];
    for (int c = 0; c < t->ncol; c++) {
        if (t->angle[c]) {
            names[n++] = t->cols[c];
        }
        wrap[c] = t->wrap && t->angle[c];
    }
    if (n == 0) {
        return CL_OK;
    }
    if (cl_h5_attr_strings(h, t->dataset, "angle_columns", n, names, e) != CL_OK) {
        return e->code;
    }
    if (strcmp(t->dataset, "/trajectory") == 0) {
        return CL_OK; /* the integration state: never wrapped */
    }
    if (cl_h5_attr_strings(h, t->dataset, "wrapped_columns", t->wrap ? n : 0, names, e) != CL_OK) {
        return e->code;
    }
    return t->wrap ? cl_h5_table_wrap(T, wrap, e) : CL_OK;
}
const struct cl_column_doc cl_run_scene_failures_doc[] = {
    {"/failures", "member", "1", "the failed member's index, from 0 in sweep order"},
    {"/failures", "t_reached", "s", "the time its integration reached"},
    {"/failures", "status", "1", "its exit-code class: 1 the integration failed (or I/O, memory, interrupted), 2 a bad "
                                 "scene for this member; the message is a line of the attribute messages"},
    {NULL, NULL, NULL, NULL},
};

/* sweep.on_failure = record: a sweep member whose integration fails is recorded, not fatal. */
static int records_failures(const struct cl_scene *sc)
{
    return sc->sweep_n && strcmp(sc->on_failure, "record") == 0;
}

static enum cl_status open_tables(struct cl_h5 *h, struct cl_collect *C, struct cl_error *e)
{
    const struct cl_plan *P = C->P;
    memset(C->T, 0, sizeof C->T);
    free(C->fail_msgs);
    C->fail_msgs = NULL;
    C->fail_len = 0;
    if (records_failures(P->sc)) {
        struct cl_table_spec t = {0};
        cl_plan_swept_cols(P, &t);
        cl_plan_table_col(&t, "member", "1");
        cl_plan_table_col(&t, "t_reached", P->time_unit);
        cl_plan_table_col(&t, "status", "1");
        if (!(C->failures = cl_h5_table_create(h, "/failures", t.ncol, t.cols, t.units,
                                               "sweep members whose run failed (sweep.on_failure = record): the "
                                               "member index, the time its integration reached, its exit-code "
                                               "class; attribute messages: one line per member", 64, e))) {
            return e->code;
        }
    }
    for (int a = 0; a < P->n_an; a++) {
        for (int j = 0; j < P->ntab[a]; j++) {
            const struct cl_table_spec *t = &P->tab[a][j];
            if (t->dataset && (!(C->T[a][j] = cl_h5_table_create(h, t->dataset, t->ncol, t->cols, t->units, t->doc,
                                                                  t->block, e)) ||
                               angle_attrs(h, t, C->T[a][j], e) != CL_OK)) {
                return e->code;
            }
        }
    }
    return CL_OK;
}

/* Close every open dataset (flushing what was written); the first error when st was CL_OK. */
static enum cl_status close_tables(struct cl_collect *C, enum cl_status st, struct cl_error *e)
{
    for (int a = 0; a < C->P->n_an; a++) {
        for (int j = 0; j < C->P->ntab[a]; j++) {
            if (C->T[a][j]) {
                C->nrows[a][j] = cl_h5_table_rows(C->T[a][j]);
            }
            enum cl_status cst = cl_h5_table_close(C->T[a][j], st == CL_OK ? e : NULL);
            if (st == CL_OK) {
                st = cst;
            }
            C->T[a][j] = NULL;
        }
    }
    enum cl_status fst = cl_h5_table_close(C->failures, st == CL_OK ? e : NULL);
    C->failures = NULL;
    return st == CL_OK ? fst : st;
}

/* sweep.on_failure = record: member i failed (mb->st); a row of /failures and a line of its
 * messages. Its rows up to the failure are dropped: the datasets hold the finished members. */
static enum cl_status record_failure(struct cl_collect *C, int i, struct cl_member *mb, struct cl_error *e)
{
    const struct cl_scene *sc = C->P->sc;
    double row[CL_SWEEP_KEYS_MAX + 3];
    int k = C->P->swept;
    cl_scene_member_values(sc, i, row);
    row[k] = i;
    row[k + 1] = mb->t_reached;
    row[k + 2] = cl_status_exit_code(mb->st);
    char name[512], line[sizeof mb->err.msg + 600];
    cl_scene_member_name(sc, i, name, sizeof name);
    int n = snprintf(line, sizeof line, "member %d (%.400s): %s\n", i, name, mb->err.msg);
    char *m = realloc(C->fail_msgs, C->fail_len + (size_t)n + 1);
    if (!m) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    memcpy(m + C->fail_len, line, (size_t)n + 1);
    C->fail_msgs = m;
    C->fail_len += (size_t)n;
    C->r->failed_members++;
    for (int a = 0; a < C->P->n_an; a++) {
        for (int j = 0; j < C->P->ntab[a]; j++) {
            cl_rows_free(&mb->rows[a][j]);
        }
    }
    return cl_h5_table_append(C->failures, row, e);
}

/* ---- members ---- */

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
    a->relax_fn_evals += b->relax_fn_evals;
    a->relax_jac_evals += b->relax_jac_evals;
    a->relax_fails += b->relax_fails;
    a->relax_bound_fails += b->relax_bound_fails;
    a->relax_solve_fails += b->relax_solve_fails;
    a->relax_solve_iters += b->relax_solve_iters;
    a->projections += b->projections;
    a->projection_iters += b->projection_iters;
    a->interp_checks += b->interp_checks;
    a->interp_err = fmax(a->interp_err, b->interp_err);
    a->interp_tols = fmax(a->interp_tols, b->interp_tols);
    a->last_step = b->last_step;
    if (b->stab_checked) { /* integrator.stability: counts add up, first/last over the members (fmin/fmax skip NAN) */
        if (!a->stab_checked) {
            a->stab_first_t = a->stab_last_t = NAN;
        }
        a->stab_checked = 1;
        a->stab_limited += b->stab_limited;
        a->acc_limited += b->acc_limited;
        a->stab_first_t = fmin(a->stab_first_t, b->stab_first_t);
        a->stab_last_t = fmax(a->stab_last_t, b->stab_last_t);
        a->stab_time += b->stab_time;
        a->stab_span += b->stab_span;
        a->stab_jac_evals += b->stab_jac_evals;
        a->stab_eigen_solves += b->stab_eigen_solves;
    }
}

/* Fold a finished member into the result and write its rows, in member order. */
static enum cl_status collect(struct cl_collect *C, int i, struct cl_member *mb, struct cl_error *e)
{
    const struct cl_plan *P = C->P;
    const struct cl_scene *sc = P->sc;
    struct cl_run_result *r = C->r;
    enum cl_status st = CL_OK;
    r->t_reached = fmax(r->t_reached, mb->t_reached);
    add_stats(&r->stats, &mb->stats);
    r->max_rel_energy_error = fmax(r->max_rel_energy_error, mb->max_rel);
    r->max_balance_error = fmax(r->max_balance_error, mb->max_bal);
    C->max_res = fmax(C->max_res, mb->max_res);
    C->dup += mb->dup;
    C->breaks += mb->breaks;
    if (mb->st == CL_ERR_SOLVER && records_failures(sc)) {
        return record_failure(C, i, mb, e);
    }
    if (mb->st != CL_OK) {
        *e = mb->err;
        if (sc->sweep_n) {
            char msg[sizeof e->msg], name[512];
            cl_scene_member_name(sc, i, name, sizeof name);
            snprintf(msg, sizeof msg, "sweep member %d (%.400s): %.560s", i, name, mb->err.msg);
            snprintf(e->msg, sizeof e->msg, "%s", msg);
        }
        /* keep the failed member's rows up to its failure too */
        struct cl_error e2 = {CL_OK, ""};
        for (int a = 0; a < P->n_an; a++) {
            for (int j = 0; j < P->ntab[a]; j++) {
                cl_rows_drain(&mb->rows[a][j], C->T[a][j], &e2);
            }
        }
        return mb->st;
    }
    if (C->lead < 0) { /* the first member that finished: its numbers are the summary's */
        C->lead = i;
        r->lead = i;
        r->e0 = mb->e0;
        snprintf(r->output_note, sizeof r->output_note, "%s", mb->note);
        r->exact_outputs = mb->exact;
    }
    for (int a = 0; a < P->n_an && st == CL_OK; a++) {
        if (P->an[a]->collect) {
            st = P->an[a]->collect(C, a, i, mb, e);
        }
        for (int j = 0; j < P->ntab[a] && st == CL_OK; j++) {
            st = cl_rows_drain(&mb->rows[a][j], C->T[a][j], e);
        }
    }
    return st;
}

struct sweep_user {
    struct cl_collect *C;
    const struct cl_run_opts *o;
    int first; /* member index of the executor's member 0 (members before it came from the journal) */
};

static void sweep_run(void *user, int i, struct cl_member *mb)
{
    struct sweep_user *u = user;
    const struct cl_scene *sc = u->C->P->sc;
    struct cl_scene *msc = malloc(sizeof *msc);
    if (!msc) {
        mb->st = cl_error_set(&mb->err, CL_ERR_NOMEM, "out of memory");
        return;
    }
    i += u->first;
    double v[CL_SWEEP_KEYS_MAX];
    cl_scene_member_values(sc, i, v);
    if ((mb->st = cl_scene_member(sc, i, msc, &mb->err)) == CL_OK) {
        cl_run_member(u->C->P, msc, v, u->o, 0, mb);
    } else if (mb->st == CL_ERR_SOLVER) {
        /* a value without a real value for this member: it fails before its start, nothing integrated */
        mb->nswept = u->C->P->swept; /* v holds only the swept keys' values: the rest of mb->swept stays 0 */
        memcpy(mb->swept, v, (size_t)mb->nswept * sizeof *v);
        mb->e0 = NAN;
        mb->t_reached = sc->t_start;
    }
    free(msc);
}

static enum cl_status sweep_collect(void *user, int i, struct cl_member *mb, struct cl_error *e)
{
    struct sweep_user *u = user;
    int go_on = mb->st == CL_OK || (mb->st == CL_ERR_SOLVER && records_failures(u->C->P->sc));
    if (u->C->journal && go_on && cl_journal_append(u->C->journal, mb, e) != CL_OK) {
        return e->code;
    }
    return collect(u->C, i + u->first, mb, e);
}

/* The journal's members (an earlier run's), fed to the analyses as if just computed. */
static enum cl_status replay(struct cl_collect *C, int have, const struct cl_run_opts *o, struct cl_error *e)
{
    for (int i = 0; i < have; i++) {
        struct cl_member *mb = calloc(1, sizeof *mb);
        if (!mb) {
            return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        }
        enum cl_status st = cl_journal_read(C->journal, mb, e);
        if (st == CL_OK && (st = cl_member_check(mb, C->P, i, e)) != CL_OK) {
            char msg[sizeof e->msg];
            snprintf(msg, sizeof msg, "journal %.600s: record %d does not match the scene's plan (%.300s); run "
                     "without --resume to start over", cl_journal_name(C->journal), i, e->msg);
            snprintf(e->msg, sizeof e->msg, "%s", msg);
        }
        if (st == CL_OK) {
            st = collect(C, i, mb, e);
        }
        cl_member_free(mb);
        free(mb);
        if (st != CL_OK) {
            return st;
        }
    }
    if (have && o && o->progress) {
        o->progress((double)have / C->P->sc->sweep_n, o->progress_user);
    }
    C->r->resumed = have;
    return CL_OK;
}

enum cl_status cl_run_scene_serve(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_error *e)
{
    if (!sc->sweep_n) {
        cl_sweep_done(NULL); /* no members to integrate: idle */
        return CL_OK;
    }
    struct cl_plan *P = malloc(sizeof *P);
    struct cl_collect *C = calloc(1, sizeof *C);
    enum cl_status st;
    const struct cl_executor *ex = cl_sweep_executor(o ? o->executor : NULL);
    if (!P || !C) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    } else if (!ex) {
        st = cl_error_set(e, CL_ERR_USAGE, "unknown sweep executor '%s'", o->executor);
    } else if ((st = cl_plan_make(sc, P, e)) == CL_OK) {
        C->P = P;
        struct sweep_user u = {C, o, 0}; /* a worker runs members by their scene index */
        struct cl_sweep_job job = {.n = sc->sweep_n, .threads = o ? o->threads : 0, .run = sweep_run, .user = &u};
        st = ex->run(&job, e);
    }
    free(P);
    free(C);
    cl_sweep_done(st == CL_OK ? NULL : e);
    return st;
}

/* All members of the scene: one streams into the file; a sweep runs through the executor. */
static enum cl_status integrate_all(struct cl_collect *C, const struct cl_run_opts *o, struct cl_error *e)
{
    const struct cl_plan *P = C->P;
    const struct cl_scene *sc = P->sc;
    struct cl_run_result *r = C->r;
    enum cl_status st;
    memset(C->sum, 0, sizeof C->sum);
    C->lead = r->lead = -1;
    r->e0 = NAN; /* until a member finishes */
    C->max_res = 0.0;
    C->dup = C->breaks = 0;
    r->members = sc->sweep_n ? sc->sweep_n : 1;
    if (!sc->sweep_n) {
        struct cl_member *mb = calloc(1, sizeof *mb);
        if (!mb) {
            return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        }
        for (int a = 0; a < P->n_an; a++) {
            for (int j = 0; j < P->ntab[a]; j++) {
                mb->rows[a][j].sink = P->tab[a][j].member_rows && !P->keep_rows ? C->T[a][j] : NULL;
            }
        }
        r->threads = 1;
        cl_run_member(P, sc, NULL, o, 1, mb);
        st = collect(C, 0, mb, e);
        cl_member_free(mb);
        free(mb);
    } else {
        int have = cl_journal_members(C->journal);
        struct sweep_user u = {C, o, have};
        struct cl_sweep_job job = {.n = sc->sweep_n - have, .threads = o ? o->threads : 0, .run = sweep_run,
                                   .collect = sweep_collect, .user = &u, .progress = o ? o->progress : NULL,
                                   .progress_user = o ? o->progress_user : NULL, .first = have};
        const struct cl_executor *ex = cl_sweep_executor(o ? o->executor : NULL);
        if (!ex) {
            return cl_error_set(e, CL_ERR_USAGE, "unknown sweep executor '%s'", o->executor);
        }
        st = replay(C, have, o, e);
        if (st == CL_OK && job.n > 0) {
            st = ex->run(&job, e);
        }
        r->threads = job.threads_used;
    }
    for (int a = 0; a < P->n_an; a++) {
        cl_rows_free(&C->ref[a]);
    }
    return st;
}

/* integrator.outputs = interpolate where auto would stop at every output (an interpolant of lower
 * degree than the method's order needs, or fixed steps): what it cost, as the engine measured it
 * (struct cl_stats.interp_*: interpolated outputs against re-integrations with a stop there). */
static void interp_warning(const struct cl_scene *sc, const struct cl_stats *st, char *buf, size_t len)
{
    const struct cl_method *m = sc->meth;
    char why[160], tols[64] = "";
    int sprk = cl_method_can(m, CL_CAP_SYMPLECTIC);
    if (sc->dt > 0.0 && m->dense_degree >= m->q - 1) {
        snprintf(why, sizeof why, "with fixed steps the outputs between step ends come from %s interpolant",
                 sprk ? "SPRKStep's Lagrange" : "ERKStep's Hermite");
    } else {
        snprintf(why, sizeof why, "%s interpolant has degree %d, below the %d that order %d needs", sprk ?
                 "SPRKStep's Lagrange" : "ERKStep's Hermite", m->dense_degree, m->q - 1, m->q);
    }
    if (st->interp_tols > 0.0) {
        snprintf(tols, sizeof tols, ", %.2g times rtol |x| + atol", st->interp_tols);
    }
    snprintf(buf, len, "integrator.outputs = interpolate with %s (order %d): %s; measured at %ld outputs against a "
             "re-integration with a stop there: max |x_interp - x_stop| = %.2g%s (the final state is an exact stop; "
             "integrator.outputs = auto or exact stops at every output)\n", m->name, m->q, why, st->interp_checks,
             st->interp_err, tols);
}

/* The scene's warnings, and the run's: a conservative run (no damping, no drive) whose energy
 * error passed 1e-2 has integrated something else than the system. */
static void run_warnings(const struct cl_collect *C)
{
    const struct cl_scene *sc = C->P->sc;
    struct cl_run_result *r = C->r;
    size_t n = (size_t)snprintf(r->warnings, sizeof r->warnings, "%s", sc->warnings);
    if (sc->conservative && !isnan(r->e0) && r->max_rel_energy_error > 1e-2 && n < sizeof r->warnings) {
        snprintf(r->warnings + n, sizeof r->warnings - n,
                 "max |E - E0|%s = %.2g on a conservative system: the integration is too coarse for its results "
                 "to mean much (tighten integrator.rtol/atol or integrator.dt)\n",
                 r->e0 != 0.0 ? "/|E0|" : "", r->max_rel_energy_error);
    }
    n = strlen(r->warnings);
    if (r->stats.interp_checks > 0 && cl_method_exact_default(sc->meth, sc->dt > 0.0) && n < sizeof r->warnings) {
        interp_warning(sc, &r->stats, r->warnings + n, sizeof r->warnings - n);
    }
    for (int a = 0; a < C->P->n_an; a++) {
        n = strlen(r->warnings);
        if (C->P->an[a]->warn && n < sizeof r->warnings) {
            C->P->an[a]->warn(C, a, r->warnings + n, sizeof r->warnings - n);
        }
    }
    n = strlen(r->warnings);
    if (r->failed_members && n < sizeof r->warnings) {
        snprintf(r->warnings + n, sizeof r->warnings - n, "%d of the %d sweep members failed (sweep.on_failure = "
                 "record): their rows are not in the datasets; /failures lists them, its attribute messages says "
                 "why\n", r->failed_members, r->members);
    }
}

/* Provenance, then each analysis's attributes. */
static enum cl_status write_attrs(struct cl_output *out, struct cl_collect *C, struct cl_error *e)
{
    run_warnings(C);
    struct cl_sweep_processes ps;
    cl_sweep_stats(&ps);
    enum cl_status st = cl_provenance_write_run(out, C->P->sc, C->r, &ps, e);
    if (st == CL_OK && C->r->warnings[0] && cl_h5_attr_string(out->h, "/", "warnings", C->r->warnings, e) != CL_OK) {
        st = e->code;
    }
    if (st == CL_OK && records_failures(C->P->sc) &&
        (cl_h5_attr_long(out->h, "/", "failed_members", C->r->failed_members, e) != CL_OK ||
         cl_h5_attr_string(out->h, "/failures", "messages", C->fail_msgs ? C->fail_msgs : "", e) != CL_OK)) {
        st = e->code;
    }
    for (int a = 0; a < C->P->n_an && st == CL_OK; a++) {
        if (C->P->an[a]->finish) {
            st = C->P->an[a]->finish(out->h, C, a, e);
        }
    }
    for (int a = 0; a < C->P->n_an && st == CL_OK; a++) {
        if (C->P->an[a]->report) {
            C->P->an[a]->report(C, a, &C->r->report);
        }
    }
    cl_report_plan(C->P, &C->r->report);
    return st;
}

/* The run's cost (cost.c): refused when it cannot fit, else handed to o->on_cost. */
static enum cl_status cost_check(const struct cl_plan *P, const struct cl_run_opts *o, const char *target,
                                 struct cl_error *e)
{
    struct cl_cost *c = malloc(sizeof *c);
    enum cl_status st;
    if (!c) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if ((st = cl_cost_estimate(P, o, target, c, e)) == CL_OK && (st = cl_cost_check(c, P->sc, e)) == CL_OK &&
        o && o->on_cost) {
        o->on_cost(c, o->cost_user);
    }
    free(c);
    return st;
}

enum cl_status cl_run_scene(const struct cl_scene *sc, const struct cl_run_opts *o,
                            struct cl_run_result *r, struct cl_error *e)
{
    const char *target = o && o->out_path ? o->out_path : sc->output_file;
    int repeats = o && o->repeats > 0 ? o->repeats : 1;
    enum cl_status st;
    double walls[1024] = {0};
    struct cl_output out;
    struct cl_plan *P = malloc(sizeof *P);
    struct cl_collect *C = calloc(1, sizeof *C);

    memset(r, 0, sizeof *r);
    if (!P || !C) {
        free(P);
        free(C);
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if (repeats > 1024) {
        repeats = 1024;
    }
    /* The plan, and what it will write and hold, before any file exists: a run that cannot fit
     * is refused with nothing written. */
    if ((st = cl_plan_make(sc, P, e)) != CL_OK) {
        goto done;
    }
    /* A killed run's unfinished file beside the target: removed before the free space is counted. */
    if (target[0]) {
        cl_output_clean_stale(target, o ? o->on_note : NULL, o ? o->note_user : NULL);
    }
    if ((st = cost_check(P, o, target, e)) != CL_OK) {
        goto done;
    }
    if ((st = cl_output_open(&out, target, o ? o->tmp_name : NULL, o ? o->tmp_name_len : 0, e)) != CL_OK) {
        goto done; /* cl_output_open leaves nothing behind */
    }
    C->P = P;
    C->r = r;
    if (sc->sweep_n && repeats == 1) {
        int have = 0;
        char jp[CL_PATH_MAX + 16];
        struct stat jst;
        cl_journal_path(target, jp, sizeof jp);
        if (o && o->resume && o->on_note && lstat(jp, &jst) != 0 && errno == ENOENT) {
            char line[sizeof jp + 64];
            snprintf(line, sizeof line, "no journal %s; starting from the beginning", jp);
            o->on_note(line, o->note_user);
        }
        if ((st = cl_journal_open(sc, target, o && o->resume, &C->journal, &have, e)) != CL_OK) {
            cl_output_discard(&out, e);
            goto done;
        }
    }
    for (int rep = 0; rep < repeats; rep++) {
        memset(r, 0, sizeof *r);
        if ((rep > 0 && (st = cl_output_restart(&out, e)) != CL_OK) || (st = open_tables(out.h, C, e)) != CL_OK) {
            goto fail;
        }
        double t0 = cl_util_clock_now();
        st = integrate_all(C, o, e);
        walls[rep] = cl_util_clock_now() - t0;
        if ((st = close_tables(C, st, e)) != CL_OK) {
            goto fail;
        }
    }
    r->repeats = repeats;
    r->wall = cl_util_median(walls, repeats);
    r->wall_min = walls[0];
    r->wall_max = walls[repeats - 1];
    if ((st = write_attrs(&out, C, e)) != CL_OK || (st = cl_output_commit(&out, e)) != CL_OK) {
        goto fail;
    }
    cl_journal_close(C->journal, 1); /* finished: nothing to resume */
    C->journal = NULL;
    if (o && o->resume) { /* the earlier run's partial file is superseded */
        char inc[CL_PATH_MAX + 32];
        cl_output_sibling(target, ".incomplete.h5", inc, sizeof inc);
        unlink(inc);
    }
    goto done;
fail:
    close_tables(C, st, NULL); /* flushes what was computed */
    if (out.h && (st == CL_ERR_SOLVER || st == CL_ERR_INTERRUPTED)) {
        /* The run stopped part-way: keep what it computed, beside the target and marked
         * incomplete; an existing file at the target stays as it was. */
        char what[128];
        struct cl_error e2 = *e;
        r->repeats = 1;
        r->wall = r->wall_min = r->wall_max = walls[0];
        if (sc->sweep_n) {
            snprintf(what, sizeof what, "the members before it, and this one up to its failure, are");
        } else {
            snprintf(what, sizeof what, "what was computed up to t = %.10g is", r->t_reached);
        }
        if (write_attrs(&out, C, &e2) == CL_OK && cl_output_keep(&out, r->t_reached, what, e) == CL_OK) {
            if (C->journal) {
                size_t n = strlen(e->msg);
                snprintf(e->msg + n, sizeof e->msg - n, "; `chaoslab run --resume` continues from the %d finished "
                         "members in %s", cl_journal_members(C->journal), cl_journal_name(C->journal));
            }
            goto done;
        }
    }
    cl_output_discard(&out, e);
    if (st == CL_ERR_IO && C->journal && cl_journal_members(C->journal) > 0) { /* disk full, say */
        size_t n = strlen(e->msg);
        snprintf(e->msg + n, sizeof e->msg - n, "; the journal %s keeps the %d finished members: `chaoslab run "
                 "--resume` continues from them", cl_journal_name(C->journal), cl_journal_members(C->journal));
    }
done:
    if (C) {
        cl_journal_close(C->journal, 0); /* kept where a run stopped: --resume reads it */
        free(C->fail_msgs);
    }
    free(P);
    free(C);
    return st;
}
