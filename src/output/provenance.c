/* provenance.c - what produced every number of a chaoslab file, written at its root: the scene
 * (path, text, resolved configuration), the code and library versions (also `--version`), the
 * time of creation and the system (every file: cl_provenance_write); for a run, the method,
 * tolerances, wall times, the integrator's counters, the processes and threads, the sweep
 * (cl_provenance_write_run). An attribute a run does not apply to is not written (tolerances
 * with fixed steps, relaxation counters without relaxation, ...). Every root attribute has a row in
 * root_attrs below, its unit and description, which cl_provenance_describe writes into the file. */
#include "output/output.h"

#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_config.h>
#include <time.h>

#ifndef CL_VERSION
#define CL_VERSION "0.0.0"
#endif
#ifndef CL_GIT_REVISION
#define CL_GIT_REVISION "unknown"
#endif
/* CL_SUNDIALS_BUILD (from CMakeLists.txt) says which SUNDIALS build was linked: the optimised
 * one scripts/build-sundials makes from Debian's source package, or the binary package. */
#ifndef CL_SUNDIALS_BUILD
#define CL_SUNDIALS_BUILD "unknown build"
#endif

const char *cl_version(void)
{
    return CL_VERSION " (git " CL_GIT_REVISION ")";
}

const char *cl_versions_libs(void)
{
    static char buf[400];
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    snprintf(buf, sizeof buf, "SUNDIALS %s (%s), GSL %s, HDF5 %u.%u.%u, GiNaC %s", SUNDIALS_VERSION,
             CL_SUNDIALS_BUILD, GSL_VERSION, maj, min, rel, cl_sym_version());
    return buf;
}

/* The unit of an attribute in the system's energy unit (J for the built-in systems). */
#define ENERGY "<energy>"

/* Every attribute chaoslab writes at a file's root: its unit ("-": none, for a count, a ratio, a
 * flag or a text; "s" for times; ENERGY: the system's energy unit) and one line saying what it
 * holds. key: a scene key (cl_scene_keys) whose unit and doc the attribute takes instead (unit and
 * doc NULL; the key's "1" or "" is "-"). The file's attribute_units and attribute_descriptions
 * come from here (cl_provenance_describe); the result-file chapter of the manual lists them. */
