/* lagrangian.c - a mechanical system given by its Lagrangian in the scene
 * (system = lagrangian), the thesis's §1 route: generalized coordinates, then T - V.
 *
 *   system = lagrangian
 *   [lagrangian]
 *   coordinates = gamma, theta    generalized coordinates; velocities are gamma_dot, theta_dot;
 *                                 the state is (gamma, gamma_dot, theta, theta_dot)
 *   angles = gamma                optional: coordinates that are angles (period 2 pi), wrapped to
 *                                 (-pi, pi] in figures (output.wrap_angles); only these ("none": no
 *                                 angle); without it the derivation infers the ones that occur only
 *                                 in sines and cosines (symbolic.cc)
 *   L = ...                       the Lagrangian; or T = ... and V = ...; or point masses:
 *   [mass.NAME]                   m = ..., x = ..., y = ... (optionally z) in the coordinates:
 *                                 T gains m |r'|^2 / 2 (and T, V may add to it)
 *   [effect.NAME]                 optional terms, on only with effects.NAME = on:
 *   R = ...                       a Rayleigh dissipation function (forces -dR/dq_dot),
 *   Q.gamma = ...                 a generalized force on a coordinate (a drive),
 *   V = ...                       a potential of the coordinates (conservative: adds to E)
 *   [draw]                        optional, for `chaoslab animate` and the geometry figure: the
 *   pivot = 0, 0                  point masses are drawn at their (x, y) (z is not drawn); NAME =
 *   rods = pivot-bob1, bob1-bob2  x, y adds a point (a pivot when it uses neither the state nor
 *   springs = bob1-bob2           t), rods and springs join points (draw.c)
 *
 * symbolic.cc derives M = d2L/dq_dot2, the rest b of the Euler-Lagrange equations, the energy
 * and the Jacobian. A diagonal M gives explicit equations; otherwise each right-hand side call
 * solves M q'' = b (massmatrix.c, the callbacks this factory hands to cl_user_finish). */
#include "system/user/massmatrix.h"

/* The longest [mass.NAME] NAME: inih keeps 49 characters of a section name and cuts a longer one
 * without a word, so "mass." + NAME of 49 characters may be a cut one and is refused, never used. */
#define MASS_NAME_MAX 43

#include <ctype.h>
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>

#define NC (CL_MAX_DIM / 2) /* most coordinates */

static const struct cl_user_ops massmatrix_ops = {cl_massmatrix_rhs, cl_massmatrix_jac, cl_massmatrix_effect_rhs,
                                                  cl_massmatrix_effect_jac};

static int lagrangian_effect_key(const struct cl_user *u, const char *key, char *why, size_t len)
{
    if (strcmp(key, "R") == 0) {
        return 0;
    }
    if (strcmp(key, "V") == 0) {
        return 1;
    }
    if (strncmp(key, "Q.", 2) == 0) {
        for (int i = 0; i < u->read.ncoord; i++) {
            if (strcmp(u->read.state[2 * i], key + 2) == 0) {
                return 2 + i;
            }
        }
        snprintf(why, len, "'%s' is not a coordinate (expected Q.COORDINATE, a generalized force)", key + 2);
        return -1;
    }
    snprintf(why, len, "unknown key '%s' in an effect of a lagrangian system (expected R, the Rayleigh dissipation "
             "function; V, a potential; or Q.COORDINATE, a generalized force)", key);
    return -1;
}

static enum cl_status read_coordinates(struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e)
{
    char buf[sizeof en->value], wb[700], why[300];
    snprintf(buf, sizeof buf, "%s", en->value);
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ' || *tok == '\t') {
            tok++;
        }
        size_t l = strlen(tok);
        while (l && (tok[l - 1] == ' ' || tok[l - 1] == '\t')) {
            tok[--l] = '\0';
        }
        if (u->read.ncoord >= NC) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: more than %d coordinates", cl_user_where(u, en, wb, sizeof wb),
                                en->key, NC);
        }
        if (cl_user_check_name(tok, why, sizeof why) != 0 || l + 4 >= CL_USER_NAME) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_user_where(u, en, wb, sizeof wb), en->key,
                                l + 4 >= CL_USER_NAME ? "coordinate name too long" : why);
        }
        char vel[CL_USER_NAME + 8];
        snprintf(vel, sizeof vel, "%s_dot", tok);
        if (cl_user_add_state(u, tok, en, e) != CL_OK || cl_user_add_state(u, vel, en, e) != CL_OK) {
            return e->code;
        }
        u->read.rate_of[2 * u->read.ncoord] = 2 * u->read.ncoord + 1;
        u->read.ncoord++;
    }
    if (u->read.ncoord == 0) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: %s: no coordinates (expected names separated by commas)",
                            cl_user_where(u, en, wb, sizeof wb), en->key);
    }
    return CL_OK;
}

