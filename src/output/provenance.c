/* provenance.c - what produced every number of a chaoslab file, written at its root: the scene
 * (path, text, resolved configuration), the code and library versions (also `--version`), the
 * time of creation and the system (every file: cl_provenance_write); for a run, the method,
 * tolerances, wall times, the integrator's counters, the processes and threads, the sweep
 * (cl_provenance_write_run). An attribute a run does not apply to is not written (tolerances
 * with fixed steps, relaxation counters without relaxation, ...). */
#include "output/output.h"
#include "system/system.h"

#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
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
    struct cl_method_about mt;
    cl_method_describe(sc->meth, &mt);
    const struct {
        const char *name, *value;
    } strs[] = {
        {"method", mt.name},
        {"method_alias", mt.alias ? mt.alias : ""},
        {"engine", cl_method_engine_name(sc->meth)},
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
    struct cl_method_about mt;
    cl_method_describe(sc->meth, &mt);
    const struct {
        const char *name;
        long v;
    } lng[] = {
        {"order", mt.q},
        {"embedded_order", mt.p},
        {"stages", mt.stages},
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
