/* scene.c - scenes: the key table, reading an INI file with inih, --set overrides, checking.
 *
 * A scene is an INI file. Keys are GROUP.KEY: "[time]" then "end = 40" is time.end; a key
 * before any [group] may be written in full ("time.end = 40") or be the top-level "system".
 * Every value is text and is read by one function whatever its source, so a --set value is read
 * exactly like a value in the file. Numbers are constant expressions (expr.c: "pi", "3*pi/4").
 * Comments start with '#' or ';' at the start of a line or after whitespace.
 *
 * Reading happens in passes (scene_parse): collect every (key, value, line) with duplicate and
 * syntax checks (collect_entries); make the system instance with its factory, which may read
 * entries of its own (make_system); resolve the other entries against the key table and the
 * instance's keys parameters.*, initial.*, effects.* (apply_entries, one walk: walk_keys); then
 * the relations between keys (check_scene, and the table `relations`). The first error stops
 * the run with "SCENE:LINE: KEY: what is wrong (expected ...)"; nothing is written before the
 * scene is fully checked. No state outside the scene and the caller's buffers. */
#include "scene/scene.h"
#include "expr.h"
#include "system/surface.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <ini.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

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
    {"section", "surface", CL_T_STRING, OFF(sect_text), "", "", NULL, 0, 0,
     "Poincare section: a linear surface over the state, e.g. \"gamma = 0\" or \"gamma - theta = 0\"; writes /section"},
    {"section", "direction", CL_T_CHOICE, OFF(sect_dir), "up", "", "up|down|both", 0, 0,
     "crossing direction recorded: up (surface function increasing), down, both"},
    {"section", "period", CL_T_STRING, OFF(strobe_period_text), "", "s", NULL, 0, 0,
     "stroboscopic section (instead of a surface): the state at t = time.start + phase + k*period, at exact stop "
     "times; an expression of the parameters, e.g. \"2*pi/drive_omega\"; writes /section"},
    {"section", "phase", CL_T_STRING, OFF(strobe_phase_text), "0", "s", NULL, 0, 0,
     "stroboscopic section: time of the first record after time.start, in [0, period); an expression like section.period"},
    {"bifurcation", "surface", CL_T_STRING, OFF(bif_text), "", "", NULL, 0, 0,
     "bifurcation diagram: surface whose crossings record points (thesis: \"theta_dot = 0\"); writes /bifurcation"},
    {"bifurcation", "direction", CL_T_CHOICE, OFF(bif_dir), "both", "", "up|down|both", 0, 0,
     "crossing direction recorded"},
    {"bifurcation", "record", CL_T_STRING, OFF(bif_record_text), "", "", NULL, 0, 0,
     "state names (or t) recorded at each crossing, comma-separated (default: all states)"},
    {"sensitivity", "threshold", CL_T_DOUBLE, OFF(sens_threshold), "0", "state units", NULL, 0, 0,
     "with a sweep: write /separation |x_i(t) - x_0(t)| against member 0 and report when it passes this (0 = off)"},
    {"lyapunov", "exponents", CL_T_LONG, OFF(lyap_k), "0", "1", NULL, 0, 0,
     "number of Lyapunov exponents (1 = the maximal one, up to the state dimension; 0 = no analysis); writes /lyapunov"},
    {"lyapunov", "method", CL_T_CHOICE, OFF(lyap_method), "tangent", "", "tangent|two_trajectory", 0, 0,
     "tangent: variational equations V' = J V with the exact Jacobian; two_trajectory: the thesis's method (1 exponent)"},
    {"lyapunov", "tau", CL_T_DOUBLE, OFF(lyap_tau), "1", "s", NULL, 0, 1,
     "re-orthonormalisation interval (thesis: 0.1)"},
    {"lyapunov", "basis", CL_T_CHOICE, OFF(lyap_basis), "random", "", "identity|random", 0, 0,
     "initial tangent vectors: a random orthonormal basis from lyapunov.seed, or the identity (which can be special: "
     "at an equilibrium with a shear the first unit vector never grows)"},
    {"lyapunov", "seed", CL_T_LONG, OFF(lyap_seed), "1", "1", NULL, 0, 0,
     "seed of the random basis (recorded in the file)"},
    {"lyapunov", "delta0", CL_T_DOUBLE, OFF(lyap_delta0), "1e-8", "state units", NULL, 0, 1,
     "two_trajectory: initial and renormalised separation (thesis: 1e-8)"},
    {"lyapunov", "target_error", CL_T_DOUBLE, OFF(lyap_target), "0", "1/s", NULL, 0, 0,
     "stop a run early when the error of lambda_1 falls to this (0 = run to time.end)"},
    {"lyapunov", "blocks", CL_T_LONG, OFF(lyap_blocks), "10", "1", NULL, 2, 0,
     "blocks of the counted time for the error estimate (standard error of block means)"},
    {"lyapunov", "history", CL_T_BOOL, OFF(lyap_history), "on", "", NULL, 0, 0,
     "write /lyapunov_history, the running estimates at the re-orthonormalisations (up to ~2000 rows a member); off "
     "keeps a large map's file, its memory and its MPI traffic small"},
    {"chaos", "indicators", CL_T_STRING, OFF(chaos_text), "", "", NULL, 0, 0,
     "chaos indicators from the tangent system, any of megno, fli, sali, gali (comma-separated; \"\" = none); "
     "writes /chaos (README, \"Chaos indicators\")"},
    {"chaos", "vectors", CL_T_LONG, OFF(chaos_k), "2", "1", NULL, 1, 0,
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
     "has crossings); or an adaptive method other than integrator.method"},
    {"verify", "threshold", CL_T_DOUBLE, OFF(verify_threshold), "1e-6", "state units", NULL, 0, 1,
     "the trust horizon is the first output time where max |x - x_ref| exceeds this"},
    {"precision", "methods", CL_T_STRING, OFF(prec_methods), "vern98,pd87,dop853,rk45,verner65,fehlberg78,rk8pd,cvode_adams", "",
     NULL, 0, 0, "`chaoslab precision`: the methods compared (comma-separated)"},
    {"precision", "tols", CL_T_STRING, OFF(prec_tols), "1e-4,1e-6,1e-8,1e-10,1e-12", "1", NULL, 0, 0,
     "`chaoslab precision`: tolerances (rtol = atol) of the adaptive methods"},
    {"precision", "dts", CL_T_STRING, OFF(prec_dts), "0.02,0.01,0.005", "s", NULL, 0, 0,
     "`chaoslab precision`: steps of the fixed-step methods"},
    {"precision", "controllers", CL_T_STRING, OFF(prec_controllers), "", "", NULL, 0, 0,
     "`chaoslab precision`: step controllers of the ERK methods with adaptive steps, compared (comma-separated, "
     "names as integrator.controller; \"\" = the scene's integrator.controller)"},
    {"precision", "repeats", CL_T_LONG, OFF(prec_repeats), "5", "1", NULL, 1, 0,
     "`chaoslab precision`: timed repeats of every run, interleaved across runs (at most 64)"},
    {"sweep", "on_failure", CL_T_CHOICE, OFF(on_failure), "stop", "", "stop|record", 0, 0,
     "a sweep member whose run fails: stop the run (OUT.incomplete.h5, exit 1), or record it in /failures and go "
     "on (a complete file, exit 0; README, \"Failed and interrupted runs\"); ignored without a sweep"},
    {"output", "file", CL_T_STRING, OFF(out_file), "", "", NULL, 0, 0,
     "HDF5 output file; default: the scene's name with .h5, in the current directory"},
    {"output", "trajectory", CL_T_CHOICE, OFF(traj_mode), "auto", "", "auto|on|off",  0, 0,
     "write /trajectory (state, energy and its error at every output time); auto: on unless the scene has a section, bifurcation or Lyapunov analysis"},
    {"output", "work", CL_T_CHOICE, OFF(work_mode), "auto", "", "auto|on|off", 0, 0,
     "integrate the work W of the non-conservative effects (one extra state, inside the error control) and write it "
     "with the balance E - E0 - W, the accuracy of a run whose energy is not conserved; auto: on when an effect that "
     "does work (damping, drive) is on, the system has an energy and there is no Lyapunov analysis"},
    {NULL, NULL, 0, 0, 0, NULL, NULL, NULL, 0, 0, NULL},
};

