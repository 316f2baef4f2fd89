/* fuzz_scene.c - libFuzzer target for the scene reader (built and run by dev/fuzz).
 *
 * Each input is used four ways:
 *   1. the whole input as a scene file (cl_scene_load_text); when it loads, the model built
 *      from it must be within bounds, and for a sweep, a few members (cl_scene_member), each also
 *      reloaded on its own (its value as one more --set), must be accepted too: the relations
 *      between keys are checked on member 0 only, and the run trusts them for every member;
 *   2. split at the first NUL or newline: the part before is one --set string (any bytes, as
 *      argv may hold), the part after is the scene;
 *   3. a NUL-terminated copy of the input as a constant expression (cl_expr_eval);
 *   4. the same copy as a surface of section of the first system (cl_surface_parse).
 * A crash, a sanitizer report, a leak, a hang or a broken invariant (abort) is a bug. */
#include "chaoslab.h"
#include "run.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

static struct cl_scene sc, member; /* large (tens of kB): not on the stack */

/* One dictionary token in libFuzzer's format ("..." with \xNN escapes). */
static void token(const char *pre, const char *s, size_t n, const char *post)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s%.*s%s", pre, (int)n, s, post);
    putchar('"');
    for (const unsigned char *c = (const unsigned char *)buf; *c; c++) {
        if (*c < 32 || *c > 126 || *c == '"' || *c == '\\') {
            printf("\\x%02X", *c);
        } else {
            putchar(*c);
        }
    }
    printf("\"\n");
}

static void word(const char *s)
{
    token("", s, strlen(s), "");
}

/* With CL_FUZZ_DICT set: print a dictionary of every scene key, group, choice, system, method
 * and expression token, from the program's own tables, and exit (dev/fuzz). */
static void print_dictionary(void)
{
    static const char *extra[] = {
        "=", " = ", "[", "]", "\n", "#", ";", "\"", ",", "%", "(", ")", "+", "-", "*", "/", "^",
        "pi", "e", "sqrt(", "sin(", "cos(", "tan(", "exp(", "log(", "abs(", "range(", "1e-10",
        "1e308", "0x1p-1074", "on", "off", "true", "false", "yes", "no", "t", "x", NULL};
    for (int i = 0; extra[i]; i++) {
        word(extra[i]);
    }
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        word(k->name);
        token("", k->name, strlen(k->name), " = ");
        if (k->group[0]) {
            token("[", k->group, strlen(k->group), "]");
            char full[160];
            snprintf(full, sizeof full, "%s.%s", k->group, k->name);
            word(full);
            token("", full, strlen(full), "=");
        }
        for (const char *c = k->choices; c && *c;) {
            const char *bar = strchr(c, '|');
            size_t n = bar ? (size_t)(bar - c) : strlen(c);
            token("", c, n, "");
            c = bar ? bar + 1 : NULL;
        }
    }
    word("[parameters]");
    word("[initial]");
    word("[effects]");
    static const char *user[] = {"[lagrangian]", "coordinates = ", "L = ", "T = ", "V = ", "[mass.a]", "m = ",
                                 "x = ", "y = ", "z = ", "[equations]", "[invariant]", "energy = ", "[effect.d]",
                                 "R = ", "Q.", "_dot", "q", "q_dot", "effects.d = on", "\n    ", NULL};
    for (int i = 0; user[i]; i++) {
        word(user[i]);
    }
    for (int s = 0; cl_system_factories[s]; s++) {
        const struct cl_system *sys = cl_system_factories[s]->builtin;
        word(cl_system_factories[s]->name);
        if (!sys) {
            continue; /* its keys come from the scene */
        }
        word(sys->time_name);
        for (int i = 0; sys->params[i].name; i++) {
            word(sys->params[i].name);
            token("parameters.", sys->params[i].name, strlen(sys->params[i].name), "");
        }
        for (int i = 0; i < sys->dim; i++) {
            word(sys->state_names[i]);
            token("initial.", sys->state_names[i], strlen(sys->state_names[i]), "");
        }
        for (int i = 0; sys->effects && sys->effects[i].name; i++) {
            word(sys->effects[i].name);
            token("effects.", sys->effects[i].name, strlen(sys->effects[i].name), "");
            for (int j = 0; sys->effects[i].params[j].name; j++) {
                word(sys->effects[i].params[j].name);
                token("effects.", sys->effects[i].params[j].name, strlen(sys->effects[i].params[j].name), "");
            }
        }
    }
    for (int i = 0; cl_methods[i].name; i++) {
        word(cl_methods[i].name);
        if (cl_methods[i].alias) {
            word(cl_methods[i].alias);
        }
    }
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    if (getenv("CL_FUZZ_DICT")) {
        print_dictionary();
        fflush(stdout); /* before LeakSanitizer's exit handler, which may end the process first */
        exit(0);
    }
    /* Systems written in the scene are parsed and derived (GiNaC) but never compiled: no C
     * compiler is found, so loading stops after the derivation with an error, and nothing is
     * written to a cache. */
    setenv("CHAOSLAB_CC", "/nonexistent/cc", 1);
    return 0;
}

