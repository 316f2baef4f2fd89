/* read.c - what the systems a scene defines read from the scene's entries: the rules for names,
 * the common keys (parameters, effects: [effect.NAME] with its switch effects.NAME and its
 * parameters effects.PARAM, like the built-in systems' effects; [units]; initial.*), parsing
 * expressions into trees (expr.c, the one expression language of scenes) with hints for unknown
 * names, and which effect owns which parameter.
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

enum cl_status cl_user_fail(const struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e,
                            const char *what)
{
    char wb[700];
    return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_user_where(u, en, wb, sizeof wb), en ? en->key : "system",
                        what);
}

/* 1 when s can be a unit: at most 39 bytes of letters, digits, spaces, / * ^ . - + ( ) % _ and
 * well-formed UTF-8 letters and signs from U+00A0 on (µ, °, Ω, ·). A unit reaches figure labels
 * and gnuplot: no quote, backquote, $, @, backslash, ;, # or control character can be one. */
int cl_user_unit_ok(const char *s)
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
        u->bind.ecompiled[i] = -1;
        u->read.symeff[i].R.root = u->read.symeff[i].V.root = -1;
        for (int j = 0; j < CL_MAX_DIM; j++) {
            u->read.symeff[i].term[j].root = -1;
        }
    }
    for (int j = 0; j < CL_MAX_DIM; j++) {
        u->read.sym.rhs[j].root = -1;
    }
    u->read.sym.energy.root = u->read.sym.L.root = u->read.sym.T.root = u->read.sym.V.root = -1;
    return u;
}

