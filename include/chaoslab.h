/* chaoslab.h - the API of the command line: all that src/cli/ and src/main.c see of the library besides
 * src/cli/cli.h. No SUNDIALS type and no engine or analysis internals: what the library shares inside
 * itself is in each family's header beside its code (docs/manual/layout.md names every file).
 *
 * chaoslab turns a scene (an INI file: system, parameters, effects, initial state, integrator,
 * analyses) into an HDF5 file: scene -> model -> run loop -> analyses -> output file -> figures.
 * Functions return enum cl_status and fill a caller-owned struct cl_error. Units are SI unless a
 * field says otherwise. */
#ifndef CHAOSLAB_H
#define CHAOSLAB_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

/* ===== Status and errors (status.c) ===== */

/* X(code, exit status, description): one list, expanded into the enum and cl_status_name() (src/util.h). */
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

int cl_status_exit_code(enum cl_status s); /* 0 ok, 1 run failed, 2 bad usage or scene */
/* Fill e with code and a formatted message; returns code. */
enum cl_status cl_error_set(struct cl_error *e, enum cl_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Where the library's notes go (a slow compilation, a fallback taken): one line each, without the
 * program name; dropped until main sets a sink. */
typedef void (*cl_note_fn)(const char *line);
void cl_note_set(cl_note_fn sink);

/* ===== Constant expressions (expr.c) ===== */

/* Evaluate a constant expression: numbers, pi, e, + - * / ^, parentheses, and the functions
 * sqrt sin cos tan exp log abs. Returns 0 and sets *out, or -1 with a reason in why[why_len]. */
int cl_expr_eval(const char *text, double *out, char *why, size_t why_len);
/* x in the fewest significant digits (15 to 17) that read back as x; returns buf (len >= 32). */
const char *cl_expr_format(double x, char *buf, size_t len);

/* ===== Systems and their keys (system/system.c, registry.c) ===== */

#define CL_MAX_DIM 8            /* largest state dimension of any system */
#define CL_MAX_PARAMS 16        /* largest parameter count of any system */
#define CL_MAX_EFFECTS 4        /* largest effect count of any system */
#define CL_MAX_EFFECT_PARAMS 4  /* largest parameter count of any effect */

struct cl_system;       /* a system instance, made by its factory from a scene (src/system/system.h) */
struct cl_param;        /* a parameter's bound (src/system/system.h) */
struct cl_drawing;      /* how a system is drawn (src/system/draw.h) */
struct cl_scene_entry;  /* one "key = value" of a scene, as a factory reads it (src/system/system.h) */

/* What `list`, `show` and the summary say of a system (cl_system_describe). */
struct cl_system_about {
    const char *name;               /* scene value system = <name> */
    const char *doc;                /* one line, with the thesis reference */
    int dim;                        /* state dimension, <= CL_MAX_DIM */
    const char *const *state_names; /* dim names: scene keys initial.<name>, column names */
    const char *time_name;          /* the independent variable ("t", "x") */
    int has_energy;                 /* 1: a conserved energy E (energy columns, relaxation) */
    int has_grad;                   /* 1: E's gradient too (relaxation needs it) */
    int has_effects;                /* 1: optional effects (effects.<name>) */
    int separable;                  /* 1: H = T(v) + V(t, q): the symplectic methods apply */
    const char *not_separable;      /* why not, after "system <name> " (NULL: "is not declared separable") */
    const char *equations;          /* from scene text: its derived equations, one a line (NULL: built-in) */
    const char *code_note;          /* how its code was made: "compiled by ... in 0.15 s" (NULL: built-in) */
    int names_angles;               /* 1: the system says which states are angles (scene text: declared or
                                       inferred); 0: a built-in's, by unit "rad" (cl_system_angle) */
};
void cl_system_describe(const struct cl_system *sys, struct cl_system_about *about);
/* The unit of energy and of the work W: "J" unless the system says otherwise. */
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

/* Makes system instances by name, reading the scene's entries (a system can be defined by scene text). */
struct cl_system_factory {
    const char *name;                /* scene value system = <name> */
    const char *doc;                 /* one line */
    const struct cl_system *builtin; /* the instance for `list` and --help; NULL: only from scene text */
    /* An instance from the scene's n entries (messages "PATH:LINE: KEY: ..."); NULL with e filled. */
    struct cl_system *(*create)(const struct cl_system_factory *f, struct cl_scene_entry *ent, int n,
                                const char *path, struct cl_error *e);
    void (*destroy)(struct cl_system *sys); /* frees an instance create made; accepts NULL */
};

/* The keys a system adds to a scene, in the order of --help and the config dump: parameters.*,
 * initial.*, then every effects.<name> followed by its effects.<param>. */
enum cl_syskey_kind { CL_SK_PARAM, CL_SK_INITIAL, CL_SK_EFFECT, CL_SK_EFFECT_PARAM };
struct cl_syskey {
    char name[96];                 /* full scene key, e.g. "parameters.k" */
    enum cl_syskey_kind kind;
    const char *unit;              /* SI unit ("" for an effect switch) */
    double def;                    /* default value (effect switch: 0 = off) */
    const char *doc;               /* one line */
    const struct cl_param *param;  /* CL_SK_PARAM, CL_SK_EFFECT_PARAM: its bound etc.; else NULL */
    int i, j;                      /* its place in struct cl_scene: param[i], initial[i], effect_on[i],
                                      effect_param[i][j] */
};
/* Call fn for every key of sys, in order; returns fn's first nonzero result (0: none). */
int cl_system_keys(const struct cl_system *sys, int (*fn)(const struct cl_syskey *k, void *user), void *user);

extern const struct cl_system_factory *const cl_system_factories[]; /* NULL-terminated (registry.c) */
/* The built-in instance of system name; NULL when not found. */
const struct cl_system *cl_registry_system(const char *name);

/* ===== Methods and step controllers (engine/methods.c, registry.c) ===== */

/* What a method can do, asked with cl_method_can. */
enum cl_method_cap {
    CL_CAP_ADAPTIVE,       /* adaptive steps with rtol/atol */
    CL_CAP_FIXED_STEP,     /* fixed steps integrator.dt */
    CL_CAP_CROSSINGS,      /* finds crossings of surfaces (section, bifurcation) */
    CL_CAP_ROOT_FINDING,   /* crossings by a root finder (else step-end sign changes) */
    CL_CAP_JACOBIAN,       /* uses the Jacobian (Newton iteration) */
    CL_CAP_MULTISTEP,      /* multistep, variable order */
    CL_CAP_EMBEDDED,       /* an embedded error estimate (p > 0) */
    CL_CAP_DENSE_OUTPUT,   /* an interpolant between step ends (dense_degree > 0) */
    CL_CAP_SYMPLECTIC,     /* symplectic partitioned RK: fixed steps, separable systems only */
    CL_CAP_RELAXATION,     /* integrator.relaxation is possible */
    CL_CAP_ERK_TABLE,      /* an explicit Runge-Kutta table that ARKODE runs */
    CL_CAP_CONTROLLER,     /* takes integrator.controller */
    CL_CAP_STABILITY_LIMIT /* takes integrator.stability */
};

struct cl_method; /* a row of the method table: what running it needs (src/engine/methods.h) */

/* What `list` and the summary say of a method (cl_method_describe). */
struct cl_method_about {
    const char *name;   /* scene value integrator.method */
    const char *alias;  /* short alias, or NULL */
    const char *former; /* a former name, still accepted (`list`: "alias of NAME"), or NULL */
    int q, p, stages;   /* order (multistep: highest), embedding order (0: none), stages */
    const char *doc;    /* one line, with the reference */
};
void cl_method_describe(const struct cl_method *m, struct cl_method_about *about);
/* 1 if method m can do cap, else 0. */
int cl_method_can(const struct cl_method *m, enum cl_method_cap cap);
/* The name of the engine that runs m ("arkode_erk", "cvode", "gsl", "arkode_sprk"). */
const char *cl_method_engine_name(const struct cl_method *m);

/* integrator.controller of the methods with CL_CAP_CONTROLLER (CL_CTRL_NONE: the engine's own). */
enum cl_controller { CL_CTRL_NONE /* "default" */, CL_CTRL_PID, CL_CTRL_PI, CL_CTRL_I, CL_CTRL_EXPGUS, CL_CTRL_IMPGUS,
                     CL_CTRL_IMEXGUS, CL_CTRL_SODERLIND };
#define CL_CTRL_DEFAULT CL_CTRL_NONE /* integrator.controller = auto */
/* The name of enum cl_controller c, or "?" outside the enum. */
const char *cl_controller_name(int c);
/* The enum cl_controller of name, or -1. */
int cl_controller_find(const char *name);

/* The method named name (its name, alias or former name); NULL when not found. */
const struct cl_method *cl_registry_method(const char *name);
/* The i-th method of the table, in `list` order; NULL past the last. */
const struct cl_method *cl_registry_method_at(int i);
/* Comma-separated list of the methods, each by its alias or else its name (static buffer). */
const char *cl_registry_method_list(void);

/* ===== Scenes: keys, fields, loading (scene/) ===== */

enum cl_type { CL_T_DOUBLE, CL_T_LONG, CL_T_STRING, CL_T_BOOL, CL_T_CHOICE };

/* One entry of the scene key table, which drives parsing, defaults, --help, `list` and the file's
 * provenance (system keys come from the system: cl_system_keys). */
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

/* A linear surface a . x = c over the state, crossed in a direction (system/surface.c). */
struct cl_surface {
    double a[CL_MAX_DIM]; /* coefficients over the state names */
    double c;             /* right-hand side */
    int direction;        /* +1 up (a.x increasing), -1 down, 0 both */
    char text[128];       /* as written in the scene, e.g. "gamma - theta = 0" */
    int kinematic;        /* 1: a touches only kinematic rows (rate_of) (default 0) */
};
struct cl_scene_derived; /* a value that is an expression of other keys (src/scene/scene_int.h) */


struct cl_scene {
    char path[CL_PATH_MAX];          /* scene file as given ("-" for none) */
    char *text;                      /* scene file text, owned */
    char system[CL_NAME_MAX];        /* system name (default spring_pendulum) */
    const struct cl_system *sys;     /* the system instance, owned (shared by member copies) */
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
    char controller[16];             /* integrator.controller (default auto) */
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
    int has_bifurcation;             /* 1: a bifurcation surface is given */
    int bifurcation_record[CL_MAX_DIM + 1]; /* state indices recorded at bifurcation crossings (dim: the time) */
    int bifurcation_nrecord;         /* entries of bifurcation_record */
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
    int chaos_mask;                  /* resolved: the indicators' bits (analysis/chaos.c; 0 = none) */
    long chaos_vectors;              /* chaos.vectors: deviation vectors (default 2; SALI and GALI need >= 2) */
    double chaos_tau;                /* chaos.tau: renormalisation interval [s] (default 1) */
    long chaos_seed;                 /* chaos.seed: seed of the random orthonormal initial vectors (default 1) */
    int chaos_series;                /* chaos.series: 1 writes /chaos_series (default off) */
    int verify;                      /* verify.on: every member integrated again and compared (default off) */
    char verify_method[CL_NAME_MAX]; /* verify.method: the reference's method, or auto (default auto) */
    double verify_threshold;         /* verify.threshold: state difference that ends the trust horizon
                                        [state units] (default 1e-6) */
    int verify_relative;             /* verify.relative: 1 makes verify.threshold relative to max(1, max |x_ref|)
                                        [1] (default off) */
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

/* "KEY1 x KEY2" (sep " x ") or the like: the swept keys, or their texts (texts = 1), joined by sep. */
void cl_scene_sweep_join(const struct cl_scene *sc, int texts, const char *sep, char *buf, size_t len);
/* Read and check a scene file plus --set overrides ("group.key=value"). On error e->msg is
 * "SCENE:LINE: KEY: what is wrong (expected ...)". Free with cl_scene_free. */
enum cl_status cl_scene_load(struct cl_scene *sc, const char *path, const char *const *sets,
                             int nsets, struct cl_error *e);
/* The same from text in memory (name stands for the file in messages; output/frames.c re-creates a
 * result's scene with it); text need not end in NUL. */
enum cl_status cl_scene_load_text(struct cl_scene *sc, const char *name, const char *text, size_t len,
                                  const char *const *sets, int nsets, struct cl_error *e);
void cl_scene_free(struct cl_scene *sc);
void cl_scene_print_keys(FILE *f); /* the key table, for --help */

/* ===== The analyses' datasets and figures, for `list` and `plot` (registry.c) ===== */

/* A dataset and its columns, as `list` prints them. */
struct cl_doc_row {
    const char *name; /* "/section" */
    const char *text; /* "t, state, direction ..." (a line after the first continues it) */
};
/* What a figure needs besides its dataset (all bits of cl_figure.needs must hold). */
enum cl_figure_need {
    CL_FIG_ONE_RUN = 1 << 0,  /* one run, not a sweep */
    CL_FIG_SWEEP = 1 << 1,    /* a sweep: the datasets start with the swept key */
    CL_FIG_ENERGY = 1 << 2,   /* /trajectory has an energy column */
    CL_FIG_SPECTRUM = 1 << 3, /* /lyapunov has two exponents or more */
    CL_FIG_GRID2 = 1 << 4,    /* a sweep of two keys: the datasets start with both (a map) */
    CL_FIG_NOGRID = 1 << 5,   /* implied by every figure without CL_FIG_GRID2 */
    CL_FIG_DRAWING = 1 << 6,  /* a system with a drawing */
};
/* A figure `chaoslab plot` makes from a dataset. */
struct cl_figure {
    const char *dataset; /* the dataset the figure is drawn from; NULL ends a list */
    const char *script;  /* gnuplot script in the scripts folder */
    const char *suffix;  /* DIR/STEM_SUFFIX.png */
    unsigned needs;      /* enum cl_figure_need bits, all required; 0 = the dataset alone */
    const char *doc;     /* what it shows */
};
/* `chaoslab list --columns`: one column of a dataset. A column name in capitals stands for several: KEY each
 * swept key (the first columns of every dataset, dataset "*"), STATE each state variable, RECORD each coordinate
 * of bifurcation.record; a capital suffix counts, lambda_I = lambda_1, lambda_2, ... */
struct cl_column_doc {
    const char *dataset; /* "/trajectory", "*": every dataset; NULL ends a list */
    const char *column;  /* its name, as the dataset's `columns` attribute has it, or a pattern as above */
    const char *unit;    /* its unit, or how it is found ("the state's") */
    const char *text;    /* what it holds */
};
/* The i-th column of every dataset chaoslab writes (the analyses' in registry order, then /failures and
 * /precision); 0 past the last. */
int cl_registry_column_doc(int i, struct cl_column_doc *row);
/* The columns of /failures (run_scene.c) and of /precision (precision.c), {NULL}-ended. */
extern const struct cl_column_doc cl_run_scene_failures_doc[];
extern const struct cl_column_doc cl_precision_columns_doc[];

/* The i-th analysis: its name, `list` text (NULL: not listed), datasets and figures ({NULL}-ended, or
 * NULL). 0 past the last. */
int cl_registry_analysis_docs(int i, const char **name, const char **doc, const struct cl_doc_row **outputs,
                              const struct cl_figure **figures);

/* ===== Runs: options, results, the integrator's counters (run_scene.c) ===== */

/* Integrator counters: of a run (struct cl_run_result) and of each run of a precision study. */
struct cl_stats {
    long steps;             /* accepted steps */
    long attempts;          /* step attempts */
    long failed;            /* error-test failures (rejected steps) */
    long conv_failed;       /* nonlinear solver convergence failures (CVODE) */
    long rhs_evals;         /* right-hand side evaluations */
    long jac_evals;         /* Jacobian evaluations (CVODE BDF) */
    long root_evals;        /* root-function evaluations (GSL: 0) */
    long crossings;         /* surface crossings returned (both directions) */
    long grazing;           /* roots rejected as tangencies (s' = 0) */
    long suspect;           /* GSL: steps where s' changed sign but s did not */
    double last_step;       /* size of the last step */
    long relax_fn_evals;    /* relaxation (0 without): energy evaluations */
    long relax_jac_evals;   /* its gradient evaluations */
    long relax_fails;       /* steps whose relaxation failed (then retried smaller) */
    long relax_bound_fails; /* of those: r outside [0.8, 1.2] */
    long relax_solve_fails; /* of those: the nonlinear solve for r failed */
    long relax_solve_iters; /* Newton iterations for r */
    long projections;       /* outputs projected onto E = E0 */
    long projection_iters;  /* Newton steps of those projections */
    int stab_checked;       /* 1: the steps were checked against the stability region (default 0) */
    long stab_limited;      /* step attempts the stability limit sized */
    long acc_limited;       /* those the error estimate sized; the two sum to attempts */
    double stab_first_t;    /* start of the first accepted step the stability limit sized [s] (NAN: none) */
    double stab_last_t;     /* end of the last one [s] (NAN: none) */
    double stab_time;       /* the time the accepted stability-sized steps cover [s] */
    double stab_span;       /* the time all accepted steps cover [s] */
    long stab_jac_evals;    /* Jacobians the check evaluated */
    long stab_eigen_solves; /* of those, eigenvalue solves */
    long interp_checks;     /* interpolated outputs checked against a re-integration with a stop there (default 0) */
    double interp_err;      /* max |x_interp - x_stop| over the state at those outputs [state units] */
    double interp_tols;     /* the same in tolerances: max |dx_i| / (rtol |x_i| + atol) [1] (0: fixed steps) */
};

/* What the analyses of a finished run report: summary lines `  LABEL     TEXT`, and named numbers. */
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
    double inner_wall;         /* wall time of integrations an analysis ran itself [s] (0: none) */
    const char *inner_what;    /* what they were: "the reference" (NULL: none) */
    char exact_points[128];    /* where the energy is checked: "outputs, crossings" ("": none) */
    const char *without_work;  /* why W is not integrated: "a Lyapunov analysis" (NULL: no analysis) */
};

struct cl_run_result {
    struct cl_stats stats;   /* integrator counters */
    int resumed;             /* sweep members taken from the journal of an earlier run (--resume) */
    double wall;             /* wall time of the integration [s] (median over repeats) */
    double wall_min, wall_max; /* over repeats [s] */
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
    struct cl_report report; /* what each analysis reports */
    char warnings[2048];     /* the scene's and the run's warnings, one per line ("" = none) */
};

struct cl_cost; /* what a run will write and hold (below) */

/* Progress: fraction done in [0, 1]; return nonzero to interrupt. */
typedef int (*cl_progress_fn)(double fraction, void *user);
/* Each output row (t, state..., energy, error), for tests. */
typedef void (*cl_sample_fn)(const double *row, int ncol, void *user);

struct cl_run_opts {
    const char *out_path;    /* output file; NULL: the scene's output.file */
    int repeats;             /* time the integration this many times (default 1) */
    int threads;             /* sweep members run in parallel on this many threads (0: all cores) */
    const char *executor;    /* sweep executor by name; NULL: the default */
    cl_progress_fn progress; /* may be NULL */
    void *progress_user;
    cl_sample_fn sample;     /* may be NULL */
    void *sample_user;
    const volatile sig_atomic_t *interrupt; /* nonzero: stop at the next RHS evaluation (NULL: never) */
    char *tmp_name;          /* if not NULL: the temporary file while it exists, else "" (for a signal handler) */
    size_t tmp_name_len;     /* its capacity (CL_PATH_MAX + 32 is enough) */
    int resume;              /* 1: a sweep continues from the journal (TARGET.resume) of a run that stopped */
    /* Called once with the estimated cost when it fits, before anything is written; may be NULL. */
    void (*on_cost)(const struct cl_cost *cost, void *user);
    void *cost_user;
    /* Called with one line (no newline) for what the run did beside its work; may be NULL. */
    void (*on_note)(const char *line, void *user);
    void *note_user;
};

/* Run a scene: integrate, write the HDF5 file to a temporary name beside the target, rename it into
 * place on success. */
enum cl_status cl_run_scene(const struct cl_scene *sc, const struct cl_run_opts *o,
                            struct cl_run_result *r, struct cl_error *e);
/* A worker process's part of `run` (cl_sweep_is_worker): integrate the members the collecting
 * process hands out, report, and wait to be released. */
enum cl_status cl_run_scene_serve(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_error *e);

/* ===== The processes of a sweep (sweep/sweep.c) ===== */

/* What a sweep's processes exchanged over the command. */
struct cl_sweep_processes {
    int processes;              /* processes of the run (1: this one only) */
    const char *processes_name; /* what the summary calls them ("... ranks") */
    const char *processes_attr; /* the file's root attribute that records their number */
    long members;               /* members received from the other processes */
    double bytes;               /* their packed size [bytes] */
    double seconds;             /* spent receiving and unpacking them [s] */
    double write_each;          /* mean time the collect took per member [s] */
};

/* Start the executor whose launcher started this process, if any; CL_OK, else a status with e set. */
enum cl_status cl_sweep_start(int *argc, char ***argv, struct cl_error *e);
void cl_sweep_stop(void);                    /* release the other processes and leave; no-op if none */
const char *cl_sweep_started(void);          /* the started executor's name (for cl_run_opts), or NULL */
int cl_sweep_is_worker(void);                /* 1: this process integrates members another hands out */
/* A worker that cannot take part: send e (NULL: idle) to the collecting process and wait to be
 * released. No-op in any other process. */
void cl_sweep_done(const struct cl_error *e);
void cl_sweep_stats(struct cl_sweep_processes *s);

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

#define CL_COST_TABLES 52 /* tables of an estimate (src/analysis/analysis.h checks it) */

struct cl_cost {
    char target[CL_PATH_MAX];   /* the output file */
    char dir[CL_PATH_MAX];      /* its directory (where the temporary file and the journal go too) */
    int members;                /* 1 without a sweep */
    int in_flight;              /* members whose rows are held at once */
    int running;                /* members integrated at once (threads) */
    int ntab;
    struct cl_cost_table tab[CL_COST_TABLES];
    int unknown;                /* datasets whose rows are not known in advance */
    double strings;             /* provenance strings: scene text, configuration, equations [bytes] */
    double meta;                /* the file's metadata [bytes] */
    double file;                /* the output file [bytes]: meta and every dataset's chunks */
    double journal;             /* a sweep's journal TARGET.resume while it runs [bytes] (0: none) */
    double disk;                /* file + journal: what the target's file system must hold [bytes] */
    double free_disk;           /* free there for this user [bytes]; NAN: unknown */
    double mem_pack;            /* memory of a member packed for the journal [bytes] */
    double mem;                 /* memory at the peak [bytes]: every table's mem and mem_pack */
    double mem_avail;           /* MemAvailable of /proc/meminfo [bytes], NAN: unknown */
};

/* What a scene will write and hold (makes its plan, runs nothing): `chaoslab run --dry-run`. */
enum cl_status cl_cost_scene(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_cost *c,
                             struct cl_error *e);
/* CL_ERR_USAGE with one message naming the keys when the file and journal exceed the free space,
 * or the memory what is available; else CL_OK. */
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
    const char *names[CL_PRECISION_MAX];       /* each run's method as requested, not owned (NULL: its name) */
    double values[CL_PRECISION_MAX];           /* tolerance (rtol = atol), or dt when fixed */
    int fixed[CL_PRECISION_MAX];               /* 1: values[] is a fixed step */
    int controllers[CL_PRECISION_MAX];         /* enum cl_controller of each run (CL_CTRL_NONE: non-ERK, fixed) */
    int relax[CL_PRECISION_MAX];               /* 1: the run uses relaxation RK (default 0) */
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
    int fixed;                  /* 1: tol is a fixed step */
    int controller;             /* enum cl_controller */
    int failed;                 /* 1: the run failed (why) */
    char why[256];
    double wall, wall_min, wall_max; /* median, min, max over the repeats [s] */
    struct cl_stats stats;
    double err_end, err_max;    /* max-norm state error at the horizon, and max over the outputs up to it */
    double max_de;              /* max |E - E0| / |E0| over the outputs (|E - E0| when E0 = 0); where
                                   effects do work, the balance max |E - E0 - W| [J] */
    double floor;               /* rhs_evals x measured RHS cost [s] */
    int resolved;               /* err_max above the reference's own error */
    double sect_err;            /* section scenes: max |dt|, |dx| of the crossings up to the horizon */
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
/* Write /precision (temporary file, renamed into place): a row per run that did not fail; attribute
 * "methods" lists the runs' methods once each, column method_index is the row's (0-based). */
enum cl_status cl_precision_write(const char *path, const struct cl_scene *sc, const struct cl_precision *p,
                                  struct cl_error *e);

/* ===== The result file: checking the target, reading it (output/file.c, output/hdf5_read.c) ===== */

/* Whether path can be written (not a directory, in a writable directory), before any work. */
enum cl_status cl_output_check(const char *path, struct cl_error *e);
/* `chaoslab dump`. */
enum cl_status cl_h5_dump(const char *path, const char *dataset, int binary, FILE *out, struct cl_error *e);
/* `chaoslab info`: the datasets (shape, columns, units, attributes) and the root attributes with their
 * units (attribute_units; "-": none printed); descriptions = 1: each root attribute's description too. */
enum cl_status cl_h5_info(const char *path, FILE *out, int descriptions, struct cl_error *e);
/* Print one attribute (cl_h5_attr_get_text) and a newline. */
enum cl_status cl_h5_print_attr(const char *path, const char *attr, FILE *out, struct cl_error *e);
/* Names of the datasets at the root, one per line, into buf. */
enum cl_status cl_h5_list(const char *path, char *buf, size_t len, struct cl_error *e);
/* One attribute, "NAME" of the root or "/DATASET/NAME", as one line into *text (malloc'ed): a string
 * (an array's elements separated by a space, a space inside one written as U+00B7, an empty one as
 * "-"), up to 64 integers, or a number as %.17g. CL_ERR_USAGE: no such dataset or attribute;
 * CL_ERR_IO: unreadable. */
enum cl_status cl_h5_attr_get_text(const char *path, const char *attr, char **text, struct cl_error *e);
/* A dataset's "columns" attribute as one line (names separated by a space; malloc'ed). */
enum cl_status cl_h5_columns(const char *path, const char *dataset, char **value, struct cl_error *e);

/* ===== Drawing a result file (output/frames.c) ===== */

/* A result file opened for drawing: its scene re-created from the stored text, /trajectory in memory. */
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
/* Open path for drawing: CL_ERR_USAGE (naming the file) without /trajectory, for a sweep or a system
 * without a drawing; CL_ERR_IO when unreadable. Free with cl_frames_close. */
enum cl_status cl_frames_open(const char *path, struct cl_draw_file *df, struct cl_error *e);
void cl_frames_close(struct cl_draw_file *df); /* accepts a closed or zeroed one */

/* What to draw of a file (cl_frames_write). */
struct cl_draw_opts {
    double from, to;   /* time window [time unit]; NAN: the first, last time of /trajectory */
    int frames;        /* frames, evenly spaced in time (rows nearest to them; default 200) */
    double trace;      /* the bobs' fading paths, this long [time unit] (0: none; a still: the window) */
    int still;         /* 1: one frame at `from` (geometry.gp); 0: an animation (animate.gp) (default 0) */
};
/* What cl_frames_write wrote. */
struct cl_draw_summary {
    int frames;        /* frames written (fewer than asked when the window has fewer rows) */
    double from, to;   /* times of the first and last frame */
    double trace;      /* the trace length used */
    double extent[4];  /* xmin, xmax, ymin, ymax of every point over the window */
};
/* Write df's frames for the gnuplot scripts: data, a datablock $F<i> per frame (blocks rods, springs,
 * traces, pivots, bobs), and vars (gnuplot assignments: nframes, the blocks' places b_rods ... b_bobs,
 * the frame times T[], the view, the labels; a still also params and state). */
enum cl_status cl_frames_write(const struct cl_draw_file *df, const struct cl_draw_opts *o, FILE *data, FILE *vars,
                             struct cl_draw_summary *sum, struct cl_error *e);

/* ===== Versions and the clock (output/provenance.c, util.c) ===== */

const char *cl_version(void);          /* "0.1.0 (git abc123)", also in every file */
const char *cl_versions_libs(void);    /* "SUNDIALS 6.4.1, GSL 2.7.1, HDF5 1.10.8" */
double cl_util_clock_now(void);        /* seconds on the monotonic clock, for wall times */

#endif /* CHAOSLAB_H */
