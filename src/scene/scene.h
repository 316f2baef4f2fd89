/* scene.h - what the scene's reader shares inside the library: sweep values (sweep.c), the
 * stroboscopic section's resolution (resolve.c), and what the analyses' checks of their own keys
 * are given (checks.c). The scene itself (struct cl_scene) is the commands' API: chaoslab.h. */
#ifndef CL_SCENE_H
#define CL_SCENE_H

#include "util.h"

/* Split "a, b, c" at top-level commas into at most max parts of at most 128 characters; returns
 * the count, or -1 when there are more or longer parts. */
int cl_sweep_split(const char *v, char parts[][128], int max);
/* The member values of "range(start, stop, step)" or "[v1, v2, ...]" (stop included when it lies
 * on the grid, to 1e-9 step) into *out (malloc'ed, caller frees). Returns the count, or -1
 * with what[wl] saying what is wrong. */
int cl_sweep_parse(const char *v, double **out, char *what, size_t wl);

/* section.period and section.phase of one member into sc->section_period, ->section_phase and
 * ->has_strobe (the period may depend on a swept parameter). 0, or -1 with *key the key at fault
 * and what[wl] the reason. */
int cl_scene_resolve_strobe(struct cl_scene *sc, const char **key, char *what, size_t wl);

/* The entries of a scene being checked (key, value, line): where a message points. */
struct cl_scene_read {
    const struct cl_scene_entry *ent;
    int n;
};
/* Refuse the scene: e->msg = "SCENE:LINE: KEY: what", LINE the line of key's entry ("--set" when it
 * was set there; the scene's name alone when it is not in the scene). Returns CL_ERR_SCENE. */
enum cl_status cl_scene_refuse(const struct cl_scene *sc, const struct cl_scene_read *rd, const char *key,
                               const char *what, struct cl_error *e);
/* Every analysis's check of its own keys (struct cl_analysis.check), in registry order: the first
 * refusal wins. Defined in registry.c beside cl_analyses[]: the scene reaches the analyses through
 * the registry, as it reaches the systems and methods, and never includes analysis/. */
enum cl_status cl_registry_check_scene(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e);

/* What an analysis is to the scene's relations between keys (struct cl_analysis.traits;
 * scene/checks.c asks cl_registry_wanted, so that no relation names an analysis). */
enum cl_analysis_trait {
    CL_AN_RESULT = 1u << 0,      /* a result of its own: the scene asks for something */
    CL_AN_NO_TRAJECTORY = 1u << 1, /* with it, output.trajectory = auto is off */
    CL_AN_TANGENT = 1u << 2,     /* integrates the tangent system: no work W, no relaxation */
    CL_AN_CROSSINGS = 1u << 3,   /* its points come from stops or re-integrations: no relaxation */
};

/* 1 when sc asks for an analysis with every trait of traits: the first in registry order, its key
 * (*key, "lyapunov.exponents") and what a refusal calls it (*noun, "a Lyapunov analysis"), either
 * pointer may be NULL; 0 when none. */
int cl_registry_wanted(const struct cl_scene *sc, unsigned traits, const char **key, const char **noun);

#endif /* CL_SCENE_H */
