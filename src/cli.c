/* cli.c - what the commands share: messages and exit codes, progress, the signal state. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <sundials/sundials_config.h>

const char *const cl_cli_prog = "chaoslab";

int cl_cli_fail(const struct cl_error *e)
{
    fprintf(stderr, "%s: %s\n", cl_cli_prog, e->msg);
    return cl_status_exit_code(e->code);
}

int cl_cli_usage(const char *cmd, const char *msg)
{
    fprintf(stderr, "%s%s%s: %s (see `%s%s%s --help`)\n", cl_cli_prog, cmd ? " " : "", cmd ? cmd : "", msg,
            cl_cli_prog, cmd ? " " : "", cmd ? cmd : "");
    return 2;
}

int cl_cli_unknown_option(const char *cmd, const char *opt)
{
    char msg[256];
    snprintf(msg, sizeof msg, "unknown option '%s'", opt);
    return cl_cli_usage(cmd, msg);
}

int cl_cli_check_set(const char *cmd, const char *arg)
{
    char msg[512];
    if (strchr(arg, '=')) {
        return 0;
    }
    snprintf(msg, sizeof msg, "--set %.200s: expected GROUP.KEY=VALUE in one word (e.g. --set %.200s=1)", arg, arg);
    return cl_cli_usage(cmd, msg);
}


volatile sig_atomic_t cl_cli_interrupted = 0;
char cl_cli_tmp_file[CL_PATH_MAX + 32]; /* the run's temporary file while it exists */

/* First SIGINT/SIGTERM: stop at the next right-hand side evaluation and keep what was computed
 * (marked incomplete). Second: remove the temporary file and exit at once. */
void cl_cli_on_signal(int sig)
{
    if (cl_cli_interrupted) {
        if (cl_cli_tmp_file[0]) {
            unlink(cl_cli_tmp_file);
        }
        _exit(128 + sig);
    }
    cl_cli_interrupted = 1;
}


double cl_cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cl_cli_progress(double frac, void *user)
{
    struct cl_cli_progress *p = user;
    if (cl_cli_interrupted) {
        return 1;
    }
    double t = cl_cli_now();
    if (p->tty && t - p->last > 0.25 && t - p->t0 > 1.0) {
        double eta = frac > 0 ? (t - p->t0) * (1 - frac) / frac : 0;
        if (p->members) {
            long done = lround(frac * p->members);
            fprintf(stderr, "\r%s: %ld of %d members  %.3g members/s  elapsed %.1f s  remaining ~%.0f s   ", cl_cli_prog,
                    done, p->members, done / (t - p->t0), t - p->t0, eta);
        } else {
            fprintf(stderr, "\r%s: %5.1f%%  elapsed %.1f s  remaining ~%.0f s   ", cl_cli_prog, 100 * frac, t - p->t0,
                    eta);
        }
        p->last = t;
    } else if (!p->tty && p->members && t - p->last > 60.0 && t - p->t0 > 60.0) {
        long done = lround(frac * p->members);
        fprintf(stderr, "%s: %ld of %d members, %.3g members/s, elapsed %.0f s, remaining ~%.0f s\n", cl_cli_prog, done,
                p->members, done / (t - p->t0), t - p->t0, frac > 0 ? (t - p->t0) * (1 - frac) / frac : 0);
        p->last = t;
    }
    return 0;
}

void cl_cli_human_time(double s, char *buf, size_t len)
{
    if (s < 1e-3) {
        snprintf(buf, len, "%.1f us", s * 1e6);
    } else if (s < 1) {
        snprintf(buf, len, "%.2f ms", s * 1e3);
    } else {
        snprintf(buf, len, "%.2f s", s);
    }
}

