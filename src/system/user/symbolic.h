/* symbolic.h - the computer algebra behind the systems a scene defines (ode.c,
 * lagrangian.c): one C interface to symbolic.cc, which uses GiNaC 1.8 to build the
 * equations from expression trees (cl_expr_parse), differentiate them and print C for them
 * (cprint.cc).
 *
 * The generated C (one translation unit, compiled by compiled.c) defines, with y the state, p the
 * system parameters and q an effect's parameters:
 *   int    cl_u_rhs(double t, const double *y, double *f, const double *p)  f; 1 if not finite
 *   void   cl_u_jac(double t, const double *y, double *J, const double *p)  df/dy, row-major
 *   double cl_u_energy(const double *y, const double *p)                    if has_energy
 *   void   cl_u_grad(const double *y, double *g, const double *p)           dE/dy, if has_energy
 * and for the k-th enabled effect (k = 0, 1, ...):
 *   void   cl_u_eK_rhs(double t, const double *y, double *f, const double *p, const double *q)  adds
 *   void   cl_u_eK_jac(double t, const double *y, double *J, const double *p, const double *q)  adds
 *   double cl_u_eK_power(double t, const double *y, const double *p, const double *q)  if eff_power
 *   double cl_u_eK_energy(const double *y, const double *p, const double *q)           if eff_energy
 *   void   cl_u_eK_grad(const double *y, double *g, const double *p, const double *q)  adds; if eff_energy
 * For a Lagrangian whose mass matrix is not diagonal (general = 1), instead of the rhs and jac
 * functions (n coordinates, dim = 2n):
 *   int  cl_u_mb(double t, const double *y, const double *p, double *M, double *b)   M q'' = b
 *   void cl_u_dmb(double t, const double *y, const double *p, double *dM, double *db)
 *        dM[k n n + i n + j] = dM_ij/dy_k, db[k n + i] = db_i/dy_k, k < dim
 *   void cl_u_eK_g(double t, const double *y, const double *p, const double *q, double *g)
 *        the effect's generalized force (n), and cl_u_eK_dg(..., double *dg) dg[k n + i] = dg_i/dy_k
 * and the caller solves M q'' = b (massmatrix.c). */
#ifndef CL_SYMBOLIC_H
#define CL_SYMBOLIC_H

