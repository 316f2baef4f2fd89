/* frames.c - a result file drawn as frames: the data scripts/animate.gp (the GIF of `chaoslab
 * animate`) and scripts/geometry.gp (the still of `chaoslab plot`) read. The geometry of a
 * drawing (its points, a spring's zigzag) is system/draw.c's.
 *
 * The file is drawn from what it stores: the scene text and the resolved configuration (root
 * attributes scene_text and config) re-create the system with the run's parameter values, and
 * the frames are rows of /trajectory, picked evenly in time (the rows nearest to the frame times,
 * not interpolated). Nothing is added to the run: a scene computes and writes only what it asks. */
#include "chaoslab.h"
#include "system/draw.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Rows of /trajectory whose positions are evaluated at most (a longer window is thinned evenly),
 * and points of one trace at most: the GIF is 480 pixels wide, more would not show. */
#define DRAW_ROWS_MAX 20000
#define DRAW_TRACE_MAX 400
#define DRAW_PATH_MAX 5000     /* points of a bob's path over the window in a still at most */
#define DRAW_COILS 10          /* a spring's zigzag: 2 DRAW_COILS - 1 teeth */
#define DRAW_SPRING_WIDTH 0.02 /* its half-width, as a fraction of the drawing's extent */
/* A trace fades in this many steps of colour (1, 1 - 1/N, ...): a GIF frame holds 256 colours, and a trace
 * of DRAW_TRACE_MAX colours of its own each would fill them, every further colour (a bob's own) drawn in the
 * nearest one left */
#define DRAW_FADE_LEVELS 16

/* The bobs' colours, in order (gnuplot's rgb integers). */
static const int bob_rgb[] = {0xd62728, 0x1f77b4, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x17becf};

/* ---- the file ---- */

/* The rows of /trajectory as raw doubles, malloc'ed into *out (*len bytes). */
static enum cl_status read_rows(const char *file, char **out, size_t *len, struct cl_error *e)
{
    FILE *f = open_memstream(out, len);
    *out = NULL;
    if (!f) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    enum cl_status st = cl_h5_dump(file, "/trajectory", 1, f, e);
    if (fclose(f) != 0 && st == CL_OK) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if (st != CL_OK) {
        free(*out);
        *out = NULL;
    }
    return st;
}

/* The --set overrides that give the re-created scene the run's values: the system's keys
 * (parameters.*, initial.*, effects.*) and time.start, time.end (required, perhaps given by --set)
 * of the resolved configuration, without their unit comments. */
static int config_sets(char *config, char **sets, int max)
{
    int n = 0;
    for (char *save = NULL, *l = strtok_r(config, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
        if (strncmp(l, "parameters.", 11) != 0 && strncmp(l, "initial.", 8) != 0 && strncmp(l, "effects.", 8) != 0 &&
            strncmp(l, "time.start = ", 13) != 0 && strncmp(l, "time.end = ", 11) != 0) {
            continue;
        }
        char *eq = strstr(l, " = "), *unit = strstr(l, "  # ");
        if (!eq || n >= max) {
            continue;
        }
        if (unit) {
            *unit = '\0';
        }
        *eq = '='; /* "KEY = VALUE" -> "KEY=VALUE" */
        memmove(eq + 1, eq + 3, strlen(eq + 3) + 1);
        sets[n++] = l;
    }
    return n;
}

void cl_frames_close(struct cl_draw_file *df)
{
    if (df->sc) {
        cl_scene_free(df->sc);
        free(df->sc);
    }
    free(df->rows);
    df->sc = NULL;
    df->rows = NULL;
    df->dr = NULL;
}

/* CL_OK when path holds a /trajectory of one run (not a sweep), else the exit-2 error saying so. */
static enum cl_status check_drawable(const char *path, struct cl_error *e)
{
    char list[4096], *sweep = NULL;
    struct cl_error ignore = {CL_OK, ""};
    enum cl_status st;
    if ((st = cl_h5_list(path, list, sizeof list, e)) != CL_OK) {
        return st;
    }
    int has = 0;
    for (char *l = list; *l;) { /* one name per line; the lines joined by spaces for the message */
        size_t n = strcspn(l, "\n");
        has |= n == 11 && strncmp(l, "/trajectory", 11) == 0;
        l += n;
        if (*l) {
            *l++ = ' ';
        }
    }
    if (!has) {
        size_t n = strlen(list);
        while (n && list[n - 1] == ' ') {
            list[--n] = '\0';
        }
        return cl_error_set(e, CL_ERR_USAGE, "%s: no /trajectory to draw (the file has: %s; run the scene with "
                            "output.trajectory = on)", path, list[0] ? list : "no datasets");
    }
    if (cl_h5_attr_get_text(path, "sweep_key", &sweep, &ignore) == CL_OK) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: a sweep of %s: its /trajectory holds every member (drawing takes "
                          "one run: run the scene with --set KEY=VALUE for the member to see)", path, sweep);
    }
    free(sweep);
    return st;
}

