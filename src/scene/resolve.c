/* resolve.c - entries to the struct: each value read by one function whatever its source (so a
 * --set value is read exactly like a value in the file; numbers are constant expressions, expr.c:
 * "pi", "3*pi/4"), the table's defaults and the system instance, sweeps applied as the outer product
 * of their values, "did you mean" for an unknown key, and the values that are expressions of the
 * parameters (the stroboscopic section's period and phase, resolved again for every sweep member). */
#include "scene/scene_int.h"
#include "expr.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Every key name a scene with the system admits, in walk order: counted first (name == NULL), then copied. */
struct names {
    int n;
    char (*name)[128];
};

static int name_fn(const struct keyref *ref, const char *name, void *user)
{
    (void)ref;
    struct names *nm = user;
    if (nm->name) {
        snprintf(nm->name[nm->n], sizeof nm->name[0], "%s", name);
    }
    nm->n++;
    return 0;
}

/* The known key nearest to an unknown one, if near enough to be a typo (cl_util_suggest); else NULL. */
static const char *suggest(const struct cl_system *sys, const char *key, char *buf, size_t len)
{
    struct names nm = {0, NULL};
    cl_keys_walk(sys, name_fn, &nm);
    int n = nm.n;
    const char **ptr = malloc((size_t)n * sizeof *ptr);
    nm.name = malloc((size_t)n * sizeof *nm.name);
    const char *near = NULL;
    if (ptr && nm.name) { /* out of memory: no suggestion */
        nm.n = 0;
        cl_keys_walk(sys, name_fn, &nm);
        for (int i = 0; i < n; i++) {
            ptr[i] = nm.name[i];
        }
        near = cl_util_suggest(key, ptr, n, buf, len);
    }
    free(ptr);
    free(nm.name);
    return near;
}

/* Strip optional double quotes from a string value. */
static int parse_string(const char *v, char *out, size_t len)
{
    size_t n = strlen(v);
    if (n >= 2 && v[0] == '"' && v[n - 1] == '"') {
        v++;
        n -= 2;
    } else if (memchr(v, '"', n)) {
        return -1;
    }
    if (n >= len) {
        return -1;
    }
    memcpy(out, v, n);
    out[n] = '\0';
    return 0;
}

static int check_bound(double v, enum cl_bound b)
{
    return b == CL_ANY || (b == CL_POSITIVE && v > 0) || (b == CL_NONNEGATIVE && v >= 0);
}

static const char *bound_text(enum cl_bound b)
{
    return b == CL_POSITIVE ? "a number > 0" : b == CL_NONNEGATIVE ? "a number >= 0" : "a finite number";
}

/* v as a message quotes it: whole up to 60 bytes, else its first 57 and "…", so that the reason that
 * follows is never cut off by the message's length. */
const char *cl_resolve_clip(const char *v, char buf[64])
{
    size_t n = strlen(v);
    if (n <= 60) {
        return v;
    }
    size_t k = 57;
    while (k > 0 && ((unsigned char)v[k] & 0xC0) == 0x80) { /* not inside a UTF-8 character */
        k--;
    }
    snprintf(buf, 64, "%.*s…", (int)k, v);
    return buf;
}

