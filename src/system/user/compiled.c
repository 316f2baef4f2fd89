/* compiled.c - generated C to loaded code, through a per-user cache.
 *
 * The source (symbolic.cc) is compiled by the system C compiler (cc, or $CHAOSLAB_CC) with
 * -O2 -fno-math-errno (repeated sin/cos calls merge; no -ffast-math, which would drop the
 * isfinite checks the generated code relies on) into a shared object that dlopen loads. The
 * cache is $XDG_CACHE_HOME/chaoslab or ~/.cache/chaoslab. An entry is KEY.c and KEY.so, KEY the
 * SHA-256 (nettle) of the .c text, whose first line names the compiler (resolved path, escaped;
 * size, modification time) and the flags, so a new compiler makes new entries.
 *
 * The cache directory is opened once (O_DIRECTORY|O_NOFOLLOW) and must be ours with mode 0700;
 * every later access goes through that descriptor (openat, mkdirat, renameat, unlinkat), never
 * through its path, so renaming or replacing the path cannot redirect a read, a write or a load.
 * The folder above it must not let anyone else rename what is in it (owned by us or root, not
 * writable by group or others unless sticky); when it does, or when the cache cannot be made
 * (HOME missing or read-only), the code is built in a private temporary directory (0700, removed
 * after loading) and one stderr line says why. A cache directory that is a symbolic link or
 * belongs to another user is refused.
 *
 * An entry is loaded when its .c equals the source asked for, both files are regular, ours and
 * writable by nobody else, the .so's ELF program headers lie within the file (a truncated copy
 * would fault when mapped), and the loaded object's cl_u_key says KEY; otherwise it is rebuilt.
 * The .so is opened through the directory (O_NOFOLLOW), checked on that descriptor and loaded as
 * /proc/self/fd/N, so what is loaded is what was checked. Loading runs the object's constructors
 * before cl_u_key can be read: the cache is trusted because nobody but its owner can write it.
 *
 * A build happens in a fresh directory build-RANDOM of the cache: the compiler runs there (its
 * working directory set through the descriptor, TMPDIR=.), with a time limit, its output kept in
 * memory (a full disk still shows its message). Its object is made mode 0700 (whatever the
 * umask), checked and loaded, then renamed over the entry (atomically), and the build directory
 * removed. No entry is ever removed: concurrent runs each load their own copy, and the last
 * rename wins with an identical entry. */
#define _GNU_SOURCE /* pipe2, posix_spawn_file_actions_addfchdir_np */
#include "system/user/compiled.h"
#include "util.h"

#include <dirent.h>
#include <dlfcn.h>
#include <elf.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <link.h>
#include <math.h>
#include <nettle/sha2.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define CL_CC_FLAGS "-O2 -fno-math-errno -fPIC -shared -w"
#define BUILD_C "s.c"   /* names inside a build directory */
#define BUILD_SO "s.so"

/* The compiler: $CHAOSLAB_CC or cc, searched in PATH, resolved to its real path. */
static int find_compiler(char *path, struct stat *st)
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

/* path for a C comment: every byte but letters, digits and / . _ + - as %XX (so no comment end,
 * newline or other control character reaches the C; '%' itself escaped, so distinct paths stay
 * distinct). out holds 3 * strlen(path) + 1. */
static void escape_path(const char *path, char *out)
{
    static const char hex[] = "0123456789abcdef";
    for (const unsigned char *p = (const unsigned char *)path; *p; p++) {
        if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || strchr("/._+-", *p)) {
            *out++ = (char)*p;
        } else {
            *out++ = '%';
            *out++ = hex[*p >> 4];
            *out++ = hex[*p & 15];
        }
    }
    *out = '\0';
}

/* prefix and 16 random hex digits. */
static void random_name(char *buf, size_t len, const char *prefix)
{
    char hex[17];
    cl_util_random_hex(hex, 16);
    snprintf(buf, len, "%s%s", prefix, hex);
}

