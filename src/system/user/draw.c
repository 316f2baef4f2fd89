/* draw.c - the drawing of a system written in the scene ([mass.NAME] positions and [draw]):
 * positions evaluated by expr.c from the texts, rods and springs between named points. */
#include "system/user/user.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The names a drawn position may use: the state, t, the parameters (the first names, in this
 * order: cl_user_read_common adds them so). */
static int draw_nnames(const struct cl_user *u)
{
    return u->read.dim + 1 + u->read.np;
}

static int u_draw_points(double t, const double *y, const double *p, double *xy, const void *ctx)
{
    const struct cl_user *u = ctx;
    double v[CL_USER_NAMES];
    char why[300];
    for (int i = 0; i < u->read.dim; i++) {
        v[i] = y[i];
    }
    v[u->read.dim] = t;
    for (int j = 0; j < u->read.np; j++) {
        v[u->read.dim + 1 + j] = p[j];
    }
    for (int i = 0; i < u->draw.ndraw; i++) {
        for (int c = 0; c < 2; c++) {
            if (cl_expr_eval_vars(u->draw.draw_text[i][c], u->read.name_str, v, draw_nnames(u), &xy[2 * i + c], why,
                                  sizeof why) != 0) {
                return 1;
            }
        }
    }
    return 0;
}

