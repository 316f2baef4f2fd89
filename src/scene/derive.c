/* derive.c - values that are expressions of other values. A parameter, an effect parameter or an
 * initial value may be written as an expression of the parameters, the effect parameters (of effects
 * that are on) and the initial values, each named by the last part of its key (parameters.E is E,
 * initial.py is py, effects.c1 is c1), swept keys included:
 *     initial.px = sqrt(2*E - py^2 - y^2 + 2*y^3/3)
 * At load, resolve.c hands every value that does not read as a number to cl_derive_add, which keeps
 * it when it names such keys (an unknown name is refused there); cl_derive_prepare then orders the
 * kept keys so that each comes after the keys it uses, whatever their order in the file (a cycle, a
 * name of an effect that is off and an ambiguous name are refused, naming the line and the key), and
 * evaluates them for the scene. cl_derive_eval evaluates them again for every sweep member, after the
 * member's swept values (cl_scene_member): a value that has no real value there (sqrt or log of a
 * negative number, a division by zero: expr.c says which) or is out of its key's range fails the member
 * with that reason; without a sweep it refuses the scene. A value that is a number is read as before,
 * by cl_resolve_value alone: scenes without such expressions are read exactly as they always were. */
#include "scene/scene_int.h"
#include "expr.h"

#include <stdlib.h>
#include <string.h>

/* The names a value may use, in cl_system_keys order (the indices of struct cl_scene_derived.uses),
 * with their values in a scene. */
struct names {
    int n;
    char name[CL_DERIVE_NAMES][96];    /* the key's last part: "E" for parameters.E */
    const char *ptr[CL_DERIVE_NAMES];
    double val[CL_DERIVE_NAMES];       /* the value in the scene the table was made from */
    struct cl_syskey key[CL_DERIVE_NAMES];
};

static double value_of(const struct cl_scene *sc, const struct cl_syskey *k)
{
    return k->kind == CL_SK_PARAM ? sc->param[k->i] : k->kind == CL_SK_INITIAL ? sc->initial[k->i]
                                                                             : sc->effect_param[k->i][k->j];
}

struct names_walk {
    const struct cl_scene *sc;
    struct names *nm;
};

static int name_fn(const struct cl_syskey *k, void *user)
{
    struct names_walk *w = user;
    struct names *nm = w->nm;
    if (k->kind == CL_SK_EFFECT || nm->n == CL_DERIVE_NAMES) {
        return 0;
    }
    const char *dot = strchr(k->name, '.');
    snprintf(nm->name[nm->n], sizeof nm->name[0], "%s", dot ? dot + 1 : k->name);
    nm->ptr[nm->n] = nm->name[nm->n];
    nm->val[nm->n] = value_of(w->sc, k);
    nm->key[nm->n++] = *k;
    return 0;
}

static void names_of(const struct cl_scene *sc, struct names *nm)
{
    struct names_walk w = {sc, nm};
    nm->n = 0;
    cl_system_keys(sc->sys, name_fn, &w);
}

/* Parse text over the names: uses[] marks each name it uses. Returns how many it uses (0: numbers
 * only), -1 on a syntax error, -3 for an unknown name (unknown[] the name, why[] its column). */
static int parse_uses(const char *text, const struct names *nm, unsigned char *uses, char *unknown, size_t ul,
                      char *why, size_t wl)
{
    int cap = (int)strlen(text) + 1, root, count = 0;
    struct cl_expr_node *tree = malloc((size_t)cap * sizeof *tree); /* at most one node per character */
    if (!tree) {
        snprintf(why, wl, "out of memory");
        return -1;
    }
    int rc = cl_expr_parse(text, nm->ptr, nm->n, tree, cap, &root, unknown, ul, why, wl);
    memset(uses, 0, CL_DERIVE_NAMES);
    for (int i = 0; i < rc; i++) {
        if (tree[i].op == CL_EX_VAR && !uses[tree[i].ix]) {
            uses[tree[i].ix] = 1;
            count++;
        }
    }
    free(tree);
    return rc < 0 ? rc : count;
}

