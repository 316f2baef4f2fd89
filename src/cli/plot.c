/* plot.c - `chaoslab plot`: the figures that fit a result file, drawn by the gnuplot scripts
 * (gnuplot and the temporary folder plot shares with animate: gnuplot.c). */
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

/* What a figure needs besides its dataset (all bits of plot_figure.needs must hold). */
enum plot_need { /* chaoslab.h, enum cl_figure_need */
    PLOT_ONE_RUN = CL_FIG_ONE_RUN,
    PLOT_SWEEP = CL_FIG_SWEEP,
    PLOT_ENERGY = CL_FIG_ENERGY,
    PLOT_SPECTRUM = CL_FIG_SPECTRUM,
    PLOT_GRID2 = CL_FIG_GRID2,
    PLOT_NOGRID = CL_FIG_NOGRID,
    PLOT_DRAWING = CL_FIG_DRAWING,
};

/* Each bit of enum plot_need: in the table of plot --help, and in the message why no figure was made. */
static const struct {
    const char *brief, *text;
} plot_need_doc[] = {
    {"one run", "one run (not a sweep)"},
    {"sweep", "a sweep"},
    {"energy", "an energy column"},
    {"k >= 2", "two exponents or more"},
    {"2-key grid", "a sweep of two keys"},
    {"not a grid", "one run or a sweep of one key"},
    {"drawing", "a system with a drawing (see `chaoslab animate --help`)"},
};
enum { N_PLOT_NEEDS = sizeof plot_need_doc / sizeof plot_need_doc[0] };

/* The figures `chaoslab plot` makes: every row whose dataset is in the file and whose needs hold,
 * in this order: the analyses' (their figures, registry order), then the precision study's.
 * help_plot lists this table. */
static const struct cl_figure plot_figures[] = {
    {"/precision", "precision.gp", "precision", 0, "error vs wall time, RHS evals"},
    {"/precision", "compute_time.gp", "compute_time", 0, "wall time of every run"},
    {"/precision", "precision_energy.gp", "energy_cost", 0, "energy and state error vs RHS evaluations"},
};
enum { N_PLOT_FIGURES = sizeof plot_figures / sizeof plot_figures[0] };

/* Figure i of the table (NULL past the last). */
static const struct cl_figure *plot_figure(int i)
{
    const char *name, *doc;
    const struct cl_doc_row *out;
    const struct cl_figure *fig;
    for (int a = 0; cl_registry_analysis_docs(a, &name, &doc, &out, &fig); a++) {
        for (int k = 0; fig && fig[k].dataset; k++, i--) {
            if (i == 0) {
                return &fig[k];
            }
        }
    }
    return i < N_PLOT_FIGURES ? &plot_figures[i] : NULL;
}

static void describe_plot(FILE *out)
{
    fprintf(out, "Renders every figure that fits the datasets in the file with the gnuplot scripts in\n"
           "%s (pngcairo) into DIR (default: the file's directory) as\n"
           "STEM_SUFFIX.png (STEM: the file's name without .h5) and prints their paths. The figures:\n\n"
           "  %-18s %-16s %-24s %-13s %s\n",
           cl_cli_scripts_shown(), "dataset", "needs", "script", "SUFFIX", "shows");
    const struct cl_figure *f;
    for (int i = 0; (f = plot_figure(i)); i++) {
        char needs[64] = "";
        for (int b = 0; b < N_PLOT_NEEDS; b++) {
            if (f->needs & (1u << b)) {
                size_t n = strlen(needs);
                snprintf(needs + n, sizeof needs - n, "%s%s", n ? ", " : "", plot_need_doc[b].brief);
            }
        }
        fprintf(out, "  %-18s %-16s %-24s %-13s %s\n", f->dataset, needs[0] ? needs : "-", f->script, f->suffix, f->doc);
    }
    fprintf(out, "\n(\"sweep\": a file with the root attribute sweep_key; \"energy\": an energy column in /trajectory;\n"
           "\"k >= 2\": /lyapunov has lambda_2; \"drawing\": a system `chaoslab animate` draws, re-created from the\n"
           "scene stored in the file.) Exit 1 when a script fails, or when no figure fits the file\n"
           "(the message says which figure needs what the file lacks).\n");
}