/* The system re-created from the stored scene into df->sc, its label and drawing. */
static enum cl_status recreate(const char *path, struct cl_draw_file *df, struct cl_error *e)
{
    char *text = NULL, *config = NULL, *spath = NULL;
    struct cl_error ignore = {CL_OK, ""};
    enum cl_status st;
    if ((st = cl_h5_attr_get_text(path, "scene_text", &text, e)) != CL_OK ||
        (st = cl_h5_attr_get_text(path, "config", &config, e)) != CL_OK) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: no stored scene (root attributes scene_text and config) to re-create "
                          "the system from", path);
        goto done;
    }
    if (cl_h5_attr_get_text(path, "scene_path", &spath, &ignore) != CL_OK) {
        spath = NULL;
    }
    char *sets[3 * CL_MAX_PARAMS + CL_MAX_DIM + CL_MAX_EFFECTS * (CL_MAX_EFFECT_PARAMS + 1)];
    int nsets = config_sets(config, sets, (int)(sizeof sets / sizeof sets[0]));
    char name[CL_PATH_MAX + 64];
    snprintf(name, sizeof name, "%.2000s (stored in %.2000s)", spath && spath[0] ? spath : "scene", path);
    if (!(df->sc = malloc(sizeof *df->sc))) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        goto done;
    }
    if ((st = cl_scene_load_text(df->sc, name, text, strlen(text), (const char *const *)sets, nsets, e)) != CL_OK) {
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "%s", e->msg);
        free(df->sc);
        df->sc = NULL;
        st = cl_error_set(e, st, "%.300s: cannot re-create the system from the stored scene: %.700s", path, msg);
        goto done;
    }
    const struct cl_system *sys = df->sc->sys;
    const char *base = spath ? strrchr(spath, '/') : NULL;
    base = base ? base + 1 : spath;
    snprintf(df->label, sizeof df->label, "%s%s%.200s", sys->name, sys->equations && base && base[0] ? ": " : "",
             sys->equations && base ? base : "");
    if (!(df->dr = sys->drawing)) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: system %s has no drawing (drawn are spring_pendulum, pendulum, and a "
                          "system written in the scene with [mass.NAME] or [draw] sections; see `chaoslab animate "
                          "--help`)", path, sys->name);
    }
done:
    free(text);
    free(config);
    free(spath);
    return st;
}