int cl_derive_add(struct reader *r, int i, const struct keyref *ref, char *what, size_t wl)
{
    struct names nm;
    unsigned char uses[CL_DERIVE_NAMES];
    char unknown[128], why[1024], cb[64];
    const char *text = r->ent[i].value;
    if (ref->k || ref->s.kind == CL_SK_EFFECT || r->nderived == MAX_ENTRIES) {
        return -1;
    }
    names_of(r->sc, &nm);
    int rc = parse_uses(text, &nm, uses, unknown, sizeof unknown, why, sizeof why);
    if (rc == -3) {
        const char *rest = strncmp(why, "unknown name", 12) == 0 ? why + 12 : why;
        snprintf(what, wl, "'%s': unknown name '%s'%s (expected a number, or an expression of numbers and the "
                 "parameters, initial values and effect parameters by name)", cl_resolve_clip(text, cb), unknown, rest);
        return -1;
    }
    if (rc <= 0) {
        return -1; /* a syntax error, or numbers only: the caller's message says what is wrong */
    }
    r->derived[r->nderived++] = i;
    return 0;
}

/* The keys of sc->derived[0 .. n) that d uses: dep[k] = 1. */
static void deps_of(const struct cl_scene *sc, int n, const struct cl_scene_derived *d, unsigned char *dep)
{
    for (int k = 0; k < n; k++) {
        dep[k] = d->uses[sc->derived[k].self];
    }
}

/* A cycle among the keys not placed (placed[k] = 0; each uses one of them): its keys, "KEY = TEXT -> ... ->
 * KEY", into buf; *first the one that comes first in the scene. */
static void find_cycle(const struct cl_scene *sc, int n, const int *placed, int *first, char *buf, size_t len)
{
    int path[MAX_ENTRIES], on[MAX_ENTRIES] = {0}, np = 0, cur = 0;
    unsigned char dep[MAX_ENTRIES];
    while (placed[cur]) {
        cur++;
    }
    while (!on[cur]) { /* walk from key to a key it uses until one repeats */
        on[cur] = 1;
        path[np++] = cur;
        deps_of(sc, n, &sc->derived[cur], dep);
        int next = 0;
        while (next < n && (placed[next] || !dep[next])) {
            next++;
        }
        cur = next;
    }
    int from = 0;
    while (path[from] != cur) {
        from++;
    }
    size_t m = 0;
    char cb[64];
    *first = cur;
    for (int k = from; k < np; k++) {
        const struct cl_scene_derived *d = &sc->derived[path[k]];
        *first = path[k] < *first ? path[k] : *first; /* sc->derived is still in scene order */
        if (m < len) {
            m += (size_t)snprintf(buf + m, len - m, "%s = %s -> ", d->key, cl_resolve_clip(d->text, cb));
        }
    }
    if (m < len) {
        snprintf(buf + m, len - m, "%s", sc->derived[cur].key);
    }
}

/* sc->derived, in scene order, in dependency order: each key after every key it uses. 0, or -1 with
 * e filled (a cycle). */
static enum cl_status sort_keys(struct cl_scene *sc, int n, struct cl_error *e)
{
    int placed[MAX_ENTRIES] = {0}, order[MAX_ENTRIES], no = 0;
    unsigned char dep[MAX_ENTRIES];
    while (no < n) {
        int k = 0, ready = 0;
        for (; k < n && !ready; k++) { /* the first key in scene order whose keys are all placed */
            if (placed[k]) {
                continue;
            }
            deps_of(sc, n, &sc->derived[k], dep);
            ready = 1;
            for (int j = 0; j < n; j++) {
                ready = ready && (!dep[j] || placed[j]);
            }
        }
        if (!ready) {
            char cycle[900], wb[CL_PATH_MAX + 32];
            int first;
            find_cycle(sc, n, placed, &first, cycle, sizeof cycle);
            const struct cl_scene_derived *d = &sc->derived[first];
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: its value depends on itself: %s (expected values that "
                                "do not depend on each other in a cycle)", cl_util_where(sc->path, d->line, wb,
                                                                                         sizeof wb), d->key, cycle);
        }
        placed[k - 1] = 1;
        order[no++] = k - 1;
    }
    struct cl_scene_derived *sorted = n > 0 ? malloc((size_t)n * sizeof *sorted) : NULL;
    if (!sorted) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; k < n; k++) {
        sorted[k] = sc->derived[order[k]];
    }
    free(sc->derived);
    sc->derived = sorted;
    return CL_OK;
}

/* A name d uses that it may not: an effect parameter of an effect that is off, or a name that two keys
 * share. 0, or -1 with what[] filled. */
