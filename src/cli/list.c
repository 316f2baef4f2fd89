/* list.c - `chaoslab list`: the systems, effects, methods, analyses and outputs this build knows. */
#include "cli/cli.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

static void describe_list(FILE *f)
{
    fprintf(f, "Shows systems (parameters with defaults and units), effects, methods (name, engine, order,\n"
            "embedded order, stages, fixed/adaptive), analyses and outputs.\n"
            "--columns instead prints every column of every dataset chaoslab writes, one a line:\n"
            "DATASET, COLUMN, UNIT and what it holds, separated by tabs. A column in capitals stands for\n"
            "several: KEY each swept key, STATE each state variable, RECORD each coordinate of\n"
            "bifurcation.record; a capital suffix counts (lambda_I: lambda_1, lambda_2, ...).\n");
}

/* What the options of list set. */
struct list_args {
    int columns; /* 1: --columns (default 0: the systems, methods, analyses) */
};

static const struct cl_cli_option list_options[] = {
    {"--columns", NULL, "every column of every dataset: DATASET, COLUMN, UNIT, meaning (tab-separated)", 0,
     .take = cl_cli_take_flag, .at = offsetof(struct list_args, columns)},
    {.flag = NULL},
};

const struct cl_cli_command cl_cli_command_list = {
    .name = "list", .operands = "", .brief = "systems, effects, methods, outputs", .run = cl_cli_list,
    .describe = describe_list, .options = list_options,
};

/* --columns: the registry's column table, a line per column. */
static int list_columns(void)
{
    struct cl_column_doc d;
    printf("dataset\tcolumn\tunit\tmeaning\n");
    for (int i = 0; cl_registry_column_doc(i, &d); i++) {
        printf("%s\t%s\t%s\t%s\n", d.dataset, d.column, d.unit, d.text);
    }
    return 0;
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

/* "  NAME  first line", then the text's further lines under the first (NAME in width columns). */
static void list_lines(const char *name, const char *text, int width)
{
    if (!text) {
        return;
    }
    const char *nl = strchr(text, '\n');
    printf("  %-*s %.*s\n", width, name, (int)(nl ? nl - text : (long)strlen(text)), text);
    while (nl) {
        const char *line = nl + 1;
        nl = strchr(line, '\n');
        printf("  %-*s %.*s\n", width, "", (int)(nl ? nl - line : (long)strlen(line)), line);
    }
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
        struct cl_system_about ab;
        cl_system_describe(sys, &ab);
        printf("  %s: %s\n    state: ", ab.name, ab.doc);
        cl_system_keys(sys, list_key, &lp);
        printf("\n    parameters:\n");
        lp.kind = CL_SK_PARAM;
        cl_system_keys(sys, list_key, &lp);
        if (ab.has_effects) {
            printf("    effects (effects.NAME = on; off by default, and then not computed):\n");
            lp.kind = CL_SK_EFFECT;
            cl_system_keys(sys, list_key, &lp);
        }
    }
    printf("\nmethods (integrator.method = NAME or ALIAS):\n");
    printf("  %-32s %-14s %-10s %5s %5s %6s  %-9s %-5s %s\n", "name", "alias", "engine", "order", "embed",
           "stages", "steps", "relax", "description");
    const struct cl_method *m;
    for (int i = 0; (m = cl_registry_method_at(i)); i++) {
        struct cl_method_about a;
        cl_method_describe(m, &a);
        char q[8], p[8], st[8];
        int multistep = cl_method_can(m, CL_CAP_MULTISTEP); /* variable order 1..q, no stages */
        snprintf(q, sizeof q, multistep ? "1-%d" : "%d", a.q);
        snprintf(p, sizeof p, "%d", a.p);
        snprintf(st, sizeof st, "%d", a.stages);
        printf("  %-32s %-14s %-10s %5s %5s %6s  %-9s %-5s %s\n", a.name, a.alias ? a.alias : "-",
               cl_method_engine_name(m), q, multistep ? "-" : p, multistep ? "-" : st,
               !cl_method_can(m, CL_CAP_FIXED_STEP) ? "adaptive" : cl_method_can(m, CL_CAP_ADAPTIVE) ? "both" : "fixed",
               cl_method_can(m, CL_CAP_RELAXATION) ? "yes" : "-", a.doc);
    }
    for (int i = 0; (m = cl_registry_method_at(i)); i++) { /* the names methods had before: still accepted */
        struct cl_method_about a;
        cl_method_describe(m, &a);
        if (a.former) {
            printf("  %-32s alias of %s%s%s%s\n", a.former, a.alias ? a.alias : a.name, a.alias ? " (" : "",
                   a.alias ? a.name : "", a.alias ? ")" : "");
        }
    }
    printf("  (\"both\": adaptive with rtol/atol, or fixed with integrator.dt. relax \"yes\": integrator.relaxation = on\n"
           "  works: an explicit Runge-Kutta table of order >= 2 whose weights b_i are all >= 0.)\n");
    const char *name, *doc;
    const struct cl_doc_row *out;
    const struct cl_figure *fig;
    printf("\nanalyses:\n"); /* each analysis's own text, in registry order, then what the scene or a command adds */
    for (int i = 0; cl_registry_analysis_docs(i, &name, &doc, &out, &fig); i++) {
        list_lines(name, doc, 12);
    }
    list_lines("sweeps", "initial.*, parameters.*, effect parameters, rtol, atol = range(a, b, step) or [v1, ...];\n"
               "up to 4 keys: every combination, the first key slowest", 12);
    list_lines("precision", "`chaoslab precision SCENE`: work-precision study of methods x tolerances", 12);
    printf("\noutputs:\n");
    for (int i = 0; cl_registry_analysis_docs(i, &name, &doc, &out, &fig); i++) {
        for (int k = 0; out && out[k].name; k++) {
            list_lines(out[k].name, out[k].text, 13);
        }
    }
    list_lines("/precision", "(chaoslab precision) wall time, RHS evaluations, errors per method and tolerance", 13);
    printf("  (with a sweep every dataset starts with the swept keys' values)\n");
    return 0;
}

int cl_cli_list(int argc, char **argv)
{
    struct list_args a = {0};
    const char *opd[1];
    int nopd, rc = cl_cli_parse(&cl_cli_command_list, argc, argv, &a, opd, 0, &nopd, "list takes no operands");
    if (rc >= 0) {
        return rc;
    }
    return a.columns ? list_columns() : list_all();
}
