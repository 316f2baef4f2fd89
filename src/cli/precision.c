/* precision.c - `chaoslab precision`: options, the study (precision.c), its table and the
 * cheapest method per error target. */
#include "cli/cli.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* ---- precision ---- */

static void describe_precision(FILE *f)
{
    fprintf(f, "A work-precision study on the scene's trajectory: every adaptive method at every tolerance\n"
           "(rtol = atol), every fixed-step method at every step, N timed repeats interleaved across all\n"
           "configurations. Errors against a reference at 1e-13 (dop853; gsl_rk8pd beside it gives the\n"
           "reference's own error: smaller errors are marked not resolved), measured up to the horizon\n"
           "where the two references agree to 1e-9 (chaotic orbits). Prints the table and the cheapest\n"
           "method per error target (the Pareto front); writes /precision (default SCENE_precision.h5).\n"
           "The lists and the repeats come from the scene's [precision] keys (precision.methods, .tols, .dts,\n"
           ".controllers, .repeats; see `chaoslab run --help` for their defaults); the options override them.\n"
           "With controllers (integrator.controller's names), every ARKODE ERK method runs at every tolerance\n"
           "with each of them, and its rows name method and controller; the other methods run once.\n");
}

/* What the options of precision set (NULL, 0: the scene's precision.* key). */
struct precision_args {
    const char *mlist, *tlist, *dlist, *clist; /* --methods, --tols, --dts, --controllers: comma-separated */
    int repeats;                               /* --repeat N, 1 .. 64 */
    struct cl_cli_sets sets;                   /* --set values, in their order */
    const char *out;                           /* -o OUT.h5 (default: SCENE_precision.h5) */
};

/* --repeat N: a count from 1 to 64 (read as atoi does: "3x" is 3). */
static int take_repeat(const struct cl_cli_take *t)
{
    int *repeats = t->slot;
    *repeats = atoi(t->value);
    if (*repeats < 1 || *repeats > 64) {
        return cl_cli_usage(t->cmd, "--repeat needs a count from 1 to 64");
    }
    return 0;
}

#define PRECISION_AT(field) .at = offsetof(struct precision_args, field), .missing = "an option lacks its value"
static const struct cl_cli_option precision_options[] = {
    {"--methods", "M,M,...", "the methods compared (precision.methods)", 0, .take = cl_cli_take_string,
     PRECISION_AT(mlist)},
    {"--tols", "T,T,...", "the tolerances of the adaptive methods, rtol = atol (precision.tols)", 0,
     .take = cl_cli_take_string, PRECISION_AT(tlist)},
    {"--dts", "D,D,...", "the steps of the fixed-step methods (precision.dts)", 0, .take = cl_cli_take_string,
     PRECISION_AT(dlist)},
    {"--repeat", "N", "timed repeats of every configuration, 1 .. 64 (precision.repeats)", 0, .take = take_repeat,
     PRECISION_AT(repeats)},
    {"--controllers", "C,C,...", "the step-size controllers of the ARKODE ERK methods (precision.controllers)", 0,
     .take = cl_cli_take_string, PRECISION_AT(clist)},
    {"--set", "GROUP.KEY=VALUE", "a scene key's value, read like a value in the file", 1, .take = cl_cli_take_set,
     PRECISION_AT(sets)},
    {"-o", "OUT.h5", "the file to write (default: SCENE_precision.h5)", 0, .take = cl_cli_take_string, PRECISION_AT(out)},
    {.flag = NULL},
};
#undef PRECISION_AT

const struct cl_cli_command cl_cli_command_precision = {
    .name = "precision", .operands = "SCENE", .brief = "work-precision study: error against cost",
    .run = cl_cli_precision, .describe = describe_precision, .options = precision_options,
};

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

