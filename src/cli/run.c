/* cli/run.c - `chaoslab run`: options, the run, and the summary it prints (what was computed,
 * how accurately, at what cost). */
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
#include <sundials/sundials_config.h>

static void describe_run(FILE *f)
{
    fprintf(f, "Integrates the scene and writes an HDF5 file (default: output.file, else SCENE's name\n"
           "with .h5). The file is written under a temporary name and renamed into place on\n"
           "success only: a failed run leaves an existing file untouched. --set values are read\n"
           "exactly like values in the file (expressions such as 3*pi/4 work). --repeat N times the\n"
           "integration N times and records the median, min and max wall time. Progress (t = X of T s,\n"
           "simulated seconds per wall second, time left; a sweep's members) goes to stderr when it is a\n"
           "terminal (every 0.25 s after the first second), else a line a minute after the first minute;\n"
           "CHAOSLAB_PROGRESS_EVERY=S reports every S seconds from the start instead (0: at every output\n"
           "time, crossing, stop or member).\n"
           "Before integrating, chaoslab computes what the run will write: the rows of every dataset (from\n"
           "time.samples, lyapunov.tau, chaos.tau, section.period and the members; crossings of a surface\n"
           "are not known in advance), the file's size, a sweep's journal, and the rows held in memory. A\n"
           "run whose file and journal exceed the free space of the target's file system, or whose rows\n"
           "exceed the available memory, is refused (exit 2, nothing written, an existing file untouched)\n"
           "with one message naming the keys. The estimate goes to stderr before runs that write more than\n"
           "100 MB or hold more than 1 GB (not with --quiet); the summary's `wrote` line gives the size\n"
           "written next to it. --dry-run prints the plan and its cost and writes nothing (exit 0, or 2\n"
           "when the run would be refused).\n"
           "--verify (verify.on = on) integrates every member a second time with an independent\n"
           "reference (another method, 100x tighter tolerance), writes the difference over time\n"
           "(/verify) and reports the trust horizon: the first output time where the two differ by\n"
           "more than verify.threshold.\n"
           "A sweep gives a numeric key a list or a range instead of a value:\n"
           "  initial.gamma = range(0, pi, 0.01)      or      initial.gamma = [1, 1.0001]\n"
           "Up to %d keys may be swept: the members are the grid of every combination (at most %d),\n"
           "in row-major order of the keys as the scene gives them (the first varies slowest).\n"
           "Members run in parallel on --threads N threads (default: all cores); the datasets do not\n"
           "depend on the thread count. Every dataset of a sweep starts with one column per swept key,\n"
           "named after it, in that order. A sweep keeps its finished members in OUT.resume as it goes\n"
           "(removed when it completes); after a kill (SIGTERM, SIGINT) or a failure, --resume computes\n"
           "only the missing members, and the file equals an uninterrupted run's. A failing member stops\n"
           "the sweep (exit 1, OUT.incomplete.h5); with sweep.on_failure = record it is listed in /failures\n"
           "and the sweep goes on (exit 0). Built with MPI,\n"
           "`mpirun -np R chaoslab run SCENE` spreads the members over R processes, each on its --threads;\n"
           "rank 0 prints and writes the same datasets (see the README).\n\n"
           "A system written in the scene (`chaoslab show SCENE` prints what chaoslab derives from it):\n"
           "  system = lagrangian  [lagrangian] coordinates = q1, q2 (velocities q1_dot, q2_dot; the state is\n"
           "                       q1, q1_dot, q2, q2_dot) and L = ..., or T = ... and V = ..., or point masses\n"
           "                       [mass.NAME] m = ..., x = ..., y = ... (z = ... optional) in the coordinates\n"
           "                       with V = ...; [initial] gives every coordinate (velocities default to 0)\n"
           "  system = ode         [equations] NAME = its time derivative, one line per state variable, in\n"
           "                       state order; [initial] gives each; optional [invariant] energy = ...\n"
           "  both                 [parameters] NAME = value; [units] NAME = unit (state, parameters, energy);\n"
           "                       effects [effect.NAME], on only with effects.NAME = on (then compiled in):\n"
           "                       Lagrangian R = Rayleigh function, Q.COORD = generalized force, V = potential;\n"
           "                       ODE STATE = term added to its derivative; their parameters are the other\n"
           "                       keys of [effects]. An indented line continues the value above it.\n"
           "  drawing              [draw] NAME = x, y (a point; a pivot when it uses neither the state nor t),\n"
           "                       rods = a-b, c-d, springs = a-b, unit = m: how `chaoslab animate` and `plot`\n"
           "                       draw it (a Lagrangian's [mass.NAME] points are drawn anyway)\n"
           "  expressions          numbers, pi, e, + - * / ^, ( ), sqrt sin cos tan exp log abs, t, the state\n"
           "                       and parameter names (identifiers, not C keywords or function names)\n"
           "  code                 derived by GiNaC, compiled once by the C compiler (cc, or $CHAOSLAB_CC) into\n"
           "                       $XDG_CACHE_HOME/chaoslab (default ~/.cache/chaoslab, mode 0700)\n", CL_SWEEP_KEYS_MAX, CL_SWEEP_MAX);
}

