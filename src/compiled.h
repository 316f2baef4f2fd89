/* compiled.h - generated C to loaded code through the per-user cache (compiled.c). */
#ifndef CL_COMPILED_H
#define CL_COMPILED_H

#include "chaoslab.h"

struct cl_compiled {
    void *handle;      /* dlopen handle (NULL: none) */
    char key[65];      /* SHA-256 of the cached source text, hex */
    int cached;        /* 1: loaded from the cache, 0: compiled by this call */
    double seconds;    /* s, wall time of cl_compiled_load (compiling included) */
    char compiler[4096]; /* the compiler's resolved path */
};

/* Load the code of source (a C translation unit), compiling it unless a trusted cache entry
 * exists. Returns CL_OK, or an error saying what failed. */
enum cl_status cl_compiled_load(const char *source, struct cl_compiled *c, struct cl_error *e);
void *cl_compiled_sym(const struct cl_compiled *c, const char *name);
void cl_compiled_close(struct cl_compiled *c);

#endif