/* A row's name: the method as requested, and its controller when the study compares controllers. */
static void row_label(const struct cl_precision *res, const struct cl_precision_run *r, char *buf, size_t len)
{
    if (res->by_controller) {
        snprintf(buf, len, "%s %s", r->name, cl_controller_name(r->controller));
    } else {
        snprintf(buf, len, "%s", r->name);
    }
}

/* The study's table, the reference's own error and the cheapest method per error target. */
static void print_study(const struct cl_scene *sc, const struct cl_precision *res, const char *scene,
                        const char *path)
{
    int pinned_any = 0;
    printf("%s precision: %s, t = %g .. %g s, %ld output times, %d repeats (interleaved)\n", cl_cli_prog, scene, sc->t_start,
           sc->t_end, sc->samples, res->repeats);
    printf("  reference: dop853 at 1e-13, its own error %.2e (|dop853 - gsl_rk8pd|); errors measured up to t = %g%s\n",
           res->ref_error, res->horizon, res->horizon < sc->t_end ? " (beyond it the references disagree: chaos)" : "");
    printf("  one RHS evaluation: %.1f ns (tight loop); floor = RHS evaluations x that\n", res->rhs_ns);
    if (!sc->conservative) {
        printf("  energy: effects do work, so E changes; every run integrates the work W too and |E-E0-W| [J] is its\n"
               "          energy error (the balance)\n");
    }
    if (sc->has_section) {
        printf("  section points: each of the reference's crossings against the nearest in time, max |dt|, |dx| "
               "(reference's own: %.2e, %ld unmatched)\n",
               res->ref_sect_error, res->ref_sect_missed);
    }
    printf("\n");
    printf("  %-30s %-9s %10s %10s %9s %8s %9s %9s %10s %9s\n", "method", "tol / dt", "wall ms", "floor ms", "RHS", "steps",
           "rejected", "err_max", "err_end", sc->conservative ? "|dE/E0|" : "|E-E0-W|");
    for (int j = 0; j < res->nruns; j++) {
        const struct cl_precision_run *r = &res->runs[j];
        char label[96];
        row_label(res, r, label, sizeof label);
        if (r->failed) {
            printf("  %-30s %-9.1e failed: %.80s\n", label, r->tol, r->why);
            continue;
        }
        /* about one step per output interval: the outputs, not the tolerance, set the steps */
        int pinned = (double)r->stats.steps <= 1.05 * (double)(sc->samples - 1);
        pinned_any |= pinned;
        printf("  %-30s %-9.1e %10.3f %10.3f %9ld %7ld%s %9ld %9.2e%s %10.2e %9.2e", label, r->tol,
               r->wall * 1e3, r->floor * 1e3, r->stats.rhs_evals, r->stats.steps, pinned ? "=" : " ", r->stats.failed,
               r->err_max, r->resolved ? " " : "*", r->err_end, r->max_de);
        if (sc->has_section) {
            printf("   section %.2e (%ld points", r->sect_err, r->sect_count);
            printf(r->sect_missed ? ", %ld unmatched)" : ")", r->sect_missed);
        }
        printf("\n");
    }
    printf("  (* not resolved: below the reference's own error)\n");
    if (pinned_any) {
        printf("  (= at most 5 %% more steps than output intervals: the steps are pinned to the %ld outputs (exact\n"
               "     stops), so a looser tolerance cannot take fewer steps and rows at different tolerances coincide)\n",
               sc->samples);
    }
    printf("\n  cheapest per error target (Pareto front, median wall time; resolved rows only):\n");
    for (int d = 3; d <= 12; d++) {
        double target = pow(10.0, -d);
        int best = -1;
        for (int j = 0; j < res->nruns; j++) {
            const struct cl_precision_run *r = &res->runs[j];
            if (!r->failed && r->resolved && r->err_max <= target && (best < 0 || r->wall < res->runs[best].wall)) {
                best = j;
            }
        }
        if (best >= 0) {
            char label[96];
            row_label(res, &res->runs[best], label, sizeof label);
            printf("    err <= 1e-%02d: %-30s at %-8.1e %8.3f ms\n", d, label, res->runs[best].tol,
                   res->runs[best].wall * 1e3);
        } else if (target < res->ref_error) {
            printf("    err <= 1e-%02d: not measurable (below the reference's own error %.2e)\n", d, res->ref_error);
        } else {
            printf("    err <= 1e-%02d: none of the runs\n", d);
        }
    }
    printf("  wrote %s (/precision)\n", path);
}

