/* animate.c - `chaoslab animate`: the motion of a mechanical system from a result file, as an
 * animated GIF. draw.c re-creates the system and writes the frames; scripts/gnuplot/animate.gp draws them
 * with gnuplot's gif terminal. The GIF is written under a temporary name beside the target and
 * renamed into place when gnuplot succeeded, so a failure leaves no file. */
#include "cli/cli.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define ANIM_FRAMES 200   /* default frames */
#define ANIM_FPS 25       /* default frames per second */
#define ANIM_SIZE 480     /* default width and height [pixels] */
#define ANIM_TRACE_DIV 20 /* default trace: the window over this */

static void describe_animate(FILE *f)
{
    fprintf(f, "Draws the motion of a mechanical system from a result file's /trajectory as an animated GIF\n"
           "(gnuplot's gif terminal, %s/animate.gp): the pivots (black squares), the rods, the\n"
           "springs (zigzags), the masses (discs) and the trace of each mass over the last SECONDS, fading.\n"
           "The frames are the rows of /trajectory nearest to evenly spaced times from --from to --to (not\n"
           "interpolated); the system is re-created from the scene stored in the file, with the run's values.\n\n"
           "Drawn systems: spring_pendulum (pivots (0, 0) and (0, M), rods r1 and r2, the spring between the\n"
           "masses m1 and m2), pendulum (pivot, rod r, mass m), and systems written in the scene:\n"
           "system = lagrangian draws its point masses [mass.NAME] at (x, y) (z is not drawn); a section\n"
           "[draw] adds to them or, for system = ode, is the drawing:\n"
           "  [draw]\n"
           "  pivot   = 0, 0                NAME = x, y: a point, two expressions in the state, t and the\n"
           "  bob     = l*sin(q), -l*cos(q) parameters; a pivot (fixed) when they use neither the state\n"
           "                                nor t, else a mass (a disc with a trace)\n"
           "  rods    = pivot-bob           rods between points, NAME-NAME separated by commas\n"
           "  springs = a-b                 springs between points\n"
           "  unit    = m                   the unit of the positions (the axis labels)\n"
           "Without rods and springs only the points are drawn: chaoslab does not guess constraints.\n"
           "`chaoslab plot` draws the same picture at the first output beside the phase portraits.\n\n"
           "Exit 2, with one message naming the file: no /trajectory (a section run: set\n"
           "output.trajectory = on), a sweep, a system without a drawing; exit 1: I/O (an -o that cannot\n"
           "be written) or gnuplot failed.\n",
           cl_cli_scripts_shown());
}

#define CL_STR_(x) #x
#define CL_STR(x) CL_STR_(x)
/* Strict numbers: the whole text, finite (doubles) or in [lo, hi] (integers). 0, or -1. */
static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && errno == 0 && isfinite(*v) ? 0 : -1;
}

static int parse_int(const char *s, long lo, long hi, int *v)
{
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0 || x < lo || x > hi) {
        return -1;
    }
    *v = (int)x;
    return 0;
}

/* What the options of animate set. */
struct animate_args {
    const char *out;     /* -o FILE.gif (default NULL: OUT.gif beside OUT.h5) */
    int frames, fps;     /* --frames (default ANIM_FRAMES), --fps (default ANIM_FPS) */
    double trace;        /* --trace [s of the trajectory's time] (default NAN: the window / ANIM_TRACE_DIV) */
    double from, to;     /* --from, --to [s] (default NAN: the first, the last time of /trajectory) */
    int size[2];         /* --size WxH [pixels] (default ANIM_SIZE each) */
};

/* The usage message for a value the option refuses: "FLAG VALUE: expected o->bad". */
static int animate_bad(const struct cl_cli_take *t)
{
    char msg[256];
    snprintf(msg, sizeof msg, "%s %.100s: expected %s", t->flag, t->value, t->o->bad);
    return cl_cli_usage(t->cmd, msg);
}

static int take_int(const struct cl_cli_take *t)
{
    return parse_int(t->value, t->o->min, t->o->max, t->slot) != 0 ? animate_bad(t) : 0;
}

static int take_time(const struct cl_cli_take *t)
{
    return parse_double(t->value, t->slot) != 0 ? animate_bad(t) : 0;
}

static int take_trace(const struct cl_cli_take *t)
{
    double *trace = t->slot;
    return parse_double(t->value, trace) != 0 || *trace < 0 ? animate_bad(t) : 0;
}

static int take_size(const struct cl_cli_take *t)
{
    const char *v = t->value, *x = strchr(v, 'x');
    int *size = t->slot;
    char w[32];
    snprintf(w, sizeof w, "%.*s", x ? (int)(x - v) : 0, v);
    int bad = !x || (size_t)(x - v) >= sizeof w || parse_int(w, 64, 4096, &size[0]) != 0 ||
              parse_int(x + 1, 64, 4096, &size[1]) != 0;
    return bad ? animate_bad(t) : 0;
}