/* /trajectory into df: its columns (t first, then the state among them, found by name) and rows. */
static enum cl_status load_trajectory(const char *path, struct cl_draw_file *df, struct cl_error *e)
{
    const struct cl_system *sys = df->sc->sys;
    char *cols = NULL, *bin = NULL;
    size_t blen = 0;
    enum cl_status st;
    if ((st = cl_h5_columns(path, "/trajectory", &cols, e)) != CL_OK || (st = read_rows(path, &bin, &blen, e)) != CL_OK) {
        goto done;
    }
    char *w[256];
    int nw = 0;
    for (char *save = NULL, *t = strtok_r(cols, " ", &save); t && nw < 256; t = strtok_r(NULL, " ", &save)) {
        w[nw++] = t;
    }
    df->ncol = nw;
    for (int i = 0; i < sys->dim; i++) {
        df->ycol[i] = -1;
        for (int j = 1; j < nw; j++) {
            if (strcmp(w[j], sys->state_names[i]) == 0) {
                df->ycol[i] = j;
            }
        }
        if (df->ycol[i] < 0) {
            st = cl_error_set(e, CL_ERR_USAGE, "%s: /trajectory has no column %s (the state of system %s)", path,
                              sys->state_names[i], sys->name);
            goto done;
        }
    }
    if (nw == 0 || blen % (sizeof(double) * (size_t)nw) != 0) {
        st = cl_error_set(e, CL_ERR_IO, "%s: /trajectory: unexpected size (%zu bytes for %d columns)", path, blen, nw);
        goto done;
    }
    df->nrows = (long)(blen / (sizeof(double) * (size_t)nw));
    if (df->nrows < 1) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: /trajectory has no rows", path);
        goto done;
    }
    if (!(df->rows = malloc(blen))) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        goto done;
    }
    memcpy(df->rows, bin, blen);
    for (long r = 0; r < df->nrows; r++) { /* the frames are picked in time: t finite, never decreasing */
        double t = df->rows[r * nw];
        if (!isfinite(t) || (r > 0 && t < df->rows[(r - 1) * nw])) {
            st = cl_error_set(e, CL_ERR_IO, "%s: /trajectory: the time of row %ld (%g) is not finite or decreases",
                              path, r + 1, t);
            goto done;
        }
    }
done:
    free(cols);
    free(bin);
    return st;
}

enum cl_status cl_frames_open(const char *path, struct cl_draw_file *df, struct cl_error *e)
{
    memset(df, 0, sizeof *df);
    snprintf(df->path, sizeof df->path, "%s", path);
    enum cl_status st = check_drawable(path, e);
    if (st == CL_OK) {
        st = recreate(path, df, e);
    }
    if (st == CL_OK) {
        st = load_trajectory(path, df, e);
    }
    if (st != CL_OK) {
        cl_frames_close(df);
    }
    return st;
}

/* ---- the frames ---- */

/* The state of row r of df into y. */
static void row_state(const struct cl_draw_file *df, long r, double *y)
{
    for (int i = 0; i < df->sc->sys->dim; i++) {
        y[i] = df->rows[r * df->ncol + df->ycol[i]];
    }
}

/* c blended with white: a = 1 is c, a = 0 white. */
static int fade(int c, double a)
{
    int r = (c >> 16) & 255, g = (c >> 8) & 255, b = c & 255;
    r = (int)lround(255.0 - a * (255.0 - r));
    g = (int)lround(255.0 - a * (255.0 - g));
    b = (int)lround(255.0 - a * (255.0 - b));
    return (r << 16) | (g << 8) | b;
}

void cl_frames_gp_quote(FILE *f, const char *s, int lines)
{
    const int quote = '\''; /* gnuplot's single quote: inside it, no `command` and no @macro is substituted */
    fputc(quote, f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '\n' && lines) {
            fputs("' . \"\\n\" . '", f); /* the newline is a constant of this writer, outside the text */
        } else if (c < 0x20 || c == 0x7f) {
            fputc(' ', f);
        } else if (c == '\'') {
            fputs("''", f);
        } else {
            fputc(c, f);
        }
    }
    fputc(quote, f);
}

/* A drawn point's name as a word of the frames' datablock, in double quotes (gnuplot's data
 * string); the names are identifiers (system/user/), anything else is written as _. */
static void data_name(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        fputc(isalnum((unsigned char)*s) || *s == '_' ? *s : '_', f);
    }
    fputc('"', f);
}

