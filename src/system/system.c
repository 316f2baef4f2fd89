/* system.c - what every system instance shares: the built-in factories' create and destroy (an
 * instance is a heap copy of the static template), and the one walk over a system's scene keys
 * (parameters.*, initial.*, effects.*) that the key lookup, defaults, --help, the config dump
 * and `list` all use. */
#include "system/system.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct cl_system *cl_system_builtin_create(const struct cl_system_factory *f, struct cl_scene_entry *ent,
                                           int n, const char *path, struct cl_error *e)
{
    (void)ent;
    (void)n;
    struct cl_system *s = malloc(sizeof *s);
    if (!s) {
        cl_error_set(e, CL_ERR_NOMEM, "%s: system %s: out of memory", path, f->name);
        return NULL;
    }
    *s = *f->builtin; /* the tables and callbacks are static; the copy is the instance */
    return s;
}

void cl_system_builtin_destroy(struct cl_system *sys)
{
    free(sys);
}

const char *cl_system_energy_unit(const struct cl_system *sys)
{
    return sys->energy_unit ? sys->energy_unit : "J";
}

int cl_system_angle(const struct cl_system *sys, int i)
{
    if (i < 0 || i >= sys->dim) {
        return CL_ANGLE_NONE;
    }
    if (sys->angles) {
        return sys->angles[i];
    }
    return sys->state_units && strcmp(sys->state_units[i], "rad") == 0 ? CL_ANGLE_UNIT : CL_ANGLE_NONE;
}

const char *cl_system_angle_why(int why)
{
    return why == CL_ANGLE_UNIT ? "unit rad" : why == CL_ANGLE_DECLARED ? "declared" : why == CL_ANGLE_INFERRED ? "inferred" : "";
}

/* remainder(x, 2 pi) is exact (IEEE 754): x - n 2pi with n the integer nearest x / 2pi, ties to
 * even, so [-pi, pi] with x unchanged on it; -pi (a tie to n = 0 from -pi itself only) becomes pi. */
double cl_system_wrap_angle(double x)
{
    double r = remainder(x, 2.0 * M_PI);
    return r == -M_PI ? M_PI : r;
}

int cl_system_keys(const struct cl_system *sys, int (*fn)(const struct cl_syskey *k, void *user),
                   void *user)
{
    struct cl_syskey k;
    int rc;
    for (int i = 0; sys->params[i].name; i++) {
        k = (struct cl_syskey){.kind = CL_SK_PARAM, .unit = sys->params[i].unit, .def = sys->params[i].def,
                               .doc = sys->params[i].doc, .param = &sys->params[i], .i = i};
        snprintf(k.name, sizeof k.name, "parameters.%s", sys->params[i].name);
        if ((rc = fn(&k, user)) != 0) {
            return rc;
        }
    }
    for (int i = 0; i < sys->dim; i++) {
        k = (struct cl_syskey){.kind = CL_SK_INITIAL, .unit = sys->state_units[i], .def = sys->initial[i],
                               .doc = "initial value", .i = i};
        snprintf(k.name, sizeof k.name, "initial.%s", sys->state_names[i]);
        if ((rc = fn(&k, user)) != 0) {
            return rc;
        }
    }
    for (int i = 0; sys->effects && sys->effects[i].name; i++) {
        const struct cl_effect *ef = &sys->effects[i];
        k = (struct cl_syskey){.kind = CL_SK_EFFECT, .unit = "", .def = 0, .doc = ef->doc, .i = i};
        snprintf(k.name, sizeof k.name, "effects.%s", ef->name);
        if ((rc = fn(&k, user)) != 0) {
            return rc;
        }
        for (int j = 0; ef->params[j].name; j++) {
            k = (struct cl_syskey){.kind = CL_SK_EFFECT_PARAM, .unit = ef->params[j].unit, .def = ef->params[j].def,
                                   .doc = ef->params[j].doc, .param = &ef->params[j], .i = i, .j = j};
            snprintf(k.name, sizeof k.name, "effects.%s", ef->params[j].name);
            if ((rc = fn(&k, user)) != 0) {
                return rc;
            }
        }
    }
    return 0;
}

int cl_system_nparams(const struct cl_system *sys)
{
    int n = 0;
    while (sys->params[n].name) {
        n++;
    }
    return n;
}