/* Read value v for key ref into sc. Returns 0, or -1 with what[] saying what is wrong. */
int cl_resolve_value(struct cl_scene *sc, const struct keyref *ref, const char *v, char *what, size_t wl)
{
    char why[256], nb[32], cb[64];
    double x;
    if (ref->k) {
        const struct cl_key *k = ref->k;
        char *field = (char *)sc + k->offset;
        switch (k->type) {
        case CL_T_DOUBLE:
            if (cl_expr_eval(v, &x, why, sizeof why) != 0) {
                snprintf(what, wl, "'%s': %s (expected a number or constant expression)", cl_resolve_clip(v, cb), why);
                return -1;
            }
            if ((k->min_open && !(x > k->min)) || (!k->min_open && !(x >= k->min))) {
                snprintf(what, wl, "%s is out of range (expected %s %g)", cl_expr_format(x, nb, sizeof nb),
                         k->min_open ? ">" : ">=", k->min);
                return -1;
            }
            *(double *)field = x;
            return 0;
        case CL_T_LONG:
            if (cl_expr_eval(v, &x, why, sizeof why) != 0) {
                snprintf(what, wl, "'%s': %s (expected an integer)", cl_resolve_clip(v, cb), why);
                return -1;
            }
            if (x != floor(x) || fabs(x) > 9e15) {
                snprintf(what, wl, "%s is not an integer (expected an integer)", cl_expr_format(x, nb, sizeof nb));
                return -1;
            }
            if (x < k->min) {
                snprintf(what, wl, "%s is out of range (expected an integer >= %g)", cl_expr_format(x, nb, sizeof nb),
                         k->min);
                return -1;
            }
            *(long *)field = (long)x;
            return 0;
        case CL_T_BOOL:
            if (cl_util_parse_bool(v, (int *)field) != 0) {
                snprintf(what, wl, "'%s' is not a switch (expected on or off)", cl_resolve_clip(v, cb));
                return -1;
            }
            return 0;
        case CL_T_STRING: {
            size_t cap = k->size;
            if (parse_string(v, field, cap) != 0) {
                snprintf(what, wl, "'%s' is not a valid string (expected text, optionally in "
                                   "double quotes, shorter than %zu characters)", cl_resolve_clip(v, cb), cap);
                return -1;
            }
            return 0;
        }
        case CL_T_CHOICE: {
            char tmp[64];
            if (parse_string(v, tmp, sizeof tmp) == 0) {
                const char *c = k->choices;
                size_t n = strlen(tmp);
                while (c && *c) {
                    const char *bar = strchr(c, '|');
                    size_t cl = bar ? (size_t)(bar - c) : strlen(c);
                    if (cl == n && n && strncmp(c, tmp, n) == 0) {
                        snprintf(field, k->size, "%s", tmp);
                        return 0;
                    }
                    c = bar ? bar + 1 : NULL;
                }
            }
            snprintf(what, wl, "'%s' is not a known choice (expected one of %s)", cl_resolve_clip(v, cb), k->choices);
            return -1;
        }
        }
        return -1;
    }
    const struct cl_syskey *sk = &ref->s;
    if (sk->kind == CL_SK_EFFECT) {
        if (cl_util_parse_bool(v, &sc->effect_on[sk->i]) != 0) {
            snprintf(what, wl, "'%s' is not a switch (expected on or off)", cl_resolve_clip(v, cb));
            return -1;
        }
        return 0;
    }
    if (cl_expr_eval(v, &x, why, sizeof why) != 0) {
        snprintf(what, wl, "'%s': %s (expected a number or constant expression)", cl_resolve_clip(v, cb), why);
        return -1;
    }
    if (sk->kind == CL_SK_INITIAL) {
        sc->initial[sk->i] = x;
        return 0;
    }
    if (!check_bound(x, sk->param->bound)) {
        snprintf(what, wl, "%s is out of range (expected %s [%s])", cl_expr_format(x, nb, sizeof nb),
                 bound_text(sk->param->bound),
                 sk->param->unit);
        return -1;
    }
    if (sk->kind == CL_SK_PARAM) {
        sc->param[sk->i] = x;
    } else {
        sc->effect_param[sk->i][sk->j] = x;
    }
    return 0;
}

void cl_resolve_out_file(struct cl_scene *sc)
{
    const char *base = strrchr(sc->path, '/');
    base = base ? base + 1 : sc->path;
    char name[CL_PATH_MAX];
    snprintf(name, sizeof name, "%s", base);
    char *dot = strrchr(name, '.');
    if (dot && dot != name) {
        *dot = '\0';
    }
    snprintf(sc->output_file, sizeof sc->output_file, "%.4000s.h5", name);
}

/* The names an expression of the parameters may use: parameters.NAME and effects.NAME of the
 * effects that are on, by their short NAME; off[] collects the names of effects that are off. */
struct param_names {
    const struct cl_scene *sc;
    int n, noff;
    char names[CL_MAX_PARAMS + CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS][96];
    const char *ptr[CL_MAX_PARAMS + CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS];
    double val[CL_MAX_PARAMS + CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS];
    char off[CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS][96];
    int off_effect[CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS];
};

