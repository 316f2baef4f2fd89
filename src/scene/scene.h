/* scene.h - what the scene's reader shares inside the library: sweep values (sweep.c), booleans and
 * edit distances (scene.c). The scene itself (struct cl_scene) is the commands' API: chaoslab.h. */
#ifndef CL_SCENE_H
#define CL_SCENE_H

#include "util.h"

/* Split "a, b, c" at top-level commas into at most max parts of at most 128 characters; returns
 * the count, or -1 when there are more or longer parts. */
int cl_sweep_split(const char *v, char parts[][128], int max);
/* The member values of "range(start, stop, step)" (stop included when it lies on the grid, to
 * 1e-9 step) or "[v1, v2, ...]" into *out (malloc'ed, caller frees). Returns the count, or -1
 * with what[wl] saying what is wrong. */
int cl_sweep_parse(const char *v, double **out, char *what, size_t wl);

#endif /* CL_SCENE_H */