/* What the options of run set. */
struct run_args {
    const char *out;         /* -o OUT.h5 (default NULL: output.file, else SCENE's name with .h5) */
    struct cl_cli_sets sets; /* --set values and --verify's verify.on=on, in their order */
    int threads;             /* --threads N (default 0: all cores) */
    int repeats;             /* --repeat N (default 1) */
    int resume, dry, quiet;  /* 1: --resume, --dry-run, --quiet given (default 0) */
};

/* --verify: verify.on = on, as a --set at its place among them. */
static int take_verify(const struct cl_cli_take *t)
{
    struct cl_cli_sets *s = t->slot;
    s->v[s->n++] = "verify.on=on";
    return 0;
}

/* After run's options in --help: every scene key. */
static void help_keys(FILE *f)
{
    fprintf(f, "\n");
    cl_scene_print_keys(f);
}

#define RUN_AT(field) .at = offsetof(struct run_args, field)
static const struct cl_cli_option run_options[] = {
    {"-o, --output", "OUT.h5", "the file to write (default: output.file, else SCENE's name with .h5)", 0,
     .take = cl_cli_take_string, RUN_AT(out), .missing = "-o needs a file name"},
    {"--set", "GROUP.KEY=VALUE", "a scene key's value, read like a value in the file (also --set=GROUP.KEY=VALUE)", 1,
     .take = cl_cli_take_set, RUN_AT(sets), .missing = "--set needs GROUP.KEY=VALUE", .joined = 1},
    {"--threads, -j", "N", "threads for a sweep's members, 1 .. 1024 (default: all cores)", 0, .take = cl_cli_take_count,
     RUN_AT(threads), .missing = "--threads needs a count from 1 to 1024", .bad = "--threads needs a count from 1 to 1024",
     .min = 1, .max = 1024},
    {"--repeat", "N", "time the integration N times, 1 .. 1000: median, min and max wall time", 0,
     .take = cl_cli_take_count, RUN_AT(repeats), .missing = "--repeat needs a count from 1 to 1000",
     .bad = "--repeat needs a count from 1 to 1000", .min = 1, .max = 1000},
    {"--resume", NULL, "a sweep computes only the members missing from OUT.resume", 0, .take = cl_cli_take_flag,
     RUN_AT(resume)},
    {"--verify", NULL, "integrate again with an independent reference (verify.on = on)", 0, .take = take_verify,
     RUN_AT(sets)},
    {"--dry-run", NULL, "print the plan and its cost, write nothing", 0, .take = cl_cli_take_flag, RUN_AT(dry)},
    {"--quiet, -q", NULL, "no summary", 0, .take = cl_cli_take_flag, RUN_AT(quiet)},
    {.flag = NULL},
};
#undef RUN_AT

const struct cl_cli_command cl_cli_command_run = {
    .name = "run", .operands = "SCENE", .brief = "run a scene", .run = cl_cli_run, .describe = describe_run,
    .options = run_options, .help_after = help_keys,
};


/* The summary of a finished run: what was computed, how accurately, at what cost, where it went
 * (over 120 lines: one flat block per line of the summary, in the order printed). */
