/* keys.c - the scene's key table (cl_scene_keys: every key's group, name, type, field, default, unit
 * and doc), the one walk over the keys a scene admits, --help's key list, and the config dump, the
 * resolved configuration recorded in the result file. The same table drives reading, defaults,
 * --help, `list` and the provenance. */
#include "scene/scene_int.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define OFF(f) offsetof(struct cl_scene, f), sizeof(((struct cl_scene *)0)->f)
#define OFFSET(f) offsetof(struct cl_scene, f)

/* The smallest relative tolerance chaoslab accepts: below ~5 ulps the error test is decided
 * by the rounding of the stage sums, not by the truncation error it is meant to control. */
#define CL_RTOL_MIN 1e-15
/* The smallest absolute tolerance: the states are angles and angular velocities of order 1, whose
 * doubles are spaced ~2e-16 apart; an absolute error test below that cannot pass. */
#define CL_ATOL_MIN 1e-15

const struct cl_key cl_scene_keys[] = {
    {"", "system", CL_T_STRING, OFF(system), "spring_pendulum", "", NULL, 0, 0,
     "the dynamical system (see `chaoslab list`)"},
    {"integrator", "method", CL_T_STRING, OFF(method), "vern98", "", NULL, 0, 0,
     "integration method, SUNDIALS name or alias (see `chaoslab list`)"},
    {"integrator", "rtol", CL_T_DOUBLE, OFF(rtol), "1e-10", "1", NULL, CL_RTOL_MIN, 0,
     "relative tolerance (adaptive methods), >= 1e-15"},
    {"integrator", "atol", CL_T_DOUBLE, OFF(atol), "1e-10", "state units", NULL, CL_ATOL_MIN, 0,
     "absolute tolerance (adaptive methods), >= 1e-15"},
    {"integrator", "dt", CL_T_DOUBLE, OFF(dt), "0", "s", NULL, 0, 0,
     "fixed step size; 0 = adaptive steps; when set, rtol and atol are ignored"},
    {"integrator", "compensated", CL_T_BOOL, OFF(compensated), "off", "", NULL, 0, 0,
     "SPRK (symplectic) methods only: compensated summation of the step increments "
     "(SPRKStepSetUseCompensatedSums), against round-off growth over many small steps"},
    {"integrator", "max_steps", CL_T_LONG, OFF(max_steps), "100000000", "1", NULL, 1, 0,
     "limit on the number of steps over the whole run"},
    {"integrator", "h0", CL_T_DOUBLE, OFF(h0), "0", "s", NULL, 0, 0,
     "initial step of adaptive methods; 0 = estimated by the integrator (which depends on the first output time)"},
    {"integrator", "max_order", CL_T_LONG, OFF(max_order), "0", "1", NULL, 0, 0,
     "CVODE only: highest order (0 = the method's maximum, 12 Adams / 5 BDF); BDF above order 2 is not stable "
     "on the imaginary axis, so undamped stiff oscillations want max_order = 2"},
    {"integrator", "outputs", CL_T_CHOICE, OFF(outputs), "auto", "", "auto|exact|interpolate", 0, 0,
     "exact: stop at every output time; interpolate: use the integrator's interpolant; auto: "
     "exact where the interpolant's order is below the method's (order >= 7) or steps are fixed"},
    {"integrator", "relaxation", CL_T_BOOL, OFF(relaxation), "off", "", NULL, 0, 0,
     "on: relaxation Runge-Kutta keeps the energy to round-off at every step, and outputs are interpolated and "
     "projected onto E = E0 (explicit RK methods with weights b_i >= 0, see `chaoslab list`; conservative scenes)"},
    {"integrator", "controller", CL_T_CHOICE, OFF(controller), "auto", "",
     "auto|default|pid|pi|i|expgus|impgus|imexgus|soderlind", 0, 0,
     "ARKODE ERK methods with adaptive steps: SUNDIALS' step-size controller (SUNAdaptController); default: the "
     "engine's own step control (ERKStep's built-in one; the only choice for CVODE and GSL methods and fixed "
     "steps); auto: default (README, \"Choosing the step controller\")"},
    {"integrator", "soderlind", CL_T_STRING, OFF(soderlind_text), "1.25,0.5,-0.75,0.25,0.75", "1", NULL, 0, 0,
     "integrator.controller = soderlind: its parameters k1, k2, k3, k4, k5 (default: SUNDIALS' own)"},
    {"integrator", "stability", CL_T_CHOICE, OFF(stability), "auto", "", "auto|on|off", 0, 0,
     "ARKODE ERK methods with adaptive steps: cap each step at the stability limit of the table for the "
     "eigenvalues of the system's Jacobian, and count the steps it sized; auto: on where the system has a "
     "Jacobian (README \"Stability-limited steps\")"},
    {"time", "start", CL_T_DOUBLE, OFF(t_start), "0", "s", NULL, -INFINITY, 0,
     "initial time"},
    {"time", "end", CL_T_DOUBLE, OFF(t_end), NULL, "s", NULL, -INFINITY, 0,
     "final time, > time.start (required)"},
    {"time", "samples", CL_T_LONG, OFF(samples), "1001", "1", NULL, 2, 0,
     "number of equally spaced output times, both ends included, >= 2"},
    {"time", "transient", CL_T_STRING, OFF(transient_text), "0", "s or %", NULL, 0, 0,
     "drop outputs and crossings before time.start + transient; seconds, or \"20%\" of the run"},
    {"section", "surface", CL_T_STRING, OFF(section_surface), "", "", NULL, 0, 0,
     "Poincare section: a linear surface over the state, e.g. \"gamma = 0\" or \"gamma - theta = 0\"; writes /section"},
    {"section", "direction", CL_T_CHOICE, OFF(section_direction), "up", "", "up|down|both", 0, 0,
     "crossing direction recorded: up (surface function increasing), down, both"},
    {"section", "period", CL_T_STRING, OFF(section_period_text), "", "s", NULL, 0, 0,
     "stroboscopic section (instead of a surface): the state at t = time.start + phase + k*period, at exact stop "
     "times; an expression of the parameters, e.g. \"2*pi/drive_omega\"; writes /section"},
    {"section", "phase", CL_T_STRING, OFF(section_phase_text), "0", "s", NULL, 0, 0,
     "stroboscopic section: time of the first record after time.start, in [0, period); an expression like section.period"},
    {"bifurcation", "surface", CL_T_STRING, OFF(bifurcation_surface), "", "", NULL, 0, 0,
     "bifurcation diagram: surface whose crossings record points (thesis: \"theta_dot = 0\"); writes /bifurcation"},
    {"bifurcation", "direction", CL_T_CHOICE, OFF(bifurcation_direction), "both", "", "up|down|both", 0, 0,
     "crossing direction recorded"},
    {"bifurcation", "record", CL_T_STRING, OFF(bifurcation_record_text), "", "", NULL, 0, 0,
     "state names (or t) recorded at each crossing, comma-separated (default: all states)"},
    {"sensitivity", "threshold", CL_T_DOUBLE, OFF(sensitivity_threshold), "0", "state units", NULL, 0, 0,
     "with a sweep: write /separation |x_i(t) - x_0(t)| against member 0 (the first that finished if it failed) "
     "and report when it passes this (0 = off)"},
    {"lyapunov", "exponents", CL_T_LONG, OFF(lyapunov_exponents), "0", "1", NULL, 0, 0,
     "number of Lyapunov exponents (1 = the maximal one, up to the state dimension; 0 = no analysis); writes /lyapunov"},
    {"lyapunov", "method", CL_T_CHOICE, OFF(lyapunov_method), "tangent", "", "tangent|two_trajectory", 0, 0,
     "tangent: variational equations V' = J V with the exact Jacobian; two_trajectory: the thesis's method (1 exponent)"},
    {"lyapunov", "tau", CL_T_DOUBLE, OFF(lyapunov_tau), "1", "s", NULL, 0, 1,
     "re-orthonormalisation interval (thesis: 0.1)"},
    {"lyapunov", "basis", CL_T_CHOICE, OFF(lyapunov_basis), "random", "", "identity|random", 0, 0,
     "initial tangent vectors: a random orthonormal basis from lyapunov.seed, or the identity (which can be special: "
     "at an equilibrium with a shear the first unit vector never grows)"},
    {"lyapunov", "seed", CL_T_LONG, OFF(lyapunov_seed), "1", "1", NULL, 0, 0,
     "seed of the random basis (recorded in the file)"},
    {"lyapunov", "delta0", CL_T_DOUBLE, OFF(lyapunov_delta0), "1e-8", "state units", NULL, 0, 1,
     "two_trajectory: initial and renormalised separation (thesis: 1e-8)"},
    {"lyapunov", "target_error", CL_T_DOUBLE, OFF(lyapunov_target_error), "0", "1/s", NULL, 0, 0,
     "stop a run early when the error of lambda_1 falls to this (0 = run to time.end)"},
    {"lyapunov", "blocks", CL_T_LONG, OFF(lyapunov_blocks), "10", "1", NULL, 2, 0,
     "blocks of the counted time for the error estimate (standard error of block means)"},
    {"lyapunov", "history", CL_T_BOOL, OFF(lyapunov_history), "on", "", NULL, 0, 0,
     "write /lyapunov_history, the running estimates at the re-orthonormalisations (all up to 20000, else a "
     "log-spaced subset of fewer than 2000 a member); off keeps a large map's file, its memory and its MPI traffic small"},
    {"chaos", "indicators", CL_T_STRING, OFF(chaos_indicators), "", "", NULL, 0, 0,
     "chaos indicators from the tangent system, any of megno, fli, sali, gali (comma-separated; \"\" = none); "
     "writes /chaos (README, \"Chaos indicators\")"},
    {"chaos", "vectors", CL_T_LONG, OFF(chaos_vectors), "2", "1", NULL, 1, 0,
     "deviation vectors evolved by V' = J V, each only rescaled to unit length (never orthogonalised); SALI uses "
     "the first two, GALI_k all k (2 .. state dimension), MEGNO and FLI the first"},
    {"chaos", "tau", CL_T_DOUBLE, OFF(chaos_tau), "1", "s", NULL, 0, 1,
     "interval of the rescalings, at which FLI, SALI and GALI are measured and /chaos_series gets a row"},
    {"chaos", "seed", CL_T_LONG, OFF(chaos_seed), "1", "1", NULL, 0, 0,
     "seed of the random orthonormal initial deviation vectors (recorded in the file)"},
    {"chaos", "series", CL_T_BOOL, OFF(chaos_series), "off", "", NULL, 0, 0,
     "on: also write /chaos_series, the indicators at every chaos.tau"},
    {"verify", "on", CL_T_BOOL, OFF(verify), "off", "", NULL, 0, 0,
     "on (or `chaoslab run --verify`): integrate every member a second time with an independent reference (another "
     "method, 100x tighter tolerance) and write /verify, the difference over time, and the trust horizon (README, "
     "\"Verification and the trust horizon\")"},
    {"verify", "method", CL_T_STRING, OFF(verify_method), "auto", "", NULL, 0, 0,
     "the reference's method: auto = vern98, or for vern98 runs gsl_rk8pd (another library; dop853 when the scene "
     "has crossings), for implicit runs (cvode_bdf) cvode_bdf; or an adaptive method other than integrator.method "
     "(an implicit one may be the run's own)"},
    {"verify", "threshold", CL_T_DOUBLE, OFF(verify_threshold), "1e-6", "state units", NULL, 0, 1,
     "the trust horizon is the first output time where max |x - x_ref| exceeds this"},
    {"verify", "relative", CL_T_BOOL, OFF(verify_relative), "off", "", NULL, 0, 0,
     "on: verify.threshold is relative to the state's scale, max(1, max |x_ref|) over the outputs and coordinates "
     "(for states of 1e3 and more, where an absolute 1e-6 asks for more digits than the run carries)"},
    {"precision", "methods", CL_T_STRING, OFF(precision_methods), "vern98,pd87,dop853,rk45,verner65,fehlberg78,rk8pd,cvode_adams", "",
     NULL, 0, 0, "`chaoslab precision`: the methods compared (comma-separated)"},
    {"precision", "tols", CL_T_STRING, OFF(precision_tols), "1e-4,1e-6,1e-8,1e-10,1e-12", "1", NULL, 0, 0,
     "`chaoslab precision`: tolerances (rtol = atol) of the adaptive methods"},
    {"precision", "dts", CL_T_STRING, OFF(precision_dts), "0.02,0.01,0.005", "s", NULL, 0, 0,
     "`chaoslab precision`: steps of the fixed-step methods"},
    {"precision", "controllers", CL_T_STRING, OFF(precision_controllers), "", "", NULL, 0, 0,
     "`chaoslab precision`: step controllers of the ERK methods with adaptive steps, compared (comma-separated, "
     "names as integrator.controller; \"\" = the scene's integrator.controller)"},
    {"precision", "repeats", CL_T_LONG, OFF(precision_repeats), "5", "1", NULL, 1, 0,
     "`chaoslab precision`: timed repeats of every run, interleaved across runs (at most 64)"},
    {"sweep", "on_failure", CL_T_CHOICE, OFF(on_failure), "stop", "", "stop|record", 0, 0,
     "a sweep member whose run fails: stop the run (OUT.incomplete.h5, exit 1), or record it in /failures and go "
     "on (a complete file, exit 0; README, \"Failed and interrupted runs\"); ignored without a sweep"},
    {"output", "file", CL_T_STRING, OFF(output_file), "", "", NULL, 0, 0,
     "HDF5 output file; default: the scene's name with .h5, in the current directory"},
    {"output", "trajectory", CL_T_CHOICE, OFF(trajectory_text), "auto", "", "auto|on|off",  0, 0,
     "write /trajectory (state, energy and its error at every output time); auto: on unless the scene has a section, bifurcation or Lyapunov analysis"},
    {"output", "work", CL_T_CHOICE, OFF(work_text), "auto", "", "auto|on|off", 0, 0,
     "integrate the work W of the non-conservative effects (one extra state, inside the error control) and write it "
     "with the balance E - E0 - W, the accuracy of a run whose energy is not conserved; auto: on when an effect that "
     "does work (damping, drive) is on, the system has an energy and there is no Lyapunov analysis"},
    {"output", "wrap_angles", CL_T_CHOICE, OFF(wrap_angles), "figures", "", "figures|on|off", 0, 0,
     "the angles (`chaoslab show` names them: unit rad of a built-in system, declared by angles = ..., or "
     "inferred); figures: the figures show an angle that winds more than one turn wrapped to (-pi, pi], the "
     "datasets keep every value as integrated (attribute angle_columns names the angles); on: besides, /section "
     "and /bifurcation are written with their angles wrapped to (-pi, pi] (attribute wrapped_columns); "
     "/trajectory always keeps the integration state; off: nothing is wrapped, not even in the figures"},
    {NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};

void cl_keys_name(const struct cl_key *k, char *buf, size_t len)
{
    if (k->group[0]) {
        snprintf(buf, len, "%s.%s", k->group, k->name);
    } else {
        snprintf(buf, len, "%s", k->name);
    }
}

/* The one walk over every key a scene with system sys admits, in table order, then the
 * system's keys (cl_system_keys): fn(ref, "group.name", user); stops at fn's first nonzero. */
struct walk {
    int (*fn)(const struct keyref *ref, const char *name, void *user);
    void *user;
};

static int walk_syskey(const struct cl_syskey *k, void *user)
{
    const struct walk *w = user;
    struct keyref ref = {NULL, *k};
    return w->fn(&ref, k->name, w->user);
}

int cl_keys_walk(const struct cl_system *sys, int (*fn)(const struct keyref *ref, const char *name, void *user),
                 void *user)
{
    char name[128];
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        struct keyref ref = {.k = k};
        cl_keys_name(k, name, sizeof name);
        int rc = fn(&ref, name, user);
        if (rc) {
            return rc;
        }
    }
    struct walk w = {fn, user};
    return sys ? cl_system_keys(sys, walk_syskey, &w) : 0;
}

