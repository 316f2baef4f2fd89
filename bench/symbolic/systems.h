/* systems.h - the two benchmark systems as text, shared by the probes.
 *
 * Spring pendulum (thesis parameters): state y = (gamma, gamma_dot, theta, theta_dot),
 * parameters p = (k, m1, m2, r1, r2, l0, M) = (20, 2, 2, 1, 1, 1, 3).
 * Lorenz: state y = (x, y, z), parameters p = (sigma, rho, beta) = (10, 28, 8/3). */
#ifndef SYMBENCH_SYSTEMS_H
#define SYMBENCH_SYSTEMS_H

#define SP_LAGRANGIAN                                                                                      \
    "0.5*m1*r1^2*gamma_dot^2 + 0.5*m2*r2^2*theta_dot^2"                                                    \
    " - 0.5*k*(sqrt((r1*sin(gamma) - r2*sin(theta))^2 + (M + r2*cos(theta) - r1*cos(gamma))^2) - l0)^2"

#define SP_NQ 2
#define SP_NY 4
#define SP_NP 7
static const char *const sp_q[SP_NQ] = {"gamma", "theta"};
static const char *const sp_qdot[SP_NQ] = {"gamma_dot", "theta_dot"};
static const char *const sp_y[SP_NY] = {"gamma", "gamma_dot", "theta", "theta_dot"};
static const char *const sp_p[SP_NP] = {"k", "m1", "m2", "r1", "r2", "l0", "M"};
static const double sp_pval[SP_NP] = {20, 2, 2, 1, 1, 1, 3};

#define LZ_NY 3
#define LZ_NP 3
static const char *const lz_rhs[LZ_NY] = {"sigma*(y - x)", "x*(rho - z) - y", "x*y - beta*z"};
static const char *const lz_y[LZ_NY] = {"x", "y", "z"};
static const char *const lz_p[LZ_NP] = {"sigma", "rho", "beta"};
static const double lz_pval[LZ_NP] = {10, 28, 8.0 / 3.0};

#endif
