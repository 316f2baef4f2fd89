/* main.c - the command line: run, dump, info, plot, list. The only place that prints
 * messages and chooses exit codes (0 success, 1 the run failed, 2 bad usage or bad scene). */
#include "chaoslab.h"

#include <errno.h>
#include <sundials/sundials_config.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static const char *prog = "chaoslab";

static int fail(const struct cl_error *e)
{
    fprintf(stderr, "%s: %s\n", prog, e->msg);
    return cl_status_exit_code(e->code);
}

static int usage_error(const char *cmd, const char *msg)
{
    fprintf(stderr, "%s%s%s: %s (see `%s%s%s --help`)\n", prog, cmd ? " " : "", cmd ? cmd : "", msg,
            prog, cmd ? " " : "", cmd ? cmd : "");
    return 2;
}

static int unknown_option(const char *cmd, const char *opt)
{
    char msg[256];
    snprintf(msg, sizeof msg, "unknown option '%s'", opt);
    return usage_error(cmd, msg);
}

/* ---- help texts ---- */

static void help_main(void)
{
    printf("chaoslab - simulate chaotic mechanical systems from scene files (HDF5 out, gnuplot figures)\n\n"
           "usage: chaoslab COMMAND [ARGS]\n\n"
           "commands:\n"
           "  run SCENE [-o OUT.h5] [--set GROUP.KEY=VALUE]... [--threads N]   run a scene\n"
           "  dump OUT.h5 DATASET [--binary]      print a dataset as columns (gnuplot reads it)\n"
           "  info OUT.h5 [--attr NAME]           datasets, columns, units, provenance\n"
           "  plot OUT.h5 [-o DIR]                render the figures that fit the file (PNG)\n"
           "  precision SCENE [--methods ...] [--tols ...]   work-precision study: error against cost\n"
           "  list                                systems, effects, methods, outputs\n\n"
           "options: --help (also after a command), --version\n"
           "exit codes: 0 success, 1 the run failed (solver, I/O), 2 bad usage or bad scene\n"
           "Scenes are INI files; see `chaoslab run --help` for every key and data/scenes/ for examples.\n");
}

static void help_run(void)
{
    printf("usage: chaoslab run SCENE [-o OUT.h5] [--set GROUP.KEY=VALUE]... [--threads N] [--repeat N] [--quiet]\n\n"
           "Integrates the scene and writes an HDF5 file (default: output.file, else SCENE's name\n"
           "with .h5). The file is written under a temporary name and renamed into place on\n"
           "success only: a failed run leaves an existing file untouched. --set values are read\n"
           "exactly like values in the file (expressions such as 3*pi/4 work). --repeat N times the\n"
           "integration N times and records the median, min and max wall time. Progress goes to\n"
           "stderr when it is a terminal.\n"
           "A sweep gives one numeric key a list or a range instead of a value:\n"
           "  initial.gamma = range(0, pi, 0.01)      or      initial.gamma = [1, 1.0001]\n"
           "Members run in parallel on --threads N threads (default: all cores); the datasets do not\n"
           "depend on the thread count. Every dataset of a sweep starts with a column named after the\n"
           "swept key.\n\n");
    cl_scene_print_keys(stdout);
}

static void help_dump(void)
{
    printf("usage: chaoslab dump OUT.h5 DATASET [--binary]\n\n"
           "Prints DATASET (e.g. /trajectory) as whitespace-separated columns, first line\n"
           "'# name name ...', every value with 17 significant digits (exact round trip).\n"
           "--binary writes raw little-endian doubles, row by row, without a header; gnuplot reads\n"
           "them with binary format='%%Ndouble' (N = number of columns, see `chaoslab info`).\n");
}

static void help_info(void)
{
    printf("usage: chaoslab info OUT.h5 [--attr NAME]\n\n"
           "Shows the datasets (shape, columns, units) and the root attributes: the scene text,\n"
           "the resolved configuration, method, tolerances, counters, wall time, versions.\n"
           "--attr NAME prints only that root attribute's value (for scripts); --attr /DATASET/NAME\n"
           "one of a dataset's attributes (e.g. /section/max_residual).\n");
}

static void help_plot(void)
{
    printf("usage: chaoslab plot OUT.h5 [-o DIR]\n\n"
           "Renders every figure that fits the datasets in the file with the gnuplot scripts in\n"
           "%s (pngcairo) into DIR (default: the file's directory) and prints their paths.\n"
           "/trajectory gives: time series, phase portrait, energy error (log and linear).\n",
           cl_scripts_dir());
}

