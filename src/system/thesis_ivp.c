/* system/thesis_ivp.c - the test problem of thesis Fig 2.1: y' = y x^2 - y, y(1) = 1, with the
 * exact solution y = exp((x^3 - 3x + 2) / 3). Non-autonomous, so it exposes errors in the
 * stage times of a Runge-Kutta table (as the false FSAL of SUNDIALS before 6.7 did). The scene's
 * time.start must be 1 for the exact solution to apply. */
#include "system/system.h"

#include <math.h>

static const char *const names[] = {"y"};
static const char *const units[] = {"1"};
static const double initial[] = {1.0};
static const struct cl_param params[] = {{NULL, 0, NULL, CL_ANY, NULL}};

static int ivp_rhs(double x, const double *y, double *dydt, const double *p, const void *ctx)
{
    (void)p;
    (void)ctx;
    dydt[0] = y[0] * (x * x - 1.0);
    return 0;
}

static void ivp_jac(double x, const double *y, double *J, const double *p, const void *ctx)
{
    (void)ctx;
    (void)y;
    (void)p;
    J[0] = x * x - 1.0;
}

static void ivp_exact(double x, double *y, const double *p, const void *ctx)
{
    (void)ctx;
    (void)p;
    y[0] = exp((x * x * x - 3.0 * x + 2.0) / 3.0);
}

const struct cl_system cl_system_thesis_ivp = {
    .name = "thesis_ivp",
    .doc = "test IVP y' = y x^2 - y, y(1) = 1 (thesis Fig 2.1), exact solution known",
    .dim = 1,
    .state_names = names,
    .state_units = units,
    .initial = initial,
    .params = params,
    .effects = NULL,
    .time_name = "x",
    .rhs = ivp_rhs,
    .energy = NULL,
    .jac = ivp_jac,
    .exact = ivp_exact,
    .not_separable = "is one first-order equation, without positions and velocities",
    .ctx = NULL,
};

const struct cl_system_factory cl_system_thesis_ivp_factory = {
    .name = "thesis_ivp",
    .doc = "test IVP y' = y x^2 - y, y(1) = 1 (thesis Fig 2.1), exact solution known",
    .builtin = &cl_system_thesis_ivp,
    .create = cl_system_builtin_create,
    .destroy = cl_system_builtin_destroy,
};
