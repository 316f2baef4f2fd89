/* checks.c - the relations between a scene's keys, after every key is read: one table, `relations`,
 * a row per relation (the key its refusal names, the keys it reads, its check), tried in order; the
 * first refusal wins, so the order is part of the messages. One row runs every analysis's check of
 * its own keys (struct cl_analysis.check, through the registry). Checks also resolve what the keys
 * leave open (auto values, the method, the controller); then the warnings, allowed but likely a
 * mistake. */
#include "scene/scene_int.h"
#include "expr.h"
#include "system/model.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Refuse naming key at the line of key `at` (a key about another one's value). */
static enum cl_status refuse_at(const struct cl_scene *sc, const struct cl_scene_read *rd, const char *at,
                                const char *key, const char *what, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32];
    int i = cl_read_find(rd->ent, rd->n, at);
    return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", cl_util_where(sc->path, i >= 0 ? rd->ent[i].line : -1, wb,
                                                                      sizeof wb), key, what);
}

/* Every key without a default is given. */
static enum cl_status check_required(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        char key[128];
        cl_keys_name(k, key, sizeof key);
        if (!k->def && cl_read_find(rd->ent, rd->n, key) < 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: missing required key (expected %s [%s])",
                                sc->path, key, k->doc, k->unit);
        }
    }
    return CL_OK;
}

static int check_span_finite(struct cl_scene *sc, char *what, size_t wl)
{
    if (!isfinite(sc->t_end - sc->t_start)) {
        snprintf(what, wl, "time.end - time.start = %g - %g is not finite (expected a finite span)", sc->t_end,
                 sc->t_start);
        return -1;
    }
    return 0;
}

static int check_end_after_start(struct cl_scene *sc, char *what, size_t wl)
{
    if (!(sc->t_end > sc->t_start)) {
        char n1[32], n2[32];
        snprintf(what, wl, "%s is not after time.start = %s (expected time.end > time.start)",
                 cl_expr_format(sc->t_end, n1, sizeof n1), cl_expr_format(sc->t_start, n2, sizeof n2));
        return -1;
    }
    return 0;
}

/* A span the arithmetic of t cannot resolve into steps: relative to t (a million rounding steps
 * of the larger end), or absolutely tiny (the integrators' step estimates square it: below
 * 1e-100 they underflow, and ARKODE fails at step 0). */
static int check_span_resolution(struct cl_scene *sc, char *what, size_t wl)
{
    double span = sc->t_end - sc->t_start, tmag = fmax(fabs(sc->t_start), fabs(sc->t_end));
    if (span < 1e6 * DBL_EPSILON * tmag || span < 1e-100) {
        char n1[32], n2[32];
        snprintf(what, wl, "time.end - time.start = %s - %s = %g is below the resolution of t (expected a span of at "
                 "least %g)", cl_expr_format(sc->t_end, n1, sizeof n1), cl_expr_format(sc->t_start, n2, sizeof n2),
                 span, fmax(1e6 * DBL_EPSILON * tmag, 1e-100));
        return -1;
    }
    return 0;
}

/* A built-in effect's parameter set while the effect is off is a mistake. A scene-defined
 * system declares its effect parameters by giving them (effects.PARAM = default), whether the
 * effect is on or off, as its own parameters. */
static enum cl_status check_effect_params(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    for (int i = 0; sc->sys_factory->builtin && i < rd->n; i++) {
        struct keyref ref;
        if (cl_keys_find(sc->sys, rd->ent[i].key, &ref) && !ref.k && ref.s.kind == CL_SK_EFFECT_PARAM &&
            !sc->effect_on[ref.s.i]) {
            char what[256];
            snprintf(what, sizeof what, "parameter of an effect that is off (expected effects.%s = on)",
                     sc->sys->effects[ref.s.i].name);
            return cl_scene_refuse(sc, rd, rd->ent[i].key, what, e);
        }
    }
    return CL_OK;
}

