/* test_progress.c - the progress line of `chaoslab run` (src/cli/cli.c): its content for one run (t of
 * the span, simulated seconds per wall second, time left at that rate), a sweep (members, members
 * per second) and a percentage (no span), with rates counted from the first report; and when it is
 * printed: on a stderr that is not a terminal, one line after the first minute and not again
 * within a minute; with CHAOSLAB_PROGRESS_EVERY=0 a line at every call from the start. The numbers
 * are chosen so every figure is exact: t = 0.25 x 30000, rate 0.25 x 30000 s / 10 s, remaining
 * 0.75 x 10 s / 0.25. */
#include "cli/cli.h"
#include "check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void line_is(const struct cl_cli_progress *p, double frac, double now, const char *want, const char *what)
{
    char got[256];
    cl_cli_progress_line(p, frac, now, got, sizeof got);
    check_true(strcmp(got, want) == 0, "%s: '%s' (want '%s')", what, got, want);
}

/* The lines a log (stderr, not a terminal) gets from calls at the fractions f[0..n-1] of b. */
static int log_lines(struct cl_cli_progress *b, const double *f, int n, char *buf, size_t len)
{
    char path[] = "/tmp/test_progress.XXXXXX";
    int fd = mkstemp(path), lines = 0;
    buf[0] = '\0';
    if (!check_true(fd >= 0 && freopen(path, "w", stderr) != NULL, "stderr to %s", path)) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        cl_cli_progress(f[i], b);
    }
    fflush(stderr);
    FILE *fr = fopen(path, "r");
    size_t k = fr ? fread(buf, 1, len - 1, fr) : 0;
    buf[k] = '\0';
    if (fr) {
        fclose(fr);
    }
    unlink(path);
    close(fd);
    for (const char *c = buf; *c; c++) {
        lines += *c == '\n';
    }
    return lines;
}

int main(void)
{
    unsetenv("CHAOSLAB_PROGRESS_EVERY"); /* the defaults first, whatever the caller's environment */
    struct cl_cli_progress p = {.t0 = 100.0, .t_start = 0.0, .t_end = 30000.0, .time_name = "t", .time_unit = "s",
                                .based = 1, .base_wall = 101.0, .base_frac = 0.0};
    line_is(&p, 0.25, 111.0, "t = 7500 of 30000 s (25.0%), 750 s/s, elapsed 11.0 s, remaining ~30 s", "one run");
    p.t_start = 1000.0;
    p.t_end = 3000.0;
    p.base_frac = 0.05; /* a later first report: the rate counts from it */
    line_is(&p, 0.55, 121.0, "t = 2100 of 3000 s (55.0%), 50 s/s, elapsed 21.0 s, remaining ~18 s",
            "one run from t = 1000, rate since the first report");
    line_is(&p, 0.95, 140.0, "t = 2900 of 3000 s (95.0%), 46.15 s/s, elapsed 40.0 s, remaining ~2.2 s",
            "remaining under 10 s with a decimal");
    struct cl_cli_progress x = p;
    x.time_name = "x";
    x.time_unit = "";
    x.t_start = 0;
    x.t_end = 10;
    x.base_frac = 0;
    line_is(&x, 0.25, 111.0, "x = 2.5 of 10 (25.0%), 0.25 x/s, elapsed 11.0 s, remaining ~30 s",
            "an independent variable without a unit");
    struct cl_cli_progress s = {.t0 = 100.0, .members = 600, .based = 1, .base_wall = 101.0, .base_frac = 0.1};
    line_is(&s, 0.3, 111.0, "180 of 600 members, 12 members/s, elapsed 11.0 s, remaining ~35 s",
            "a sweep resumed from 60 members: members/s counts from there");
    struct cl_cli_progress q = {.t0 = 100.0};
    line_is(&q, 0.5, 110.0, "50.0%, elapsed 10.0 s, remaining ?", "no span, no first report yet");

    /* not a terminal: a line after the first minute, then none within the minute */
    struct cl_cli_progress b = {.t0 = cl_cli_now() - 61.0, .t_start = 0, .t_end = 500, .time_name = "t",
                                .time_unit = "s"};
    const double f[] = {0.0, 0.5, 0.75};
    char buf[1024];
    int lines = log_lines(&b, f, 2, buf, sizeof buf);
    check_true(lines == 1 && strncmp(buf, "chaoslab: t = 0 of 500 s (0.0%)", 31) == 0,
               "a log after a minute: one line for one run, not rewritten in place: '%.200s'", buf);
    check_true(strchr(buf, '\r') == NULL, "no carriage return in a log");
    /* CHAOSLAB_PROGRESS_EVERY=0: a line at every call, from the first (no minute waited) */
    setenv("CHAOSLAB_PROGRESS_EVERY", "0", 1);
    struct cl_cli_progress e = {.t0 = cl_cli_now(), .t_start = 0, .t_end = 500, .time_name = "t", .time_unit = "s"};
    lines = log_lines(&e, f, 3, buf, sizeof buf);
    check_true(lines == 3 && strstr(buf, "t = 375 of 500 s (75.0%)") != NULL,
               "CHAOSLAB_PROGRESS_EVERY=0: a line at each of the 3 calls at once: '%.300s'", buf);
    /* not a number: the defaults (nothing before the first minute) */
    setenv("CHAOSLAB_PROGRESS_EVERY", "soon", 1);
    struct cl_cli_progress d = {.t0 = cl_cli_now(), .t_start = 0, .t_end = 500, .time_name = "t", .time_unit = "s"};
    lines = log_lines(&d, f, 3, buf, sizeof buf);
    check_true(lines == 0, "CHAOSLAB_PROGRESS_EVERY=soon ignored: no line within the first minute: '%.200s'", buf);
    return check_summary();
}