static int param_name_fn(const struct cl_syskey *k, void *user)
{
    struct param_names *pn = user;
    const char *dot = strchr(k->name, '.');
    const char *name = dot ? dot + 1 : k->name;
    if (k->kind == CL_SK_PARAM || (k->kind == CL_SK_EFFECT_PARAM && pn->sc->effect_on[k->i])) {
        snprintf(pn->names[pn->n], sizeof pn->names[0], "%s", name);
        pn->ptr[pn->n] = pn->names[pn->n];
        pn->val[pn->n++] = k->kind == CL_SK_PARAM ? pn->sc->param[k->i] : pn->sc->effect_param[k->i][k->j];
    } else if (k->kind == CL_SK_EFFECT_PARAM) {
        pn->off_effect[pn->noff] = k->i;
        snprintf(pn->off[pn->noff++], sizeof pn->off[0], "%s", name);
    }
    return 0;
}

/* Evaluate an expression of the parameters (e.g. "2*pi/drive_omega") into *x. */
static int eval_params(const struct cl_scene *sc, const char *text, double *x, char *what, size_t wl)
{
    struct param_names pn; /* on the stack: sweep members resolve their period on their own threads */
    char why[640];
    memset(&pn, 0, sizeof pn);
    pn.sc = sc;
    cl_system_keys(sc->sys, param_name_fn, &pn);
    for (const char *s = text; *s;) { /* a parameter of an effect that is off: say so */
        if (isalpha((unsigned char)*s) || *s == '_') {
            const char *b = s;
            while (isalnum((unsigned char)*s) || *s == '_') {
                s++;
            }
            for (int i = 0; i < pn.noff; i++) {
                if (strlen(pn.off[i]) == (size_t)(s - b) && strncmp(b, pn.off[i], (size_t)(s - b)) == 0) {
                    const char *eff = sc->sys->effects[pn.off_effect[i]].name;
                    snprintf(what, wl, "'%s': %s is a parameter of the effect %s, which is off (expected effects.%s = on)",
                             text, pn.off[i], eff, eff);
                    return -1;
                }
            }
        } else {
            s++;
        }
    }
    if (cl_expr_eval_vars(text, pn.ptr, pn.val, pn.n, x, why, sizeof why) != 0) {
        char cb[64];
        snprintf(what, wl, "'%s': %s (expected a constant expression of numbers and parameters)", cl_resolve_clip(text, cb), why);
        return -1;
    }
    return 0;
}

/* section.period: a stroboscopic section at t = time.start + phase + k period (evaluated for
 * every sweep member: the period may depend on a swept parameter). */
static int strobe_period(struct cl_scene *sc, char *what, size_t wl)
{
    double T;
    sc->has_strobe = 0;
    if (!sc->section_period_text[0]) {
        return 0;
    }
    if (sc->section_surface[0]) {
        snprintf(what, wl, "given together with section.surface (expected one kind of section: a surface, or a period)");
        return -1;
    }
    if (eval_params(sc, sc->section_period_text, &T, what, wl) != 0) {
        return -1;
    }
    if (!(T > 0)) {
        char nb[32];
        snprintf(what, wl, "'%s' = %s (expected a period > 0)", sc->section_period_text, cl_expr_format(T, nb, sizeof nb));
        return -1;
    }
    if ((sc->t_end - sc->t_start) / T > 1e9) {
        snprintf(what, wl, "'%s' = %g gives %.3g records (expected at most 1e9: a longer period)",
                 sc->section_period_text, T, (sc->t_end - sc->t_start) / T);
        return -1;
    }
    sc->section_period = T;
    sc->has_strobe = 1;
    return 0;
}

