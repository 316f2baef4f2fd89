/* system.h - the system family's own header: what a system file (built-in or written in a scene) uses
 * besides what chaoslab.h gives the commands: the system instance, parameters and effects, the scene
 * entries a factory reads, the built-in factories' create and destroy, the model (model.h), surfaces
 * (surface.h), the drawing (draw.h) and expressions with variables (expr.h). */
#ifndef CL_SYSTEM_H
#define CL_SYSTEM_H

#include "expr.h"
#include "system/draw.h"
#include "system/model.h"
#include "system/surface.h"

/* ===== The system instance ===== */

/* A system INSTANCE: made by its factory (struct cl_system_factory) from a scene, read-only after
 * creation and shared by every thread of a run (the commands see it through cl_system_describe,
 * chaoslab.h). Every callback receives ctx, the instance's own data (for a system built from scene
 * text: its compiled equations; built-ins: NULL), as its last argument and must not modify it. */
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

/* ===== Parameters and effects ===== */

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

int cl_system_nparams(const struct cl_system *sys);

/* ===== What a factory reads and makes (system.c, registry.c) ===== */

/* One "key = value" of a scene, as read (before the key table is applied). */
struct cl_scene_entry {
    char key[128];        /* group.key */
    char value[2048];     /* trimmed value text (continuation lines joined with a space) */
    int line;             /* line in the scene file; 0 for --set */
    int used;             /* nonzero once a key (or a factory) has taken the entry */
};

/* The built-in factories' create and destroy: an instance is a heap copy of f->builtin. */
struct cl_system *cl_system_builtin_create(const struct cl_system_factory *f, struct cl_scene_entry *ent,
                                           int n, const char *path, struct cl_error *e);
void cl_system_builtin_destroy(struct cl_system *sys);
/* The factory of system name (registry.c); NULL when not found. */
const struct cl_system_factory *cl_registry_factory(const char *name);

/* GiNaC's version ("1.8.6"), which derives a scene's own system (system/user/symbolic.cc), for the
 * provenance beside the other versions (chaoslab.h). */
const char *cl_sym_version(void);

#endif /* CL_SYSTEM_H */
