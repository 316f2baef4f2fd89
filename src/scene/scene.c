/* scene.c - scenes: loading one (the passes below), a sweep member's copy, freeing, and the message
 * that refuses a scene at a key's line.
 *
 * A scene is an INI file. Keys are GROUP.KEY: "[time]" then "end = 40" is time.end; a key
 * before any [group] may be written in full ("time.end = 40") or be the top-level "system".
 * Every value is text and is read by one function whatever its source (resolve.c).
 *
 * Reading happens in passes (scene_parse): collect every (key, value, line) with duplicate and
 * syntax checks (read.c, cl_read_entries); make the system instance with its factory, which may read
 * entries of its own (resolve.c, cl_resolve_system); resolve the other entries against the key table
 * and the instance's keys parameters.*, initial.*, effects.* (cl_resolve_entries, one walk:
 * cl_keys_walk); then the relations between keys (checks.c, its one table `relations`, which also
 * runs every analysis's check of its own keys). The first error stops the run with
 * "SCENE:LINE: KEY: what is wrong (expected ...)"; nothing is written before the scene is fully
 * checked. The scene and the caller's buffers hold all the state. */
#include "scene/scene_int.h"

#include <stdlib.h>
#include <string.h>

static enum cl_status scene_parse(struct cl_scene *sc, const char *path, const char *const *sets, int nsets,
                                  struct cl_error *e);

enum cl_status cl_scene_load(struct cl_scene *sc, const char *path, const char *const *sets,
                             int nsets, struct cl_error *e)
{
    memset(sc, 0, sizeof *sc);
    enum cl_status st = cl_read_text(sc, path, e);
    return st != CL_OK ? st : scene_parse(sc, path, sets, nsets, e);
}

enum cl_status cl_scene_load_text(struct cl_scene *sc, const char *name, const char *text, size_t len,
                                  const char *const *sets, int nsets, struct cl_error *e)
{
    memset(sc, 0, sizeof *sc);
    if (len > (1u << 20)) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: scene larger than 1 MiB (expected a small text file)", name);
    }
    enum cl_status st = cl_read_check_text(name, text, len, e);
    if (st != CL_OK) {
        return st;
    }
    if (!(sc->text = malloc(len + 1))) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    memcpy(sc->text, text, len);
    sc->text[len] = '\0';
    return scene_parse(sc, name, sets, nsets, e);
}

/* Parse sc->text (owned by sc; freed on failure, with the system instance). */
static enum cl_status scene_parse(struct cl_scene *sc, const char *path, const char *const *sets, int nsets,
                                  struct cl_error *e)
{
    struct reader r;
    enum cl_status st;

    snprintf(sc->path, sizeof sc->path, "%s", path);
    memset(&r, 0, sizeof r);
    r.sc = sc;
    r.ent = calloc(MAX_ENTRIES, sizeof *r.ent);
    if (!r.ent) {
        free(sc->text);
        sc->text = NULL;
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if ((st = cl_read_entries(&r, path, sets, nsets, e)) != CL_OK || (st = cl_resolve_system(sc, &r, e)) != CL_OK ||
        (st = cl_resolve_entries(sc, &r, e)) != CL_OK || (st = cl_derive_prepare(sc, &r, e)) != CL_OK ||
        (st = cl_checks_run(sc, &r, e)) != CL_OK) {
        free(r.ent);
        cl_scene_free(sc);
        return st;
    }
    if (!sc->output_file[0]) {
        cl_resolve_out_file(sc);
    }
    cl_checks_warnings(sc);
    cl_keys_config(sc);
    free(r.ent);
    return CL_OK;
}

void cl_scene_free(struct cl_scene *sc)
{
    free(sc->text);
    sc->text = NULL;
    free(sc->derived);
    sc->derived = NULL;
    sc->nderived = 0;
    for (int k = 0; k < CL_SWEEP_KEYS_MAX; k++) {
        free(sc->sweep_vals[k]);
        sc->sweep_vals[k] = NULL;
    }
    if (sc->sys && sc->sys_factory) {
        sc->sys_factory->destroy((struct cl_system *)sc->sys); /* the scene owns its instance */
    }
    sc->sys = NULL;
    sc->sys_factory = NULL;
}

enum cl_status cl_scene_member(const struct cl_scene *sc, int i, struct cl_scene *out,
                               struct cl_error *e)
{
    struct keyref ref;
    char what[1024], num[40], name[512];
    double v[CL_SWEEP_KEYS_MAX];
    memcpy(out, sc, sizeof *out);
    if (!sc->sweep_n) {
        return CL_OK;
    }
    cl_scene_member_values(sc, i, v);
    for (int k = 0; k < sc->sweep_nkeys; k++) {
        if (!cl_keys_find(sc->sys, sc->sweep_keys[k], &ref)) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: swept key %s not found", sc->path, sc->sweep_keys[k]);
        }
        snprintf(num, sizeof num, "%.17g", v[k]);
        if (cl_resolve_value(out, &ref, num, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s member %d: %s", sc->path, sc->sweep_keys[k], i, what);
        }
    }
    if (cl_derive_eval(out, what, sizeof what) != 0) {
        /* a value without a real value for this member: the member fails, as an integration that fails */
        return cl_error_set(e, CL_ERR_SOLVER, "%s", what);
    }
    const char *key;
    if (cl_scene_resolve_strobe(out, &key, what, sizeof what) != 0) {
        cl_scene_member_name(sc, i, name, sizeof name);
        return cl_error_set(e, CL_ERR_SCENE, "with sweep member %d (%s), %s %s", i, name, key, what);
    }
    return CL_OK;
}

enum cl_status cl_scene_refuse(const struct cl_scene *sc, const struct cl_scene_read *rd, const char *key,
                               const char *what, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32];
    int i = cl_read_find(rd->ent, rd->n, key);
    return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_util_where(sc->path, i >= 0 ? rd->ent[i].line : -1, wb,
                                                                      sizeof wb), key, what);
}