static const struct {
    const char *name, *unit, *doc, *key;
} root_attrs[] = {
    /* every file (cl_provenance_write) */
    {"scene_path", "-", "the scene file as given on the command line", NULL},
    {"scene_text", "-", "the scene file's text as read (before --set)", NULL},
    {"config", "-", "every scene key with its effective value (defaults and --set included), one per line", NULL},
    {"chaoslab_version", "-", "version of chaoslab that wrote the file", NULL},
    {"git_revision", "-", "git revision chaoslab was built from (-dirty: with uncommitted changes)", NULL},
    {"libraries", "-", "versions of SUNDIALS (and which build), GSL, HDF5 and GiNaC linked", NULL},
    {"sundials_version", "-", "SUNDIALS version linked", NULL},
    {"sundials_build", "-", "which SUNDIALS build was linked (optimised from source, or the binary package)", NULL},
    {"gsl_version", "-", "GSL version linked", NULL},
    {"hdf5_version", "-", "HDF5 library version that wrote the file", NULL},
    {"created_utc", "-", "time the file was written, ISO 8601 in UTC", NULL},
    {"system", NULL, NULL, "system"},
    {"system_equations", "-", "a system written in the scene: its equations as derived, one per line", NULL},
    {"system_code", "-", "a system written in the scene: how its code was made (derived, compiled or loaded from the cache, its key)", NULL},
    /* a run: the method and its results (method_attrs) */
    {"method", "-", "integration method, its SUNDIALS (or chaoslab) name", NULL},
    {"method_alias", "-", "the method's short alias (\"\": none)", NULL},
    {"engine", "-", "integration library that ran the method (arkode_erk, arkode_sprk, cvode, gsl)", NULL},
    {"step_mode", "-", "adaptive (error-controlled steps) or fixed (integrator.dt)", NULL},
    {"outputs", "-", "how the output times were reached: exact stops or the integrator's interpolant", NULL},
    {"rtol", NULL, NULL, "integrator.rtol"},
    {"atol", NULL, NULL, "integrator.atol"},
    {"dt", NULL, NULL, "integrator.dt"},
    {"wall_time", "s", "wall-clock time of the integration (median over repeats)", NULL},
    {"wall_time_min", "s", "shortest wall-clock time over repeats", NULL},
    {"wall_time_max", "s", "longest wall-clock time over repeats", NULL},
    {"energy_initial", ENERGY, "energy E0 at time.start (sweep: of member 0)", NULL},
    {"max_energy_error", "-",
     "conservative system: max |E - E0|/|E0| over the outputs and members (absolute, in the energy unit, when E0 = 0)",
     NULL},
    {"max_energy_change", "-",
     "non-conservative system: max |E - E0|/|E0| over the outputs and members (absolute when E0 = 0)", NULL},
    {"max_energy_balance_error", ENERGY, "work integrated: max |E - E0 - W| over the outputs and members", NULL},
    /* a run: orders and counters, summed over a sweep's members (counter_attrs) */
    {"order", "-", "order of the method", NULL},
    {"embedded_order", "-", "order of the method's embedded error estimate (0: none)", NULL},
    {"stages", "-", "stages of the method per step", NULL},
    {"steps", "-", "accepted steps, total over the members", NULL},
    {"step_attempts", "-", "step attempts (accepted and rejected), total over the members", NULL},
    {"failed_steps", "-", "rejected steps (error-test failures), total over the members", NULL},
    {"rhs_evals", "-", "right-hand side evaluations, total over the members", NULL},
    {"root_evals", "-", "root-function evaluations by the SUNDIALS root finder (sections), total over the members",
     NULL},
    {"crossings_found", "-", "surface crossings the root finder returned (both directions), total over the members",
     NULL},
    {"members", "-", "sweep members run (1 without a sweep)", NULL},
    {"jac_evals", "-", "Jacobian evaluations by the integrator (CVODE BDF), total over the members", NULL},
    {"repeats", "-", "timed repeats of the integration (wall_time is their median)", NULL},
    {"threads", "-", "threads that ran sweep members", NULL},
    {"mpi_ranks", "-", "MPI processes that ran sweep members (1 without MPI)", NULL},
    {"relaxation", NULL, NULL, "integrator.relaxation"},
    {"relax_fn_evals", "-", "relaxation: energy evaluations by ARKODE's relaxation solver, total", NULL},
    {"relax_jac_evals", "-", "relaxation: energy-gradient evaluations, total", NULL},
    {"relax_fails", "-", "relaxation: steps whose relaxation failed (retried smaller), total", NULL},
    {"relax_bound_fails", "-", "relaxation: of relax_fails, those with the factor r outside [0.8, 1.2]", NULL},
    {"relax_solve_fails", "-", "relaxation: of relax_fails, those whose nonlinear solve for r failed", NULL},
    {"relax_solve_iters", "-", "relaxation: Newton iterations for r, total", NULL},
    {"relax_projections", "-", "relaxation: outputs projected back onto E = E0, total", NULL},
    {"relax_projection_iters", "-", "relaxation: Newton steps of the relax_projections, total", NULL},
    /* integrator.stability (stability_attrs) */
    {"steps_stability_limited", "-", "step attempts whose size the stability limit set, total", NULL},
    {"steps_accuracy_limited", "-", "step attempts whose size the error estimate set, total", NULL},
    {"stability_jac_evals", "-", "Jacobians the stability check evaluated, total", NULL},
    {"stability_eigen_solves", "-", "of stability_jac_evals, those that needed an eigenvalue solve (the norm bound did not settle it)", NULL},
    {"stability_limited_first_t", "s", "start of the first accepted step the stability limit sized", NULL},
    {"stability_limited_last_t", "s", "end of the last accepted step the stability limit sized", NULL},
    {"stability_limited_time_share", "-", "share of the integrated time covered by stability-sized steps (0 to 1)",
     NULL},
    /* a sweep (sweep_attrs) */
    {"sweep_key", "-", "the swept key, or the keys of a grid joined by \" x \"", NULL},
    {"sweep_values", "-", "the sweep's values as written in the scene (a grid: joined by \" x \")", NULL},
    {"sweep_members", "-", "members of the sweep (the product of sweep_shape)", NULL},
    {"sweep_keys", "-", "the swept keys, one element per key (the first varies slowest)", NULL},
    {"sweep_texts", "-", "each swept key's values as written, one element per key", NULL},
    {"sweep_shape", "-", "number of values of each swept key (member i is numpy.unravel_index(i, sweep_shape))",
     NULL},
    /* the run's outcome (run_scene.c, file.c, analysis/verify.c) */
    {"warnings", "-", "the scene's and the run's warnings, one per line (a result likely worthless)", NULL},
    {"failed_members", "-", "sweep.on_failure = record: members that failed (listed in /failures)", NULL},
    {"complete", "-", "1: the run finished; 0: it stopped part-way (see error and t_reached)", NULL},
    {"error", "-", "a run that stopped part-way: why", NULL},
    {"t_reached", "s", "a run that stopped part-way: the last time it reached", NULL},
    {"trust_horizon", "s",
     "verify.on: first time the run and its reference differ by more than verify.threshold (earliest member)", NULL},
    /* this index itself (cl_provenance_describe) */
    {"attribute_names", "-", "every root attribute's name; attribute_units and attribute_descriptions in this order",
     NULL},
    {"attribute_units", "-", "each root attribute's unit, in the order of attribute_names (\"-\": none)", NULL},
    {"attribute_descriptions", "-", "what each root attribute holds, in the order of attribute_names", NULL},
};