static int draw_find(const struct cl_user *u, const char *name)
{
    for (int i = 0; i < u->draw.ndraw; i++) {
        if (strcmp(u->draw.draw_name[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

/* Check text as a drawn position; *moving = 1 when it uses the state or t. 0, or -1 (e filled). */
static int draw_check(struct cl_user *u, const char *text, const struct cl_scene_entry *en, int *moving,
                      struct cl_error *e)
{
    char why[600], unknown[128], what[1200];
    struct cl_expr_node *nodes = malloc(CL_USER_NODES * sizeof *nodes);
    int root = -1;
    if (!nodes) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return -1;
    }
    int rc = cl_expr_parse(text, u->read.name_str, draw_nnames(u), nodes, CL_USER_NODES, &root, unknown, sizeof unknown,
                           why, sizeof why);
    if (rc < 0) {
        if (rc == -3) {
            snprintf(what, sizeof what, "unknown name '%s' in '%.300s' (a drawn position takes the state, t and "
                     "[parameters])", unknown, text);
        } else {
            snprintf(what, sizeof what, "'%.300s': %.600s", text, why);
        }
        free(nodes);
        cl_user_fail(u, en, e, what);
        return -1;
    }
    for (int i = 0; i < rc; i++) {
        *moving |= nodes[i].op == CL_EX_VAR && nodes[i].ix <= u->read.dim; /* the state, or t (index dim) */
    }
    free(nodes);
    return 0;
}

enum cl_status cl_user_draw_point(struct cl_user *u, const char *name, const char *x, const char *y,
                                  const struct cl_scene_entry *ex, const struct cl_scene_entry *ey, struct cl_error *e)
{
    char why[300];
    if (u->draw.ndraw >= CL_DRAW_MAX) {
        snprintf(why, sizeof why, "more than %d drawn points", CL_DRAW_MAX);
        return cl_user_fail(u, ex, e, why);
    }
    if (draw_find(u, name) >= 0) {
        snprintf(why, sizeof why, "'%s' is drawn already (as a point mass [mass.%s], or twice in [draw])", name, name);
        return cl_user_fail(u, ex, e, why);
    }
    int moving = 0;
    if (draw_check(u, x, ex, &moving, e) != 0 || draw_check(u, y, ey, &moving, e) != 0) {
        return e->code;
    }
    int i = u->draw.ndraw;
    snprintf(u->draw.draw_name[i], CL_USER_NAME, "%s", name);
    u->draw.draw_name_ptr[i] = u->draw.draw_name[i];
    u->draw.draw_text[i][0] = strdup(x);
    u->draw.draw_text[i][1] = strdup(y);
    u->draw.ndraw++; /* owns the texts from here (freed by cl_user_destroy) */
    if (!u->draw.draw_text[i][0] || !u->draw.draw_text[i][1]) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    u->draw.draw_kind[i] = moving ? CL_DRAW_BOB : CL_DRAW_PIVOT;
    return CL_OK;
}

/* "x, y" split at its top-level comma into two trimmed texts (malloc'ed together in *buf).
 * 0, or -1 when there are not exactly two parts. */
static int split_pair(const char *v, char **buf, const char **a, const char **b)
{
    int depth = 0, at = -1, commas = 0;
    for (int i = 0; v[i]; i++) {
        depth += v[i] == '(' ? 1 : v[i] == ')' ? -1 : 0;
        if (v[i] == ',' && depth == 0) {
            at = commas++ ? at : i;
        }
    }
    if (commas != 1 || !(*buf = strdup(v))) {
        return -1;
    }
    char *s = *buf, *c = s + at;
    *c = '\0';
    for (char *part[2] = {s, c + 1}, **q = part; q < part + 2; q++) {
        while (**q == ' ' || **q == '\t') {
            (*q)++;
        }
        size_t n = strlen(*q);
        while (n && ((*q)[n - 1] == ' ' || (*q)[n - 1] == '\t')) {
            (*q)[--n] = '\0';
        }
        *(q == part ? a : b) = *q;
    }
    return **a && **b ? 0 : -1;
}

/* draw.rods or draw.springs: "a-b, c-d" into u->draw.draw_links. */
static enum cl_status draw_links(struct cl_user *u, const struct cl_scene_entry *en, enum cl_draw_link_kind kind,
                                 struct cl_error *e)
{
    char buf[sizeof en->value], why[1200];
    snprintf(buf, sizeof buf, "%s", en->value);
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *dash = strchr(tok, '-'), *end[2];
        int ix[2] = {-1, -1};
        if (!dash || strchr(dash + 1, '-')) {
            snprintf(why, sizeof why, "'%.100s' is not a pair of points (expected NAME-NAME, e.g. pivot-bob1, "
                     "separated by commas)", tok);
            return cl_user_fail(u, en, e, why);
        }
        *dash = '\0';
        char *nm[2] = {tok, dash + 1};
        for (int k = 0; k < 2; k++) {
            while (*nm[k] == ' ' || *nm[k] == '\t') {
                nm[k]++;
            }
            end[k] = nm[k] + strlen(nm[k]);
            while (end[k] > nm[k] && (end[k][-1] == ' ' || end[k][-1] == '\t')) {
                *--end[k] = '\0';
            }
            if ((ix[k] = draw_find(u, nm[k])) < 0) {
                char list[600];
                size_t m = 0;
                for (int j = 0; j < u->draw.ndraw && m < sizeof list; j++) {
                    m += (size_t)snprintf(list + m, sizeof list - m, "%s%s", j ? ", " : "", u->draw.draw_name[j]);
                }
                snprintf(why, sizeof why, "'%.100s' is not a drawn point (the points: %.600s; a point is NAME = x, y in "
                         "[draw], or a point mass [mass.NAME])", nm[k], u->draw.ndraw ? list : "none");
                return cl_user_fail(u, en, e, why);
            }
        }
        if (ix[0] == ix[1]) {
            snprintf(why, sizeof why, "'%s-%s' joins a point to itself", nm[0], nm[1]);
            return cl_user_fail(u, en, e, why);
        }
        if (u->draw.ndlinks >= 2 * CL_DRAW_MAX) {
            snprintf(why, sizeof why, "more than %d rods and springs", 2 * CL_DRAW_MAX);
            return cl_user_fail(u, en, e, why);
        }
        u->draw.draw_links[u->draw.ndlinks++] = (struct cl_draw_link){ix[0], ix[1], kind};
    }
    return CL_OK;
}

enum cl_status cl_user_read_draw(struct cl_user *u, struct cl_scene_entry *ent, int n, struct cl_error *e)
{
    const struct cl_scene_entry *rods = NULL, *springs = NULL;
    char why[400];
    const char *rest;
    for (int i = 0; i < n; i++) {
        if (!cl_user_prefixed(ent[i].key, "draw", &rest)) {
            continue;
        }
        ent[i].used = 1;
        if (strcmp(rest, "rods") == 0 || strcmp(rest, "springs") == 0) {
            *(rest[0] == 'r' ? &rods : &springs) = &ent[i];
            continue;
        }
        if (strcmp(rest, "unit") == 0) {
            if (strlen(ent[i].value) >= sizeof u->draw.draw_unit || !cl_user_unit_ok(ent[i].value)) {
                return cl_user_fail(u, &ent[i], e, CL_USER_UNIT_WHY "m");
            }
            snprintf(u->draw.draw_unit, sizeof u->draw.draw_unit, "%s", ent[i].value);
            continue;
        }
        int ok = rest[0] && (isalpha((unsigned char)rest[0]) || rest[0] == '_') && strlen(rest) < CL_USER_NAME;
        for (const char *c = rest; ok && *c; c++) {
            ok = isalnum((unsigned char)*c) || *c == '_';
        }
        if (!ok) {
            snprintf(why, sizeof why, "'%.100s' cannot name a drawn point (expected a name of letters, digits and _, "
                     "or rods, springs, unit)", rest);
            return cl_user_fail(u, &ent[i], e, why);
        }
        char *buf = NULL;
        const char *x = NULL, *y = NULL;
        if (split_pair(ent[i].value, &buf, &x, &y) != 0) {
            free(buf);
            return cl_user_fail(u, &ent[i], e, "expected the position 'x, y': two expressions separated by a comma");
        }
        enum cl_status st = cl_user_draw_point(u, rest, x, y, &ent[i], &ent[i], e);
        free(buf);
        if (st != CL_OK) {
            return st;
        }
    }
    if ((rods && draw_links(u, rods, CL_DRAW_ROD, e) != CL_OK) ||
        (springs && draw_links(u, springs, CL_DRAW_SPRING, e) != CL_OK)) {
        return e->code;
    }
    if (u->draw.ndraw > 0) {
        u->draw.drawing = (struct cl_drawing){.npoints = u->draw.ndraw, .names = u->draw.draw_name_ptr, .kinds = u->draw.draw_kind,
                                         .nlinks = u->draw.ndlinks, .links = u->draw.draw_links, .unit = u->draw.draw_unit,
                                         .points = u_draw_points};
        u->sys.drawing = &u->draw.drawing;
    }
    return CL_OK;
}