/* integrator.method: resolved into sc->meth. */
static enum cl_status check_method(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    if (!(sc->meth = cl_registry_method(sc->method))) {
        char what[sizeof e->msg];
        snprintf(what, sizeof what, "unknown method '%s' (expected one of %s)", sc->method, cl_registry_method_list());
        return cl_scene_refuse(sc, rd, "integrator.method", what, e);
    }
    return CL_OK;
}

static int check_dt_span(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->dt > 0.0 && !(sc->dt <= sc->t_end - sc->t_start)) {
        char n1[32];
        snprintf(what, wl, "%s is longer than the run (expected 0 < dt <= time.end - time.start)",
                 cl_expr_format(sc->dt, n1, sizeof n1));
        return -1;
    }
    return 0;
}

/* Named integrator.dt at the method's line: the method is what asks for a step. */
static enum cl_status check_sprk_dt(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    if (cl_method_can(sc->meth, CL_CAP_SYMPLECTIC) && sc->dt == 0.0) {
        char what[384];
        snprintf(what, sizeof what, "method %s is symplectic: SPRK methods are fixed-step, they have no error "
                 "estimate to adapt the step with (expected integrator.dt > 0)", sc->meth->name);
        return refuse_at(sc, rd, "integrator.method", "integrator.dt", what, e);
    }
    return CL_OK;
}

static int check_compensated(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->compensated && !cl_method_can(sc->meth, CL_CAP_SYMPLECTIC)) {
        snprintf(what, wl, "only SPRK (symplectic) methods have compensated sums, not %s (expected "
                 "integrator.compensated = off or an ARKODE_SPRK_* method)", sc->meth->name);
        return -1;
    }
    return 0;
}

/* Named integrator.dt at the method's line, as check_sprk_dt. */
static enum cl_status check_fixed_only(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e)
{
    if (!cl_method_can(sc->meth, CL_CAP_ADAPTIVE) && sc->dt == 0.0) {
        char what[384];
        snprintf(what, sizeof what, "method %s is fixed-step only (no embedded error estimate) (expected "
                 "integrator.dt > 0)", sc->meth->name);
        return refuse_at(sc, rd, "integrator.method", "integrator.dt", what, e);
    }
    return CL_OK;
}

static int check_adaptive_only(struct cl_scene *sc, char *what, size_t wl)
{
    if (!cl_method_can(sc->meth, CL_CAP_FIXED_STEP) && sc->dt > 0.0) {
        snprintf(what, wl, "%s is adaptive only (expected no integrator.dt)", sc->meth->name);
        return -1;
    }
    return 0;
}

/* time.transient: seconds or "N%" of the run, resolved into sc->transient. */
static int check_transient(struct cl_scene *sc, char *what, size_t wl)
{
    char why[256];
    size_t n = strlen(sc->transient_text);
    double x;
    if (n && sc->transient_text[n - 1] == '%') {
        char num[32];
        snprintf(num, sizeof num, "%.*s", (int)(n - 1), sc->transient_text);
        if (cl_expr_eval(num, &x, why, sizeof why) != 0 || x < 0 || x >= 100) {
            snprintf(what, wl, "'%s' (expected seconds, or a percentage in [0, 100) such as 20%%)", sc->transient_text);
            return -1;
        }
        sc->transient = (sc->t_end - sc->t_start) * x / 100.0;
    } else {
        if (cl_expr_eval(sc->transient_text, &x, why, sizeof why) != 0 || x < 0 || x >= sc->t_end - sc->t_start) {
            snprintf(what, wl, "'%s' (expected seconds in [0, time.end - time.start), or a percentage such as 20%%)",
                     sc->transient_text);
            return -1;
        }
        sc->transient = x;
    }
    return 0;
}

static int check_max_order(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->max_order > 12) {
        snprintf(what, wl, "%ld is too large (expected 0 .. 12; BDF allows 1 .. 5)", sc->max_order);
        return -1;
    }
    return 0;
}

static int check_prec_repeats(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->precision_repeats > 64) {
        snprintf(what, wl, "%ld is too large (expected 1 .. 64)", sc->precision_repeats);
        return -1;
    }
    return 0;
}