/* What the options of plot set. */
struct plot_args {
    const char *dir; /* -o DIR (default NULL: the file's directory) */
};

static const struct cl_cli_option plot_options[] = {
    {"-o", "DIR", "the directory of the PNG files (default: the file's directory)", 0, .take = cl_cli_take_string,
     .at = offsetof(struct plot_args, dir), .missing = "-o needs a directory"},
    {.flag = NULL},
};

const struct cl_cli_command cl_cli_command_plot = {
    .name = "plot", .operands = "OUT.h5", .brief = "render the figures that fit the file (PNG)", .run = cl_cli_plot,
    .describe = describe_plot, .options = plot_options,
};

/* What the figures' needs are checked against, read once from the file. */
struct plot_file {
    char list[4096]; /* its datasets, one per line (cl_h5_list) */
    char traj[1024]; /* the columns of /trajectory ("" without it) */
    char lyap[1024]; /* the columns of /lyapunov ("" without it) */
    int sweep;       /* 1: the file has the root attribute sweep_key */
    char grid[256];  /* the swept keys of a sweep of several keys, "KEY1 x KEY2" ("" otherwise) */
    int wrap_off;    /* 1: the run had output.wrap_angles = off (its configuration says so) */
    int drawable;    /* 1: one run of a system with a drawing: df is open */
    struct cl_draw_file df;
};

/* 1 when the newline-separated list holds the line name. */
static int has_line(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *l = list; *l;) {
        const char *nl = strchr(l, '\n');
        size_t len = nl ? (size_t)(nl - l) : strlen(l);
        if (len == n && strncmp(l, name, n) == 0) {
            return 1;
        }
        if (!nl) {
            break;
        }
        l = nl + 1;
    }
    return 0;
}

/* 1 when the space-separated names hold name. */
static int has_word(const char *names, const char *name)
{
    size_t n = strlen(name);
    for (const char *w = names; (w = strstr(w, name)) != NULL; w += n) {
        if ((w == names || w[-1] == ' ') && (w[n] == '\0' || w[n] == ' ' || w[n] == '\n')) {
            return 1;
        }
    }
    return 0;
}

/* The columns of dataset ds into buf as a line with its newline ("" when it has none). */
static void plot_columns(const char *file, const char *ds, char *buf, size_t len)
{
    char *cols = NULL;
    struct cl_error none = {CL_OK, ""};
    buf[0] = '\0';
    if (cl_h5_columns(file, ds, &cols, &none) == CL_OK) {
        snprintf(buf, len, "%s\n", cols);
    }
    free(cols);
}

