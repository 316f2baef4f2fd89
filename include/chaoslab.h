/* chaoslab.h - the API of the command line (src/cli/) and of programs that embed chaoslab: status and
 * errors, the scene (load, members, keys), the descriptions of systems and methods that `list`, `show`
 * and --help print, runs and their results, the cost estimate, work-precision studies, the result
 * file's readers, drawing a result, versions and data folders. No SUNDIALS type and no engine or
 * analysis internals: each plug-in family has its own header beside its code (src/system/system.h,
 * src/engine/engine.h, src/analysis/analysis.h, src/sweep/sweep.h, src/output/output.h,
 * src/scene/scene.h, src/cli/cli.h; the core's src/run.h and src/expr.h).
 *
 * chaoslab turns a scene (an INI file: system, parameters, effects, initial state, integrator,
 * analyses) into an HDF5 file. Data flows one way: scene -> model -> run loop -> analyses ->
 * output file -> figures (docs/manual/layout.md names every file).
 * Conventions: functions return enum cl_status and fill a caller-owned struct cl_error. Units are
 * SI unless a field says otherwise. */
#ifndef CHAOSLAB_H
#define CHAOSLAB_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

/* ===== Status and errors ===== */

/* X(code, exit status, description): one list, expanded into the enum and cl_status_name(). */
#define CL_STATUS_LIST(X)                                                                          \
    X(CL_OK, 0, "success")                                                                         \
    X(CL_ERR_USAGE, 2, "bad usage")                                                                \
    X(CL_ERR_SCENE, 2, "bad scene")                                                                \
    X(CL_ERR_SOLVER, 1, "integrator failed")                                                       \
    X(CL_ERR_IO, 1, "I/O failed")                                                                  \
    X(CL_ERR_NOMEM, 1, "out of memory")                                                            \
    X(CL_ERR_INTERRUPTED, 1, "interrupted")

enum cl_status {
#define CL_X_ENUM(code, exit_status, text) code,
    CL_STATUS_LIST(CL_X_ENUM)
#undef CL_X_ENUM
};

struct cl_error {
    enum cl_status code; /* CL_OK until something fails */
    char msg[1024];      /* one line with context, without the program name */
};