static const char *const index_names[] = {"attribute_names", "attribute_units", "attribute_descriptions"};

/* The unit and description of root attribute name ("" and "" when the table lacks it). */
static void root_attr_doc(const char *name, const char *energy_unit, const char **unit, const char **doc)
{
    *unit = *doc = "";
    for (size_t i = 0; i < sizeof root_attrs / sizeof root_attrs[0]; i++) {
        if (strcmp(root_attrs[i].name, name) != 0) {
            continue;
        }
        *unit = root_attrs[i].unit ? root_attrs[i].unit : "";
        *doc = root_attrs[i].doc ? root_attrs[i].doc : "";
        for (const struct cl_key *k = cl_scene_keys; root_attrs[i].key && k->group; k++) {
            char full[128];
            snprintf(full, sizeof full, "%s%s%s", k->group, *k->group ? "." : "", k->name);
            if (strcmp(full, root_attrs[i].key) == 0) {
                *unit = !*k->unit || strcmp(k->unit, "1") == 0 ? "-" : k->unit;
                *doc = k->doc;
            }
        }
        if (strcmp(*unit, ENERGY) == 0) {
            *unit = *energy_unit ? energy_unit : "J";
        }
        return;
    }
}

struct names {
    char **v;
    int n, cap;
};

static int add_name(const char *name, void *user)
{
    struct names *ns = user;
    for (int i = 0; i < 3; i++) {
        if (strcmp(name, index_names[i]) == 0) {
            return 0; /* listed at the end */
        }
    }
    if (ns->n == ns->cap) {
        int cap = ns->cap ? 2 * ns->cap : 64;
        char **v = realloc(ns->v, (size_t)cap * sizeof *v);
        if (!v) {
            return 1;
        }
        ns->v = v;
        ns->cap = cap;
    }
    return (ns->v[ns->n] = strdup(name)) ? (ns->n++, 0) : 1;
}

enum cl_status cl_provenance_describe(struct cl_output *o, struct cl_error *e)
{
    struct names ns = {NULL, 0, 0};
    enum cl_status st = cl_h5_attr_each(o->h, "/", add_name, &ns, e);
    int n = ns.n + 3;
    const char **names = st == CL_OK ? malloc((size_t)n * sizeof *names) : NULL;
    const char **units = st == CL_OK ? malloc((size_t)n * sizeof *units) : NULL;
    const char **docs = st == CL_OK ? malloc((size_t)n * sizeof *docs) : NULL;
    if (st == CL_OK && (!names || !units || !docs)) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; st == CL_OK && i < n; i++) {
        names[i] = i < ns.n ? ns.v[i] : index_names[i - ns.n];
        root_attr_doc(names[i], o->energy_unit, &units[i], &docs[i]);
    }
    if (st == CL_OK && (cl_h5_attr_strings(o->h, "/", "attribute_names", n, names, e) != CL_OK ||
                        cl_h5_attr_strings(o->h, "/", "attribute_units", n, units, e) != CL_OK ||
                        cl_h5_attr_strings(o->h, "/", "attribute_descriptions", n, docs, e) != CL_OK)) {
        st = e->code;
    }
    for (int i = 0; i < ns.n; i++) {
        free(ns.v[i]);
    }
    free(ns.v);
    free(names);
    free(units);
    free(docs);
    return st;
}