/* ---- pass 1: collect entries ---- */

#define MAX_ENTRIES 256
#define MAX_VALUE ((int)sizeof(((struct cl_scene_entry *)0)->value))

struct reader {
    struct cl_scene *sc;
    struct cl_scene_entry *ent;
    int n;
    const char *pos;      /* reader position in sc->text */
    int line;             /* line number of the line last handed to inih */
    char msg[1024];       /* first error */
    int err_line;
    int indented;         /* the line last handed to inih starts with a space or tab */
};

static const char *where(const struct cl_scene *sc, int line, char *buf, size_t len)
{
    if (line > 0) {
        snprintf(buf, len, "%.600s:%d", sc->path, line);
    } else if (line == 0) {
        snprintf(buf, len, "--set");
    } else {
        snprintf(buf, len, "%.600s", sc->path);
    }
    return buf;
}

static char *stream_reader(char *str, int num, void *stream)
{
    struct reader *r = stream;
    if (!*r->pos) {
        return NULL;
    }
    const char *nl = strchr(r->pos, '\n');
    size_t len = nl ? (size_t)(nl - r->pos) + 1 : strlen(r->pos);
    if (len >= (size_t)num) {
        len = (size_t)num - 1; /* cannot happen: lines were length-checked before */
    }
    memcpy(str, r->pos, len);
    str[len] = '\0';
    r->indented = str[0] == ' ' || str[0] == '\t';
    r->pos += len;
    r->line++;
    return str;
}

static void trim(char *s)
{
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) {
        s[--n] = '\0';
    }
    size_t b = 0;
    while (isspace((unsigned char)s[b])) {
        b++;
    }
    memmove(s, s + b, n - b + 1);
}

static int add_entry(struct reader *r, const char *key, const char *value, int line)
{
    char wb[640];
    if (strlen(key) >= sizeof r->ent[0].key || strlen(value) >= MAX_VALUE) {
        snprintf(r->msg, sizeof r->msg, "%s: %.60s: key or value too long (expected at most %d characters)",
                 where(r->sc, line, wb, sizeof wb), key, MAX_VALUE - 1);
        return 0;
    }
    for (int i = 0; i < r->n; i++) {
        if (strcmp(r->ent[i].key, key) == 0) {
            if (line == 0) { /* --set replaces the file's value */
                snprintf(r->ent[i].value, MAX_VALUE, "%s", value);
                r->ent[i].line = 0;
                return 1;
            }
            snprintf(r->msg, sizeof r->msg, "%s: %s: duplicate key (first given on line %d)",
                     where(r->sc, line, wb, sizeof wb), key, r->ent[i].line);
            return 0;
        }
    }
    if (r->n >= MAX_ENTRIES) {
        snprintf(r->msg, sizeof r->msg, "%s: %s: too many keys (expected at most %d)",
                 where(r->sc, line, wb, sizeof wb), key, MAX_ENTRIES);
        return 0;
    }
    struct cl_scene_entry *en = &r->ent[r->n++];
    snprintf(en->key, sizeof en->key, "%s", key);
    snprintf(en->value, sizeof en->value, "%s", value);
    trim(en->value);
    en->line = line;
    en->used = 0;
    return 1;
}

static int collect_handler(void *user, const char *section, const char *name, const char *value)
{
    struct reader *r = user;
    char key[160];
    if (r->msg[0]) {
        return 0; /* keep only the first error */
    }
    if (section[0]) {
        snprintf(key, sizeof key, "%s.%s", section, name);
    } else {
        snprintf(key, sizeof key, "%s", name);
    }
    if (r->indented && r->n > 0 && strcmp(r->ent[r->n - 1].key, key) == 0) {
        /* an indented line continues the value above it (long expressions) */
        struct cl_scene_entry *en = &r->ent[r->n - 1];
        size_t have = strlen(en->value), cut = 0;
        while (value[cut] && !((value[cut] == '#' || value[cut] == ';') && (cut == 0 || value[cut - 1] == ' ' ||
                                                                            value[cut - 1] == '\t'))) {
            cut++; /* inih leaves the inline comment of a continuation line */
        }
        if (have + 1 + cut >= MAX_VALUE) {
            char wb[640];
            snprintf(r->msg, sizeof r->msg, "%s: %s: value too long (expected at most %d characters)",
                     where(r->sc, r->line, wb, sizeof wb), key, MAX_VALUE - 1);
            r->err_line = r->line;
            return 0;
        }
        snprintf(en->value + have, MAX_VALUE - have, " %.*s", (int)cut, value);
        trim(en->value);
        return 1;
    }
    if (!add_entry(r, key, value, r->line)) {
        r->err_line = r->line;
        return 0;
    }
    return 1;
}

/* ---- pass 2: resolve against the key table ---- */

/* A key of the scene: a row of cl_scene_keys, or (k == NULL) a key of the system. */
struct keyref {
    const struct cl_key *k;
    struct cl_syskey s;
};

static void full_name(const struct cl_key *k, char *buf, size_t len)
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

static int walk_keys(const struct cl_system *sys, int (*fn)(const struct keyref *ref, const char *name, void *user),
                     void *user)
{
    char name[128];
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        struct keyref ref = {.k = k};
        full_name(k, name, sizeof name);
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
static int find_key(const struct cl_system *sys, const char *key, struct keyref *ref)
{
    struct lookup l = {key, ref};
    return walk_keys(sys, lookup_fn, &l);
}

int cl_levenshtein(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    int row[128];
    if (la > 120 || lb > 120) {
        return 1000;
    }
    for (int j = 0; j <= lb; j++) {
        row[j] = j;
    }
    for (int i = 1; i <= la; i++) {
        int prev = row[0];
        row[0] = i;
        for (int j = 1; j <= lb; j++) {
            int cur = row[j];
            int sub = prev + (tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]));
            int best = row[j] + 1 < row[j - 1] + 1 ? row[j] + 1 : row[j - 1] + 1;
            row[j] = sub < best ? sub : best;
            prev = cur;
        }
    }
    return row[lb];
}

struct nearest {
    const char *key, *dot;
    int best;
    char name[128];
};

static int nearest_fn(const struct keyref *ref, const char *name, void *user)
{
    (void)ref;
    struct nearest *s = user;
    int d = cl_levenshtein(s->key, name);
    /* also compare the part after the last dot (right name, wrong group) */
    const char *kd = strrchr(name, '.');
    if (s->dot && kd && strcmp(s->dot, kd) == 0) {
        d = d < 2 ? d : 2;
    }
    if (d < s->best) {
        s->best = d;
        snprintf(s->name, sizeof s->name, "%s", name);
    }
    return 0;
}