/* Invariants of a scene that loaded: what run.c relies on without checking again. */
static void check_loaded(const struct cl_scene *S)
{
    const char *bad = NULL;
    struct cl_model m;
    double span = S->t_end - S->t_start;
    if (!S->sys || !S->meth) {
        bad = "no system or method";
    } else if (!(span > 0) || !isfinite(span)) {
        bad = "time.end - time.start is not a positive finite number";
    } else if (S->lyapunov_exponents < 0 || S->lyapunov_exponents > S->sys->dim) {
        bad = "lyapunov.exponents is outside 0 .. dim";
    } else if (S->lyapunov_exponents > 0 && !(span / S->lyapunov_tau < 9e18)) {
        bad = "(time.end - time.start) / lyapunov.tau does not fit a long (run.c: nren)";
    } else if (S->max_order > INT_MAX || S->lyapunov_blocks > INT_MAX || S->lyapunov_exponents > INT_MAX) {
        bad = "integrator.max_order, lyapunov.blocks or .exponents does not fit an int (run.c casts)";
    } else if (S->samples < 2) {
        bad = "time.samples < 2";
    }
    for (int pass = 0; !bad && pass < 2; pass++) {
        const struct cl_surface *F = pass ? &S->bifurcation : &S->section;
        if (pass ? S->has_bifurcation : S->has_section) {
            for (int i = 0; i < S->sys->dim; i++) {
                bad = isfinite(F->a[i]) ? bad : "a surface coefficient is not finite";
            }
            bad = isfinite(F->c) ? bad : "a surface constant is not finite";
        }
    }
    if (!bad) {
        cl_model_from_scene(S, &m);
        if (m.neq < 1 || m.neq > CL_MAX_NEQ) {
            bad = "the model's neq is outside 1 .. CL_MAX_NEQ";
        }
    }
    if (bad) {
        fprintf(stderr, "fuzz_scene: a loaded scene breaks an invariant: %s\n", bad);
        abort();
    }
}

static void load(const char *text, size_t len, const char *const *sets, int nsets)
{
    struct cl_error e = {0};
    if (cl_scene_load_text(&sc, "fuzz.ini", text, len, sets, nsets, &e) != CL_OK) {
        if (!e.msg[0]) {
            abort(); /* a failure must say why */
        }
        return; /* sc is released on failure */
    }
    check_loaded(&sc);
    /* A sweep is checked against the scene with member 0; every member must be a scene the
     * reader accepts on its own too (the relations between keys: time.end > time.start,
     * lyapunov.exponents <= dim, ...). Reload a few members with the member's value as one more
     * --set (the relation "a sensitivity needs a sweep" is switched off for that). */
    int n = sc.sweep_n, nk = sc.sweep_nkeys;
    char key[CL_SWEEP_KEYS_MAX][sizeof sc.sweep_keys[0]];
    double val[4][CL_SWEEP_KEYS_MAX] = {{0}};
    int idx[4] = {1, 2, n / 2, n - 1}, sens = sc.sensitivity_threshold > 0;
    for (int k = 0; k < nk; k++) {
        snprintf(key[k], sizeof key[k], "%s", sc.sweep_keys[k]);
    }
    for (int i = 0; i < 4; i++) {
        if (idx[i] > 0 && idx[i] < n) {
            cl_scene_member_values(&sc, idx[i], val[i]);
            if (cl_scene_member(&sc, idx[i], &member, &e) != CL_OK) {
                fprintf(stderr, "fuzz_scene: cl_scene_member %d: %s\n", idx[i], e.msg);
                abort();
            }
            check_loaded(&member); /* a copy sharing sc's text: not freed */
        }
    }
    cl_scene_free(&sc);
    for (int i = 0; i < 4; i++) {
        if (!(idx[i] > 0 && idx[i] < n) || (i > 0 && idx[i] == idx[i - 1])) {
            continue;
        }
        char one[CL_SWEEP_KEYS_MAX][160];
        const char *msets[8 + CL_SWEEP_KEYS_MAX];
        int k = 0;
        for (int j = 0; j < nsets && k < 5; j++) {
            msets[k++] = sets[j];
        }
        for (int q = 0; q < nk; q++) {
            snprintf(one[q], sizeof one[q], "%s=%.17g", key[q], val[i][q]);
            msets[k++] = one[q];
        }
        if (sens) {
            msets[k++] = "sensitivity.threshold=0";
            msets[k++] = "output.trajectory=on";
        }
        if (cl_scene_load_text(&member, "fuzz.ini", text, len, msets, k, &e) != CL_OK) {
            fprintf(stderr, "fuzz_scene: sweep member %d (%s) of an accepted scene is rejected alone: %s\n",
                    idx[i], one[0], e.msg);
            abort();
        }
        check_loaded(&member);
        cl_scene_free(&member);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = (const char *)data;

    /* 1. The whole input as a scene. */
    load(text, size, NULL, 0);

    /* 2. "--set string" NUL-or-newline "scene". */
    size_t k = 0;
    while (k < size && data[k] != '\0' && data[k] != '\n') {
        k++;
    }
    if (k < size) {
        char *set = malloc(k + 1);
        if (!set) {
            return 0;
        }
        memcpy(set, data, k);
        set[k] = '\0';
        const char *sets[1] = {set};
        load(text + k + 1, size - k - 1, sets, 1);
        free(set);
    }

    /* 3. and 4. A NUL-terminated copy (cut at an embedded NUL) as an expression and a surface. */
    char *copy = malloc(size + 1);
    if (!copy) {
        return 0;
    }
    memcpy(copy, data, size);
    copy[size] = '\0';
    double x;
    char why[256];
    cl_expr_eval(copy, &x, why, sizeof why);
    struct cl_surface S;
    memset(&S, 0, sizeof S);
    cl_surface_parse(cl_system_factories[0]->builtin, copy, &S, why, sizeof why);
    free(copy);
    return 0;
}