#ifdef __cplusplus
extern "C" {
#endif

#include "system/system.h"

enum cl_sym_kind { CL_SYM_ODE, CL_SYM_LAGRANGIAN };
enum cl_sym_role { CL_SYM_STATE, CL_SYM_TIME, CL_SYM_PARAM, CL_SYM_EPARAM };

/* A name the expressions may use: y[ix], t, p[ix] or q[ix] of effect eff. */
struct cl_sym_name {
    const char *name;
    enum cl_sym_role role;
    int ix;
    int eff; /* CL_SYM_EPARAM: the effect's index in cl_sym_system.eff */
};

/* An expression tree over cl_sym_system.names; root < 0: absent. */
struct cl_sym_expr {
    const struct cl_expr_node *nodes;
    int root;
};

/* An enabled effect. ODE: term[i] is added to dy_i/dt. Lagrangian: the generalized force
 * Q_i = term[i] (i < ncoord), minus dR/dq_dot_i of the Rayleigh function R, minus dV/dq_i of the
 * potential V (which adds to the energy). */
struct cl_sym_effect {
    const char *name;
    struct cl_sym_expr R, V;
    struct cl_sym_expr term[CL_MAX_DIM];
};

/* A point mass of a Lagrangian: T gains m |r'|^2 / 2 with r = (x, y, z) in the coordinates. */
struct cl_sym_mass {
    struct cl_sym_expr m, x, y, z;
};

struct cl_sym_system {
    enum cl_sym_kind kind;
    int dim;    /* state dimension */
    int ncoord; /* Lagrangian: coordinates q_i = y[2i], velocities y[2i + 1] (dim = 2 ncoord) */
    int nnames;
    const struct cl_sym_name *names;
    struct cl_sym_expr rhs[CL_MAX_DIM]; /* ODE: dy_i/dt */
    struct cl_sym_expr energy;          /* ODE: a conserved quantity, or absent */
    struct cl_sym_expr L, T, V;         /* Lagrangian: L; or T (or the masses) and V */
    int nmass;
    const struct cl_sym_mass *mass;
    int neff;
    const struct cl_sym_effect *eff;    /* the enabled effects only */
};

/* Bounds on a derivation: every derived expression (a velocity, an entry of the mass matrix or of a
 * Jacobian, ...) is measured as it is made and refused beyond CL_SYM_MAX_TERMS nodes of its tree
 * (realistic systems stay below a thousand: a chain of four pendulums has 801 at most, its mass
 * matrix's determinant 14819), the memory GiNaC allocates while deriving beyond CL_SYM_MAX_MB, and
 * the time it takes beyond CL_SYM_MAX_SECONDS (or $CHAOSLAB_DERIVE_TIMEOUT seconds). */
#define CL_SYM_MAX_TERMS 20000
#define CL_SYM_MAX_MB 1024
#define CL_SYM_MAX_SECONDS 120.0 /* s, default time bound of a derivation ($CHAOSLAB_DERIVE_TIMEOUT) */

/* What went wrong, for the caller to name the scene key. */
enum cl_sym_part { CL_SYM_PART_NONE, CL_SYM_PART_MODEL, CL_SYM_PART_ENERGY, CL_SYM_PART_EFFECT };

struct cl_sym_result {
    char *source;       /* the generated C (malloc'd; free with cl_sym_result_free) */
    char *show;         /* the derived equations, readable, one per line (malloc'd) */
    int general;        /* 1: Lagrangian with a non-diagonal mass matrix (cl_u_mb, cl_u_dmb) */
    int has_energy;     /* 1: cl_u_energy and cl_u_grad exist */
    int separable;      /* 1: constant mass matrix and forces of t and the positions alone */
    char not_separable[160]; /* when separable = 0: why, completing "system <name> ..." */
    int eff_separable[CL_MAX_EFFECTS]; /* effect k's terms depend on t and the positions alone */
    int eff_power[CL_MAX_EFFECTS];     /* effect k does work (cl_u_eK_power) */
    int eff_energy[CL_MAX_EFFECTS];    /* effect k has a potential (cl_u_eK_energy, _grad) */
    int periodic[CL_MAX_DIM];          /* 1: the system is 2 pi-periodic in state i, inferred (an angle): it
                                          occurs, and only inside sin or cos of k y_i + c (k a nonzero
                                          integer, c free of y_i), in every equation, the energy and the
                                          enabled effects; a Lagrangian's coordinates only (symbolic.cc) */
    enum cl_sym_part part;  /* on failure: which input was wrong */
    int part_index;         /* CL_SYM_PART_EFFECT: which effect */
    const struct cl_expr_node *at; /* on failure: the nodes of the scene expression it concerns (the one
                                      whose derivation grew), or NULL */
};

/* Derive the equations of s and print their C. Returns 0, or -1 with why[len] filled and
 * r->part saying where (CL_SYM_PART_NONE: an internal failure). A derivation that takes longer than
 * a second says so once on stderr (the only sign of life while GiNaC works). */
/* s, the time bound of a derivation: $CHAOSLAB_DERIVE_TIMEOUT or CL_SYM_MAX_SECONDS; -1 when the
 * variable is not a positive number. */
double cl_sym_time_bound(void);
int cl_sym_derive(const struct cl_sym_system *s, struct cl_sym_result *r, char *why, size_t len);
void cl_sym_result_free(struct cl_sym_result *r);
/* cl_sym_version, GiNaC's version, is declared with the other versions in chaoslab.h. */

#ifdef __cplusplus
}
#endif

#endif
