/* compiled.c - generated C to loaded code, through a per-user cache.
 *
 * The source (symbolic.cc) is compiled by the system C compiler (cc, or $CHAOSLAB_CC) with
 * -O2 -fno-math-errno (repeated sin/cos calls merge; no -ffast-math, which would drop the
 * isfinite checks the generated code relies on) into a shared object that dlopen loads. The
 * cache is $XDG_CACHE_HOME/chaoslab or ~/.cache/chaoslab, a directory of mode 0700 owned by the
 * user (refused otherwise). An entry is KEY.c and KEY.so, KEY the SHA-256 (nettle) of the .c
 * text, whose first line names the compiler (resolved path, size, modification time) and the
 * flags, so a new compiler makes new entries. An entry is loaded only when its .c hashes to its
 * name, equals the source asked for, both files are regular, owned by the user and writable by
 * nobody else, and the loaded object's cl_u_key says KEY; otherwise it is rebuilt. Builds happen
 * in the cache directory (the compiler's TMPDIR too) and are renamed into place, so concurrent
 * runs and a killed compiler leave no half-written entry. Without a home and XDG_CACHE_HOME the
 * object is built in a fresh private directory (mkdtemp, 0700) that is removed after loading:
 * nothing in a shared temporary directory that another user could have placed is ever loaded. */
#include "compiled.h"

#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <nettle/sha2.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

#define CL_CC_FLAGS "-O2 -fno-math-errno -fPIC -shared -w"

/* The compiler: $CHAOSLAB_CC or cc, searched in PATH, resolved to its real path. */
static int find_compiler(char *path, size_t len, struct stat *st)
{
    const char *cc = getenv("CHAOSLAB_CC");
    if (!cc || !*cc) {
        cc = "cc";
    }
    char cand[PATH_MAX];
    if (strchr(cc, '/')) {
        snprintf(cand, sizeof cand, "%s", cc);
        if (!realpath(cand, path) || stat(path, st) != 0) {
            return -1;
        }
        return 0;
    }
    const char *pathv = getenv("PATH");
    if (!pathv || !*pathv) {
        pathv = "/usr/bin:/bin";
    }
    char dirs[4096];
    snprintf(dirs, sizeof dirs, "%s", pathv);
    for (char *save = NULL, *d = strtok_r(dirs, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        snprintf(cand, sizeof cand, "%s/%s", *d ? d : ".", cc);
        if (access(cand, X_OK) == 0 && realpath(cand, path) && stat(path, st) == 0 && S_ISREG(st->st_mode)) {
            (void)len;
            return 0;
        }
    }
    return -1;
}

static void sha256_hex(const char *text, size_t n, char *hex)
{
    struct sha256_ctx ctx;
    uint8_t d[SHA256_DIGEST_SIZE];
    sha256_init(&ctx);
    sha256_update(&ctx, n, (const uint8_t *)text);
    sha256_digest(&ctx, sizeof d, d);
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
}

/* A directory we own with mode 0700 (made if missing; tightened if ours and looser). */
static int private_dir(const char *dir, char *why, size_t len)
{
    struct stat st;
    if (mkdir(dir, 0700) != 0 && errno != EEXIST) {
        snprintf(why, len, "cannot make the cache directory %.600s: %s", dir, strerror(errno));
        return -1;
    }
    if (lstat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(why, len, "the cache %.600s is not a directory", dir);
        return -1;
    }
    if (st.st_uid != geteuid()) {
        snprintf(why, len, "the cache directory %.600s belongs to another user (uid %u); refusing to use it", dir,
                 (unsigned)st.st_uid);
        return -1;
    }
    if ((st.st_mode & 077) && chmod(dir, 0700) != 0) {
        snprintf(why, len, "cannot make the cache directory %.600s private: %s", dir, strerror(errno));
        return -1;
    }
    return 0;
}

/* The cache directory: 1 for a persistent one, 0 for a fresh private directory, -1 on failure. */
static int cache_dir(char *dir, size_t len, char *why, size_t wl)
{
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    char parent[PATH_MAX];
    if (xdg && xdg[0] == '/') { /* the XDG specification ignores a relative path */
        snprintf(parent, sizeof parent, "%s", xdg);
    } else if (home && home[0] == '/') {
        snprintf(parent, sizeof parent, "%s/.cache", home);
    } else {
        const char *tmp = getenv("TMPDIR");
        snprintf(dir, len, "%s/chaoslab-XXXXXX", tmp && tmp[0] == '/' ? tmp : "/tmp");
        if (!mkdtemp(dir)) {
            snprintf(why, wl, "no cache directory (HOME and XDG_CACHE_HOME unset) and no private temporary one: %s",
                     strerror(errno));
            return -1;
        }
        return 0;
    }
    if (mkdir(parent, 0700) != 0 && errno != EEXIST) {
        snprintf(why, wl, "cannot make %.600s: %s", parent, strerror(errno));
        return -1;
    }
    if ((size_t)snprintf(dir, len, "%s/chaoslab", parent) >= len) {
        snprintf(why, wl, "cache path too long");
        return -1;
    }
    return private_dir(dir, why, wl) == 0 ? 1 : -1;
}

/* A regular file owned by us and writable by nobody else. */
static int trusted_file(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == geteuid() && !(st.st_mode & 022);
}

/* 1 when path holds exactly text (n bytes). */
static int same_text(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        return 0;
    }
    char *buf = malloc(n + 1);
    size_t got = buf ? fread(buf, 1, n + 1, f) : 0;
    fclose(f);
    int same = buf && got == n && memcmp(buf, text, n) == 0;
    if (same) {
        char hex[2 * SHA256_DIGEST_SIZE + 1];
        sha256_hex(buf, n, hex); /* the file's own hash must be its name */
        const char *base = strrchr(path, '/');
        same = base && strncmp(base + 1, hex, 2 * SHA256_DIGEST_SIZE) == 0;
    }
    free(buf);
    return same;
}