static int check_samples(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->samples > 1000000000L) {
        snprintf(what, wl, "%ld is too large (expected at most 1e9 output times)", sc->samples);
        return -1;
    }
    return 0;
}

/* output.trajectory: resolved from auto; the scene must ask for something. */
static int check_trajectory(struct cl_scene *sc, char *what, size_t wl)
{
    sc->trajectory = strcmp(sc->trajectory_text, "on") == 0 || (strcmp(sc->trajectory_text, "auto") == 0 &&
                                                                !cl_registry_wanted(sc, CL_AN_NO_TRAJECTORY, NULL, NULL));
    if (!sc->trajectory && !cl_registry_wanted(sc, CL_AN_RESULT, NULL, NULL)) {
        snprintf(what, wl, "the scene asks for nothing (expected output.trajectory = on or an analysis)");
        return -1;
    }
    return 0;
}

/* output.work: resolved from auto (on where the energy is not conserved and can be balanced). */
static int check_work(struct cl_scene *sc, char *what, size_t wl)
{
    const struct cl_system *sys = sc->sys;
    sc->conservative = 1;
    for (int i = 0; sys->effects && sys->effects[i].name; i++) {
        sc->conservative = sc->conservative && !(sc->effect_on[i] && sys->effects[i].power);
    }
    int sprk = cl_method_can(sc->meth, CL_CAP_SYMPLECTIC);
    if (strcmp(sc->work_text, "auto") == 0) {
        /* SPRK: off, W's rate depends on t and the velocities together (not separable) */
        sc->work = !sc->conservative && sys->energy && !cl_registry_wanted(sc, CL_AN_TANGENT, NULL, NULL) && !sprk;
        return 0;
    }
    sc->work = strcmp(sc->work_text, "on") == 0;
    if (sc->work && sc->conservative) {
        snprintf(what, wl, "no non-conservative effect is on, so W = 0 (expected effects.damping or effects.drive = on)");
        return -1;
    }
    if (sc->work && sprk) {
        snprintf(what, wl, "the work W cannot be integrated by the symplectic method %s: its rate depends on t and the "
                 "velocities together, which does not split into positions and velocities (expected output.work = off "
                 "or auto with SPRK)", sc->meth->name);
        return -1;
    }
    const char *noun = NULL;
    if (sc->work && cl_registry_wanted(sc, CL_AN_TANGENT, NULL, &noun)) {
        snprintf(what, wl, "the work W cannot be integrated together with %s (expected output.work = off)", noun);
        return -1;
    }
    return 0;
}

/* integrator.method: a symplectic (SPRK) method needs a separable system and effects. */
static int check_separable(struct cl_scene *sc, char *what, size_t wl)
{
    char why[384];
    struct cl_model m;
    if (!cl_method_can(sc->meth, CL_CAP_SYMPLECTIC)) {
        return 0;
    }
    cl_model_from_scene(sc, &m);
    if (!cl_model_separable(&m, why, sizeof why)) {
        const char *fix = "a separable system";
        char fb[96];
        for (int i = 0; i < m.n_active; i++) {
            if (!m.active[i]->separable) {
                snprintf(fb, sizeof fb, "effects.%s = off", m.active[i]->name);
                fix = fb;
                break;
            }
        }
        snprintf(what, wl, "%s: symplectic methods need H = T(v) + V(t, q), the velocities' rate a function of t "
                 "and the positions alone (expected %s or a non-SPRK method)", why, fix);
        return -1;
    }
    return 0;
}

/* Some adaptive methods relaxation can use, highest order first, for messages: "fehlberg78,
 * verner65, ..." (at most n). */
static void relaxable_methods(char *buf, size_t len, int n)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int q = 9; q >= 2; q--) {
        for (int i = 0; cl_methods[i].name && n > 0 && k < len; i++) {
            const struct cl_method *m = &cl_methods[i];
            if (m->q == q && m->p > 0 && cl_method_can(m, CL_CAP_RELAXATION)) {
                k += (size_t)snprintf(buf + k, len - k, "%s%s", k ? ", " : "", m->alias ? m->alias : m->name);
                n--;
            }
        }
    }
}

