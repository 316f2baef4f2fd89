/* system_user.c - what the systems a scene defines share: their names and parameters from the
 * scene's entries, effects ([effect.NAME] with its switch effects.NAME and its parameters
 * effects.PARAM, like the built-in systems' effects), parsing expressions into trees (expr.c,
 * the one expression language of scenes), the derivation (symbolic.cc), the compiled code
 * (compiled.c), the drawing ([draw] and the point masses: positions evaluated by expr.c from the
 * texts, rods and springs between named points), and the struct cl_system the rest of chaoslab sees.
 *
 * Names never reach the generated C (symbols are printed as y[i], p[j], q[k]); they are still
 * checked to be identifiers that are not C keywords or function names, so no name can be read as
 * anything but a name. parameters.* and initial.* and effects.* are read here for their names and
 * defaults only: the scene's second pass sets their values (sweeps included) as for any system. */
#include "system/user/user.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *const reserved[] = {
    /* C keywords (C11) */
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum", "extern",
    "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return", "short", "signed",
    "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Bool",
    "_Complex", "_Imaginary", "_Alignas", "_Alignof", "_Atomic", "_Generic", "_Noreturn", "_Static_assert",
    "_Thread_local", "asm", "main",
    /* the expression language's own names */
    "t", "pi", "e", "sqrt", "sin", "cos", "tan", "exp", "log", "abs",
    /* C library functions the generated code or math.h may use */
    "fabs", "pow", "isfinite", "isnan", "isinf", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "floor",
    "ceil", "fmod", "hypot", "cbrt", "exp2", "log2", "log10", "log1p", "expm1", "round", "trunc", "fmin", "fmax",
    "system", "exit", "abort", "malloc", "free", "printf", "errno", "NULL", NULL};

int cl_user_check_name(const char *name, char *why, size_t len)
{
    size_t n = strlen(name);
    if (n == 0) {
        snprintf(why, len, "empty name");
        return -1;
    }
    if (n >= CL_USER_NAME) {
        snprintf(why, len, "name '%.20s...' is longer than %d characters", name, CL_USER_NAME - 1);
        return -1;
    }
    if (!isalpha((unsigned char)name[0]) && name[0] != '_') {
        snprintf(why, len, "'%s' is not a name (expected a letter or '_', then letters, digits or '_')", name);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        if (!isalnum((unsigned char)name[i]) && name[i] != '_') {
            snprintf(why, len, "'%s' is not a name (expected letters, digits or '_' only)", name);
            return -1;
        }
    }
    if (strncmp(name, "cl_", 3) == 0 || strncmp(name, "__", 2) == 0) {
        snprintf(why, len, "'%s' is reserved (names may not start with cl_ or __)", name);
        return -1;
    }
    for (int i = 0; reserved[i]; i++) {
        if (strcmp(name, reserved[i]) == 0) {
            snprintf(why, len, "'%s' is reserved (a C keyword, a function or a name of the expression language)", name);
            return -1;
        }
    }
    return 0;
}

const char *cl_user_where(const struct cl_user *u, const struct cl_scene_entry *en, char *buf, size_t len)
{
    if (!en) {
        snprintf(buf, len, "%.600s", u->path);
    } else if (en->line > 0) {
        snprintf(buf, len, "%.600s:%d", u->path, en->line);
    } else {
        snprintf(buf, len, "--set");
    }
    return buf;
}

static enum cl_status fail_at(const struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e,
                              const char *what)
{
    char wb[700];
    return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_user_where(u, en, wb, sizeof wb), en ? en->key : "system",
                        what);
}

/* 1 when s can be a unit: at most 39 bytes of letters, digits, spaces, / * ^ . - + ( ) % _ and
 * well-formed UTF-8 letters and signs from U+00A0 on (µ, °, Ω, ·). A unit reaches figure labels
 * and gnuplot: no quote, backquote, $, @, backslash, ;, # or control character can be one. */
static int unit_ok(const char *s)
{
    const unsigned char *c = (const unsigned char *)s;
    if (strlen(s) >= 40) {
        return 0;
    }
    while (*c) {
        if (*c < 0x80) {
            if (!isalnum(*c) && !strchr(" /*^.-+()%_", *c)) {
                return 0;
            }
            c++;
            continue;
        }
        int n = *c >= 0xf0 && *c <= 0xf4 ? 3 : *c >= 0xe0 ? 2 : *c >= 0xc2 ? 1 : -1; /* continuation bytes */
        if (n < 0 || *c > 0xf4) {
            return 0;
        }
        unsigned long cp = *c & (0x3f >> n);
        for (int k = 1; k <= n; k++) {
            if ((c[k] & 0xc0) != 0x80) {
                return 0;
            }
            cp = cp << 6 | (c[k] & 0x3f);
        }
        if (cp < 0xa0 || (n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) ||
            (cp >= 0xd800 && cp <= 0xdfff)) {
            return 0; /* C1 controls, overlong forms, surrogates */
        }
        c += n + 1;
    }
    return 1;
}

