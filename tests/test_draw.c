/* test_draw.c SRC - the drawings of mechanical systems (draw.c, struct cl_drawing) against their
 * geometry, computed here from the formulas, not from chaoslab:
 *   spring_pendulum (src/system/spring_pendulum.c header): pivots (0, 0), (0, M), x1 = -r1 sin gamma,
 *     y1 = r1 cos gamma, x2 = -r2 sin theta, y2 = M + r2 cos theta, and the spring length
 *     l^2 = M^2 + 2M(r2 cos theta - r1 cos gamma) + r1^2 + r2^2 - 2 r1 r2 cos(gamma - theta);
 *   pendulum (src/system/pendulum.c header): pivot (0, 0), the mass at (r sin phi, -r cos phi);
 *   the scene-defined double pendulum (data/scenes/double_pendulum.ini): |bob1 - pivot| = l1 and
 *     |bob2 - bob1| = l2 in every row;
 *   data/scenes/lagrangian_spring_pendulum.ini's [draw] section: the built-in's points.
 * Every row of a run's /trajectory, and every frame cl_frames_write writes (rods, springs, traces,
 * pivots, masses, frame times), to 1e-12 m: rounding of sin/cos of O(1) arguments is 1e-16.
 * Parameters differ from the scenes' (set by --set at run time): the drawing must take the run's
 * values from the file's resolved configuration, not the scene text's. Also the files that cannot
 * be drawn: no /trajectory, a sweep, a system without a drawing (CL_ERR_USAGE, exit 2). */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Lengths in m: positions of order 1-3 m from sin/cos and one sqrt, a few ulps (~1e-15) each; 1e-12 also
 * holds the 17-digit text of the frames file */
#define TOL 1e-12

/* ---- the frames as cl_frames_write writes them ---- */

#define PF_FRAMES 64
#define PF_BLOCKS 5
#define PF_SEGS 4
#define PF_ROWS 450

struct seg {
    int n;
    double x[PF_ROWS], y[PF_ROWS];
    char name[PF_ROWS][16];
};
struct frames {
    int n;                                   /* datablocks $F0, $F1, ... */
    int nblk[PF_FRAMES];                     /* blocks per frame */
    int nseg[PF_FRAMES][PF_BLOCKS];
    struct seg seg[PF_FRAMES][PF_BLOCKS][PF_SEGS];
    double T[PF_FRAMES];                     /* vars: T[i + 1] */
    int nframes, b_rods, b_springs, b_trace, b_pivots, b_bobs;
    int bad;                                 /* 1: the text did not parse */
};

