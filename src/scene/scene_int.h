/* scene_int.h - what the files of scene/ share and nothing else sees: the reader's entries, a key of
 * the scene as the reader finds it, and the passes of reading a scene (scene.c runs them in order:
 * read.c collects, resolve.c sets the struct, checks.c relates the keys, keys.c dumps the result). */
#ifndef CL_SCENE_INT_H
#define CL_SCENE_INT_H

#include "scene/scene.h"

#include <stdio.h>

#define MAX_ENTRIES 256
#define MAX_VALUE ((int)sizeof(((struct cl_scene_entry *)0)->value))

/* The state of pass 1 (read.c), then the entries every later pass reads. */
struct reader {
    struct cl_scene *sc;
    struct cl_scene_entry *ent;
    int n;
    const char *pos;      /* reader position in sc->text */
    int line;             /* line number of the line last handed to inih */
    char msg[1024];       /* first error */
    int err_line;
    int indented;         /* the line last handed to inih starts with a space or tab */
    int derived[MAX_ENTRIES]; /* entries whose values are expressions of other keys (cl_derive_add), in order */
    int nderived;
};

/* The names a value of a system key may use: every parameter, initial value and effect parameter. */
#define CL_DERIVE_NAMES (CL_MAX_PARAMS + CL_MAX_DIM + CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS)

/* A key whose value is an expression of other keys (derive.c): sc->derived, in evaluation order. */
struct cl_scene_derived {
    char key[96];                  /* the key, e.g. "initial.px" */
    char text[sizeof(((struct cl_scene_entry *)0)->value)]; /* its value as written */
    int line;                      /* its line in the scene (0: --set) */
    struct cl_syskey s;            /* the key: where its value lives, its unit and bound */
    int self;                      /* its index among the names (derive.c's table, in cl_system_keys order) */
    unsigned char uses[CL_DERIVE_NAMES]; /* 1 for each name its expression uses */
};

/* A key of the scene: a row of cl_scene_keys, or (k == NULL) a key of the system. */
struct keyref {
    const struct cl_key *k;
    struct cl_syskey s;
};

/* ---- keys.c: the key table ---- */

/* "group.name" of a table row ("name" for a top-level key). */
void cl_keys_name(const struct cl_key *k, char *buf, size_t len);
/* The one walk over every key a scene with system sys admits, in table order, then the system's keys
 * (cl_system_keys): fn(ref, "group.name", user); stops at fn's first nonzero and returns it. */
int cl_keys_walk(const struct cl_system *sys, int (*fn)(const struct keyref *ref, const char *name, void *user),
                 void *user);
/* Find key among the keys of a scene with system sys. Returns 1 and fills *ref, or 0. */
int cl_keys_find(const struct cl_system *sys, const char *key, struct keyref *ref);
/* 1 for keys that can be swept: those whose admissible values do not depend on other keys. */
int cl_keys_sweepable(const struct keyref *ref);
/* sc->config: the resolved configuration, one "key = value  # unit" line per key. */
void cl_keys_config(struct cl_scene *sc);

/* ---- read.c: text to entries ---- */

/* Read the file into sc->text (owned) with the checks inih cannot do. */
enum cl_status cl_read_text(struct cl_scene *sc, const char *path, struct cl_error *e);
/* What inih cannot check itself: binary data, overlong lines (inih r55 cuts them silently). */
enum cl_status cl_read_check_text(const char *path, const char *buf, size_t n, struct cl_error *e);
/* Pass 1: every (key, value, line) of r->sc->text, then the --set overrides, into r. */
enum cl_status cl_read_entries(struct reader *r, const char *path, const char *const *sets, int nsets,
                               struct cl_error *e);
/* The index of key's entry, or -1. */
int cl_read_find(const struct cl_scene_entry *ent, int n, const char *key);

/* ---- resolve.c: entries to the struct ---- */

/* Read value v for key ref into sc. Returns 0, or -1 with what[] saying what is wrong. */
int cl_resolve_value(struct cl_scene *sc, const struct keyref *ref, const char *v, char *what, size_t wl);
/* The table's defaults, then the system instance made by its factory from the entries. */
enum cl_status cl_resolve_system(struct cl_scene *sc, struct reader *r, struct cl_error *e);
/* Pass 2: every entry not taken by the system's factory against the keys of this system. */
enum cl_status cl_resolve_entries(struct cl_scene *sc, struct reader *r, struct cl_error *e);
/* output.file's default: the scene's name with .h5, in the current directory. */
void cl_resolve_out_file(struct cl_scene *sc);
/* Read "k1, k2, k3, k4, k5" (constant expressions) into k; 0, or -1 if it is not five numbers. */
int cl_resolve_soderlind(const char *text, double k[5]);

/* v as a message quotes it: whole up to 60 bytes, else its first 57 and "…" (into buf). */
const char *cl_resolve_clip(const char *v, char buf[64]);

/* ---- derive.c: values that are expressions of other keys ---- */

/* Entry en (of r->ent, index i) for key ref did not read as a number: when its value is an
 * expression of the names (parameters, initial values, effect parameters, by their short names),
 * note it in r->derived and return 0; else -1, with what[] filled for an unknown name (left as
 * the caller's message for a syntax error or an expression of numbers only). */
int cl_derive_add(struct reader *r, int i, const struct keyref *ref, char *what, size_t wl);
/* After every entry is read: the noted entries into sc->derived in dependency order, refusing a
 * name of an effect that is off and a cycle ("SCENE:LINE: KEY: ..."); then their values for the
 * scene, refused (CL_ERR_SCENE) when one has no real value and there is no sweep. */
enum cl_status cl_derive_prepare(struct cl_scene *sc, struct reader *r, struct cl_error *e);
/* The derived keys of sc, in order, from its current values (a member's, after its swept values).
 * 0; or -1 with what[] = "KEY = TEXT: no real value (REASON) for NAME = V, ..." (or out of range):
 * the first key without a value, which keeps its earlier value. */
int cl_derive_eval(struct cl_scene *sc, char *what, size_t wl);

/* ---- checks.c: the relations between keys ---- */

/* Required keys and every relation between keys (after every key is read), in table order. */
enum cl_status cl_checks_run(struct cl_scene *sc, struct reader *rd, struct cl_error *e);
/* sc->warnings: what is allowed but likely a mistake. */
void cl_checks_warnings(struct cl_scene *sc);

#endif /* CL_SCENE_INT_H */