static void help_list(void)
{
    printf("usage: chaoslab list\n\nShows systems (parameters with defaults and units), effects, "
           "methods (name, engine, order,\nembedded order, stages, fixed/adaptive), analyses and outputs.\n");
}

/* ---- list ---- */

static int cmd_list(void)
{
    printf("systems:\n");
    for (int s = 0; cl_systems[s]; s++) {
        const struct cl_system *sys = cl_systems[s];
        printf("  %s: %s\n    state: ", sys->name, sys->doc);
        for (int i = 0; i < sys->dim; i++) {
            printf("%s%s [%s]", i ? ", " : "", sys->state_names[i], sys->state_units[i]);
        }
        printf("\n    parameters:\n");
        for (int i = 0; sys->params[i].name; i++) {
            printf("      %-6s = %-8g %-8s %s\n", sys->params[i].name, sys->params[i].def,
                   sys->params[i].unit, sys->params[i].doc);
        }
        if (sys->effects) {
            printf("    effects (effects.NAME = on; off by default, and then not computed):\n");
            for (int i = 0; sys->effects[i].name; i++) {
                printf("      %-8s %s\n", sys->effects[i].name, sys->effects[i].doc);
                for (int j = 0; sys->effects[i].params[j].name; j++) {
                    const struct cl_param *p = &sys->effects[i].params[j];
                    printf("        effects.%-16s = %-6g %-10s %s\n", p->name, p->def, p->unit, p->doc);
                }
            }
        }
    }
    printf("\nmethods (integrator.method = NAME or ALIAS):\n");
    printf("  %-32s %-14s %-10s %5s %5s %6s  %-9s %s\n", "name", "alias", "engine", "order", "embed",
           "stages", "steps", "description");
    for (int i = 0; cl_methods[i].name; i++) {
        const struct cl_method *m = &cl_methods[i];
        char q[8], p[8], st[8];
        snprintf(q, sizeof q, m->engine == CL_ENGINE_CVODE ? "1-%d" : "%d", m->q);
        snprintf(p, sizeof p, "%d", m->p);
        snprintf(st, sizeof st, "%d", m->stages);
        printf("  %-32s %-14s %-10s %5s %5s %6s  %-9s %s\n", m->name, m->alias ? m->alias : "-",
               cl_registry_engine_name(m->engine), q, m->engine == CL_ENGINE_CVODE ? "-" : p,
               m->engine == CL_ENGINE_CVODE ? "-" : st,
               !cl_method_can(m, CL_CAP_FIXED_STEP) ? "adaptive" : cl_method_can(m, CL_CAP_ADAPTIVE) ? "both" : "fixed",
               m->doc);
    }
    printf("  (\"both\": adaptive with rtol/atol, or fixed with integrator.dt. Tables affected by the\n"
           "   SUNDIALS < 6.7 false-FSAL bug get a genuine FSAL stage appended: %s.)\n",
           cl_sundials_has_false_fsal_bug() ? "active, this build links SUNDIALS " SUNDIALS_VERSION
                                            : "not needed with SUNDIALS " SUNDIALS_VERSION);
    printf("\nanalyses:\n"
           "  section      section.surface = \"gamma = 0\", section.direction = up|down|both: Poincare\n"
           "               crossings by ARKODE/CVODE root finding, refined onto the true trajectory\n"
           "  bifurcation  bifurcation.surface, .direction, .record: coordinates at every crossing after\n"
           "               time.transient, one row per crossing, the swept value first\n"
           "  sensitivity  sensitivity.threshold with a sweep of initial states: separation from member 0\n"
           "  lyapunov     lyapunov.exponents = k (tangent-linear system, QR every lyapunov.tau) or\n"
           "               lyapunov.method = two_trajectory (the thesis's method): exponents with errors\n"
           "  sweeps       initial.*, parameters.*, effect parameters, rtol, atol = range(a, b, step) or [v1, ...]\n"
           "  precision    `chaoslab precision SCENE`: work-precision study of methods x tolerances\n");
    printf("\noutputs:\n"
           "  /trajectory   t, state, [work], energy, energy_rel_error, [energy_balance_error] at time.samples times\n"
           "  /section      t, state, direction (+1/-1) at each recorded crossing\n"
           "  /bifurcation  recorded coordinates at each crossing of the bifurcation surface\n"
           "  /separation   t, |x_i(t) - x_0(t)| per sweep member; /sensitivity: when it passed the threshold\n"
           "  /lyapunov     lambda_1..k and error_1..k per member; /lyapunov_history: running estimates\n"
           "  /precision    (chaoslab precision) wall time, RHS evaluations, errors per method and tolerance\n"
           "  (with a sweep every dataset starts with the swept key's value)\n");
    return 0;
}

