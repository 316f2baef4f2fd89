/* gnuplot.c - what plot and animate share to run gnuplot: the process (killed with them), the
 * variables handed to its scripts (every value a single-quoted gnuplot string), and the private
 * temporary folder (mkdtemp, 0700) where its files are made before a figure is renamed into place. */
#include "cli/cli.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- gnuplot ---- */

static volatile pid_t gnuplot_pid; /* the running gnuplot (0: none), for cl_cli_tmpdir_on_signal */

int cl_cli_gnuplot(const char *script, const char *vars, const char *errlog)
{
    pid_t pid = fork();
    if (pid < 0) {
        return -1;
    }
    if (pid == 0) {
        FILE *nul = freopen("/dev/null", "r", stdin);
        (void)nul;
        if (errlog && !freopen(errlog, "w", stderr)) {
            _exit(126);
        }
        execlp("gnuplot", "gnuplot", "-e", vars, script, (char *)NULL);
        _exit(127);
    }
    gnuplot_pid = pid;
    int status = 0;
    pid_t w;
    while ((w = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    gnuplot_pid = 0;
    if (w < 0) {
        return -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int cl_cli_gp_assign(char *vars, size_t len, const char *name, const char *value)
{
    size_t n = strlen(vars);
    int w = snprintf(vars + n, len - n, "%s%s='", n ? "; " : "", name);
    if (w < 0 || (size_t)w >= len - n) {
        return -1;
    }
    n += (size_t)w;
    for (const char *c = value; *c; c++) {
        if ((unsigned char)*c < 0x20 || *c == 0x7f) {
            return -1;
        }
        if (n + 3 >= len) {
            return -1;
        }
        if (*c == '\'') {
            vars[n++] = '\'';
        }
        vars[n++] = *c;
    }
    if (n + 2 > len) {
        return -1;
    }
    vars[n++] = '\'';
    vars[n] = '\0';
    return 0;
}

/* ---- the private temporary folder of plot and animate ---- */

static char tmpdir[CL_PATH_MAX + 32];                         /* "" when none */
static char tmpdir_file[CL_CLI_TMPDIR_FILES][CL_PATH_MAX + 96]; /* its files ("" unused) */

enum cl_status cl_cli_tmpdir_make(const char *prefix, struct cl_error *e)
{
    char t[sizeof tmpdir];
    if (snprintf(t, sizeof t, "%s.tmp.XXXXXX", prefix) >= (int)sizeof t) {
        return cl_error_set(e, CL_ERR_USAGE, "%.200s...: the path is too long", prefix);
    }
    if (!mkdtemp(t)) {
        return cl_error_set(e, CL_ERR_IO, "%s: cannot make a temporary folder beside it: %s", prefix, strerror(errno));
    }
    for (int i = 0; i < CL_CLI_TMPDIR_FILES; i++) {
        tmpdir_file[i][0] = '\0';
    }
    memcpy(tmpdir, t, sizeof t);
    return CL_OK;
}

const char *cl_cli_tmpdir_path(int slot, const char *name)
{
    snprintf(tmpdir_file[slot], sizeof tmpdir_file[slot], "%s/%s", tmpdir, name);
    return tmpdir_file[slot];
}

FILE *cl_cli_tmpdir_create(int slot, const char *name, struct cl_error *e)
{
    const char *p = cl_cli_tmpdir_path(slot, name);
    int fd = open(p, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        cl_error_set(e, CL_ERR_IO, "%s: cannot create: %s", p, strerror(errno));
        if (fd >= 0) {
            close(fd);
        }
    }
    return f;
}

void cl_cli_tmpdir_remove(void)
{
    if (!tmpdir[0]) {
        return;
    }
    for (int i = 0; i < CL_CLI_TMPDIR_FILES; i++) {
        if (tmpdir_file[i][0]) {
            unlink(tmpdir_file[i]);
        }
    }
    rmdir(tmpdir);
    tmpdir[0] = '\0';
}

void cl_cli_tmpdir_on_signal(int sig)
{
    static const char msg[] = "chaoslab: interrupted; its temporary files removed\n";
    if (gnuplot_pid > 0) {
        kill(gnuplot_pid, SIGTERM);
    }
    cl_cli_tmpdir_remove();
    ssize_t w = write(2, msg, sizeof msg - 1);
    (void)w;
    _exit(128 + sig);
}