static void parse_frames(const char *data, const char *vars, struct frames *F)
{
    memset(F, 0, sizeof *F);
    F->b_rods = F->b_springs = F->b_trace = F->b_pivots = F->b_bobs = -2;
    char line[512];
    for (const char *v = vars; *v;) {
        size_t n = strcspn(v, "\n");
        snprintf(line, sizeof line, "%.*s", (int)n, v);
        v += n + (v[n] ? 1 : 0);
        int i;
        double t;
        if (sscanf(line, "T[%d] = %lf", &i, &t) == 2 && i >= 1 && i <= PF_FRAMES) {
            F->T[i - 1] = t;
        }
        sscanf(line, "nframes = %d", &F->nframes);
        sscanf(line, "b_rods = %d", &F->b_rods);
        sscanf(line, "b_springs = %d", &F->b_springs);
        sscanf(line, "b_trace = %d", &F->b_trace);
        sscanf(line, "b_pivots = %d", &F->b_pivots);
        sscanf(line, "b_bobs = %d", &F->b_bobs);
    }
    int f = -1, b = 0, s = 0, blank = 0, rows_in_seg = 0;
    for (const char *d = data; *d;) {
        size_t n = strcspn(d, "\n");
        snprintf(line, sizeof line, "%.*s", (int)n, d);
        d += n + (d[n] ? 1 : 0);
        int k;
        if (sscanf(line, "$F%d << EOD", &k) == 1) {
            f = F->n++;
            F->bad |= k != f || f >= PF_FRAMES;
            b = s = blank = rows_in_seg = 0;
            continue;
        }
        if (f < 0 || f >= PF_FRAMES) {
            F->bad = 1;
            break;
        }
        if (strcmp(line, "EOD") == 0) {
            F->nblk[f] = b + (rows_in_seg || s ? 1 : 0);
            continue;
        }
        if (line[0] == '\0') {
            blank++;
            continue;
        }
        if (blank == 1 && rows_in_seg) { /* a new segment */
            s++;
            rows_in_seg = 0;
        } else if (blank >= 2) { /* a new block */
            b++;
            s = 0;
            rows_in_seg = 0;
        }
        blank = 0;
        if (b >= PF_BLOCKS || s >= PF_SEGS) {
            F->bad = 1;
            break;
        }
        struct seg *g = &F->seg[f][b][s];
        if (g->n >= PF_ROWS) {
            F->bad = 1;
            break;
        }
        char rest[64] = "";
        double x, y, c;
        int got = sscanf(line, "%lf %lf %lf \"%15[^\"]\"", &x, &y, &c, rest);
        if (got < 2) {
            F->bad = 1;
            break;
        }
        g->x[g->n] = x;
        g->y[g->n] = y;
        snprintf(g->name[g->n], sizeof g->name[0], "%s", rest);
        g->n++;
        rows_in_seg++;
        F->nseg[f][b] = s + 1;
    }
}

/* The frames of df: frames n, trace tr. */
static void write_frames(const struct cl_draw_file *df, int n, double tr, struct frames *F,
                         struct cl_draw_summary *sum)
{
    char *data = NULL, *vars = NULL;
    size_t dl = 0, vl = 0;
    FILE *d = open_memstream(&data, &dl), *v = open_memstream(&vars, &vl);
    struct cl_draw_opts o = {.from = NAN, .to = NAN, .frames = n, .trace = tr, .still = 0};
    struct cl_error e = {CL_OK, ""};
    enum cl_status st = cl_frames_write(df, &o, d, v, sum, &e);
    fclose(d);
    fclose(v);
    check_true(st == CL_OK, "cl_frames_write %s: %s", df->path, st == CL_OK ? "ok" : e.msg);
    parse_frames(data, vars, F);
    check_true(!F->bad, "the frames of %s parse ($F<i> datablocks, blocks and segments)", df->path);
    free(data);
    free(vars);
}

/* The row of df at time t exactly (a frame is a row: its T is the row's t). */
static long row_at(const struct cl_draw_file *df, double t)
{
    for (long r = 0; r < df->nrows; r++) {
        if (df->rows[r * df->ncol] == t) {
            return r;
        }
    }
    return -1;
}

static double dist(double ax, double ay, double bx, double by)
{
    return hypot(bx - ax, by - ay);
}

/* ---- spring_pendulum ---- */

enum { K, M1, M2, R1, R2, L0, MM };

/* The four points of the header comment: pivot1, pivot2, m1, m2. */
static void sp_expected(const double *p, const double *y, double *xy)
{
    double g = y[0], th = y[2];
    double e[8] = {0, 0, 0, p[MM], -p[R1] * sin(g), p[R1] * cos(g), -p[R2] * sin(th), p[MM] + p[R2] * cos(th)};
    memcpy(xy, e, sizeof e);
}

static double sp_l(const double *p, const double *y)
{
    double g = y[0], th = y[2];
    return sqrt(p[MM] * p[MM] + 2 * p[MM] * (p[R2] * cos(th) - p[R1] * cos(g)) + p[R1] * p[R1] + p[R2] * p[R2] -
                2 * p[R1] * p[R2] * cos(g - th));
}

static void state_of(const struct cl_draw_file *df, long r, double *y)
{
    for (int i = 0; i < df->sc->sys->dim; i++) {
        y[i] = df->rows[r * df->ncol + df->ycol[i]];
    }
}