/* ---- run ---- */

static volatile sig_atomic_t interrupted = 0;

/* First SIGINT/SIGTERM: stop at the next right-hand side evaluation and keep what was computed
 * (marked incomplete). Second: remove the temporary file and exit at once. */
static void on_signal(int sig)
{
    if (interrupted) {
        if (cl_run_tmp[0]) {
            unlink(cl_run_tmp);
        }
        _exit(128 + sig);
    }
    interrupted = 1;
}

struct progress {
    int tty;
    double last;
    double t0;
};

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int on_progress(double frac, void *user)
{
    struct progress *p = user;
    if (interrupted) {
        return 1;
    }
    if (p->tty) {
        double t = wall_now();
        if (t - p->last > 0.25 && t - p->t0 > 1.0) {
            double eta = frac > 0 ? (t - p->t0) * (1 - frac) / frac : 0;
            fprintf(stderr, "\r%s: %5.1f%%  elapsed %.1f s  remaining ~%.0f s   ", prog, 100 * frac,
                    t - p->t0, eta);
            p->last = t;
        }
    }
    return 0;
}

static void human_time(double s, char *buf, size_t len)
{
    if (s < 1e-3) {
        snprintf(buf, len, "%.1f us", s * 1e6);
    } else if (s < 1) {
        snprintf(buf, len, "%.2f ms", s * 1e3);
    } else {
        snprintf(buf, len, "%.2f s", s);
    }
}