static int write_all(int fd, const char *text, size_t n)
{
    while (n) {
        ssize_t w = write(fd, text, n);
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            return -1;
        }
        text += w;
        n -= (size_t)w;
    }
    return 0;
}

/* The compiler's first error lines, for the message. */
static void read_log(const char *path, char *out, size_t len)
{
    FILE *f = fopen(path, "r");
    out[0] = '\0';
    if (!f) {
        return;
    }
    size_t n = fread(out, 1, len - 1, f);
    fclose(f);
    out[n] = '\0';
    for (char *c = out; *c; c++) {
        if (*c == '\n') {
            *c = ' ';
        }
    }
}

static int build(const char *dir, const char *cc, const char *key, const char *text, size_t n, const char *c_path,
                 const char *so_path, char *why, size_t wl)
{
    char tc[PATH_MAX + 32], tso[PATH_MAX + 32], tlog[PATH_MAX + 32], def[128], tmpenv[PATH_MAX + 8];
    snprintf(tc, sizeof tc, "%s/build-XXXXXX.c", dir);
    int fd = mkstemps(tc, 2);
    if (fd < 0) {
        snprintf(why, wl, "cannot write in the cache %.600s: %s", dir, strerror(errno));
        return -1;
    }
    if (write_all(fd, text, n) != 0 || close(fd) != 0) {
        snprintf(why, wl, "cannot write %.600s: %s", tc, strerror(errno));
        unlink(tc);
        return -1;
    }
    snprintf(tso, sizeof tso, "%.*s.so", (int)strlen(tc) - 2, tc);
    snprintf(tlog, sizeof tlog, "%.*s.log", (int)strlen(tc) - 2, tc);
    snprintf(def, sizeof def, "-DCL_U_KEY=\"%s\"", key);
    snprintf(tmpenv, sizeof tmpenv, "TMPDIR=%s", dir);
    char *argv[] = {(char *)cc, "-O2", "-fno-math-errno", "-fPIC", "-shared", "-w", def, "-o", tso, tc, "-lm", NULL};
    char *envp[] = {tmpenv, "PATH=/usr/local/bin:/usr/bin:/bin", "LC_ALL=C", NULL};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, tlog, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid;
    int rc = posix_spawn(&pid, cc, &fa, NULL, argv, envp);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    if (rc == 0) {
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
    }
    if (rc != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char log[400];
        read_log(tlog, log, sizeof log);
        snprintf(why, wl, "the C compiler %.300s failed on the generated code%s%s", cc, log[0] ? ": " : "",
                 rc != 0 ? strerror(rc) : log);
        unlink(tc);
        unlink(tso);
        unlink(tlog);
        return -1;
    }
    unlink(tlog);
    if (rename(tso, so_path) != 0 || rename(tc, c_path) != 0) {
        snprintf(why, wl, "cannot store the compiled system in %.600s: %s", dir, strerror(errno));
        unlink(tc);
        unlink(tso);
        return -1;
    }
    return 0;
}