/* The point masses: mass.NAME.m, .x, .y, .z into mname (*nmass names) and mslot (each component's
 * entry, or -1), marking the entries used. */
static enum cl_status read_masses(struct cl_user *u, struct cl_scene_entry *ent, int n, char (*mname)[CL_USER_NAME],
                                  int (*mslot)[4], int *nmass, struct cl_error *e)
{
    char wb[700];
    for (int i = 0; i < n; i++) {
        if (strncmp(ent[i].key, "mass.", 5) != 0) {
            continue;
        }
        ent[i].used = 1;
        const char *nm = ent[i].key + 5, *dot = strrchr(nm, '.');
        int comp = dot ? (strcmp(dot, ".m") == 0 ? 0 : strcmp(dot, ".x") == 0 ? 1 : strcmp(dot, ".y") == 0 ? 2
                          : strcmp(dot, ".z") == 0 ? 3 : -1) : -1;
        if (comp < 0 || dot == nm) {
            cl_error_set(e, CL_ERR_SCENE, "%s: %s: unknown key (expected m, x, y or z in a section [mass.NAME])",
                         cl_user_where(u, &ent[i], wb, sizeof wb), ent[i].key);
            return e->code;
        }
        int a = 0;
        while (a < *nmass && (strlen(mname[a]) != (size_t)(dot - nm) || strncmp(mname[a], nm, (size_t)(dot - nm)) != 0)) {
            a++;
        }
        if (a == *nmass) {
            size_t len = (size_t)(dot - nm);
            int ok = len <= MASS_NAME_MAX && (isalpha((unsigned char)nm[0]) || nm[0] == '_');
            for (size_t k = 0; ok && k < len; k++) {
                ok = isalnum((unsigned char)nm[k]) || nm[k] == '_';
            }
            if (!ok) { /* the name labels the mass in the drawing: a name, as a drawn point's */
                cl_error_set(e, CL_ERR_SCENE, "%s: %s: '%.*s' cannot name a point mass (expected [mass.NAME] with a "
                             "NAME of letters, digits and _, not starting with a digit, at most %d characters)",
                             cl_user_where(u, &ent[i], wb, sizeof wb), ent[i].key, len > 100 ? 100 : (int)len, nm,
                             MASS_NAME_MAX);
                return e->code;
            }
            if (*nmass >= NC * 4) {
                cl_error_set(e, CL_ERR_SCENE, "%s: %s: more than %d point masses",
                             cl_user_where(u, &ent[i], wb, sizeof wb), ent[i].key, NC * 4);
                return e->code;
            }
            snprintf(mname[*nmass], CL_USER_NAME, "%.*s", (int)(dot - nm), nm);
            mslot[*nmass][0] = mslot[*nmass][1] = mslot[*nmass][2] = mslot[*nmass][3] = -1;
            (*nmass)++;
        }
        mslot[a][comp] = i;
    }
    return CL_OK;
}