/* integrator.relaxation: the scene must have an invariant with a gradient, and the method must
 * be one relaxation can use; the analyses that stop at exact times or modify the state refuse. */
static int check_relaxation(struct cl_scene *sc, char *what, size_t wl)
{
    const struct cl_system *sys = sc->sys;
    char some[256];
    if (!sc->relaxation) {
        return 0;
    }
    relaxable_methods(some, sizeof some, 6);
    if (!sys->energy || !sys->grad) {
        snprintf(what, wl, "system %s has no energy %s, so relaxation has no invariant to keep (expected integrator.relaxation = off)",
                 sys->name, sys->energy ? "gradient" : "function");
        return -1;
    }
    for (int i = 0; sys->effects && sys->effects[i].name; i++) {
        const struct cl_effect *ef = &sys->effects[i];
        if (sc->effect_on[i] && ef->power) {
            snprintf(what, wl, "effects.%s does work, so the energy is not conserved: relaxation needs an invariant "
                     "(expected effects.%s = off)", ef->name, ef->name);
            return -1;
        }
        if (sc->effect_on[i] && ef->energy && !ef->grad) {
            snprintf(what, wl, "effects.%s has no energy gradient, which relaxation needs (expected effects.%s = off)",
                     ef->name, ef->name);
            return -1;
        }
    }
    if (!cl_method_can(sc->meth, CL_CAP_ERK_TABLE)) {
        snprintf(what, wl, "%s is a %s method: relaxation is for ARKODE's explicit Runge-Kutta methods (expected "
                 "integrator.method = one of %s, ...)", sc->meth->name, cl_method_engine_name(sc->meth), some);
        return -1;
    }
    if (!cl_method_can(sc->meth, CL_CAP_RELAXATION)) {
        snprintf(what, wl, "%s %s, which relaxation cannot use (SUNDIALS refuses such tables; expected "
                 "integrator.method = one of %s, ...; `chaoslab list` marks them)", sc->meth->name,
                 sc->meth->q < 2 ? "has order 1" : "has a negative weight b_i", some);
        return -1;
    }
    if (strcmp(sc->outputs, "exact") == 0) {
        snprintf(what, wl, "a stop at every output cannot be combined with relaxation, which moves each step's end "
                 "(expected integrator.outputs = auto or interpolate: outputs are interpolated and projected onto E = E0)");
        return -1;
    }
    const char *an = NULL;
    int tangent = cl_registry_wanted(sc, CL_AN_TANGENT, &an, NULL);
    if (tangent || cl_registry_wanted(sc, CL_AN_CROSSINGS, &an, NULL)) {
        snprintf(what, wl, "%s cannot be combined with relaxation: %s (expected integrator.relaxation = off)", an,
                 tangent ? "relaxation scales the whole step, tangent vectors included, so they would no "
                                  "longer solve the tangent system"
                                : "its points come from stops or re-integrations without relaxation, which would not keep "
                                  "the energy");
        return -1;
    }
    return 0;
}

/* integrator.stability: auto becomes on for an ARKODE ERK method with adaptive steps on a system
 * with a Jacobian and off elsewhere (the resolved configuration says which ran); on where the
 * steps cannot be checked is refused. */
static int check_stability(struct cl_scene *sc, char *what, size_t wl)
{
    int erk = cl_method_can(sc->meth, CL_CAP_STABILITY_LIMIT), fixed = sc->dt > 0.0, jac = sc->sys->jac != NULL;
    if (strcmp(sc->stability, "on") == 0 && !(erk && !fixed && jac)) {
        snprintf(what, wl, "%s (expected integrator.stability = auto or off)",
                 !erk ? "only ARKODE's explicit Runge-Kutta methods take a stability limit (CVODE, GSL and SPRK "
                        "methods choose their steps themselves)"
                 : fixed ? "fixed steps (integrator.dt) have no step size to limit"
                         : "the system has no Jacobian, whose eigenvalues the check needs");
        return -1;
    }
    sc->stab = strcmp(sc->stability, "off") != 0 && erk && !fixed && jac;
    snprintf(sc->stability, sizeof sc->stability, "%s", sc->stab ? "on" : "off");
    return 0;
}