#define UNIT_WHY "expected a unit of at most 39 characters: letters, digits, spaces and / * ^ . - + ( ) % _ " \
                 "(UTF-8 signs such as \xc2\xb5 \xc2\xb0 \xce\xa9 too), e.g. "

struct cl_user *cl_user_new(enum cl_sym_kind kind, const char *name, const char *path, struct cl_error *e)
{
    struct cl_user *u = calloc(1, sizeof *u);
    if (!u) {
        cl_error_set(e, CL_ERR_NOMEM, "%s: system %s: out of memory", path, name);
        return NULL;
    }
    u->kind = kind;
    u->path = path;
    u->sys.name = name;
    u->sys.time_name = "t";
    for (int i = 0; i < CL_MAX_EFFECTS; i++) {
        u->ecompiled[i] = -1;
        u->symeff[i].R.root = u->symeff[i].V.root = -1;
        for (int j = 0; j < CL_MAX_DIM; j++) {
            u->symeff[i].term[j].root = -1;
        }
    }
    for (int j = 0; j < CL_MAX_DIM; j++) {
        u->sym.rhs[j].root = -1;
    }
    u->sym.energy.root = u->sym.L.root = u->sym.T.root = u->sym.V.root = -1;
    return u;
}

static int find_name(const struct cl_user *u, const char *name)
{
    for (int i = 0; i < u->nnames; i++) {
        if (strcmp(u->name_str[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

static int add_name(struct cl_user *u, const char *name, enum cl_sym_role role, int ix)
{
    u->names[u->nnames] = (struct cl_sym_name){name, role, ix, -1};
    u->name_str[u->nnames] = name;
    return u->nnames++;
}

enum cl_status cl_user_add_state(struct cl_user *u, const char *name, const struct cl_scene_entry *en,
                                 struct cl_error *e)
{
    char why[300];
    if (u->dim >= CL_MAX_DIM) {
        snprintf(why, sizeof why, "more than %d state variables (chaoslab's largest state)", CL_MAX_DIM);
        return fail_at(u, en, e, why);
    }
    if (cl_user_check_name(name, why, sizeof why) != 0) {
        return fail_at(u, en, e, why);
    }
    for (int i = 0; i < u->dim; i++) {
        if (strcmp(u->state[i], name) == 0) {
            snprintf(why, sizeof why, "'%s' is named twice", name);
            return fail_at(u, en, e, why);
        }
    }
    int i = u->dim++;
    snprintf(u->state[i], CL_USER_NAME, "%s", name);
    u->state_ptr[i] = u->state[i];
    u->unit_ptr[i] = u->sunit[i]; /* "1" unless [units] says otherwise (read_common) */
    u->rate_of[i] = -1;
    u->state_ent[i] = en;
    return CL_OK;
}

static int prefixed(const char *key, const char *group, const char **rest)
{
    size_t n = strlen(group);
    if (strncmp(key, group, n) == 0 && key[n] == '.') {
        *rest = key + n + 1;
        return 1;
    }
    return 0;
}

/* The default of a parameter: its value when it is a constant expression, else 0 (a sweep or an
 * error, which the scene's second pass reads or reports). */
static double default_of(const char *value)
{
    double v = 0.0;
    char why[200];
    if (cl_util_is_sweep(value) || cl_expr_eval(value, &v, why, sizeof why) != 0) {
        return 0.0;
    }
    return v;
}

static int effect_index(const struct cl_user *u, const char *name)
{
    for (int i = 0; i < u->neff; i++) {
        if (strcmp(u->ename[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

enum cl_status cl_user_read_common(struct cl_user *u, struct cl_scene_entry *ent, int n,
                                   int (*effect_key)(const struct cl_user *u, const char *key, char *why, size_t len),
                                   struct cl_error *e)
{
    char why[400];
    const char *rest;
    /* the state, then t, in the names */
    for (int i = 0; i < u->dim; i++) {
        add_name(u, u->state[i], CL_SYM_STATE, i);
    }
    add_name(u, "t", CL_SYM_TIME, 0);
    /* parameters */
    for (int i = 0; i < n; i++) {
        if (!prefixed(ent[i].key, "parameters", &rest)) {
            continue;
        }
        if (cl_user_check_name(rest, why, sizeof why) != 0) {
            return fail_at(u, &ent[i], e, why);
        }
        if (find_name(u, rest) >= 0) {
            snprintf(why, sizeof why, "'%s' is already the name of a state variable", rest);
            return fail_at(u, &ent[i], e, why);
        }
        if (u->np >= CL_MAX_PARAMS) {
            snprintf(why, sizeof why, "more than %d parameters", CL_MAX_PARAMS);
            return fail_at(u, &ent[i], e, why);
        }
        int j = u->np++;
        snprintf(u->pname[j], CL_USER_NAME, "%s", rest);
        u->params[j] = (struct cl_param){u->pname[j], default_of(ent[i].value), "", CL_ANY, "parameter of the scene"};
        add_name(u, u->pname[j], CL_SYM_PARAM, j);
    }
    /* effects: [effect.NAME] sections declare them */
    for (int i = 0; i < n; i++) {
        if (!prefixed(ent[i].key, "effect", &rest)) {
            continue;
        }
        const char *dot = strchr(rest, '.');
        char name[CL_USER_NAME + 8];
        snprintf(name, sizeof name, "%.*s", dot ? (int)(dot - rest) : (int)strlen(rest), rest);
        if (!dot) {
            return fail_at(u, &ent[i], e, "expected a key inside a section [effect.NAME]");
        }
        if (cl_user_check_name(name, why, sizeof why) != 0) {
            return fail_at(u, &ent[i], e, why);
        }
        if (effect_index(u, name) < 0) {
            if (u->neff >= CL_MAX_EFFECTS) {
                snprintf(why, sizeof why, "more than %d effects", CL_MAX_EFFECTS);
                return fail_at(u, &ent[i], e, why);
            }
            snprintf(u->ename[u->neff++], CL_USER_NAME, "%.63s", name);
        }
    }
    /* effects.*: switches of declared effects, or effect parameters */
    for (int i = 0; i < n; i++) {
        if (!prefixed(ent[i].key, "effects", &rest)) {
            continue;
        }
        int k = effect_index(u, rest);
        if (k >= 0) {
            if (cl_util_parse_bool(ent[i].value, &u->eon[k]) != 0) {
                return fail_at(u, &ent[i], e, "expected on or off");
            }
            continue;
        }
        if (cl_user_check_name(rest, why, sizeof why) != 0) {
            return fail_at(u, &ent[i], e, why);
        }
        if (find_name(u, rest) >= 0) {
            snprintf(why, sizeof why, "'%s' is already a parameter or state variable", rest);
            return fail_at(u, &ent[i], e, why);
        }
        if (u->nnames >= CL_USER_NAMES) {
            return fail_at(u, &ent[i], e, "too many effect parameters");
        }
        int j = add_name(u, rest, CL_SYM_EPARAM, -1);
        u->eparam_ent[j] = &ent[i];
    }
    /* [effect.NAME] keys: parsed once every name is known */
    for (int k = 0; k < u->neff; k++) {
        u->effect_expr_from[k] = u->nexpr;
        for (int i = 0; i < n; i++) {
            char pre[CL_USER_NAME + 16];
            snprintf(pre, sizeof pre, "effect.%s", u->ename[k]);
            if (!prefixed(ent[i].key, pre, &rest)) {
                continue;
            }
            ent[i].used = 1;
            int slot = effect_key(u, rest, why, sizeof why);
            if (slot < 0) {
                return fail_at(u, &ent[i], e, why);
            }
            int x = cl_user_parse(u, &ent[i], e);
            if (x < 0) {
                return e->code;
            }
            struct cl_sym_effect *se = &u->symeff[k];
            struct cl_sym_expr *dst = slot == 0 ? &se->R : slot == 1 ? &se->V : &se->term[slot - 2];
            *dst = cl_user_tree(u, x);
        }
        u->effect_expr_to[k] = u->nexpr;
    }
    /* [units]: NAME = unit for a state variable or parameter (a coordinate's velocity gets unit/s) */
    for (int i = 0; i < n; i++) {
        if (!prefixed(ent[i].key, "units", &rest)) {
            continue;
        }
        ent[i].used = 1;
        char *dst = strcmp(rest, "energy") == 0 ? u->eunit : NULL;
        for (int j = 0; j < u->dim; j++) {
            dst = strcmp(u->state[j], rest) == 0 ? u->sunit[j] : dst;
        }
        for (int j = 0; j < u->np; j++) {
            dst = strcmp(u->pname[j], rest) == 0 ? u->punit[j] : dst;
        }
        if (!dst) {
            snprintf(why, sizeof why, "'%.100s' is neither a state variable, a parameter nor energy", rest);
            return fail_at(u, &ent[i], e, why);
        }
        if (strlen(ent[i].value) >= sizeof u->sunit[0] || !unit_ok(ent[i].value)) {
            return fail_at(u, &ent[i], e, UNIT_WHY "rad or m/s");
        }
        snprintf(dst, sizeof u->sunit[0], "%s", ent[i].value);
    }
    /* Without [units]: "1" (as thesis_ivp's y) for the state, the parameters and the energy, a
     * coordinate's velocity its unit per second; a unit is never "" (every column has one). */
    for (int j = 0; j < u->dim; j++) {
        if (u->kind == CL_SYM_LAGRANGIAN && j % 2 == 1 && !u->sunit[j][0]) {
            snprintf(u->sunit[j], sizeof u->sunit[j], "%.30s/s", u->sunit[j - 1][0] ? u->sunit[j - 1] : "1");
        } else if (!u->sunit[j][0]) {
            snprintf(u->sunit[j], sizeof u->sunit[j], "1");
        }
        u->unit_ptr[j] = u->sunit[j];
    }
    for (int j = 0; j < u->np; j++) {
        if (!u->punit[j][0]) {
            snprintf(u->punit[j], sizeof u->punit[j], "1");
        }
        u->params[j].unit = u->punit[j];
    }
    if (!u->eunit[0]) {
        snprintf(u->eunit, sizeof u->eunit, "1");
    }
    /* initial.* must name the state */
    for (int i = 0; i < n; i++) {
        if (prefixed(ent[i].key, "initial", &rest)) {
            int found = 0;
            for (int j = 0; j < u->dim; j++) {
                found |= strcmp(u->state[j], rest) == 0;
            }
            if (!found) {
                char list[600];
                size_t m = 0;
                for (int j = 0; j < u->dim && m < sizeof list; j++) {
                    m += (size_t)snprintf(list + m, sizeof list - m, "%s%s", j ? ", " : "", u->state[j]);
                }
                snprintf(why, sizeof why, "'%.100s' is not a state variable (the state is %.200s)%s", rest, list,
                         u->kind == CL_SYM_ODE ? "; every state variable needs its equation in [equations]" : "");
                return fail_at(u, &ent[i], e, why);
            }
        }
    }
    return CL_OK;
}

/* The name nearest to word among the known ones, for "did you mean". */
static const char *nearest(const struct cl_user *u, const char *word)
{
    const char *best = NULL;
    int bd = 3;
    static const char *const fn[] = {"sqrt", "sin", "cos", "tan", "exp", "log", "abs", "pi", NULL};
    for (int i = 0; i < u->nnames; i++) {
        int d = cl_util_levenshtein(word, u->name_str[i]);
        if (d < bd || (d == bd && !best && d <= 2)) {
            bd = d;
            best = u->name_str[i];
        }
    }
    for (int i = 0; fn[i]; i++) {
        int d = cl_util_levenshtein(word, fn[i]);
        if (d < bd) {
            bd = d;
            best = fn[i];
        }
    }
    return bd <= 2 ? best : NULL;
}

int cl_user_parse(struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e)
{
    char why[900], unknown[128], what[1200];
    if (u->nexpr >= CL_USER_EXPRS) {
        fail_at(u, en, e, "too many expressions in one system");
        return -1;
    }
    struct cl_user_expr *x = &u->expr[u->nexpr];
    x->ent = en;
    if (!(x->nodes = malloc(CL_USER_NODES * sizeof *x->nodes))) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return -1;
    }
    int rc = cl_expr_parse(en->value, u->name_str, u->nnames, x->nodes, CL_USER_NODES, &x->root, unknown,
                           sizeof unknown, why, sizeof why);
    if (rc == -3) {
        const char *col = strstr(why, " at column ");
        const char *near = nearest(u, unknown);
        size_t ul = strlen(unknown);
        char hint[300] = "";
        if (ul > 4 && strcmp(unknown + ul - 4, "_dot") == 0) {
            snprintf(hint, sizeof hint, "; %s is a velocity, but %.*s is not a coordinate", unknown, (int)ul - 4,
                     unknown);
        } else if (near) {
            snprintf(hint, sizeof hint, "; did you mean '%s'?", near);
        } else {
            snprintf(hint, sizeof hint, " (declare it under [parameters])");
        }
        snprintf(what, sizeof what, "unknown name '%s'%s%s", unknown, col ? col : "", hint);
        free(x->nodes);
        x->nodes = NULL;
        fail_at(u, en, e, what);
        return -1;
    }
    if (rc < 0) {
        snprintf(what, sizeof what, "%s", why);
        free(x->nodes);
        x->nodes = NULL;
        fail_at(u, en, e, what);
        return -1;
    }
    return u->nexpr++;
}

struct cl_sym_expr cl_user_tree(const struct cl_user *u, int i)
{
    struct cl_sym_expr s = {NULL, -1};
    if (i >= 0) {
        s.nodes = u->expr[i].nodes;
        s.root = u->expr[i].root;
    }
    return s;
}

/* 1 when expression x uses name index k. */
static int uses(const struct cl_user_expr *x, int k)
{
    for (int i = 0; x->nodes && i <= x->root; i++) {
        if (x->nodes[i].op == CL_EX_VAR && x->nodes[i].ix == k) {
            return 1;
        }
    }
    return 0;
}

/* Each effect parameter belongs to the one effect whose expressions use it. */
static enum cl_status resolve_effect_params(struct cl_user *u, struct cl_error *e)
{
    char why[400];
    for (int k = 0; k < u->nnames; k++) {
        if (u->names[k].role != CL_SYM_EPARAM) {
            continue;
        }
        int owner = -1;
        for (int f = 0; f < u->neff; f++) {
            for (int x = u->effect_expr_from[f]; x < u->effect_expr_to[f]; x++) {
                if (uses(&u->expr[x], k)) {
                    if (owner >= 0 && owner != f) {
                        snprintf(why, sizeof why,
                                 "used by effects %s and %s (an effect parameter belongs to one effect; declare a "
                                 "shared value under [parameters])", u->ename[owner], u->ename[f]);
                        return fail_at(u, u->eparam_ent[k], e, why);
                    }
                    owner = f;
                }
            }
        }
        for (int x = 0; x < u->nexpr; x++) {
            int in_effect = 0;
            for (int f = 0; f < u->neff; f++) {
                in_effect |= x >= u->effect_expr_from[f] && x < u->effect_expr_to[f];
            }
            if (!in_effect && uses(&u->expr[x], k)) {
                snprintf(why, sizeof why, "uses effects.%s, an effect parameter (the system's own expressions take "
                         "[parameters] only)", u->name_str[k]);
                return fail_at(u, u->expr[x].ent, e, why);
            }
        }
        if (owner < 0) {
            return fail_at(u, u->eparam_ent[k], e,
                           "neither an effect's switch nor a parameter used by an effect's expressions "
                           "(effects are declared by sections [effect.NAME])");
        }
        if (u->neparam[owner] >= CL_MAX_EFFECT_PARAMS) {
            snprintf(why, sizeof why, "effect %s has more than %d parameters", u->ename[owner], CL_MAX_EFFECT_PARAMS);
            return fail_at(u, u->eparam_ent[k], e, why);
        }
        int j = u->neparam[owner]++;
        snprintf(u->epname[owner][j], CL_USER_NAME, "%s", u->name_str[k]);
        u->eparams[owner][j] = (struct cl_param){u->epname[owner][j], default_of(u->eparam_ent[k]->value), "", CL_ANY,
                                                 "parameter of the effect"};
        u->names[k].ix = j;
        u->names[k].eff = owner; /* re-indexed to the compiled effects below */
    }
    return CL_OK;
}

/* ---- the instance's callbacks: the compiled functions behind the system's signatures ---- */

static int u_rhs(double t, const double *y, double *f, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    return u->general ? cl_lagrangian_rhs(u, t, y, f, p) : u->rhs(t, y, f, p);
}

static void u_jac(double t, const double *y, double *J, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    if (u->general) {
        cl_lagrangian_jac(u, t, y, J, p);
    } else {
        u->jac(t, y, J, p);
    }
}

static double u_energy(const double *y, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    return u->energy(y, p);
}

static void u_grad(const double *y, double *g, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    u->grad(y, g, p);
}

/* One set of effect callbacks per declared effect index (struct cl_effect's callbacks do not
 * say which effect they serve). */
#define CL_USER_EFFECT(K)                                                                                      \
    static void e##K##_rhs(double t, const double *y, double *f, const double *p, const double *q,            \
                           const void *ctx)                                                                    \
    {                                                                                                          \
        const struct cl_user *u = ctx;                                                                         \
        if (u->general) {                                                                                      \
            cl_lagrangian_effect_rhs(u, K, t, y, f, p, q);                                                     \
        } else {                                                                                               \
            u->eff[K].rhs(t, y, f, p, q);                                                                      \
        }                                                                                                      \
    }                                                                                                          \
    static void e##K##_jac(double t, const double *y, double *J, const double *p, const double *q,            \
                           const void *ctx)                                                                    \
    {                                                                                                          \
        const struct cl_user *u = ctx;                                                                         \
        if (u->general) {                                                                                      \
            cl_lagrangian_effect_jac(u, K, t, y, J, p, q);                                                     \
        } else {                                                                                               \
            u->eff[K].jac(t, y, J, p, q);                                                                      \
        }                                                                                                      \
    }                                                                                                          \
    static double e##K##_power(double t, const double *y, const double *p, const double *q, const void *ctx)  \
    {                                                                                                          \
        const struct cl_user *u = ctx;                                                                         \
        return u->eff[K].power(t, y, p, q);                                                                    \
    }                                                                                                          \
    static double e##K##_energy(const double *y, const double *p, const double *q, const void *ctx)           \
    {                                                                                                          \
        const struct cl_user *u = ctx;                                                                         \
        return u->eff[K].energy(y, p, q);                                                                      \
    }                                                                                                          \
    static void e##K##_grad(const double *y, double *g, const double *p, const double *q, const void *ctx)    \
    {                                                                                                          \
        const struct cl_user *u = ctx;                                                                         \
        u->eff[K].grad(y, g, p, q);                                                                            \
    }
CL_USER_EFFECT(0)
CL_USER_EFFECT(1)
CL_USER_EFFECT(2)
CL_USER_EFFECT(3)
#if CL_MAX_EFFECTS != 4
#error "one CL_USER_EFFECT line per effect"
#endif

static const struct {
    void (*rhs)(double, const double *, double *, const double *, const double *, const void *);
    void (*jac)(double, const double *, double *, const double *, const double *, const void *);
    double (*power)(double, const double *, const double *, const double *, const void *);
    double (*energy)(const double *, const double *, const double *, const void *);
    void (*grad)(const double *, double *, const double *, const double *, const void *);
} effect_fns[CL_MAX_EFFECTS] = {
    {e0_rhs, e0_jac, e0_power, e0_energy, e0_grad},
    {e1_rhs, e1_jac, e1_power, e1_energy, e1_grad},
    {e2_rhs, e2_jac, e2_power, e2_energy, e2_grad},
    {e3_rhs, e3_jac, e3_power, e3_energy, e3_grad},
};

static void *need(struct cl_user *u, const char *name, int *missing)
{
    void *f = cl_compiled_sym(&u->code, name);
    if (!f) {
        *missing = 1;
    }
    return f;
}

enum cl_status cl_user_finish(struct cl_user *u, struct cl_error *e)
{
    char why[1200];
    enum cl_status st = resolve_effect_params(u, e);
    if (st != CL_OK) {
        return st;
    }
    /* only the enabled effects are derived and compiled */
    struct cl_sym_effect on[CL_MAX_EFFECTS];
    int non = 0;
    for (int k = 0; k < u->neff; k++) {
        if (u->eon[k]) {
            u->ecompiled[k] = non;
            on[non] = u->symeff[k];
            on[non].name = u->ename[k];
            non++;
        }
    }
    for (int k = 0; k < u->nnames; k++) {
        if (u->names[k].role == CL_SYM_EPARAM) {
            u->names[k].eff = u->ecompiled[u->names[k].eff];
        }
    }
    u->sym.kind = u->kind;
    u->sym.dim = u->dim;
    u->sym.ncoord = u->ncoord;
    u->sym.nnames = u->nnames;
    u->sym.names = u->names;
    u->sym.neff = non;
    u->sym.eff = on;
    struct cl_sym_result r;
    struct timespec t0, t1;
    if (cl_sym_time_bound() < 0) {
        return cl_error_set(e, CL_ERR_USAGE, "CHAOSLAB_DERIVE_TIMEOUT=%.100s is not a positive number of seconds",
                            getenv("CHAOSLAB_DERIVE_TIMEOUT"));
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int drc = cl_sym_derive(&u->sym, &r, why, sizeof why);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    u->derive_seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (drc != 0) {
        const struct cl_scene_entry *en = NULL;
        if (r.part == CL_SYM_PART_EFFECT) {
            int k = 0, seen = -1;
            for (; k < u->neff; k++) {
                seen += u->eon[k];
                if (seen == r.part_index) {
                    break;
                }
            }
            en = k < u->neff && u->effect_expr_from[k] < u->effect_expr_to[k] ? u->expr[u->effect_expr_from[k]].ent : NULL;
        } else if (r.part == CL_SYM_PART_ENERGY) {
            for (int x = 0; x < u->nexpr; x++) {
                if (strstr(u->expr[x].ent->key, "invariant.")) {
                    en = u->expr[x].ent;
                }
            }
        } else if (u->nexpr > 0) {
            en = u->expr[0].ent; /* the model: L, T or the first equation */
            for (int x = 0; x < u->nexpr; x++) {
                if (strcmp(u->expr[x].ent->key, "lagrangian.L") == 0 || strcmp(u->expr[x].ent->key, "lagrangian.T") == 0) {
                    en = u->expr[x].ent;
                    break;
                }
            }
        }
        for (int x = 0; r.at && x < u->nexpr; x++) { /* the expression whose derivation failed */
            en = u->expr[x].nodes == r.at ? u->expr[x].ent : en;
        }
        return fail_at(u, en, e, why);
    }
    st = cl_compiled_load(r.source, &u->code, e);
    if (st != CL_OK) {
        cl_sym_result_free(&r);
        return st;
    }
    u->equations = r.show;
    r.show = NULL;
    u->general = r.general;
    u->has_energy = r.has_energy;
    int missing = 0;
    if (u->general) {
        u->mb = (cl_u_mb_fn)need(u, "cl_u_mb", &missing);
        u->dmb = (cl_u_dmb_fn)need(u, "cl_u_dmb", &missing);
    } else {
        u->rhs = (cl_u_rhs_fn)need(u, "cl_u_rhs", &missing);
        u->jac = (cl_u_jac_fn)need(u, "cl_u_jac", &missing);
    }
    if (r.has_energy) {
        u->energy = (cl_u_energy_fn)need(u, "cl_u_energy", &missing);
        u->grad = (cl_u_grad_fn)need(u, "cl_u_grad", &missing);
    }
    for (int k = 0; k < u->neff; k++) {
        struct cl_effect *ef = &u->effects[k];
        snprintf(u->edoc[k], sizeof u->edoc[k], "effect [effect.%s] of the scene", u->ename[k]);
        *ef = (struct cl_effect){.name = u->ename[k], .doc = u->edoc[k], .params = u->eparams[k],
                                 .rhs = effect_fns[k].rhs, .jac = effect_fns[k].jac, .separable = 0,
                                 .not_separable = "has terms that depend on the velocities (or a state-dependent mass matrix)"};
        int c = u->ecompiled[k];
        if (c < 0) {
            continue; /* off: nothing compiled, never called */
        }
        char nm[64];
#define SYM(field, type, suffix)                                                                                       \
    snprintf(nm, sizeof nm, "cl_u_e%d_%s", c, suffix);                                                                 \
    u->eff[k].field = (type)need(u, nm, &missing)
        if (u->general) {
            SYM(g, cl_u_eg_fn, "g");
            SYM(dg, cl_u_eg_fn, "dg");
        } else {
            SYM(rhs, cl_u_erhs_fn, "rhs");
            SYM(jac, cl_u_erhs_fn, "jac");
        }
        if (r.eff_power[c]) {
            SYM(power, cl_u_epower_fn, "power");
            ef->power = effect_fns[k].power;
        }
        if (r.eff_energy[c]) {
            SYM(energy, cl_u_eenergy_fn, "energy");
            SYM(grad, cl_u_egrad_fn, "grad");
            ef->energy = effect_fns[k].energy;
            ef->grad = effect_fns[k].grad;
        }
#undef SYM
        ef->separable = r.eff_separable[c];
    }
    if (missing) {
        cl_sym_result_free(&r);
        return cl_error_set(e, CL_ERR_IO, "%s: the compiled system lacks a function it should define", u->path);
    }
    u->params[u->np] = (struct cl_param){NULL, 0, NULL, CL_ANY, NULL};
    for (int k = 0; k < u->neff; k++) {
        u->eparams[k][u->neparam[k]] = (struct cl_param){NULL, 0, NULL, CL_ANY, NULL};
    }
    struct cl_system *s = &u->sys;
    s->dim = u->dim;
    s->state_names = u->state_ptr;
    s->state_units = u->unit_ptr;
    s->initial = u->initial;
    s->params = u->params;
    s->effects = u->neff ? u->effects : NULL;
    s->rhs = u_rhs;
    s->jac = u_jac;
    s->energy = r.has_energy ? u_energy : NULL;
    s->grad = r.has_energy ? u_grad : NULL;
    s->singular = "the right-hand side is not finite there (a division by zero, sqrt or log of a negative number, "
                  "or a singular mass matrix)";
    s->rate_of = u->kind == CL_SYM_LAGRANGIAN ? u->rate_of : NULL;
    s->separable = u->kind == CL_SYM_LAGRANGIAN && r.separable;
    snprintf(u->not_sep, sizeof u->not_sep, "%s", r.not_separable);
    s->not_separable = u->not_sep;
    if (u->code.cached) {
        snprintf(u->code_note, sizeof u->code_note, "equations derived in %.3f s; code from the cache (%s.so), "
                 "loaded in %.3f s", u->derive_seconds, u->code.key, u->code.seconds);
    } else {
        snprintf(u->code_note, sizeof u->code_note, "equations derived in %.3f s; compiled by %.200s in %.3f s "
                 "(cache key %s)", u->derive_seconds, u->code.compiler, u->code.seconds, u->code.key);
    }
    s->code_note = u->code_note;
    s->equations = u->equations;
    s->energy_unit = u->eunit;
    s->ctx = u;
    cl_sym_result_free(&r);
    return CL_OK;
}

/* ---- the drawing: [mass.NAME] positions and [draw] ---- */

/* The names a drawn position may use: the state, t, the parameters (the first names, in this
 * order: cl_user_read_common adds them so). */
static int draw_nnames(const struct cl_user *u)
{
    return u->dim + 1 + u->np;
}

static int u_draw_points(double t, const double *y, const double *p, double *xy, const void *ctx)
{
    const struct cl_user *u = ctx;
    double v[CL_USER_NAMES];
    char why[300];
    for (int i = 0; i < u->dim; i++) {
        v[i] = y[i];
    }
    v[u->dim] = t;
    for (int j = 0; j < u->np; j++) {
        v[u->dim + 1 + j] = p[j];
    }
    for (int i = 0; i < u->ndraw; i++) {
        for (int c = 0; c < 2; c++) {
            if (cl_expr_eval_vars(u->draw_text[i][c], u->name_str, v, draw_nnames(u), &xy[2 * i + c], why,
                                  sizeof why) != 0) {
                return 1;
            }
        }
    }
    return 0;
}

static int draw_find(const struct cl_user *u, const char *name)
{
    for (int i = 0; i < u->ndraw; i++) {
        if (strcmp(u->draw_name[i], name) == 0) {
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
    int rc = cl_expr_parse(text, u->name_str, draw_nnames(u), nodes, CL_USER_NODES, &root, unknown, sizeof unknown,
                           why, sizeof why);
    if (rc < 0) {
        if (rc == -3) {
            snprintf(what, sizeof what, "unknown name '%s' in '%.300s' (a drawn position takes the state, t and "
                     "[parameters])", unknown, text);
        } else {
            snprintf(what, sizeof what, "'%.300s': %.600s", text, why);
        }
        free(nodes);
        fail_at(u, en, e, what);
        return -1;
    }
    for (int i = 0; i < rc; i++) {
        *moving |= nodes[i].op == CL_EX_VAR && nodes[i].ix <= u->dim; /* the state, or t (index dim) */
    }
    free(nodes);
    return 0;
}

enum cl_status cl_user_draw_point(struct cl_user *u, const char *name, const char *x, const char *y,
                                  const struct cl_scene_entry *ex, const struct cl_scene_entry *ey, struct cl_error *e)
{
    char why[300];
    if (u->ndraw >= CL_DRAW_MAX) {
        snprintf(why, sizeof why, "more than %d drawn points", CL_DRAW_MAX);
        return fail_at(u, ex, e, why);
    }
    if (draw_find(u, name) >= 0) {
        snprintf(why, sizeof why, "'%s' is drawn already (as a point mass [mass.%s], or twice in [draw])", name, name);
        return fail_at(u, ex, e, why);
    }
    int moving = 0;
    if (draw_check(u, x, ex, &moving, e) != 0 || draw_check(u, y, ey, &moving, e) != 0) {
        return e->code;
    }
    int i = u->ndraw;
    snprintf(u->draw_name[i], CL_USER_NAME, "%s", name);
    u->draw_name_ptr[i] = u->draw_name[i];
    u->draw_text[i][0] = strdup(x);
    u->draw_text[i][1] = strdup(y);
    u->ndraw++; /* owns the texts from here (freed by cl_user_destroy) */
    if (!u->draw_text[i][0] || !u->draw_text[i][1]) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    u->draw_kind[i] = moving ? CL_DRAW_BOB : CL_DRAW_PIVOT;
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

/* draw.rods or draw.springs: "a-b, c-d" into u->draw_links. */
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
            return fail_at(u, en, e, why);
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
                for (int j = 0; j < u->ndraw && m < sizeof list; j++) {
                    m += (size_t)snprintf(list + m, sizeof list - m, "%s%s", j ? ", " : "", u->draw_name[j]);
                }
                snprintf(why, sizeof why, "'%.100s' is not a drawn point (the points: %.600s; a point is NAME = x, y in "
                         "[draw], or a point mass [mass.NAME])", nm[k], u->ndraw ? list : "none");
                return fail_at(u, en, e, why);
            }
        }
        if (ix[0] == ix[1]) {
            snprintf(why, sizeof why, "'%s-%s' joins a point to itself", nm[0], nm[1]);
            return fail_at(u, en, e, why);
        }
        if (u->ndlinks >= 2 * CL_DRAW_MAX) {
            snprintf(why, sizeof why, "more than %d rods and springs", 2 * CL_DRAW_MAX);
            return fail_at(u, en, e, why);
        }
        u->draw_links[u->ndlinks++] = (struct cl_draw_link){ix[0], ix[1], kind};
    }
    return CL_OK;
}

enum cl_status cl_user_read_draw(struct cl_user *u, struct cl_scene_entry *ent, int n, struct cl_error *e)
{
    const struct cl_scene_entry *rods = NULL, *springs = NULL;
    char why[400];
    const char *rest;
    for (int i = 0; i < n; i++) {
        if (!prefixed(ent[i].key, "draw", &rest)) {
            continue;
        }
        ent[i].used = 1;
        if (strcmp(rest, "rods") == 0 || strcmp(rest, "springs") == 0) {
            *(rest[0] == 'r' ? &rods : &springs) = &ent[i];
            continue;
        }
        if (strcmp(rest, "unit") == 0) {
            if (strlen(ent[i].value) >= sizeof u->draw_unit || !unit_ok(ent[i].value)) {
                return fail_at(u, &ent[i], e, UNIT_WHY "m");
            }
            snprintf(u->draw_unit, sizeof u->draw_unit, "%s", ent[i].value);
            continue;
        }
        int ok = rest[0] && (isalpha((unsigned char)rest[0]) || rest[0] == '_') && strlen(rest) < CL_USER_NAME;
        for (const char *c = rest; ok && *c; c++) {
            ok = isalnum((unsigned char)*c) || *c == '_';
        }
        if (!ok) {
            snprintf(why, sizeof why, "'%.100s' cannot name a drawn point (expected a name of letters, digits and _, "
                     "or rods, springs, unit)", rest);
            return fail_at(u, &ent[i], e, why);
        }
        char *buf = NULL;
        const char *x = NULL, *y = NULL;
        if (split_pair(ent[i].value, &buf, &x, &y) != 0) {
            free(buf);
            return fail_at(u, &ent[i], e, "expected the position 'x, y': two expressions separated by a comma");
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
    if (u->ndraw > 0) {
        u->drawing = (struct cl_drawing){.npoints = u->ndraw, .names = u->draw_name_ptr, .kinds = u->draw_kind,
                                         .nlinks = u->ndlinks, .links = u->draw_links, .unit = u->draw_unit,
                                         .points = u_draw_points};
        u->sys.drawing = &u->drawing;
    }
    return CL_OK;
}

void cl_user_destroy(struct cl_system *sys)
{
    struct cl_user *u = (struct cl_user *)sys;
    if (!u) {
        return;
    }
    for (int i = 0; i < u->ndraw; i++) {
        free(u->draw_text[i][0]);
        free(u->draw_text[i][1]);
    }
    for (int i = 0; i < u->nexpr; i++) {
        free(u->expr[i].nodes);
    }
    cl_compiled_close(&u->code);
    free(u->equations);
    free(u);
}
