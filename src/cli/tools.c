/* cli_tools.c - the commands that read results and describe the program: dump, info, plot, list, show
 * (gnuplot and the temporary folder plot shares with animate: cli_gnuplot.c). */
#include "cli/cli.h"

#include <errno.h>
#include <fcntl.h>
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

static void describe_dump(FILE *f)
{
    fprintf(f, "Prints DATASET (e.g. /trajectory) as whitespace-separated columns, first line\n"
           "'# name name ...', every value with 17 significant digits (exact round trip).\n"
           "--binary writes raw little-endian doubles, row by row, without a header; gnuplot reads\n"
           "them with binary format='%%Ndouble' (N = number of columns, see `chaoslab info`).\n");
}

static const struct cl_cli_option dump_options[] = {
    {"--binary", NULL, "raw little-endian doubles, row by row, without a header", 0},
    {NULL, NULL, NULL, 0},
};

const struct cl_cli_command cl_cli_command_dump = {
    .name = "dump", .operands = "OUT.h5 DATASET", .brief = "print a dataset as columns (gnuplot reads it)",
    .run = cl_cli_dump, .describe = describe_dump, .options = dump_options,
};

static void help_dump(void)
{
    cl_cli_help(&cl_cli_command_dump, stdout);
}

static void describe_info(FILE *f)
{
    fprintf(f, "Shows the datasets (shape, columns, units) and the root attributes: the scene text,\n"
           "the resolved configuration, method, tolerances, counters, wall time, versions.\n"
           "--attr NAME prints only that root attribute's value (for scripts); --attr /DATASET/NAME\n"
           "one of a dataset's attributes (e.g. /section/max_residual). A string array (columns,\n"
           "units, /precision/methods) is one line, one word per element: a space inside an element\n"
           "is printed as \xc2\xb7 (the unit \"N m s/rad\" as N\xc2\xb7m\xc2\xb7s/rad).\n");
}

static const struct cl_cli_option info_options[] = {
    {"--attr", "NAME", "print only the root attribute NAME, or /DATASET/NAME a dataset's", 0},
    {NULL, NULL, NULL, 0},
};

const struct cl_cli_command cl_cli_command_info = {
    .name = "info", .operands = "OUT.h5", .brief = "datasets, columns, units, provenance", .run = cl_cli_info,
    .describe = describe_info, .options = info_options,
};

static void help_info(void)
{
    cl_cli_help(&cl_cli_command_info, stdout);
}

static void describe_list(FILE *f)
{
    fprintf(f, "Shows systems (parameters with defaults and units), effects, methods (name, engine, order,\n"
            "embedded order, stages, fixed/adaptive), analyses and outputs.\n");
}

const struct cl_cli_command cl_cli_command_list = {
    .name = "list", .operands = "", .brief = "systems, effects, methods, outputs", .run = cl_cli_list,
    .describe = describe_list,
};

static void help_list(void)
{
    cl_cli_help(&cl_cli_command_list, stdout);
}


/* ---- list ---- */

/* list_all prints a system's keys in three passes over cl_system_keys: the state line, the
 * parameters, the effects with their parameters. */
struct list_pass {
    enum cl_syskey_kind kind; /* CL_SK_INITIAL, CL_SK_PARAM, or CL_SK_EFFECT (with its parameters) */
    int n;                    /* keys printed so far */
};

static int list_key(const struct cl_syskey *k, void *user)
{
    struct list_pass *lp = user;
    const char *base = strchr(k->name, '.') + 1; /* the name without its group */
    if (k->kind == CL_SK_INITIAL && lp->kind == CL_SK_INITIAL) {
        printf("%s%s [%s]", lp->n++ ? ", " : "", base, k->unit);
    } else if (k->kind == CL_SK_PARAM && lp->kind == CL_SK_PARAM) {
        printf("      %-6s = %-8g %-8s %s\n", base, k->def, k->unit, k->doc);
    } else if (k->kind == CL_SK_EFFECT && lp->kind == CL_SK_EFFECT) {
        printf("      %-8s %s\n", base, k->doc);
    } else if (k->kind == CL_SK_EFFECT_PARAM && lp->kind == CL_SK_EFFECT) {
        printf("        effects.%-16s = %-6g %-10s %s\n", base, k->def, k->unit, k->doc);
    }
    return 0;
}