#define ANIMATE_AT(field) .at = offsetof(struct animate_args, field)
static const struct cl_cli_option animate_options[] = {
    {"-o", "FILE.gif", "the GIF (default: OUT.gif beside OUT.h5), renamed into place when complete", 0,
     .take = cl_cli_take_string, ANIMATE_AT(out)},
    {"--frames", "N", "frames, 2 .. 10000 (default " CL_STR(ANIM_FRAMES) "; fewer when the window has fewer rows)", 0,
     .take = take_int, ANIMATE_AT(frames), .bad = "a whole number from 2 to 10000", .min = 2, .max = 10000},
    {"--fps", "N", "frames per second of playback, 1 .. 100 (default " CL_STR(ANIM_FPS) "; GIF delays are whole "
     "hundredths of a second, so 30 plays at 33.3)", 0,
     .take = take_int, ANIMATE_AT(fps), .bad = "a whole number from 1 to 100", .min = 1, .max = 100},
    {"--trace", "SECONDS", "length of the traces in the trajectory's time (default: the window / "
     CL_STR(ANIM_TRACE_DIV) "; 0: none)", 0, .take = take_trace, ANIMATE_AT(trace), .bad = "a number of seconds >= 0"},
    {"--from", "T", "the start of the time window (default: the first time of /trajectory)", 0, .take = take_time,
     ANIMATE_AT(from), .bad = "a time"},
    {"--to", "T", "the end of the time window (default: the last time of /trajectory)", 0, .take = take_time,
     ANIMATE_AT(to), .bad = "a time"},
    {"--size", "WxH", "pixels, 64 .. 4096 each (default " CL_STR(ANIM_SIZE) "x" CL_STR(ANIM_SIZE) ")", 0,
     .take = take_size, ANIMATE_AT(size), .bad = "WxH, each from 64 to 4096 pixels (e.g. 480x480)"},
    {.flag = NULL},
};
#undef ANIMATE_AT

const struct cl_cli_command cl_cli_command_animate = {
    .name = "animate", .operands = "OUT.h5", .brief = "the motion of a mechanical system as an animated GIF",
    .run = cl_cli_animate, .describe = describe_animate, .options = animate_options,
};

/* "1.23 MB", "456 kB", "789 B" */
static void human_size(double b, char *buf, size_t len)
{
    if (b >= 1e6) {
        snprintf(buf, len, "%.2f MB", b / 1e6);
    } else if (b >= 1e3) {
        snprintf(buf, len, "%.0f kB", b / 1e3);
    } else {
        snprintf(buf, len, "%.0f B", b);
    }
}

/* gnuplot's messages (the file logf) on one line into log (at most len - 1 bytes; "" when none). */
static void read_log(const char *logf, char *log, size_t len)
{
    FILE *lf = fopen(logf, "r");
    log[0] = '\0';
    if (lf) {
        size_t n = fread(log, 1, len - 1, lf);
        log[n] = '\0';
        fclose(lf);
        for (char *c = log; *c; c++) {
            *c = *c == '\n' ? ' ' : *c;
        }
        while (n && log[n - 1] == ' ') {
            log[--n] = '\0';
        }
    }
}

/* The summary's frames line: how many, when, the traces, and fewer than asked. */
static void report(const struct cl_draw_summary *sum, const struct animate_args *a)
{
    printf("  frames    %d, t = %g .. %g s (one every %.4g s)", sum->frames, sum->from, sum->to,
           sum->frames > 1 ? (sum->to - sum->from) / (sum->frames - 1) : 0.0);
    if (sum->trace > 0) {
        printf(", traces of the last %.4g s\n", sum->trace);
    } else {
        printf(", no traces\n");
    }
    if (sum->frames < a->frames) {
        printf("            (%d asked: the window has only %d rows of /trajectory)\n", a->frames, sum->frames);
    }
}

