/* cli.c - what the commands share: messages and exit codes, --help and the option parser (both from
 * a command's option table), progress, the signal state. */
#include "cli/cli.h"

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


#define USAGE_WIDTH 100 /* the usage line wraps before this column */

/* The usage line: "usage: chaoslab NAME OPERANDS [FLAG ARG]...", wrapped under the operands. */
static void print_usage(const struct cl_cli_command *c, FILE *f)
{
    char item[160];
    int col = fprintf(f, "usage: %s %s", cl_cli_prog, c->name), indent = col + 1;
    if (c->operands[0]) {
        col += fprintf(f, " %s", c->operands);
    }
    for (const struct cl_cli_option *o = c->options; o && o->flag; o++) {
        size_t n = strcspn(o->flag, ","); /* the first of the aliases */
        snprintf(item, sizeof item, "[%.*s%s%s]%s", (int)n, o->flag, o->arg ? " " : "", o->arg ? o->arg : "",
                 o->repeats ? "..." : "");
        if (col + 1 + (int)strlen(item) > USAGE_WIDTH) {
            col = fprintf(f, "\n%*s%s", indent, "", item) - 1;
        } else {
            col += fprintf(f, " %s", item);
        }
    }
    fprintf(f, "\n");
}

void cl_cli_help(const struct cl_cli_command *c, FILE *f)
{
    print_usage(c, f);
    if (c->describe) {
        fprintf(f, "\n");
        c->describe(f);
    }
    if (c->options && c->options->flag) {
        fprintf(f, "\noptions:\n");
        for (const struct cl_cli_option *o = c->options; o->flag; o++) {
            char left[96];
            snprintf(left, sizeof left, "%s%s%s", o->flag, o->arg ? " " : "", o->arg ? o->arg : "");
            fprintf(f, "  %-26s %s\n", left, o->doc);
        }
    }
    if (c->help_after) {
        c->help_after(f);
    }
}


int cl_cli_take_flag(const struct cl_cli_take *t)
{
    *(int *)t->slot = 1;
    return 0;
}

int cl_cli_take_string(const struct cl_cli_take *t)
{
    *(const char **)t->slot = t->value;
    return 0;
}

int cl_cli_take_count(const struct cl_cli_take *t)
{
    char *end;
    int v = (int)strtol(t->value, &end, 10);
    if (v < t->o->min || *end || v > t->o->max) {
        return cl_cli_usage(t->cmd, t->o->bad);
    }
    *(int *)t->slot = v;
    return 0;
}

int cl_cli_take_set(const struct cl_cli_take *t)
{
    struct cl_cli_sets *s = t->slot;
    if (!t->joined && cl_cli_check_set(t->cmd, t->value) != 0) {
        return 2;
    }
    if (s->n < s->max) {
        s->v[s->n++] = t->value;
    }
    return 0;
}

/* 1 when word is one of the comma-separated aliases (", " between them); NULL aliases: none. */
static int is_alias(const char *aliases, const char *word, size_t len)
{
    for (const char *p = aliases; p && *p;) {
        size_t n = strcspn(p, ",");
        if (n == len && strncmp(p, word, n) == 0) {
            return 1;
        }
        p += n;
        p += strspn(p, ", ");
    }
    return 0;
}

int cl_cli_parse(const struct cl_cli_command *c, int argc, char **argv, void *values, const char **operands, int max,
                 int *n, const char *too_many)
{
    *n = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            cl_cli_help(c, stdout);
            return 0;
        }
        const struct cl_cli_option *o = c->options;
        struct cl_cli_take t = {.cmd = c->name, .o = NULL, .flag = a, .value = NULL, .joined = 0, .slot = NULL};
        for (; o && o->flag; o++) {
            size_t len = strlen(a), head = strcspn(o->flag, ",");
            if (is_alias(o->flag, a, len) || is_alias(o->also, a, len)) {
                break;
            }
            if (o->joined && strncmp(a, o->flag, head) == 0 && a[head] == '=') {
                t.joined = 1;
                t.value = a + head + 1;
                break;
            }
        }
        if (o && o->flag) {
            t.o = o;
            t.slot = (char *)values + o->at;
            if (o->arg && !t.joined) {
                if (++i >= argc) {
                    char msg[256];
                    snprintf(msg, sizeof msg, "%s needs a value", a);
                    return cl_cli_usage(c->name, o->missing ? o->missing : msg);
                }
                t.value = argv[i];
            }
            int rc = o->take(&t);
            if (rc != 0) {
                return rc;
            }
        } else if (a[0] == '-' && a[1]) {
            return cl_cli_unknown_option(c->name, a);
        } else if (*n < max) {
            operands[(*n)++] = a;
        } else {
            return cl_cli_usage(c->name, too_many);
        }
    }
    return -1;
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
    return cl_util_clock_now();
}