static int check_names(const struct cl_scene *sc, const struct names *nm, const struct cl_scene_derived *d,
                       char *what, size_t wl)
{
    char cb[64];
    for (int i = 0; i < nm->n; i++) {
        if (!d->uses[i]) {
            continue;
        }
        const struct cl_syskey *k = &nm->key[i];
        if (k->kind == CL_SK_EFFECT_PARAM && !sc->effect_on[k->i]) {
            const char *eff = sc->sys->effects[k->i].name;
            snprintf(what, wl, "'%s': %s is a parameter of the effect %s, which is off (expected effects.%s = on)",
                     cl_resolve_clip(d->text, cb), nm->name[i], eff, eff);
            return -1;
        }
        for (int j = 0; j < nm->n; j++) {
            if (j != i && strcmp(nm->name[j], nm->name[i]) == 0) {
                snprintf(what, wl, "'%s': %s names both %s and %s (expected a number, or the one key written in "
                         "full as a number)", cl_resolve_clip(d->text, cb), nm->name[i], k->name, nm->key[j].name);
                return -1;
            }
        }
    }
    return 0;
}

/* Evaluate sc->derived in order from sc's values; 0, or -1 with what[] and *bad the key that has no value. */
static int eval_all(struct cl_scene *sc, char *what, size_t wl, int *bad)
{
    struct names nm;
    names_of(sc, &nm);
    for (int k = 0; k < sc->nderived; k++) {
        struct cl_scene_derived *d = &sc->derived[k];
        char why[768], num[40], cb[64];
        double x = 0.0;
        int rc = cl_expr_eval_real(d->text, nm.ptr, nm.val, nm.n, &x, why, sizeof why);
        struct keyref ref = {NULL, d->s};
        snprintf(num, sizeof num, "%.17g", x); /* read back exactly, with the key's range check */
        if (rc == 0 && cl_resolve_value(sc, &ref, num, why, sizeof why) == 0) {
            nm.val[d->self] = x;
            continue;
        }
        size_t m = (size_t)snprintf(what, wl, rc == -2 ? "%s = %s: no real value (%s)" : "%s = %s: %s", d->key,
                                    cl_resolve_clip(d->text, cb), why);
        for (int i = 0, first = 1; i < nm.n; i++) {
            if (d->uses[i] && m < wl) {
                m += (size_t)snprintf(what + m, wl - m, "%s%s = %.6g", first ? " for " : ", ", nm.name[i], nm.val[i]);
                first = 0;
            }
        }
        *bad = k;
        return -1;
    }
    return 0;
}

int cl_derive_eval(struct cl_scene *sc, char *what, size_t wl)
{
    int bad;
    return sc->nderived ? eval_all(sc, what, wl, &bad) : 0;
}

enum cl_status cl_derive_prepare(struct cl_scene *sc, struct reader *r, struct cl_error *e)
{
    int n = r->nderived;
    char what[1024], wb[CL_PATH_MAX + 32], unknown[128];
    struct names nm;
    if (!n) {
        return CL_OK;
    }
    if (!(sc->derived = calloc((size_t)n, sizeof *sc->derived))) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    sc->nderived = n;
    names_of(sc, &nm);
    for (int k = 0; k < n; k++) {
        const struct cl_scene_entry *en = &r->ent[r->derived[k]];
        struct cl_scene_derived *d = &sc->derived[k];
        snprintf(d->key, sizeof d->key, "%.95s", en->key); /* system keys are shorter (cl_syskey.name) */
        snprintf(d->text, sizeof d->text, "%s", en->value);
        d->line = en->line;
        d->self = -1;
        for (int i = 0; i < nm.n; i++) {
            if (strcmp(nm.key[i].name, en->key) == 0) {
                d->self = i;
                d->s = nm.key[i];
            }
        }
        if (d->self < 0 || parse_uses(d->text, &nm, d->uses, unknown, sizeof unknown, what, sizeof what) <= 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: internal: not an expression of the keys",
                                cl_util_where(sc->path, d->line, wb, sizeof wb), d->key);
        }
        if (check_names(sc, &nm, d, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_util_where(sc->path, d->line, wb, sizeof wb), d->key,
                                what);
        }
    }
    enum cl_status st = sort_keys(sc, n, e);
    int bad;
    if (st == CL_OK && eval_all(sc, what, sizeof what, &bad) != 0 && !sc->sweep_n) {
        /* without a sweep the scene is its one member: refused at load; a sweep's members fail one by one */
        return cl_error_set(e, CL_ERR_SCENE, "%s: %s", cl_util_where(sc->path, sc->derived[bad].line, wb, sizeof wb),
                            what);
    }
    return st;
}