struct lookup {
    const char *key;
    struct keyref *out;
};

static int lookup_fn(const struct keyref *ref, const char *name, void *user)
{
    struct lookup *l = user;
    if (strcmp(name, l->key) != 0) {
        return 0;
    }
    *l->out = *ref;
    return 1;
}

/* Find key among the keys of a scene with system sys. Returns 1 and fills *ref, or 0. */
int cl_keys_find(const struct cl_system *sys, const char *key, struct keyref *ref)
{
    struct lookup l = {key, ref};
    return cl_keys_walk(sys, lookup_fn, &l);
}

static void append_config(struct cl_scene *sc, size_t *n, const char *key, const char *val,
                          const char *unit)
{
    if (*n < sizeof sc->config) {
        *n += (size_t)snprintf(sc->config + *n, sizeof sc->config - *n, "%s = %s%s%s%s\n", key, val,
                               unit && unit[0] ? "  # " : "", unit ? unit : "", "");
    }
}

struct config_dump {
    struct cl_scene *sc;
    size_t *n;
};

/* One system key's line of the config dump (an effect's parameters only when it is on). */
static int config_fn(const struct cl_syskey *k, void *user)
{
    struct config_dump *d = user;
    struct cl_scene *sc = d->sc;
    char val[40];
    switch (k->kind) {
    case CL_SK_PARAM:
        snprintf(val, sizeof val, "%.17g", sc->param[k->i]);
        break;
    case CL_SK_INITIAL:
        snprintf(val, sizeof val, "%.17g", sc->initial[k->i]);
        break;
    case CL_SK_EFFECT:
        snprintf(val, sizeof val, "%s", sc->effect_on[k->i] ? "on" : "off");
        break;
    case CL_SK_EFFECT_PARAM:
        if (!sc->effect_on[k->i]) {
            return 0;
        }
        snprintf(val, sizeof val, "%.17g", sc->effect_param[k->i][k->j]);
        break;
    }
    char unit[200];
    snprintf(unit, sizeof unit, "%s", k->unit);
    for (int i = 0; i < sc->nderived; i++) { /* a value from an expression: "KEY = VALUE  # UNIT; = TEXT" */
        char cb[64];
        if (strcmp(sc->derived[i].key, k->name) == 0) {
            snprintf(unit, sizeof unit, "%s; = %s", k->unit, cl_resolve_clip(sc->derived[i].text, cb));
        }
    }
    append_config(sc, d->n, k->name, val, unit);
    return 0;
}

