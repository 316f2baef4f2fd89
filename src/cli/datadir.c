/* datadir.c - where chaoslab finds its data, the gnuplot scripts (`plot`, `animate`) and the example
 * scenes, never through a path of the machine it was built on:
 *   1. $CHAOSLAB_DATA, a directory holding scripts/ and scenes/;
 *   2. relative to the binary: BINDIR/CL_DATA_REL (an installed chaoslab, PREFIX/bin/chaoslab and
 *      PREFIX/share/chaoslab; CMakeLists.txt computes the relative path from the install layout);
 *   3. the source tree, for the binary in its own build tree only (its directory is CL_BUILD_DIR or
 *      below it): CL_SOURCE_DIR/scripts/gnuplot and CL_SOURCE_DIR/data/scenes (installed, the gnuplot
 *      scripts are PREFIX/share/chaoslab/scripts).
 * The first whose scripts directory holds lib.gp wins. */
#include "cli/cli.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef CL_DATA_REL
#define CL_DATA_REL "../share/chaoslab"
#endif
#ifndef CL_BUILD_DIR
#define CL_BUILD_DIR ""
#endif
#ifndef CL_SOURCE_DIR
#define CL_SOURCE_DIR ""
#endif

static struct {
    int done;
    char scripts[2 * CL_PATH_MAX], scenes[2 * CL_PATH_MAX];
    char how[4 * CL_PATH_MAX]; /* how they were found, or where they were looked for */
} D;

static int has_lib(const char *scripts)
{
    char p[CL_PATH_MAX + 32];
    struct stat st;
    snprintf(p, sizeof p, "%.*s/lib.gp", CL_PATH_MAX, scripts);
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* dir in canonical form, in place (unchanged when it does not exist). */
static void canon(char *dir, size_t len)
{
    char *r = realpath(dir, NULL);
    if (r) {
        snprintf(dir, len, "%s", r);
    }
    free(r);
}

static void find(void)
{
    char exe[CL_PATH_MAX] = "", bindir[CL_PATH_MAX] = "", rel[2 * CL_PATH_MAX], build[CL_PATH_MAX];
    const char *env = getenv("CHAOSLAB_DATA");
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    D.done = 1;
    if (n > 0) {
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        snprintf(bindir, sizeof bindir, "%.*s", slash ? (int)(slash - exe) : 0, exe);
    }
    if (env && *env) {
        snprintf(D.scripts, sizeof D.scripts, "%.*s/scripts", CL_PATH_MAX, env);
        snprintf(D.scenes, sizeof D.scenes, "%.*s/scenes", CL_PATH_MAX, env);
        snprintf(D.how, sizeof D.how, "%.*s (CHAOSLAB_DATA)%s", CL_PATH_MAX, env,
                 has_lib(D.scripts) ? "" : ": has no scripts/lib.gp");
        if (!has_lib(D.scripts)) {
            D.scripts[0] = D.scenes[0] = '\0';
        }
        return;
    }
    snprintf(rel, sizeof rel, "%.*s/%s", CL_PATH_MAX, bindir, CL_DATA_REL);
    canon(rel, sizeof rel);
    char s[3 * CL_PATH_MAX];
    snprintf(s, sizeof s, "%.*s/scripts", CL_PATH_MAX, rel);
    if (bindir[0] && has_lib(s)) {
        snprintf(D.scripts, sizeof D.scripts, "%.*s", CL_PATH_MAX, s);
        snprintf(D.scenes, sizeof D.scenes, "%.*s/scenes", CL_PATH_MAX, rel);
        snprintf(D.how, sizeof D.how, "%.*s (relative to the binary, %.*s)", CL_PATH_MAX, rel, CL_PATH_MAX, exe);
        return;
    }
    snprintf(build, sizeof build, "%s", CL_BUILD_DIR);
    canon(build, sizeof build);
    size_t bl = strlen(build);
    if (bl && strncmp(bindir, build, bl) == 0 && (bindir[bl] == '\0' || bindir[bl] == '/')) {
        snprintf(s, sizeof s, "%s/scripts/gnuplot", CL_SOURCE_DIR);
        if (has_lib(s)) {
            snprintf(D.scripts, sizeof D.scripts, "%.*s", CL_PATH_MAX, s);
            snprintf(D.scenes, sizeof D.scenes, "%s/data/scenes", CL_SOURCE_DIR);
            snprintf(D.how, sizeof D.how, "%s (the source tree: this binary is in its build tree %s)", CL_SOURCE_DIR,
                     build);
            return;
        }
    }
    snprintf(D.how, sizeof D.how, "not found: no %.*s/scripts/lib.gp (relative to the binary); set CHAOSLAB_DATA to "
             "the directory holding scripts/ and scenes/", CL_PATH_MAX, rel);
}

const char *cl_datadir_scripts(void)
{
    if (!D.done) {
        find();
    }
    return D.scripts[0] ? D.scripts : NULL;
}

const char *cl_datadir_scenes(void)
{
    if (!D.done) {
        find();
    }
    return D.scenes[0] ? D.scenes : NULL;
}

const char *cl_datadir_where(void)
{
    if (!D.done) {
        find();
    }
    return D.how;
}