static int list_all(void)
{
    printf("systems:\n");
    for (int s = 0; cl_system_factories[s]; s++) {
        const struct cl_system_factory *fac = cl_system_factories[s];
        const struct cl_system *sys = fac->builtin;
        if (!sys) {
            printf("  %s: %s\n    (state, parameters and effects come from the scene;\n    `chaoslab show SCENE` prints the derived "
                   "equations; `chaoslab run --help` the sections)\n", fac->name, fac->doc);
            continue;
        }
        struct list_pass lp = {CL_SK_INITIAL, 0};
        printf("  %s: %s\n    state: ", sys->name, sys->doc);
        cl_system_keys(sys, list_key, &lp);
        printf("\n    parameters:\n");
        lp.kind = CL_SK_PARAM;
        cl_system_keys(sys, list_key, &lp);
        if (sys->effects) {
            printf("    effects (effects.NAME = on; off by default, and then not computed):\n");
            lp.kind = CL_SK_EFFECT;
            cl_system_keys(sys, list_key, &lp);
        }
    }
    printf("\nmethods (integrator.method = NAME or ALIAS):\n");
    printf("  %-32s %-14s %-10s %5s %5s %6s  %-9s %-5s %s\n", "name", "alias", "engine", "order", "embed",
           "stages", "steps", "relax", "description");
    for (int i = 0; cl_methods[i].name; i++) {
        const struct cl_method *m = &cl_methods[i];
        char q[8], p[8], st[8];
        snprintf(q, sizeof q, m->engine == CL_ENGINE_CVODE ? "1-%d" : "%d", m->q);
        snprintf(p, sizeof p, "%d", m->p);
        snprintf(st, sizeof st, "%d", m->stages);
        printf("  %-32s %-14s %-10s %5s %5s %6s  %-9s %-5s %s\n", m->name, m->alias ? m->alias : "-",
               cl_registry_engine_name(m->engine), q, m->engine == CL_ENGINE_CVODE ? "-" : p,
               m->engine == CL_ENGINE_CVODE ? "-" : st,
               !cl_method_can(m, CL_CAP_FIXED_STEP) ? "adaptive" : cl_method_can(m, CL_CAP_ADAPTIVE) ? "both" : "fixed",
               cl_method_can(m, CL_CAP_RELAXATION) ? "yes" : "-", m->doc);
    }
    printf("  (\"both\": adaptive with rtol/atol, or fixed with integrator.dt. relax \"yes\": integrator.relaxation = on\n"
           "  works: an explicit Runge-Kutta table of order >= 2 whose weights b_i are all >= 0.)\n");
    printf("\nanalyses:\n"
           "  section      section.surface = \"gamma = 0\", section.direction = up|down|both: Poincare\n"
           "               crossings by ARKODE/CVODE root finding, refined onto the true trajectory\n"
           "  strobe       section.period = \"2*pi/drive_omega\", section.phase: stroboscopic section, the\n"
           "               state at t = time.start + phase + k*period, at exact stops of the integration\n"
           "  bifurcation  bifurcation.surface, .direction, .record: coordinates at every crossing after\n"
           "               time.transient, one row per crossing, the swept value first\n"
           "  sensitivity  sensitivity.threshold with a sweep of initial states: separation from member 0\n"
           "  lyapunov     lyapunov.exponents = k (tangent-linear system, QR every lyapunov.tau) or\n"
           "               lyapunov.method = two_trajectory (the thesis's method): exponents with errors\n"
           "  chaos        chaos.indicators = megno, fli, sali, gali (any of them): MEGNO <Y> and its slope,\n"
           "               FLI, SALI, GALI_k from chaos.vectors deviation vectors rescaled every chaos.tau\n"
           "  sweeps       initial.*, parameters.*, effect parameters, rtol, atol = range(a, b, step) or [v1, ...];\n"
           "               up to 4 keys: every combination, the first key slowest\n"
           "  verify       verify.on (run --verify): every member again with an independent reference at a\n"
           "               100x tighter tolerance; the difference over time and the trust horizon\n"
           "  precision    `chaoslab precision SCENE`: work-precision study of methods x tolerances\n");
    printf("\noutputs:\n"
           "  /trajectory   t, state, energy, energy_rel_error at time.samples times; where damping or drive\n"
           "                do work: t, state, work, energy, energy_rel_change, energy_balance_error\n"
           "  /section      t, state, direction (+1/-1) at each recorded crossing; stroboscopic: t, state\n"
           "  /bifurcation  recorded coordinates at each crossing of the bifurcation surface\n"
           "  /separation   t, |x_i(t) - x_0(t)| per sweep member; /sensitivity: when it passed the threshold\n"
           "  /lyapunov     lambda_1..k and error_1..k per member; /lyapunov_history: running estimates\n"
           "  /chaos        megno, megno_lambda, fli, sali, gali_k per member; /chaos_series: at every chaos.tau\n"
           "  /verify       t, max |x - x_ref|, |E - E_ref|; /verify_crossings, /verify_lyapunov: the same for\n"
           "                crossings (paired in time) and exponents (in combined errors)\n"
           "  /precision    (chaoslab precision) wall time, RHS evaluations, errors per method and tolerance\n"
           "  (with a sweep every dataset starts with the swept keys' values)\n");
    return 0;
}


