/* system/spring_pendulum.c - the planar coupled spring pendulum (thesis §1.4, eqs. 1.6-1.7).
 *
 * Two massless rods of lengths r1, r2 with point masses m1, m2; pivot 1 at (0, 0), pivot 2 at
 * (0, M). The masses are joined by a linear spring (k, rest length l0). Coordinates: gamma
 * (pendulum 1) and theta (pendulum 2), measured from the +y axis, so x1 = -r1 sin gamma,
 * y1 = r1 cos gamma, x2 = -r2 sin theta, y2 = M + r2 cos theta.
 *   l^2 = M^2 + 2M(r2 cos theta - r1 cos gamma) + r1^2 + r2^2 - 2 r1 r2 cos(gamma - theta)
 *   T = m1 r1^2 gamma_dot^2 / 2 + m2 r2^2 theta_dot^2 / 2,   V = k (l - l0)^2 / 2
 *   gamma'' = -(k / (m1 r1)) (1 - l0/l) (M sin gamma + r2 sin(gamma - theta))
 *   theta'' =  (k / (m2 r2)) (1 - l0/l) (M sin theta + r1 sin(gamma - theta))
 * Conserved without effects: E = T + V. The equations are singular where l -> 0 (the masses
 * meet), impossible for the defaults (l >= M - r1 - r2 = 1).
 *
 * Effects (each enters f only when switched on):
 *   gravity: uniform field g along the unit vector (sin a, -cos a) (a = 0: along -y). It adds
 *     V_g = g (m1 r1 cos(gamma - a) + m2 (r2 cos(theta - a) + M cos a)) to the energy.
 *   damping: viscous torques -c1 gamma_dot and -c2 theta_dot at the pivots.
 *   drive:   a torque A cos(omega t) on pendulum 1.
 * Separable (H = T(gamma_dot, theta_dot) + V(t, gamma, theta), the symplectic methods' class) with
 * gravity and the drive (V then depends on t); damping breaks it. */
#define _GNU_SOURCE /* sincos */
#include "system/system.h"

#include <math.h>

enum { K, M1, M2, R1, R2, L0, MM };               /* parameter indices */

/* The masses meet where l -> 0: there l = |x2 - x1| has no derivative and the force direction
 * flips. A run stops when l falls below this fraction of the rest length (l0 = 0 is regular:
 * F = k, the force k (x2 - x1) is smooth). Relative, so rescaled units behave the same. */
#define SP_L_MIN 1e-3
enum { G, GD, TH, THD };                          /* state indices */

static const char *const names[] = {"gamma", "gamma_dot", "theta", "theta_dot"};
static const char *const units[] = {"rad", "rad/s", "rad", "rad/s"};
static const double initial[] = {0.0, 0.0, M_PI, 0.0};

static const struct cl_param params[] = {
    {"k", 20.0, "N/m", CL_POSITIVE, "spring constant"},
    {"m1", 2.0, "kg", CL_POSITIVE, "mass of pendulum 1"},
    {"m2", 2.0, "kg", CL_POSITIVE, "mass of pendulum 2"},
    {"r1", 1.0, "m", CL_POSITIVE, "length of pendulum 1"},
    {"r2", 1.0, "m", CL_POSITIVE, "length of pendulum 2"},
    {"l0", 1.0, "m", CL_NONNEGATIVE, "rest length of the spring"},
    {"M", 3.0, "m", CL_NONNEGATIVE, "distance between the pivots"},
    {NULL, 0, NULL, CL_ANY, NULL},
};

/* Spring geometry shared by f, E and J: l, F = k (1 - l0/l), P = dl/dgamma * l / r1,
 * Q = -dl/dtheta * l / r2. */
struct geom {
    double sg, cg, st, ct, sd, cd, l, P, Q;
};