static struct frames FR; /* large: static */

static void test_spring_pendulum(const char *dir)
{
    const char *text = "system = spring_pendulum\n[initial]\ngamma = 1.82\ntheta = pi\n[time]\nend = 20\nsamples = 2001\n";
    const char *sets[] = {"parameters.r1=1.3", "parameters.r2=0.85", "parameters.M=2.9", "parameters.l0=1.05",
                          "parameters.k=23.5", "initial.theta_dot=0.4"};
    struct cl_scene *sc = malloc(sizeof *sc);
    struct cl_run_result r;
    char h5[600];
    if (!sc || scene_run(dir, "sp", text, sets, 6, sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "spring pendulum run");
        free(sc);
        return;
    }
    cl_scene_free(sc);
    free(sc);
    struct cl_draw_file df;
    struct cl_error e = {CL_OK, ""};
    if (!check_true(cl_frames_open(h5, &df, &e) == CL_OK, "cl_frames_open %s: %s", h5, e.msg)) {
        return;
    }
    const double *p = df.sc->param;
    check_true(p[R1] == 1.3 && p[R2] == 0.85 && p[MM] == 2.9 && df.sc->initial[3] == 0.4,
               "the re-created scene has the run's values (r1 = %g, r2 = %g, M = %g, theta_dot(0) = %g; the scene "
               "text has the defaults 1, 1, 3, 0)", p[R1], p[R2], p[MM], df.sc->initial[3]);
    const struct cl_drawing *d = df.dr;
    check_true(d->npoints == 4 && d->nlinks == 3 && d->kinds[0] == CL_DRAW_PIVOT && d->kinds[1] == CL_DRAW_PIVOT &&
               d->kinds[2] == CL_DRAW_BOB && d->kinds[3] == CL_DRAW_BOB && strcmp(d->unit, "m") == 0,
               "spring_pendulum: 4 points (2 pivots, 2 masses), 3 links, unit m");
    int rods = 0, spring = 0;
    for (int l = 0; l < d->nlinks; l++) {
        int a = d->links[l].a, b = d->links[l].b;
        rods += d->links[l].kind == CL_DRAW_ROD && ((a == 0 && b == 2) || (a == 1 && b == 3));
        spring += d->links[l].kind == CL_DRAW_SPRING && ((a == 2 && b == 3) || (a == 3 && b == 2));
    }
    check_true(rods == 2 && spring == 1, "spring_pendulum: rods pivot1-m1, pivot2-m2 and the spring m1-m2");
    double dpos = 0, dr1 = 0, dr2 = 0, dl = 0;
    for (long k = 0; k < df.nrows; k++) {
        double y[CL_MAX_DIM], xy[8], want[8], t = df.rows[k * df.ncol];
        state_of(&df, k, y);
        if (cl_draw_points(df.sc->sys, p, t, y, xy) != 0) {
            dpos = NAN;
            break;
        }
        sp_expected(p, y, want);
        for (int i = 0; i < 8; i++) {
            dpos = check_max(dpos, fabs(xy[i] - want[i]));
        }
        dr1 = check_max(dr1, fabs(dist(xy[0], xy[1], xy[4], xy[5]) - p[R1]));
        dr2 = check_max(dr2, fabs(dist(xy[2], xy[3], xy[6], xy[7]) - p[R2]));
        dl = check_max(dl, fabs(dist(xy[4], xy[5], xy[6], xy[7]) - sp_l(p, y)));
    }
    check_le(dpos, TOL, "spring_pendulum: the drawn points are the header's positions in all %ld rows [m]", df.nrows);
    check_le(dr1, TOL, "spring_pendulum: |m1 - pivot1| = r1 = 1.3 m in every row");
    check_le(dr2, TOL, "spring_pendulum: |m2 - pivot2| = r2 = 0.85 m in every row");
    check_le(dl, TOL, "spring_pendulum: |m2 - m1| = l, the spring length of the equations of motion, in every row");

    /* the frames */
    struct cl_draw_summary sum;
    write_frames(&df, 25, 1.5, &FR, &sum);
    check_true(FR.n == 25 && FR.nframes == 25 && sum.frames == 25, "25 frames asked: %d datablocks, nframes = %d", FR.n,
               FR.nframes);
    check_true(FR.b_rods == 0 && FR.b_springs == 1 && FR.b_trace == 2 && FR.b_pivots == 3 && FR.b_bobs == 4,
               "the blocks of a frame: rods, springs, traces, pivots, masses (b_* = %d %d %d %d %d)", FR.b_rods,
               FR.b_springs, FR.b_trace, FR.b_pivots, FR.b_bobs);
    double t0 = df.rows[0], t1 = df.rows[(df.nrows - 1) * df.ncol], dt = (t1 - t0) / (df.nrows - 1);
    double dtime = 0, drod = 0, dspr = 0, dtr = 0, dpts = 0;
    int shape_ok = 1, names_ok = 1, trace_ok = 1, checked = 0;
    for (int f = 0; f < FR.n && f < PF_FRAMES; f++) {
        dtime = check_max(dtime, fabs(FR.T[f] - (t0 + (t1 - t0) * f / 24.0)));
        long row = row_at(&df, FR.T[f]);
        if (row < 0 || FR.nblk[f] != 5 || FR.nseg[f][0] != 2 || FR.nseg[f][1] != 1 || FR.nseg[f][2] != 2 ||
            FR.seg[f][1][0].n != 23 || FR.seg[f][3][0].n != 2 || FR.seg[f][4][0].n != 2) {
            shape_ok = 0;
            continue;
        }
        double y[CL_MAX_DIM], w[8];
        state_of(&df, row, y);
        sp_expected(p, y, w);
        checked++;
        /* rods: pivot1-m1 and pivot2-m2, their endpoints and lengths */
        for (int s = 0; s < 2; s++) {
            const struct seg *g = &FR.seg[f][0][s];
            int a = s ? 1 : 0, b = s ? 3 : 2;
            drod = check_max(drod, fabs(dist(g->x[0], g->y[0], g->x[1], g->y[1]) - (s ? p[R2] : p[R1])));
            drod = check_max(drod, fabs(g->x[0] - w[2 * a]) + fabs(g->y[0] - w[2 * a + 1]) + fabs(g->x[1] - w[2 * b]) +
                                       fabs(g->y[1] - w[2 * b + 1]));
        }
        /* the spring: from m1 to m2, end to end l */
        const struct seg *z = &FR.seg[f][1][0];
        dspr = check_max(dspr, fabs(dist(z->x[0], z->y[0], z->x[22], z->y[22]) - sp_l(p, y)));
        dspr = check_max(dspr, fabs(z->x[0] - w[4]) + fabs(z->y[0] - w[5]) + fabs(z->x[22] - w[6]) + fabs(z->y[22] - w[7]));
        /* traces: mass 1 on the circle r1 about pivot 1, mass 2 on r2 about pivot 2, ending at the mass */
        for (int s = 0; s < 2; s++) {
            const struct seg *g = &FR.seg[f][2][s];
            trace_ok &= g->n >= 1 && (FR.T[f] - t0 < 1.5 || g->n >= (int)(1.5 / dt) / 2);
            for (int j = 0; j < g->n; j++) {
                dtr = check_max(dtr, fabs(dist(0, s ? p[MM] : 0, g->x[j], g->y[j]) - (s ? p[R2] : p[R1])));
            }
            dtr = check_max(dtr, fabs(g->x[g->n - 1] - w[4 + 2 * s]) + fabs(g->y[g->n - 1] - w[5 + 2 * s]));
        }
        /* pivots and masses, named */
        for (int j = 0; j < 2; j++) {
            const struct seg *pv = &FR.seg[f][3][0], *bb = &FR.seg[f][4][0];
            dpts = check_max(dpts, fabs(pv->x[j] - w[2 * j]) + fabs(pv->y[j] - w[2 * j + 1]));
            dpts = check_max(dpts, fabs(bb->x[j] - w[4 + 2 * j]) + fabs(bb->y[j] - w[5 + 2 * j]));
            names_ok &= strcmp(pv->name[j], j ? "pivot2" : "pivot1") == 0 && strcmp(bb->name[j], j ? "m2" : "m1") == 0;
        }
    }
    check_true(shape_ok && checked == 25, "every frame (%d of 25): a row of /trajectory, 5 blocks: 2 rods, 1 spring of "
               "23 points (2 coils + 3, 10 coils), 2 traces, 2 pivots, 2 masses", checked);
    /* the nearest row is at most half a row's spacing dt away, plus the rounding of t (1e-12 at t <= 20) */
    check_le(dtime, 0.5 * dt + 1e-12, "frame times evenly spaced over t = %g .. %g to half a row (the nearest row)", t0, t1);
    check_le(drod, TOL, "frames: the rods join pivot1-m1 and pivot2-m2, of lengths r1 and r2 [m]");
    check_le(dspr, TOL, "frames: the spring runs from m1 to m2, end to end the spring length l [m]");
    check_le(dtr, TOL, "frames: each trace lies on its mass's circle (r1 about pivot 1, r2 about pivot 2) and ends at it");
    check_true(trace_ok, "frames: a trace 1.5 s long holds the rows of the last 1.5 s (at least half of them)");
    check_le(dpts, TOL, "frames: the pivots and masses at the header's positions");
    check_true(names_ok, "frames: the points named pivot1, pivot2, m1, m2");

    /* fewer rows in the window than frames asked: every row once */
    struct cl_draw_opts o = {.from = 2.0, .to = 2.05, .frames = 50, .trace = 0.0, .still = 0};
    char *data = NULL, *vars = NULL;
    size_t dl2 = 0, vl = 0;
    FILE *dd = open_memstream(&data, &dl2), *vv = open_memstream(&vars, &vl);
    enum cl_status st = cl_frames_write(&df, &o, dd, vv, &sum, &e);
    fclose(dd);
    fclose(vv);
    parse_frames(data, vars, &FR);
    check_true(st == CL_OK && sum.frames == 6 && FR.n == 6 && FR.b_trace == -1 && fabs(sum.from - 2.0) < 1e-9 &&
               fabs(sum.to - 2.05) < 1e-9, "window t = 2 .. 2.05 (6 rows), 50 frames asked: %d frames of t = %g .. %g, "
               "no trace block (trace 0)", sum.frames, sum.from, sum.to);
    free(data);
    free(vars);
    o = (struct cl_draw_opts){30.0, NAN, 10, 0.0, 0};
    dd = open_memstream(&data, &dl2);
    vv = open_memstream(&vars, &vl);
    st = cl_frames_write(&df, &o, dd, vv, &sum, &e);
    fclose(dd);
    fclose(vv);
    check_true(st == CL_ERR_USAGE && strstr(e.msg, "not inside"), "a window outside the trajectory: %s", e.msg);
    free(data);
    free(vars);
    cl_frames_close(&df);
}

