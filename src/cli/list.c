/* list.c - `chaoslab list`: the systems, effects, methods, analyses and outputs this build knows. */
#include "cli/cli.h"

#include <stdio.h>
#include <string.h>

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

int cl_cli_list(int argc, char **argv)
{
    if (argc > 0 && (strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0)) {
        help_list();
        return 0;
    }
    return list_all();
}
