/* section.c - linear surfaces of section a . x = c: parsing and the surface function. The root
 * functions the engines hand to SUNDIALS and Henon's step onto the surface are in engine.c. */
#include "system/system.h"
#include "util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *const cl_surface_directions[3] = {"down", "both", "up"};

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
    if (rc == -3 && strcmp(term, sys->time_name) == 0) {
        snprintf(why, wl, "'%s' is the time, which a surface of section cannot use (expected a linear equation in %s; "
                 "for the state at fixed times, a stroboscopic section: section.period = T, e.g. 2*pi/drive_omega)",
                 term, ok);
    } else if (rc == -3) {
        snprintf(why, wl, "'%s' is not a state of %s (expected a linear equation in %s)", term, sys->name, ok);
    } else if (rc == -2) {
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

double cl_surface_value(const struct cl_surface *S, int dim, const double *x)
{
    return cl_util_dot(S->a, x, dim) - S->c;
}

long cl_surface_match(const double *R, long nr, const double *X, long nx, int stride, double tmax, long *match,
                      long *missed)
{
    long j = 0, pairs = 0;
    *missed = 0;
    for (long k = 0; k < nr; k++) {
        double tk = R[k * stride], w = INFINITY;
        match[k] = -1;
        if (tk > tmax) {
            continue;
        }
        if (k > 0) {
            w = fmin(w, 0.25 * (tk - R[(k - 1) * stride]));
        }
        if (k + 1 < nr) {
            w = fmin(w, 0.25 * (R[(k + 1) * stride] - tk));
        }
        while (j < nx && X[j * stride] < tk - w) {
            j++, ++*missed; /* a crossing the reference does not have */
        }
        if (j < nx && fabs(X[j * stride] - tk) <= w) {
            match[k] = j++;
            pairs++;
        } else {
            ++*missed;
        }
    }
    while (j < nx && X[j * stride] <= tmax) {
        j++, ++*missed;
    }
    return pairs;
}