int cl_cli_animate(int argc, char **argv)
{
    struct animate_args a = {NULL, ANIM_FRAMES, ANIM_FPS, NAN, NAN, NAN, {ANIM_SIZE, ANIM_SIZE}};
    const char *file;
    int nopd, prc = cl_cli_parse(&cl_cli_command_animate, argc, argv, &a, &file, 1, &nopd, "too many arguments");
    if (prc >= 0) {
        return prc;
    }
    if (nopd < 1) {
        return cl_cli_usage("animate", "expected OUT.h5");
    }
    const char *out = a.out;
    int frames = a.frames, fps = a.fps, width = a.size[0], height = a.size[1];
    double trace = a.trace;
    struct cl_draw_opts o = {.from = a.from, .to = a.to, .frames = ANIM_FRAMES, .trace = 0.0, .still = 0};
    struct cl_error e = {CL_OK, ""};
    char target[CL_PATH_MAX], self[CL_PATH_MAX];
    if (out) {
        snprintf(target, sizeof target, "%s", out);
    } else {
        size_t n = strlen(file);
        int h5 = n > 3 && strcmp(file + n - 3, ".h5") == 0;
        snprintf(target, sizeof target, "%.*s.gif", (int)(h5 ? n - 3 : n), file);
    }
    const char *scripts = cl_cli_scripts("animate");
    if (!scripts) {
        return 1;
    }
    if (cl_output_check(target, &e) != CL_OK || cl_cli_check_result(file, &e) != CL_OK) {
        return cl_cli_fail(&e);
    }
    double t0 = cl_cli_now();
    struct cl_draw_file df;
    if (cl_frames_open(file, &df, &e) != CL_OK) {
        return cl_cli_fail(&e);
    }
    double first = df.rows[0], last = df.rows[(df.nrows - 1) * df.ncol];
    double from = isnan(o.from) ? first : o.from, to = isnan(o.to) ? last : o.to;
    o.frames = frames;
    o.trace = isnan(trace) ? (to - from) / ANIM_TRACE_DIV : trace;
    /* the frames, gnuplot's messages and the GIF in a private folder beside the target (0700, a name
     * nobody can guess): no file is opened by a predictable name where others may write */
    struct cl_draw_summary sum;
    FILE *data = NULL, *vars = NULL;
    enum cl_status st = cl_cli_tmpdir_make(target, &e);
    if (st == CL_OK) {
        signal(SIGINT, cl_cli_tmpdir_on_signal);
        signal(SIGTERM, cl_cli_tmpdir_on_signal);
        cl_cli_tmpdir_path(0, "animation.gif");
        cl_cli_tmpdir_path(3, "gnuplot.log");
        if (!(data = cl_cli_tmpdir_create(1, "frames.dat", &e)) || !(vars = cl_cli_tmpdir_create(2, "frames.gp", &e))) {
            st = e.code;
        } else {
            st = cl_frames_write(&df, &o, data, vars, &sum, &e);
        }
    }
    if ((data && fclose(data) != 0 && st == CL_OK) || (vars && fclose(vars) != 0 && st == CL_OK)) {
        st = cl_error_set(&e, CL_ERR_IO, "%s: writing the frames beside it failed", target);
    }
    char sysbuf[sizeof df.label];
    snprintf(sysbuf, sizeof sysbuf, "%s", df.label);
    cl_frames_close(&df);
    if (st != CL_OK) {
        cl_cli_tmpdir_remove();
        return cl_cli_fail(&e);
    }
    ssize_t sn = readlink("/proc/self/exe", self, sizeof self - 1);
    snprintf(self + (sn > 0 ? sn : 0), sizeof self - (size_t)(sn > 0 ? sn : 0), "%s", sn > 0 ? "" : "chaoslab");
    int delay = (int)lround(100.0 / fps);
    char script[CL_PATH_MAX + 64], gpvars[6 * CL_PATH_MAX + 256], num[96];
    const char *gif = cl_cli_tmpdir_path(0, "animation.gif"), *logf = cl_cli_tmpdir_path(3, "gnuplot.log");
    snprintf(script, sizeof script, "%s/animate.gp", scripts);
    snprintf(num, sizeof num, "; delay=%d; width=%d; height=%d", delay, width, height);
    gpvars[0] = '\0';
    if (cl_cli_gp_assign(gpvars, sizeof gpvars, "cl", self) != 0 ||
        cl_cli_gp_assign(gpvars, sizeof gpvars, "data", cl_cli_tmpdir_path(1, "frames.dat")) != 0 ||
        cl_cli_gp_assign(gpvars, sizeof gpvars, "vars", cl_cli_tmpdir_path(2, "frames.gp")) != 0 ||
        cl_cli_gp_assign(gpvars, sizeof gpvars, "out", gif) != 0 || strlen(gpvars) + strlen(num) >= sizeof gpvars) {
        cl_cli_tmpdir_remove();
        return cl_cli_usage("animate", "paths with control characters (or too long) are not supported");
    }
    strcat(gpvars, num);
    double g0 = cl_cli_now();
    int rc = cl_cli_gnuplot(script, gpvars, logf);
    double g1 = cl_cli_now();
    struct stat sb;
    if (rc != 0 || lstat(gif, &sb) != 0 || !S_ISREG(sb.st_mode) || sb.st_size == 0) {
        char log[600];
        read_log(logf, log, sizeof log);
        cl_cli_tmpdir_remove();
        fprintf(stderr, "%s animate: gnuplot failed on %s (status %d)%s%s; %s not written\n", cl_cli_prog, script,
                rc, log[0] ? ": " : "", log, target);
        return 1;
    }
    if (rename(gif, target) != 0) {
        fprintf(stderr, "%s animate: %s: cannot move the finished GIF into place: %s\n", cl_cli_prog, target,
                strerror(errno));
        cl_cli_tmpdir_remove();
        return 1;
    }
    cl_cli_tmpdir_remove();
    char size[32], wall[32], gwall[32];
    human_size((double)sb.st_size, size, sizeof size);
    cl_cli_human_time(g1 - t0, wall, sizeof wall);
    cl_cli_human_time(g1 - g0, gwall, sizeof gwall);
    printf("%s animate: %s: %s\n", cl_cli_prog, file, sysbuf);
    report(&sum, &a);
    printf("  gif       %dx%d, %.4g fps (delay %d/100 s): %.2f s of playback, %s\n", width, height, 100.0 / delay, delay,
           sum.frames * delay / 100.0, size);
    printf("  wall time %s (gnuplot %s)\n", wall, gwall);
    printf("  wrote     %s\n", target);
    return 0;
}
