/* user.h - what the systems a scene defines share: reading their names, parameters, effects and
 * expressions from the scene's entries (read.c), the derivation (symbolic.h), the compiled code
 * (compiled.h) bound to the system's callbacks (bind.c), the drawing (draw.c), and the instance
 * the factories of ode.c and lagrangian.c return. */
#ifndef CL_SYSTEM_USER_H
#define CL_SYSTEM_USER_H

#include "util.h"
#include "system/user/compiled.h"
#include "system/user/symbolic.h"

#define CL_USER_NAME 64        /* longest name + 1 */
#define CL_USER_EXPRS 64       /* expressions of one system */
#define CL_USER_NODES 4096     /* nodes of one expression */
#define CL_USER_NAMES (CL_MAX_DIM + 1 + CL_MAX_PARAMS + CL_MAX_EFFECTS * CL_MAX_EFFECT_PARAMS)

/* An expression read from the scene, with where it was. */
struct cl_user_expr {
    const struct cl_scene_entry *ent;
    struct cl_expr_node *nodes; /* owned */
    int root;
};

typedef int (*cl_u_rhs_fn)(double, const double *, double *, const double *);
typedef void (*cl_u_jac_fn)(double, const double *, double *, const double *);
typedef double (*cl_u_energy_fn)(const double *, const double *);
typedef void (*cl_u_grad_fn)(const double *, double *, const double *);
typedef int (*cl_u_mb_fn)(double, const double *, const double *, double *, double *);
typedef void (*cl_u_dmb_fn)(double, const double *, const double *, double *, double *);
typedef void (*cl_u_erhs_fn)(double, const double *, double *, const double *, const double *);
typedef double (*cl_u_epower_fn)(double, const double *, const double *, const double *);
typedef double (*cl_u_eenergy_fn)(const double *, const double *, const double *);
typedef void (*cl_u_egrad_fn)(const double *, double *, const double *, const double *);
typedef void (*cl_u_eg_fn)(double, const double *, const double *, const double *, double *);

/* What the scene says about the system (read.c): its state, parameters, effects and expressions. */
struct cl_user_read {
    int dim, ncoord;
    char state[CL_MAX_DIM][CL_USER_NAME];
    const char *state_ptr[CL_MAX_DIM], *unit_ptr[CL_MAX_DIM];
    double initial[CL_MAX_DIM];
    int rate_of[CL_MAX_DIM];
    const struct cl_scene_entry *state_ent[CL_MAX_DIM]; /* the entry that declared each (or NULL) */
    int np;
    char pname[CL_MAX_PARAMS][CL_USER_NAME];
    struct cl_param params[CL_MAX_PARAMS + 1];
    int neff;                               /* declared effects ([effect.NAME]) */
    char ename[CL_MAX_EFFECTS][CL_USER_NAME];
    int eon[CL_MAX_EFFECTS];                /* switched on in the scene */
    int neparam[CL_MAX_EFFECTS];
    char epname[CL_MAX_EFFECTS][CL_MAX_EFFECT_PARAMS][CL_USER_NAME];
    struct cl_param eparams[CL_MAX_EFFECTS][CL_MAX_EFFECT_PARAMS + 1];
    /* the names expressions may use: the state, t, parameters, effect parameters */
    int nnames;
    struct cl_sym_name names[CL_USER_NAMES];
    const char *name_str[CL_USER_NAMES];
    const struct cl_scene_entry *eparam_ent[CL_USER_NAMES];
    int nexpr;
    struct cl_user_expr expr[CL_USER_EXPRS];
    struct cl_sym_system sym;
    struct cl_sym_effect symeff[CL_MAX_EFFECTS];
    int effect_expr_from[CL_MAX_EFFECTS], effect_expr_to[CL_MAX_EFFECTS]; /* expr[] ranges */
    char doc[256];                          /* sys.doc, written by the factory */
    char sunit[CL_MAX_DIM][40], punit[CL_MAX_PARAMS][40]; /* [units] of the state and parameters */
    char eunit[40];                         /* [units] energy = ... ("" unknown) */
    int angles_declared;                    /* 1: the scene has angles = ... (then only those are angles, none
                                               inferred; "none": no angle); default 0 */
    int angle[CL_MAX_DIM];                  /* enum cl_angle of each state variable (sys.angles): declared by
                                               [lagrangian] or [ode] angles = ... (cl_user_read_angles), else
                                               inferred by the derivation (bind.c); default CL_ANGLE_NONE */
};