static void print_summary(const struct cl_scene *sc, const struct cl_run_result *r, const char *scene,
                          const char *out, int repeats, const struct cl_cost *cost)
{
    const struct cl_method *m = sc->meth;
    char w[32], wmin[32], wmax[32];
    cl_cli_human_time(r->wall, w, sizeof w);
    cl_cli_human_time(r->wall_min, wmin, sizeof wmin);
    cl_cli_human_time(r->wall_max, wmax, sizeof wmax);
    printf("%s: %s\n", cl_cli_prog, scene);
    struct cl_system_about sy;
    cl_system_describe(sc->sys, &sy);
    int seconds = strcmp(sy.time_name, "t") == 0;
    printf("  system    %s, %s = %g .. %g%s", sy.name, sy.time_name,
           sc->t_start, sc->t_end, seconds ? " s" : "");
    if (sc->trajectory || sc->sensitivity_threshold > 0) {
        printf(", %ld output times", sc->samples);
    }
    if (sc->transient > 0) {
        printf(", first %g s dropped", sc->transient);
    }
    printf("\n");
    if (sy.code_note) { /* a system from scene text: compiled now, or loaded from the cache */
        printf("  code      %s\n", sy.code_note);
    }
    if (sc->sweep_nkeys == 1) {
        printf("  sweep     %s = %s: %d members on ", sc->sweep_keys[0], sc->sweep_texts[0], r->members);
    } else if (sc->sweep_nkeys > 1) {
        char keys[CL_SWEEP_KEYS_MAX * 100], shape[64] = "";
        size_t n = 0;
        cl_scene_sweep_join(sc, 0, " x ", keys, sizeof keys);
        for (int k = 0; k < sc->sweep_nkeys; k++) {
            n += (size_t)snprintf(shape + n, sizeof shape - n, "%s%d", k ? " x " : "", sc->sweep_len[k]);
        }
        printf("  sweep     %s = %s = %d members on ", keys, shape, r->members);
    }
    if (sc->sweep_n) {
        struct cl_sweep_processes ps;
        cl_sweep_stats(&ps);
        if (ps.processes > 1) {
            printf("%d %s x ", ps.processes, ps.processes_name);
        }
        printf("%d thread%s\n", r->threads, r->threads == 1 ? "" : "s");
        for (int k = 0; sc->sweep_nkeys > 1 && k < sc->sweep_nkeys; k++) {
            printf("            %s = %s\n", sc->sweep_keys[k], sc->sweep_texts[k]);
        }
        if (ps.processes > 1) {
            char each[32], write[32];
            cl_cli_human_time(ps.members ? ps.seconds / (double)ps.members : 0.0, each, sizeof each);
            cl_cli_human_time(ps.write_each, write, sizeof write);
            printf("            %ld members from the other ranks (%.3g kB packed), %s each to receive and unpack, "
                   "%s each to write%s\n", ps.members, ps.bytes / 1e3, each, write, repeats > 1 ? " (all runs)" : "");
        }
    }
    if (r->failed_members) {
        printf("  failed    %d of the %d members (sweep.on_failure = record): /failures in %s, the messages in "
               "its attribute messages\n", r->failed_members, r->members, out);
    }
    if (r->resumed) {
        printf("  resumed   %d of the %d members from the journal of an earlier run, %d computed now\n", r->resumed,
               r->members, r->members - r->resumed);
    }
    struct cl_method_about ma;
    cl_method_describe(m, &ma);
    printf("  method    %s (%s, order %d", ma.name, cl_method_engine_name(m), ma.q);
    if (cl_method_can(m, CL_CAP_EMBEDDED)) {
        printf("(%d)", ma.p);
    }
    if (ma.stages > 0) {
        printf(", %d stages", ma.stages);
    }
    double used = r->stats.steps > 0 ? (sc->t_end - sc->t_start) * r->members / (double)r->stats.steps : sc->dt;
    if (sc->dt > 0 && fabs(used - sc->dt) <= 1e-9 * sc->dt) {
        printf("), fixed step dt = %g s (rtol and atol are ignored)\n", sc->dt);
    } else if (sc->dt > 0) {
        /* the steps were shortened to land on every output (or stop): say what was integrated */
        printf("), fixed step dt = %g s asked, %g s on average used (rtol and atol are ignored)\n", sc->dt, used);
        if (sc->trajectory || sc->sensitivity_threshold > 0) {
            double gap = (sc->t_end - sc->t_start) / (double)(sc->samples - 1), k = floor(gap / sc->dt);
            printf("            steps are shortened to land on the outputs every %g s; steps that divide it: "
                   "%g (%g per output)%s", gap, gap / (k + 1), k + 1, k >= 1 ? ", " : "\n");
            if (k >= 1) {
                printf("%g (%g per output)\n", gap / k, k);
            }
        }
    } else {
        printf("), adaptive, rtol = %g, atol = %g\n", sc->rtol, sc->atol);
    }
    if (sc->trajectory || sc->sensitivity_threshold > 0) {
        printf("  outputs   %s\n", r->output_note);
    } else {
        const char *comma = strchr(r->output_note, ';');
        printf("  stepping  no trajectory written%s\n", comma ? comma : "");
    }
    for (int i = 0; i < r->report.nline; i++) { /* the analyses' lines, in registry order */
        printf("  %-9s %s\n", r->report.line[i].label, r->report.line[i].text);
    }
    /* a sweep's counters are sums over its members (the failed ones too); "failed steps" as the file's failed_steps */
    char all_members[64] = "";
    if (sc->sweep_n) {
        snprintf(all_members, sizeof all_members, "over all %d members: ", r->members);
    }
    printf("  counters  %s%ld steps, %ld attempts, %ld failed steps, %ld RHS evaluations", all_members, r->stats.steps,
           r->stats.attempts, r->stats.failed, r->stats.rhs_evals);
    if (r->stats.jac_evals) {
        printf(", %ld Jacobians", r->stats.jac_evals);
    }
    printf("\n");
    if (r->stats.stab_checked && r->stats.stab_limited > 0) { /* integrator.stability */
        const struct cl_stats *t = &r->stats;
        double share = (double)t->stab_limited / (double)(t->stab_limited + t->acc_limited);
        printf("  stability %s%ld of %ld step sizes (%.4g %%) set by the stability limit, not the error estimate "
               "(t = %.6g .. %.6g s, %.4g %% of the time)\n", all_members, t->stab_limited, t->stab_limited + t->acc_limited,
               100 * share, t->stab_first_t, t->stab_last_t, t->stab_span > 0 ? 100 * t->stab_time / t->stab_span : 0.0);
        if (share > 0.5) {
            printf("            mostly stability-limited: stiff for an explicit method; an implicit one takes the "
                   "steps accuracy allows: integrator.method = cvode_bdf (alias bdf)\n");
        }
    }
    if (sc->relaxation) {
        const struct cl_stats *t = &r->stats;
        printf("  relax     %ld energy and %ld gradient evaluations, %ld Newton iterations for r, %ld failed "
               "relaxations (%ld r outside [0.8, 1.2], %ld unsolved); %ld outputs projected onto E = E0 in %ld "
               "Newton steps\n", t->relax_fn_evals, t->relax_jac_evals, t->relax_solve_iters, t->relax_fails,
               t->relax_bound_fails, t->relax_solve_fails, t->projections, t->projection_iters);
    }
    if (!isnan(r->e0)) {
        const char *over = r->report.exact_points;
        /* where effects do work, E - E0 is the physics, not an error: the balance E - E0 - W is */
        const char *what = sc->conservative ? "" : " (energy change: effects do work; not an error)";
        if (sc->sweep_n) {
            printf("  energy    max |E - E0|/|E0| = %.3e over the %s of all members (absolute where E0 = 0)%s\n",
                   r->max_rel_energy_error, over, what);
        } else {
            const char *eu = cl_system_energy_unit(sc->sys);
            printf("  energy    E0 = %.15g%s%s, max |E - E0|%s = %.3e over the %s%s\n", r->e0, *eu ? " " : "", eu,
                   r->e0 != 0 ? "/|E0|" : " (E0 = 0: absolute)", r->max_rel_energy_error, over, what);
        }
        if (sc->work) {
            printf("  balance   max |E - E0 - W| = %.3e%s%s over the %s: the energy error (W, the work of the effects, "
                   "integrated)\n", r->max_balance_error, *cl_system_energy_unit(sc->sys) ? " " : "",
                   cl_system_energy_unit(sc->sys), over);
        } else if (!sc->conservative) {
            if (r->report.without_work) {
                printf("  balance   not measured (the work W is not integrated with %s): no energy error where "
                       "effects do work\n", r->report.without_work);
            } else {
                printf("  balance   not measured (output.work = off): no energy error where effects do work\n");
            }
        }
    }
    char refw[96] = "";
    if (r->report.inner_what) {
        char t[32];
        cl_cli_human_time(r->report.inner_wall / repeats, t, sizeof t);
        snprintf(refw, sizeof refw, "; %s %s of it", r->report.inner_what, t);
    }
    if (repeats > 1) {
        printf("  wall time %s (median of %d runs; min %s, max %s%s)\n", w, repeats, wmin, wmax, refw);
    } else {
        printf("  wall time %s (one run; --repeat N for a median%s)\n", w, refw);
    }
    const char *path = out ? out : sc->output_file;
    printf("  wrote     %s", path);
    struct stat fst;
    if (cost && stat(path, &fst) == 0) { /* the size against the estimate made before the run */
        char got[32], want[32];
        cl_cost_human((double)fst.st_size, got, sizeof got);
        cl_cost_human(cost->file, want, sizeof want);
        char unknown[256];
        cl_cost_unknown(cost, unknown, sizeof unknown);
        printf(", %s (estimated %s%s%s)", got, want, cost->unknown ? " without the rows of " : "", unknown);
    }
    if (sc->trajectory) {
        printf(", /trajectory %ld rows", r->rows);
    }
    printf("\n");
}

