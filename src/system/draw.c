/* draw.c - drawing a mechanical system in the plane: the positions of its drawn points
 * (struct cl_drawing: a built-in system's static table, or a scene's [draw] and [mass.NAME]
 * sections), and a result file's frames as data for scripts/gnuplot/animate.gp (the GIF of `chaoslab
 * animate`) and scripts/gnuplot/geometry.gp (the still of `chaoslab plot`).
 *
 * The file is drawn from what it stores: the scene text and the resolved configuration (root
 * attributes scene_text and config) re-create the system with the run's parameter values, and
 * the frames are rows of /trajectory, picked evenly in time (the rows nearest to the frame times,
 * not interpolated). Nothing is added to the run: a scene computes and writes only what it asks. */
#include "system/system.h"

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

/* The bobs' colours, in order (gnuplot's rgb integers). */
static const int bob_rgb[] = {0xd62728, 0x1f77b4, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x17becf};

int cl_draw_points(const struct cl_system *sys, const double *p, double t, const double *y, double *xy)
{
    const struct cl_drawing *d = sys->drawing;
    if (d->points(t, y, p, xy, sys->ctx) != 0) {
        return -1;
    }
    for (int i = 0; i < 2 * d->npoints; i++) {
        if (!isfinite(xy[i])) {
            return -1;
        }
    }
    return 0;
}

int cl_draw_zigzag(const double a[2], const double b[2], double w, int coils, double *out)
{
    double dx = b[0] - a[0], dy = b[1] - a[1], len = hypot(dx, dy);
    double ux = len > 0 ? dx / len : 1.0, uy = len > 0 ? dy / len : 0.0; /* along, then across: (-uy, ux) */
    int n = 0;
    out[n++] = a[0];
    out[n++] = a[1];
    for (int k = 0; k <= 2 * coils; k++) {
        double s = len / 6.0 + (2.0 * len / 3.0) * k / (2.0 * coils); /* the teeth fill the middle two thirds */
        double off = k == 0 || k == 2 * coils ? 0.0 : (k % 2 ? w : -w);
        out[n++] = a[0] + s * ux - off * uy;
        out[n++] = a[1] + s * uy + off * ux;
    }
    out[n++] = b[0];
    out[n++] = b[1];
    return n / 2;
}

/* ---- the file ---- */

/* What print(file, name, out, e) writes, malloc'ed into *out (*len bytes), without its last
 * newline when text = 1. */
static enum cl_status capture(enum cl_status (*print)(const char *, const char *, FILE *, struct cl_error *),
                              const char *file, const char *name, int text, char **out, size_t *len,
                              struct cl_error *e)
{
    char *mem = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&mem, &n);
    *out = NULL;
    if (!f) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    enum cl_status st = print(file, name, f, e);
    if (fclose(f) != 0 && st == CL_OK) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if (st != CL_OK) {
        free(mem);
        return st;
    }
    if (text && n && mem[n - 1] == '\n') {
        mem[--n] = '\0';
    }
    *out = mem;
    if (len) {
        *len = n;
    }
    return CL_OK;
}