static struct cl_system *lagrangian_create(const struct cl_system_factory *f, struct cl_scene_entry *ent, int n,
                                           const char *path, struct cl_error *e)
{
    (void)f;
    gsl_set_error_handler_off(); /* a matrix that is not positive definite is a return code, not an abort */
    struct cl_user *u = cl_user_new(CL_SYM_LAGRANGIAN, "lagrangian", path, e);
    if (!u) {
        return NULL;
    }
    char wb[700];
    int ic = -1, iL = -1, iT = -1, iV = -1, ia = -1;
    for (int i = 0; i < n; i++) {
        const char *k = ent[i].key;
        if (strncmp(k, "lagrangian.", 11) != 0) {
            continue;
        }
        ent[i].used = 1;
        const char *r = k + 11;
        int *slot = strcmp(r, "coordinates") == 0 ? &ic : strcmp(r, "L") == 0 ? &iL : strcmp(r, "T") == 0 ? &iT
                  : strcmp(r, "V") == 0 ? &iV : strcmp(r, "angles") == 0 ? &ia : NULL;
        if (!slot) {
            cl_error_set(e, CL_ERR_SCENE, "%s: %s: unknown key (expected lagrangian.coordinates, and L, or T and V; "
                         "optionally angles)",
                         cl_user_where(u, &ent[i], wb, sizeof wb), k);
            goto fail;
        }
        *slot = i;
    }
    if (ic < 0) {
        cl_error_set(e, CL_ERR_SCENE, "%s: lagrangian.coordinates: missing (system = lagrangian needs [lagrangian] "
                     "with coordinates = q1, q2, ... and L, or T and V, or [mass.NAME] sections)", path);
        goto fail;
    }
    if (read_coordinates(u, &ent[ic], e) != CL_OK || (ia >= 0 && cl_user_read_angles(u, &ent[ia], e) != CL_OK)) {
        goto fail;
    }
    /* point masses: mass.NAME.m, .x, .y, .z */
    int mslot[NC * 4][4], nmass = 0;
    char mname[NC * 4][CL_USER_NAME];
    if (read_masses(u, ent, n, mname, mslot, &nmass, e) != CL_OK) {
        goto fail;
    }
    if (iL >= 0 && (iT >= 0 || iV >= 0 || nmass)) {
        cl_error_set(e, CL_ERR_SCENE, "%s: lagrangian.L: given together with %s (expected L alone, or T and V, or point "
                     "masses and V)", cl_user_where(u, &ent[iL], wb, sizeof wb),
                     iT >= 0 ? "lagrangian.T" : iV >= 0 ? "lagrangian.V" : "[mass.*] sections");
        goto fail;
    }
    if (iL < 0 && iT < 0 && !nmass) {
        cl_error_set(e, CL_ERR_SCENE, "%s: lagrangian.L: missing (expected L, or T and V, or [mass.NAME] sections with "
                     "V)", cl_user_where(u, &ent[ic], wb, sizeof wb));
        goto fail;
    }
    if (cl_user_read_common(u, ent, n, lagrangian_effect_key, e) != CL_OK) {
        goto fail;
    }
    for (int i = 0; i < u->read.ncoord; i++) {
        if (cl_user_need_initial(u, ent, n, u->read.state[2 * i], &ent[ic], "every coordinate needs an initial value "
                                 "in [initial]; velocities default to 0", e) != CL_OK) {
            goto fail;
        }
    }
    struct cl_sym_mass masses[NC * 4];
    for (int a = 0; a < nmass; a++) {
        struct cl_sym_expr *c[4] = {&masses[a].m, &masses[a].x, &masses[a].y, &masses[a].z};
        for (int j = 0; j < 4; j++) {
            *c[j] = cl_user_tree(u, -1);
            if (mslot[a][j] < 0) {
                if (j <= 2) {
                    cl_error_set(e, CL_ERR_SCENE, "%s: mass.%s.%c: missing (a point mass needs m, x and y; z is "
                                 "optional)", path, mname[a], "mxyz"[j]);
                    goto fail;
                }
                continue;
            }
            int x = cl_user_parse(u, &ent[mslot[a][j]], e);
            if (x < 0) {
                goto fail;
            }
            *c[j] = cl_user_tree(u, x);
        }
    }
    int slots[3] = {iL, iT, iV};
    struct cl_sym_expr *dst[3] = {&u->read.sym.L, &u->read.sym.T, &u->read.sym.V};
    for (int j = 0; j < 3; j++) {
        if (slots[j] >= 0) {
            int x = cl_user_parse(u, &ent[slots[j]], e);
            if (x < 0) {
                goto fail;
            }
            *dst[j] = cl_user_tree(u, x);
        }
    }
    u->read.sym.nmass = nmass;
    u->read.sym.mass = masses;
    snprintf(u->read.doc, sizeof u->read.doc, "Lagrangian system of %d coordinates from the scene", u->read.ncoord);
    u->sys.doc = u->read.doc;
    if (cl_user_finish(u, &massmatrix_ops, e) != CL_OK) {
        goto fail;
    }
    u->read.sym.mass = NULL; /* masses lived on this stack: the derivation is done */
    /* the drawing: every point mass a bob at its (x, y) (z is not drawn), then [draw] (after the
     * derivation, whose messages about the masses' expressions come first) */
    for (int a = 0; a < nmass; a++) {
        const struct cl_scene_entry *ex = &ent[mslot[a][1]], *ey = &ent[mslot[a][2]];
        if (cl_user_draw_point(u, mname[a], ex->value, ey->value, ex, ey, e) != CL_OK) {
            goto fail;
        }
    }
    if (cl_user_read_draw(u, ent, n, e) != CL_OK) {
        goto fail;
    }
    return &u->sys;
fail:
    cl_user_destroy(&u->sys);
    return NULL;
}

const struct cl_system_factory cl_system_lagrangian_factory = {
    .name = "lagrangian",
    .doc = "a mechanical system from its Lagrangian L(q, q_dot, t) in the scene ([lagrangian], [mass.NAME])",
    .builtin = NULL,
    .create = lagrangian_create,
    .destroy = cl_user_destroy,
};