static int cmd_run(int argc, char **argv)
{
    const char *scene = NULL, *out = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int nsets = 0, repeats = 1, quiet = 0, threads = 0;
    struct cl_error e = {CL_OK, ""};
    if (!sets) {
        return 1;
    }
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            help_run();
            free(sets);
            return 0;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            if (++i >= argc) {
                free(sets);
                return usage_error("run", "-o needs a file name");
            }
            out = argv[i];
        } else if (strcmp(a, "--set") == 0) {
            if (++i >= argc) {
                free(sets);
                return usage_error("run", "--set needs GROUP.KEY=VALUE");
            }
            sets[nsets++] = argv[i];
        } else if (strncmp(a, "--set=", 6) == 0) {
            sets[nsets++] = a + 6;
        } else if (strcmp(a, "--repeat") == 0) {
            char *end;
            if (++i >= argc || (repeats = (int)strtol(argv[i], &end, 10)) < 1 || *end || repeats > 1000) {
                free(sets);
                return usage_error("run", "--repeat needs a count from 1 to 1000");
            }
        } else if (strcmp(a, "--threads") == 0 || strcmp(a, "-j") == 0) {
            char *end;
            if (++i >= argc || (threads = (int)strtol(argv[i], &end, 10)) < 1 || *end || threads > 1024) {
                free(sets);
                return usage_error("run", "--threads needs a count from 1 to 1024");
            }
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            quiet = 1;
        } else if (a[0] == '-' && a[1]) {
            free(sets);
            return unknown_option("run", a);
        } else if (!scene) {
            scene = a;
        } else {
            free(sets);
            return usage_error("run", "more than one scene given");
        }
    }
    if (!scene) {
        free(sets);
        return usage_error("run", "no scene given");
    }
    struct cl_scene *sc = calloc(1, sizeof *sc);
    if (!sc) {
        free(sets);
        return 1;
    }
    if (cl_scene_load(sc, scene, sets, nsets, &e) != CL_OK) {
        free(sets);
        free(sc);
        return fail(&e);
    }
    free(sets);
    struct progress pr = {isatty(2), 0, wall_now()};
    struct cl_run_opts o = {out, repeats, threads, on_progress, &pr, NULL, NULL, &interrupted};
    struct cl_run_result r;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    enum cl_status st = cl_run_scene(sc, &o, &r, &e);
    if (pr.tty && pr.last > 0) {
        fprintf(stderr, "\r%60s\r", "");
    }
    if (st != CL_OK) {
        cl_scene_free(sc);
        free(sc);
        int code = fail(&e);
        if (e.code == CL_ERR_IO) {
            /* After a failed H5Fclose (disk full) HDF5 1.10's atexit clean-up dereferences the
             * half-closed file and crashes; nothing is left to flush, so leave without it. */
            fflush(stdout);
            fflush(stderr);
            _exit(code);
        }
        return code;
    }
    if (!quiet) {
        const struct cl_method *m = sc->meth;
        char w[32], wmin[32], wmax[32];
        human_time(r.wall, w, sizeof w);
        human_time(r.wall_min, wmin, sizeof wmin);
        human_time(r.wall_max, wmax, sizeof wmax);
        printf("%s: %s\n", prog, scene);
        int seconds = strcmp(sc->sys->time_name, "t") == 0;
        printf("  system    %s, %s = %g .. %g%s", sc->sys->name, sc->sys->time_name,
               sc->t_start, sc->t_end, seconds ? " s" : "");
        if (sc->out_trajectory || sc->sens_threshold > 0) {
            printf(", %ld output times", sc->samples);
        }
        if (sc->transient > 0) {
            printf(", first %g s dropped", sc->transient);
        }
        printf("\n");
        if (sc->sweep_n) {
            printf("  sweep     %s = %s: %d members on %d thread%s\n", sc->sweep_key, sc->sweep_text,
                   r.members, r.threads, r.threads == 1 ? "" : "s");
        }
        printf("  method    %s (%s, order %d", m->name, cl_registry_engine_name(m->engine), m->q);
        if (cl_method_can(m, CL_CAP_EMBEDDED)) {
            printf("(%d)", m->p);
        }
        if (m->stages > 0) {
            printf(", %d stages", m->stages);
        }
        if (sc->dt > 0) {
            printf("), fixed step dt = %g s (rtol and atol are ignored)\n", sc->dt);
        } else {
            printf("), adaptive, rtol = %g, atol = %g\n", sc->rtol, sc->atol);
        }
        if (sc->out_trajectory || sc->sens_threshold > 0) {
            printf("  outputs   %s\n", r.output_note);
        } else {
            const char *comma = strchr(r.output_note, ';');
            printf("  stepping  no trajectory written%s\n", comma ? comma : "");
        }
        if (sc->has_section || sc->has_bif) {
            printf("  crossings %ld found", r.stats.crossings);
            if (sc->has_section) {
                printf("; /section %ld (%s, %s)", r.section_rows, sc->section.text, sc->sect_dir);
            }
            if (sc->has_bif) {
                printf("; /bifurcation %ld (%s, %s)", r.bif_rows, sc->bif.text, sc->bif_dir);
            }
            printf("\n            max |surface(x)| = %.1e after refinement; %ld duplicates dropped, %ld direction breaks, "
                   "%ld tangencies rejected\n", r.max_residual, r.duplicates, r.direction_breaks, r.stats.grazing);
            if (!cl_method_can(sc->meth, CL_CAP_ROOT_FINDING)) {
                printf("            GSL: crossings by step-end sign changes; %ld steps had an extremum of the surface function\n"
                       "            without a sign change and may hide a pair of crossings (ARKODE methods split such steps)\n",
                       r.stats.suspect);
            }
        }
        if (sc->lyap_k > 0) {
            printf("  lyapunov  %s, tau = %g s, %s basis%s, counted %.6g s%s:\n            ", sc->lyap_method,
                   sc->lyap_tau, sc->lyap_basis, sc->sweep_n ? " (member 0)" : "", r.lyap_time,
                   isnan(r.t_stopped) ? "" : " (stopped early: target error reached)");
            double sum = 0;
            for (int i = 0; i < sc->lyap_k; i++) {
                printf("%slambda_%d = %+.6f +- %.1e", i ? ", " : "", i + 1, r.lambda[i], r.lambda_err[i]);
                sum += r.lambda[i];
            }
            printf(" 1/s\n");
            if (sc->lyap_k == sc->sys->dim) {
                printf("            sum = %+.3e 1/s (the mean trace of J)\n", sum);
            }
            if (sc->sweep_n) {
                printf("            lambda_1 over the %d members: %+.6f .. %+.6f 1/s (largest at %s = %.6g); see /lyapunov\n",
                       r.members, r.lyap1_min, r.lyap1_max, sc->sweep_key, sc->sweep_values[r.lyap1_argmax]);
            }
        }
        if (sc->sens_threshold > 0) {
            if (isnan(r.sens_first_t)) {
                printf("  separation never reached %g for %d member(s) (see /sensitivity)\n", sc->sens_threshold, r.sens_n);
            } else {
                printf("  separation passed %g first at t = %.6g s (%d member(s) compared; /separation, /sensitivity)\n",
                       sc->sens_threshold, r.sens_first_t, r.sens_n);
            }
        }
        printf("  counters  %ld steps, %ld attempts, %ld rejected, %ld RHS evaluations", r.stats.steps,
               r.stats.attempts, r.stats.failed, r.stats.rhs_evals);
        if (r.stats.jac_evals) {
            printf(", %ld Jacobians", r.stats.jac_evals);
        }
        printf("\n");
        if (!isnan(r.e0)) {
            char over[96];
            snprintf(over, sizeof over, "%s%s%s%s%s", sc->out_trajectory ? "outputs" : "",
                     sc->out_trajectory && (sc->has_section || sc->has_bif) ? ", " : "",
                     sc->has_section || sc->has_bif ? "crossings" : "",
                     sc->lyap_k > 0 && (sc->out_trajectory || sc->has_section || sc->has_bif) ? ", " : "",
                     sc->lyap_k > 0 ? "re-orthonormalisations" : "");
            if (sc->sweep_n) {
                printf("  energy    max |E - E0|/|E0| = %.3e over the %s of all members (absolute where E0 = 0)\n",
                       r.max_rel_energy_error, over);
            } else {
                printf("  energy    E0 = %.15g J, max |E - E0|%s = %.3e over the %s\n", r.e0,
                       r.e0 != 0 ? "/|E0|" : " (E0 = 0: absolute)", r.max_rel_energy_error, over);
            }
        }
        if (sc->out_work) {
            printf("  balance   max |E - E0 - W| = %.3e J (work of damping and drive integrated)\n",
                   r.max_balance_error);
        }
        if (repeats > 1) {
            printf("  wall time %s (median of %d runs; min %s, max %s)\n", w, repeats, wmin, wmax);
        } else {
            printf("  wall time %s (one run; --repeat N for a median)\n", w);
        }
        printf("  wrote     %s", out ? out : sc->out_file);
        if (sc->out_trajectory) {
            printf(" (/trajectory %ld rows)", r.rows);
        }
        printf("\n");
    }
    cl_scene_free(sc);
    free(sc);
    return 0;
}

