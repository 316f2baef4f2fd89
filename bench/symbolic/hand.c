/* hand.c - the hand-written reference right-hand sides and energy.
 * rhs_sp_hand: the formulas as written (l from the law of cosines; sin and cos of gamma, theta and
 * gamma - theta). rhs_sp_hand2: the same formulas the way src/system/spring_pendulum.c evaluates
 * them (one sincos per angle; sin/cos(gamma - theta) by the difference identities). */
#define _GNU_SOURCE /* sincos */
#include "hand.h"

#include <math.h>

int rhs_sp_hand(double t, const double *y, double *f, const double *p)
{
    (void)t;
    const double k = p[0], m1 = p[1], m2 = p[2], r1 = p[3], r2 = p[4], l0 = p[5], M = p[6];
    const double g = y[0], th = y[2];
    const double sg = sin(g), cg = cos(g), st = sin(th), ct = cos(th);
    const double sd = sin(g - th), cd = cos(g - th);
    const double l = sqrt(M * M + 2 * M * (r2 * ct - r1 * cg) + r1 * r1 + r2 * r2 - 2 * r1 * r2 * cd);
    const double F = k * (1 - l0 / l);
    const double P = M * sg + r2 * sd;
    const double Q = M * st + r1 * sd;
    f[0] = y[1];
    f[1] = -F * P / (m1 * r1);
    f[2] = y[3];
    f[3] = F * Q / (m2 * r2);
    return 0;
}

int rhs_sp_hand2(double t, const double *y, double *f, const double *p)
{
    (void)t;
    const double k = p[0], m1 = p[1], m2 = p[2], r1 = p[3], r2 = p[4], l0 = p[5], M = p[6];
    double sg, cg, st, ct;
    sincos(y[0], &sg, &cg);
    sincos(y[2], &st, &ct);
    const double sd = sg * ct - cg * st, cd = cg * ct + sg * st;
    const double l2 = M * M + 2 * M * (r2 * ct - r1 * cg) + r1 * r1 + r2 * r2 - 2 * r1 * r2 * cd;
    const double l = sqrt(l2 > 0.0 ? l2 : 0.0);
    const double F = k * (1 - l0 / l);
    f[0] = y[1];
    f[1] = -F * (M * sg + r2 * sd) / (m1 * r1);
    f[2] = y[3];
    f[3] = F * (M * st + r1 * sd) / (m2 * r2);
    return 0;
}

double energy_sp_hand(double t, const double *y, const double *p)
{
    (void)t;
    const double k = p[0], m1 = p[1], m2 = p[2], r1 = p[3], r2 = p[4], l0 = p[5], M = p[6];
    const double dx = r1 * sin(y[0]) - r2 * sin(y[2]);
    const double dy = M + r2 * cos(y[2]) - r1 * cos(y[0]);
    const double l = sqrt(dx * dx + dy * dy);
    return 0.5 * m1 * r1 * r1 * y[1] * y[1] + 0.5 * m2 * r2 * r2 * y[3] * y[3] + 0.5 * k * (l - l0) * (l - l0);
}

int rhs_lz_hand(double t, const double *y, double *f, const double *p)
{
    (void)t;
    f[0] = p[0] * (y[1] - y[0]);
    f[1] = y[0] * (p[1] - y[2]) - y[1];
    f[2] = y[0] * y[1] - p[2] * y[2];
    return 0;
}