/* The known key nearest to an unknown one, if near enough to be a typo; else NULL. */
static const char *suggest(const struct cl_system *sys, const char *key, char *buf, size_t len)
{
    struct nearest s = {key, strrchr(key, '.'), 1000, ""};
    walk_keys(sys, nearest_fn, &s);
    int limit = (int)strlen(key) / 3 + 1;
    if (s.name[0] && s.best <= (limit > 3 ? 3 : limit)) {
        snprintf(buf, len, "%s", s.name);
        return buf;
    }
    return NULL;
}

int cl_scene_parse_bool(const char *v, int *out)
{
    static const char *yes[] = {"on", "true", "yes", "1"}, *no[] = {"off", "false", "no", "0"};
    for (int i = 0; i < 4; i++) {
        if (strcmp(v, yes[i]) == 0) {
            *out = 1;
            return 0;
        }
        if (strcmp(v, no[i]) == 0) {
            *out = 0;
            return 0;
        }
    }
    return -1;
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
static const char *clip(const char *v, char buf[64])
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
static int set_value(struct cl_scene *sc, const struct keyref *ref, const char *v, char *what,
                     size_t wl)
{
    char why[256], nb[32], cb[64];
    double x;
    if (ref->k) {
        const struct cl_key *k = ref->k;
        char *field = (char *)sc + k->offset;
        switch (k->type) {
        case CL_T_DOUBLE:
            if (cl_expr_eval(v, &x, why, sizeof why) != 0) {
                snprintf(what, wl, "'%s': %s (expected a number or constant expression)", clip(v, cb), why);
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
                snprintf(what, wl, "'%s': %s (expected an integer)", clip(v, cb), why);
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
            if (cl_scene_parse_bool(v, (int *)field) != 0) {
                snprintf(what, wl, "'%s' is not a switch (expected on or off)", clip(v, cb));
                return -1;
            }
            return 0;
        case CL_T_STRING: {
            size_t cap = k->size;
            if (parse_string(v, field, cap) != 0) {
                snprintf(what, wl, "'%s' is not a valid string (expected text, optionally in "
                                   "double quotes, shorter than %zu characters)", clip(v, cb), cap);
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
            snprintf(what, wl, "'%s' is not a known choice (expected one of %s)", clip(v, cb), k->choices);
            return -1;
        }
        }
        return -1;
    }
    const struct cl_syskey *sk = &ref->s;
    if (sk->kind == CL_SK_EFFECT) {
        if (cl_scene_parse_bool(v, &sc->effect_on[sk->i]) != 0) {
            snprintf(what, wl, "'%s' is not a switch (expected on or off)", clip(v, cb));
            return -1;
        }
        return 0;
    }
    if (cl_expr_eval(v, &x, why, sizeof why) != 0) {
        snprintf(what, wl, "'%s': %s (expected a number or constant expression)", clip(v, cb), why);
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

static int find_entry(const struct cl_scene_entry *ent, int n, const char *key)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(ent[i].key, key) == 0) {
            return i;
        }
    }
    return -1;
}

static enum cl_status check_text(const char *path, const char *buf, size_t n, struct cl_error *e);

#define SCENE_READ_WAIT 10 /* s, how long a pipe may stay silent */

/* Read the file into sc->text with the checks inih cannot do: a directory, binary data,
 * overlong lines (inih r55 would cut them silently). A pipe (`chaoslab run <(cat S)`, a FIFO) is
 * read as it comes; opened without blocking and polled, so a FIFO nobody writes cannot hang the
 * command: it is given up after SCENE_READ_WAIT s of silence. Devices and sockets are refused. */
static enum cl_status read_text(struct cl_scene *sc, const char *path, struct cl_error *e)
{
    int flags = O_RDONLY | O_NOCTTY | O_CLOEXEC;
    flags |= O_NONBLOCK; /* a FIFO without a writer: open returns at once, and poll waits */
    int fd = open(path, flags);
    struct stat stt;
    if (fd < 0 || fstat(fd, &stt) != 0) {
        int err = errno;
        if (fd >= 0) {
            close(fd);
        }
        if (err == EISDIR) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: is a directory (expected a scene file)", path);
        }
        return cl_error_set(e, CL_ERR_SCENE, "%s: cannot read the scene: %s", path, strerror(err));
    }
    if (S_ISDIR(stt.st_mode)) {
        close(fd);
        return cl_error_set(e, CL_ERR_SCENE, "%s: is a directory (expected a scene file)", path);
    }
    if (!S_ISREG(stt.st_mode) && !S_ISFIFO(stt.st_mode)) {
        close(fd);
        return cl_error_set(e, CL_ERR_SCENE, "%s: is a %s, not a regular file or a pipe (expected a scene file)", path,
                            S_ISCHR(stt.st_mode) ? "character device" : S_ISBLK(stt.st_mode) ? "block device"
                            : S_ISSOCK(stt.st_mode) ? "socket" : "special file");
    }
    size_t cap = 1 << 20, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        close(fd);
        return cl_error_set(e, CL_ERR_NOMEM, "%s: out of memory", path);
    }
    int err = 0, silent = 0;
    while (n <= cap) {
        struct pollfd pf = {fd, POLLIN, 0};
        int pr = poll(&pf, 1, SCENE_READ_WAIT * 1000);
        if (pr == 0) {
            silent = 1;
            break;
        }
        if (pr < 0 && errno != EINTR) {
            err = errno;
            break;
        }
        ssize_t k = pr < 0 ? -1 : read(fd, buf + n, cap + 1 - n);
        if (k > 0) {
            n += (size_t)k;
        } else if (k == 0) {
            break; /* the end, or the writer closed the pipe */
        } else if (pr >= 0 && errno != EAGAIN && errno != EINTR) {
            err = errno;
            break;
        }
    }
    close(fd);
    if (silent) {
        free(buf);
        return cl_error_set(e, CL_ERR_SCENE, "%s: nothing %sto read from the %s after %d s (expected a scene file; "
                            "a FIFO needs a writer)", path, n ? "more " : "", S_ISFIFO(stt.st_mode) ? "pipe" : "file",
                            SCENE_READ_WAIT);
    }
    if (err) {
        free(buf);
        return cl_error_set(e, CL_ERR_SCENE, "%s: cannot read the scene: %s", path, strerror(err));
    }
    if (n > cap) {
        free(buf);
        return cl_error_set(e, CL_ERR_SCENE, "%s: scene larger than 1 MiB (expected a small text file)", path);
    }
    buf[n] = '\0';
    enum cl_status st = check_text(path, buf, n, e);
    if (st != CL_OK) {
        free(buf);
        return st;
    }
    sc->text = buf;
    return CL_OK;
}

/* What inih cannot check itself: binary data, overlong lines (inih r55 cuts them silently). */
static enum cl_status check_text(const char *path, const char *buf, size_t n, struct cl_error *e)
{
    int line = 1;
    size_t col = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)buf[i];
        if (c == '\n') {
            line++;
            col = 0;
            continue;
        }
        if (c == 0 || (c < 32 && c != '\t' && c != '\r')) {
            return cl_error_set(e, CL_ERR_SCENE,
                                "%s:%d: binary data (control character 0x%02x) (expected a text scene file)",
                                path, line, c);
        }
        if (++col > 196) {
            return cl_error_set(e, CL_ERR_SCENE,
                                "%s:%d: line longer than 196 characters (expected shorter lines)", path, line);
        }
    }
    return CL_OK;
}