static int find_name(const struct cl_user *u, const char *name)
{
    for (int i = 0; i < u->read.nnames; i++) {
        if (strcmp(u->read.name_str[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

static int add_name(struct cl_user *u, const char *name, enum cl_sym_role role, int ix)
{
    u->read.names[u->read.nnames] = (struct cl_sym_name){name, role, ix, -1};
    u->read.name_str[u->read.nnames] = name;
    return u->read.nnames++;
}

enum cl_status cl_user_add_state(struct cl_user *u, const char *name, const struct cl_scene_entry *en,
                                 struct cl_error *e)
{
    char why[300];
    if (u->read.dim >= CL_MAX_DIM) {
        snprintf(why, sizeof why, "more than %d state variables (chaoslab's largest state)", CL_MAX_DIM);
        return cl_user_fail(u, en, e, why);
    }
    if (cl_user_check_name(name, why, sizeof why) != 0) {
        return cl_user_fail(u, en, e, why);
    }
    for (int i = 0; i < u->read.dim; i++) {
        if (strcmp(u->read.state[i], name) == 0) {
            snprintf(why, sizeof why, "'%s' is named twice", name);
            return cl_user_fail(u, en, e, why);
        }
    }
    int i = u->read.dim++;
    snprintf(u->read.state[i], CL_USER_NAME, "%s", name);
    u->read.state_ptr[i] = u->read.state[i];
    u->read.unit_ptr[i] = u->read.sunit[i]; /* "1" unless [units] says otherwise (read_common) */
    u->read.rate_of[i] = -1;
    u->read.state_ent[i] = en;
    return CL_OK;
}

int cl_user_prefixed(const char *key, const char *group, const char **rest)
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
    for (int i = 0; i < u->read.neff; i++) {
        if (strcmp(u->read.ename[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

/* parameters.NAME: the system's parameters, in the names after the state and t. */
static enum cl_status read_params(struct cl_user *u, struct cl_scene_entry *ent, int n, struct cl_error *e)
{
    char why[400];
    const char *rest;
    for (int i = 0; i < n; i++) {
        if (!cl_user_prefixed(ent[i].key, "parameters", &rest)) {
            continue;
        }
        if (cl_user_check_name(rest, why, sizeof why) != 0) {
            return cl_user_fail(u, &ent[i], e, why);
        }
        if (find_name(u, rest) >= 0) {
            snprintf(why, sizeof why, "'%s' is already the name of a state variable", rest);
            return cl_user_fail(u, &ent[i], e, why);
        }
        if (u->read.np >= CL_MAX_PARAMS) {
            snprintf(why, sizeof why, "more than %d parameters", CL_MAX_PARAMS);
            return cl_user_fail(u, &ent[i], e, why);
        }
        int j = u->read.np++;
        snprintf(u->read.pname[j], CL_USER_NAME, "%s", rest);
        u->read.params[j] = (struct cl_param){u->read.pname[j], default_of(ent[i].value), "", CL_ANY, "parameter of the scene"};
        add_name(u, u->read.pname[j], CL_SYM_PARAM, j);
    }
    return CL_OK;
}

/* The effects: [effect.NAME] sections declare them; effects.* are the switches of declared
 * effects, or effect parameters (in the names, their effect found by cl_user_read_owners). */
static enum cl_status read_effects(struct cl_user *u, struct cl_scene_entry *ent, int n, struct cl_error *e)
{
    char why[400];
    const char *rest;
    for (int i = 0; i < n; i++) {
        if (!cl_user_prefixed(ent[i].key, "effect", &rest)) {
            continue;
        }
        const char *dot = strchr(rest, '.');
        char name[CL_USER_NAME + 8];
        snprintf(name, sizeof name, "%.*s", dot ? (int)(dot - rest) : (int)strlen(rest), rest);
        if (!dot) {
            return cl_user_fail(u, &ent[i], e, "expected a key inside a section [effect.NAME]");
        }
        if (cl_user_check_name(name, why, sizeof why) != 0) {
            return cl_user_fail(u, &ent[i], e, why);
        }
        if (effect_index(u, name) < 0) {
            if (u->read.neff >= CL_MAX_EFFECTS) {
                snprintf(why, sizeof why, "more than %d effects", CL_MAX_EFFECTS);
                return cl_user_fail(u, &ent[i], e, why);
            }
            snprintf(u->read.ename[u->read.neff++], CL_USER_NAME, "%.63s", name);
        }
    }
    /* effects.*: switches of declared effects, or effect parameters */
    for (int i = 0; i < n; i++) {
        if (!cl_user_prefixed(ent[i].key, "effects", &rest)) {
            continue;
        }
        int k = effect_index(u, rest);
        if (k >= 0) {
            if (cl_util_parse_bool(ent[i].value, &u->read.eon[k]) != 0) {
                return cl_user_fail(u, &ent[i], e, "expected on or off");
            }
            continue;
        }
        if (cl_user_check_name(rest, why, sizeof why) != 0) {
            return cl_user_fail(u, &ent[i], e, why);
        }
        if (find_name(u, rest) >= 0) {
            snprintf(why, sizeof why, "'%s' is already a parameter or state variable", rest);
            return cl_user_fail(u, &ent[i], e, why);
        }
        if (u->read.nnames >= CL_USER_NAMES) {
            return cl_user_fail(u, &ent[i], e, "too many effect parameters");
        }
        int j = add_name(u, rest, CL_SYM_EPARAM, -1);
        u->read.eparam_ent[j] = &ent[i];
    }
    return CL_OK;
}

/* [effect.NAME] keys: parsed once every name is known. */
static enum cl_status read_effect_keys(struct cl_user *u, struct cl_scene_entry *ent, int n,
                                       int (*effect_key)(const struct cl_user *u, const char *key, char *why,
                                                         size_t len),
                                       struct cl_error *e)
{
    char why[400];
    const char *rest;
    for (int k = 0; k < u->read.neff; k++) {
        u->read.effect_expr_from[k] = u->read.nexpr;
        for (int i = 0; i < n; i++) {
            char pre[CL_USER_NAME + 16];
            snprintf(pre, sizeof pre, "effect.%s", u->read.ename[k]);
            if (!cl_user_prefixed(ent[i].key, pre, &rest)) {
                continue;
            }
            ent[i].used = 1;
            int slot = effect_key(u, rest, why, sizeof why);
            if (slot < 0) {
                return cl_user_fail(u, &ent[i], e, why);
            }
            int x = cl_user_parse(u, &ent[i], e);
            if (x < 0) {
                return e->code;
            }
            struct cl_sym_effect *se = &u->read.symeff[k];
            struct cl_sym_expr *dst = slot == 0 ? &se->R : slot == 1 ? &se->V : &se->term[slot - 2];
            *dst = cl_user_tree(u, x);
        }
        u->read.effect_expr_to[k] = u->read.nexpr;
    }
    return CL_OK;
}

/* [units]: NAME = unit for a state variable or parameter, and the defaults of the others. */
static enum cl_status read_units(struct cl_user *u, struct cl_scene_entry *ent, int n, struct cl_error *e)
{
    char why[400];
    const char *rest;
    /* [units]: NAME = unit for a state variable or parameter (a coordinate's velocity gets unit/s) */
    for (int i = 0; i < n; i++) {
        if (!cl_user_prefixed(ent[i].key, "units", &rest)) {
            continue;
        }
        ent[i].used = 1;
        char *dst = strcmp(rest, "energy") == 0 ? u->read.eunit : NULL;
        for (int j = 0; j < u->read.dim; j++) {
            dst = strcmp(u->read.state[j], rest) == 0 ? u->read.sunit[j] : dst;
        }
        for (int j = 0; j < u->read.np; j++) {
            dst = strcmp(u->read.pname[j], rest) == 0 ? u->read.punit[j] : dst;
        }
        if (!dst) {
            snprintf(why, sizeof why, "'%.100s' is neither a state variable, a parameter nor energy", rest);
            return cl_user_fail(u, &ent[i], e, why);
        }
        if (strlen(ent[i].value) >= sizeof u->read.sunit[0] || !cl_user_unit_ok(ent[i].value)) {
            return cl_user_fail(u, &ent[i], e, CL_USER_UNIT_WHY "rad or m/s");
        }
        snprintf(dst, sizeof u->read.sunit[0], "%s", ent[i].value);
    }
    /* Without [units]: "1" (as thesis_ivp's y) for the state, the parameters and the energy, a
     * coordinate's velocity its unit per second; a unit is never "" (every column has one). */
    for (int j = 0; j < u->read.dim; j++) {
        if (u->kind == CL_SYM_LAGRANGIAN && j % 2 == 1 && !u->read.sunit[j][0]) {
            snprintf(u->read.sunit[j], sizeof u->read.sunit[j], "%.30s/s", u->read.sunit[j - 1][0] ? u->read.sunit[j - 1] : "1");
        } else if (!u->read.sunit[j][0]) {
            snprintf(u->read.sunit[j], sizeof u->read.sunit[j], "1");
        }
        u->read.unit_ptr[j] = u->read.sunit[j];
    }
    for (int j = 0; j < u->read.np; j++) {
        if (!u->read.punit[j][0]) {
            snprintf(u->read.punit[j], sizeof u->read.punit[j], "1");
        }
        u->read.params[j].unit = u->read.punit[j];
    }
    if (!u->read.eunit[0]) {
        snprintf(u->read.eunit, sizeof u->read.eunit, "1");
    }
    return CL_OK;
}

/* initial.* must name the state. */
static enum cl_status check_initial_names(const struct cl_user *u, const struct cl_scene_entry *ent, int n,
                                          struct cl_error *e)
{
    char why[400];
    const char *rest;
    for (int i = 0; i < n; i++) {
        if (cl_user_prefixed(ent[i].key, "initial", &rest)) {
            int found = 0;
            for (int j = 0; j < u->read.dim; j++) {
                found |= strcmp(u->read.state[j], rest) == 0;
            }
            if (!found) {
                char list[600];
                size_t m = 0;
                for (int j = 0; j < u->read.dim && m < sizeof list; j++) {
                    m += (size_t)snprintf(list + m, sizeof list - m, "%s%s", j ? ", " : "", u->read.state[j]);
                }
                snprintf(why, sizeof why, "'%.100s' is not a state variable (the state is %.200s)%s", rest, list,
                         u->kind == CL_SYM_ODE ? "; every state variable needs its equation in [equations]" : "");
                return cl_user_fail(u, &ent[i], e, why);
            }
        }
    }
    return CL_OK;
}

enum cl_status cl_user_read_common(struct cl_user *u, struct cl_scene_entry *ent, int n,
                                   int (*effect_key)(const struct cl_user *u, const char *key, char *why, size_t len),
                                   struct cl_error *e)
{
    /* the state, then t, in the names */
    for (int i = 0; i < u->read.dim; i++) {
        add_name(u, u->read.state[i], CL_SYM_STATE, i);
    }
    add_name(u, "t", CL_SYM_TIME, 0);
    enum cl_status st = read_params(u, ent, n, e);
    st = st == CL_OK ? read_effects(u, ent, n, e) : st;
    st = st == CL_OK ? read_effect_keys(u, ent, n, effect_key, e) : st;
    st = st == CL_OK ? read_units(u, ent, n, e) : st;
    return st == CL_OK ? check_initial_names(u, ent, n, e) : st;
}

enum cl_status cl_user_need_initial(const struct cl_user *u, const struct cl_scene_entry *ent, int n, const char *name,
                                    const struct cl_scene_entry *at, const char *why, struct cl_error *e)
{
    char key[160], wb[700];
    snprintf(key, sizeof key, "initial.%s", name);
    for (int j = 0; j < n; j++) {
        if (strcmp(ent[j].key, key) == 0) {
            return CL_OK;
        }
    }
    return cl_error_set(e, CL_ERR_SCENE, "%s: %s: missing (%s)", cl_user_where(u, at, wb, sizeof wb), key, why);
}

enum cl_status cl_user_read_angles(struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e)
{
    char buf[sizeof en->value], why[900], list[600];
    int lag = u->kind == CL_SYM_LAGRANGIAN, step = lag ? 2 : 1, n = 0;
    size_t m = 0;
    for (int j = 0; j < u->read.dim && m < sizeof list; j += step) {
        m += (size_t)snprintf(list + m, sizeof list - m, "%s%s", j ? ", " : "", u->read.state[j]);
    }
    snprintf(buf, sizeof buf, "%s", en->value);
    u->read.angles_declared = 1;
    cl_util_trim(buf);
    if (strcmp(buf, "none") == 0) {
        return CL_OK; /* no angle, whatever the equations are */
    }
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        cl_util_trim(tok);
        int found = -1;
        for (int j = 0; j < u->read.dim; j += step) {
            found = strcmp(u->read.state[j], tok) == 0 ? j : found;
        }
        if (found < 0) {
            snprintf(why, sizeof why, "'%.100s' is not a %s (expected some of %.300s, separated by commas)", tok,
                     lag ? "coordinate" : "state variable", list);
            return cl_user_fail(u, en, e, why);
        }
        u->read.angle[found] = CL_ANGLE_DECLARED;
        n++;
    }
    if (n == 0) {
        snprintf(why, sizeof why, "no names (expected some of %.300s, separated by commas)", list);
        return cl_user_fail(u, en, e, why);
    }
    return CL_OK;
}

/* The name nearest to word among the known ones, for "did you mean". */
static const char *nearest(const struct cl_user *u, const char *word)
{
    const char *best = NULL;
    int bd = 3;
    static const char *const fn[] = {"sqrt", "sin", "cos", "tan", "exp", "log", "abs", "pi", NULL};
    for (int i = 0; i < u->read.nnames; i++) {
        int d = cl_util_levenshtein(word, u->read.name_str[i]);
        if (d < bd || (d == bd && !best && d <= 2)) {
            bd = d;
            best = u->read.name_str[i];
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
    if (u->read.nexpr >= CL_USER_EXPRS) {
        cl_user_fail(u, en, e, "too many expressions in one system");
        return -1;
    }
    struct cl_user_expr *x = &u->read.expr[u->read.nexpr];
    x->ent = en;
    if (!(x->nodes = malloc(CL_USER_NODES * sizeof *x->nodes))) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return -1;
    }
    int rc = cl_expr_parse(en->value, u->read.name_str, u->read.nnames, x->nodes, CL_USER_NODES, &x->root, unknown,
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
        cl_user_fail(u, en, e, what);
        return -1;
    }
    if (rc < 0) {
        snprintf(what, sizeof what, "%s", why);
        free(x->nodes);
        x->nodes = NULL;
        cl_user_fail(u, en, e, what);
        return -1;
    }
    return u->read.nexpr++;
}

struct cl_sym_expr cl_user_tree(const struct cl_user *u, int i)
{
    struct cl_sym_expr s = {NULL, -1};
    if (i >= 0) {
        s.nodes = u->read.expr[i].nodes;
        s.root = u->read.expr[i].root;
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
enum cl_status cl_user_read_owners(struct cl_user *u, struct cl_error *e)
{
    char why[400];
    for (int k = 0; k < u->read.nnames; k++) {
        if (u->read.names[k].role != CL_SYM_EPARAM) {
            continue;
        }
        int owner = -1;
        for (int f = 0; f < u->read.neff; f++) {
            for (int x = u->read.effect_expr_from[f]; x < u->read.effect_expr_to[f]; x++) {
                if (uses(&u->read.expr[x], k)) {
                    if (owner >= 0 && owner != f) {
                        snprintf(why, sizeof why,
                                 "used by effects %s and %s (an effect parameter belongs to one effect; declare a "
                                 "shared value under [parameters])", u->read.ename[owner], u->read.ename[f]);
                        return cl_user_fail(u, u->read.eparam_ent[k], e, why);
                    }
                    owner = f;
                }
            }
        }
        for (int x = 0; x < u->read.nexpr; x++) {
            int in_effect = 0;
            for (int f = 0; f < u->read.neff; f++) {
                in_effect |= x >= u->read.effect_expr_from[f] && x < u->read.effect_expr_to[f];
            }
            if (!in_effect && uses(&u->read.expr[x], k)) {
                snprintf(why, sizeof why, "uses effects.%s, an effect parameter (the system's own expressions take "
                         "[parameters] only)", u->read.name_str[k]);
                return cl_user_fail(u, u->read.expr[x].ent, e, why);
            }
        }
        if (owner < 0) {
            return cl_user_fail(u, u->read.eparam_ent[k], e,
                           "neither an effect's switch nor a parameter used by an effect's expressions "
                           "(effects are declared by sections [effect.NAME])");
        }
        if (u->read.neparam[owner] >= CL_MAX_EFFECT_PARAMS) {
            snprintf(why, sizeof why, "effect %s has more than %d parameters", u->read.ename[owner], CL_MAX_EFFECT_PARAMS);
            return cl_user_fail(u, u->read.eparam_ent[k], e, why);
        }
        int j = u->read.neparam[owner]++;
        snprintf(u->read.epname[owner][j], CL_USER_NAME, "%s", u->read.name_str[k]);
        u->read.eparams[owner][j] = (struct cl_param){u->read.epname[owner][j], default_of(u->read.eparam_ent[k]->value), "", CL_ANY,
                                                 "parameter of the effect"};
        u->read.names[k].ix = j;
        u->read.names[k].eff = owner; /* re-indexed to the compiled effects below */
    }
    return CL_OK;
}