static enum cl_status plot_file_read(const char *file, struct plot_file *pf, struct cl_error *e)
{
    char *key = NULL, *keys = NULL;
    struct cl_error none = {CL_OK, ""}; /* a dataset or attribute the file lacks: that need does not hold */
    if (cl_h5_list(file, pf->list, sizeof pf->list, e) != CL_OK) {
        return e->code;
    }
    pf->traj[0] = pf->lyap[0] = '\0';
    if (has_line(pf->list, "/trajectory")) {
        plot_columns(file, "/trajectory", pf->traj, sizeof pf->traj);
    }
    if (has_line(pf->list, "/lyapunov")) {
        plot_columns(file, "/lyapunov", pf->lyap, sizeof pf->lyap);
    }
    pf->sweep = cl_h5_attr_get_text(file, "sweep_key", &key, &none) == CL_OK;
    pf->grid[0] = '\0'; /* one key, or none */
    if (cl_h5_attr_get_text(file, "sweep_keys", &keys, &none) == CL_OK && strchr(keys, ' ')) {
        snprintf(pf->grid, sizeof pf->grid, "%.*s", key ? (int)strcspn(key, "\n") : 0, key ? key : "");
    }
    free(key);
    free(keys);
    char *config = NULL;
    pf->wrap_off = cl_h5_attr_get_text(file, "config", &config, &none) == CL_OK &&
                   (strncmp(config, "output.wrap_angles = off", 24) == 0 || strstr(config, "\noutput.wrap_angles = off"));
    free(config);
    struct cl_error why = {CL_OK, ""}; /* not drawable (CL_ERR_USAGE): the figure's need says so */
    pf->drawable = pf->traj[0] && !pf->sweep && cl_frames_open(file, &pf->df, &why) == CL_OK;
    if (pf->traj[0] && !pf->sweep && !pf->drawable && why.code != CL_ERR_USAGE) {
        /* a stored scene that cannot be re-created (a unit or name this build refuses, a damaged
         * /trajectory): the other figures are drawn, this one is not, and the reason is said */
        fprintf(stderr, "%s plot: no geometry figure: %s\n", cl_cli_prog, why.msg);
    }
    return CL_OK;
}

/* The geometry figure: the frame at the first output, written into the private temporary folder
 * for the script (files data and vars), then removed. Returns gnuplot's status. */
static int plot_geometry(struct plot_file *pf, const char *script, const char *vars, const char *png)
{
    char all[16 * CL_PATH_MAX];
    struct cl_draw_opts o = {.from = NAN, .to = NAN, .frames = 1, .trace = 0.0, .still = 1};
    struct cl_error e = {CL_OK, ""};
    FILE *d = cl_cli_tmpdir_create(1, "frame.dat", &e), *v = d ? cl_cli_tmpdir_create(2, "frame.gp", &e) : NULL;
    enum cl_status st = d && v ? cl_frames_write(&pf->df, &o, d, v, NULL, &e) : CL_ERR_IO;
    if (d && fclose(d) != 0) {
        st = CL_ERR_IO;
    }
    if (v && fclose(v) != 0) {
        st = CL_ERR_IO;
    }
    int rc = -1;
    snprintf(all, sizeof all, "%s", vars);
    if (st == CL_OK && (cl_cli_gp_assign(all, sizeof all, "data", cl_cli_tmpdir_path(1, "frame.dat")) != 0 ||
                        cl_cli_gp_assign(all, sizeof all, "vars", cl_cli_tmpdir_path(2, "frame.gp")) != 0)) {
        st = cl_error_set(&e, CL_ERR_USAGE, "the temporary folder's path is too long for gnuplot");
    }
    if (st == CL_OK) {
        rc = cl_cli_gnuplot(script, all, NULL);
    } else {
        fprintf(stderr, "%s plot: %s: %s\n", cl_cli_prog, png, e.msg[0] ? e.msg : "cannot write the geometry's frame");
    }
    unlink(cl_cli_tmpdir_path(1, "frame.dat"));
    unlink(cl_cli_tmpdir_path(2, "frame.gp"));
    return rc;
}

/* The gnuplot variable wrap for a figure of dataset ds: its angle columns (the attribute angle_columns,
 * names separated by spaces), which the script wraps to (-pi, pi] where they wind more than a turn
 * (idempotent on values written wrapped, output.wrap_angles = on); "" when the run had
 * output.wrap_angles = off or there are none (the scripts then wrap nothing).
 * The names reach gnuplot as one quoted string (cl_cli_gp_assign), which the scripts only compare with
 * column names. Returns 0, or -1 when out of memory. */