static void default_out_file(struct cl_scene *sc)
{
    const char *base = strrchr(sc->path, '/');
    base = base ? base + 1 : sc->path;
    char name[CL_PATH_MAX];
    snprintf(name, sizeof name, "%s", base);
    char *dot = strrchr(name, '.');
    if (dot && dot != name) {
        *dot = '\0';
    }
    snprintf(sc->out_file, sizeof sc->out_file, "%.4000s.h5", name);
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
    append_config(sc, d->n, k->name, val, k->unit);
    return 0;
}

static void build_config(struct cl_scene *sc)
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
        full_name(k, key, sizeof key);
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
static int numeric_ref(const struct keyref *ref)
{
    return ref->k ? ref->k->offset == OFFSET(rtol) || ref->k->offset == OFFSET(atol)
                  : ref->s.kind != CL_SK_EFFECT;
}

/* ---- relations between keys: one small check per key, in the order they are tried ---- */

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

/* Parse a surface with its direction (up|down|both) into S; *has = 1 when one is given. */
static int resolve_surface(const struct cl_scene *sc, const char *text, const char *dir, struct cl_surface *S,
                           int *has, char *what, size_t wl)
{
    static const char *dirs[] = {"down", "both", "up"};
    if (!text[0]) {
        return 0;
    }
    S->direction = 0;
    for (int d = 0; d < 3; d++) {
        if (strcmp(dir, dirs[d]) == 0) {
            S->direction = d - 1;
        }
    }
    if (cl_surface_parse(sc->sys, text, S, what, wl) != 0) {
        return -1;
    }
    *has = 1;
    return 0;
}

static int check_section(struct cl_scene *sc, char *what, size_t wl)
{
    return resolve_surface(sc, sc->sect_text, sc->sect_dir, &sc->section, &sc->has_section, what, wl);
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
        snprintf(what, wl, "'%s': %s (expected a constant expression of numbers and parameters)", clip(text, cb), why);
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
    if (!sc->strobe_period_text[0]) {
        return 0;
    }
    if (sc->sect_text[0]) {
        snprintf(what, wl, "given together with section.surface (expected one kind of section: a surface, or a period)");
        return -1;
    }
    if (eval_params(sc, sc->strobe_period_text, &T, what, wl) != 0) {
        return -1;
    }
    if (!(T > 0)) {
        char nb[32];
        snprintf(what, wl, "'%s' = %s (expected a period > 0)", sc->strobe_period_text, cl_expr_format(T, nb, sizeof nb));
        return -1;
    }
    if ((sc->t_end - sc->t_start) / T > 1e9) {
        snprintf(what, wl, "'%s' = %g gives %.3g records (expected at most 1e9: a longer period)",
                 sc->strobe_period_text, T, (sc->t_end - sc->t_start) / T);
        return -1;
    }
    sc->strobe_period = T;
    sc->has_strobe = 1;
    return 0;
}

/* section.phase: the first record's offset from time.start, in [0, period). */
static int strobe_phase(struct cl_scene *sc, char *what, size_t wl)
{
    double ph;
    if (!sc->has_strobe) {
        if (strcmp(sc->strobe_phase_text, "0") != 0) {
            snprintf(what, wl, "given without section.period (expected a period too, e.g. section.period = 2*pi/drive_omega)");
            return -1;
        }
        return 0;
    }
    if (eval_params(sc, sc->strobe_phase_text, &ph, what, wl) != 0) {
        return -1;
    }
    if (!(ph >= 0 && ph < sc->strobe_period)) {
        char nb[32], nb2[32];
        snprintf(what, wl, "'%s' = %s (expected a phase in [0, period) = [0, %s))", sc->strobe_phase_text,
                 cl_expr_format(ph, nb, sizeof nb), cl_expr_format(sc->strobe_period, nb2, sizeof nb2));
        return -1;
    }
    sc->strobe_phase = ph;
    return 0;
}

/* Both, for one member; *key names the key that failed. */
static int resolve_strobe(struct cl_scene *sc, const char **key, char *what, size_t wl)
{
    *key = "section.period";
    if (strobe_period(sc, what, wl) != 0) {
        return -1;
    }
    *key = "section.phase";
    return strobe_phase(sc, what, wl);
}

/* With a sweep: the period and phase of every member, before any work. */
static int check_strobe_members(struct cl_scene *sc, char *what, size_t wl)
{
    for (int i = 0; sc->has_strobe && i < sc->sweep_n; i++) {
        static struct cl_scene m; /* large; scenes are checked one at a time */
        struct cl_error e = {CL_OK, ""};
        if (cl_scene_member(sc, i, &m, &e) != CL_OK) {
            snprintf(what, wl, "%s", e.msg);
            return -1;
        }
    }
    return 0;
}

static int check_bifurcation(struct cl_scene *sc, char *what, size_t wl)
{
    return resolve_surface(sc, sc->bif_text, sc->bif_dir, &sc->bif, &sc->has_bif, what, wl);
}

/* bifurcation.record: state names (or the time) into sc->bif_record. */
static int check_bif_record(struct cl_scene *sc, char *what, size_t wl)
{
    const struct cl_system *sys = sc->sys;
    sc->bif_nrecord = 0;
    if (!sc->has_bif) {
        if (sc->bif_record_text[0]) {
            snprintf(what, wl, "given without bifurcation.surface (expected a bifurcation surface too)");
            return -1;
        }
        return 0;
    }
    char parts[CL_MAX_DIM + 2][128];
    int m = sc->bif_record_text[0] ? cl_sweep_split(sc->bif_record_text, parts, CL_MAX_DIM + 1) : 0;
    if (m < 0) {
        snprintf(what, wl, "'%s' (expected state names separated by commas)", sc->bif_record_text);
        return -1;
    }
    for (int i = 0; i < m; i++) {
        char *b = parts[i];
        trim(b);
        int found = strcmp(b, sys->time_name) == 0 ? sys->dim : -1; /* the time: index dim */
        for (int j = 0; j < sys->dim; j++) {
            if (strcmp(b, sys->state_names[j]) == 0) {
                found = j;
            }
        }
        if (found < 0) {
            snprintf(what, wl, "'%.100s' is not a state of %s (expected some of %s, ...)", b, sys->name,
                     sys->state_names[0]);
            return -1;
        }
        sc->bif_record[sc->bif_nrecord++] = found;
    }
    if (m == 0) {
        for (int j = 0; j < sys->dim; j++) {
            sc->bif_record[sc->bif_nrecord++] = j;
        }
    }
    return 0;
}

static int check_sensitivity(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->sens_threshold > 0 && sc->sweep_n < 2) {
        snprintf(what, wl, "needs a sweep of at least two initial states to compare (expected e.g. initial.gamma = [1, 1.0001])");
        return -1;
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
    if (sc->prec_repeats > 64) {
        snprintf(what, wl, "%ld is too large (expected 1 .. 64)", sc->prec_repeats);
        return -1;
    }
    return 0;
}