/* One declared effect's compiled functions (bind.c): the ctx of its struct cl_effect. */
struct cl_user_effect {
    const struct cl_user *u;                /* the system (its mass matrix: massmatrix.c) */
    cl_u_erhs_fn rhs, jac;
    cl_u_epower_fn power;
    cl_u_eenergy_fn energy;
    cl_u_egrad_fn grad;
    cl_u_eg_fn g, dg;
};

/* The derived and compiled system, bound to the callbacks of struct cl_system (bind.c). */
struct cl_user_bind {
    struct cl_compiled code;
    double derive_seconds;                  /* s, cl_sym_derive's wall time */
    int general, has_energy;
    cl_u_rhs_fn rhs;
    cl_u_jac_fn jac;
    cl_u_energy_fn energy;
    cl_u_grad_fn grad;
    cl_u_mb_fn mb;
    cl_u_dmb_fn dmb;
    int ecompiled[CL_MAX_EFFECTS];          /* index among the compiled effects, or -1 */
    char edoc[CL_MAX_EFFECTS][200];
    struct cl_user_effect eff[CL_MAX_EFFECTS]; /* by declared effect */
    struct cl_effect effects[CL_MAX_EFFECTS + 1];
    char *equations;                        /* readable derived equations (owned) */
    char not_sep[200], code_note[600];
};

/* The drawing (draw.c): the point masses, then the points of [draw] (cl_user_read_draw). */
struct cl_user_draw {
    int ndraw;                              /* drawn points (0: the system has no drawing) */
    char draw_name[CL_DRAW_MAX][CL_USER_NAME];
    const char *draw_name_ptr[CL_DRAW_MAX];
    char *draw_text[CL_DRAW_MAX][2];        /* each point's x and y expressions (owned) */
    enum cl_draw_kind draw_kind[CL_DRAW_MAX]; /* a pivot when its position uses neither the state nor t */
    int ndlinks;
    struct cl_draw_link draw_links[2 * CL_DRAW_MAX]; /* draw.rods, then draw.springs */
    char draw_unit[40];                     /* draw.unit ("" unknown) */
    struct cl_drawing drawing;              /* sys.drawing when ndraw > 0 */
};

/* A system instance made from scene text. sys comes first: the factories hand out &u->sys. */
struct cl_user {
    struct cl_system sys;
    const char *path;                       /* the scene, for messages */
    enum cl_sym_kind kind;
    struct cl_user_read read;
    struct cl_user_bind bind;
    struct cl_user_draw draw;
};

/* The callbacks of a system whose equations stay implicit (general: M q'' = b with a
 * non-diagonal mass matrix): a factory's own, handed to cl_user_finish. ctx is the struct
 * cl_user for rhs and jac, the effect's struct cl_user_effect for effect_rhs and effect_jac. */
struct cl_user_ops {
    int (*rhs)(double t, const double *y, double *f, const double *p, const void *ctx);
    void (*jac)(double t, const double *y, double *J, const double *p, const void *ctx);
    void (*effect_rhs)(double t, const double *y, double *f, const double *p, const double *q, const void *ctx);
    void (*effect_jac)(double t, const double *y, double *J, const double *p, const double *q, const void *ctx);
};

/* A new instance of kind for the scene path; NULL (e filled) when out of memory. */
struct cl_user *cl_user_new(enum cl_sym_kind kind, const char *name, const char *path, struct cl_error *e);
/* "PATH:LINE" of an entry ("--set" for line 0) into buf. */
const char *cl_user_where(const struct cl_user *u, const struct cl_scene_entry *en, char *buf, size_t len);
/* Check that name can name a coordinate, state variable or parameter: an identifier, not a C
 * keyword, a function name or pi, e, t. Returns 0, or -1 with why. */