/* ---- dump, info ---- */

int cl_cli_dump(int argc, char **argv)
{
    const char *file = NULL, *ds = NULL;
    int binary = 0;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_dump();
            return 0;
        } else if (strcmp(argv[i], "--binary") == 0 || strcmp(argv[i], "-b") == 0) {
            binary = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cl_cli_unknown_option("dump", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else if (!ds) {
            ds = argv[i];
        } else {
            return cl_cli_usage("dump", "too many arguments");
        }
    }
    if (!file || !ds) {
        return cl_cli_usage("dump", "expected OUT.h5 DATASET");
    }
    if (cl_cli_check_result(file, &e) != CL_OK || cl_h5_dump(file, ds, binary, stdout, &e) != CL_OK) {
        return cl_cli_fail(&e);
    }
    return 0;
}

int cl_cli_info(int argc, char **argv)
{
    const char *file = NULL, *attr = NULL;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_info();
            return 0;
        } else if (strcmp(argv[i], "--attr") == 0 || strcmp(argv[i], "-a") == 0) {
            if (++i >= argc) {
                return cl_cli_usage("info", "--attr needs a name");
            }
            attr = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cl_cli_unknown_option("info", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else {
            return cl_cli_usage("info", "too many arguments");
        }
    }
    if (!file) {
        return cl_cli_usage("info", "expected OUT.h5");
    }
    enum cl_status st = cl_cli_check_result(file, &e);
    if (st == CL_OK) {
        st = attr ? cl_h5_print_attr(file, attr, stdout, &e) : cl_h5_info(file, stdout, &e);
    }
    return st == CL_OK ? 0 : cl_cli_fail(&e);
}


/* ---- plot ---- */

