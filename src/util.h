/* util.h - small things every layer uses, each defined once (util.c): words of a scene's values
 * (sweep or not, booleans), trimming, where a message points ("SCENE:LINE"), the edit distance
 * behind "did you mean" and its suggestion, and the median of timed repeats. */
#ifndef CL_UTIL_H
#define CL_UTIL_H

#include "chaoslab.h"

/* 1 when a value is a sweep ("range(" or "[" first). */
int cl_util_is_sweep(const char *v);
/* A scene's boolean (on off true false yes no 1 0): 0 and *out, or -1. */
int cl_util_parse_bool(const char *v, int *out);
/* Remove leading and trailing white space from s, in place. */
void cl_util_trim(char *s);
/* Where a message points: "PATH:LINE" (line > 0), "--set" (line 0), "PATH" (line < 0); the path is
 * cut at 600 bytes. Returns buf. */
const char *cl_util_where(const char *path, int line, char *buf, size_t len);
/* Edit distance of two short words, ignoring case (1000 when either is longer than 120 characters). */
int cl_util_levenshtein(const char *a, const char *b);
/* The name among names[0..n) nearest to an unknown word, if near enough to be a typo (at most
 * strlen(word)/3 + 1 edits, and 3; a name ending in the same ".part" counts as 2 edits at most;
 * the first of equals wins), copied into buf; else NULL. */
const char *cl_util_suggest(const char *word, const char *const *names, int n, char *buf, size_t len);
/* Sort v[0..n) ascending (n >= 1) and return its median (the mean of the middle two for even n). */
double cl_util_median(double *v, int n);
/* The dot product a . x of two n-vectors (inline: the surfaces' root functions call it every step). */
static inline double cl_util_dot(const double *a, const double *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        s += a[i] * x[i];
    }
    return s;
}

#endif /* CL_UTIL_H */