static const char *unit_suffix(const char *unit, char *buf, size_t len)
{
    snprintf(buf, len, "%s%s", unit && unit[0] && strcmp(unit, "1") != 0 ? " " : "",
             unit && strcmp(unit, "1") != 0 ? unit : "");
    return buf;
}

/* The parameter list beside the still: "k = 20 N/m" lines, the effects that are on. */
struct info {
    const struct cl_scene *sc;
    char *buf;
    size_t len, n;
};
static int info_key(const struct cl_syskey *k, void *user)
{
    struct info *in = user;
    char v[32], u[64];
    const struct cl_scene *sc = in->sc;
    const char *base = strchr(k->name, '.') + 1;
    if (in->n >= in->len) {
        return 1;
    }
    if (k->kind == CL_SK_PARAM) {
        in->n += (size_t)snprintf(in->buf + in->n, in->len - in->n, "%s = %s%s\n", base,
                                  cl_expr_format(sc->param[k->i], v, sizeof v), unit_suffix(k->unit, u, sizeof u));
    } else if (k->kind == CL_SK_EFFECT && sc->effect_on[k->i]) {
        in->n += (size_t)snprintf(in->buf + in->n, in->len - in->n, "effect %s on\n", base);
    } else if (k->kind == CL_SK_EFFECT_PARAM && sc->effect_on[k->i]) {
        in->n += (size_t)snprintf(in->buf + in->n, in->len - in->n, "  %s = %s%s\n", base,
                                  cl_expr_format(sc->effect_param[k->i][k->j], v, sizeof v),
                                  unit_suffix(k->unit, u, sizeof u));
    }
    return 0;
}


/* The working rows of a window and what is drawn from them (cl_frames_write). */
struct frames {
    const struct cl_draw_file *df;
    const struct cl_draw_opts *o;
    long m;            /* working rows: the window, thinned evenly to DRAW_ROWS_MAX, its last row kept */
    long *row;         /* their indices in df->rows (m, owned) */
    double *xy;        /* the drawn points at each: m x 2 npoints (owned) */
    double ext[4];     /* xmin, xmax, ymin, ymax of every point over the window */
    double span;       /* the square view's side [position unit] */
    int frames;        /* frames to write */
    double trace;      /* trace length [time unit] */
    int b_rods, b_springs, b_trace, b_pivots, b_bobs, nb; /* the blocks' places in a frame (-1: none), their count */
};

/* The time of working row k. */
static double frame_t(const struct frames *fr, long k)
{
    return fr->df->rows[fr->row[k] * fr->df->ncol];
}

