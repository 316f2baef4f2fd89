/* section.c - linear surfaces of section a . x = c: parsing and the surface function. The root
 * functions the engines hand to SUNDIALS and Henon's step onto the surface are in engine.c. */
#include "chaoslab.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Add one side of the equation ("2*gamma - theta + pi/2") to S with sign sg. */
static int parse_side(const struct cl_system *sys, const char *txt, double sg, struct cl_surface *S,
                      char *why, size_t wl)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", txt);
    /* split at top-level + and - that are binary (not after '(' 'e' '*' '/' '^' or at start) */
    char *p = buf, *term = buf;
    int depth = 0;
    double sign = 1.0;
    for (;; p++) {
        char ch = *p;
        int split = 0;
        if (ch == '(') {
            depth++;
        } else if (ch == ')') {
            depth--;
        } else if ((ch == '+' || ch == '-') && depth == 0) {
            char *q = p;
            while (q > buf && isspace((unsigned char)q[-1])) {
                q--;
            }
            int unary = q == buf || strchr("(*/^+-", q[-1]) ||
                        ((q[-1] == 'e' || q[-1] == 'E') && q - 1 > buf && isdigit((unsigned char)q[-2]));
            split = !unary;
        }
        if (split || ch == '\0') {
            *p = '\0';
            /* term: constant, name, c*name, name*c, name/c */
            char t[256];
            snprintf(t, sizeof t, "%s", term);
            char *b = t;
            while (isspace((unsigned char)*b)) {
                b++;
            }
            size_t n = strlen(b);
            while (n && isspace((unsigned char)b[n - 1])) {
                b[--n] = '\0';
            }
            if (n == 0) {
                snprintf(why, wl, "empty term in '%s'", txt);
                return -1;
            }
            int var = -1;
            char *vp = NULL;
            for (int i = 0; i < sys->dim; i++) {
                size_t ln = strlen(sys->state_names[i]);
                for (char *f = strstr(b, sys->state_names[i]); f; f = strstr(f + 1, sys->state_names[i])) {
                    int left = f == b || !(isalnum((unsigned char)f[-1]) || f[-1] == '_');
                    int right = !(isalnum((unsigned char)f[ln]) || f[ln] == '_');
                    if (left && right) {
                        if (var >= 0) {
                            snprintf(why, wl, "term '%s' is not linear (expected coefficient * state)", b);
                            return -1;
                        }
                        var = i;
                        vp = f;
                    }
                }
            }
            double coef = 1.0;
            char num[256], cwhy[160];
            if (var < 0) {
                if (cl_expr_eval(b, &coef, cwhy, sizeof cwhy) != 0) {
                    snprintf(why, wl, "term '%s': %s (expected a state name or a constant)", b, cwhy);
                    return -1;
                }
                S->c -= sg * sign * coef;
            } else {
                size_t ln = strlen(sys->state_names[var]);
                /* the rest around the name must be "c*" before or "*c" / "/c" after */
                char before[256], after[256];
                snprintf(before, sizeof before, "%.*s", (int)(vp - b), b);
                snprintf(after, sizeof after, "%s", vp + ln);
                char *bb = before, *aa = after;
                size_t lb = strlen(bb);
                while (lb && isspace((unsigned char)bb[lb - 1])) {
                    bb[--lb] = '\0';
                }
                while (isspace((unsigned char)*aa)) {
                    aa++;
                }
                if (lb) {
                    if (bb[lb - 1] != '*') {
                        snprintf(why, wl, "term '%s' is not linear (expected coefficient * %s)", b, sys->state_names[var]);
                        return -1;
                    }
                    bb[lb - 1] = '\0';
                    if (cl_expr_eval(bb, &coef, cwhy, sizeof cwhy) != 0) {
                        snprintf(why, wl, "coefficient '%s': %s", bb, cwhy);
                        return -1;
                    }
                }
                if (*aa) {
                    double d;
                    if ((*aa != '*' && *aa != '/') || cl_expr_eval(aa + 1, &d, cwhy, sizeof cwhy) != 0) {
                        snprintf(why, wl, "term '%s' is not linear (expected coefficient * %s)", b, sys->state_names[var]);
                        return -1;
                    }
                    coef = *aa == '*' ? coef * d : coef / d;
                }
                (void)num;
                S->a[var] += sg * sign * coef;
            }
            if (ch == '\0') {
                break;
            }
            sign = ch == '-' ? -1.0 : 1.0;
            term = p + 1;
        }
    }
    return 0;
}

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
    snprintf(lhs, sizeof lhs, "%.*s", (int)(eq - text), text);
    if (parse_side(sys, lhs, 1.0, S, why, why_len) != 0 || parse_side(sys, eq + 1, -1.0, S, why, why_len) != 0) {
        return -1;
    }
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