static int plot_wrap(const char *file, const char *ds, const struct plot_file *pf, char *vars, size_t len)
{
    char attr[128], *names = NULL, *more = malloc(len);
    struct cl_error none = {CL_OK, ""};
    if (!more) {
        return -1;
    }
    snprintf(attr, sizeof attr, "%.100s/angle_columns", ds);
    snprintf(more, len, "%s", vars);
    int got = !pf->wrap_off && cl_h5_attr_get_text(file, attr, &names, &none) == CL_OK;
    if (cl_cli_gp_assign(more, len, "wrap", got ? names : "") == 0) {
        snprintf(vars, len, "%s", more); /* names gnuplot cannot take (a control character): not wrapped */
    }
    free(names);
    free(more);
    return 0;
}

/* The bits of enum plot_need that do not hold for pf. */
static unsigned plot_unmet(const struct cl_figure *f, const struct plot_file *pf)
{
    const char *x = strstr(pf->grid, " x ");
    int two = x && !strstr(x + 3, " x ");
    unsigned holds = (pf->sweep ? PLOT_SWEEP : PLOT_ONE_RUN) |
                     (has_word(pf->traj, "energy") ? PLOT_ENERGY : 0u) |
                     (has_word(pf->lyap, "lambda_2") ? PLOT_SPECTRUM : 0u) |
                     (two ? PLOT_GRID2 : 0u) | (pf->grid[0] ? 0u : PLOT_NOGRID) |
                     (pf->drawable ? PLOT_DRAWING : 0u);
    unsigned needs = f->needs | (f->needs & PLOT_GRID2 ? 0u : PLOT_NOGRID);
    return needs & ~holds;
}

static int self_path(char *buf, size_t len)
{
    ssize_t n = readlink("/proc/self/exe", buf, len - 1);
    if (n <= 0) {
        return -1;
    }
    buf[n] = '\0';
    return 0;
}

static int plot_render(const char *file, const char *dir, struct plot_file *pf);

int cl_cli_plot(int argc, char **argv)
{
    struct plot_args a = {NULL};
    const char *file;
    int nopd, rc = cl_cli_parse(&cl_cli_command_plot, argc, argv, &a, &file, 1, &nopd, "too many arguments");
    struct cl_error e = {CL_OK, ""};
    if (rc >= 0) {
        return rc;
    }
    if (nopd < 1) {
        return cl_cli_usage("plot", "expected OUT.h5");
    }
    const char *scripts = cl_cli_scripts("plot");
    if (!scripts) {
        return 1;
    }
    struct plot_file *pf = calloc(1, sizeof *pf);
    if (!pf) {
        cl_error_set(&e, CL_ERR_NOMEM, "out of memory");
        return cl_cli_fail(&e);
    }
    if (cl_cli_check_result(file, &e) != CL_OK || plot_file_read(file, pf, &e) != CL_OK) {
        free(pf);
        return cl_cli_fail(&e);
    }
    rc = plot_render(file, a.dir, pf);
    cl_frames_close(&pf->df);
    free(pf);
    return rc;
}

