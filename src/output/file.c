/* file.c - how every chaoslab file is written: under a temporary name beside the target,
 * renamed into place only on success, so a failed run never clobbers an existing file; a run
 * that stopped part-way (solver failure, interrupt) is kept as TARGET.incomplete.h5 with
 * complete = 0. The provenance every file carries is provenance.c's. Used by `run`
 * (run_scene.c) and `precision`. */
#include "output/output.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* What a file of mode m is, in words ("character device"). */
static const char *kind_name(mode_t m)
{
    return S_ISDIR(m) ? "directory" : S_ISCHR(m) ? "character device" : S_ISBLK(m) ? "block device"
         : S_ISFIFO(m) ? "FIFO" : S_ISSOCK(m) ? "socket" : S_ISLNK(m) ? "symbolic link" : "special file";
}

/* path may be replaced by a rename: it does not exist, or it is a regular file (or a symbolic link,
 * which the rename replaces, to one or to nothing). A device, FIFO, socket or directory (or a link
 * to one) never is: `-o /dev/null` as root would otherwise put an HDF5 file in its place. */
static enum cl_status replaceable(const char *path, const char *what, struct cl_error *e)
{
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT) {
            return CL_OK;
        }
        return cl_error_set(e, CL_ERR_IO, "%s: %s", path, strerror(errno));
    }
    if (S_ISLNK(st.st_mode) && stat(path, &st) != 0) {
        return CL_OK; /* a dangling link: the rename replaces the link itself */
    }
    if (S_ISDIR(st.st_mode) && !what) {
        return cl_error_set(e, CL_ERR_IO, "%s: output path is a directory (expected a file name)", path);
    }
    if (!S_ISREG(st.st_mode)) {
        return cl_error_set(e, CL_ERR_IO, "%s%s: exists and is not a regular file (%s); chaoslab replaces only "
                            "regular files", what ? what : "", path, kind_name(st.st_mode));
    }
    return CL_OK;
}

/* Target checks that need no integration: an empty name, something that is not a regular file,
 * a directory we cannot write into. */