/* The window [from, to] (NAN: the ends of /trajectory) as working rows, their points and extent. */
static enum cl_status frames_rows(struct frames *fr, double *from, double *to, struct cl_error *e)
{
    const struct cl_draw_file *df = fr->df;
    const struct cl_system *sys = df->sc->sys;
    int np = df->dr->npoints, nc = df->ncol;
    double t_first = df->rows[0], t_last = df->rows[(df->nrows - 1) * nc];
    *from = isnan(fr->o->from) ? t_first : fr->o->from;
    *to = isnan(fr->o->to) ? t_last : fr->o->to;
    if (!(*from <= *to) || *from > t_last || *to < t_first) {
        return cl_error_set(e, CL_ERR_USAGE, "%s: the window t = %g .. %g is not inside /trajectory's t = %g .. %g",
                            df->path, *from, *to, t_first, t_last);
    }
    long i0 = 0, i1 = df->nrows - 1;
    while (i0 < i1 && df->rows[i0 * nc] < *from) {
        i0++;
    }
    while (i1 > i0 && df->rows[i1 * nc] > *to) {
        i1--;
    }
    long nwin = i1 - i0 + 1, stride = (nwin + DRAW_ROWS_MAX - 1) / DRAW_ROWS_MAX, m = (nwin - 1) / stride + 1;
    long last_extra = (i0 + (m - 1) * stride != i1);
    m += last_extra;
    fr->m = m;
    fr->row = malloc((size_t)m * sizeof *fr->row);
    fr->xy = malloc((size_t)m * 2 * (size_t)np * sizeof *fr->xy);
    if (!fr->row || !fr->xy) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    double *ext = fr->ext, *xy = fr->xy;
    ext[0] = ext[2] = INFINITY;
    ext[1] = ext[3] = -INFINITY;
    for (long k = 0; k < m; k++) {
        double y[CL_MAX_DIM];
        fr->row[k] = k == m - 1 ? i1 : i0 + k * stride;
        row_state(df, fr->row[k], y);
        if (cl_draw_points(sys, df->sc->param, frame_t(fr, k), y, &xy[k * 2 * np]) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: the drawing of system %s cannot be evaluated at t = %g (a position "
                                "is not finite)", df->path, sys->name, frame_t(fr, k));
        }
        for (int i = 0; i < np; i++) {
            ext[0] = fmin(ext[0], xy[k * 2 * np + 2 * i]);
            ext[1] = fmax(ext[1], xy[k * 2 * np + 2 * i]);
            ext[2] = fmin(ext[2], xy[k * 2 * np + 2 * i + 1]);
            ext[3] = fmax(ext[3], xy[k * 2 * np + 2 * i + 1]);
        }
    }
    return CL_OK;
}

/* The frames' variables before the first frame: the source, the blocks, the view, the labels. */
static void frames_header(const struct frames *fr, FILE *vars)
{
    const struct cl_draw_file *df = fr->df;
    double cx = 0.5 * (fr->ext[0] + fr->ext[1]), cy = 0.5 * (fr->ext[2] + fr->ext[3]), span = fr->span;
    /* the file's name too only as a quoted string: in the comment, a newline in it would end the comment */
    fprintf(vars, "# frames for scripts/%s (written by chaoslab, read by the script)\nsource = ",
            fr->o->still ? "geometry.gp" : "animate.gp");
    cl_frames_gp_quote(vars, df->path, 0);
    fputc('\n', vars);
    fprintf(vars, "nframes = %d\nnblocks = %d\nb_rods = %d\nb_springs = %d\nb_trace = %d\nb_pivots = %d\nb_bobs = %d\n",
            fr->frames, fr->nb, fr->b_rods, fr->b_springs, fr->b_trace, fr->b_pivots, fr->b_bobs);
    fprintf(vars, "xmin = %.17g\nxmax = %.17g\nymin = %.17g\nymax = %.17g\n", cx - 0.5 * span, cx + 0.5 * span,
            cy - 0.5 * span, cy + 0.5 * span);
    fprintf(vars, "trace = %.17g\nsystem = ", fr->trace);
    cl_frames_gp_quote(vars, df->label, 0);
    fprintf(vars, "\nlunit = ");
    cl_frames_gp_quote(vars, df->dr->unit ? df->dr->unit : "", 0);
    fprintf(vars, "\narray T[%d]\n", fr->frames);
}

/* The rods and springs at the points q: a block of each kind the drawing has. */
static void frame_links(const struct frames *fr, const double *q, FILE *data)
{
    const struct cl_drawing *d = fr->df->dr;
    for (int kind = CL_DRAW_ROD; kind <= CL_DRAW_SPRING; kind++) {
        if ((kind == CL_DRAW_ROD ? fr->b_rods : fr->b_springs) < 0) {
            continue;
        }
        for (int l = 0; l < d->nlinks; l++) {
            const struct cl_draw_link *L = &d->links[l];
            if ((int)L->kind != kind) {
                continue;
            }
            double z[2 * (2 * DRAW_COILS + 3)];
            int nz = 2;
            if (kind == CL_DRAW_SPRING) {
                nz = cl_draw_zigzag(&q[2 * L->a], &q[2 * L->b], DRAW_SPRING_WIDTH * fr->span, DRAW_COILS, z);
            } else {
                memcpy(z, &q[2 * L->a], 2 * sizeof *z);
                memcpy(z + 2, &q[2 * L->b], 2 * sizeof *z);
            }
            for (int j = 0; j < nz; j++) {
                fprintf(data, "%.17g %.17g\n", z[2 * j], z[2 * j + 1]);
            }
            fputc('\n', data);
        }
        fputs("\n\n", data);
    }
}

