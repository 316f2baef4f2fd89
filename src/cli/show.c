/* show.c - `chaoslab show`: the system a scene defines, without running it. */
#include "cli/cli.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void describe_show(FILE *f)
{
    fprintf(f, "Shows the system a scene defines, without running it: the state, the parameters and effects with\n"
           "their values, the angles (shown wrapped to (-pi, pi] in figures) and why each is one, and for\n"
           "a system written in the scene (system = lagrangian or ode) the equations\n"
           "chaoslab derived from it (first-order form, mass matrix, energy, effects), whether the symplectic\n"
           "methods apply, and how its code was made (compiled, or from the cache).\n");
}

/* What the options of show set. */
struct show_args {
    struct cl_cli_sets sets; /* --set GROUP.KEY=VALUE, in their order */
};

static const struct cl_cli_option show_options[] = {
    {"--set", "GROUP.KEY=VALUE", "a scene key's value, read like a value in the file", 1, .take = cl_cli_take_set,
     .at = offsetof(struct show_args, sets), .missing = "--set needs GROUP.KEY=VALUE"},
    {.flag = NULL},
};

const struct cl_cli_command cl_cli_command_show = {
    .name = "show", .operands = "SCENE", .brief = "the system of a scene: state, values, derived equations",
    .run = cl_cli_show, .describe = describe_show, .options = show_options,
};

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

/* The line "angles: NAME (why), ...": the state variables that are angles, why each is one, and where
 * they are wrapped to (-pi, pi] (output.wrap_angles). */
static void show_angles(const struct cl_scene *sc)
{
    const struct cl_system *s = sc->sys;
    int n = 0, inferred = 0;
    printf("angles:");
    for (int i = 0; i < s->dim; i++) {
        int why = cl_system_angle(s, i);
        if (why == CL_ANGLE_NONE) {
            continue;
        }
        printf("%s %s (%s)", n++ ? "," : "", s->state_names[i], cl_system_angle_why(why));
        inferred |= why == CL_ANGLE_INFERRED;
    }
    if (n == 0) {
        printf(" none%s\n", s->angles ? " (angles = ... in [lagrangian] or [ode] names them)" : "");
        return;
    }
    printf("; %s\n", strcmp(sc->wrap_angles, "off") == 0 ? "not wrapped (output.wrap_angles = off)" :
           strcmp(sc->wrap_angles, "on") == 0 ? "wrapped to (-pi, pi] in /section, /bifurcation and the figures "
           "(output.wrap_angles = on; /trajectory keeps them as integrated)" :
           "the figures show one that winds more than a turn wrapped to (-pi, pi] (output.wrap_angles = figures; "
           "the datasets keep them as integrated, = on wraps /section and /bifurcation too)");
    if (inferred) {
        printf("  inferred: the equations, the energy and the effects use it only inside sin or cos of an integer "
               "multiple of it (period 2 pi)\n");
    }
}

int cl_cli_show(int argc, char **argv)
{
    const char *scene, *sets[256];
    struct show_args a = {{sets, 0, 256}};
    int nopd, rc = cl_cli_parse(&cl_cli_command_show, argc, argv, &a, &scene, 1, &nopd, "too many arguments");
    if (rc >= 0) {
        return rc;
    }
    if (nopd < 1) {
        return cl_cli_usage("show", "expected SCENE");
    }
    struct cl_scene *sc = malloc(sizeof *sc);
    struct cl_error e = {CL_OK, ""};
    if (!sc) {
        cl_error_set(&e, CL_ERR_NOMEM, "out of memory");
        return cl_cli_fail(&e);
    }
    if (cl_scene_load(sc, scene, a.sets.v, a.sets.n, &e) != CL_OK) {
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
    show_angles(sc);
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