static int check_lyap_blocks(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->lyap_blocks > 1000) {
        snprintf(what, wl, "%ld is too large (expected 2 .. 1000)", sc->lyap_blocks);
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

/* lyapunov.tau, first: the number of re-orthonormalisations stays countable. */
static int check_lyap_count(struct cl_scene *sc, char *what, size_t wl)
{
    double nren = (sc->t_end - sc->t_start) / sc->lyap_tau;
    if (sc->lyap_k > 0 && nren > 1e9) {
        snprintf(what, wl, "%g gives %.3g re-orthonormalisations (expected at most 1e9: a larger tau)", sc->lyap_tau, nren);
        return -1;
    }
    return 0;
}

static int check_lyap_exponents(struct cl_scene *sc, char *what, size_t wl)
{
    const struct cl_system *sys = sc->sys;
    int twin = strcmp(sc->lyap_method, "two_trajectory") == 0;
    if (sc->lyap_k <= 0) {
        return 0;
    }
    if (sc->lyap_k > sys->dim) {
        snprintf(what, wl, "%ld exceeds the state dimension (expected 1 .. %d)", sc->lyap_k, sys->dim);
        return -1;
    }
    if (twin && sc->lyap_k != 1) {
        snprintf(what, wl, "two_trajectory gives only the maximal exponent (expected lyapunov.exponents = 1)");
        return -1;
    }
    if (!twin && !sys->jac) {
        snprintf(what, wl, "system %s has no Jacobian for the tangent method (expected lyapunov.method = two_trajectory)",
                 sys->name);
        return -1;
    }
    return 0;
}

/* chaos.indicators: the list into a mask, and what the indicators need (a Jacobian, tangent
 * columns left beside lyapunov.exponents, two vectors for SALI and GALI). */
static int check_chaos(struct cl_scene *sc, char *what, size_t wl)
{
    static const struct {
        const char *name;
        int bit;
    } names[] = {{"megno", CL_CHAOS_MEGNO}, {"fli", CL_CHAOS_FLI}, {"sali", CL_CHAOS_SALI}, {"gali", CL_CHAOS_GALI}};
    const struct cl_system *sys = sc->sys;
    char parts[8][128];
    int m = sc->chaos_text[0] ? cl_sweep_split(sc->chaos_text, parts, 8) : 0;
    sc->chaos_mask = 0;
    if (m < 0) {
        snprintf(what, wl, "'%s' (expected some of megno, fli, sali, gali separated by commas)", sc->chaos_text);
        return -1;
    }
    for (int i = 0; i < m; i++) {
        trim(parts[i]);
        int bit = 0;
        for (size_t j = 0; j < sizeof names / sizeof names[0]; j++) {
            bit = strcmp(parts[i], names[j].name) == 0 ? names[j].bit : bit;
        }
        if (!bit) {
            snprintf(what, wl, "'%.100s' is not a chaos indicator (expected some of megno, fli, sali, gali; the "
                     "Lyapunov exponents are lyapunov.exponents)", parts[i]);
            return -1;
        }
        sc->chaos_mask |= bit;
    }
    if (!sc->chaos_mask) {
        return 0;
    }
    if (!sys->jac) {
        snprintf(what, wl, "system %s has no Jacobian, and the indicators need the tangent system V' = J V "
                 "(expected a system with a Jacobian, or chaos.indicators = \"\")", sys->name);
        return -1;
    }
    long lk = strcmp(sc->lyap_method, "two_trajectory") == 0 ? 0 : sc->lyap_k;
    if (sc->lyap_k > 0 && lk == 0) {
        snprintf(what, wl, "cannot be combined with lyapunov.method = two_trajectory, whose second trajectory takes "
                 "the place of the tangent vectors (expected lyapunov.method = tangent)");
        return -1;
    }
    if ((sc->chaos_mask & (CL_CHAOS_SALI | CL_CHAOS_GALI)) && sc->chaos_k < 2) {
        snprintf(what, wl, "SALI and GALI need chaos.vectors >= 2 (it is %ld)", sc->chaos_k);
        return -1;
    }
    if (sc->chaos_k + lk > sys->dim) {
        snprintf(what, wl, "chaos.vectors = %ld%s exceeds the state dimension %d (expected at most %ld)", sc->chaos_k,
                 lk ? " with the lyapunov.exponents tangent vectors" : "", sys->dim, sys->dim - lk);
        return -1;
    }
    double span = sc->t_end - sc->t_start;
    if (span / sc->chaos_tau > 1e9 || sc->chaos_tau > span / 4) {
        snprintf(what, wl, "chaos.tau = %g gives %.3g rescalings (expected 4 .. 1e9: megno_lambda fits the second half "
                 "of the run)", sc->chaos_tau, span / sc->chaos_tau);
        return -1;
    }
    if ((sc->chaos_mask & CL_CHAOS_MEGNO) && cl_method_can(sc->meth, CL_CAP_SYMPLECTIC)) {
        snprintf(what, wl, "megno cannot be integrated by the symplectic method %s: its quadratures' rates depend on "
                 "positions and velocities together (expected an explicit method, or fli, sali, gali only)",
                 sc->meth->name);
        return -1;
    }
    return 0;
}

/* lyapunov.tau, then: at least one interval fits in the counted time. */
static int check_lyap_tau(struct cl_scene *sc, char *what, size_t wl)
{
    if (sc->lyap_k > 0 && sc->lyap_tau > sc->t_end - sc->t_start - sc->transient) {
        snprintf(what, wl, "%g is longer than the counted time %g (expected tau <= time.end - time.start - time.transient)",
                 sc->lyap_tau, sc->t_end - sc->t_start - sc->transient);
        return -1;
    }
    return 0;
}

/* output.trajectory: resolved from auto; the scene must ask for something. */
static int check_trajectory(struct cl_scene *sc, char *what, size_t wl)
{
    int sections = sc->has_section || sc->has_strobe || sc->has_bif;
    sc->out_trajectory = strcmp(sc->traj_mode, "on") == 0 ||
                         (strcmp(sc->traj_mode, "auto") == 0 && !sections && sc->lyap_k == 0 && !sc->chaos_mask);
    if (!sc->out_trajectory && !sections && sc->sens_threshold <= 0 && sc->lyap_k == 0 && !sc->chaos_mask) {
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
    if (strcmp(sc->work_mode, "auto") == 0) {
        /* SPRK: off, W's rate depends on t and the velocities together (not separable) */
        sc->out_work = !sc->conservative && sys->energy && sc->lyap_k == 0 && !sc->chaos_mask && !sprk;
        return 0;
    }
    sc->out_work = strcmp(sc->work_mode, "on") == 0;
    if (sc->out_work && sc->conservative) {
        snprintf(what, wl, "no non-conservative effect is on, so W = 0 (expected effects.damping or effects.drive = on)");
        return -1;
    }
    if (sc->out_work && sprk) {
        snprintf(what, wl, "the work W cannot be integrated by the symplectic method %s: its rate depends on t and the "
                 "velocities together, which does not split into positions and velocities (expected output.work = off "
                 "or auto with SPRK)", sc->meth->name);
        return -1;
    }
    if (sc->out_work && (sc->lyap_k > 0 || sc->chaos_mask)) {
        snprintf(what, wl, "the work W cannot be integrated together with a %s analysis (expected output.work = off)",
                 sc->lyap_k > 0 ? "Lyapunov" : "chaos-indicator");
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
    cl_scene_model(sc, &m);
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
    int tangent = sc->lyap_k > 0 || sc->chaos_mask;
    const char *an = sc->lyap_k > 0 ? "lyapunov.exponents" : sc->chaos_mask ? "chaos.indicators" :
                     sc->has_section ? "section.surface" :
                     sc->has_strobe ? "section.period" : sc->has_bif ? "bifurcation.surface" : NULL;
    if (an) {
        snprintf(what, wl, "%s cannot be combined with relaxation: %s (expected integrator.relaxation = off)", an,
                 tangent ? "relaxation scales the whole step, tangent vectors included, so they would no "
                                  "longer solve the tangent system"
                                : "its points come from stops or re-integrations without relaxation, which would not keep "
                                  "the energy");
        return -1;
    }
    return 0;
}

/* verify.method: the reference of a verification, resolved from auto, and its tolerances, 100x
 * tighter than the run's (fixed steps: 1e-13), never below 1e-14 (towards round-off the reference
 * stops improving). auto: the most accurate method that is not the run's own, vern98 (Verner 9(8),
 * ARKODE; on the thesis orbit gamma(0) = 1.4 at 1e-12 it is 6e-10 from a 1e-14 run, GSL's rk8pd
 * 6e-9); for a vern98 run GSL's rk8pd (another library), or dop853 when the scene has crossings
 * (GSL finds them by step-end sign changes and misses pairs inside a step). */
static int check_verify(struct cl_scene *sc, char *what, size_t wl)
{
    if (!sc->verify) {
        sc->verify_meth = NULL;
        return 0;
    }
    int crossings = sc->has_section || sc->has_bif;
    const char *name = strcmp(sc->verify_method, "auto") != 0 ? sc->verify_method
                       : strcmp(sc->meth->name, "vern98") != 0 ? "vern98"
                       : crossings ? "dop853" : "gsl_rk8pd";
    const struct cl_method *vm = cl_registry_method(name);
    if (!vm) {
        snprintf(what, wl, "unknown method '%s' (expected auto or one of %s)", sc->verify_method,
                 cl_registry_method_list());
        return -1;
    }
    if (vm == sc->meth) {
        snprintf(what, wl, "%s is integrator.method: the reference must be integrated independently (expected auto "
                 "or another method)", vm->name);
        return -1;
    }
    if (!cl_method_can(vm, CL_CAP_ADAPTIVE) || cl_method_can(vm, CL_CAP_SYMPLECTIC)) {
        snprintf(what, wl, "%s has no error control, and the reference is integrated to a tolerance (expected an "
                 "adaptive method)", vm->name);
        return -1;
    }
    if (crossings && !cl_method_can(vm, CL_CAP_CROSSINGS)) {
        snprintf(what, wl, "%s cannot find crossings, which the scene's section or bifurcation needs (expected "
                 "auto or a method that finds crossings)", vm->name);
        return -1;
    }
    sc->verify_meth = vm;
    char t[32];
    /* to three digits: 1e-10 / 100 is 9.9999999999999998e-13 in binary, the intent is 1e-12 */
    snprintf(t, sizeof t, "%.3g", sc->dt > 0.0 ? 1e-13 : fmax(sc->rtol / 100.0, 1e-14));
    sc->verify_rtol = strtod(t, NULL);
    snprintf(t, sizeof t, "%.3g", sc->dt > 0.0 ? 1e-13 : fmax(sc->atol / 100.0, 1e-14));
    sc->verify_atol = strtod(t, NULL);
    return 0;
}

/* Each check resolves or checks one key (named in its error) after all keys are read; the
 * first failure wins, so the order is part of the messages. */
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

static const struct {
    const char *key;
    int (*check)(struct cl_scene *sc, char *what, size_t wl);
} relations[] = {
    {"time.transient", check_transient},
    {"section.surface", check_section},
    {"section.period", strobe_period},
    {"section.phase", strobe_phase},
    {"section.period", check_strobe_members},
    {"bifurcation.surface", check_bifurcation},
    {"bifurcation.record", check_bif_record},
    {"sensitivity.threshold", check_sensitivity},
    {"integrator.max_order", check_max_order},
    {"precision.repeats", check_prec_repeats},
    {"lyapunov.blocks", check_lyap_blocks},
    {"time.samples", check_samples},
    {"lyapunov.tau", check_lyap_count},
    {"lyapunov.exponents", check_lyap_exponents},
    {"lyapunov.tau", check_lyap_tau},
    {"chaos.indicators", check_chaos},
    {"output.trajectory", check_trajectory},
    {"output.work", check_work},
    {"integrator.method", check_separable},
    {"integrator.relaxation", check_relaxation},
    {"verify.method", check_verify},
    {"integrator.stability", check_stability},
};

/* Run the checks; on failure *key names the key and what[] says what is wrong. */
static int resolve_analyses(struct cl_scene *sc, const char **key, char *what, size_t wl)
{
    for (size_t i = 0; i < sizeof relations / sizeof relations[0]; i++) {
        if (relations[i].check(sc, what, wl) != 0) {
            *key = relations[i].key;
            return -1;
        }
    }
    return 0;
}

static enum cl_status scene_parse(struct cl_scene *sc, const char *path, const char *const *sets, int nsets,
                                  struct cl_error *e);

enum cl_status cl_scene_load(struct cl_scene *sc, const char *path, const char *const *sets,
                             int nsets, struct cl_error *e)
{
    memset(sc, 0, sizeof *sc);
    enum cl_status st = read_text(sc, path, e);
    return st != CL_OK ? st : scene_parse(sc, path, sets, nsets, e);
}

enum cl_status cl_scene_load_text(struct cl_scene *sc, const char *name, const char *text, size_t len,
                                  const char *const *sets, int nsets, struct cl_error *e)
{
    memset(sc, 0, sizeof *sc);
    if (len > (1u << 20)) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: scene larger than 1 MiB (expected a small text file)", name);
    }
    enum cl_status st = check_text(name, text, len, e);
    if (st != CL_OK) {
        return st;
    }
    if (!(sc->text = malloc(len + 1))) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    memcpy(sc->text, text, len);
    sc->text[len] = '\0';
    return scene_parse(sc, name, sets, nsets, e);
}

/* Pass 1: every (key, value, line) of the file, then the --set overrides, into r. */
static enum cl_status collect_entries(struct reader *r, const char *path, const char *const *sets, int nsets,
                                      struct cl_error *e)
{
    ini_inline_comment_prefixes = ";#";
    ini_allow_multiline = true; /* an indented line continues the value above it */
    r->pos = r->sc->text;
    int rc = ini_parse_stream(stream_reader, r, collect_handler, r);
    if (r->msg[0]) {
        return cl_error_set(e, CL_ERR_SCENE, "%s", r->msg);
    }
    if (rc > 0) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "%s:%d: syntax error (expected 'key = value', '[group]' or a comment)", path, rc);
    }
    if (rc < 0) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: cannot parse the scene (inih error %d)", path, rc);
    }
    for (int i = 0; i < nsets; i++) {
        const char *eq = strchr(sets[i], '=');
        char key[160];
        if (!eq || eq == sets[i] || (size_t)(eq - sets[i]) >= sizeof key) {
            return cl_error_set(e, CL_ERR_USAGE, "--set %s: expected GROUP.KEY=VALUE", sets[i]);
        }
        memcpy(key, sets[i], (size_t)(eq - sets[i]));
        key[eq - sets[i]] = '\0';
        trim(key);
        if (!add_entry(r, key, eq + 1, 0)) {
            return cl_error_set(e, CL_ERR_USAGE, "%s", r->msg);
        }
    }
    return CL_OK;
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
static enum cl_status make_system(struct cl_scene *sc, struct reader *r, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32], what[768];
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        if (!k->def) {
            continue;
        }
        struct keyref ref = {.k = k};
        if (set_value(sc, &ref, k->def, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "internal: bad default for %s: %s", k->name, what);
        }
    }
    int si = find_entry(r->ent, r->n, "system");
    if (si >= 0) {
        struct keyref ref = {.k = &cl_scene_keys[0]};
        if (set_value(sc, &ref, r->ent[si].value, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: system: %s", where(sc, r->ent[si].line, wb, sizeof wb), what);
        }
    }
    if (!(sc->sys_factory = cl_registry_factory(sc->system))) {
        char list[512];
        size_t n = 0;
        for (int i = 0; cl_system_factories[i]; i++) {
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "", cl_system_factories[i]->name);
        }
        return cl_error_set(e, CL_ERR_SCENE, "%s: system: unknown system '%s' (expected one of %s)",
                            where(sc, si >= 0 ? r->ent[si].line : -1, wb, sizeof wb), sc->system, list);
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
        if (set_value(sc, ref, num, what, wl) != 0) {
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
    set_value(sc, ref, num, what, wl);
    sc->sweep_n = (int)total;
    return 0;
}

/* Pass 2: every entry not taken by the system's factory against the keys of this system. */
static enum cl_status apply_entries(struct cl_scene *sc, struct reader *r, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32], what[768];
    const struct cl_system *sys = sc->sys;
    for (int i = 0; i < r->n; i++) {
        struct cl_scene_entry *en = &r->ent[i];
        struct keyref ref;
        if (en->used && strcmp(en->key, "system") != 0) {
            continue; /* read by the factory */
        }
        if (!find_key(sys, en->key, &ref)) {
            char near[128], hint[160] = "";
            const char *s = suggest(sys, en->key, near, sizeof near);
            if (s) {
                snprintf(hint, sizeof hint, "; did you mean '%s'?", s);
            }
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: unknown key for system %s%s (see `chaoslab run --help`)",
                                where(sc, en->line, wb, sizeof wb), en->key, sys->name, hint);
        }
        if (cl_sweep_is(en->value) && !numeric_ref(&ref)) {
            return cl_error_set(e, CL_ERR_SCENE,
                                "%s: %s: cannot be swept (expected a single value; sweeps take initial.*, parameters.*, "
                                "effect parameters, integrator.rtol or integrator.atol)",
                                where(sc, en->line, wb, sizeof wb), en->key);
        }
        if (cl_sweep_is(en->value)) {
            if (apply_sweep(sc, &ref, en, what, sizeof what) != 0) {
                return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", where(sc, en->line, wb, sizeof wb), en->key, what);
            }
        } else if (set_value(sc, &ref, en->value, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", where(sc, en->line, wb, sizeof wb), en->key, what);
        }
        en->used = 1;
    }
    return CL_OK;
}

