/* system/pendulum.c - the damped driven simple pendulum (G. L. Baker and J. P. Gollub, Chaotic
 * Dynamics: An Introduction, 2nd ed., Cambridge University Press 1996).
 *
 * A massless rod of length r with a point mass m, pivot at (0, 0), in a uniform field g along -y.
 * Coordinate: phi, the angle from the hanging position, counter-clockwise, so x = r sin phi,
 * y = -r cos phi. Gravity belongs to the system (parameter g), not to an effect.
 *   T = m r^2 phi_dot^2 / 2,   V = m g r (1 - cos phi)   (V = 0 hanging at rest)
 *   m r^2 phi'' = -m g r sin phi
 * Conserved without effects: E = T + V. Small oscillations have the period T0 = 2 pi sqrt(r / g);
 * at amplitude phi0 the period is T0 (1 + phi0^2 / 16 + O(phi0^4)) (Lindstedt-Poincare). f is
 * defined everywhere.
 *
 * Effects (each enters f only when switched on; names and units as the spring pendulum's):
 *   damping: a viscous torque -c phi_dot at the pivot.
 *   drive:   a torque A cos(omega t) at the pivot. */
#include "system/system.h"

#include <math.h>

enum { M, R, G };                                 /* parameter indices */
enum { PHI, PHID };                               /* state indices */

static const char *const names[] = {"phi", "phi_dot"};
static const char *const units[] = {"rad", "rad/s"};
static const double initial[] = {0.2, 0.0};

static const struct cl_param params[] = {
    {"m", 1.0, "kg", CL_POSITIVE, "mass of the bob"},
    {"r", 1.0, "m", CL_POSITIVE, "length of the pendulum"},
    {"g", 9.81, "m/s^2", CL_NONNEGATIVE, "gravitational acceleration"},
    {NULL, 0, NULL, CL_ANY, NULL},
};

static int pd_rhs(double t, const double *y, double *dydt, const double *p, const void *ctx)
{
    (void)t;
    (void)ctx;
    dydt[PHI] = y[PHID];
    dydt[PHID] = -p[G] * sin(y[PHI]) / p[R];
    return 0;
}

/* 1 - cos phi as 2 sin^2(phi / 2): the same number without the cancellation near phi = 0, where
 * 1 - cos phi would carry an absolute error of one ulp of 1 (relative 2e-10 at phi = 1e-3). */
static double pd_energy(const double *y, const double *p, const void *ctx)
{
    (void)ctx;
    double s = sin(0.5 * y[PHI]);
    return 0.5 * p[M] * p[R] * p[R] * y[PHID] * y[PHID] + 2.0 * p[M] * p[G] * p[R] * s * s;
}

/* dE/dy: dV/dphi = m g r sin phi. */
static void pd_grad(const double *y, double *g, const double *p, const void *ctx)
{
    (void)ctx;
    g[PHI] = p[M] * p[G] * p[R] * sin(y[PHI]);
    g[PHID] = p[M] * p[R] * p[R] * y[PHID];
}

static void pd_jac(double t, const double *y, double *J, const double *p, const void *ctx)
{
    (void)t;
    (void)ctx;
    J[0 * 2 + 0] = 0.0;
    J[0 * 2 + 1] = 1.0;
    J[1 * 2 + 0] = -p[G] * cos(y[PHI]) / p[R];
    J[1 * 2 + 1] = 0.0;
}

/* --- damping --- */
enum { DAMP_C };
static const struct cl_param damping_params[] = {
    {"c", 0.1, "N m s/rad", CL_NONNEGATIVE, "viscous damping at the pivot"},
    {NULL, 0, NULL, CL_ANY, NULL},
};
static void damping_rhs(double t, const double *y, double *dydt, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    dydt[PHID] -= q[DAMP_C] * y[PHID] / (p[M] * p[R] * p[R]);
}
static double damping_power(double t, const double *y, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    (void)p;
    return -q[DAMP_C] * y[PHID] * y[PHID];
}
static void damping_jac(double t, const double *y, double *J, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)t;
    (void)y;
    J[1 * 2 + 1] -= q[DAMP_C] / (p[M] * p[R] * p[R]);
}

/* --- drive --- */
enum { DRIVE_A, DRIVE_W };
static const struct cl_param drive_params[] = {
    {"drive_amplitude", 1.0, "N m", CL_ANY, "amplitude A of the torque A cos(omega t) at the pivot"},
    {"drive_omega", 1.0, "rad/s", CL_ANY, "angular frequency omega of the drive"},
    {NULL, 0, NULL, CL_ANY, NULL},
};
static void drive_rhs(double t, const double *y, double *dydt, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)y;
    dydt[PHID] += q[DRIVE_A] * cos(q[DRIVE_W] * t) / (p[M] * p[R] * p[R]);
}
static double drive_power(double t, const double *y, const double *p, const double *q, const void *ctx)
{
    (void)ctx;
    (void)p;
    return q[DRIVE_A] * cos(q[DRIVE_W] * t) * y[PHID];
}

/* The drive has no Jacobian term: its torque does not depend on the state. */
static const struct cl_effect effects[] = {
    {"damping", "viscous damping torque -c phi_dot at the pivot",
     damping_params, damping_rhs, NULL, damping_power, damping_jac, NULL, 0,
     "makes the velocity equation depend on the velocities", NULL},
    {"drive", "periodic torque drive_amplitude cos(drive_omega t) at the pivot",
     drive_params, drive_rhs, NULL, drive_power, NULL, NULL, 1, NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL},
};

static const int rate_of[2] = {1, -1}; /* d phi/dt = phi_dot */

/* The drawing (draw.c): the pivot and the bob at the end of the rod. */
static const char *const draw_names[] = {"pivot", "m"};
static const enum cl_draw_kind draw_kinds[] = {CL_DRAW_PIVOT, CL_DRAW_BOB};
static const struct cl_draw_link draw_links[] = {{0, 1, CL_DRAW_ROD}};

static int pd_points(double t, const double *y, const double *p, double *xy, const void *ctx)
{
    (void)t;
    (void)ctx;
    xy[0] = 0.0;
    xy[1] = 0.0;
    xy[2] = p[R] * sin(y[PHI]);
    xy[3] = -p[R] * cos(y[PHI]);
    return 0;
}

static const struct cl_drawing drawing = {
    .npoints = 2,
    .names = draw_names,
    .kinds = draw_kinds,
    .nlinks = 1,
    .links = draw_links,
    .unit = "m",
    .points = pd_points,
};

const struct cl_system cl_system_pendulum = {
    .name = "pendulum",
    .doc = "damped driven simple pendulum m r^2 phi'' = -m g r sin phi (Baker & Gollub)",
    .dim = 2,
    .state_names = names,
    .state_units = units,
    .initial = initial,
    .params = params,
    .effects = effects,
    .time_name = "t",
    .rhs = pd_rhs,
    .energy = pd_energy,
    .grad = pd_grad,
    .jac = pd_jac,
    .exact = NULL,
    .singular = NULL,
    .rate_of = rate_of,
    .separable = 1, /* H = m r^2 phi_dot^2 / 2 + V(phi); the drive makes V depend on t */
    .ctx = NULL,
    .drawing = &drawing,
};

const struct cl_system_factory cl_system_pendulum_factory = {
    .name = "pendulum",
    .doc = "damped driven simple pendulum m r^2 phi'' = -m g r sin phi (Baker & Gollub)",
    .builtin = &cl_system_pendulum,
    .create = cl_system_builtin_create,
    .destroy = cl_system_builtin_destroy,
};