void cl_keys_config(struct cl_scene *sc)
{
    size_t n = 0;
    if (sc->sweep_nkeys == 1) {
        n += (size_t)snprintf(sc->config, sizeof sc->config, "# sweep: %s = %s (%d members; the value below is member 0)\n",
                              sc->sweep_keys[0], sc->sweep_texts[0], sc->sweep_n);
    }
    for (int k = 0; sc->sweep_nkeys > 1 && k < sc->sweep_nkeys; k++) {
        n += (size_t)snprintf(sc->config + n, sizeof sc->config - n, "# sweep: %s = %s (%d values)\n", sc->sweep_keys[k],
                              sc->sweep_texts[k], sc->sweep_len[k]);
    }
    if (sc->sweep_nkeys > 1) {
        n += (size_t)snprintf(sc->config + n, sizeof sc->config - n, "# sweep: %d members (every combination, the "
                              "first key slowest); the values below are member 0\n", sc->sweep_n);
    }
    char key[128], val[CL_PATH_MAX + 8];
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        const char *field = (const char *)sc + k->offset;
        cl_keys_name(k, key, sizeof key);
        switch (k->type) {
        case CL_T_DOUBLE:
            snprintf(val, sizeof val, "%.17g", *(const double *)field);
            break;
        case CL_T_LONG:
            snprintf(val, sizeof val, "%ld", *(const long *)field);
            break;
        case CL_T_BOOL:
            snprintf(val, sizeof val, "%s", *(const int *)field ? "on" : "off");
            break;
        default:
            snprintf(val, sizeof val, "%s", field);
        }
        append_config(sc, &n, key, val, k->unit);
    }
    struct config_dump d = {sc, &n};
    cl_system_keys(sc->sys, config_fn, &d);
}