/* Required keys and relations between keys (after every key is read). */
/* integrator.controller: auto becomes CL_CTRL_DEFAULT for ERK methods with adaptive steps and
 * "default" (the engine's own step control) elsewhere (so the resolved configuration says which ran); a controller named for fixed steps or for
 * a CVODE or GSL method, which control their steps themselves, is refused; integrator.soderlind is
 * read into its five numbers. */
static enum cl_status resolve_controller(struct cl_scene *sc, const struct reader *r, struct cl_error *e)
{
    char wb[700];
    int ic = find_entry(r->ent, r->n, "integrator.controller"), is = find_entry(r->ent, r->n, "integrator.soderlind");
    int erk = cl_method_can(sc->meth, CL_CAP_CONTROLLER), fixed = sc->dt > 0.0;
    if (strcmp(sc->controller, "auto") == 0 || strcmp(sc->controller, "default") == 0) {
        int dflt = strcmp(sc->controller, "default") == 0;
        sc->ctrl = erk && !fixed && !dflt ? CL_CTRL_DEFAULT : CL_CTRL_NONE;
        snprintf(sc->controller, sizeof sc->controller, "%s", cl_controller_name(sc->ctrl));
    } else if (!erk) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "%s: integrator.controller: method %s runs on %s, which controls its steps itself; "
                            "step controllers are for ARKODE ERK methods (expected integrator.controller = auto or default)",
                            where(sc, ic >= 0 ? r->ent[ic].line : -1, wb, sizeof wb), sc->meth->name,
                            cl_method_engine_name(sc->meth));
    } else if (fixed) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "%s: integrator.controller: fixed steps (integrator.dt) have no step control "
                            "(expected integrator.controller = auto or default, or integrator.dt = 0)",
                            where(sc, ic >= 0 ? r->ent[ic].line : -1, wb, sizeof wb));
    } else {
        sc->ctrl = cl_controller_find(sc->controller);
    }
    if (cl_parse_soderlind(sc->soderlind_text, sc->soderlind) != 0) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: integrator.soderlind: '%s' is not five numbers (expected \"k1, k2, k3, k4, k5\")",
                            where(sc, is >= 0 ? r->ent[is].line : -1, wb, sizeof wb), sc->soderlind_text);
    }
    if (is >= 0 && sc->ctrl != CL_CTRL_SODERLIND) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: integrator.soderlind: set, but the controller is %s "
                            "(expected integrator.controller = soderlind)",
                            where(sc, r->ent[is].line, wb, sizeof wb), sc->controller);
    }
    return CL_OK;
}