static enum cl_status print_binary(const char *file, const char *ds, FILE *out, struct cl_error *e)
{
    return cl_h5_dump(file, ds, 1, out, e);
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

void cl_draw_close(struct cl_draw_file *df)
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

enum cl_status cl_draw_open(const char *path, struct cl_draw_file *df, struct cl_error *e)
{
    char list[4096];
    char *text = NULL, *config = NULL, *spath = NULL, *cols = NULL, *bin = NULL, *sweep = NULL;
    size_t tlen = 0, blen = 0;
    struct cl_error ignore = {CL_OK, ""};
    enum cl_status st;
    memset(df, 0, sizeof *df);
    snprintf(df->path, sizeof df->path, "%s", path);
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
    if (capture(cl_h5_print_attr, path, "sweep_key", 1, &sweep, NULL, &ignore) == CL_OK) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: a sweep of %s: its /trajectory holds every member (drawing takes "
                          "one run: run the scene with --set KEY=VALUE for the member to see)", path, sweep);
        goto fail;
    }
    if ((st = capture(cl_h5_print_attr, path, "scene_text", 1, &text, &tlen, e)) != CL_OK ||
        (st = capture(cl_h5_print_attr, path, "config", 1, &config, NULL, e)) != CL_OK) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: no stored scene (root attributes scene_text and config) to re-create "
                          "the system from", path);
        goto fail;
    }
    if (capture(cl_h5_print_attr, path, "scene_path", 1, &spath, NULL, &ignore) != CL_OK) {
        spath = NULL;
    }
    char *sets[3 * CL_MAX_PARAMS + CL_MAX_DIM + CL_MAX_EFFECTS * (CL_MAX_EFFECT_PARAMS + 1)];
    int nsets = config_sets(config, sets, (int)(sizeof sets / sizeof sets[0]));
    char name[CL_PATH_MAX + 64];
    snprintf(name, sizeof name, "%.2000s (stored in %.2000s)", spath && spath[0] ? spath : "scene", path);
    if (!(df->sc = malloc(sizeof *df->sc))) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        goto fail;
    }
    if ((st = cl_scene_load_text(df->sc, name, text, tlen, (const char *const *)sets, nsets, e)) != CL_OK) {
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "%s", e->msg);
        free(df->sc);
        df->sc = NULL;
        st = cl_error_set(e, st, "%.300s: cannot re-create the system from the stored scene: %.700s", path, msg);
        goto fail;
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
        goto fail;
    }
    if ((st = capture(cl_h5_print_columns, path, "/trajectory", 1, &cols, NULL, e)) != CL_OK ||
        (st = capture(print_binary, path, "/trajectory", 0, &bin, &blen, e)) != CL_OK) {
        goto fail;
    }
    /* the columns: t first, then the state among them, found by name */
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
            goto fail;
        }
    }
    if (nw == 0 || blen % (sizeof(double) * (size_t)nw) != 0) {
        st = cl_error_set(e, CL_ERR_IO, "%s: /trajectory: unexpected size (%zu bytes for %d columns)", path, blen, nw);
        goto fail;
    }
    df->nrows = (long)(blen / (sizeof(double) * (size_t)nw));
    if (df->nrows < 1) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: /trajectory has no rows", path);
        goto fail;
    }
    if (!(df->rows = malloc(blen))) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        goto fail;
    }
    memcpy(df->rows, bin, blen);
    for (long r = 0; r < df->nrows; r++) { /* the frames are picked in time: t finite, never decreasing */
        double t = df->rows[r * nw];
        if (!isfinite(t) || (r > 0 && t < df->rows[(r - 1) * nw])) {
            st = cl_error_set(e, CL_ERR_IO, "%s: /trajectory: the time of row %ld (%g) is not finite or decreases",
                              path, r + 1, t);
            goto fail;
        }
    }
    st = CL_OK;
    goto done;
fail:
    cl_draw_close(df);
done:
    free(text);
    free(config);
    free(spath);
    free(cols);
    free(bin);
    free(sweep);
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

void cl_draw_gp_quote(FILE *f, const char *s, int lines)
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
 * string); the names are identifiers (system_user.c), anything else is written as _. */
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