/* ---- pendulum (src/system/pendulum.c header): pivot (0, 0), x = r sin phi, y = -r cos phi ---- */

static void test_pendulum(const char *dir)
{
    const char *text = "system = pendulum\n[initial]\nphi = 2.3\n[time]\nend = 10\nsamples = 1001\n";
    const char *sets[] = {"parameters.r=0.77"};
    struct cl_scene *sc = malloc(sizeof *sc);
    struct cl_run_result r;
    char h5[600];
    if (!sc || scene_run(dir, "pd", text, sets, 1, sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "pendulum run");
        free(sc);
        return;
    }
    cl_scene_free(sc);
    free(sc);
    struct cl_draw_file df;
    struct cl_error e = {CL_OK, ""};
    if (!check_true(cl_frames_open(h5, &df, &e) == CL_OK, "cl_frames_open %s: %s", h5, e.msg)) {
        return;
    }
    const struct cl_drawing *d = df.dr;
    double rr = df.sc->param[1], dpos = 0, drod = 0;
    check_true(d->npoints == 2 && d->kinds[0] == CL_DRAW_PIVOT && d->kinds[1] == CL_DRAW_BOB && d->nlinks == 1 &&
               d->links[0].a == 0 && d->links[0].b == 1 && d->links[0].kind == CL_DRAW_ROD && rr == 0.77,
               "pendulum: a pivot, a mass, the rod between them; r = %g (the run's)", rr);
    for (long k = 0; k < df.nrows; k++) {
        double y[CL_MAX_DIM], xy[4];
        state_of(&df, k, y);
        if (cl_draw_points(df.sc->sys, df.sc->param, df.rows[k * df.ncol], y, xy) != 0) {
            dpos = NAN;
            break;
        }
        dpos = check_max(dpos, fabs(xy[0]) + fabs(xy[1]) + fabs(xy[2] - rr * sin(y[0])) + fabs(xy[3] + rr * cos(y[0])));
        drod = check_max(drod, fabs(dist(xy[0], xy[1], xy[2], xy[3]) - rr));
    }
    check_le(dpos, TOL, "pendulum: pivot (0, 0), the mass at (r sin phi, -r cos phi) in all %ld rows", df.nrows);
    check_le(drod, TOL, "pendulum: |m - pivot| = r = 0.77 m in every row");
    cl_frames_close(&df);
}

