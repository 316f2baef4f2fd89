/* test_progress.c - the progress line of `chaoslab run` (src/cli/cli.c): its content for one run (t of
 * the span, simulated seconds per wall second, time left at that rate), a sweep (members, members
 * per second) and a percentage (no span), with rates counted from the first report; and when it is
 * printed: on a stderr that is not a terminal, one line after the first minute and not again
 * within a minute. The numbers are chosen so every figure is exact: t = 0.25 x 30000, rate
 * 0.25 x 30000 s / 10 s, remaining 0.75 x 10 s / 0.25. */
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

int main(void)
{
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
    char path[] = "/tmp/test_progress.XXXXXX";
    int fd = mkstemp(path);
    if (!check_true(fd >= 0 && freopen(path, "w", stderr) != NULL, "stderr to %s", path)) {
        return check_summary();
    }
    struct cl_cli_progress b = {.t0 = cl_cli_now() - 61.0, .t_start = 0, .t_end = 500, .time_name = "t",
                                .time_unit = "s"};
    cl_cli_progress(0.0, &b);
    cl_cli_progress(0.5, &b);
    fflush(stderr);
    FILE *f = fopen(path, "r");
    char buf[1024] = "";
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    buf[n] = '\0';
    if (f) {
        fclose(f);
    }
    unlink(path);
    close(fd);
    int lines = 0;
    for (const char *c = buf; *c; c++) {
        lines += *c == '\n';
    }
    check_true(lines == 1 && strncmp(buf, "chaoslab: t = 0 of 500 s (0.0%)", 31) == 0,
               "a log after a minute: one line for one run, not rewritten in place: '%.200s'", buf);
    check_true(strchr(buf, '\r') == NULL, "no carriage return in a log");
    return check_summary();
}