/* ---- precision ---- */

static void help_precision(void)
{
    printf("usage: chaoslab precision SCENE [--methods M,M,...] [--tols T,T,...] [--dts D,D,...] [--repeat N]\n"
           "                            [--set GROUP.KEY=VALUE]... [-o OUT.h5]\n\n"
           "A work-precision study on the scene's trajectory: every adaptive method at every tolerance\n"
           "(rtol = atol), every fixed-step method at every step, N timed repeats interleaved across all\n"
           "configurations. Errors against a reference at 1e-13 (dop853; gsl_rk8pd beside it gives the\n"
           "reference's own error: smaller errors are marked not resolved), measured up to the horizon\n"
           "where the two references agree to 1e-9 (chaotic orbits). Prints the table and the cheapest\n"
           "method per error target (the Pareto front); writes /precision (default SCENE_precision.h5).\n"
           "The lists and the repeats come from the scene's [precision] keys (precision.methods, .tols, .dts,\n"
           ".repeats; see `chaoslab run --help` for their defaults); the options override them.\n");
}

static int split_list(const char *arg, char parts[][64], int max)
{
    int n = 0;
    const char *b = arg;
    for (const char *p = arg;; p++) {
        if (*p == ',' || !*p) {
            if (n < max && p > b && p - b < 64) {
                snprintf(parts[n++], 64, "%.*s", (int)(p - b), b);
            }
            if (!*p) {
                break;
            }
            b = p + 1;
        }
    }
    return n;
}