/* A table's rows as the plan prints them: "1001", "<= 2002", "?" (not known in advance). */
static void cost_rows(const struct cl_cost_table *T, double rows, char *buf, size_t len)
{
    if (T->kind == CL_COST_UNKNOWN) {
        snprintf(buf, len, "?");
    } else {
        snprintf(buf, len, rows < 1e15 ? "%s%.0f" : "%s%.4g", T->kind == CL_COST_AT_MOST ? "<= " : "", rows);
    }
}

/* --dry-run: what the run would write and hold, where, and whether it fits. */
static void print_plan(const struct cl_scene *sc, const struct cl_cost *c, const char *scene)
{
    char b[32], f[32], m[32], j[32], d[32];
    printf("%s: %s: the plan (dry run: nothing integrated, nothing written)\n", cl_cli_prog, scene);
    if (sc->sweep_n) {
        char keys[CL_SWEEP_KEYS_MAX * 100];
        cl_scene_sweep_join(sc, 0, " x ", keys, sizeof keys);
        printf("  members   %d (sweep of %s); the rows of %d at a time in memory, %d integrated at a time\n",
               c->members, keys, c->in_flight, c->running);
    } else {
        printf("  members   1 (no sweep): %s\n", sc->verify ? "rows kept in memory until the reference has compared "
               "them (verify.on), then written" : "rows go straight into the file");
    }
    printf("  %-26s %12s %7s %10s  %s\n", "dataset", "rows", "columns", "bytes",
           sc->sweep_n ? "rows from (per member)" : "rows from");
    for (int t = 0; t < c->ntab; t++) {
        const struct cl_cost_table *T = &c->tab[t];
        char rows[48];
        if (!T->dataset) {
            continue;
        }
        cost_rows(T, T->rows, rows, sizeof rows);
        cl_cost_human(T->bytes, b, sizeof b);
        printf("  %-26s %12s %7d %10s  %s", T->name, rows, T->ncol, b, T->why);
        if (T->kind == CL_COST_UNKNOWN) {
            cl_cost_human(cl_cost_chunked((double)T->block, T->ncol, T->block), b, sizeof b);
            printf(" (each %zu rows: %s)", T->block, b);
        }
        printf("\n");
    }
    for (int t = 0; t < c->ntab; t++) {
        const struct cl_cost_table *T = &c->tab[t];
        char rows[48];
        if (T->dataset || T->mem <= 0) {
            continue;
        }
        cost_rows(T, T->mem_rows, rows, sizeof rows);
        cl_cost_human(T->mem, b, sizeof b);
        printf("  %-26s %12s %7d %10s  %s, %d member%s at a time\n", T->name, rows, T->ncol, b, T->why, T->at_once,
               T->at_once == 1 ? "" : "s");
    }
    cl_cost_human(c->file, f, sizeof f);
    cl_cost_human(c->meta, m, sizeof m);
    printf("  file      %s: %s%s (whole chunks of the datasets, metadata and provenance ~%s)\n", c->target,
           c->unknown ? "at least " : "", f, m);
    if (c->unknown) {
        char unknown[256];
        cl_cost_unknown(c, unknown, sizeof unknown);
        printf("            the rows of %s are not known before the integration: counted as 0 here\n", unknown);
    }
    if (c->journal > 0) {
        cl_cost_human(c->journal, j, sizeof j);
        printf("  journal   %s as the sweep runs (OUT.resume, removed when it completes)\n", j);
    }
    cl_cost_human(c->disk, d, sizeof d);
    if (isnan(c->free_disk)) {
        printf("  disk      %s needed; the free space of %s is unknown\n", d, c->dir);
    } else {
        cl_cost_human(c->free_disk, f, sizeof f);
        printf("  disk      %s needed, %s free in %s\n", d, f, c->dir);
    }
    cl_cost_human(c->mem, m, sizeof m);
    printf("  memory    %s at the peak", m);
    if (c->mem_pack > 0) {
        cl_cost_human(c->mem_pack, j, sizeof j);
        printf(" (with %s of a member packed for the journal)", j);
    }
    if (!isnan(c->mem_avail)) {
        cl_cost_human(c->mem_avail, f, sizeof f);
        printf(", %s available", f);
    }
    printf("\n");
}