int cl_user_check_name(const char *name, char *why, size_t len);
/* Add a state variable (in state order). */
enum cl_status cl_user_add_state(struct cl_user *u, const char *name, const struct cl_scene_entry *en,
                                 struct cl_error *e);
/* Read parameters.*, effects.* and effect.NAME.* (the latter with effect_key(u, effect, key,
 * &slot) saying where a key of [effect.NAME] goes: 0 R, 1 V, 2 + i term i, -1 unknown key), and
 * check initial.* names the state. Marks effect.* used. */
enum cl_status cl_user_read_common(struct cl_user *u, struct cl_scene_entry *ent, int n,
                                   int (*effect_key)(const struct cl_user *u, const char *key, char *why, size_t len),
                                   struct cl_error *e);
/* Parse en's value into a tree over the names; returns its expr slot or -1 (e filled). */
int cl_user_parse(struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e);
/* The tree of expr slot i as symbolic.h wants it (root -1 for i < 0). */
struct cl_sym_expr cl_user_tree(const struct cl_user *u, int i);
/* After the factory filled u->read.sym (but not its names and effects): resolve effect
 * parameters, derive, compile, load and fill u->sys. general: the callbacks when the derivation
 * leaves the equations implicit (NULL: the factory's systems never do). */
enum cl_status cl_user_finish(struct cl_user *u, const struct cl_user_ops *general, struct cl_error *e);
/* Each effect parameter to the one effect whose expressions use it (read.c, for cl_user_finish). */
enum cl_status cl_user_read_owners(struct cl_user *u, struct cl_error *e);
/* CL_OK when the scene's n entries give initial.NAME; else e filled: "WHERE: initial.NAME:
 * missing (why)", WHERE the entry at. */
enum cl_status cl_user_need_initial(const struct cl_user *u, const struct cl_scene_entry *ent, int n, const char *name,
                                    const struct cl_scene_entry *at, const char *why, struct cl_error *e);
/* The message "WHERE: KEY: what" for entry en (NULL: the scene, "system"); returns CL_ERR_SCENE. */
enum cl_status cl_user_fail(const struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e,
                            const char *what);
/* The angles the entry en declares (lagrangian.angles, ode.angles: names separated by commas, or "none"),
 * each a coordinate of a Lagrangian or a state variable of an ODE, into u->read.angle (CL_ANGLE_DECLARED),
 * and u->read.angles_declared = 1: the declaration replaces the inference;
 * after the state is known. An unknown name is refused with the file, line and key. */
enum cl_status cl_user_read_angles(struct cl_user *u, const struct cl_scene_entry *en, struct cl_error *e);
/* 1 when key is group.REST (*rest then points at REST). */
int cl_user_prefixed(const char *key, const char *group, const char **rest);
/* 1 when s can be a unit (read.c says which characters). */
int cl_user_unit_ok(const char *s);
#define CL_USER_UNIT_WHY "expected a unit of at most 39 characters: letters, digits, spaces and / * ^ . - + ( ) % _ " \
                         "(UTF-8 signs such as \xc2\xb5 \xc2\xb0 \xce\xa9 too), e.g. "
/* Add a drawn point name at (x, y), expressions in the state, t and the parameters (ex, ey: the
 * entries they come from, for messages). */
enum cl_status cl_user_draw_point(struct cl_user *u, const char *name, const char *x, const char *y,
                                  const struct cl_scene_entry *ex, const struct cl_scene_entry *ey, struct cl_error *e);
/* Read the section [draw] (marking its entries used): NAME = x, y (a point), rods = a-b, ...,
 * springs = a-b, ..., unit = UNIT; then, when there is a point (a [draw] one or a point mass added
 * before), u->sys.drawing is the drawing. */
enum cl_status cl_user_read_draw(struct cl_user *u, struct cl_scene_entry *ent, int n, struct cl_error *e);
/* The factories' destroy. */
void cl_user_destroy(struct cl_system *sys);

#endif