enum cl_status cl_output_check(const char *path, struct cl_error *e)
{
    struct stat st;
    if (!path[0]) {
        return cl_error_set(e, CL_ERR_USAGE, "the output file name is empty");
    }
    if (strlen(path) >= CL_PATH_MAX) {
        return cl_error_set(e, CL_ERR_IO, "%.200s...: output path: %s", path, strerror(ENAMETOOLONG));
    }
    enum cl_status rs = replaceable(path, NULL, e);
    if (rs != CL_OK) {
        return rs;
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

/* e->msg names the target instead of the temporary file (which the user never asked for). */
static void name_target(const struct cl_output *o, struct cl_error *e)
{
    char *at = o->tmp[0] ? strstr(e->msg, o->tmp) : NULL;
    if (at) {
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "%.*s%.600s%.400s", (int)(at - e->msg), e->msg, o->target, at + strlen(o->tmp));
        snprintf(e->msg, sizeof e->msg, "%s", msg);
    }
}

/* A new temporary file TARGET.tmp.PID.RANDOM, created exclusively (O_CREAT|O_EXCL: never through a
 * symbolic link someone planted); a name that exists already is drawn again. */
static enum cl_status create_tmp(struct cl_output *o, struct cl_error *e)
{
    for (int attempt = 0; attempt < 100; attempt++) {
        char hex[16];
        cl_util_random_hex(hex, 12);
        int n = snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld.%s", o->target, (long)getpid(), hex);
        if (n < 0 || (size_t)n >= sizeof o->tmp) {
            o->tmp[0] = '\0';
            return cl_error_set(e, CL_ERR_IO, "%.200s...: output path: %s", o->target, strerror(ENAMETOOLONG));
        }
        errno = 0;
        if ((o->h = cl_h5_create(o->tmp, e))) {
            tell_tmp(o, o->tmp); /* only once it is ours: a signal handler removes it */
            return CL_OK;
        }
        if (errno != EEXIST) {
            name_target(o, e);
            o->tmp[0] = '\0'; /* not made: nothing to remove */
            return e->code;
        }
    }
    o->tmp[0] = '\0';
    return cl_error_set(e, CL_ERR_IO, "%s: cannot find a free temporary name beside it", o->target);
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
    if (create_tmp(o, e) != CL_OK) {
        cl_output_discard(o, e);
        return e->code;
    }
    return CL_OK;
}

/* name is TARGET.tmp.PID or TARGET.tmp.PID.RANDOM (base: TARGET's last component): its PID, else 0. */
static long stale_pid(const char *name, const char *base)
{
    size_t bl = strlen(base);
    if (strncmp(name, base, bl) != 0 || strncmp(name + bl, ".tmp.", 5) != 0) {
        return 0;
    }
    const char *p = name + bl + 5;
    char *end;
    if (!isdigit((unsigned char)*p)) {
        return 0;
    }
    errno = 0;
    long pid = strtol(p, &end, 10);
    if (errno || pid <= 0 || pid > 0x7fffffffL) {
        return 0;
    }
    if (*end == '.') {
        size_t k = 0;
        for (end++; isxdigit((unsigned char)end[k]); k++) {
        }
        if (k != 12 || end[k]) {
            return 0;
        }
    } else if (*end) {
        return 0;
    }
    return pid;
}

void cl_output_clean_stale(const char *target, void (*note)(const char *line, void *user), void *user)
{
    char dir[CL_PATH_MAX], base[CL_PATH_MAX], line[CL_PATH_MAX + 200];
    snprintf(dir, sizeof dir, "%s", target);
    snprintf(base, sizeof base, "%s", target);
    const char *d = dirname(dir), *b = basename(base);
    DIR *dp = opendir(d);
    if (!dp) {
        return;
    }
    int dfd = dirfd(dp);
    struct dirent *de;
    while ((de = readdir(dp))) {
        long pid = stale_pid(de->d_name, b);
        struct stat st;
        if (!pid || pid == (long)getpid() || fstatat(dfd, de->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 ||
            !S_ISREG(st.st_mode) || st.st_uid != geteuid()) {
            continue; /* only our own regular files */
        }
        const char *sep = strcmp(d, ".") == 0 && target[0] != '.' ? "" : "/";
        const char *dd = *sep ? d : "";
        if (kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
            if (unlinkat(dfd, de->d_name, 0) == 0) {
                snprintf(line, sizeof line, "removed %s%s%s, the unfinished file of a run (process %ld) that is "
                         "gone (%.1f MB freed)", dd, sep, de->d_name, pid, (double)st.st_size / 1e6);
            } else {
                snprintf(line, sizeof line, "%s%s%s, the unfinished file of a run (process %ld) that is gone, "
                         "cannot be removed: %s", dd, sep, de->d_name, pid, strerror(errno));
            }
        } else {
            snprintf(line, sizeof line, "%s%s%s (%.1f MB) is being written by process %ld, still running; left "
                     "alone", dd, sep, de->d_name, (double)st.st_size / 1e6, pid);
        }
        if (note) {
            note(line, user);
        }
    }
    closedir(dp);
}

enum cl_status cl_output_restart(struct cl_output *o, struct cl_error *e)
{
    if (o->h) {
        cl_h5_close(o->h, NULL);
        o->h = NULL;
    }
    if (o->tmp[0]) {
        unlink(o->tmp);
    }
    return create_tmp(o, e);
}

enum cl_status cl_output_commit(struct cl_output *o, struct cl_error *e)
{
    enum cl_status st = cl_h5_attr_long(o->h, "/", "complete", 1, e);
    if (st != CL_OK || (st = cl_provenance_describe(o, e)) != CL_OK) {
        return st;
    }
    st = cl_h5_close(o->h, e);
    o->h = NULL;
    if (st != CL_OK || (st = replaceable(o->target, "", e)) != CL_OK) {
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
        cl_h5_attr_double(o->h, "/", "t_reached", t_reached, &e2) != CL_OK || cl_provenance_describe(o, &e2) != CL_OK) {
        return CL_ERR_IO;
    }
    enum cl_status st = cl_h5_close(o->h, &e2);
    o->h = NULL;
    if (st != CL_OK || replaceable(inc, "", &e2) != CL_OK || rename(o->tmp, inc) != 0) {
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
    name_target(o, e); /* the temporary file no longer exists */
}