enum cl_status cl_draw_write(const struct cl_draw_file *df, const struct cl_draw_opts *o, FILE *data, FILE *vars,
                             struct cl_draw_summary *sum, struct cl_error *e)
{
    const struct cl_system *sys = df->sc->sys;
    const struct cl_drawing *d = df->dr;
    const double *p = df->sc->param;
    int np = d->npoints, nc = df->ncol;
    double t_first = df->rows[0], t_last = df->rows[(df->nrows - 1) * nc];
    double from = isnan(o->from) ? t_first : o->from, to = isnan(o->to) ? t_last : o->to;
    if (!(from <= to) || from > t_last || to < t_first) {
        return cl_error_set(e, CL_ERR_USAGE, "%s: the window t = %g .. %g is not inside /trajectory's t = %g .. %g",
                            df->path, from, to, t_first, t_last);
    }
    long i0 = 0, i1 = df->nrows - 1;
    while (i0 < i1 && df->rows[i0 * nc] < from) {
        i0++;
    }
    while (i1 > i0 && df->rows[i1 * nc] > to) {
        i1--;
    }
    /* the working rows: the window, thinned evenly to DRAW_ROWS_MAX, its last row kept */
    long nwin = i1 - i0 + 1, stride = (nwin + DRAW_ROWS_MAX - 1) / DRAW_ROWS_MAX, m = (nwin - 1) / stride + 1;
    long last_extra = (i0 + (m - 1) * stride != i1);
    m += last_extra;
    long *row = malloc((size_t)m * sizeof *row);
    double *xy = malloc((size_t)m * 2 * (size_t)np * sizeof *xy);
    enum cl_status st = CL_OK;
    if (!row || !xy) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        goto done;
    }
    double ext[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (long k = 0; k < m; k++) {
        double y[CL_MAX_DIM];
        row[k] = k == m - 1 ? i1 : i0 + k * stride;
        row_state(df, row[k], y);
        if (cl_draw_points(sys, p, df->rows[row[k] * nc], y, &xy[k * 2 * np]) != 0) {
            st = cl_error_set(e, CL_ERR_SCENE, "%s: the drawing of system %s cannot be evaluated at t = %g (a position "
                              "is not finite)", df->path, sys->name, df->rows[row[k] * nc]);
            goto done;
        }
        for (int i = 0; i < np; i++) {
            ext[0] = fmin(ext[0], xy[k * 2 * np + 2 * i]);
            ext[1] = fmax(ext[1], xy[k * 2 * np + 2 * i]);
            ext[2] = fmin(ext[2], xy[k * 2 * np + 2 * i + 1]);
            ext[3] = fmax(ext[3], xy[k * 2 * np + 2 * i + 1]);
        }
    }
    /* a square view around everything drawn, 8 % margin (a point alone: a unit square) */
    double cx = 0.5 * (ext[0] + ext[1]), cy = 0.5 * (ext[2] + ext[3]);
    double span = fmax(ext[1] - ext[0], ext[3] - ext[2]);
    span = span > 0 ? 1.16 * span : 1.0;
    int frames = o->still ? 1 : (o->frames < (int)m ? o->frames : (int)m);
    double trace = o->still ? to - from : o->trace;
    int nrods = 0, nsprings = 0, npivots = 0, nbobs = 0;
    for (int l = 0; l < d->nlinks; l++) {
        nrods += d->links[l].kind == CL_DRAW_ROD;
        nsprings += d->links[l].kind == CL_DRAW_SPRING;
    }
    for (int i = 0; i < np; i++) {
        npivots += d->kinds[i] == CL_DRAW_PIVOT;
        nbobs += d->kinds[i] == CL_DRAW_BOB;
    }
    /* the blocks of each frame: only the kinds the drawing has (gnuplot warns about empty ones) */
    int b_rods = -1, b_springs = -1, b_trace = -1, b_pivots = -1, b_bobs = -1, nb = 0;
    b_rods = nrods ? nb++ : -1;
    b_springs = nsprings ? nb++ : -1;
    b_trace = nbobs && trace > 0 ? nb++ : -1;
    b_pivots = npivots ? nb++ : -1;
    b_bobs = nbobs ? nb++ : -1;
    /* the file's name too only as a quoted string: in the comment, a newline in it would end the comment */
    fprintf(vars, "# frames for scripts/%s (written by chaoslab, read by the script)\nsource = ",
            o->still ? "geometry.gp" : "animate.gp");
    cl_draw_gp_quote(vars, df->path, 0);
    fputc('\n', vars);
    fprintf(vars, "nframes = %d\nnblocks = %d\nb_rods = %d\nb_springs = %d\nb_trace = %d\nb_pivots = %d\nb_bobs = %d\n",
            frames, nb, b_rods, b_springs, b_trace, b_pivots, b_bobs);
    fprintf(vars, "xmin = %.17g\nxmax = %.17g\nymin = %.17g\nymax = %.17g\n", cx - 0.5 * span, cx + 0.5 * span,
            cy - 0.5 * span, cy + 0.5 * span);
    fprintf(vars, "trace = %.17g\nsystem = ", trace);
    cl_draw_gp_quote(vars, df->label, 0);
    fprintf(vars, "\nlunit = ");
    cl_draw_gp_quote(vars, d->unit ? d->unit : "", 0);
    fprintf(vars, "\narray T[%d]\n", frames);
    long w = 0;        /* the working row of the current frame */
    double t_frame0 = 0; /* the first frame's time */
    for (int f = 0; f < frames; f++) {
        double tf = frames > 1 ? from + (to - from) * f / (frames - 1) : from;
        while (w + 1 < m && fabs(df->rows[row[w + 1] * nc] - tf) <= fabs(df->rows[row[w] * nc] - tf)) {
            w++;
        }
        double t = df->rows[row[w] * nc];
        const double *q = &xy[w * 2 * np];
        fprintf(vars, "T[%d] = %.17g\n", f + 1, t);
        fprintf(data, "$F%d << EOD\n", f);
        t_frame0 = f == 0 ? t : t_frame0;
        if (b_rods >= 0 || b_springs >= 0) {
            for (int kind = CL_DRAW_ROD; kind <= CL_DRAW_SPRING; kind++) {
                if ((kind == CL_DRAW_ROD ? b_rods : b_springs) < 0) {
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
                        nz = cl_draw_zigzag(&q[2 * L->a], &q[2 * L->b], DRAW_SPRING_WIDTH * span, DRAW_COILS, z);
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
        if (b_trace >= 0) {
            long k0 = w, k1 = o->still ? m - 1 : w; /* a still: the whole path, before and after it */
            while (k0 > 0 && df->rows[row[k0 - 1] * nc] >= t - trace) {
                k0--;
            }
            long step = (k1 - k0) / (o->still ? DRAW_PATH_MAX : DRAW_TRACE_MAX) + 1;
            for (int i = 0, b = 0; i < np; i++) {
                if (d->kinds[i] != CL_DRAW_BOB) {
                    continue;
                }
                int c = bob_rgb[b++ % (int)(sizeof bob_rgb / sizeof bob_rgb[0])];
                for (long k = k1 - ((k1 - k0) / step) * step; k <= k1; k += step) {
                    double age = trace > 0 ? (t - df->rows[row[k] * nc]) / trace : 0.0;
                    int rgb = o->still ? fade(c, 0.3) : fade(c, 0.15 + 0.85 * (1.0 - age));
                    fprintf(data, "%.17g %.17g %d\n", xy[k * 2 * np + 2 * i], xy[k * 2 * np + 2 * i + 1], rgb);
                }
                fputc('\n', data);
            }
            fputs("\n\n", data);
        }
        for (int kind = CL_DRAW_PIVOT; kind <= CL_DRAW_BOB; kind++) {
            if ((kind == CL_DRAW_PIVOT ? b_pivots : b_bobs) < 0) {
                continue;
            }
            for (int i = 0, b = 0; i < np; i++) {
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
        fputs("EOD\n", data);
        if (o->still) { /* the parameters and the state drawn, beside the picture */
            char buf[4096], u[64];
            struct info in = {df->sc, buf, sizeof buf, 0};
            buf[0] = '\0';
            cl_system_keys(sys, info_key, &in);
            fprintf(vars, "params = ");
            cl_draw_gp_quote(vars, buf, 1);
            in.n = 0;
            buf[0] = '\0';
            double y[CL_MAX_DIM];
            row_state(df, row[w], y);
            for (int i = 0; i < sys->dim && in.n < sizeof buf; i++) {
                in.n += (size_t)snprintf(buf + in.n, sizeof buf - in.n, "%s = %.6g%s\n", sys->state_names[i], y[i],
                                         unit_suffix(sys->state_units[i], u, sizeof u));
            }
            fprintf(vars, "\nstate = ");
            cl_draw_gp_quote(vars, buf, 1);
            fputc('\n', vars);
        }
    }
    if (ferror(data) || ferror(vars)) {
        st = cl_error_set(e, CL_ERR_IO, "%s: writing the frames failed", df->path);
        goto done;
    }
    if (sum) {
        sum->frames = frames;
        sum->from = t_frame0;
        sum->to = df->rows[row[w] * nc];
        sum->trace = trace;
        memcpy(sum->extent, ext, sizeof ext);
    }
done:
    free(row);
    free(xy);
    return st;
}
