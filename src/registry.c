/* registry.c - the static tables that name every system factory, method, analysis and sweep
 * executor chaoslab has (each method names its engine: methods.c).
 * Adding a system: one file system_<name>.c defining cl_system_<name>_factory, plus one line
 * below; the same for the others. */
#include "run.h"
#include "scene/scene.h"
#include "engine/engine.h"
#include "sweep/sweep.h"

#include <stdio.h>
#include <string.h>

extern const struct cl_system_factory cl_system_spring_pendulum_factory;
extern const struct cl_system_factory cl_system_pendulum_factory;
extern const struct cl_system_factory cl_system_thesis_ivp_factory;
extern const struct cl_system_factory cl_system_lagrangian_factory;
extern const struct cl_system_factory cl_system_ode_factory;

const struct cl_system_factory *const cl_system_factories[] = {
    &cl_system_spring_pendulum_factory,
    &cl_system_pendulum_factory,
    &cl_system_thesis_ivp_factory,
    &cl_system_lagrangian_factory,
    &cl_system_ode_factory,
    NULL,
};

const struct cl_system_factory *cl_registry_factory(const char *name)
{
    for (int i = 0; cl_system_factories[i]; i++) {
        if (strcmp(cl_system_factories[i]->name, name) == 0) {
            return cl_system_factories[i];
        }
    }
    return NULL;
}

const struct cl_system *cl_registry_system(const char *name)
{
    const struct cl_system_factory *f = cl_registry_factory(name);
    return f ? f->builtin : NULL;
}

const struct cl_method *cl_registry_method(const char *name)
{
    for (int i = 0; cl_methods[i].name; i++) {
        if (strcmp(cl_methods[i].name, name) == 0 || (cl_methods[i].alias && strcmp(cl_methods[i].alias, name) == 0) ||
            (cl_methods[i].former && strcmp(cl_methods[i].former, name) == 0)) {
            return &cl_methods[i];
        }
    }
    return NULL;
}

const char *cl_registry_method_list(void)
{
    static char buf[2048];
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; cl_methods[i].name; i++) {
        const char *nm = cl_methods[i].alias ? cl_methods[i].alias : cl_methods[i].name;
        n += (size_t)snprintf(buf + n, sizeof buf - n, "%s%s", i ? ", " : "", nm);
        if (n >= sizeof buf) {
            break;
        }
    }
    return buf;
}

/* The analyses a scene can ask for, in the order their datasets are made and their hooks run.
 * Adding an analysis: one file analysis/<name>.c defining its struct cl_analysis (its hooks, its
 * list text, datasets and figures), its declaration and one line here, and its keys. */
extern const struct cl_analysis cl_analysis_trajectory; /* analysis/trajectory.c */
extern const struct cl_analysis cl_analysis_section;    /* analysis/section.c */
extern const struct cl_analysis cl_analysis_strobe;     /* analysis/section.c */
extern const struct cl_analysis cl_analysis_bifurcation; /* analysis/section.c */
extern const struct cl_analysis cl_analysis_sensitivity; /* analysis/sensitivity.c */
extern const struct cl_analysis cl_analysis_verify;     /* analysis/verify.c (last: it compares the others' rows) */
extern const struct cl_analysis cl_analysis_lyapunov;   /* analysis/lyapunov.c */
extern const struct cl_analysis cl_analysis_chaos;      /* analysis/chaos.c (after lyapunov: its tangent columns follow) */
const struct cl_analysis *const cl_analyses[] = {
    &cl_analysis_trajectory,
    &cl_analysis_section,
    &cl_analysis_strobe,
    &cl_analysis_bifurcation,
    &cl_analysis_lyapunov,
    &cl_analysis_chaos,
    &cl_analysis_sensitivity,
    &cl_analysis_verify,
    NULL,
};

int cl_registry_analysis_docs(int i, const char **name, const char **doc, const struct cl_doc_row **outputs,
                              const struct cl_figure **figures)
{
    for (int k = 0; k < i; k++) {
        if (!cl_analyses[k]) {
            return 0;
        }
    }
    const struct cl_analysis *an = cl_analyses[i];
    if (!an) {
        return 0;
    }
    *name = an->name;
    *doc = an->list_doc;
    *outputs = an->outputs_doc;
    *figures = an->figures;
    return 1;
}

/* The first analysis, in the order above, that sc asks for with every trait of traits (scene/scene.h). */
int cl_registry_wanted(const struct cl_scene *sc, unsigned traits, const char **key, const char **noun)
{
    for (int i = 0; cl_analyses[i]; i++) {
        const struct cl_analysis *an = cl_analyses[i];
        if ((an->traits & traits) == traits && an->wanted(sc)) {
            if (key) {
                *key = an->key;
            }
            if (noun) {
                *noun = an->noun;
            }
            return 1;
        }
    }
    return 0;
}

/* Every analysis's check of its own keys, in the order above (scene/checks.c, one row of its table). */
enum cl_status cl_registry_check_scene(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    for (int i = 0; cl_analyses[i]; i++) {
        enum cl_status st = cl_analyses[i]->check ? cl_analyses[i]->check(sc, rd, e) : CL_OK;
        if (st != CL_OK) {
            return st;
        }
    }
    return CL_OK;
}

/* Sweep executors; the first is the default. Adding one: a file sweep/<name>.c, one line here. */
const struct cl_executor *const cl_executors[] = {
    &cl_executor_openmp,
    &cl_executor_serial,
#ifdef CL_HAVE_MPI
    &cl_executor_mpi,
#endif
    NULL,
};

const struct cl_executor *cl_registry_executor(const char *name)
{
    for (int i = 0; cl_executors[i]; i++) {
        if (strcmp(cl_executors[i]->name, name) == 0) {
            return cl_executors[i];
        }
    }
    return NULL;
}