/* The cache directory, held open. */
struct cache {
    int fd;              /* the directory (O_DIRECTORY|O_NOFOLLOW); every access goes through it */
    int persistent;      /* 1: the user's cache; 0: a private directory, removed after loading */
    int parent;          /* a private directory's parent (to remove it by name), -1 otherwise */
    char name[48];       /* the private directory's name in parent */
    char path[PATH_MAX]; /* for messages only: never opened by name after fd */
};

/* A fresh private directory (0700) under $TMPDIR or /tmp: 0, or -1 with why. */
static int open_private(struct cache *k, char *why, size_t wl)
{
    const char *tmp = getenv("TMPDIR");
    tmp = tmp && tmp[0] == '/' ? tmp : "/tmp";
    k->persistent = 0;
    k->parent = open(tmp, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (k->parent < 0) {
        snprintf(why, wl, "no private temporary directory for the compiled code: cannot open %.600s: %s", tmp,
                 strerror(errno));
        return -1;
    }
    for (int tries = 0; tries < 100; tries++) {
        random_name(k->name, sizeof k->name, "chaoslab-");
        if (mkdirat(k->parent, k->name, 0700) == 0) {
            k->fd = openat(k->parent, k->name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            struct stat st;
            if (k->fd >= 0 && fstat(k->fd, &st) == 0 && st.st_uid == geteuid() && (st.st_mode & 07777) == 0700) {
                snprintf(k->path, sizeof k->path, "%.3000s/%s", tmp, k->name);
                return 0;
            }
            snprintf(why, wl, "the private temporary directory %.600s/%s changed under us", tmp, k->name);
            if (k->fd >= 0) {
                close(k->fd);
            }
            close(k->parent);
            return -1;
        }
        if (errno != EEXIST) {
            break;
        }
    }
    snprintf(why, wl, "no private temporary directory for the compiled code: cannot make one in %.600s: %s", tmp,
             strerror(errno));
    close(k->parent);
    return -1;
}

/* The persistent cache PARENT/chaoslab: 1 open, 0 cannot be used safely (why says why; the
 * caller builds in a private directory), -1 refused (why). */
static int open_persistent(struct cache *k, const char *parent, char *why, size_t wl)
{
    struct stat st;
    k->persistent = 1;
    k->parent = -1;
    if ((size_t)snprintf(k->path, sizeof k->path, "%s/chaoslab", parent) >= sizeof k->path) {
        snprintf(why, wl, "the cache path %.300s... is too long", parent);
        return 0;
    }
    int pfd = open(parent, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (pfd < 0 && errno == ENOENT) {
        if (mkdir(parent, 0700) != 0 && errno != EEXIST) {
            snprintf(why, wl, "cannot make %.600s: %s", parent, strerror(errno));
            return 0;
        }
        pfd = open(parent, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    }
    if (pfd < 0 || fstat(pfd, &st) != 0) {
        snprintf(why, wl, "cannot open %.600s: %s", parent, strerror(errno));
        if (pfd >= 0) {
            close(pfd);
        }
        return 0;
    }
    /* Whoever may rename entries of the folder above could put another folder in the cache's place. */
    if (st.st_uid != geteuid() && st.st_uid != 0) {
        snprintf(why, wl, "the folder %.600s above the cache belongs to another user (uid %u), who could replace the cache",
                 parent, (unsigned)st.st_uid);
        close(pfd);
        return 0;
    }
    if ((st.st_mode & (S_IWGRP | S_IWOTH)) && !(st.st_mode & S_ISVTX)) {
        snprintf(why, wl, "the folder %.600s above the cache can be written by others (mode %03o, not sticky), who "
                 "could replace the cache", parent, (unsigned)(st.st_mode & 0777));
        close(pfd);
        return 0;
    }
    if (mkdirat(pfd, "chaoslab", 0700) != 0 && errno != EEXIST) {
        snprintf(why, wl, "cannot make %.600s: %s", k->path, strerror(errno));
        close(pfd);
        return 0;
    }
    k->fd = openat(pfd, "chaoslab", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    int err = errno;
    close(pfd);
    if (k->fd < 0) {
        if (err == ELOOP || err == ENOTDIR) {
            snprintf(why, wl, "the cache %.600s is not a directory (a symbolic link or a file); refusing to use it",
                     k->path);
            return -1;
        }
        snprintf(why, wl, "cannot open %.600s: %s", k->path, strerror(err));
        return 0;
    }
    if (fstat(k->fd, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(why, wl, "the cache %.600s is not a directory", k->path);
        close(k->fd);
        return -1;
    }
    if (st.st_uid != geteuid()) {
        snprintf(why, wl, "the cache directory %.600s belongs to another user (uid %u); refusing to use it", k->path,
                 (unsigned)st.st_uid);
        close(k->fd);
        return -1;
    }
    if ((st.st_mode & 077) && fchmod(k->fd, 0700) != 0) {
        snprintf(why, wl, "cannot make the cache directory %.600s private: %s", k->path, strerror(errno));
        close(k->fd);
        return -1;
    }
    return 1;
}

/* The cache: 0 open (k filled), -1 refused or failed (why). */
static int open_cache(struct cache *k, char *why, size_t wl)
{
    static int said; /* the fallback is said once per process */
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    char parent[PATH_MAX], reason[800];
    k->fd = k->parent = -1;
    if (xdg && xdg[0] == '/') { /* the XDG specification ignores a relative path */
        snprintf(parent, sizeof parent, "%s", xdg);
    } else if (home && home[0] == '/') {
        snprintf(parent, sizeof parent, "%.4000s/.cache", home);
    } else {
        return open_private(k, why, wl); /* no home: nothing persistent was asked for */
    }
    int r = open_persistent(k, parent, reason, sizeof reason);
    if (r != 0) {
        if (r < 0) {
            snprintf(why, wl, "%s", reason);
        }
        return r > 0 ? 0 : -1;
    }
    if (!said) {
        cl_note("no persistent code cache: %s; compiling in a private temporary directory (removed after loading)",
             reason);
        said = 1;
    }
    return open_private(k, why, wl);
}

/* Remove every file of the directory dfd (a build directory, or a private cache); 0 when all went. */
static int clear_dir(int dfd)
{
    int d2 = dup(dfd), left = 0;
    DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
    if (!d) {
        if (d2 >= 0) {
            close(d2);
        }
        return -1;
    }
    rewinddir(d);
    for (struct dirent *de; (de = readdir(d));) {
        if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0) {
            continue;
        }
        if (unlinkat(dfd, de->d_name, 0) != 0) {
            int sub = openat(dfd, de->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (sub >= 0) { /* a build directory of this run inside a private cache */
                clear_dir(sub);
                close(sub);
            }
            left += unlinkat(dfd, de->d_name, AT_REMOVEDIR) != 0;
        }
    }
    closedir(d);
    return left ? -1 : 0;
}

static void close_cache(struct cache *k)
{
    if (!k->persistent && k->fd >= 0) { /* mapped now (or failed): the private directory goes */
        clear_dir(k->fd);
        unlinkat(k->parent, k->name, AT_REMOVEDIR);
    }
    if (k->fd >= 0) {
        close(k->fd);
    }
    if (k->parent >= 0) {
        close(k->parent);
    }
    k->fd = k->parent = -1;
}

/* name in dir, opened when it is a regular file of ours that nobody else can write; -1 otherwise. */
static int open_trusted(int dir, const char *name, struct stat *st)
{
    int fd = openat(dir, name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return -1;
    }
    if (fstat(fd, st) != 0 || !S_ISREG(st->st_mode) || st->st_uid != geteuid() || (st->st_mode & 022)) {
        close(fd);
        return -1;
    }
    return fd;
}

/* 1 when the file fd holds exactly text (n bytes). */
static int same_text(int fd, const char *text, size_t n)
{
    char *buf = malloc(n + 1);
    size_t got = 0;
    while (buf && got < n + 1) {
        ssize_t r = read(fd, buf + got, n + 1 - got);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            break;
        }
        got += (size_t)r;
    }
    int same = buf && got == n && memcmp(buf, text, n) == 0;
    free(buf);
    return same;
}

/* 1 when fd (size bytes) is an ELF shared object of this machine's class whose program headers
 * and loaded segments all lie within the file: mapping a truncated one faults (SIGBUS). */
static int elf_whole(int fd, off_t size)
{
    ElfW(Ehdr) h;
    uint64_t sz = (uint64_t)size;
    if (pread(fd, &h, sizeof h, 0) != (ssize_t)sizeof h || memcmp(h.e_ident, ELFMAG, SELFMAG) != 0 ||
        h.e_ident[EI_CLASS] != (sizeof(void *) == 8 ? ELFCLASS64 : ELFCLASS32) || h.e_type != ET_DYN ||
        h.e_phentsize != sizeof(ElfW(Phdr)) || h.e_phnum == 0 || h.e_phoff > sz ||
        (uint64_t)h.e_phnum * sizeof(ElfW(Phdr)) > sz - h.e_phoff) {
        return 0;
    }
    for (unsigned i = 0; i < h.e_phnum; i++) {
        ElfW(Phdr) p;
        if (pread(fd, &p, sizeof p, (off_t)(h.e_phoff + i * sizeof p)) != (ssize_t)sizeof p) {
            return 0;
        }
        if (p.p_type == PT_LOAD && (p.p_offset > sz || p.p_filesz > sz - p.p_offset)) {
            return 0;
        }
    }
    return 1;
}

/* Load the checked object fd as /proc/self/fd/N: 0 loaded (c->handle, c->fd = fd, now owned by c),
 * 1 not the object of c->key, -1 dlopen failed (why). fd stays the caller's unless 0. */
static int load_fd(struct cl_compiled *c, int fd, char *why, size_t wl)
{
    char name[PATH_MAX];
    snprintf(name, sizeof name, "/proc/self/fd/%d", fd);
    void *h = dlopen(name, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *err = dlerror();
        snprintf(why, wl, "cannot load the compiled system: %s%s", err ? err : "dlopen failed",
                 access("/proc/self/fd", X_OK) != 0 ? " (chaoslab loads it through /proc/self/fd: is /proc mounted?)" : "");
        return -1;
    }
    const char *key = dlsym(h, "cl_u_key");
    if (!key || strcmp(key, c->key) != 0) {
        dlclose(h);
        snprintf(why, wl, "the compiled system does not match its source");
        return 1;
    }
    c->handle = h;
    c->fd = fd;
    return 0;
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

/* The last bytes the compiler wrote (stdout and stderr), kept in memory. */
struct cc_log {
    char buf[4096];
    size_t n;
};

static void log_add(struct cc_log *l, const char *s, size_t n)
{
    if (n >= sizeof l->buf) {
        s += n - sizeof l->buf / 2;
        n = sizeof l->buf / 2;
    }
    if (l->n + n > sizeof l->buf) {
        size_t drop = l->n + n - sizeof l->buf;
        memmove(l->buf, l->buf + drop, l->n - drop);
        l->n -= drop;
    }
    memcpy(l->buf + l->n, s, n);
    l->n += n;
}

/* The log's tail on one line (at most len - 1 bytes, from a line start when one is near):
 * ": TEXT" or "". */
static void log_tail(const struct cc_log *l, char *out, size_t len)
{
    size_t n = l->n, start = 0, keep = len > 8 ? len - 8 : 0;
    while (n > 0 && (l->buf[n - 1] == '\n' || l->buf[n - 1] == ' ')) {
        n--;
    }
    if (n > keep) {
        start = n - keep;
        for (size_t i = start; i < n && i < start + keep / 2; i++) {
            if (l->buf[i] == '\n') {
                start = i + 1;
                break;
            }
        }
    }
    size_t o = 0;
    if (n > start && len > 4) {
        out[o++] = ':';
        out[o++] = ' ';
    }
    for (size_t i = start; i < n && o + 1 < len; i++) {
        unsigned char ch = (unsigned char)l->buf[i];
        out[o++] = ch == '\n' || ch == '\t' ? ' ' : ch < 32 || ch == 127 ? '?' : (char)ch;
    }
    out[o] = '\0';
}

/* Signals that end the run while the compiler (in its own process group, out of the terminal's
 * reach) runs: the compiler is killed and its directory removed first. */
static volatile sig_atomic_t got_signal;
static void on_signal(int sig)
{
    got_signal = sig;
}

static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};
#define NSTOP ((int)(sizeof stop_signals / sizeof stop_signals[0]))

/* The time limit: $CHAOSLAB_CC_TIMEOUT (seconds, > 0) or CL_CC_TIMEOUT; -1 when it is not a number. */
static double cc_timeout(void)
{
    const char *s = getenv("CHAOSLAB_CC_TIMEOUT");
    if (!s || !*s) {
        return CL_CC_TIMEOUT;
    }
    char *end;
    double v = strtod(s, &end);
    return *end == '\0' && isfinite(v) && v > 0 ? v : -1;
}

/* Run the compiler in the build directory bfd on BUILD_C: 0 it exited with status 0, -1 it failed
 * or did not finish in time (why), or the number of a stopping signal that arrived meanwhile.
 * 134 lines: one fork, exec and wait whose error paths share the pipe, the log and the process group. */
static int run_compiler(const char *cc, int bfd, const char *key, size_t csize, double limit, struct cc_log *log,
                        char *why, size_t wl)
{
    char def[128];
    snprintf(def, sizeof def, "-DCL_U_KEY=\"%s\"", key);
    char *argv[] = {(char *)cc, "-O2", "-fno-math-errno", "-fPIC", "-shared", "-w", def, "-o", BUILD_SO, BUILD_C,
                    "-lm", NULL};
    char *envp[] = {"TMPDIR=.", "PATH=/usr/local/bin:/usr/bin:/bin", "LC_ALL=C", NULL};
    int p[2];
    if (pipe2(p, O_CLOEXEC) != 0) {
        snprintf(why, wl, "cannot run the C compiler %.300s: %s", cc, strerror(errno));
        return -1;
    }
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t at;
    sigset_t none, dflt;
    sigemptyset(&none);
    sigemptyset(&dflt);
    for (int i = 0; i < NSTOP; i++) {
        sigaddset(&dflt, stop_signals[i]);
    }
    sigaddset(&dflt, SIGPIPE);
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, p[1], 1);
    posix_spawn_file_actions_adddup2(&fa, p[1], 2);
    posix_spawn_file_actions_addfchdir_np(&fa, bfd); /* the build directory itself, not its path */
    posix_spawnattr_init(&at);
    posix_spawnattr_setpgroup(&at, 0); /* its own group: a time-out kills cc1, as and ld too */
    posix_spawnattr_setsigmask(&at, &none);
    posix_spawnattr_setsigdefault(&at, &dflt);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    /* while it runs, SIGINT/SIGTERM/SIGHUP (when they would end chaoslab) first stop the compiler */
    struct sigaction old[NSTOP], sa;
    int mine[NSTOP];
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    got_signal = 0;
    for (int i = 0; i < NSTOP; i++) {
        mine[i] = sigaction(stop_signals[i], NULL, &old[i]) == 0 && old[i].sa_handler == SIG_DFL &&
                  sigaction(stop_signals[i], &sa, NULL) == 0;
    }
    pid_t pid;
    int rc = posix_spawn(&pid, cc, &fa, &at, argv, envp);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&at);
    close(p[1]);
    int result = -1;
    if (rc != 0) {
        snprintf(why, wl, "cannot run the C compiler %.300s: %s", cc, strerror(rc));
    } else {
        int pidfd = (int)syscall(SYS_pidfd_open, pid, 0); /* -1 on old kernels: polled instead */
        double t0 = cl_util_clock_now(), deadline = t0 + limit;
        int noted = 0, exited = 0, out_open = 1;
        for (;;) {
            siginfo_t si;
            si.si_pid = 0;
            if (waitid(P_PID, (id_t)pid, &si, WEXITED | WNOHANG | WNOWAIT) != 0 || si.si_pid == pid) {
                exited = 1; /* a zombie still: its group id cannot be reused before the kill below */
                break;
            }
            double t = cl_util_clock_now();
            if (got_signal || t >= deadline) {
                break;
            }
            if (!noted && t - t0 >= CL_CC_NOTE_AFTER) {
                cl_note("compiling the system (%zu kB of C) ...", (csize + 1023) / 1024);
                noted = 1;
            }
            double wait = fmin(deadline, noted ? deadline : t0 + CL_CC_NOTE_AFTER) - t;
            int ms = wait > 1000 ? 1000 : wait > 0 ? (int)(wait * 1000) + 1 : 0; /* never < 0: poll would wait forever */
            struct pollfd pf[2];
            int np = 0;
            if (out_open) {
                pf[np++] = (struct pollfd){.fd = p[0], .events = POLLIN};
            }
            if (pidfd >= 0) {
                pf[np++] = (struct pollfd){.fd = pidfd, .events = POLLIN};
            } else if (ms > 10) {
                ms = 10;
            }
            if (poll(pf, (nfds_t)np, ms) > 0 && out_open && pf[0].revents) {
                char buf[1024];
                ssize_t r = read(p[0], buf, sizeof buf);
                if (r > 0) {
                    log_add(log, buf, (size_t)r);
                } else if (r == 0 || errno != EINTR) {
                    out_open = 0;
                }
            }
        }
        kill(-pid, SIGKILL); /* what is left of its group: all of it when it did not finish */
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        for (char buf[1024];;) { /* the rest of its output; every writer is gone now */
            ssize_t r = out_open ? read(p[0], buf, sizeof buf) : 0;
            if (r < 0 && errno == EINTR) {
                continue;
            }
            if (r <= 0) {
                break;
            }
            log_add(log, buf, (size_t)r);
        }
        if (pidfd >= 0) {
            close(pidfd);
        }
        char tail[420];
        log_tail(log, tail, sizeof tail);
        if (got_signal) {
            result = got_signal;
            snprintf(why, wl, "interrupted while compiling the system");
        } else if (!exited) {
            snprintf(why, wl, "the C compiler %.300s did not finish within %g s on the generated code (%zu kB of C; "
                     "CHAOSLAB_CC_TIMEOUT=SECONDS sets the limit)", cc, limit, (csize + 1023) / 1024);
        } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
            result = 0;
        } else if (WIFEXITED(status)) {
            snprintf(why, wl, "the C compiler %.300s failed on the generated code (exit status %d)%s", cc,
                     WEXITSTATUS(status), tail);
        } else {
            snprintf(why, wl, "the C compiler %.300s was killed by signal %d on the generated code%s", cc,
                     WIFSIGNALED(status) ? WTERMSIG(status) : 0, tail);
        }
    }
    close(p[0]);
    for (int i = 0; i < NSTOP; i++) {
        if (mine[i]) {
            sigaction(stop_signals[i], &old[i], NULL);
        }
    }
    return result;
}

/* Build directories of runs killed while compiling (SIGKILL leaves them): removed once older than a
 * day, and than twice the time limit, so that no running build's directory can be taken. */
static void remove_stale_builds(struct cache *k, double limit)
{
    int d2 = dup(k->fd);
    DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
    if (!d) {
        if (d2 >= 0) {
            close(d2);
        }
        return;
    }
    time_t now = time(NULL);
    double age = fmax(86400.0, 2 * limit);
    for (struct dirent *de; (de = readdir(d));) {
        struct stat st;
        if (strncmp(de->d_name, "build-", 6) != 0 || fstatat(k->fd, de->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 ||
            !S_ISDIR(st.st_mode) || difftime(now, st.st_mtime) < age) {
            continue;
        }
        int b = openat(k->fd, de->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (b >= 0) {
            clear_dir(b);
            close(b);
            unlinkat(k->fd, de->d_name, AT_REMOVEDIR);
        }
    }
    closedir(d);
}

/* Build text (n bytes) into a fresh build directory of k and load the result (c->handle); for the
 * persistent cache, then rename it over the entry KEY.c/KEY.so. 0, -1 (why), or a stopping
 * signal's number (the build directory is removed in every case). */
static int build(struct cache *k, const char *cc, double limit, const char *text, size_t n, struct cl_compiled *c,
                 char *why, size_t wl)
{
    char bname[48], c_name[80], so_name[80];
    if (k->persistent) {
        remove_stale_builds(k, limit);
    }
    int made = -1;
    for (int tries = 0; tries < 100 && made != 0; tries++) {
        random_name(bname, sizeof bname, "build-");
        made = mkdirat(k->fd, bname, 0700);
        if (made != 0 && errno != EEXIST) {
            break;
        }
    }
    if (made != 0) {
        snprintf(why, wl, "cannot write in the cache %.600s: %s", k->path, strerror(errno));
        return -1;
    }
    int result = -1, bfd = openat(k->fd, bname, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC), sfd = -1;
    int cfd = bfd >= 0 ? openat(bfd, BUILD_C, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600) : -1;
    if (cfd < 0 || write_all(cfd, text, n) != 0 || close(cfd) != 0) {
        snprintf(why, wl, "cannot write the generated C in the cache %.600s: %s", k->path, strerror(errno));
        goto done;
    }
    struct cc_log log = {.n = 0};
    int rc = run_compiler(cc, bfd, c->key, n, limit, &log, why, wl);
    if (rc != 0) {
        result = rc;
        goto done;
    }
    sfd = openat(bfd, BUILD_SO, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    struct stat st;
    if (sfd < 0 || fstat(sfd, &st) != 0) {
        char tail[420];
        log_tail(&log, tail, sizeof tail);
        snprintf(why, wl, "the C compiler %.300s exited with status 0 but produced no shared object from the generated "
                 "code%s", cc, tail);
        goto done;
    }
    /* mode 0700 whatever the umask: an entry writable by group or others is never loaded */
    if (!S_ISREG(st.st_mode) || st.st_uid != geteuid() || fchmod(sfd, 0700) != 0 || !elf_whole(sfd, st.st_size)) {
        snprintf(why, wl, "the C compiler %.300s produced no usable shared object from the generated code (not a "
                 "regular ELF file of ours, or cut short)", cc);
        goto done;
    }
    if (load_fd(c, sfd, why, wl) != 0) {
        goto done;
    }
    sfd = -1; /* c's now */
    result = 0;
    if (k->persistent) { /* into the cache, each file atomically: a failure leaves the entry as it was */
        snprintf(c_name, sizeof c_name, "%s.c", c->key);
        snprintf(so_name, sizeof so_name, "%s.so", c->key);
        if (renameat(bfd, BUILD_C, k->fd, c_name) == 0) {
            renameat(bfd, BUILD_SO, k->fd, so_name);
        }
    }
done:
    if (sfd >= 0) {
        close(sfd);
    }
    if (bfd >= 0) {
        clear_dir(bfd);
        close(bfd);
    }
    unlinkat(k->fd, bname, AT_REMOVEDIR);
    return result;
}

/* The entry KEY.c/KEY.so of the persistent cache, loaded when it passes every check: 0 loaded,
 * 1 absent or not trusted (nothing is removed: a rebuild renames over it). */
static int load_entry(struct cache *k, const char *text, size_t n, struct cl_compiled *c)
{
    char c_name[80], so_name[80], why[300];
    struct stat st;
    snprintf(c_name, sizeof c_name, "%s.c", c->key);
    snprintf(so_name, sizeof so_name, "%s.so", c->key);
    int cfd = open_trusted(k->fd, c_name, &st);
    if (cfd < 0) {
        return 1;
    }
    int same = same_text(cfd, text, n);
    close(cfd);
    int sfd = same ? open_trusted(k->fd, so_name, &st) : -1;
    if (sfd < 0) {
        return 1;
    }
    if (!elf_whole(sfd, st.st_size) || load_fd(c, sfd, why, sizeof why) != 0) {
        close(sfd);
        return 1;
    }
    return 0;
}

enum cl_status cl_compiled_load(const char *source, struct cl_compiled *c, struct cl_error *e)
{
    char why[900], cc[PATH_MAX], esc[3 * PATH_MAX + 1];
    struct stat cst;
    double t0 = cl_util_clock_now();
    memset(c, 0, sizeof *c);
    c->fd = -1;
    if (find_compiler(cc, &cst) != 0) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "no C compiler found (looked for %s in PATH): a scene-defined system is compiled; install gcc",
                            getenv("CHAOSLAB_CC") ? getenv("CHAOSLAB_CC") : "cc");
    }
    double limit = cc_timeout();
    if (limit < 0) {
        return cl_error_set(e, CL_ERR_USAGE, "CHAOSLAB_CC_TIMEOUT=%.100s is not a positive number of seconds",
                            getenv("CHAOSLAB_CC_TIMEOUT"));
    }
    size_t sl = strlen(source);
    if (sl > CL_CC_MAX_C) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "the system derived from the scene is too large to compile: %.1f MB of C (at most %u MB)",
                            (double)sl / (1 << 20), CL_CC_MAX_C >> 20);
    }
    /* The file text: a first line naming the compiler and flags, the key line, the source. */
    escape_path(cc, esc);
    size_t cap = sl + sizeof esc + 256;
    char *text = malloc(cap);
    if (!text) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    int hl = snprintf(text, cap,
                      "/* compiler %s (%lld bytes, modified %lld) flags " CL_CC_FLAGS " */\n"
                      "const char cl_u_key[] = CL_U_KEY;\n",
                      esc, (long long)cst.st_size, (long long)cst.st_mtime);
    memcpy(text + hl, source, sl + 1);
    size_t n = (size_t)hl + sl;
    sha256_hex(text, n, c->key);
    struct cache k;
    if (open_cache(&k, why, sizeof why) != 0) {
        free(text);
        return cl_error_set(e, CL_ERR_IO, "%s", why);
    }
    int rc = 1;
    if (k.persistent && load_entry(&k, text, n, c) == 0) {
        c->cached = 1;
        rc = 0;
    }
    if (rc != 0) {
        why[0] = '\0';
        rc = build(&k, cc, limit, text, n, c, why, sizeof why);
    }
    free(text);
    close_cache(&k);
    if (rc > 0) { /* a signal that ends chaoslab arrived while compiling: now it may */
        raise(rc);
        return cl_error_set(e, CL_ERR_INTERRUPTED, "%s", why);
    }
    if (rc != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s", why[0] ? why : "the compiled system does not match its source");
    }
    snprintf(c->compiler, sizeof c->compiler, "%s", cc);
    c->seconds = cl_util_clock_now() - t0;
    return CL_OK;
}

void *cl_compiled_sym(const struct cl_compiled *c, const char *name)
{
    return c->handle ? dlsym(c->handle, name) : NULL;
}

void cl_compiled_close(struct cl_compiled *c)
{
    if (c->handle) {
        char name[48];
        snprintf(name, sizeof name, "/proc/self/fd/%d", c->fd);
        dlclose(c->handle);
        /* Still loaded (another cl_compiled holds the same object, which also answers to this
         * name): the descriptor stays open, or a later load through the same number would be
         * taken for this object. */
        void *still = dlopen(name, RTLD_LAZY | RTLD_NOLOAD);
        if (still) {
            dlclose(still);
        } else {
            close(c->fd);
        }
    }
    c->handle = NULL;
    c->fd = -1;
}
