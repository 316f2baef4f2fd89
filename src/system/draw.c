/* draw.c - drawing a mechanical system in the plane: the positions of its drawn points
 * (struct cl_drawing: a built-in system's static table, or a scene's [draw] and [mass.NAME]
 * sections) and a spring's zigzag. A result file's frames for the gnuplot scripts are written
 * from them by output/frames.c. */
#include "system/system.h"

#include <math.h>

int cl_draw_points(const struct cl_system *sys, const double *p, double t, const double *y, double *xy)
{
    const struct cl_drawing *d = sys->drawing;
    if (d->points(t, y, p, xy, sys->ctx) != 0) {
        return -1;
    }
    for (int i = 0; i < 2 * d->npoints; i++) {
        if (!isfinite(xy[i])) {
            return -1;
        }
    }
    return 0;
}

int cl_draw_zigzag(const double a[2], const double b[2], double w, int coils, double *out)
{
    double dx = b[0] - a[0], dy = b[1] - a[1], len = hypot(dx, dy);
    double ux = len > 0 ? dx / len : 1.0, uy = len > 0 ? dy / len : 0.0; /* along, then across: (-uy, ux) */
    int n = 0;
    out[n++] = a[0];
    out[n++] = a[1];
    for (int k = 0; k <= 2 * coils; k++) {
        double s = len / 6.0 + (2.0 * len / 3.0) * k / (2.0 * coils); /* the teeth fill the middle two thirds */
        double off = k == 0 || k == 2 * coils ? 0.0 : (k % 2 ? w : -w);
        out[n++] = a[0] + s * ux - off * uy;
        out[n++] = a[1] + s * uy + off * ux;
    }
    out[n++] = b[0];
    out[n++] = b[1];
    return n / 2;
}