static void geometry(const double *y, const double *p, struct geom *g)
{
    sincos(y[G], &g->sg, &g->cg); /* one argument reduction for both (glibc) */
    sincos(y[TH], &g->st, &g->ct);
    g->sd = g->sg * g->ct - g->cg * g->st; /* sin(gamma - theta) */
    g->cd = g->cg * g->ct + g->sg * g->st; /* cos(gamma - theta) */
    double l2 = p[MM] * p[MM] + 2.0 * p[MM] * (p[R2] * g->ct - p[R1] * g->cg) + p[R1] * p[R1] +
                p[R2] * p[R2] - 2.0 * p[R1] * p[R2] * g->cd;
    g->l = sqrt(l2 > 0.0 ? l2 : 0.0);
    g->P = p[MM] * g->sg + p[R2] * g->sd;
    g->Q = p[MM] * g->st + p[R1] * g->sd;
}

static int sp_rhs(double t, const double *y, double *dydt, const double *p, const void *ctx)
{
    (void)t;
    (void)ctx;
    struct geom g;
    geometry(y, p, &g);
    if (p[L0] != 0.0 && !(g.l > SP_L_MIN * p[L0])) {
        return 1; /* the masses meet: the spring force direction is undefined */
    }
    double F = p[L0] != 0.0 ? p[K] * (1.0 - p[L0] / g.l) : p[K]; /* l0 = 0: F = k l / l, regular */
    dydt[G] = y[GD];
    dydt[GD] = -F * g.P / (p[M1] * p[R1]);
    dydt[TH] = y[THD];
    dydt[THD] = F * g.Q / (p[M2] * p[R2]);
    return 0;
}

static double sp_energy(const double *y, const double *p, const void *ctx)
{
    (void)ctx;
    struct geom g;
    geometry(y, p, &g);
    double T = 0.5 * p[M1] * p[R1] * p[R1] * y[GD] * y[GD] +
               0.5 * p[M2] * p[R2] * p[R2] * y[THD] * y[THD];
    double s = g.l - p[L0];
    return T + 0.5 * p[K] * s * s;
}

/* dE/dy: dV/dgamma = k (l - l0) dl/dgamma = F r1 P, dV/dtheta = -F r2 Q (F = k (l - l0) / l),
 * so that gamma'' = -dV/dgamma / (m1 r1^2) as in f. */
static void sp_grad(const double *y, double *gr, const double *p, const void *ctx)
{
    (void)ctx;
    struct geom g;
    geometry(y, p, &g);
    double F = p[L0] != 0.0 ? p[K] * (1.0 - p[L0] / g.l) : p[K];
    gr[G] = F * p[R1] * g.P;
    gr[GD] = p[M1] * p[R1] * p[R1] * y[GD];
    gr[TH] = -F * p[R2] * g.Q;
    gr[THD] = p[M2] * p[R2] * p[R2] * y[THD];
}

/* Jacobian nonzeros, from differentiating f above: with F'/l = k l0 / l^3,
 * dl/dgamma = r1 P / l and dl/dtheta = -r2 Q / l. */
static void sp_jac(double t, const double *y, double *J, const double *p, const void *ctx)
{
    (void)t;
    (void)ctx;
    struct geom g;
    geometry(y, p, &g);
    for (int i = 0; i < 16; i++) {
        J[i] = 0.0;
    }
    double F = p[L0] != 0.0 ? p[K] * (1.0 - p[L0] / g.l) : p[K];
    double Fl = p[L0] != 0.0 ? p[K] * p[L0] / (g.l * g.l * g.l) : 0.0;
    double a1 = 1.0 / (p[M1] * p[R1]), a2 = 1.0 / (p[M2] * p[R2]);
    J[0 * 4 + 1] = 1.0;
    J[2 * 4 + 3] = 1.0;
    J[1 * 4 + 0] = -(Fl * p[R1] * g.P * g.P + F * (p[MM] * g.cg + p[R2] * g.cd)) * a1;
    J[1 * 4 + 2] = (Fl * p[R2] * g.Q * g.P + F * p[R2] * g.cd) * a1;
    J[3 * 4 + 0] = (Fl * p[R1] * g.P * g.Q + F * p[R1] * g.cd) * a2;
    J[3 * 4 + 2] = (-Fl * p[R2] * g.Q * g.Q + F * (p[MM] * g.ct - p[R1] * g.cd)) * a2;
}