static int cmd_precision(int argc, char **argv)
{
    const char *scene = NULL, *out = NULL, *mlist = NULL, *tlist = NULL, *dlist = NULL; /* NULL: the scene's */
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int nsets = 0, repeats = 0;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            help_precision();
            free(sets);
            return 0;
        } else if ((strcmp(a, "--methods") == 0 || strcmp(a, "--tols") == 0 || strcmp(a, "--dts") == 0 ||
                    strcmp(a, "-o") == 0 || strcmp(a, "--set") == 0 || strcmp(a, "--repeat") == 0) && i + 1 >= argc) {
            free(sets);
            return usage_error("precision", "an option lacks its value");
        } else if (strcmp(a, "--methods") == 0) {
            mlist = argv[++i];
        } else if (strcmp(a, "--tols") == 0) {
            tlist = argv[++i];
        } else if (strcmp(a, "--dts") == 0) {
            dlist = argv[++i];
        } else if (strcmp(a, "-o") == 0) {
            out = argv[++i];
        } else if (strcmp(a, "--set") == 0) {
            sets[nsets++] = argv[++i];
        } else if (strcmp(a, "--repeat") == 0) {
            repeats = atoi(argv[++i]);
            if (repeats < 1 || repeats > 64) {
                free(sets);
                return usage_error("precision", "--repeat needs a count from 1 to 64");
            }
        } else if (a[0] == '-' && a[1]) {
            free(sets);
            return unknown_option("precision", a);
        } else if (!scene) {
            scene = a;
        } else {
            free(sets);
            return usage_error("precision", "more than one scene given");
        }
    }
    if (!scene) {
        free(sets);
        return usage_error("precision", "no scene given");
    }
    struct cl_scene *sc = calloc(1, sizeof *sc);
    struct cl_precision_opts *po = calloc(1, sizeof *po);
    struct cl_precision *res = calloc(1, sizeof *res);
    if (!sc || !po || !res || cl_scene_load(sc, scene, sets, nsets, &e) != CL_OK) {
        free(sets);
        free(po);
        free(res);
        int rc = sc ? fail(&e) : 1;
        free(sc);
        return rc;
    }
    free(sets);
    mlist = mlist ? mlist : sc->prec_methods;
    tlist = tlist ? tlist : sc->prec_tols;
    dlist = dlist ? dlist : sc->prec_dts;
    repeats = repeats ? repeats : (int)sc->prec_repeats;
    char ms[32][64], ts[32][64], ds[32][64];
    int nm = split_list(mlist, ms, 32), nt = split_list(tlist, ts, 32), nd = split_list(dlist, ds, 32);
    for (int i = 0; i < nm; i++) {
        const struct cl_method *me = cl_registry_method(ms[i]);
        if (!me) {
            fprintf(stderr, "%s precision: --methods: unknown method '%s' (expected one of %s)\n", prog, ms[i],
                    cl_registry_method_list());
            cl_scene_free(sc);
            free(sc);
            free(po);
            free(res);
            return 2;
        }
        /* a method without an error estimate of its own is studied at fixed steps */
        int fixed = cl_method_can(me, CL_CAP_FIXED_STEP) && !cl_method_can(me, CL_CAP_EMBEDDED);
        for (int j = 0; j < (fixed ? nd : nt) && po->nruns < CL_PRECISION_MAX; j++) {
            char why[128];
            double v;
            if (cl_expr_eval(fixed ? ds[j] : ts[j], &v, why, sizeof why) != 0 || !(v > 0)) {
                fprintf(stderr, "%s precision: '%s' is not a positive number (%s)\n", prog, fixed ? ds[j] : ts[j], why);
                cl_scene_free(sc);
                free(sc);
                free(po);
                free(res);
                return 2;
            }
            po->methods[po->nruns] = me;
            po->values[po->nruns] = v;
            po->fixed[po->nruns++] = fixed;
        }
    }
    po->repeats = repeats;
    po->ref_tol = 1e-13;
    po->ref_agree = 1e-9;
    struct progress pr = {isatty(2), 0, wall_now()};
    po->progress = on_progress;
    po->progress_user = &pr;
    po->interrupt = &interrupted;
    signal(SIGINT, on_signal);
    char path[CL_PATH_MAX + 32];
    if (out) {
        snprintf(path, sizeof path, "%s", out);
    } else {
        snprintf(path, sizeof path, "%.*s_precision.h5", (int)strlen(sc->out_file) - 3, sc->out_file);
    }
    if (cl_precision_study(sc, po, res, &e) != CL_OK || cl_precision_write(path, sc, res, &e) != CL_OK) {
        cl_scene_free(sc);
        free(sc);
        free(po);
        free(res);
        return fail(&e);
    }
    printf("%s precision: %s, t = %g .. %g s, %ld output times, %d repeats (interleaved)\n", prog, scene, sc->t_start,
           sc->t_end, sc->samples, res->repeats);
    printf("  reference: dop853 at 1e-13, its own error %.2e (|dop853 - gsl_rk8pd|); errors measured up to t = %g%s\n",
           res->ref_error, res->horizon, res->horizon < sc->t_end ? " (beyond it the references disagree: chaos)" : "");
    printf("  one RHS evaluation: %.1f ns (tight loop); floor = RHS evaluations x that\n", res->rhs_ns);
    if (sc->has_section) {
        printf("  section points: each of the reference's crossings against the nearest in time, max |dt|, |dx| "
               "(reference's own: %.2e, %ld unmatched)\n",
               res->ref_sect_error, res->ref_sect_missed);
    }
    printf("\n");
    printf("  %-30s %-9s %10s %10s %9s %8s %9s %9s %10s %9s\n", "method", "tol / dt", "wall ms", "floor ms", "RHS", "steps",
           "rejected", "err_max", "err_end", "|dE/E0|");
    for (int j = 0; j < res->nruns; j++) {
        const struct cl_precision_run *r = &res->runs[j];
        if (r->failed) {
            printf("  %-30s %-9.1e failed: %.80s\n", r->method->name, r->tol, r->why);
            continue;
        }
        printf("  %-30s %-9.1e %10.3f %10.3f %9ld %8ld %9ld %9.2e%s %10.2e %9.2e", r->method->name, r->tol,
               r->wall * 1e3, r->floor * 1e3, r->stats.rhs_evals, r->stats.steps, r->stats.failed, r->err_max,
               r->resolved ? " " : "*", r->err_end, r->max_de);
        if (sc->has_section) {
            printf("   section %.2e (%ld points", r->sect_err, r->sect_count);
            printf(r->sect_missed ? ", %ld unmatched)" : ")", r->sect_missed);
        }
        printf("\n");
    }
    printf("  (* not resolved: below the reference's own error)\n\n  cheapest per error target (Pareto front, median wall time):\n");
    for (int d = 3; d <= 12; d++) {
        double target = pow(10.0, -d);
        int best = -1;
        for (int j = 0; j < res->nruns; j++) {
            const struct cl_precision_run *r = &res->runs[j];
            if (!r->failed && r->err_max <= target && (best < 0 || r->wall < res->runs[best].wall)) {
                best = j;
            }
        }
        if (best >= 0) {
            printf("    err <= 1e-%02d: %-30s at %-8.1e %8.3f ms\n", d, res->runs[best].method->name, res->runs[best].tol,
                   res->runs[best].wall * 1e3);
        } else {
            printf("    err <= 1e-%02d: none of the runs\n", d);
        }
    }
    printf("  wrote %s (/precision)\n", path);
    cl_scene_free(sc);
    free(sc);
    free(po);
    free(res);
    return 0;
}