void cl_cli_progress_line(const struct cl_cli_progress *p, double frac, double now, char *buf, size_t len)
{
    double elapsed = now - p->t0, dt = p->based ? now - p->base_wall : 0, df = p->based ? frac - p->base_frac : 0;
    double left = df > 0 && dt > 0 ? dt * (1 - frac) / df : NAN; /* at the rate since the first report */
    char rem[48];
    if (isnan(left)) {
        snprintf(rem, sizeof rem, "remaining ?");
    } else {
        snprintf(rem, sizeof rem, "remaining ~%.*f s", left < 10 ? 1 : 0, left);
    }
    if (p->members) {
        long done = lround(frac * p->members);
        snprintf(buf, len, "%ld of %d members, %.3g members/s, elapsed %.1f s, %s", done, p->members,
                 dt > 0 ? df * p->members / dt : 0.0, elapsed, rem);
    } else if (p->t_end > p->t_start) {
        double span = p->t_end - p->t_start, t = p->t_start + frac * span;
        const char *name = p->time_name ? p->time_name : "t", *unit = p->time_unit ? p->time_unit : "";
        double rate = dt > 0 ? df * span / dt : 0.0; /* simulated time per wall second */
        snprintf(buf, len, "%s = %.6g of %.6g%s%s (%.1f%%), %.4g %s/s, elapsed %.1f s, %s", name, t, p->t_end,
                 *unit ? " " : "", unit, 100 * frac, rate, *unit ? unit : name, elapsed, rem);
    } else {
        snprintf(buf, len, "%.1f%%, elapsed %.1f s, %s", 100 * frac, elapsed, rem);
    }
}

/* The interval between reports and the wait before the first [s]: CHAOSLAB_PROGRESS_EVERY, else
 * 0.25 after 1 s on a terminal, 60 after 60 s otherwise. */
static void progress_every(struct cl_cli_progress *p, double *every, double *first)
{
    if (!p->every_read) {
        const char *env = getenv("CHAOSLAB_PROGRESS_EVERY");
        char *end = NULL;
        double v = env && *env ? strtod(env, &end) : NAN;
        p->every = end && *end == '\0' && v >= 0 ? v : NAN; /* unset or not a number: the defaults */
        p->every_read = 1;
    }
    if (!isnan(p->every)) {
        *every = *first = p->every;
    } else {
        *every = p->tty ? 0.25 : 60.0;
        *first = p->tty ? 1.0 : 60.0;
    }
}

int cl_cli_progress(double frac, void *user)
{
    struct cl_cli_progress *p = user;
    char line[256];
    double every, first;
    if (cl_cli_interrupted) {
        return 1;
    }
    double t = cl_cli_now();
    if (!p->based) {
        p->based = 1;
        p->base_wall = t;
        p->base_frac = frac;
    }
    progress_every(p, &every, &first);
    if ((p->last > 0 && t - p->last < every) || t - p->t0 < first) {
        return 0;
    }
    cl_cli_progress_line(p, frac, t, line, sizeof line);
    if (p->tty) {
        int n = fprintf(stderr, "\r%s: %s", cl_cli_prog, line) - 1;
        fprintf(stderr, "%*s", p->width > n ? p->width - n : 0, ""); /* over the rest of a longer line */
        p->width = n > p->width ? n : p->width;
    } else {
        fprintf(stderr, "%s: %s\n", cl_cli_prog, line);
    }
    p->last = t;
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


const char *cl_cli_scripts(const char *cmd)
{
    const char *d = cl_datadir_scripts();
    if (!d) {
        fprintf(stderr, "%s %s: no gnuplot scripts: data directory %s\n", cl_cli_prog, cmd, cl_datadir_where());
    }
    return d;
}

int cl_cli_generic_paths;

const char *cl_cli_scripts_shown(void)
{
    if (cl_cli_generic_paths) { /* the manual page: the same for every installation */
        return "PREFIX/share/chaoslab/scripts";
    }
    return cl_datadir_scripts() ? cl_datadir_scripts() : "(not found: see chaoslab --version)";
}

const char *cl_cli_scenes_shown(void)
{
    if (cl_cli_generic_paths) {
        return "PREFIX/share/chaoslab/scenes";
    }
    return cl_datadir_scenes() ? cl_datadir_scenes() : "data/scenes";
}

enum cl_status cl_cli_check_result(const char *path, struct cl_error *e)
{
    char list[64], *mem = NULL;
    enum cl_status st = cl_h5_list(path, list, sizeof list, e); /* readable, HDF5 */
    if (st == CL_OK && cl_h5_attr_get_text(path, "complete", &mem, e) != CL_OK) {
        st = cl_error_set(e, CL_ERR_IO, "%s: not a finished chaoslab result file (no 'complete' attribute): a run "
                          "killed before it finished leaves its temporary file (OUT.h5.tmp.PID.RANDOM) so; run the scene "
                          "again", path);
    }
    if (st == CL_OK && strcmp(mem, "1") != 0 && strcmp(mem, "0") != 0) {
        int k = (int)strcspn(mem, "\n");
        st = cl_error_set(e, CL_ERR_IO, "%s: not a chaoslab result file (its attribute 'complete' is '%.*s', expected "
                          "1, or 0 for OUT.incomplete.h5)", path, k > 40 ? 40 : k, mem);
    }
    free(mem);
    return st;
}