/* ---- scene-defined systems ---- */

static int find_point(const struct cl_drawing *d, const char *name)
{
    for (int i = 0; i < d->npoints; i++) {
        if (strcmp(d->names[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

static int run_file(const char *path, const char *const *sets, int n, const char *h5)
{
    struct cl_scene *sc = malloc(sizeof *sc);
    struct cl_run_result r;
    struct cl_error e = {CL_OK, ""};
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .threads = 1};
    int ok = sc && cl_scene_load(sc, path, sets, n, &e) == CL_OK;
    if (ok) {
        ok = cl_run_scene(sc, &o, &r, &e) == CL_OK;
        cl_scene_free(sc);
    }
    free(sc);
    check_true(ok, "run %s: %s", path, ok ? "ok" : e.msg);
    return ok ? 0 : -1;
}

static void test_double_pendulum(const char *src, const char *dir)
{
    char scene[1024], h5[1024];
    snprintf(scene, sizeof scene, "%s/data/scenes/double_pendulum.ini", src);
    snprintf(h5, sizeof h5, "%s/dp.h5", dir);
    const char *sets[] = {"time.end=5", "time.samples=501", "parameters.l1=1.2", "parameters.l2=0.7"};
    if (run_file(scene, sets, 4, h5) != 0) {
        return;
    }
    struct cl_draw_file df;
    struct cl_error e = {CL_OK, ""};
    if (!check_true(cl_frames_open(h5, &df, &e) == CL_OK, "cl_frames_open %s: %s", h5, e.msg)) {
        return;
    }
    const struct cl_drawing *d = df.dr;
    int pv = find_point(d, "pivot"), b1 = find_point(d, "bob1"), b2 = find_point(d, "bob2");
    check_true(d->npoints == 3 && pv >= 0 && b1 >= 0 && b2 >= 0 && d->kinds[pv] == CL_DRAW_PIVOT &&
               d->kinds[b1] == CL_DRAW_BOB && d->kinds[b2] == CL_DRAW_BOB && strcmp(d->unit, "m") == 0,
               "double_pendulum.ini: the masses bob1, bob2 ([mass.NAME]) and the pivot of [draw] (a pivot: "
               "constant), unit m");
    int rods = 0;
    for (int l = 0; l < d->nlinks; l++) {
        int a = d->links[l].a, b = d->links[l].b;
        rods += d->links[l].kind == CL_DRAW_ROD && ((a == pv && b == b1) || (a == b1 && b == b2));
    }
    check_true(d->nlinks == 2 && rods == 2, "double_pendulum.ini: rods pivot-bob1 and bob1-bob2");
    double l1 = df.sc->param[2], l2 = df.sc->param[3], d1 = 0, d2 = 0, d0 = 0;
    check_true(l1 == 1.2 && l2 == 0.7, "double_pendulum.ini re-created with the run's l1 = %g, l2 = %g", l1, l2);
    for (long k = 0; k < df.nrows; k++) {
        double y[CL_MAX_DIM], xy[2 * CL_DRAW_MAX];
        state_of(&df, k, y);
        if (cl_draw_points(df.sc->sys, df.sc->param, df.rows[k * df.ncol], y, xy) != 0) {
            d1 = NAN;
            break;
        }
        d0 = check_max(d0, hypot(xy[2 * pv], xy[2 * pv + 1]));
        d1 = check_max(d1, fabs(dist(xy[2 * pv], xy[2 * pv + 1], xy[2 * b1], xy[2 * b1 + 1]) - l1));
        d2 = check_max(d2, fabs(dist(xy[2 * b1], xy[2 * b1 + 1], xy[2 * b2], xy[2 * b2 + 1]) - l2));
    }
    check_le(d0, 0.0, "double_pendulum.ini: the pivot stays at (0, 0)");
    check_le(d1, TOL, "double_pendulum.ini: |bob1 - pivot| = l1 = 1.2 m in all %ld rows", df.nrows);
    check_le(d2, TOL, "double_pendulum.ini: |bob2 - bob1| = l2 = 0.7 m in all %ld rows", df.nrows);
    struct cl_draw_summary sum;
    write_frames(&df, 40, 0.5, &FR, &sum);
    double dr = 0;
    int shape = FR.n == 40 && FR.b_rods == 0 && FR.b_springs == -1 && FR.b_trace == 1 && FR.b_pivots == 2 &&
                FR.b_bobs == 3;
    for (int f = 0; shape && f < FR.n; f++) {
        shape &= FR.nblk[f] == 4 && FR.nseg[f][0] == 2;
        for (int s = 0; shape && s < 2; s++) {
            const struct seg *g = &FR.seg[f][0][s];
            dr = check_max(dr, fabs(dist(g->x[0], g->y[0], g->x[1], g->y[1]) - (s ? l2 : l1)));
        }
    }
    check_true(shape, "double_pendulum.ini frames: 40, blocks rods, traces, pivots, masses (no springs)");
    check_le(dr, TOL, "double_pendulum.ini frames: the drawn rods are l1 and l2 long");
    cl_frames_close(&df);
}

static void test_lagrangian_spring(const char *src, const char *dir)
{
    char scene[1024], h5[1024];
    snprintf(scene, sizeof scene, "%s/data/scenes/lagrangian_spring_pendulum.ini", src);
    snprintf(h5, sizeof h5, "%s/lsp.h5", dir);
    const char *sets[] = {"time.end=5", "parameters.r1=1.3", "parameters.M=2.9"};
    if (run_file(scene, sets, 3, h5) != 0) {
        return;
    }
    struct cl_draw_file df;
    struct cl_error e = {CL_OK, ""};
    if (!check_true(cl_frames_open(h5, &df, &e) == CL_OK, "cl_frames_open %s: %s", h5, e.msg)) {
        return;
    }
    const struct cl_system *bi = cl_registry_system("spring_pendulum");
    const struct cl_drawing *d = df.dr, *db = bi->drawing;
    int same = d->npoints == db->npoints && d->nlinks == db->nlinks;
    for (int i = 0; same && i < d->npoints; i++) {
        same &= strcmp(d->names[i], db->names[i]) == 0 && d->kinds[i] == db->kinds[i];
    }
    for (int l = 0; same && l < d->nlinks; l++) {
        same &= d->links[l].a == db->links[l].a && d->links[l].b == db->links[l].b && d->links[l].kind == db->links[l].kind;
    }
    check_true(same, "lagrangian_spring_pendulum.ini [draw]: the built-in's points (pivot1, pivot2 as pivots: "
               "constant), rods and spring");
    /* the scene's parameters are k m1 m2 r1 r2 l0 M, the built-in's order */
    double dmax = 0;
    for (long k = 0; k < df.nrows; k++) {
        double y[CL_MAX_DIM], a[8], b[8];
        state_of(&df, k, y);
        if (cl_draw_points(df.sc->sys, df.sc->param, df.rows[k * df.ncol], y, a) != 0 ||
            cl_draw_points(bi, df.sc->param, df.rows[k * df.ncol], y, b) != 0) {
            dmax = NAN;
            break;
        }
        for (int i = 0; i < 8; i++) {
            dmax = check_max(dmax, fabs(a[i] - b[i]));
        }
    }
    /* the same formulas evaluated in another order: an ulp or so of the 1-3 m positions (0 measured) */
    check_le(dmax, 1e-15, "lagrangian_spring_pendulum.ini [draw] positions = the built-in's in all %ld rows (r1 = 1.3, "
             "M = 2.9)", df.nrows);
    cl_frames_close(&df);
}

/* ---- files that cannot be drawn ---- */

static void refused(const char *dir, const char *name, const char *text, const char *const *sets, int n,
                    const char *want)
{
    struct cl_scene *sc = malloc(sizeof *sc);
    struct cl_run_result r;
    char h5[600];
    if (!sc || scene_run(dir, name, text, sets, n, sc, &r, 1, h5, sizeof h5) != 0) {
        check_true(0, "%s run", name);
        free(sc);
        return;
    }
    cl_scene_free(sc);
    free(sc);
    struct cl_draw_file df;
    struct cl_error e = {CL_OK, ""};
    enum cl_status st = cl_frames_open(h5, &df, &e);
    check_true(st == CL_ERR_USAGE && cl_status_exit_code(st) == 2 && strstr(e.msg, want) && strstr(e.msg, h5) &&
               !df.sc && !df.rows, "%s: refused (exit 2) naming the file: %s", name, e.msg);
    cl_frames_close(&df);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_draw SOURCE_DIR\n");
        return 2;
    }
    char dir[] = "/tmp/test_draw.XXXXXX", cache[64];
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    snprintf(cache, sizeof cache, "%s/cache", dir);
    setenv("XDG_CACHE_HOME", cache, 1); /* systems written in a scene compile here, not into the user's cache */
    test_spring_pendulum(dir);
    test_pendulum(dir);
    test_double_pendulum(argv[1], dir);
    test_lagrangian_spring(argv[1], dir);
    const char *sweep[] = {"initial.gamma=[1, 2]"};
    refused(dir, "section", "[initial]\ngamma = 1.82\n[time]\nend = 50\n[section]\nsurface = gamma = 0\n", NULL, 0,
            "no /trajectory to draw");
    refused(dir, "ivp", "system = thesis_ivp\n[time]\nend = 1\n", NULL, 0, "system thesis_ivp has no drawing");
    refused(dir, "sweep", "[time]\nend = 1\n", sweep, 1, "a sweep of initial.gamma");
    refused(dir, "lorenz", "system = ode\n[equations]\nx = 10*(y - x)\ny = x*(28 - z) - y\nz = x*y - 8/3*z\n"
            "[initial]\nx = 1\ny = 1\nz = 1\n[time]\nend = 1\n", NULL, 0, "system ode has no drawing");
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) {
        printf("note: could not remove %s\n", dir);
    }
    return check_summary();
}