static int load(struct cl_compiled *c, const char *so_path, char *why, size_t wl)
{
    c->handle = dlopen(so_path, RTLD_NOW | RTLD_LOCAL);
    if (!c->handle) {
        snprintf(why, wl, "cannot load the compiled system: %s", dlerror());
        return -1;
    }
    const char *key = dlsym(c->handle, "cl_u_key");
    if (!key || strcmp(key, c->key) != 0) {
        dlclose(c->handle);
        c->handle = NULL;
        return 1; /* not the object of this source: rebuild */
    }
    return 0;
}

enum cl_status cl_compiled_load(const char *source, struct cl_compiled *c, struct cl_error *e)
{
    char why[700], cc[PATH_MAX], dir[PATH_MAX], c_path[PATH_MAX + 80], so_path[PATH_MAX + 80];
    struct stat cst;
    double t0 = cl_clock_now();
    memset(c, 0, sizeof *c);
    if (find_compiler(cc, sizeof cc, &cst) != 0) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "no C compiler found (looked for %s in PATH): a scene-defined system is compiled; install gcc",
                            getenv("CHAOSLAB_CC") ? getenv("CHAOSLAB_CC") : "cc");
    }
    int persistent = cache_dir(dir, sizeof dir, why, sizeof why);
    if (persistent < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s", why);
    }
    /* The file text: a first line naming the compiler and flags, the key line, the source. */
    size_t sl = strlen(source), cap = sl + PATH_MAX + 256;
    char *text = malloc(cap);
    if (!text) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    int hl = snprintf(text, cap,
                      "/* compiler %s (%lld bytes, modified %lld) flags " CL_CC_FLAGS " */\n"
                      "const char cl_u_key[] = CL_U_KEY;\n",
                      cc, (long long)cst.st_size, (long long)cst.st_mtime);
    memcpy(text + hl, source, sl + 1);
    size_t n = (size_t)hl + sl;
    sha256_hex(text, n, c->key);
    snprintf(c_path, sizeof c_path, "%s/%s.c", dir, c->key);
    snprintf(so_path, sizeof so_path, "%s/%s.so", dir, c->key);
    int rc = 1;
    if (persistent && trusted_file(c_path) && trusted_file(so_path) && same_text(c_path, text, n)) {
        rc = load(c, so_path, why, sizeof why);
        c->cached = rc == 0;
    }
    if (rc != 0) {
        unlink(so_path);
        unlink(c_path);
        if (build(dir, cc, c->key, text, n, c_path, so_path, why, sizeof why) != 0 ||
            load(c, so_path, why, sizeof why) != 0) {
            free(text);
            if (!persistent) {
                unlink(c_path);
                unlink(so_path);
                rmdir(dir);
            }
            return cl_error_set(e, CL_ERR_IO, "%s", why[0] ? why : "the compiled system does not match its source");
        }
    }
    free(text);
    if (!persistent) { /* mapped now; the private directory goes */
        unlink(c_path);
        unlink(so_path);
        rmdir(dir);
    }
    snprintf(c->compiler, sizeof c->compiler, "%s", cc);
    c->seconds = cl_clock_now() - t0;
    return CL_OK;
}

void *cl_compiled_sym(const struct cl_compiled *c, const char *name)
{
    return c->handle ? dlsym(c->handle, name) : NULL;
}

void cl_compiled_close(struct cl_compiled *c)
{
    if (c->handle) {
        dlclose(c->handle);
    }
    c->handle = NULL;
}