/* ---- dump, info ---- */

static int cmd_dump(int argc, char **argv)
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
            return unknown_option("dump", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else if (!ds) {
            ds = argv[i];
        } else {
            return usage_error("dump", "too many arguments");
        }
    }
    if (!file || !ds) {
        return usage_error("dump", "expected OUT.h5 DATASET");
    }
    if (cl_h5_dump(file, ds, binary, stdout, &e) != CL_OK) {
        return fail(&e);
    }
    return 0;
}

static int cmd_info(int argc, char **argv)
{
    const char *file = NULL, *attr = NULL;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_info();
            return 0;
        } else if (strcmp(argv[i], "--attr") == 0 || strcmp(argv[i], "-a") == 0) {
            if (++i >= argc) {
                return usage_error("info", "--attr needs a name");
            }
            attr = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return unknown_option("info", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else {
            return usage_error("info", "too many arguments");
        }
    }
    if (!file) {
        return usage_error("info", "expected OUT.h5");
    }
    enum cl_status st = attr ? cl_h5_print_attr(file, attr, stdout, &e) : cl_h5_info(file, stdout, &e);
    return st == CL_OK ? 0 : fail(&e);
}

/* ---- plot ---- */

static int self_path(char *buf, size_t len)
{
    ssize_t n = readlink("/proc/self/exe", buf, len - 1);
    if (n <= 0) {
        return -1;
    }
    buf[n] = '\0';
    return 0;
}