/* What a figure needs besides its dataset (all bits of plot_figure.needs must hold). */
enum plot_need {
    PLOT_ONE_RUN = 1 << 0,  /* one run, not a sweep: the script draws one run against time */
    PLOT_SWEEP = 1 << 1,    /* a sweep: the datasets start with the swept key */
    PLOT_ENERGY = 1 << 2,   /* /trajectory has an energy column (systems without an energy have none) */
    PLOT_SPECTRUM = 1 << 3, /* /lyapunov has two exponents or more */
    PLOT_GRID2 = 1 << 4,    /* a sweep of two keys: the datasets start with both (a map) */
    PLOT_NOGRID = 1 << 5,   /* implied by every figure without PLOT_GRID2: one run or a sweep of one key */
    PLOT_DRAWING = 1 << 6,  /* a system with a drawing (struct cl_drawing), re-created from the stored scene */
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
 * in this order. help_plot lists this table. */
static const struct plot_figure {
    const char *dataset; /* the dataset the figure is drawn from */
    const char *script;  /* gnuplot script in cl_scripts_dir() */
    const char *suffix;  /* DIR/STEM_SUFFIX.png */
    unsigned needs;      /* enum plot_need bits, all required; 0 = the dataset alone */
    const char *doc;     /* what it shows */
} plot_figures[] = {
    {"/trajectory", "timeseries.gp", "timeseries", PLOT_ONE_RUN, "the state against time"},
    {"/trajectory", "phase.gp", "phase", PLOT_ONE_RUN, "phase portraits"},
    {"/trajectory", "geometry.gp", "geometry", PLOT_ONE_RUN | PLOT_DRAWING, "the system drawn at the first output, its values"},
    {"/trajectory", "energy.gp", "energy", PLOT_ONE_RUN | PLOT_ENERGY, "energy error (or balance), log and linear"},
    {"/trajectory", "phase_panels.gp", "panels", PLOT_SWEEP, "a phase portrait per member"},
    {"/sensitivity", "sensitivity.gp", "sensitivity", PLOT_SWEEP, "separation from member 0"},
    {"/section", "section.gp", "section", 0, "Poincare or stroboscopic section"},
    {"/bifurcation", "bifurcation.gp", "bifurcation", PLOT_SWEEP, "recorded points vs swept value"},
    {"/lyapunov", "lyapunov.gp", "lyapunov", PLOT_SWEEP, "lambda_1 vs swept value"},
    {"/lyapunov", "lyapunov_spectrum.gp", "spectrum", PLOT_SWEEP | PLOT_SPECTRUM, "all exponents vs swept value"},
    {"/lyapunov_history", "lyapunov_convergence.gp", "convergence", 0, "lambda_i(t) (sweep: last member)"},
    {"/chaos", "chaos.gp", "chaos", PLOT_SWEEP, "MEGNO, FLI, SALI, GALI vs swept value"},
    {"/chaos_series", "chaos.gp", "chaos", PLOT_ONE_RUN, "MEGNO, FLI, SALI, GALI against time"},
    {"/chaos", "chaos_map.gp", "chaos_map", PLOT_GRID2, "a chaos indicator over the plane of two swept keys"},
    {"/verify", "verify.gp", "verify", PLOT_ONE_RUN, "the run against its reference, the trust horizon"},
    {"/precision", "precision.gp", "precision", 0, "error vs wall time, RHS evals"},
    {"/precision", "compute_time.gp", "compute_time", 0, "wall time of every run"},
    {"/precision", "precision_energy.gp", "energy_cost", 0, "energy and state error vs RHS evaluations"},
};
enum { N_PLOT_FIGURES = sizeof plot_figures / sizeof plot_figures[0] };

static void describe_plot(FILE *out)
{
    fprintf(out, "Renders every figure that fits the datasets in the file with the gnuplot scripts in\n"
           "%s (pngcairo) into DIR (default: the file's directory) as\n"
           "STEM_SUFFIX.png (STEM: the file's name without .h5) and prints their paths. The figures:\n\n"
           "  %-18s %-16s %-24s %-13s %s\n",
           cl_cli_scripts_shown(), "dataset", "needs", "script", "SUFFIX", "shows");
    for (int i = 0; i < N_PLOT_FIGURES; i++) {
        const struct plot_figure *f = &plot_figures[i];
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

static const struct cl_cli_option plot_options[] = {
    {"-o", "DIR", "the directory of the PNG files (default: the file's directory)", 0},
    {NULL, NULL, NULL, 0},
};

const struct cl_cli_command cl_cli_command_plot = {
    .name = "plot", .operands = "OUT.h5", .brief = "render the figures that fit the file (PNG)", .run = cl_cli_plot,
    .describe = describe_plot, .options = plot_options,
};

static void help_plot(void)
{
    cl_cli_help(&cl_cli_command_plot, stdout);
}

/* What the figures' needs are checked against, read once from the file. */
struct plot_file {
    char list[4096]; /* its datasets, one per line (cl_h5_list) */
    char traj[1024]; /* the columns of /trajectory ("" without it) */
    char lyap[1024]; /* the columns of /lyapunov ("" without it) */
    int sweep;       /* 1: the file has the root attribute sweep_key */
    char grid[256];  /* the swept keys of a sweep of several keys, "KEY1 x KEY2" ("" otherwise) */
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

/* What print(file, name, out, e) writes, into buf ("" when it fails). */
static void capture(enum cl_status (*print)(const char *, const char *, FILE *, struct cl_error *),
                    const char *file, const char *name, char *buf, size_t len)
{
    char *mem = NULL;
    size_t n = 0;
    struct cl_error e = {CL_OK, ""};
    FILE *out = open_memstream(&mem, &n);
    buf[0] = '\0';
    if (!out) {
        return;
    }
    enum cl_status st = print(file, name, out, &e);
    fclose(out);
    if (st == CL_OK && mem) {
        snprintf(buf, len, "%s", mem);
    }
    free(mem);
}

static enum cl_status plot_file_read(const char *file, struct plot_file *pf, struct cl_error *e)
{
    char key[256];
    if (cl_h5_list(file, pf->list, sizeof pf->list, e) != CL_OK) {
        return e->code;
    }
    pf->traj[0] = pf->lyap[0] = '\0';
    if (has_line(pf->list, "/trajectory")) {
        capture(cl_h5_print_columns, file, "/trajectory", pf->traj, sizeof pf->traj);
    }
    if (has_line(pf->list, "/lyapunov")) {
        capture(cl_h5_print_columns, file, "/lyapunov", pf->lyap, sizeof pf->lyap);
    }
    capture(cl_h5_print_attr, file, "sweep_key", key, sizeof key);
    pf->sweep = key[0] != '\0';
    capture(cl_h5_print_attr, file, "sweep_keys", pf->grid, sizeof pf->grid);
    if (!strchr(pf->grid, ' ')) {
        pf->grid[0] = '\0'; /* one key */
    } else {
        snprintf(pf->grid, sizeof pf->grid, "%.*s", (int)strcspn(key, "\n"), key);
    }
    struct cl_error why = {CL_OK, ""}; /* not drawable (CL_ERR_USAGE): the figure's need says so */
    pf->drawable = pf->traj[0] && !pf->sweep && cl_draw_open(file, &pf->df, &why) == CL_OK;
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
    enum cl_status st = d && v ? cl_draw_write(&pf->df, &o, d, v, NULL, &e) : CL_ERR_IO;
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

/* The bits of enum plot_need that do not hold for pf. */
static unsigned plot_unmet(const struct plot_figure *f, const struct plot_file *pf)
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

enum cl_status cl_cli_check_result(const char *path, struct cl_error *e)
{
    char *mem = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&mem, &n);
    if (!f) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    char list[64];
    enum cl_status st = cl_h5_list(path, list, sizeof list, e); /* readable, HDF5 */
    if (st == CL_OK && cl_h5_print_attr(path, "complete", f, e) != CL_OK) {
        st = cl_error_set(e, CL_ERR_IO, "%s: not a finished chaoslab result file (no 'complete' attribute): a run "
                          "killed before it finished leaves its temporary file (OUT.h5.tmp.PID.RANDOM) so; run the scene "
                          "again", path);
    }
    if (fclose(f) != 0 && st == CL_OK) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if (st == CL_OK && (!mem || (strcmp(mem, "1\n") != 0 && strcmp(mem, "0\n") != 0))) {
        int k = mem ? (int)strcspn(mem, "\n") : 0;
        st = cl_error_set(e, CL_ERR_IO, "%s: not a chaoslab result file (its attribute 'complete' is '%.*s', expected "
                          "1, or 0 for OUT.incomplete.h5)", path, k > 40 ? 40 : k, mem ? mem : "");
    }
    free(mem);
    return st;
}

static int plot_render(const char *file, const char *dir, struct plot_file *pf);

int cl_cli_plot(int argc, char **argv)
{
    const char *file = NULL, *dir = NULL;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_plot();
            return 0;
        } else if (strcmp(argv[i], "-o") == 0) {
            if (++i >= argc) {
                return cl_cli_usage("plot", "-o needs a directory");
            }
            dir = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cl_cli_unknown_option("plot", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else {
            return cl_cli_usage("plot", "too many arguments");
        }
    }
    if (!file) {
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
    int rc = plot_render(file, dir, pf);
    cl_draw_close(&pf->df);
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
    for (int i = 0; i < N_PLOT_FIGURES; i++) {
        const struct plot_figure *f = &plot_figures[i];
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
        snprintf(script, sizeof script, "%s/%s", cl_scripts_dir(), f->script);
        snprintf(png, sizeof png, "%s/%s_%s.png", outdir, stem, f->suffix);
        vars[0] = '\0';
        if (cl_cli_gp_assign(vars, sizeof vars, "cl", self) != 0 || cl_cli_gp_assign(vars, sizeof vars, "file", file) != 0 ||
            cl_cli_gp_assign(vars, sizeof vars, "out", tmp_png) != 0) {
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


/* ---- show ---- */

static void describe_show(FILE *f)
{
    fprintf(f, "Shows the system a scene defines, without running it: the state, the parameters and effects with\n"
           "their values, and for a system written in the scene (system = lagrangian or ode) the equations\n"
           "chaoslab derived from it (first-order form, mass matrix, energy, effects), whether the symplectic\n"
           "methods apply, and how its code was made (compiled, or from the cache).\n");
}

static const struct cl_cli_option show_options[] = {
    {"--set", "GROUP.KEY=VALUE", "a scene key's value, read like a value in the file", 1},
    {NULL, NULL, NULL, 0},
};

const struct cl_cli_command cl_cli_command_show = {
    .name = "show", .operands = "SCENE", .brief = "the system of a scene: state, values, derived equations",
    .run = cl_cli_show, .describe = describe_show, .options = show_options,
};

static void help_show(void)
{
    cl_cli_help(&cl_cli_command_show, stdout);
}

static int show_key(const struct cl_syskey *k, void *user)
{
    const struct cl_scene *sc = user;
    char v[32];
    switch (k->kind) {
    case CL_SK_PARAM:
        printf("  %-28s = %-12s %s\n", k->name, cl_expr_format(sc->param[k->i], v, sizeof v), k->unit);
        break;
    case CL_SK_INITIAL:
        printf("  %-28s = %-12s %s\n", k->name, cl_expr_format(sc->initial[k->i], v, sizeof v), k->unit);
        break;
    case CL_SK_EFFECT:
        printf("  %-28s = %s\n", k->name, sc->effect_on[k->i] ? "on" : "off");
        break;
    case CL_SK_EFFECT_PARAM:
        printf("  %-28s = %-12s %s\n", k->name, cl_expr_format(sc->effect_param[k->i][k->j], v, sizeof v), k->unit);
        break;
    }
    return 0;
}

int cl_cli_show(int argc, char **argv)
{
    const char *scene = NULL;
    const char *sets[256];
    int nsets = 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_show();
            return 0;
        } else if (strcmp(argv[i], "--set") == 0) {
            if (++i >= argc) {
                return cl_cli_usage("show", "--set needs GROUP.KEY=VALUE");
            }
            if (cl_cli_check_set("show", argv[i]) != 0) {
                return 2;
            }
            if (nsets < 256) {
                sets[nsets++] = argv[i];
            }
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cl_cli_unknown_option("show", argv[i]);
        } else if (scene) {
            return cl_cli_usage("show", "too many arguments");
        } else {
            scene = argv[i];
        }
    }
    if (!scene) {
        return cl_cli_usage("show", "expected SCENE");
    }
    struct cl_scene *sc = malloc(sizeof *sc);
    struct cl_error e = {CL_OK, ""};
    if (!sc) {
        cl_error_set(&e, CL_ERR_NOMEM, "out of memory");
        return cl_cli_fail(&e);
    }
    if (cl_scene_load(sc, scene, sets, nsets, &e) != CL_OK) {
        free(sc);
        return cl_cli_fail(&e);
    }
    const struct cl_system *s = sc->sys;
    printf("%s: system %s: %s\n", scene, s->name, s->doc);
    printf("state (%d):", s->dim);
    for (int i = 0; i < s->dim; i++) {
        printf(" %s", s->state_names[i]);
    }
    printf("\nkeys and their values in this scene:\n");
    cl_system_keys(s, show_key, sc);
    if (s->equations) {
        printf("derived equations:\n");
        for (const char *l = s->equations; *l;) {
            const char *nl = strchr(l, '\n');
            int n = nl ? (int)(nl - l) : (int)strlen(l);
            printf("  %.*s\n", n, l);
            l += n + (nl ? 1 : 0);
        }
    } else {
        printf("equations: built in (see its source file src/system_%s.c)\n", s->name);
    }
    printf("energy: %s\n", s->energy ? "conserved quantity E (energy columns; relaxation)" : "none");
    printf("symplectic methods: %s%s\n", s->separable ? "apply (separable)" : "do not apply: the system ",
           s->separable ? "" : (s->not_separable ? s->not_separable : "is not declared separable"));
    if (s->code_note) {
        printf("code: %s\n", s->code_note);
    }
    cl_scene_free(sc);
    free(sc);
    return 0;
}

int cl_cli_list(int argc, char **argv)
{
    if (argc > 0 && (strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0)) {
        help_list();
        return 0;
    }
    return list_all();
}