/* The runs of the study into po: every method of ms at every tolerance of ts (an adaptive one; an
 * ARKODE ERK one with each controller of ctrl) or every step of ds (a fixed-step one). Returns 0, or
 * 2 after a message (an unknown method, one that cannot use relaxation, a value not positive). */
static int add_runs(const struct cl_scene *sc, struct cl_precision_opts *po, char ms[][64], int nm, char ts[][64],
                    int nt, char ds[][64], int nd, const int *ctrl, int nc)
{
    for (int i = 0; i < nm; i++) {
        /* NAME+relaxation: the method with relaxation RK (a conservative scene, a method that can) */
        char base[64];
        const char *plus = strstr(ms[i], "+relaxation");
        int relax = plus && plus[strlen("+relaxation")] == '\0';
        snprintf(base, sizeof base, "%.*s", relax ? (int)(plus - ms[i]) : (int)strlen(ms[i]), ms[i]);
        const struct cl_method *me = cl_registry_method(base);
        struct cl_system_about sy;
        cl_system_describe(sc->sys, &sy);
        if (me && relax && (!cl_method_can(me, CL_CAP_RELAXATION) || !sc->conservative || !sy.has_grad)) {
            fprintf(stderr, "%s precision: --methods: %s: %s (expected a method `chaoslab list` marks in its relax "
                    "column, on a scene without damping or drive)\n", cl_cli_prog, ms[i],
                    !cl_method_can(me, CL_CAP_RELAXATION) ? "this method cannot use relaxation"
                                                          : "the scene's energy is not conserved, or has no gradient");
            return 2;
        }
        if (!me) {
            fprintf(stderr, "%s precision: --methods: unknown method '%s' (expected one of %s, each optionally +relaxation)\n", cl_cli_prog, ms[i],
                    cl_registry_method_list());
            return 2;
        }
        /* a method without an error estimate of its own is studied at fixed steps */
        int fixed = cl_method_can(me, CL_CAP_FIXED_STEP) && !cl_method_can(me, CL_CAP_EMBEDDED);
        int erk = cl_method_can(me, CL_CAP_CONTROLLER) && !fixed;
        for (int c = 0; c < (erk ? nc : 1); c++)
        for (int j = 0; j < (fixed ? nd : nt) && po->nruns < CL_PRECISION_MAX; j++) {
            char why[128];
            double v;
            if (cl_expr_eval(fixed ? ds[j] : ts[j], &v, why, sizeof why) != 0 || !(v > 0)) {
                fprintf(stderr, "%s precision: '%s' is not a positive number (%s)\n", cl_cli_prog, fixed ? ds[j] : ts[j], why);
                return 2;
            }
            po->names[po->nruns] = ms[i]; /* as the user wrote it: name or alias */
            po->methods[po->nruns] = me;
            po->values[po->nruns] = v;
            po->controllers[po->nruns] = erk ? ctrl[c] : CL_CTRL_NONE;
            po->relax[po->nruns] = relax;
            po->fixed[po->nruns++] = fixed;
        }
    }
    return 0;
}