/* Run gnuplot on one script with the given variables; returns its exit status. */
static int run_gnuplot(const char *script, const char *vars)
{
    pid_t pid = fork();
    if (pid < 0) {
        return -1;
    }
    if (pid == 0) {
        FILE *nul = freopen("/dev/null", "r", stdin);
        (void)nul;
        execlp("gnuplot", "gnuplot", "-e", vars, script, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) {
        return -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int cmd_plot(int argc, char **argv)
{
    const char *file = NULL, *dir = NULL;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_plot();
            return 0;
        } else if (strcmp(argv[i], "-o") == 0) {
            if (++i >= argc) {
                return usage_error("plot", "-o needs a directory");
            }
            dir = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return unknown_option("plot", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else {
            return usage_error("plot", "too many arguments");
        }
    }
    if (!file) {
        return usage_error("plot", "expected OUT.h5");
    }
    char list[4096], self[CL_PATH_MAX], outdir[CL_PATH_MAX], stem[CL_PATH_MAX];
    if (cl_h5_list(file, list, sizeof list, &e) != CL_OK) {
        return fail(&e);
    }
    if (strchr(file, '\'') || (dir && strchr(dir, '\''))) {
        return usage_error("plot", "paths with a single quote are not supported");
    }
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
            fprintf(stderr, "%s plot: %s: cannot create the directory: %s\n", prog, dir, strerror(errno));
            return 1;
        }
    } else {
        snprintf(outdir, sizeof outdir, "%.*s", base == file ? 1 : (int)(base - file - 1),
                 base == file ? "." : file);
    }
    static const struct {
        const char *dataset, *script, *suffix;
    } figs[] = {
        {"/trajectory", "timeseries.gp", "timeseries"},
        {"/trajectory", "phase.gp", "phase"},
        {"/trajectory", "energy.gp", "energy"},
    };
    int made = 0, failed = 0;
    /* The energy figure needs an energy column (systems without an energy have none). */
    FILE *cols = NULL;
    char *colbuf = NULL;
    size_t collen = 0;
    int has_energy = 0;
    if ((cols = open_memstream(&colbuf, &collen)) != NULL) {
        struct cl_error e2 = {CL_OK, ""};
        cl_h5_print_columns(file, "/trajectory", cols, &e2);
        fclose(cols);
        has_energy = colbuf && strstr(colbuf, " energy") != NULL;
        free(colbuf);
    }
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; i++) {
        char needle[160];
        snprintf(needle, sizeof needle, "%s", figs[i].dataset);
        int found = 0;
        for (char *l = list; l && *l;) {
            char *nl = strchr(l, '\n');
            size_t n = nl ? (size_t)(nl - l) : strlen(l);
            if (n == strlen(needle) && strncmp(l, needle, n) == 0) {
                found = 1;
            }
            l = nl ? nl + 1 : NULL;
        }
        if (!found || (strcmp(figs[i].suffix, "energy") == 0 && !has_energy)) {
            continue;
        }
        char script[CL_PATH_MAX + 64], png[3 * CL_PATH_MAX], vars[6 * CL_PATH_MAX];
        snprintf(script, sizeof script, "%s/%s", cl_scripts_dir(), figs[i].script);
        snprintf(png, sizeof png, "%s/%s_%s.png", outdir, stem, figs[i].suffix);
        snprintf(vars, sizeof vars, "cl='%s'; file='%s'; out='%s'", self, file, png);
        int rc = run_gnuplot(script, vars);
        if (rc == 0) {
            printf("%s\n", png);
            made++;
        } else {
            fprintf(stderr, "%s plot: gnuplot failed on %s (status %d)\n", prog, script, rc);
            failed++;
        }
    }
    if (!made && !failed) {
        fprintf(stderr, "%s plot: %s has no dataset a figure is made from\n", prog, file);
        return 1;
    }
    return failed ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        help_main();
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        help_main();
        return 0;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
        printf("chaoslab %s\n%s\n", cl_version(), cl_versions_libs());
        return 0;
    }
    if (strcmp(cmd, "run") == 0) {
        return cmd_run(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "dump") == 0) {
        return cmd_dump(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "precision") == 0) {
        return cmd_precision(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "info") == 0) {
        return cmd_info(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "plot") == 0) {
        return cmd_plot(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "list") == 0) {
        if (argc > 2 && (strcmp(argv[2], "--help") == 0 || strcmp(argv[2], "-h") == 0)) {
            help_list();
            return 0;
        }
        return cmd_list();
    }
    char msg[256];
    snprintf(msg, sizeof msg, "unknown command '%s' (expected run, dump, info, plot or list)", cmd);
    return usage_error(NULL, msg);
}
