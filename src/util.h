/* util.h - small things every layer uses, each defined once: words of a scene's values (sweep or not,
 * booleans) and the edit distance behind "did you mean". */
#ifndef CL_UTIL_H
#define CL_UTIL_H

#include "chaoslab.h"

/* 1 when a value is a sweep ("range(" or "[" first). */
int cl_sweep_is(const char *v);
/* A scene's boolean (on off true false yes no 1 0): 0 and *out, or -1. */
int cl_scene_parse_bool(const char *v, int *out);
/* Edit distance of two short words (1000 when either is longer than 120 characters). */
int cl_levenshtein(const char *a, const char *b);

#endif /* CL_UTIL_H */