/* integrator.controller: auto becomes CL_CTRL_DEFAULT for ERK methods with adaptive steps and
 * "default" (the engine's own step control) elsewhere (so the resolved configuration says which ran); a controller named for fixed steps or for
 * a CVODE or GSL method, which control their steps themselves, is refused; integrator.soderlind is
 * read into its five numbers. */
static enum cl_status resolve_controller(struct cl_scene *sc, const struct cl_scene_read *r, struct cl_error *e)
{
    char wb[700];
    int ic = cl_read_find(r->ent, r->n, "integrator.controller"), is = cl_read_find(r->ent, r->n, "integrator.soderlind");
    int erk = cl_method_can(sc->meth, CL_CAP_CONTROLLER), fixed = sc->dt > 0.0;
    if (strcmp(sc->controller, "auto") == 0 || strcmp(sc->controller, "default") == 0) {
        int dflt = strcmp(sc->controller, "default") == 0;
        sc->ctrl = erk && !fixed && !dflt ? CL_CTRL_DEFAULT : CL_CTRL_NONE;
        snprintf(sc->controller, sizeof sc->controller, "%s", cl_controller_name(sc->ctrl));
    } else if (!erk) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "%s: integrator.controller: method %s runs on %s, which controls its steps itself; "
                            "step controllers are for ARKODE ERK methods (expected integrator.controller = auto or default)",
                            cl_util_where(sc->path, ic >= 0 ? r->ent[ic].line : -1, wb, sizeof wb), sc->meth->name,
                            cl_method_engine_name(sc->meth));
    } else if (fixed) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "%s: integrator.controller: fixed steps (integrator.dt) have no step control "
                            "(expected integrator.controller = auto or default, or integrator.dt = 0)",
                            cl_util_where(sc->path, ic >= 0 ? r->ent[ic].line : -1, wb, sizeof wb));
    } else {
        sc->ctrl = cl_controller_find(sc->controller);
    }
    if (cl_resolve_soderlind(sc->soderlind_text, sc->soderlind) != 0) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: integrator.soderlind: '%s' is not five numbers (expected \"k1, k2, k3, k4, k5\")",
                            cl_util_where(sc->path, is >= 0 ? r->ent[is].line : -1, wb, sizeof wb), sc->soderlind_text);
    }
    if (is >= 0 && sc->ctrl != CL_CTRL_SODERLIND) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: integrator.soderlind: set, but the controller is %s "
                            "(expected integrator.controller = soderlind)",
                            cl_util_where(sc->path, r->ent[is].line, wb, sizeof wb), sc->controller);
    }
    return CL_OK;
}

/* The relations, in the order they are tried. A row's check refuses its key (what[] says why), or
 * check_at writes its own message (a key other than the one named, or several). Each resolves or
 * checks after all keys are read; the rows before "each analysis's own keys" resolve what the
 * analyses read (the span, the method, the transient), the rows after it ask the registry which
 * analyses the scene wants and what they are (cl_registry_wanted: their traits), naming none. */