/* Where on_cost keeps the estimate for the summary, and whether to say it before the run. */
struct cost_note {
    struct cl_cost *cost;          /* the estimate (owned by cl_cli_run) */
    int quiet;
    struct cl_cli_progress *pr;    /* the integration starts now: its rates count from here, unless
                                      resumed members come first (their report is the start then) */
    int resume;
};

/* The estimate before a run that writes more than this or holds more than that. */
#define CL_CLI_COST_LINE_DISK 100e6
#define CL_CLI_COST_LINE_MEM 1e9

static void on_cost(const struct cl_cost *c, void *user)
{
    struct cost_note *n = user;
    *n->cost = *c;
    if (!n->resume) {
        n->pr->based = 1;
        n->pr->base_wall = cl_cli_now();
        n->pr->base_frac = 0.0;
    }
    if (n->quiet || (c->disk < CL_CLI_COST_LINE_DISK && c->mem < CL_CLI_COST_LINE_MEM)) {
        return;
    }
    char f[32], j[64] = "", m[32], fr[32] = "?";
    cl_cost_human(c->file, f, sizeof f);
    cl_cost_human(c->mem, m, sizeof m);
    if (!isnan(c->free_disk)) {
        cl_cost_human(c->free_disk, fr, sizeof fr);
    }
    if (c->journal > 0) {
        char jb[32];
        cl_cost_human(c->journal, jb, sizeof jb);
        snprintf(j, sizeof j, " and a %s journal", jb);
    }
    fprintf(stderr, "%s: this run writes %s%s to %s%s, holds %s in memory; %s free in %s\n", cl_cli_prog,
            c->unknown ? "at least " : "", f, c->target, j, m, fr, c->dir);
}

