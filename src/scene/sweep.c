/* sweep.c - the values of a swept scene key: "range(start, stop, step)" or "[v1, v2, ...]"
 * (each a constant expression), and the top-level comma split that lists share with other keys.
 * A scene sweeps up to CL_SWEEP_KEYS_MAX keys; its members are the outer product of their values
 * in row-major order (the first swept key varies slowest): member i has the values
 * cl_scene_member_values gives, which cl_scene_member applies to a copy of the scene. */
#include "scene/scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Split "a, b, c" at top-level commas into at most max parts of at most 128 characters. */
int cl_sweep_split(const char *v, char parts[][128], int max)
{
    int n = 0, depth = 0;
    const char *b = v;
    for (const char *p = v;; p++) {
        if (*p == '(' || *p == '[') {
            depth++;
        } else if (*p == ')' || *p == ']') {
            depth--;
        }
        if ((*p == ',' && depth == 0) || *p == '\0') {
            if (n == max || p - b >= 128) {
                return -1;
            }
            snprintf(parts[n], 128, "%.*s", (int)(p - b), b);
            n++;
            if (!*p) {
                break;
            }
            b = p + 1;
        }
    }
    return n;
}

/* "range(start, stop, step)" (stop included when it lies on the grid, to 1e-9 step) or
 * "[v1, v2, ...]": the member values. Returns the count, or -1 with what[] filled. */
int cl_sweep_parse(const char *v, double **out, char *what, size_t wl)
{
    char body[256], parts[4][128], why[160];
    size_t n = strlen(v);
    int isrange = strncmp(v, "range(", 6) == 0;
    if ((isrange && v[n - 1] != ')') || (!isrange && v[n - 1] != ']') || n >= sizeof body) {
        snprintf(what, wl, "'%s' is not a sweep (expected range(start, stop, step) or [v1, v2, ...])", v);
        return -1;
    }
    snprintf(body, sizeof body, "%.*s", (int)(n - (isrange ? 7 : 2)), v + (isrange ? 6 : 1));
    if (isrange) {
        double a[3];
        if (cl_sweep_split(body, parts, 4) != 3) {
            snprintf(what, wl, "'%s': expected range(start, stop, step)", v);
            return -1;
        }
        for (int i = 0; i < 3; i++) {
            if (cl_expr_eval(parts[i], &a[i], why, sizeof why) != 0) {
                snprintf(what, wl, "'%s': %s", parts[i], why);
                return -1;
            }
        }
        if (a[2] == 0.0 || (a[1] - a[0]) / a[2] < -1e-9) {
            snprintf(what, wl, "'%s': the step must be nonzero and lead from start to stop", v);
            return -1;
        }
        double cnt = floor((a[1] - a[0]) / a[2] + 1e-9) + 1;
        if (cnt > CL_SWEEP_MAX) {
            snprintf(what, wl, "'%s' has %.0f members (expected at most %d)", v, cnt, CL_SWEEP_MAX);
            return -1;
        }
        *out = malloc((size_t)cnt * sizeof **out);
        if (!*out) {
            snprintf(what, wl, "out of memory");
            return -1;
        }
        for (int i = 0; i < (int)cnt; i++) {
            (*out)[i] = a[0] + i * a[2]; /* from the index, no accumulated rounding */
        }
        return (int)cnt;
    }
    int cap = 4096;
    char(*items)[128] = malloc((size_t)cap * sizeof *items);
    int m = items ? cl_sweep_split(body, items, cap) : -1;
    if (m <= 0) {
        free(items);
        snprintf(what, wl, "'%s': expected [v1, v2, ...] with at most %d values", v, cap);
        return -1;
    }
    *out = malloc((size_t)m * sizeof **out);
    for (int i = 0; i < m; i++) {
        if (strspn(items[i], " \t") == strlen(items[i])) {
            snprintf(what, wl, "'%s': value %d of %d is empty (%s)", v, i + 1, m,
                     i == m - 1 ? "a comma after the last value?" : i == 0 ? "a comma before the first value?"
                                                                         : "two commas in a row?");
            free(items);
            free(*out);
            *out = NULL;
            return -1;
        }
        if (cl_expr_eval(items[i], &(*out)[i], why, sizeof why) != 0) {
            snprintf(what, wl, "'%s': %s", items[i], why);
            free(items);
            free(*out);
            *out = NULL;
            return -1;
        }
    }
    free(items);
    return m;
}

void cl_scene_member_values(const struct cl_scene *sc, int i, double *v)
{
    for (int k = sc->sweep_nkeys - 1; k >= 0; k--) {
        v[k] = sc->sweep_vals[k][i % sc->sweep_len[k]];
        i /= sc->sweep_len[k];
    }
}

void cl_scene_member_name(const struct cl_scene *sc, int i, char *buf, size_t len)
{
    double v[CL_SWEEP_KEYS_MAX];
    size_t n = 0;
    buf[0] = '\0';
    cl_scene_member_values(sc, i, v);
    for (int k = 0; k < sc->sweep_nkeys && n < len; k++) {
        n += (size_t)snprintf(buf + n, len - n, "%s%.95s = %.17g", k ? ", " : "", sc->sweep_keys[k], v[k]);
    }
}

void cl_scene_sweep_join(const struct cl_scene *sc, int texts, const char *sep, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int k = 0; k < sc->sweep_nkeys && n < len; k++) {
        n += (size_t)snprintf(buf + n, len - n, "%s%s", k ? sep : "", texts ? sc->sweep_texts[k] : sc->sweep_keys[k]);
    }
}
