/* section.c - linear surfaces of section a . x = c: parsing, the root functions the engines
 * hand to SUNDIALS, and Henon's trick to put a crossing exactly on the surface.
 *
 * Why two root functions per surface: a step-end sign test misses a pair of crossings inside
 * one step (s dips through zero and back). Between two such crossings s has an extremum, where
 * s' = a . f changes sign; making s' a root function splits the step there, so each part holds
 * at most one sign change of s (NOTES-SUNDIALS §3: 531 of 531 crossings instead of 525). */
#include "chaoslab.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* "gamma, gamma_dot, theta, theta_dot, e.g. "gamma - theta = 0"" for messages. */
static void allowed(const struct cl_system *sys, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < sys->dim && n < len; i++) {
        n += (size_t)snprintf(buf + n, len - n, "%s%s", i ? ", " : "", sys->state_names[i]);
    }
    if (n < len) {
        snprintf(buf + n, len - n, ", e.g. \"%s = 0\"", sys->state_names[0]);
    }
}

/* One side of the equation as c + a . x (a linear form in the state names). */
static int parse_side(const struct cl_system *sys, const char *txt, double *a, double *c, char *why, size_t wl)
{
    char term[256], ewhy[640], ok[256];
    int rc = cl_expr_linear(txt, sys->state_names, sys->dim, a, c, term, sizeof term, ewhy, sizeof ewhy);
    if (rc == 0) {
        return 0;
    }
    allowed(sys, ok, sizeof ok);
    if (rc == -2) {
        snprintf(why, wl, "term '%s' is not linear (expected a linear equation in %s)", term, ok);
    } else {
        size_t b = strspn(txt, " \t"), e = strlen(txt);
        while (e > b && (txt[e - 1] == ' ' || txt[e - 1] == '\t')) {
            e--;
        }
        snprintf(why, wl, "'%.*s': %s (expected a linear equation in %s)", (int)(e - b), txt + b, ewhy, ok);
    }
    return -1;
}

/* The surface lhs = rhs is g(x) = lhs - rhs = a . x - c = 0: both sides are linear forms
 * (cl_expr_linear), so a = a_lhs - a_rhs and c = c_rhs - c_lhs, exactly. */
int cl_surface_parse(const struct cl_system *sys, const char *text, struct cl_surface *S, char *why,
                     size_t why_len)
{
    int dir = S->direction;
    memset(S, 0, sizeof *S);
    S->direction = dir;
    snprintf(S->text, sizeof S->text, "%s", text);
    const char *eq = strchr(text, '=');
    if (!eq || strchr(eq + 1, '=')) {
        snprintf(why, why_len, "'%s' is not an equation (expected e.g. \"gamma = 0\" or \"gamma - theta = 0\")", text);
        return -1;
    }
    char lhs[256];
    double al[CL_MAX_DIM], ar[CL_MAX_DIM], cl, cr;
    snprintf(lhs, sizeof lhs, "%.*s", (int)(eq - text), text);
    if (parse_side(sys, lhs, al, &cl, why, why_len) != 0 || parse_side(sys, eq + 1, ar, &cr, why, why_len) != 0) {
        return -1;
    }
    for (int i = 0; i < sys->dim; i++) {
        S->a[i] = 0.0 + (al[i] - ar[i]); /* 0.0 +: no -0 coefficient */
    }
    S->c = 0.0 - (cl - cr);
    int any = 0;
    for (int i = 0; i < sys->dim; i++) {
        if (!isfinite(S->a[i])) {
            snprintf(why, why_len, "'%s': the coefficient of %s is not finite", text, sys->state_names[i]);
            return -1;
        }
        any |= S->a[i] != 0.0;
    }
    if (!isfinite(S->c)) {
        snprintf(why, why_len, "'%s': the constant is not finite", text);
        return -1;
    }
    if (!any) {
        snprintf(why, why_len, "'%s' involves no state variable (expected a linear equation in %s, ...)", text,
                 sys->state_names[0]);
        return -1;
    }
    S->kinematic = sys->rate_of != NULL;
    for (int i = 0; i < sys->dim; i++) {
        S->kinematic = S->kinematic && (S->a[i] == 0.0 || sys->rate_of[i] >= 0);
    }
    return 0;
}

static double dot(const double *a, const double *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        s += a[i] * x[i];
    }
    return s;
}

double cl_surface_value(const struct cl_surface *S, int dim, const double *x)
{
    return dot(S->a, x, dim) - S->c;
}

int cl_surface_roots(struct cl_model *m, const struct cl_surface *S, int n, double t,
                     const double *x, double *g)
{
    const struct cl_system *sys = m->sys;
    int kinematic = 1; /* every surface on rows with dy_i/dt = y_j: s' without f */
    for (int k = 0; k < n; k++) {
        kinematic = kinematic && S[k].kinematic;
    }
    double f[CL_MAX_NEQ];
    if (kinematic) {
        if (cl_model_interrupted(m)) {
            return 2;
        }
        for (int i = 0; i < sys->dim; i++) {
            f[i] = sys->rate_of[i] >= 0 ? x[sys->rate_of[i]] : 0.0;
        }
    } else {
        int rc = cl_model_rhs(t, x, f, m);
        if (rc != 0) {
            return rc;
        }
    }
    for (int k = 0; k < n; k++) {
        g[2 * k] = cl_surface_value(&S[k], sys->dim, x);
        g[2 * k + 1] = dot(S[k].a, f, sys->dim);
    }
    return 0;
}

/* Henon's system z = (t, x) with independent variable s: dz/ds = (1, f) / (a . f). */
static int henon_f(struct cl_model *m, const struct cl_surface *S, const double *z, double *dz)
{
    double f[CL_MAX_NEQ];
    if (cl_model_rhs(z[0], z + 1, f, m) != 0) {
        return -1;
    }
    double sd = dot(S->a, f, m->sys->dim);
    if (sd == 0.0 || !isfinite(sd)) {
        return -1;
    }
    dz[0] = 1.0 / sd;
    for (int i = 0; i < m->neq; i++) {
        dz[i + 1] = f[i] / sd;
    }
    return 0;
}

int cl_surface_henon(struct cl_model *m, const struct cl_surface *S, double *t, double *x)
{
    int n = m->neq + 1;
    double z[CL_MAX_NEQ + 1], k1[CL_MAX_NEQ + 1], k2[CL_MAX_NEQ + 1], k3[CL_MAX_NEQ + 1],
        k4[CL_MAX_NEQ + 1], w[CL_MAX_NEQ + 1];
    z[0] = *t;
    memcpy(z + 1, x, (size_t)m->neq * sizeof *x);
    double h = -cl_surface_value(S, m->sys->dim, x);
    if (h == 0.0) {
        return 0;
    }
    if (henon_f(m, S, z, k1) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        w[i] = z[i] + 0.5 * h * k1[i];
    }
    if (henon_f(m, S, w, k2) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        w[i] = z[i] + 0.5 * h * k2[i];
    }
    if (henon_f(m, S, w, k3) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        w[i] = z[i] + h * k3[i];
    }
    if (henon_f(m, S, w, k4) != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    *t = z[0];
    memcpy(x, z + 1, (size_t)m->neq * sizeof *x);
    return 0;
}

int cl_surface_which(const int *rootinfo, int nsurf)
{
    for (int k = 0; k < nsurf; k++) {
        if (rootinfo[2 * k] != 0) {
            return k;
        }
    }
    return -1;
}