/* The traces of the bobs up to working row w (time t), fading with age; a still: the whole path. */
static void frame_traces(const struct frames *fr, long w, double t, FILE *data)
{
    const struct cl_drawing *d = fr->df->dr;
    int np = d->npoints, still = fr->o->still;
    long k0 = w, k1 = still ? fr->m - 1 : w; /* a still: the whole path, before and after it */
    while (k0 > 0 && frame_t(fr, k0 - 1) >= t - fr->trace) {
        k0--;
    }
    long step = (k1 - k0) / (still ? DRAW_PATH_MAX : DRAW_TRACE_MAX) + 1;
    for (int i = 0, b = 0; i < np; i++) {
        if (d->kinds[i] != CL_DRAW_BOB) {
            continue;
        }
        int c = bob_rgb[b++ % (int)(sizeof bob_rgb / sizeof bob_rgb[0])];
        for (long k = k1 - ((k1 - k0) / step) * step; k <= k1; k += step) {
            double age = fr->trace > 0 ? (t - frame_t(fr, k)) / fr->trace : 0.0;
            double a = ceil((0.15 + 0.85 * (1.0 - age)) * DRAW_FADE_LEVELS) / DRAW_FADE_LEVELS;
            int rgb = still ? fade(c, 0.3) : fade(c, a);
            fprintf(data, "%.17g %.17g %d\n", fr->xy[k * 2 * np + 2 * i], fr->xy[k * 2 * np + 2 * i + 1], rgb);
        }
        fputc('\n', data);
    }
    fputs("\n\n", data);
}

/* The pivots and the bobs at the points q, with their colours and names. */
static void frame_points(const struct frames *fr, const double *q, FILE *data)
{
    const struct cl_drawing *d = fr->df->dr;
    for (int kind = CL_DRAW_PIVOT; kind <= CL_DRAW_BOB; kind++) {
        if ((kind == CL_DRAW_PIVOT ? fr->b_pivots : fr->b_bobs) < 0) {
            continue;
        }
        for (int i = 0, b = 0; i < d->npoints; i++) {
            if ((int)d->kinds[i] != kind) {
                b += d->kinds[i] == CL_DRAW_BOB;
                continue;
            }
            int c = kind == CL_DRAW_BOB ? bob_rgb[b++ % (int)(sizeof bob_rgb / sizeof bob_rgb[0])] : 0;
            fprintf(data, "%.17g %.17g %d ", q[2 * i], q[2 * i + 1], c);
            data_name(data, d->names[i]);
            fputc('\n', data);
        }
        fputs("\n\n", data);
    }
}

/* A still's parameters and the state drawn (working row w), beside the picture. */
static void frame_values(const struct frames *fr, long w, FILE *vars)
{
    const struct cl_system *sys = fr->df->sc->sys;
    char buf[4096], u[64];
    struct info in = {fr->df->sc, buf, sizeof buf, 0};
    buf[0] = '\0';
    cl_system_keys(sys, info_key, &in);
    fprintf(vars, "params = ");
    cl_frames_gp_quote(vars, buf, 1);
    in.n = 0;
    buf[0] = '\0';
    double y[CL_MAX_DIM];
    row_state(fr->df, fr->row[w], y);
    for (int i = 0; i < sys->dim && in.n < sizeof buf; i++) {
        in.n += (size_t)snprintf(buf + in.n, sizeof buf - in.n, "%s = %.6g%s\n", sys->state_names[i], y[i],
                                 unit_suffix(sys->state_units[i], u, sizeof u));
    }
    fprintf(vars, "\nstate = ");
    cl_frames_gp_quote(vars, buf, 1);
    fputc('\n', vars);
}