enum cl_status cl_provenance_write(struct cl_output *o, const struct cl_scene *sc, struct cl_error *e)
{
    char utc[64], h5v[64];
    time_t tt = time(NULL);
    struct tm tmv;
    gmtime_r(&tt, &tmv);
    strftime(utc, sizeof utc, "%Y-%m-%dT%H:%M:%SZ", &tmv);
    unsigned maj = 0, min = 0, rel = 0;
    H5get_libversion(&maj, &min, &rel);
    snprintf(h5v, sizeof h5v, "%u.%u.%u", maj, min, rel);
    snprintf(o->energy_unit, sizeof o->energy_unit, "%s", cl_system_energy_unit(sc->sys));
    const struct {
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
        {"hdf5_version", h5v},
        {"created_utc", utc},
        {"system", sc->sys->name},
    };
    for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++) {
        if (cl_h5_attr_string(o->h, "/", strs[i].name, strs[i].value, e) != CL_OK) {
            return e->code;
        }
    }
    if (sc->sys->equations && (cl_h5_attr_string(o->h, "/", "system_equations", sc->sys->equations, e) != CL_OK ||
                               cl_h5_attr_string(o->h, "/", "system_code", sc->sys->code_note, e) != CL_OK)) {
        return e->code;
    }
    return CL_OK;
}