int cl_parse_soderlind(const char *text, double k[5])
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

static enum cl_status check_scene(struct cl_scene *sc, struct reader *rd, const char *path, struct cl_error *e)
{
    char wb[CL_PATH_MAX + 32], what[768];
    const struct cl_system *sys = sc->sys;
    const struct reader r = *rd; /* the method checks below read r.ent, r.n */
    enum cl_status st;
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        char key[128];
        full_name(k, key, sizeof key);
        if (!k->def && find_entry(r.ent, r.n, key) < 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: missing required key (expected %s [%s])",
                                path, key, k->doc, k->unit);
        }
    }
    int ie = find_entry(r.ent, r.n, "time.end");
    if (!isfinite(sc->t_end - sc->t_start)) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: time.end: time.end - time.start = %g - %g is not finite (expected a finite span)",
                            where(sc, r.ent[ie].line, wb, sizeof wb), sc->t_end, sc->t_start);
    }
    if (!(sc->t_end > sc->t_start)) {
        char n1[32], n2[32];
        return cl_error_set(e, CL_ERR_SCENE, "%s: time.end: %s is not after time.start = %s (expected time.end > time.start)",
                            where(sc, r.ent[ie].line, wb, sizeof wb), cl_expr_format(sc->t_end, n1, sizeof n1),
                            cl_expr_format(sc->t_start, n2, sizeof n2));
    }
    /* A span the arithmetic of t cannot resolve into steps: relative to t (a million rounding steps
     * of the larger end), or absolutely tiny (the integrators' step estimates square it: below
     * 1e-100 they underflow, and ARKODE fails at step 0). */
    double span = sc->t_end - sc->t_start, tmag = fmax(fabs(sc->t_start), fabs(sc->t_end));
    if (span < 1e6 * DBL_EPSILON * tmag || span < 1e-100) {
        char n1[32], n2[32];
        return cl_error_set(e, CL_ERR_SCENE, "%s: time.end: time.end - time.start = %s - %s = %g is below the "
                            "resolution of t (expected a span of at least %g)", where(sc, r.ent[ie].line, wb, sizeof wb),
                            cl_expr_format(sc->t_end, n1, sizeof n1), cl_expr_format(sc->t_start, n2, sizeof n2), span,
                            fmax(1e6 * DBL_EPSILON * tmag, 1e-100));
    }
    /* A built-in effect's parameter set while the effect is off is a mistake. A scene-defined
     * system declares its effect parameters by giving them (effects.PARAM = default), whether the
     * effect is on or off, as its own parameters. */
    for (int i = 0; sc->sys_factory->builtin && i < r.n; i++) {
        struct keyref ref;
        if (find_key(sys, r.ent[i].key, &ref) && !ref.k && ref.s.kind == CL_SK_EFFECT_PARAM &&
            !sc->effect_on[ref.s.i]) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s: parameter of an effect that is off (expected effects.%s = on)",
                                where(sc, r.ent[i].line, wb, sizeof wb), r.ent[i].key, sys->effects[ref.s.i].name);
        }
    }
    int im = find_entry(r.ent, r.n, "integrator.method");
    if (!(sc->meth = cl_registry_method(sc->method))) {
        st = cl_error_set(e, CL_ERR_SCENE, "%s: integrator.method: unknown method '%s' (expected one of %s)",
                          where(sc, im >= 0 ? r.ent[im].line : -1, wb, sizeof wb), sc->method,
                          cl_registry_method_list());
        goto fail;
    }
    if (sc->dt > 0.0 && !(sc->dt <= sc->t_end - sc->t_start)) {
        int id = find_entry(r.ent, r.n, "integrator.dt");
        char n1[32];
        st = cl_error_set(e, CL_ERR_SCENE, "%s: integrator.dt: %s is longer than the run (expected 0 < dt <= time.end - time.start)",
                          where(sc, r.ent[id].line, wb, sizeof wb), cl_expr_format(sc->dt, n1, sizeof n1));
        goto fail;
    }
    if (cl_method_can(sc->meth, CL_CAP_SYMPLECTIC) && sc->dt == 0.0) {
        st = cl_error_set(e, CL_ERR_SCENE, "%s: integrator.dt: method %s is symplectic: SPRK methods are fixed-step, "
                          "they have no error estimate to adapt the step with (expected integrator.dt > 0)",
                          where(sc, im >= 0 ? r.ent[im].line : -1, wb, sizeof wb), sc->meth->name);
        goto fail;
    }
    if (sc->compensated && !cl_method_can(sc->meth, CL_CAP_SYMPLECTIC)) {
        int ic = find_entry(r.ent, r.n, "integrator.compensated");
        st = cl_error_set(e, CL_ERR_SCENE, "%s: integrator.compensated: only SPRK (symplectic) methods have compensated "
                          "sums, not %s (expected integrator.compensated = off or an ARKODE_SPRK_* method)",
                          where(sc, ic >= 0 ? r.ent[ic].line : -1, wb, sizeof wb), sc->meth->name);
        goto fail;
    }
    if (!cl_method_can(sc->meth, CL_CAP_ADAPTIVE) && sc->dt == 0.0) {
        st = cl_error_set(e, CL_ERR_SCENE, "%s: integrator.dt: method %s is fixed-step only (no embedded error estimate) (expected integrator.dt > 0)",
                          where(sc, im >= 0 ? r.ent[im].line : -1, wb, sizeof wb), sc->meth->name);
        goto fail;
    }
    if (!cl_method_can(sc->meth, CL_CAP_FIXED_STEP) && sc->dt > 0.0) {
        int id = find_entry(r.ent, r.n, "integrator.dt");
        st = cl_error_set(e, CL_ERR_SCENE, "%s: integrator.dt: %s is adaptive only (expected no integrator.dt)",
                          where(sc, r.ent[id].line, wb, sizeof wb), sc->meth->name);
        goto fail;
    }
    if ((st = resolve_controller(sc, &r, e)) != CL_OK) {
        goto fail;
    }
    const char *key = "";
    if (resolve_analyses(sc, &key, what, sizeof what) != 0) {
        int ik = find_entry(r.ent, r.n, key);
        return cl_error_set(e, CL_ERR_SCENE, "%s: %s: %s", where(sc, ik >= 0 ? r.ent[ik].line : -1, wb, sizeof wb),
                            key, what);
    }
    return CL_OK;