/* The figures of one file whose datasets pf lists (cl_cli_plot). Returns the exit code. */
static int plot_render(const char *file, const char *dir, struct plot_file *pf)
{
    char self[CL_PATH_MAX], outdir[CL_PATH_MAX], stem[CL_PATH_MAX];
    if (self_path(self, sizeof self) != 0) {
        snprintf(self, sizeof self, "chaoslab");
    }
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    snprintf(stem, sizeof stem, "%s", base);
    char *dot = strrchr(stem, '.');
    if (dot && dot != stem) {
        *dot = '\0';
    }
    if (dir) {
        snprintf(outdir, sizeof outdir, "%s", dir);
        struct stat st;
        if (stat(dir, &st) != 0 && mkdir(dir, 0777) != 0) {
            fprintf(stderr, "%s plot: %s: cannot create the directory: %s\n", cl_cli_prog, dir, strerror(errno));
            return 1;
        }
    } else {
        snprintf(outdir, sizeof outdir, "%.*s", base == file ? 1 : (int)(base - file - 1),
                 base == file ? "." : file);
    }
    int made = 0, failed = 0;
    char why[1024] = ""; /* the figures not made though their dataset is there, and what they need */
    char prefix[CL_PATH_MAX + 256];
    struct cl_error e = {CL_OK, ""};
    snprintf(prefix, sizeof prefix, "%s/%.200s.plot", outdir, stem);
    if (cl_cli_tmpdir_make(prefix, &e) != CL_OK) {
        return cl_cli_fail(&e);
    }
    signal(SIGINT, cl_cli_tmpdir_on_signal);
    signal(SIGTERM, cl_cli_tmpdir_on_signal);
    const char *tmp_png = cl_cli_tmpdir_path(0, "figure.png");
    const struct cl_figure *f;
    for (int i = 0; (f = plot_figure(i)); i++) {
        if (!has_line(pf->list, f->dataset)) {
            continue;
        }
        unsigned unmet = plot_unmet(f, pf);
        if (unmet & (PLOT_GRID2 | PLOT_NOGRID)) {
            continue; /* a map of a file that is no grid, or a one-key figure of a grid: not worth a word */
        }
        if (unmet) {
            for (int b = 0; b < N_PLOT_NEEDS; b++) {
                if (unmet & (1u << b)) {
                    size_t n = strlen(why);
                    snprintf(why + n, sizeof why - n, "%s%s needs %s", n ? "; " : "", f->script, plot_need_doc[b].text);
                    break;
                }
            }
            continue;
        }
        char script[CL_PATH_MAX + 64], png[3 * CL_PATH_MAX], vars[6 * CL_PATH_MAX];
        snprintf(script, sizeof script, "%s/%s", cl_datadir_scripts(), f->script);
        snprintf(png, sizeof png, "%s/%s_%s.png", outdir, stem, f->suffix);
        vars[0] = '\0';
        if (cl_cli_gp_assign(vars, sizeof vars, "cl", self) != 0 || cl_cli_gp_assign(vars, sizeof vars, "file", file) != 0 ||
            cl_cli_gp_assign(vars, sizeof vars, "out", tmp_png) != 0 || plot_wrap(file, f->dataset, pf, vars, sizeof vars) != 0) {
            cl_cli_tmpdir_remove();
            return cl_cli_usage("plot", "paths with control characters (or too long) are not supported");
        }
        int rc = f->needs & PLOT_DRAWING ? plot_geometry(pf, script, vars, png) : cl_cli_gnuplot(script, vars, NULL);
        struct stat sb;
        if (rc == 0 && lstat(tmp_png, &sb) == 0 && S_ISREG(sb.st_mode) && rename(tmp_png, png) == 0) {
            printf("%s\n", png);
            made++;
        } else if (rc == 0) {
            fprintf(stderr, "%s plot: %s: cannot move the figure into place: %s\n", cl_cli_prog, png, strerror(errno));
            unlink(tmp_png);
            failed++;
        } else {
            fprintf(stderr, "%s plot: gnuplot failed on %s (status %d)\n", cl_cli_prog, script, rc);
            unlink(tmp_png);
            failed++;
        }
    }
    cl_cli_tmpdir_remove();
    if (!made && !failed) {
        if (pf->grid[0]) { /* the scripts read one swept column; the maps two */
            fprintf(stderr, "%s plot: %s: no figure fits this file (it sweeps the grid %s; the figures draw one run, a "
                    "sweep of one key, or a chaos map of two)\n", cl_cli_prog, file, pf->grid);
        } else if (why[0]) {
            fprintf(stderr, "%s plot: %s: no figure fits this file (%s)\n", cl_cli_prog, file, why);
        } else {
            fprintf(stderr, "%s plot: %s has no dataset a figure is made from (see `%s plot --help`)\n",
                    cl_cli_prog, file, cl_cli_prog);
        }
        return 1;
    }
    return failed ? 1 : 0;
}
