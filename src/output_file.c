/* output_file.c - how every chaoslab file is written: under a temporary name beside the target,
 * renamed into place only on success, so a failed run never clobbers an existing file; a run
 * that stopped part-way (solver failure, interrupt) is kept as TARGET.incomplete.h5 with
 * complete = 0; and the provenance every file carries (scene text, resolved configuration,
 * code and library versions, time of creation). Used by `run` (run.c) and `precision`. */
#include "run.h"
#include "symbolic.h"

#include <errno.h>
#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <sundials/sundials_config.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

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

/* Target checks that need no integration: a directory, or a directory we cannot write into. */
enum cl_status cl_output_check(const char *path, struct cl_error *e)
{
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        return cl_error_set(e, CL_ERR_IO, "%s: output path is a directory (expected a file name)", path);
    }
    char dir[CL_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *d = dirname(dir);
    if (stat(d, &st) != 0 || !S_ISDIR(st.st_mode)) {
        return cl_error_set(e, CL_ERR_IO, "%s: output directory %s does not exist", path, d);
    }
    if (access(d, W_OK) != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: output directory %s is not writable: %s", path, d,
                            strerror(errno));
    }
    return CL_OK;
}

static void tell_tmp(struct cl_output *o, const char *name)
{
    if (o->tmp_name && o->tmp_name_len) {
        snprintf(o->tmp_name, o->tmp_name_len, "%s", name);
    }
}

enum cl_status cl_output_open(struct cl_output *o, const char *target, char *tmp_name, size_t tmp_name_len,
                              struct cl_error *e)
{
    memset(o, 0, sizeof *o);
    snprintf(o->target, sizeof o->target, "%s", target);
    o->tmp_name = tmp_name;
    o->tmp_name_len = tmp_name_len;
    enum cl_status st = cl_output_check(target, e);
    if (st != CL_OK) {
        return st;
    }
    snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld", target, (long)getpid());
    tell_tmp(o, o->tmp);
    if (!(o->h = cl_h5_create(o->tmp, e))) {
        cl_output_discard(o, e);
        return e->code;
    }
    return CL_OK;
}

enum cl_status cl_output_restart(struct cl_output *o, struct cl_error *e)
{
    if (o->h) {
        cl_h5_close(o->h, NULL);
    }
    if (!(o->h = cl_h5_create(o->tmp, e))) {
        return e->code;
    }
    return CL_OK;
}

enum cl_status cl_output_provenance(struct cl_output *o, const struct cl_scene *sc, struct cl_error *e)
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

enum cl_status cl_output_commit(struct cl_output *o, struct cl_error *e)
{
    enum cl_status st = cl_h5_attr_long(o->h, "/", "complete", 1, e);
    if (st != CL_OK) {
        return st;
    }
    st = cl_h5_close(o->h, e);
    o->h = NULL;
    if (st != CL_OK) {
        return st;
    }
    if (rename(o->tmp, o->target) != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: cannot move the finished file into place: %s", o->target,
                            strerror(errno));
    }
    tell_tmp(o, "");
    return CL_OK;
}

void cl_output_sibling(const char *target, const char *suffix, char *buf, size_t len)
{
    size_t n = strlen(target);
    int h5 = n > 3 && strcmp(target + n - 3, ".h5") == 0;
    snprintf(buf, len, "%.*s%s", (int)(h5 ? n - 3 : n), target, suffix);
}

enum cl_status cl_output_keep(struct cl_output *o, double t_reached, const char *what, struct cl_error *e)
{
    char inc[CL_PATH_MAX + 32];
    struct cl_error e2 = {CL_OK, ""};
    cl_output_sibling(o->target, ".incomplete.h5", inc, sizeof inc);
    if (!o->h || cl_h5_attr_long(o->h, "/", "complete", 0, &e2) != CL_OK ||
        cl_h5_attr_string(o->h, "/", "error", e->msg, &e2) != CL_OK ||
        cl_h5_attr_double(o->h, "/", "t_reached", t_reached, &e2) != CL_OK) {
        return CL_ERR_IO;
    }
    enum cl_status st = cl_h5_close(o->h, &e2);
    o->h = NULL;
    if (st != CL_OK || rename(o->tmp, inc) != 0) {
        return CL_ERR_IO;
    }
    size_t len = strlen(e->msg);
    snprintf(e->msg + len, sizeof e->msg - len, "; %s in %s (marked incomplete)", what, inc);
    tell_tmp(o, "");
    return CL_OK;
}

void cl_output_discard(struct cl_output *o, struct cl_error *e)
{
    if (o->h) {
        cl_h5_close(o->h, NULL);
        o->h = NULL;
    }
    if (o->tmp[0]) {
        unlink(o->tmp);
    }
    tell_tmp(o, "");
    char *at = o->tmp[0] ? strstr(e->msg, o->tmp) : NULL;
    if (at) { /* name the target, not the temporary file that no longer exists */
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "%.*s%.600s%.400s", (int)(at - e->msg), e->msg, o->target, at + strlen(o->tmp));
        snprintf(e->msg, sizeof e->msg, "%s", msg);
    }
}