const char *cl_status_name(enum cl_status s);
int cl_status_exit_code(enum cl_status s); /* 0 ok, 1 run failed, 2 bad usage or scene */
/* Fill e with code and a formatted message; returns code. */
enum cl_status cl_error_set(struct cl_error *e, enum cl_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Notes from deep inside a computation that cannot return to say it (a slow derivation or compilation, a
 * fallback taken): one line, without the program name, handed to the sink main sets; dropped without one. */
typedef void (*cl_note_fn)(const char *line);
void cl_note_set(cl_note_fn sink);
void cl_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* ===== Constant expressions (expr.c) ===== */

/* Evaluate a constant expression: numbers, pi, e, + - * / ^, parentheses, and the functions
 * sqrt sin cos tan exp log abs. Returns 0 and sets *out, or -1 with a reason in why[why_len]. */
int cl_expr_eval(const char *text, double *out, char *why, size_t why_len);
/* x in the fewest significant digits (15 to 17) that read back as x: 0.1, not 0.10000000000000001.
 * Returns buf (len >= 32). */
const char *cl_expr_format(double x, char *buf, size_t len);
/* The same with n named variables names[i] = values[i] (they shadow pi, e and the functions'
 * names); an unknown name's message lists them. */
/* ===== Systems and effects ===== */

#define CL_MAX_DIM 8            /* largest state dimension of any system */
#define CL_MAX_PARAMS 16        /* largest parameter count of any system */
#define CL_MAX_EFFECTS 4        /* largest effect count of any system */
#define CL_MAX_EFFECT_PARAMS 4  /* largest parameter count of any effect */
/* Largest integrated state: the state plus dim tangent vectors and the two MEGNO quadratures, or
 * plus the work W. */
#define CL_MAX_NEQ (CL_MAX_DIM * (CL_MAX_DIM + 1) + 2)

enum cl_bound {
    CL_ANY = 0,      /* any finite value */
    CL_POSITIVE,     /* > 0 */
    CL_NONNEGATIVE   /* >= 0 */
};

struct cl_param {
    const char *name;    /* scene key below parameters. (or effects.) */
    double def;          /* default value */
    const char *unit;    /* SI unit, "1" if dimensionless */
    enum cl_bound bound; /* admissible range */
    const char *doc;     /* one line */
};

/* An optional physical term of a system. It enters the right-hand side only when the scene
 * switches it on (effects.<name> = on); its parameters are the keys effects.<param name>.
 * Every callback gets the effect's own ctx (the field ctx below, not the system's) as its last
 * argument (read-only: shared by threads). */
struct cl_effect {
    const char *name;              /* switch key: effects.<name> */
    const char *doc;               /* one line */
    const struct cl_param *params; /* NULL-name-terminated */
    /* Add the effect's contribution to dydt (system dimension). p: system parameters,
     * q: the effect's own parameters. */
    void (*rhs)(double t, const double *y, double *dydt, const double *p, const double *q,
                const void *ctx);
    /* Potential energy of a conservative effect (added to the energy), or NULL. */
    double (*energy)(const double *y, const double *p, const double *q, const void *ctx);
    /* Power of a non-conservative effect (dW/dt), or NULL for a conservative one. */
    double (*power)(double t, const double *y, const double *p, const double *q, const void *ctx);
    /* Add the effect's contribution to the Jacobian (row-major dim x dim), or NULL if none. */
    void (*jac)(double t, const double *y, double *J, const double *p, const double *q,
                const void *ctx);
    /* Add the gradient of energy (dim entries, J per state unit) to g, or NULL (default; a
     * conservative effect needs it for relaxation). */
    void (*grad)(const double *y, double *g, const double *p, const double *q, const void *ctx);
    /* 1: the effect keeps a separable system separable (struct cl_system.separable): it adds to
     * the velocity rows only, terms of t and the positions alone (a conservative force, a
     * time-dependent torque). 0 (default): it breaks separability; the symplectic (SPRK) methods
     * refuse it. */
    int separable;
    /* When separable = 0: why, completing "effects.<name> ...", e.g. "makes the velocity equation
     * depend on the velocities" (NULL: "is not declared separable"). */
    const char *not_separable;
    const void *ctx;               /* the effect's data, handed to every callback above; owned
                                      by the system instance (default NULL: built-ins) */
};

/* A system INSTANCE: made by its factory (struct cl_system_factory) from a scene, read-only
 * after creation and shared by every thread of a run. Every callback receives ctx, the
 * instance's own data (for a system built from scene text: its compiled equations; built-ins:
 * NULL), as its last argument and must not modify it. */
struct cl_system {
    const char *name;                    /* scene key system = <name> */
    const char *doc;                     /* one line, with the thesis reference */
    int dim;                             /* state dimension, <= CL_MAX_DIM */
    const char *const *state_names;      /* dim names: scene keys initial.<name>, column names */
    const char *const *state_units;      /* dim units */
    const double *initial;               /* dim default initial values */
    const struct cl_param *params;       /* NULL-name-terminated */
    const struct cl_effect *effects;     /* NULL-name-terminated, or NULL */
    const char *time_name;               /* name of the independent variable ("t", "x") */
    /* Conservative right-hand side dydt = f(t, y; p). Returns 0, or nonzero if f is undefined. */
    int (*rhs)(double t, const double *y, double *dydt, const double *p, const void *ctx);
    /* Energy E(y) of the conservative system, or NULL when there is none. */
    double (*energy)(const double *y, const double *p, const void *ctx);
    /* Analytic Jacobian df/dy (row-major dim x dim), or NULL. */
    void (*jac)(double t, const double *y, double *J, const double *p, const void *ctx);
    /* Exact solution y(t) for tests, or NULL. */
    void (*exact)(double t, double *y, const double *p, const void *ctx);
    /* Where rhs returns nonzero, in words (NULL: never). */
    const char *singular;
    /* Kinematic rows: rate_of[i] = j when dy_i/dt = y_j exactly (dq/dt = q_dot), whatever the
     * parameters and effects (effects act on the other rows); -1 otherwise. NULL: none. Lets a
     * section on positions evaluate s' = a . f without the right-hand side. */
    const int *rate_of;
    /* 1: the conservative system is separable, H = T(v) + V(t, q) with a constant mass matrix:
     * the positions are the rows with rate_of[i] >= 0 and their rates are the velocities
     * y[rate_of[i]] alone (velocities are momenta scaled by the constant masses), the other rows
     * (the velocities) have rates of t and the positions alone. The symplectic methods (SPRKStep)
     * integrate it as f1 = the velocity rows of rhs (forces), f2 = the position rows (rate_of);
     * model.c builds the split (cl_model_split), also for tangent vectors, whose Jacobian blocks
     * split the same way. Requires rate_of. 0 (default): not separable. */
    int separable;
    /* When separable = 0: why, completing "system <name> ...", e.g. "is a first-order equation
     * with no positions and velocities" (NULL: "is not declared separable"). */
    const char *not_separable;
    const void *ctx;                     /* the instance's data, handed to every callback; owned
                                            by the instance, freed by its factory's destroy
                                            (default NULL) */
    /* Analytic gradient dE/dy of energy into g (dim entries, J per state unit), or NULL
     * (default): relaxation needs it. */
    void (*grad)(const double *y, double *g, const double *p, const void *ctx);
    /* A system defined by scene text: its derived equations, readable, one per line (NULL for
     * the built-in systems, whose equations are in their doc and source). */
    const char *equations;
    /* How its code was made, for the summary and the file: "compiled by ... in 0.15 s" or
     * "from the cache ..." (NULL for the built-in systems). */
    const char *code_note;
    /* Unit of energy (and of the work W), or NULL for "J" (default). */
    const char *energy_unit;
    /* How to draw it in the plane (`chaoslab animate`, the geometry figure of `plot`), or NULL
     * (default): not drawable. Built-ins: static; a system from scene text: owned by the instance. */
    const struct cl_drawing *drawing;
    /* Which state variables are angles, periodic with period 2 pi (the figures wrap them to
     * (-pi, pi], and /section and /bifurcation with output.wrap_angles = on), and why: dim
     * entries of enum cl_angle. NULL (default, the built-in systems): the state
     * variables whose unit is "rad". A system from scene text always sets it. */
    const int *angles;
};
/* sys->energy_unit, or "J". */
const char *cl_system_energy_unit(const struct cl_system *sys);
/* Why a state variable is an angle (struct cl_system.angles). */
enum cl_angle {
    CL_ANGLE_NONE = 0,    /* not an angle */
    CL_ANGLE_UNIT = 1,    /* a built-in system's state of unit "rad" */
    CL_ANGLE_DECLARED = 2, /* named by the scene ([lagrangian] or [ode] angles = ...) */
    CL_ANGLE_INFERRED = 3, /* the equations are 2 pi-periodic in it (symbolic.cc) */
};
/* Why state i of sys is an angle: enum cl_angle (CL_ANGLE_NONE for i out of range). */
int cl_system_angle(const struct cl_system *sys, int i);
/* The reason in words: "unit rad", "declared", "inferred" ("" for CL_ANGLE_NONE). */
const char *cl_system_angle_why(int why);
/* x wrapped to (-pi, pi]: x - 2 pi k for the integer k that puts it there, computed exactly
 * (remainder() with the double 2 pi); x itself when it is in (-pi, pi] already. */
double cl_system_wrap_angle(double x);

int cl_system_nparams(const struct cl_system *sys);

/* One "key = value" of a scene, as read (before the key table is applied). */
struct cl_scene_entry {
    char key[128];        /* group.key */
    char value[2048];     /* trimmed value text (continuation lines joined with a space) */
    int line;             /* line in the scene file; 0 for --set */
    int used;             /* nonzero once a key (or a factory) has taken the entry */
};

/* Makes system instances by name. A factory reads what it needs from the scene's entries
 * (marking them used) after parsing, so a system can be defined by scene text. */
struct cl_system_factory {
    const char *name;                /* scene value system = <name> */
    const char *doc;                 /* one line */
    /* The instance of a system whose keys do not depend on the scene (built-ins), for `list`,
     * --help and tests; NULL when the system exists only from scene text. Not owned. */
    const struct cl_system *builtin;
    /* Make an instance from the scene's n entries (path names the scene in messages, which
     * read "PATH:LINE: KEY: what is wrong"). Returns NULL with e filled on failure. */
    struct cl_system *(*create)(const struct cl_system_factory *f, struct cl_scene_entry *ent, int n,
                                const char *path, struct cl_error *e);
    void (*destroy)(struct cl_system *sys); /* frees an instance create made; accepts NULL */
};

/* The built-in factories' create and destroy: an instance is a heap copy of f->builtin. */
struct cl_system *cl_system_builtin_create(const struct cl_system_factory *f, struct cl_scene_entry *ent,
                                           int n, const char *path, struct cl_error *e);
void cl_system_builtin_destroy(struct cl_system *sys);

/* The keys a system instance adds to a scene, in the order of --help and the config dump:
 * parameters.*, initial.*, then every effects.<name> followed by its effects.<param>. */
enum cl_syskey_kind { CL_SK_PARAM, CL_SK_INITIAL, CL_SK_EFFECT, CL_SK_EFFECT_PARAM };
struct cl_syskey {
    char name[96];                 /* full scene key, e.g. "parameters.k" */
    enum cl_syskey_kind kind;
    const char *unit;              /* SI unit ("" for an effect switch) */
    double def;                    /* default value (effect switch: 0 = off) */
    const char *doc;               /* one line */
    const struct cl_param *param;  /* CL_SK_PARAM, CL_SK_EFFECT_PARAM: its bound etc.; else NULL */
    int i, j;                      /* where the value lives in struct cl_scene: param[i], initial[i],
                                      effect_on[i], effect_param[i][j] */
};
/* Call fn for every key of sys, in order; stops at and returns fn's first nonzero result (0
 * when every call returned 0). */
int cl_system_keys(const struct cl_system *sys, int (*fn)(const struct cl_syskey *k, void *user),
                   void *user);

/* ===== Methods (src/engine/methods.c; the engines' side in src/engine/methods.h) ===== */

struct cl_engine;  /* an engine's hooks (src/engine/engine.h) */
struct cl_tableau; /* an explicit Runge-Kutta table (src/engine/methods.h) */

/* What a method can do, asked with cl_method_can. */
enum cl_method_cap {
    CL_CAP_ADAPTIVE,     /* adaptive steps with rtol/atol */
    CL_CAP_FIXED_STEP,   /* fixed steps integrator.dt */
    CL_CAP_CROSSINGS,    /* finds crossings of surfaces (section, bifurcation) */
    CL_CAP_ROOT_FINDING, /* crossings by the library's root finder, whose s' root functions split steps
                            at extrema (a pair inside one step is not missed); else step-end sign changes */
    CL_CAP_JACOBIAN,     /* uses the Jacobian (Newton iteration: analytic, or difference quotients) */
    CL_CAP_MULTISTEP,    /* multistep, variable order: its history restarts on every reset */
    CL_CAP_EMBEDDED,     /* an embedded error estimate (p > 0) */
    CL_CAP_DENSE_OUTPUT, /* an interpolant between step ends (dense_degree > 0) */
    CL_CAP_SYMPLECTIC,   /* symplectic partitioned RK (SPRKStep): fixed steps, separable systems only */
    CL_CAP_RELAXATION,   /* relaxation Runge-Kutta (integrator.relaxation): ERKStep, order >= 2 and every
                            weight b_i >= 0 (SUNDIALS refuses a negative one), read off the table */
    CL_CAP_ERK_TABLE,    /* an explicit Runge-Kutta (Butcher) table that ARKODE's ERKStep runs: relaxation
                            is for these (CL_CAP_RELAXATION then says whether the weights allow it) */
    CL_CAP_CONTROLLER,   /* its adaptive steps take a step controller (integrator.controller: ARKODE's
                            SUNAdaptController); elsewhere the library controls its steps itself */
    CL_CAP_STABILITY_LIMIT /* its adaptive steps can be capped at the stability limit of the table for the
                              system's Jacobian (integrator.stability; README "Stability-limited steps") */
};
#define CL_CAP(c) (1u << (c)) /* the bit of capability c in cl_method.caps */

/* One method: a row of cl_methods[]. What the engine needs beyond this (the table, the controllers) is
 * in src/engine/methods.h. */
struct cl_method {
    const char *name;             /* scene value integrator.method: SUNDIALS' or GSL's name, or chaoslab's own */
    const char *alias;            /* short alias, or NULL */
    const char *former;           /* a name the method had before, still accepted (`list`: "alias of
                                     NAME"), or NULL */
    const struct cl_engine *engine; /* the engine that runs it (its name: cl_method_engine_name) */
    int variant;                  /* the engine's own id of the method: ARKODE_ERKTableID (ERKStep's built-in
                                     tables), ARKODE_SPRKMethodID (SPRKStep), CV_ADAMS or CV_BDF (CVODE),
                                     enum cl_gsl_stepper (GSL); -1 for a custom table (tab) */
    const struct cl_tableau *tab; /* custom table (ERKStep), or NULL */
    int q, p, stages;             /* order (multistep: highest), embedding order (0: none), stages */
    int dense_degree;             /* degree of the interpolant at outputs between step ends: ERKStep's
                                     Hermite min(q - 1, 5) (at least 1), CVODE's of the current order
                                     (up to q); 0: no dense output (GSL) */
    unsigned caps;                /* CL_CAP() bits of the capabilities that are not read off q, p,
                                     dense_degree (ask cl_method_can, not this) */
    const char *doc;              /* one line, with the reference */
};

extern const struct cl_method cl_methods[]; /* NULL-name-terminated */

/* 1 if method m can do cap, else 0. */
int cl_method_can(const struct cl_method *m, enum cl_method_cap cap);
/* The name of the engine that runs m ("arkode_erk", "cvode", "gsl", "arkode_sprk"). */
const char *cl_method_engine_name(const struct cl_method *m);
/* 1 if integrator.stability = auto checks the steps of m against the stability limit: an ARKODE
 * explicit Runge-Kutta method with adaptive steps on a system with a Jacobian (has_jac). */
int cl_method_stability_auto(const struct cl_method *m, int fixed_step, int has_jac);

/* ===== Surfaces of section (section.c) ===== */

#define CL_MAX_SURFACES 2

/* A linear surface a . x = c over the state, crossed in a direction. */
struct cl_surface {
    double a[CL_MAX_DIM]; /* coefficients over the state names */
    double c;             /* right-hand side */
    int direction;        /* +1 up (a.x increasing), -1 down, 0 both */
    char text[128];       /* as written in the scene, e.g. "gamma - theta = 0" */
    int kinematic;        /* 1: a touches only the system's kinematic rows (rate_of), so s' = a . f
                             needs no right-hand side; set by cl_surface_parse (default 0) */
};

/* Step-size controllers of ARKODE's adaptive ERK (SUNDIALS' SUNAdaptController_*; the methods with
 * CL_CAP_CONTROLLER), integrator.controller; the other engines have their own step control (CL_CTRL_NONE).
 * The order is that of the rows of cl_controllers[] (src/engine/methods.c). */
enum cl_controller { CL_CTRL_NONE /* "default" */, CL_CTRL_PID, CL_CTRL_PI, CL_CTRL_I, CL_CTRL_EXPGUS, CL_CTRL_IMPGUS,
                     CL_CTRL_IMEXGUS, CL_CTRL_SODERLIND };
/* The controller chosen when integrator.controller is auto (README, "Step controllers"). */
#define CL_CTRL_DEFAULT CL_CTRL_NONE
/* The name of enum cl_controller c ("default": the engine's own), or "?" outside the enum. */
const char *cl_controller_name(int c);
/* The enum cl_controller of name, or -1. */
int cl_controller_find(const char *name);

struct cl_stats {
    long steps;       /* accepted steps */
    long attempts;    /* step attempts */
    long failed;      /* error-test failures (rejected steps) */
    long conv_failed; /* nonlinear solver convergence failures (CVODE) */
    long rhs_evals;   /* right-hand side evaluations */
    long jac_evals;   /* Jacobian evaluations (CVODE BDF) */
    long root_evals;  /* root-function evaluations by the SUNDIALS root finder (GSL: 0); each costs
                         one RHS, counted in rhs_evals, unless every surface is kinematic */
    long crossings;   /* surface crossings returned (both directions) */
    long grazing;     /* roots rejected as tangencies (s' = 0, the Henon step would leave the step) */
    long suspect;     /* GSL: steps where s' changed sign but s did not (a pair of crossings may hide there) */
    double last_step; /* size of the last step */
    long relax_fn_evals;    /* relaxation (0 without): energy evaluations by ARKODE's relaxation solver */
    long relax_jac_evals;   /* its gradient evaluations */
    long relax_fails;       /* steps whose relaxation failed (the step is then retried smaller) */
    long relax_bound_fails; /* of those: r outside [0.8, 1.2] */
    long relax_solve_fails; /* of those: the nonlinear solve for r failed */
    long relax_solve_iters; /* Newton iterations for r */
    long projections;       /* outputs projected onto E = E0 (chaoslab's Newton steps along grad E) */
    long projection_iters;  /* Newton steps of those projections */
    int stab_checked;       /* 1: ARKODE ERK adaptive steps checked against the table's stability region
                               (integrator.stability; README "Stability-limited steps"; default 0) */
    long stab_limited;      /* step attempts whose next size the stability limit set (ARKodeGetNumExpSteps) */
    long acc_limited;       /* those the error estimate set (ARKodeGetNumAccSteps); the two sum to attempts */
    double stab_first_t;    /* s, start of the first accepted step the stability limit sized (NAN: none) */
    double stab_last_t;     /* s, end of the last one (NAN: none) */
    double stab_time;       /* s, the time the accepted stability-sized steps cover */
    double stab_span;       /* s, the time all accepted steps cover (the share's denominator) */
    long stab_jac_evals;    /* Jacobians the check evaluated */
    long stab_eigen_solves; /* of those, eigenvalue solves (where the norm bound did not settle it) */
};

/* Registries (registry.c): NULL when not found. */
extern const struct cl_system_factory *const cl_system_factories[]; /* NULL-terminated */
const struct cl_system_factory *cl_registry_factory(const char *name);
/* The built-in instance of system name (f->builtin), for tests and listings. */
const struct cl_system *cl_registry_system(const char *name);
/* The method named name: its name, alias or former name. */
const struct cl_method *cl_registry_method(const char *name);
/* Comma-separated list of the methods, each by its alias or else its name (static buffer). */
const char *cl_registry_method_list(void);

/* ===== Scenes (scene/) ===== */

enum cl_type { CL_T_DOUBLE, CL_T_LONG, CL_T_STRING, CL_T_BOOL, CL_T_CHOICE };

/* One entry of the scene key table. The same table drives parsing, defaults, --help, `list`
 * and the HDF5 provenance. System keys (parameters.*, initial.*, effects.*) come from the
 * system's own tables. */
struct cl_key {
    const char *group, *name; /* scene key group.name */
    enum cl_type type;
    size_t offset;            /* into struct cl_scene */
    size_t size;              /* size of that field (strings: capacity) */
    const char *def;          /* default as scene text; NULL: required */
    const char *unit;         /* unit or "" */
    const char *choices;      /* CL_T_CHOICE: "a|b|c" */
    double min;               /* numbers: smallest admissible value */
    int min_open;             /* 1: value must be > min; 0: >= min */
    const char *doc;          /* one line */
};
extern const struct cl_key cl_scene_keys[]; /* NULL-group-terminated */

#define CL_PATH_MAX 4096
#define CL_NAME_MAX 64
#define CL_SWEEP_KEYS_MAX 4     /* keys one scene can sweep (members: their outer product) */
#define CL_SWEEP_MAX 1000000    /* members of a sweep at most */

struct cl_scene_derived; /* a value that is an expression of other keys (src/scene/scene_int.h) */

struct cl_scene {
    char path[CL_PATH_MAX];          /* scene file as given ("-" for none) */
    char *text;                      /* scene file text, owned */
    char system[CL_NAME_MAX];        /* system name (default spring_pendulum) */
    const struct cl_system *sys;     /* the system instance, made by sys_factory; owned by the
                                        scene (cl_scene_free), shared by cl_scene_member copies */
    const struct cl_system_factory *sys_factory; /* the factory that made sys */
    double param[CL_MAX_PARAMS];     /* parameters.* */
    double initial[CL_MAX_DIM];      /* initial.* */
    int effect_on[CL_MAX_EFFECTS];   /* effects.<effect> */
    double effect_param[CL_MAX_EFFECTS][CL_MAX_EFFECT_PARAMS]; /* effects.<param> */
    char method[CL_NAME_MAX];        /* integrator.method (default vern98) */
    double rtol, atol;               /* integrator.rtol, .atol (default 1e-10, 1e-10) */
    double dt;                       /* integrator.dt, 0 = adaptive (default 0) */
    int compensated;                 /* integrator.compensated: SPRK compensated sums (default 0 = off) */
    long max_steps;                  /* integrator.max_steps (default 100000000) */
    double h0;                       /* integrator.h0: initial step, 0 = estimated (default 0) */
    long max_order;                  /* integrator.max_order: CVODE's highest order, 0 = 12 (Adams) or 5 (BDF) */
    char outputs[16];                /* integrator.outputs: auto|exact|interpolate */
    int relaxation;                  /* integrator.relaxation: relaxation RK keeps the energy (default off) */
    char controller[16];             /* integrator.controller; resolved: auto becomes the default for
                                        adaptive ERK methods and "default" elsewhere */
    int ctrl;                        /* resolved: enum cl_controller */
    char soderlind_text[128];        /* integrator.soderlind: "k1, k2, k3, k4, k5" */
    double soderlind[5];             /* resolved integrator.soderlind */
    char stability[8];               /* integrator.stability: auto|on|off; resolved to on or off (default auto) */
    int stab;                        /* resolved: 1 checks the steps against the stability region */
    double t_start, t_end;           /* time.start (default 0), time.end (required) [s] */
    long samples;                    /* time.samples: output times incl. both ends (default 1001) */
    char transient_text[32];         /* time.transient: seconds or "N%" of the run (default 0) */
    double transient;                /* resolved: outputs and crossings before t_start + transient are dropped [s] */
    char output_file[CL_PATH_MAX];   /* output.file (default: scene name with .h5) */
    char trajectory_text[8];         /* output.trajectory: auto|on|off (auto: on unless a crossing analysis) */
    int trajectory;                  /* resolved output.trajectory */
    char work_text[8];               /* output.work: auto|on|off (default auto) */
    char wrap_angles[8];             /* output.wrap_angles: figures|on|off (default figures: the figures wrap
                                        the angles (cl_system_angle) that wind beyond a turn to (-pi, pi]; on:
                                        /section and /bifurcation are written wrapped too; /trajectory keeps
                                        the integration state) */
    char on_failure[8];              /* sweep.on_failure: stop|record (default stop) */
    int work;                        /* resolved: integrate the work W (auto: where energy is not conserved) */
    int conservative;                /* resolved: 1 when no enabled effect does work (energy is conserved) */
    char section_surface[128];       /* section.surface ("" = no section analysis) */
    char section_direction[8];       /* section.direction: up|down|both (default up) */
    struct cl_surface section;       /* resolved section surface */
    int has_section;                 /* 1: a section surface is given */
    char section_period_text[128];   /* section.period: expression ("" = no stroboscopic section) */
    char section_phase_text[128];    /* section.phase: expression (default "0") */
    double section_period, section_phase; /* resolved for this member [time unit] */
    int has_strobe;                  /* 1: a stroboscopic section (section.period) is given */
    char bifurcation_surface[128];   /* bifurcation.surface ("" = none) */
    char bifurcation_direction[8];   /* bifurcation.direction (default both) */
    char bifurcation_record_text[128]; /* bifurcation.record: state names (default: all) */
    struct cl_surface bifurcation;   /* resolved bifurcation surface */
    int has_bifurcation;
    int bifurcation_record[CL_MAX_DIM + 1]; /* state indices recorded at bifurcation crossings (dim: the time) */
    int bifurcation_nrecord;
    double sensitivity_threshold;    /* sensitivity.threshold: separation to report (0 = off) */
    long lyapunov_exponents;         /* lyapunov.exponents: how many (0 = no Lyapunov analysis) */
    char lyapunov_method[16];        /* lyapunov.method: tangent|two_trajectory (default tangent) */
    double lyapunov_tau;             /* lyapunov.tau: re-orthonormalisation interval [s] (default 1) */
    char lyapunov_basis[16];         /* lyapunov.basis: identity|random (default random) */
    long lyapunov_seed;              /* lyapunov.seed: seed of the random basis (default 1) */
    double lyapunov_delta0;          /* lyapunov.delta0: two-trajectory separation (default 1e-8) */
    double lyapunov_target_error;    /* lyapunov.target_error: stop when error_1 <= it (0 = off) */
    long lyapunov_blocks;            /* lyapunov.blocks: blocks for the error estimate (default 10) */
    int lyapunov_history;            /* lyapunov.history: write /lyapunov_history (default on) */
    char chaos_indicators[64];       /* chaos.indicators: "megno, fli, sali, gali" or a subset ("" = none) */
    int chaos_mask;                  /* resolved: CL_CHAOS_* bits (0 = no chaos-indicator analysis) */
    long chaos_vectors;              /* chaos.vectors: deviation vectors (default 2; SALI and GALI need >= 2) */
    double chaos_tau;                /* chaos.tau: renormalisation interval [s] (default 1) */
    long chaos_seed;                 /* chaos.seed: seed of the random orthonormal initial vectors (default 1) */
    int chaos_series;                /* chaos.series: 1 writes /chaos_series (default off) */
    int verify;                      /* verify.on: every member integrated a second time, independently, and
                                        compared (analysis/verify.c; default off) */
    char verify_method[CL_NAME_MAX]; /* verify.method: the reference's method, or auto (default auto) */
    double verify_threshold;         /* verify.threshold: state difference that ends the trust horizon
                                        [state units] (default 1e-6) */
    const struct cl_method *verify_meth; /* resolved: the reference method */
    double verify_rtol, verify_atol; /* resolved: the reference's tolerances (100x tighter, at least 1e-14) */
    int verify_ref;                  /* 1: this scene is a verification's reference run (internal, default 0) */
    char precision_methods[256];     /* precision.methods: methods of `chaoslab precision` */
    char precision_tols[128];        /* precision.tols: its tolerances */
    char precision_dts[128];         /* precision.dts: its steps for fixed-step methods */
    long precision_repeats;          /* precision.repeats: timed repeats, interleaved (default 5) */
    char precision_controllers[128]; /* precision.controllers: step controllers of ERK methods ("" = the scene's) */
    int sweep_nkeys;                 /* swept keys (0 = no sweep), in scene order: the first varies slowest */
    char sweep_keys[CL_SWEEP_KEYS_MAX][96];   /* the swept keys */
    char sweep_texts[CL_SWEEP_KEYS_MAX][256]; /* each one's value as written, e.g. "range(0, pi, 0.1)" */
    int sweep_len[CL_SWEEP_KEYS_MAX];         /* each one's number of values */
    double *sweep_vals[CL_SWEEP_KEYS_MAX];    /* each one's values, owned */
    int sweep_n;                     /* members: the product of sweep_len (0 = no sweep) */
    struct cl_scene_derived *derived; /* the keys whose values are expressions of other keys, in the order they
                                        are evaluated (scene/derive.c); owned, shared by cl_scene_member copies */
    int nderived;                    /* their count (0: every value is a number) */
    const struct cl_method *meth;    /* resolved integrator.method */
    char config[16384];              /* resolved configuration, "key = value" lines */
    char warnings[1024];             /* what is likely a mistake but allowed, one per line ("" = none) */
};

/* The swept values of member i (row-major: the last key varies fastest) into v[sweep_nkeys]. */
void cl_scene_member_values(const struct cl_scene *sc, int i, double *v);
/* "KEY = VALUE, KEY2 = VALUE2" of member i (for messages). */
void cl_scene_member_name(const struct cl_scene *sc, int i, char *buf, size_t len);
/* "KEY1 x KEY2" (sep " x ") or the like: the swept keys, or their texts (texts = 1), joined by sep. */
void cl_scene_sweep_join(const struct cl_scene *sc, int texts, const char *sep, char *buf, size_t len);

/* A copy of sc with the sweep's member i applied: its swept values, then the values that are
 * expressions of other keys (sc->derived), then section.period and .phase (shares sc's text, sweep
 * values and system instance: do not free the copy). CL_ERR_SOLVER when a value has no real value
 * for this member (e->msg "KEY = TEXT: no real value (sqrt of -0.0123) for y = 0.4, py = 0.3"): the
 * member fails as a failed integration does, out is filled but for that value and must not be
 * integrated. */
enum cl_status cl_scene_member(const struct cl_scene *sc, int i, struct cl_scene *out,
                               struct cl_error *e);

/* Read and check a scene file plus --set overrides ("group.key=value"). On error e->msg is
 * "SCENE:LINE: KEY: what is wrong (expected ...)". sc->text is owned; free with cl_scene_free. */
enum cl_status cl_scene_load(struct cl_scene *sc, const char *path, const char *const *sets,
                             int nsets, struct cl_error *e);
/* The same from text in memory (name stands for the file in messages); text need not end in NUL. */
enum cl_status cl_scene_load_text(struct cl_scene *sc, const char *name, const char *text, size_t len,
                                  const char *const *sets, int nsets, struct cl_error *e);
void cl_scene_free(struct cl_scene *sc);
/* Print the key table (for --help / list). */
void cl_scene_print_keys(FILE *f);

/* Readers for dump and info (hdf5_read.c). */
enum cl_status cl_h5_dump(const char *path, const char *dataset, int binary, FILE *out,
                          struct cl_error *e);
/* The datasets (shape, columns, units, attributes) and the root attributes, each with its unit from
 * the file's attribute_units (none printed for "-"); descriptions = 1: also each root attribute's
 * description from attribute_descriptions, after "  # " on its line. */
enum cl_status cl_h5_info(const char *path, FILE *out, int descriptions, struct cl_error *e);
/* Print one attribute's value: "NAME" a root attribute, "/DATASET/NAME" one of a dataset. A
 * string array is one line, its elements separated by a space, a space inside one printed as '·'. */
enum cl_status cl_h5_print_attr(const char *path, const char *attr, FILE *out,
                                struct cl_error *e);
/* Print a dataset's "columns" attribute (space-separated names) and a newline. */
enum cl_status cl_h5_print_columns(const char *path, const char *dataset, FILE *out,
                                   struct cl_error *e);
/* Names of the datasets at the root, one per line, into buf. */
enum cl_status cl_h5_list(const char *path, char *buf, size_t len, struct cl_error *e);
/* Getters of one attribute of a result file (hdf5_read.c; the printers above are built on them):
 * attr is "NAME", a root attribute, or "/DATASET/NAME" one of a dataset's. They return CL_OK, or
 * fill e: CL_ERR_USAGE when there is no such dataset or attribute, CL_ERR_IO when the file cannot
 * be read or the attribute is not of the type asked. A *value or *text string is malloc'ed (free it).
 * _text: any attribute as `chaoslab info --attr` prints it, without the newline (a string as
 * _string gives it, up to 64 integers space-separated, else a number as %.17g);
 * _string: a string attribute as one line (a string array's elements separated by a space, a space
 * inside one written as U+00B7, an empty one as "-"); _double: a number (an integer converted);
 * _longs: 1 .. max integers into values (*n of them); _long: one integer. */
enum cl_status cl_h5_attr_get_text(const char *path, const char *attr, char **text, struct cl_error *e);
enum cl_status cl_h5_attr_get_string(const char *path, const char *attr, char **value, struct cl_error *e);
enum cl_status cl_h5_attr_get_double(const char *path, const char *attr, double *value, struct cl_error *e);
enum cl_status cl_h5_attr_get_longs(const char *path, const char *attr, long *values, int max, int *n,
                                    struct cl_error *e);
enum cl_status cl_h5_attr_get_long(const char *path, const char *attr, long *value, struct cl_error *e);
/* A dataset's "columns" attribute as one line (names separated by a space; malloc'ed). */
enum cl_status cl_h5_columns(const char *path, const char *dataset, char **value, struct cl_error *e);

/* ===== Runs (run.c) ===== */

/* ===== The analyses as the command line shows them (their rows in registry.c) ===== */

/* `chaoslab list`: a dataset and its columns ("/section", "t, state, direction ..."; a text line
 * after the first continues it). */
struct cl_doc_row {
    const char *name;
    const char *text;
};
/* What a figure needs besides its dataset (all bits of cl_figure.needs must hold). */
enum cl_figure_need {
    CL_FIG_ONE_RUN = 1 << 0,  /* one run, not a sweep: the script draws one run against time */
    CL_FIG_SWEEP = 1 << 1,    /* a sweep: the datasets start with the swept key */
    CL_FIG_ENERGY = 1 << 2,   /* /trajectory has an energy column (systems without an energy have none) */
    CL_FIG_SPECTRUM = 1 << 3, /* /lyapunov has two exponents or more */
    CL_FIG_GRID2 = 1 << 4,    /* a sweep of two keys: the datasets start with both (a map) */
    CL_FIG_NOGRID = 1 << 5,   /* implied by every figure without CL_FIG_GRID2: one run or a sweep of one key */
    CL_FIG_DRAWING = 1 << 6,  /* a system with a drawing (struct cl_drawing), re-created from the stored scene */
};
/* A figure `chaoslab plot` makes from a dataset. */
struct cl_figure {
    const char *dataset; /* the dataset the figure is drawn from; NULL ends a list */
    const char *script;  /* gnuplot script in the scripts folder */
    const char *suffix;  /* DIR/STEM_SUFFIX.png */
    unsigned needs;      /* enum cl_figure_need bits, all required; 0 = the dataset alone */
    const char *doc;     /* what it shows */
};
/* The i-th analysis of the registry: its name, its `chaoslab list` text (NULL: not listed; a line
 * after the first continues it), its datasets ({NULL}-ended, or NULL) and its figures ({NULL}-ended,
 * or NULL). 0 past the last. */
int cl_registry_analysis_docs(int i, const char **name, const char **doc, const struct cl_doc_row **outputs,
                              const struct cl_figure **figures);

/* What the analyses of a finished run report (their report hooks, in registry order): the lines
 * of the summary, printed as `  LABEL     TEXT`, and the numbers behind them by name. */
#define CL_REPORT_LINES 32
#define CL_REPORT_VALUES 96
struct cl_report {
    int nline;
    struct cl_report_line {
        char label[16];        /* "lyapunov"; "" continues the line above */
        char text[1024];
    } line[CL_REPORT_LINES];
    int nvalue;
    struct cl_report_value {
        char name[24];         /* "lambda_1", "section_rows" */
        double v;              /* full precision */
    } value[CL_REPORT_VALUES];
    double inner_wall;         /* wall time of integrations an analysis ran itself, all members [s]
                                  (verify's reference; 0: none) */
    const char *inner_what;    /* what they were: "the reference" (NULL: none) */
    char exact_points[128];    /* the exact points of the trajectory the analyses stop at, where the
                                  energy is checked: "outputs, crossings" ("": none) */
    const char *without_work;  /* why the work W is not integrated: "a Lyapunov analysis" (NULL: no
                                  analysis keeps it out) */
};

/* Add a line to rep (label "" continues the one above); silently dropped beyond CL_REPORT_LINES. */
void cl_report_line(struct cl_report *rep, const char *label, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Set the number called name (replacing one of that name). */
void cl_report_set(struct cl_report *rep, const char *name, double v);
/* The number called name; NAN when the run reported none. */
double cl_report_value(const struct cl_report *rep, const char *name);

struct cl_run_result {
    struct cl_stats stats;   /* integrator counters */
    int resumed;             /* sweep members taken from the journal of an earlier run (--resume) */
    double wall;             /* wall time of the integration [s] (median over repeats) */
    double wall_min, wall_max; /* over repeats */
    int repeats;             /* runs timed */
    double e0;               /* initial energy (NAN without energy) */
    double max_rel_energy_error; /* max |E - E0| / |E0| over the outputs (absolute if E0 = 0) */
    double max_balance_error;    /* max |E - E0 - W| over the outputs (work only) */
    double t_reached;        /* last time reached */
    long rows;               /* trajectory rows written */
    char output_note[256];   /* how outputs were produced (interpolated or exact) */
    int exact_outputs;       /* 1 when stopping at every output */
    int members;             /* sweep members run (1 without a sweep) */
    int failed_members;      /* sweep.on_failure = record: members that failed (listed in /failures) */
    int lead;                /* the member whose e0, outputs and analysis numbers the summary gives: the
                                first that finished (0 unless member 0 failed; -1: none finished) */
    int threads;             /* threads used */
    struct cl_report report; /* what each analysis reports: lines of the summary, named numbers */
    char warnings[2048];     /* the scene's warnings and the run's (a result likely worthless), one per
                                line; also the file's root attribute "warnings" ("" = none) */
};

struct cl_cost; /* what a run will write and hold (src/run.h) */

/* Progress callback: fraction done in [0, 1]; return nonzero to interrupt. */
typedef int (*cl_progress_fn)(double fraction, void *user);
/* Sample hook (tests): called with each output row (t, state..., energy, error). */
typedef void (*cl_sample_fn)(const double *row, int ncol, void *user);

struct cl_run_opts {
    const char *out_path;    /* output file; NULL: the scene's output.file */
    int repeats;             /* time the integration this many times (default 1) */
    int threads;             /* sweep members run in parallel on this many threads (0: all cores) */
    const char *executor;    /* sweep executor by name (registry.c, cl_executors[]); NULL: the default */
    cl_progress_fn progress; /* may be NULL */
    void *progress_user;
    cl_sample_fn sample;     /* may be NULL */
    void *sample_user;
    const volatile sig_atomic_t *interrupt; /* nonzero: stop at the next RHS evaluation (NULL: never) */
    char *tmp_name;          /* if not NULL: holds the temporary file while it exists, else "" (for a
                                signal handler that must remove it) */
    size_t tmp_name_len;     /* its capacity (CL_PATH_MAX + 32 is enough) */
    int resume;              /* 1: a sweep continues from the journal (TARGET.resume) of a run that stopped */
    /* Called once with the run's estimated cost (struct cl_cost, src/run.h) when it passed the
     * check of free space and memory, before anything is written; may be NULL. */
    void (*on_cost)(const struct cl_cost *cost, void *user);
    void *cost_user;
    /* Called with one line (no newline) for what the run did beside its work: the unfinished file
     * of a killed run removed, --resume without a journal; may be NULL. */
    void (*on_note)(const char *line, void *user);
    void *note_user;
};

/* Run a scene: integrate, write the HDF5 file to a temporary name beside the target and rename
 * it into place only on success. */
enum cl_status cl_run_scene(const struct cl_scene *sc, const struct cl_run_opts *o,
                            struct cl_run_result *r, struct cl_error *e);
/* A worker process's part of `run` (cl_sweep_is_worker): integrate the scene's members the
 * collecting process hands out (a scene without a sweep: none), then report done (or the failure,
 * which that process reports) and wait to be released. */
enum cl_status cl_run_scene_serve(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_error *e);

/* ===== The processes of a sweep executor (sweep/sweep.c) ===== */

/* What a sweep's processes exchanged over the command (every `run` of it). */
struct cl_sweep_processes {
    int processes;              /* processes of the run (1: this one only) */
    const char *processes_name; /* what the summary calls them ("... ranks") */
    const char *processes_attr; /* the file's root attribute that records their number */
    long members;               /* members received from the other processes */
    double bytes;               /* their packed size [bytes] */
    double seconds;             /* spent receiving and unpacking them [s] */
    double write_each;          /* mean time the collect took per member (writing it) [s] */
};

/* Start the executor whose launcher started this process, if any (it then runs the sweeps of the
 * command: cl_sweep_started); 0 on success, else a status with e set. */
enum cl_status cl_sweep_start(int *argc, char ***argv, struct cl_error *e);
void cl_sweep_stop(void);                    /* release the other processes and leave; no-op if none */
const char *cl_sweep_started(void);          /* the started executor's name (for cl_run_opts), or NULL */
int cl_sweep_is_worker(void);                /* 1: this process integrates members another hands out */
/* A worker that cannot take part (its scene did not load, ...): send e to the collecting process
 * and wait to be released; e NULL: report idle. No-op in any other process. */
void cl_sweep_done(const struct cl_error *e);
void cl_sweep_stats(struct cl_sweep_processes *s);

/* Seconds on the monotonic clock (CLOCK_MONOTONIC), for wall times. */
double cl_util_clock_now(void);
/* digits (at most 32) hex digits nobody can predict, NUL-terminated (getrandom; the clock, the pid and
 * a counter if it fails), for names of temporary files and folders. */
void cl_util_random_hex(char *hex, int digits);

/* ===== What a run will write and hold, before it starts (cost.c) ===== */

enum cl_cost_kind {
    CL_COST_EXACT,   /* the rows a finished run writes */
    CL_COST_AT_MOST, /* an upper bound (thinned or stopped early) */
    CL_COST_UNKNOWN  /* not known before the integration (crossings): counted as 0 */
};

/* One table: a dataset, or rows held in memory only. */
struct cl_cost_table {
    const char *name;     /* the dataset, or what is held ("the Lyapunov history in memory"); static */
    const char *dataset;  /* "/trajectory"; NULL: held in memory only */
    int ncol;             /* values per row */
    size_t block;         /* rows per HDF5 chunk */
    double rows;          /* rows in the file, all members */
    enum cl_cost_kind kind;
    double bytes;         /* in the file: ceil(rows/block) x block x ncol x 8 [bytes] */
    double mem_rows;      /* rows in memory at the peak */
    double mem;           /* bytes in memory at the peak: mem_rows and the write block */
    int at_once;          /* members whose rows mem_rows counts (1 without a sweep) */
    char why[200];        /* what drives the rows: "time.samples = 1001 output times" */
};

#define CL_ANALYSES_MAX 8 /* analyses a scene can run at once */
#define CL_TABLES_MAX 4   /* row tables per analysis */
#define CL_COST_TABLES (CL_ANALYSES_MAX * (CL_TABLES_MAX + 2) + 4)

struct cl_cost {
    char target[CL_PATH_MAX];   /* the output file */
    char dir[CL_PATH_MAX];      /* its directory (where the temporary file and the journal go too) */
    int members;                /* 1 without a sweep */
    int in_flight;              /* members whose rows are held at once (the executor's in_flight) */
    int running;                /* members integrated at once (threads) */
    int ntab;
    struct cl_cost_table tab[CL_COST_TABLES];
    int unknown;                /* datasets whose rows are not known in advance */
    double strings;             /* provenance strings: scene text, configuration, equations [bytes] */
    double meta;                /* the file's metadata [bytes] (model in cost.c) */
    double file;                /* the output file [bytes]: meta and every dataset's chunks */
    double journal;             /* a sweep's journal TARGET.resume while it runs [bytes] (0: none) */
    double disk;                /* file + journal: what the target's file system must hold [bytes] */
    double free_disk;           /* free there for this user (statvfs f_bavail) [bytes]; NAN: unknown (a file
                                   system that reports no blocks, e.g. /proc) */
    double mem_pack;            /* memory of a member packed for the journal (or the serial executor) [bytes] */
    double mem;                 /* memory at the peak [bytes]: every table's mem and mem_pack */
    double mem_avail;           /* MemAvailable of /proc/meminfo [bytes], NAN: unknown */
};

/* What a scene will write and hold (makes its plan, runs nothing): `chaoslab run --dry-run`. */
enum cl_status cl_cost_scene(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_cost *c,
                             struct cl_error *e);
/* CL_ERR_USAGE (exit 2) with one message naming the keys when the file and journal exceed the
 * free space of the target's file system, or the memory what is available; else CL_OK. */
enum cl_status cl_cost_check(const struct cl_cost *c, const struct cl_scene *sc, struct cl_error *e);
/* Bytes in whole chunks: ceil(rows/block) x block x ncol x 8. */
double cl_cost_chunked(double rows, int ncol, size_t block);
/* "74.3 kB", "56.0 GB" (decimal units: 1 kB = 1000 bytes). */
void cl_cost_human(double bytes, char *buf, size_t len);
/* The datasets whose rows are not known before the run, as a list: "/section", "/section and /failures",
 * "/section, /bifurcation and /failures" ("" when every count is known). */
void cl_cost_unknown(const struct cl_cost *c, char *buf, size_t len);

/* ===== Work-precision studies (precision.c) ===== */

#define CL_PRECISION_MAX 256

struct cl_precision_opts {
    int nruns;                                 /* configurations */
    const struct cl_method *methods[CL_PRECISION_MAX];
    const char *names[CL_PRECISION_MAX];       /* each run's method as requested (name or alias; not
                                                  owned); NULL: the method's name */
    double values[CL_PRECISION_MAX];           /* tolerance (rtol = atol), or dt when fixed */
    int fixed[CL_PRECISION_MAX];               /* 1: values[] is a fixed step */
    int controllers[CL_PRECISION_MAX];         /* enum cl_controller of each run (CL_CTRL_NONE: non-ERK, fixed) */
    int relax[CL_PRECISION_MAX];               /* 1: the run uses relaxation RK (a method named NAME+relaxation;
                                                  default 0) */
    double soderlind[5];                       /* parameters of CL_CTRL_SODERLIND runs */
    int by_controller;                         /* 1: the study compares controllers (rows name them) */
    int repeats;                               /* timed repeats, interleaved (default 5) */
    double ref_tol;                            /* reference tolerance (default 1e-13) */
    double ref_agree;                          /* horizon: references agree to this (default 1e-9) */
    cl_progress_fn progress;
    void *progress_user;
    const volatile sig_atomic_t *interrupt;    /* nonzero: stop at the next RHS evaluation (NULL: never) */
};

struct cl_precision_run {
    const struct cl_method *method;
    char name[64];              /* the method as requested: its name or alias */
    double tol;                 /* rtol = atol, or dt */
    int fixed;
    int controller;             /* enum cl_controller */
    int failed;                 /* 1: the run failed (why) */
    char why[256];
    double wall, wall_min, wall_max; /* median, min, max over the repeats [s] */
    struct cl_stats stats;
    double err_end, err_max;    /* max-norm state error at the horizon, and max over the outputs up to it */
    double max_de;              /* max |E - E0| / |E0| over the outputs (|E - E0| when E0 = 0); where
                                   effects do work, the balance max |E - E0 - W| [J] (W integrated) */
    double floor;               /* rhs_evals x measured RHS cost [s] */
    int resolved;               /* err_max above the reference's own error */
    double sect_err;            /* section scenes: max |dt|, |dx| of the crossings up to the horizon, matched in time */
    long sect_count;            /* crossings compared */
    long sect_missed;           /* crossings without a partner (either run) */
};

struct cl_precision {
    int nruns, repeats;
    int by_controller;          /* 1: rows name their controller too */
    struct cl_precision_run runs[CL_PRECISION_MAX];
    double ref_error;           /* max |DOP853 - GSL rk8pd| at ref_tol up to the horizon */
    double ref_sect_error;      /* the same for the section points */
    long ref_sect_missed;       /* crossings the two references do not share */
    double horizon;             /* errors are measured up to this time */
    double rhs_ns;              /* one RHS evaluation [ns], tight loop */
};

/* Run the study on the scene's trajectory (its output times). */
enum cl_status cl_precision_study(const struct cl_scene *sc, const struct cl_precision_opts *po,
                                  struct cl_precision *out, struct cl_error *e);

/* Whether path can be written (not a directory, in a writable directory), before any work. */
enum cl_status cl_output_check(const char *path, struct cl_error *e);

/* Write /precision (temporary file, renamed into place): one row per run that did not fail; its
 * attribute "methods" lists the runs' methods as requested, each once, in the order of the runs,
 * and column method_index is the row's method in that list (0-based). */
enum cl_status cl_precision_write(const char *path, const struct cl_scene *sc, const struct cl_precision *p,
                                  struct cl_error *e);


/* A result file opened for drawing (output/frames.c): its scene re-created from the stored text and
 * the resolved configuration (so nothing but the run writes it), and /trajectory in memory. */
struct cl_draw_file {
    char path[CL_PATH_MAX];
    char label[CL_NAME_MAX + 256];    /* the system's name, and the scene's file name for a system
                                         written in the scene ("lagrangian: double_pendulum.ini") */
    struct cl_scene *sc;              /* the re-created scene (owned) */
    const struct cl_drawing *dr;      /* sc->sys->drawing */
    long nrows;                       /* rows of /trajectory */
    int ncol;                         /* its columns */
    double *rows;                     /* nrows x ncol, row-major (owned) */
    int ycol[CL_MAX_DIM];             /* the column of each state variable (t is column 0) */
};
/* Open path for drawing. Exit-2 errors (CL_ERR_USAGE) name the file: no /trajectory, a sweep,
 * a system without a drawing; CL_ERR_IO when it cannot be read. Free with cl_frames_close. */
enum cl_status cl_frames_open(const char *path, struct cl_draw_file *df, struct cl_error *e);
void cl_frames_close(struct cl_draw_file *df); /* accepts a closed or zeroed one */

/* What to draw of a file (cl_frames_write). */
struct cl_draw_opts {
    double from, to;   /* time window [time unit]; NAN: the first, last time of /trajectory */
    int frames;        /* frames, evenly spaced in time (rows nearest to them; default 200) */
    double trace;      /* the path of the last trace time units behind each bob, fading (0: none;
                          a still: the whole window, not faded) */
    int still;         /* 1: one frame at `from` with the bobs' paths over the window and the
                          parameter list (scripts/gnuplot/geometry.gp); 0: an animation (scripts/gnuplot/animate.gp) */
};
/* What cl_frames_write wrote. */
struct cl_draw_summary {
    int frames;        /* frames written (fewer than asked when the window has fewer rows) */
    double from, to;   /* times of the first and last frame */
    double trace;      /* the trace length used */
    double extent[4];  /* xmin, xmax, ymin, ymax of every point over the window */
};
/* Write df's frames for the gnuplot scripts: data, a gnuplot datablock $F<i> per frame i = 0, 1,
 * ... holding up to five blocks (the kinds the drawing has, in the order rods, springs, traces,
 * pivots, bobs; rows x y [rgb] [name]; two blank lines between blocks), and vars (gnuplot
 * assignments: nframes, the blocks' places b_rods ... b_bobs (-1: none), the frame times T[],
 * the square view, the labels; a still also params and state, its lists of values). */
enum cl_status cl_frames_write(const struct cl_draw_file *df, const struct cl_draw_opts *o, FILE *data, FILE *vars,
                             struct cl_draw_summary *sum, struct cl_error *e);
/* Write s to f as a gnuplot single-quoted string: gnuplot substitutes nothing inside one (no
 * `command`, no @macro), a ' is written ''; a control character becomes a space, except that
 * with lines = 1 a newline becomes ' . "\n" . ' (the string continues on the next line). Every
 * text from a scene or a result file reaches gnuplot through this (frames.c: the frames' variables;
 * a command line's -e variables are quoted by the CLI's cl_cli_gp_assign). */
void cl_frames_gp_quote(FILE *f, const char *s, int lines);

/* Version strings (output/provenance.c, which also writes them into every file). */
const char *cl_version(void);          /* "0.1.0 (git abc123)" */
const char *cl_versions_libs(void);    /* "SUNDIALS 6.4.1, GSL 2.7.1, HDF5 1.10.8" */
const char *cl_sym_version(void);      /* "1.8.6": GiNaC, which derives a scene's own system (system/user/symbolic.cc) */

#endif /* CHAOSLAB_H */