/* A line the run says beside its work (a killed run's file removed, a journal not found). */
static void on_note(const char *line, void *user)
{
    (void)user;
    fprintf(stderr, "%s: %s\n", cl_cli_prog, line);
}

int cl_cli_run(int argc, char **argv)
{
    const char *scene;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    struct run_args a = {.sets = {sets, 0, argc + 1}, .repeats = 1};
    struct cl_error e = {CL_OK, ""};
    if (!sets) {
        return 1;
    }
    int n, prc = cl_cli_parse(&cl_cli_command_run, argc, argv, &a, &scene, 1, &n, "more than one scene given");
    if (prc >= 0 || n < 1) {
        free(sets);
        return prc >= 0 ? prc : cl_cli_usage("run", "no scene given");
    }
    const char *out = a.out;
    int nsets = a.sets.n, repeats = a.repeats, quiet = a.quiet, threads = a.threads, resume = a.resume, dry = a.dry;
    struct cl_scene *sc = calloc(1, sizeof *sc);
    if (!sc) {
        free(sets);
        return 1;
    }
    if (cl_scene_load(sc, scene, sets, nsets, &e) != CL_OK) {
        free(sets);
        free(sc);
        if (cl_sweep_is_worker()) {
            cl_sweep_done(&e); /* the collecting process reports it */
            return 1;
        }
        return cl_cli_fail(&e);
    }
    free(sets);
    struct cl_system_about sy;
    cl_system_describe(sc->sys, &sy);
    struct cl_cli_progress pr = {.tty = isatty(2), .t0 = cl_cli_now(), .members = sc->sweep_n, .t_start = sc->t_start,
                                 .t_end = sc->t_end, .time_name = sy.time_name,
                                 .time_unit = strcmp(sy.time_name, "t") == 0 ? "s" : ""};
    struct cl_run_opts o = {.out_path = out, .repeats = repeats, .threads = threads, .progress = cl_cli_progress,
                            .progress_user = &pr, .interrupt = &cl_cli_interrupted, .tmp_name = cl_cli_tmp_file,
                            .tmp_name_len = sizeof cl_cli_tmp_file, .resume = resume};
    struct cl_run_result r;
    struct cl_cost *cost = calloc(1, sizeof *cost);
    struct cost_note note = {cost, quiet, &pr, resume};
    if (!cost) {
        cl_scene_free(sc);
        free(sc);
        return 1;
    }
    o.on_cost = on_cost;
    o.cost_user = &note;
    o.on_note = on_note;
    o.executor = cl_sweep_started(); /* NULL: the default */
    int worker = cl_sweep_is_worker();
    if (dry) { /* the plan and its cost; the collecting process prints, workers have nothing to do */
        enum cl_status st = worker ? CL_OK : cl_cost_scene(sc, &o, cost, &e);
        if (st == CL_OK && !worker) {
            print_plan(sc, cost, scene);
            fflush(stdout);
            st = cl_cost_check(cost, sc, &e);
        }
        cl_sweep_done(NULL);
        cl_scene_free(sc);
        free(sc);
        free(cost);
        return st == CL_OK ? 0 : cl_cli_fail(&e);
    }
    if (worker) {
        /* A worker: integrate the members the collecting process hands out (a scene without a
         * sweep: idle); that process prints, writes and reports a failure sent to it. */
        signal(SIGINT, cl_cli_on_signal);
        signal(SIGTERM, cl_cli_on_signal);
        o.progress = NULL;
        enum cl_status st = cl_run_scene_serve(sc, &o, &e);
        cl_scene_free(sc);
        free(sc);
        free(cost);
        return st == CL_OK ? 0 : 1;
    }
    signal(SIGINT, cl_cli_on_signal);
    signal(SIGTERM, cl_cli_on_signal);
    enum cl_status st = cl_run_scene(sc, &o, &r, &e);
    if (pr.tty && pr.last > 0) {
        fprintf(stderr, "\r%*s\r", pr.width, "");
    }
    if (st != CL_OK) {
        cl_scene_free(sc);
        free(sc);
        free(cost);
        int code = cl_cli_fail(&e);
        if (e.code == CL_ERR_IO) {
            /* After a failed H5Fclose (disk full) HDF5 1.10's atexit clean-up dereferences the
             * half-closed file and crashes; nothing is left to flush, so leave without it. */
            fflush(stdout);
            fflush(stderr);
            _exit(code);
        }
        return code;
    }
    for (const char *w = r.warnings; *w;) { /* to stderr, also with --quiet; the exit code stays 0 */
        const char *nl = strchr(w, '\n');
        int len = nl ? (int)(nl - w) : (int)strlen(w);
        fprintf(stderr, "%s: warning: %.*s\n", cl_cli_prog, len, w);
        w += len + (nl != NULL);
    }
    if (!quiet) {
        print_summary(sc, &r, scene, out, repeats, cost);
    }
    cl_scene_free(sc);
    free(sc);
    free(cost);
    return 0;
}