/* The view, the frame count, the trace and the blocks of each frame (only the kinds the drawing
 * has: gnuplot warns about empty ones). */
static void frames_layout(struct frames *fr, double from, double to)
{
    const struct cl_drawing *d = fr->df->dr;
    const struct cl_draw_opts *o = fr->o;
    /* a square view around everything drawn, 8 % margin (a point alone: a unit square) */
    double span = fmax(fr->ext[1] - fr->ext[0], fr->ext[3] - fr->ext[2]);
    fr->span = span > 0 ? 1.16 * span : 1.0;
    fr->frames = o->still ? 1 : (o->frames < (int)fr->m ? o->frames : (int)fr->m);
    fr->trace = o->still ? to - from : o->trace;
    int nrods = 0, nsprings = 0, npivots = 0, nbobs = 0, nb = 0;
    for (int l = 0; l < d->nlinks; l++) {
        nrods += d->links[l].kind == CL_DRAW_ROD;
        nsprings += d->links[l].kind == CL_DRAW_SPRING;
    }
    for (int i = 0; i < d->npoints; i++) {
        npivots += d->kinds[i] == CL_DRAW_PIVOT;
        nbobs += d->kinds[i] == CL_DRAW_BOB;
    }
    fr->b_rods = nrods ? nb++ : -1;
    fr->b_springs = nsprings ? nb++ : -1;
    fr->b_trace = nbobs && fr->trace > 0 ? nb++ : -1;
    fr->b_pivots = npivots ? nb++ : -1;
    fr->b_bobs = nbobs ? nb++ : -1;
    fr->nb = nb;
}

enum cl_status cl_frames_write(const struct cl_draw_file *df, const struct cl_draw_opts *o, FILE *data, FILE *vars,
                             struct cl_draw_summary *sum, struct cl_error *e)
{
    struct frames fr = {.df = df, .o = o};
    int np = df->dr->npoints;
    double from, to;
    enum cl_status st = frames_rows(&fr, &from, &to, e);
    if (st != CL_OK) {
        goto done;
    }
    frames_layout(&fr, from, to);
    frames_header(&fr, vars);
    long w = 0;          /* the working row of the current frame */
    double t_frame0 = 0; /* the first frame's time */
    for (int f = 0; f < fr.frames; f++) {
        double tf = fr.frames > 1 ? from + (to - from) * f / (fr.frames - 1) : from;
        while (w + 1 < fr.m && fabs(frame_t(&fr, w + 1) - tf) <= fabs(frame_t(&fr, w) - tf)) {
            w++;
        }
        double t = frame_t(&fr, w);
        const double *q = &fr.xy[w * 2 * np];
        fprintf(vars, "T[%d] = %.17g\n", f + 1, t);
        fprintf(data, "$F%d << EOD\n", f);
        t_frame0 = f == 0 ? t : t_frame0;
        if (fr.b_rods >= 0 || fr.b_springs >= 0) {
            frame_links(&fr, q, data);
        }
        if (fr.b_trace >= 0) {
            frame_traces(&fr, w, t, data);
        }
        frame_points(&fr, q, data);
        fputs("EOD\n", data);
        if (o->still) {
            frame_values(&fr, w, vars);
        }
    }
    if (ferror(data) || ferror(vars)) {
        st = cl_error_set(e, CL_ERR_IO, "%s: writing the frames failed", df->path);
        goto done;
    }
    if (sum) {
        sum->frames = fr.frames;
        sum->from = t_frame0;
        sum->to = frame_t(&fr, w);
        sum->trace = fr.trace;
        memcpy(sum->extent, fr.ext, sizeof fr.ext);
    }
done:
    free(fr.row);
    free(fr.xy);
    return st;
}