/* --- gravity --- */
enum { GRAV_G, GRAV_A };
static const struct cl_param gravity_params[] = {
    {"g", 9.81, "m/s^2", CL_NONNEGATIVE, "gravitational acceleration"},
    {"gravity_angle", 0.0, "rad", CL_ANY, "direction of g, counter-clockwise from -y"},
    {NULL, 0, NULL, CL_ANY, NULL},
};
static void gravity_rhs(double t, const double *y, double *dydt, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    dydt[GD] += q[GRAV_G] * sin(y[G] - q[GRAV_A]) / p[R1];
    dydt[THD] += q[GRAV_G] * sin(y[TH] - q[GRAV_A]) / p[R2];
}
static double gravity_energy(const double *y, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    return q[GRAV_G] * (p[M1] * p[R1] * cos(y[G] - q[GRAV_A]) +
                        p[M2] * (p[R2] * cos(y[TH] - q[GRAV_A]) + p[MM] * cos(q[GRAV_A])));
}
static void gravity_grad(const double *y, double *gr, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    gr[G] -= q[GRAV_G] * p[M1] * p[R1] * sin(y[G] - q[GRAV_A]);
    gr[TH] -= q[GRAV_G] * p[M2] * p[R2] * sin(y[TH] - q[GRAV_A]);
}
static void gravity_jac(double t, const double *y, double *J, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    J[1 * 4 + 0] += q[GRAV_G] * cos(y[G] - q[GRAV_A]) / p[R1];
    J[3 * 4 + 2] += q[GRAV_G] * cos(y[TH] - q[GRAV_A]) / p[R2];
}

/* --- damping --- */
enum { DAMP_C1, DAMP_C2 };
static const struct cl_param damping_params[] = {
    {"c1", 0.1, "N m s/rad", CL_NONNEGATIVE, "viscous damping at pivot 1"},
    {"c2", 0.1, "N m s/rad", CL_NONNEGATIVE, "viscous damping at pivot 2"},
    {NULL, 0, NULL, CL_ANY, NULL},
};
static void damping_rhs(double t, const double *y, double *dydt, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    dydt[GD] -= q[DAMP_C1] * y[GD] / (p[M1] * p[R1] * p[R1]);
    dydt[THD] -= q[DAMP_C2] * y[THD] / (p[M2] * p[R2] * p[R2]);
}
static double damping_power(double t, const double *y, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    (void)p;
    return -q[DAMP_C1] * y[GD] * y[GD] - q[DAMP_C2] * y[THD] * y[THD];
}
static void damping_jac(double t, const double *y, double *J, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    (void)y;
    J[1 * 4 + 1] -= q[DAMP_C1] / (p[M1] * p[R1] * p[R1]);
    J[3 * 4 + 3] -= q[DAMP_C2] / (p[M2] * p[R2] * p[R2]);
}

/* --- drive --- */
enum { DRIVE_A, DRIVE_W };
static const struct cl_param drive_params[] = {
    {"drive_amplitude", 1.0, "N m", CL_ANY, "amplitude A of the torque A cos(omega t) on pendulum 1"},
    {"drive_omega", 1.0, "rad/s", CL_ANY, "angular frequency omega of the drive"},
    {NULL, 0, NULL, CL_ANY, NULL},
};
static void drive_rhs(double t, const double *y, double *dydt, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)y;
    dydt[GD] += q[DRIVE_A] * cos(q[DRIVE_W] * t) / (p[M1] * p[R1] * p[R1]);
}
static double drive_power(double t, const double *y, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)p;
    return q[DRIVE_A] * cos(q[DRIVE_W] * t) * y[GD];
}

