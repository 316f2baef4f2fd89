/* draw.h - how a system is drawn in the plane: points, rods and springs (draw.c). */
#ifndef CL_SYSTEM_DRAW_H
#define CL_SYSTEM_DRAW_H

#include "chaoslab.h"

/* ===== Drawing mechanical systems (draw.c) ===== */

#define CL_DRAW_MAX 16 /* drawn points of one system at most */

/* A drawn point: a fixed pivot (a square) or a moving bob (a disc that leaves a trace). */
enum cl_draw_kind { CL_DRAW_PIVOT, CL_DRAW_BOB };
/* What joins two drawn points: a rod (a straight bar) or a spring (a zigzag). */
enum cl_draw_link_kind { CL_DRAW_ROD, CL_DRAW_SPRING };
struct cl_draw_link {
    int a, b;                    /* the two points (indices) */
    enum cl_draw_link_kind kind;
};

/* A system's drawing: named points whose positions follow from the time, the state and the
 * parameters, and the rods and springs between them. */
struct cl_drawing {
    int npoints;                       /* drawn points, 1 .. CL_DRAW_MAX */
    const char *const *names;          /* npoints labels */
    const enum cl_draw_kind *kinds;    /* npoints kinds */
    int nlinks;                        /* rods and springs (0: none) */
    const struct cl_draw_link *links;  /* nlinks */
    const char *unit;                  /* unit of the positions ("m"; "" unknown) */
    /* Point i at (xy[2 i], xy[2 i + 1]) at time t for the state y and parameters p; ctx is the
     * system's. Returns 0, nonzero when a position cannot be evaluated. */
    int (*points)(double t, const double *y, const double *p, double *xy, const void *ctx);
};

/* The positions of sys's drawn points (sys->drawing must not be NULL) into xy[2 npoints].
 * Returns 0, or -1 when one is not finite. */
int cl_draw_points(const struct cl_system *sys, const double *p, double t, const double *y, double *xy);
/* A spring from a to b drawn as a zigzag of 2 coils - 1 teeth of half-width w between straight
 * ends of a sixth of its length: 2 coils + 3 points into out[2 (2 coils + 3)]; returns their count. */
int cl_draw_zigzag(const double a[2], const double b[2], double w, int coils, double *out);


#endif /* CL_SYSTEM_DRAW_H */