/* section.phase: the first record's offset from time.start, in [0, period). */
static int strobe_phase(struct cl_scene *sc, char *what, size_t wl)
{
    double ph;
    if (!sc->has_strobe) {
        if (strcmp(sc->section_phase_text, "0") != 0) {
            snprintf(what, wl, "given without section.period (expected a period too, e.g. section.period = 2*pi/drive_omega)");
            return -1;
        }
        return 0;
    }
    if (eval_params(sc, sc->section_phase_text, &ph, what, wl) != 0) {
        return -1;
    }
    if (!(ph >= 0 && ph < sc->section_period)) {
        char nb[32], nb2[32];
        snprintf(what, wl, "'%s' = %s (expected a phase in [0, period) = [0, %s))", sc->section_phase_text,
                 cl_expr_format(ph, nb, sizeof nb), cl_expr_format(sc->section_period, nb2, sizeof nb2));
        return -1;
    }
    sc->section_phase = ph;
    return 0;
}

/* Both, for one member; *key names the key that failed. */
int cl_scene_resolve_strobe(struct cl_scene *sc, const char **key, char *what, size_t wl)
{
    *key = "section.period";
    if (strobe_period(sc, what, wl) != 0) {
        return -1;
    }
    *key = "section.phase";
    return strobe_phase(sc, what, wl);
}

static int default_fn(const struct cl_syskey *k, void *user)
{
    struct cl_scene *sc = user;
    if (k->kind == CL_SK_PARAM) {
        sc->param[k->i] = k->def;
    } else if (k->kind == CL_SK_INITIAL) {
        sc->initial[k->i] = k->def;
    } else if (k->kind == CL_SK_EFFECT_PARAM) {
        sc->effect_param[k->i][k->j] = k->def;
    }
    return 0;
}

/* The table's defaults, then the system: its factory makes the instance from the entries,
 * and the instance's keys get their defaults. */
enum cl_status cl_resolve_system(struct cl_scene *sc, struct reader *r, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32], what[768];
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        if (!k->def) {
            continue;
        }
        struct keyref ref = {.k = k};
        if (cl_resolve_value(sc, &ref, k->def, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "internal: bad default for %s: %s", k->name, what);
        }
    }
    int si = cl_read_find(r->ent, r->n, "system");
    if (si >= 0) {
        struct keyref ref = {.k = &cl_scene_keys[0]};
        if (cl_resolve_value(sc, &ref, r->ent[si].value, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: system: %s", cl_util_where(sc->path, r->ent[si].line, wb, sizeof wb), what);
        }
    }
    if (!(sc->sys_factory = cl_registry_factory(sc->system))) {
        char list[512];
        size_t n = 0;
        for (int i = 0; cl_system_factories[i]; i++) {
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "", cl_system_factories[i]->name);
        }
        return cl_error_set(e, CL_ERR_SCENE, "%s: system: unknown system '%s' (expected one of %s)",
                            cl_util_where(sc->path, si >= 0 ? r->ent[si].line : -1, wb, sizeof wb), sc->system, list);
    }
    if (si >= 0) {
        r->ent[si].used = 1;
    }
    if (!(sc->sys = sc->sys_factory->create(sc->sys_factory, r->ent, r->n, sc->path, e))) {
        return e->code != CL_OK ? e->code : cl_error_set(e, CL_ERR_SCENE, "%s: system: cannot make %s", sc->path, sc->system);
    }
    cl_system_keys(sc->sys, default_fn, sc);
    return CL_OK;
}

/* Read a sweep value as the next swept key: its values into sc->sweep_vals[k], its first value into
 * the key; the members become the outer product with the keys swept before it. */
