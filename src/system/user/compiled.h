/* compiled.h - generated C to loaded code through the per-user cache (compiled.c). */
#ifndef CL_COMPILED_H
#define CL_COMPILED_H

#include "system/system.h"

#define CL_CC_TIMEOUT 120.0      /* s, default time limit of one compilation ($CHAOSLAB_CC_TIMEOUT) */
#define CL_CC_MAX_C (8u << 20)   /* bytes: generated C larger than this is refused, never compiled */
#define CL_CC_NOTE_AFTER 1.0     /* s: a compilation still running after this says so on stderr */

struct cl_compiled {
    void *handle;      /* dlopen handle (NULL: none) */
    int fd;            /* the loaded .so's descriptor (its name /proc/self/fd/N is what dlopen knows
                          the object by): open while handle is, so that name never comes to mean
                          another file; meaningful only when handle is not NULL */
    char key[65];      /* SHA-256 of the cached source text, hex */
    int cached;        /* 1: loaded from the cache, 0: compiled by this call */
    double seconds;    /* s, wall time of cl_compiled_load (compiling included) */
    char compiler[4096]; /* the compiler's resolved path */
};

/* Load the code of source (a C translation unit), compiling it unless a trusted cache entry
 * exists. Returns CL_OK, or an error saying what failed. Writes at most two lines on stderr
 * ("chaoslab: ..."): that the persistent cache cannot be used and why (the code is then built in
 * a private temporary directory; once per process), and that a compilation takes longer than
 * CL_CC_NOTE_AFTER. */
enum cl_status cl_compiled_load(const char *source, struct cl_compiled *c, struct cl_error *e);
void *cl_compiled_sym(const struct cl_compiled *c, const char *name);
void cl_compiled_close(struct cl_compiled *c);

#endif