/* The method and its step mode, tolerances, wall times and energy errors. */
static enum cl_status method_attrs(struct cl_h5 *h, const struct cl_scene *sc, const struct cl_run_result *r,
                                   struct cl_error *e)
{
    const struct cl_method *mt = sc->meth;
    const struct {
        const char *name, *value;
    } strs[] = {
        {"method", mt->name},
        {"method_alias", mt->alias ? mt->alias : ""},
        {"engine", cl_method_engine_name(mt)},
        {"step_mode", sc->dt > 0.0 ? "fixed" : "adaptive"},
        {"outputs", r->output_note},
    };
    for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++) {
        if (cl_h5_attr_string(h, "/", strs[i].name, strs[i].value, e) != CL_OK) {
            return e->code;
        }
    }
    const struct {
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
        {sc->conservative ? "max_energy_error" : "max_energy_change", isnan(r->e0) ? NAN : r->max_rel_energy_error},
        {"max_energy_balance_error", sc->work ? r->max_balance_error : NAN},
    };
    for (size_t i = 0; i < sizeof dbl / sizeof dbl[0]; i++) {
        if (isnan(dbl[i].v)) {
            continue; /* not applicable (no tolerances with fixed steps, no energy, no work) */
        }
        if (cl_h5_attr_double(h, "/", dbl[i].name, dbl[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    return CL_OK;
}

/* The method's orders, the integrator's counters, members, repeats, threads and processes; the
 * relaxation counters when it relaxed. */
static enum cl_status counter_attrs(struct cl_h5 *h, const struct cl_scene *sc, const struct cl_run_result *r,
                                    const struct cl_sweep_processes *ps, struct cl_error *e)
{
    const struct cl_method *mt = sc->meth;
    const struct {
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
        {"threads", r->threads},
        {ps->processes_attr, ps->processes},
        {"relaxation", sc->relaxation},
    };
    for (size_t i = 0; i < sizeof lng / sizeof lng[0]; i++) {
        if (cl_h5_attr_long(h, "/", lng[i].name, lng[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    const struct {
        const char *name;
        long v;
    } rlx[] = { /* relaxation only (ARKodeGetNumRelax*; projections: outputs put back onto E = E0) */
        {"relax_fn_evals", r->stats.relax_fn_evals},
        {"relax_jac_evals", r->stats.relax_jac_evals},
        {"relax_fails", r->stats.relax_fails},
        {"relax_bound_fails", r->stats.relax_bound_fails},
        {"relax_solve_fails", r->stats.relax_solve_fails},
        {"relax_solve_iters", r->stats.relax_solve_iters},
        {"relax_projections", r->stats.projections},
        {"relax_projection_iters", r->stats.projection_iters},
    };
    for (size_t i = 0; sc->relaxation && i < sizeof rlx / sizeof rlx[0]; i++) {
        if (cl_h5_attr_long(h, "/", rlx[i].name, rlx[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    return CL_OK;
}

/* integrator.stability only (README "Stability-limited steps"): how many steps the stability
 * bound limited and when. */
static enum cl_status stability_attrs(struct cl_h5 *h, const struct cl_stats *sb, struct cl_error *e)
{
    const struct {
        const char *name;
        long v;
    } stl[] = {
        {"steps_stability_limited", sb->stab_limited},
        {"steps_accuracy_limited", sb->acc_limited},
        {"stability_jac_evals", sb->stab_jac_evals},
        {"stability_eigen_solves", sb->stab_eigen_solves},
    };
    const struct {
        const char *name;
        double v;
    } std[] = { /* NAN (no stability-limited step): not written */
        {"stability_limited_first_t", sb->stab_first_t},
        {"stability_limited_last_t", sb->stab_last_t},
        {"stability_limited_time_share", sb->stab_span > 0 ? sb->stab_time / sb->stab_span : NAN},
    };
    for (size_t i = 0; sb->stab_checked && i < sizeof stl / sizeof stl[0]; i++) {
        if (cl_h5_attr_long(h, "/", stl[i].name, stl[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    for (size_t i = 0; sb->stab_checked && i < sizeof std / sizeof std[0]; i++) {
        if (!isnan(std[i].v) && cl_h5_attr_double(h, "/", std[i].name, std[i].v, e) != CL_OK) {
            return e->code;
        }
    }
    return CL_OK;
}

/* A sweep's keys: one key, its name and text; a grid, "KEY1 x KEY2" and "TEXT1 x TEXT2";
 * sweep_keys, sweep_texts and sweep_shape list each key (the first varies slowest). */
static enum cl_status sweep_attrs(struct cl_h5 *h, const struct cl_scene *sc, struct cl_error *e)
{
    char keys[CL_SWEEP_KEYS_MAX * 100], texts[CL_SWEEP_KEYS_MAX * 260];
    const char *kv[CL_SWEEP_KEYS_MAX], *tv[CL_SWEEP_KEYS_MAX];
    long shape[CL_SWEEP_KEYS_MAX];
    for (int k = 0; k < sc->sweep_nkeys; k++) {
        kv[k] = sc->sweep_keys[k];
        tv[k] = sc->sweep_texts[k];
        shape[k] = sc->sweep_len[k];
    }
    cl_scene_sweep_join(sc, 0, " x ", keys, sizeof keys);
    cl_scene_sweep_join(sc, 1, " x ", texts, sizeof texts);
    if (cl_h5_attr_string(h, "/", "sweep_key", keys, e) != CL_OK ||
        cl_h5_attr_string(h, "/", "sweep_values", texts, e) != CL_OK ||
        cl_h5_attr_long(h, "/", "sweep_members", sc->sweep_n, e) != CL_OK ||
        cl_h5_attr_strings(h, "/", "sweep_keys", sc->sweep_nkeys, kv, e) != CL_OK ||
        cl_h5_attr_strings(h, "/", "sweep_texts", sc->sweep_nkeys, tv, e) != CL_OK ||
        cl_h5_attr_longs(h, "/", "sweep_shape", sc->sweep_nkeys, shape, e) != CL_OK) {
        return e->code;
    }
    return CL_OK;
}

enum cl_status cl_provenance_write_run(struct cl_output *o, const struct cl_scene *sc, const struct cl_run_result *r,
                                       const struct cl_sweep_processes *ps, struct cl_error *e)
{
    if (cl_provenance_write(o, sc, e) != CL_OK || method_attrs(o->h, sc, r, e) != CL_OK ||
        counter_attrs(o->h, sc, r, ps, e) != CL_OK || stability_attrs(o->h, &r->stats, e) != CL_OK ||
        (sc->sweep_n && sweep_attrs(o->h, sc, e) != CL_OK)) {
        return e->code;
    }
    return CL_OK;
}
