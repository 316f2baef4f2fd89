/* ode.c - any first-order system written in the scene (system = ode):
 *
 *   system = ode
 *   [equations]            one line per state variable, in state order: its time derivative
 *   x = sigma*(y - x)
 *   y = x*(rho - z) - y
 *   z = x*y - beta*z
 *   [invariant]            optional: a conserved quantity (energy columns, relaxation)
 *   energy = ...
 *   [ode]                  optional: angles = x, the state variables that are angles (period
 *   angles = x             2 pi), wrapped to (-pi, pi] in figures (output.wrap_angles); only these
 *                          ("none": no angle); without it the derivation infers the ones that
 *                          occur only in sines and cosines (symbolic.cc)
 *   [effect.NAME]          optional terms, on only with effects.NAME = on: STATE = term added
 *   y = A*cos(w*t)         to d STATE/dt; effects.A, effects.w are its parameters
 *   [draw]                 optional, for `chaoslab animate`: NAME = x, y points in the state,
 *   sun = 0, 0             t and parameters (a pivot when it uses neither the state nor t),
 *   planet = x, y          rods = a-b, springs = a-b (draw.c)
 *
 * The Jacobian and the gradient of the invariant are derived symbolically (symbolic.cc); an
 * effect's power is grad E . term (the rate of change of the invariant it causes). */
#include "system/user/user.h"

#include <stdio.h>
#include <string.h>

static int ode_effect_key(const struct cl_user *u, const char *key, char *why, size_t len)
{
    for (int i = 0; i < u->read.dim; i++) {
        if (strcmp(u->read.state[i], key) == 0) {
            return 2 + i;
        }
    }
    snprintf(why, len, "unknown key '%s' in an effect of an ode system (expected a state variable, whose derivative "
             "gains the term)", key);
    return -1;
}

static struct cl_system *ode_create(const struct cl_system_factory *f, struct cl_scene_entry *ent, int n,
                                    const char *path, struct cl_error *e)
{
    (void)f;
    struct cl_user *u = cl_user_new(CL_SYM_ODE, "ode", path, e);
    if (!u) {
        return NULL;
    }
    int eq[CL_MAX_DIM], neq = 0, inv = -1, ang = -1;
    char wb[700];
    for (int i = 0; i < n; i++) {
        if (strncmp(ent[i].key, "equations.", 10) == 0) {
            if (cl_user_add_state(u, ent[i].key + 10, &ent[i], e) != CL_OK) {
                goto fail;
            }
            eq[neq++] = i;
            ent[i].used = 1;
        } else if (strncmp(ent[i].key, "invariant.", 10) == 0) {
            if (strcmp(ent[i].key, "invariant.energy") != 0) {
                cl_error_set(e, CL_ERR_SCENE, "%s: %s: unknown key (expected invariant.energy)",
                             cl_user_where(u, &ent[i], wb, sizeof wb), ent[i].key);
                goto fail;
            }
            inv = i;
            ent[i].used = 1;
        } else if (strncmp(ent[i].key, "ode.", 4) == 0) {
            if (strcmp(ent[i].key, "ode.angles") != 0) {
                cl_error_set(e, CL_ERR_SCENE, "%s: %s: unknown key (expected ode.angles, the state variables that "
                             "are angles)", cl_user_where(u, &ent[i], wb, sizeof wb), ent[i].key);
                goto fail;
            }
            ang = i;
            ent[i].used = 1;
        }
    }
    if (neq == 0) {
        cl_error_set(e, CL_ERR_SCENE, "%s: equations: missing (system = ode needs a section [equations] with one line "
                     "per state variable: NAME = its time derivative)", path);
        goto fail;
    }
    if (cl_user_read_common(u, ent, n, ode_effect_key, e) != CL_OK ||
        (ang >= 0 && cl_user_read_angles(u, &ent[ang], e) != CL_OK)) {
        goto fail;
    }
    for (int i = 0; i < neq; i++) {
        if (cl_user_need_initial(u, ent, n, u->read.state[i], &ent[eq[i]], "every state variable of [equations] "
                                 "needs an initial value in [initial]", e) != CL_OK) {
            goto fail;
        }
        int x = cl_user_parse(u, &ent[eq[i]], e);
        if (x < 0) {
            goto fail;
        }
        u->read.sym.rhs[i] = cl_user_tree(u, x);
    }
    u->read.sym.energy = cl_user_tree(u, -1);
    if (inv >= 0) {
        int x = cl_user_parse(u, &ent[inv], e);
        if (x < 0) {
            goto fail;
        }
        u->read.sym.energy = cl_user_tree(u, x);
    }
    snprintf(u->read.doc, sizeof u->read.doc, "first-order system of %d equations from the scene", u->read.dim);
    u->sys.doc = u->read.doc;
    if (cl_user_finish(u, NULL, e) != CL_OK || cl_user_read_draw(u, ent, n, e) != CL_OK) {
        goto fail;
    }
    return &u->sys;
fail:
    cl_user_destroy(&u->sys);
    return NULL;
}

const struct cl_system_factory cl_system_ode_factory = {
    .name = "ode",
    .doc = "any first-order system dy/dt = f(t, y) written in the scene ([equations], optional [invariant])",
    .builtin = NULL,
    .create = ode_create,
    .destroy = cl_user_destroy,
};