static int apply_sweep(struct cl_scene *sc, const struct keyref *ref, const struct cl_scene_entry *en, char *what,
                       size_t wl)
{
    char num[40];
    int k = sc->sweep_nkeys;
    if (k == CL_SWEEP_KEYS_MAX) {
        char keys[4 * 100];
        cl_scene_sweep_join(sc, 0, ", ", keys, sizeof keys);
        snprintf(what, wl, "a sweep of more than %d keys (expected at most %d swept keys; %s are swept already)",
                 CL_SWEEP_KEYS_MAX, CL_SWEEP_KEYS_MAX, keys);
        return -1;
    }
    int m = cl_sweep_parse(en->value, &sc->sweep_vals[k], what, wl);
    for (int j = 0; m > 0 && j < m; j++) {
        snprintf(num, sizeof num, "%.17g", sc->sweep_vals[k][j]);
        if (cl_resolve_value(sc, ref, num, what, wl) != 0) {
            m = -1;
        }
    }
    if (m <= 0) {
        return -1;
    }
    double total = (sc->sweep_n ? (double)sc->sweep_n : 1.0) * m;
    snprintf(sc->sweep_keys[k], sizeof sc->sweep_keys[k], "%.95s", en->key); /* keys are shorter (cl_syskey.name) */
    snprintf(sc->sweep_texts[k], sizeof sc->sweep_texts[k], "%.255s", en->value);
    sc->sweep_len[k] = m;
    sc->sweep_nkeys = k + 1; /* owns sweep_vals[k] from here (freed with the scene) */
    if (total > CL_SWEEP_MAX) {
        char keys[4 * 100], shape[64] = "";
        size_t n = 0;
        cl_scene_sweep_join(sc, 0, " x ", keys, sizeof keys);
        for (int j = 0; j <= k; j++) {
            n += (size_t)snprintf(shape + n, sizeof shape - n, "%s%d", j ? " x " : "", sc->sweep_len[j]);
        }
        snprintf(what, wl, "the sweep %s has %s = %.0f members (expected at most %d)", keys, shape, total, CL_SWEEP_MAX);
        return -1;
    }
    snprintf(num, sizeof num, "%.17g", sc->sweep_vals[k][0]);
    cl_resolve_value(sc, ref, num, what, wl);
    sc->sweep_n = (int)total;
    return 0;
}

/* Pass 2: every entry not taken by the system's factory against the keys of this system. */
enum cl_status cl_resolve_entries(struct cl_scene *sc, struct reader *r, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32], what[768];
    const struct cl_system *sys = sc->sys;
    for (int i = 0; i < r->n; i++) {
        struct cl_scene_entry *en = &r->ent[i];
        struct keyref ref;
        if (en->used && strcmp(en->key, "system") != 0) {
            continue; /* read by the factory */
        }
        if (!cl_keys_find(sys, en->key, &ref)) {
            char near[128], hint[160] = "";
            const char *s = suggest(sys, en->key, near, sizeof near);
            if (s) {
                snprintf(hint, sizeof hint, "; did you mean '%s'?", s);
            }
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: unknown key for system %s%s (see `chaoslab run --help`)",
                                cl_util_where(sc->path, en->line, wb, sizeof wb), en->key, sys->name, hint);
        }
        if (cl_util_is_sweep(en->value) && !cl_keys_sweepable(&ref)) {
            return cl_error_set(e, CL_ERR_SCENE,
                                "%s: %s: cannot be swept (expected a single value; sweeps take initial.*, parameters.*, "
                                "effect parameters, integrator.rtol or integrator.atol)",
                                cl_util_where(sc->path, en->line, wb, sizeof wb), en->key);
        }
        if (cl_util_is_sweep(en->value)) {
            if (apply_sweep(sc, &ref, en, what, sizeof what) != 0) {
                return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_util_where(sc->path, en->line, wb, sizeof wb), en->key, what);
            }
        } else if (cl_resolve_value(sc, &ref, en->value, what, sizeof what) != 0 &&
                   cl_derive_add(r, i, &ref, what, sizeof what) != 0) { /* not a number, nor an expression of keys */
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_util_where(sc->path, en->line, wb, sizeof wb), en->key, what);
        }
        en->used = 1;
    }
    return CL_OK;
}

int cl_resolve_soderlind(const char *text, double k[5])
{
    char part[64], why[128];
    const char *b = text;
    int n = 0;
    for (const char *p = text;; p++) {
        if (*p == ',' || !*p) {
            if (n >= 5 || p - b >= (long)sizeof part) {
                return -1;
            }
            snprintf(part, sizeof part, "%.*s", (int)(p - b), b);
            if (cl_expr_eval(part, &k[n++], why, sizeof why) != 0) {
                return -1;
            }
            if (!*p) {
                break;
            }
            b = p + 1;
        }
    }
    return n == 5 ? 0 : -1;
}