static const struct relation {
    const char *name;   /* what it checks */
    const char *key;    /* the key a refusal names */
    const char *with;   /* the other keys it reads */
    int (*check)(struct cl_scene *sc, char *what, size_t wl);
    enum cl_status (*check_at)(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e);
} relations[] = {
    {"required keys", "", "every key without a default", NULL, check_required},
    {"a finite span", "time.end", "time.start", check_span_finite, NULL},
    {"the end after the start", "time.end", "time.start", check_end_after_start, NULL},
    {"a span t can resolve", "time.end", "time.start", check_span_resolution, NULL},
    {"effect parameters only of effects that are on", "effects.*", "effects.EFFECT", NULL, check_effect_params},
    {"a known method", "integrator.method", "", NULL, check_method},
    {"a step within the run", "integrator.dt", "time.start time.end", check_dt_span, NULL},
    {"SPRK methods take fixed steps", "integrator.dt", "integrator.method", NULL, check_sprk_dt},
    {"compensated sums only with SPRK", "integrator.compensated", "integrator.method", check_compensated, NULL},
    {"fixed-step methods need a step", "integrator.dt", "integrator.method", NULL, check_fixed_only},
    {"adaptive-only methods take no step", "integrator.dt", "integrator.method", check_adaptive_only, NULL},
    {"the step controller", "integrator.controller", "integrator.soderlind integrator.method integrator.dt", NULL,
     resolve_controller},
    {"the transient within the run", "time.transient", "time.start time.end", check_transient, NULL},
    {"CVODE's orders", "integrator.max_order", "", check_max_order, NULL},
    {"at most 64 repeats", "precision.repeats", "", check_prec_repeats, NULL},
    {"at most 1e9 output times", "time.samples", "", check_samples, NULL},
    {"each analysis's own keys", "", "its keys (struct cl_analysis.check)", NULL,
     cl_registry_check_scene},
    {"something to write", "output.trajectory", "the analyses' keys", check_trajectory, NULL},
    {"the work W", "output.work", "effects.* integrator.method and the analyses' keys", check_work, NULL},
    {"SPRK needs a separable system", "integrator.method", "effects.*", check_separable, NULL},
    {"relaxation's invariant and method", "integrator.relaxation",
     "effects.* integrator.method integrator.outputs and the analyses' keys", check_relaxation, NULL},
    {"the stability limit", "integrator.stability", "integrator.method integrator.dt", check_stability, NULL},
};

enum cl_status cl_checks_run(struct cl_scene *sc, struct reader *rd, struct cl_error *e)
{
    const struct cl_scene_read read = {rd->ent, rd->n};
    for (size_t i = 0; i < sizeof relations / sizeof relations[0]; i++) {
        const struct relation *rel = &relations[i];
        char what[768];
        enum cl_status st;
        if (rel->check_at && (st = rel->check_at(sc, &read, e)) != CL_OK) {
            return st;
        }
        if (rel->check && rel->check(sc, what, sizeof what) != 0) {
            return cl_scene_refuse(sc, &read, rel->key, what, e);
        }
    }
    return CL_OK;
}

/* Allowed but likely a mistake: a sweep of one member, an angle far outside [-2 pi, 2 pi] (degrees
 * typed for radians). One line each in sc->warnings; they change nothing else. */
void cl_checks_warnings(struct cl_scene *sc)
{
    const struct cl_system *sys = sc->sys;
    size_t n = 0;
    sc->warnings[0] = '\0';
    for (int k = 0; k < sc->sweep_nkeys && n < sizeof sc->warnings; k++) {
        if (sc->sweep_len[k] == 1) {
            n += (size_t)snprintf(sc->warnings + n, sizeof sc->warnings - n,
                                  "%s = %s is a sweep of one %s (a range step longer than the range?)\n",
                                  sc->sweep_keys[k], sc->sweep_texts[k], sc->sweep_nkeys > 1 ? "value" : "member");
        }
    }
    for (int i = 0; i < sys->dim && n < sizeof sc->warnings; i++) {
        char key[96];
        snprintf(key, sizeof key, "initial.%s", sys->state_names[i]);
        double worst = sc->initial[i];
        for (int k = 0; k < sc->sweep_nkeys; k++) {
            for (int j = 0; strcmp(key, sc->sweep_keys[k]) == 0 && j < sc->sweep_len[k]; j++) {
                worst = fabs(sc->sweep_vals[k][j]) > fabs(worst) ? sc->sweep_vals[k][j] : worst;
            }
        }
        if (strcmp(sys->state_units[i], "rad") == 0 && fabs(worst) > 2 * M_PI * (1 + 1e-12)) {
            char nb[32];
            n += (size_t)snprintf(sc->warnings + n, sizeof sc->warnings - n,
                                  "%s = %s rad is outside [-2 pi, 2 pi]: degrees? (%s degrees = %.6g rad)\n", key,
                                  cl_expr_format(worst, nb, sizeof nb), nb, worst * M_PI / 180.0);
        }
    }
}