fail:
    return st;
}

/* Allowed but likely a mistake: a sweep of one member, an angle far outside [-2 pi, 2 pi] (degrees
 * typed for radians). One line each in sc->warnings; they change nothing else. */
static void scene_warnings(struct cl_scene *sc)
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

/* Parse sc->text (owned by sc; freed on failure, with the system instance). */
static enum cl_status scene_parse(struct cl_scene *sc, const char *path, const char *const *sets, int nsets,
                                  struct cl_error *e)
{
    struct reader r;
    enum cl_status st;

    snprintf(sc->path, sizeof sc->path, "%s", path);
    memset(&r, 0, sizeof r);
    r.sc = sc;
    r.ent = calloc(MAX_ENTRIES, sizeof *r.ent);
    if (!r.ent) {
        free(sc->text);
        sc->text = NULL;
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if ((st = collect_entries(&r, path, sets, nsets, e)) != CL_OK || (st = make_system(sc, &r, e)) != CL_OK ||
        (st = apply_entries(sc, &r, e)) != CL_OK || (st = check_scene(sc, &r, path, e)) != CL_OK) {
        free(r.ent);
        cl_scene_free(sc);
        return st;
    }
    if (!sc->out_file[0]) {
        default_out_file(sc);
    }
    scene_warnings(sc);
    build_config(sc);
    free(r.ent);
    return CL_OK;
}

void cl_scene_free(struct cl_scene *sc)
{
    free(sc->text);
    sc->text = NULL;
    for (int k = 0; k < CL_SWEEP_KEYS_MAX; k++) {
        free(sc->sweep_vals[k]);
        sc->sweep_vals[k] = NULL;
    }
    if (sc->sys && sc->sys_factory) {
        sc->sys_factory->destroy((struct cl_system *)sc->sys); /* the scene owns its instance */
    }
    sc->sys = NULL;
    sc->sys_factory = NULL;
}

enum cl_status cl_scene_member(const struct cl_scene *sc, int i, struct cl_scene *out,
                               struct cl_error *e)
{
    struct keyref ref;
    char what[512], num[40], name[512];
    double v[CL_SWEEP_KEYS_MAX];
    memcpy(out, sc, sizeof *out);
    if (!sc->sweep_n) {
        return CL_OK;
    }
    cl_scene_member_values(sc, i, v);
    for (int k = 0; k < sc->sweep_nkeys; k++) {
        if (!find_key(sc->sys, sc->sweep_keys[k], &ref)) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: swept key %s not found", sc->path, sc->sweep_keys[k]);
        }
        snprintf(num, sizeof num, "%.17g", v[k]);
        if (set_value(out, &ref, num, what, sizeof what) != 0) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: %s member %d: %s", sc->path, sc->sweep_keys[k], i, what);
        }
    }
    const char *key;
    if (resolve_strobe(out, &key, what, sizeof what) != 0) {
        cl_scene_member_name(sc, i, name, sizeof name);
        return cl_error_set(e, CL_ERR_SCENE, "with sweep member %d (%s), %s %s", i, name, key, what);
    }
    return CL_OK;
}

void cl_scene_model(const struct cl_scene *sc, struct cl_model *m)
{
    const struct cl_system *sys = sc->sys;
    memset(m, 0, sizeof *m);
    m->sys = sys;
    memcpy(m->p, sc->param, sizeof m->p);
    for (int i = 0; sys->effects && sys->effects[i].name; i++) {
        if (sc->effect_on[i]) {
            m->active[m->n_active] = &sys->effects[i];
            memcpy(m->q[m->n_active], sc->effect_param[i], sizeof m->q[0]);
            m->n_active++;
        }
    }
    m->with_work = sc->out_work;
    m->neq = sys->dim + m->with_work;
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
    fprintf(f, "Scene keys (INI: [group] then key = value; --set group.key=value):\n");
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        full_name(k, key, sizeof key);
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