int cl_cli_precision(int argc, char **argv)
{
    const char *scene;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    struct precision_args a = {.sets = {sets, 0, argc + 1}};
    struct cl_error e = {CL_OK, ""};
    int n, prc = sets ? cl_cli_parse(&cl_cli_command_precision, argc, argv, &a, &scene, 1, &n, "more than one scene given")
                      : 1;
    if (prc >= 0 || n < 1) {
        free(sets);
        return prc >= 0 ? prc : cl_cli_usage("precision", "no scene given");
    }
    const char *out = a.out, *mlist = a.mlist, *tlist = a.tlist, *dlist = a.dlist, *clist = a.clist;
    int nsets = a.sets.n, repeats = a.repeats;
    struct cl_scene *sc = calloc(1, sizeof *sc);
    struct cl_precision_opts *po = calloc(1, sizeof *po);
    struct cl_precision *res = calloc(1, sizeof *res);
    if (!sc || !po || !res || cl_scene_load(sc, scene, sets, nsets, &e) != CL_OK) {
        free(sets);
        free(po);
        free(res);
        int rc = sc ? cl_cli_fail(&e) : 1;
        free(sc);
        return rc;
    }
    free(sets);
    mlist = mlist ? mlist : sc->precision_methods;
    tlist = tlist ? tlist : sc->precision_tols;
    dlist = dlist ? dlist : sc->precision_dts;
    repeats = repeats ? repeats : (int)sc->precision_repeats;
    clist = clist ? clist : sc->precision_controllers;
    char ms[32][64], ts[32][64], ds[32][64], cs[16][64];
    int nm = split_list(mlist, ms, 32), nt = split_list(tlist, ts, 32), nd = split_list(dlist, ds, 32);
    int nc = split_list(clist, cs, 16), ctrl[16];
    for (int i = 0; i < nc; i++) {
        ctrl[i] = cl_controller_find(cs[i]);
        if (ctrl[i] < 0) {
            fprintf(stderr, "%s precision: --controllers: unknown step controller '%s' (expected some of "
                    "default, pid, pi, i, expgus, impgus, imexgus, soderlind)\n", cl_cli_prog, cs[i]);
            cl_scene_free(sc);
            free(sc);
            free(po);
            free(res);
            return 2;
        }
    }
    po->by_controller = nc > 0;
    if (nc == 0) { /* the scene's controller, or the default where the scene's method is not an ERK one */
        ctrl[nc++] = cl_method_can(sc->meth, CL_CAP_CONTROLLER) && sc->dt <= 0.0 ? sc->ctrl : CL_CTRL_DEFAULT;
    }
    memcpy(po->soderlind, sc->soderlind, sizeof po->soderlind);
    if (add_runs(sc, po, ms, nm, ts, nt, ds, nd, ctrl, nc) != 0) {
        cl_scene_free(sc);
        free(sc);
        free(po);
        free(res);
        return 2;
    }
    po->repeats = repeats;
    po->ref_tol = 1e-13;
    po->ref_agree = 1e-9;
    struct cl_cli_progress pr = {.tty = isatty(2), .t0 = cl_cli_now()};
    po->progress = cl_cli_progress;
    po->progress_user = &pr;
    po->interrupt = &cl_cli_interrupted;
    signal(SIGINT, cl_cli_on_signal);
    char path[CL_PATH_MAX + 32];
    if (out) {
        snprintf(path, sizeof path, "%s", out);
    } else {
        snprintf(path, sizeof path, "%.*s_precision.h5", (int)strlen(sc->output_file) - 3, sc->output_file);
    }
    if (cl_output_check(path, &e) != CL_OK) { /* before the study, not after it */
        cl_scene_free(sc);
        free(sc);
        free(po);
        free(res);
        return cl_cli_fail(&e);
    }
    if (cl_precision_study(sc, po, res, &e) != CL_OK || cl_precision_write(path, sc, res, &e) != CL_OK) {
        cl_scene_free(sc);
        free(sc);
        free(po);
        free(res);
        return cl_cli_fail(&e);
    }
    print_study(sc, res, scene, path);
    cl_scene_free(sc);
    free(sc);
    free(po);
    free(res);
    return 0;
}