static const struct cl_effect effects[] = {
    {"gravity", "uniform gravity g at angle gravity_angle (conservative: adds to E)",
     gravity_params, gravity_rhs, gravity_energy, NULL, gravity_jac, gravity_grad, 1, NULL, NULL},
    {"damping", "viscous damping torques -c1 gamma_dot, -c2 theta_dot at the pivots",
     damping_params, damping_rhs, NULL, damping_power, damping_jac, NULL, 0,
     "makes the velocity equation depend on the velocities", NULL},
    {"drive", "periodic torque drive_amplitude cos(drive_omega t) on pendulum 1",
     drive_params, drive_rhs, NULL, drive_power, NULL, NULL, 1, NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL},
};

static const int rate_of[4] = {1, -1, 3, -1}; /* d gamma/dt = gamma_dot, d theta/dt = theta_dot */

/* The drawing (draw.c): the pivots, the masses at the ends of their rods, the spring between the
 * masses, at the positions of the header comment. */
static const char *const draw_names[] = {"pivot1", "pivot2", "m1", "m2"};
static const enum cl_draw_kind draw_kinds[] = {CL_DRAW_PIVOT, CL_DRAW_PIVOT, CL_DRAW_BOB, CL_DRAW_BOB};
static const struct cl_draw_link draw_links[] = {{0, 2, CL_DRAW_ROD}, {1, 3, CL_DRAW_ROD}, {2, 3, CL_DRAW_SPRING}};

static int sp_points(double t, const double *y, const double *p, double *xy, const void *ctx)
{
    (void)t;
    (void)ctx;
    double sg, cg, st, ct;
    sincos(y[G], &sg, &cg);
    sincos(y[TH], &st, &ct);
    xy[0] = 0.0; /* pivot 1 */
    xy[1] = 0.0;
    xy[2] = 0.0; /* pivot 2 */
    xy[3] = p[MM];
    xy[4] = -p[R1] * sg; /* mass 1 */
    xy[5] = p[R1] * cg;
    xy[6] = -p[R2] * st; /* mass 2 */
    xy[7] = p[MM] + p[R2] * ct;
    return 0;
}

static const struct cl_drawing drawing = {
    .npoints = 4,
    .names = draw_names,
    .kinds = draw_kinds,
    .nlinks = 3,
    .links = draw_links,
    .unit = "m",
    .points = sp_points,
};

const struct cl_system cl_system_spring_pendulum = {
    .name = "spring_pendulum",
    .doc = "planar coupled spring pendulum (thesis §1.4, eqs. 1.6-1.7)",
    .dim = 4,
    .state_names = names,
    .state_units = units,
    .initial = initial,
    .params = params,
    .effects = effects,
    .time_name = "t",
    .rhs = sp_rhs,
    .energy = sp_energy,
    .grad = sp_grad,
    .jac = sp_jac,
    .exact = NULL,
    .singular = "the masses meet (spring length l < 1e-3 l0, where the force direction is undefined)",
    .rate_of = rate_of,
    /* T = m1 r1^2 gamma_dot^2 / 2 + m2 r2^2 theta_dot^2 / 2 has a constant mass matrix and V(q)
     * the spring's: the velocities are scaled momenta, gamma'' and theta'' depend on the angles. */
    .separable = 1,
    .ctx = NULL,
    .drawing = &drawing,
};

const struct cl_system_factory cl_system_spring_pendulum_factory = {
    .name = "spring_pendulum",
    .doc = "planar coupled spring pendulum (thesis §1.4, eqs. 1.6-1.7)",
    .builtin = &cl_system_spring_pendulum,
    .create = cl_system_builtin_create,
    .destroy = cl_system_builtin_destroy,
};