/* Keys that can be swept: those whose admissible values do not depend on other keys. */
int cl_keys_sweepable(const struct keyref *ref)
{
    return ref->k ? ref->k->offset == OFFSET(rtol) || ref->k->offset == OFFSET(atol)
                  : ref->s.kind != CL_SK_EFFECT;
}

/* One system key's line of --help. */
static int print_key_fn(const struct cl_syskey *k, void *user)
{
    FILE *f = user;
    if (k->kind == CL_SK_EFFECT) {
        fprintf(f, "    %-24s %-10s default %-14s %s\n", k->name, "-", "off", k->doc);
    } else if (k->kind == CL_SK_EFFECT_PARAM) {
        fprintf(f, "      %-22s %-10s default %-14.6g %s\n", k->name, k->unit, k->def, k->doc);
    } else {
        fprintf(f, "    %-24s %-10s default %-14.6g %s\n", k->name, k->unit, k->def, k->doc);
    }
    return 0;
}

void cl_scene_print_keys(FILE *f)
{
    char key[128];
    fprintf(f, "A value of parameters.*, initial.* or an effect parameter may be an expression of the others, each "
               "named by its\nkey's last part (parameters.E is E, initial.py is py; swept keys too), e.g. the "
               "Henon-Heiles px(0) at energy E:\n  initial.px = sqrt(2*E - py^2 - y^2 + 2*y^3/3)\n"
               "Such values are evaluated for every sweep member after its swept values, each after the keys it "
               "uses (a cycle\nor an unknown name is refused). A member where one has no real value (sqrt or log "
               "of a negative number, a\ndivision by zero) fails with that reason (sweep.on_failure); without a "
               "sweep the scene is refused.\n");
    fprintf(f, "Scene keys (INI: [group] then key = value; --set group.key=value):\n");
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        cl_keys_name(k, key, sizeof key);
        fprintf(f, "  %-22s %-10s default %-16s %s%s%s\n", key, k->unit[0] ? k->unit : "-",
                k->def ? (k->def[0] ? k->def : "(see text)") : "(required)", k->doc,
                k->choices ? "; one of " : "", k->choices ? k->choices : "");
    }
    for (int s = 0; cl_system_factories[s]; s++) {
        const struct cl_system_factory *fac = cl_system_factories[s];
        if (!fac->builtin) {
            fprintf(f, "  system = %s: %s (its keys come from the scene)\n", fac->name, fac->doc);
            continue;
        }
        fprintf(f, "  system = %s:\n", fac->name);
        cl_system_keys(fac->builtin, print_key_fn, f);
    }
}
