/* symbench.c - the measuring side of bench/bench-symbolic (a probe, not part of chaoslab).
 *
 * Modes (each prints "key value" lines):
 *   symbench time-cmd REPS CMD ARGS...
 *       runs CMD REPS times (posix_spawnp, no shell); median and min wall time in ms.
 *   symbench rhs SYS CALLS REPS SOURCE:SYMBOL...
 *       SYS: sp (spring pendulum) or lz (Lorenz). SOURCE: a shared object (dlopen), or
 *       libtcc=FILE.c (compiled in this process by libtcc: tcc_compile_string + tcc_relocate,
 *       REPS times, median ms). SYMBOL: the right-hand side's name ("rhs" in generated code);
 *       "jac" and "energy" are checked when present. Prints, for each source in turn (lines
 *       "INDEX key value"), the agreement with hand.c at 1024 random states (max over states of
 *       max|f - f_hand| / max|f_hand|; energy relative; the Jacobian against central differences of
 *       hand.c, relative to max|J|) and the cost of one call in a tight loop over those states
 *       (median and min of REPS x CALLS calls, ns; the repetitions go round robin over the sources).
 *   symbench dlopen REPS FILE.so
 *       dlopen + dlsym(rhs, jac, energy) of FILE.so, then dlclose, REPS times: median, first, us.
 *   symbench nan FILE.so
 *       calls int isbad(double) (isnan(x) || !isfinite(x)) from FILE.so on NaN, inf and 1.
 * Built with -DNO_LIBTCC where libtcc-dev is missing (libtcc= sources are then refused). */
#define _GNU_SOURCE
#include "hand.h"
#include "systems.h"

#include <dlfcn.h>
#ifndef NO_LIBTCC
#include <libtcc.h>
#endif
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>

extern char **environ;

typedef int (*rhs_fn)(double, const double *, double *, const double *);
typedef double (*energy_fn)(double, const double *, const double *);

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double vmin(const double *v, int n)
{
    double m = v[0];
    for (int i = 1; i < n; i++) {
        m = fmin(m, v[i]);
    }
    return m;
}

static double urand(double a, double b)
{
    return a + (b - a) * ((double)rand() / RAND_MAX);
}

static int time_cmd(int reps, char **argv)
{
    double *t = malloc(sizeof(double) * (size_t)reps);
    for (int r = 0; r < reps; r++) {
        pid_t pid;
        int st;
        double t0 = now_s();
        if (posix_spawnp(&pid, argv[0], NULL, NULL, argv, environ) != 0 || waitpid(pid, &st, 0) < 0) {
            perror(argv[0]);
            return 1;
        }
        t[r] = now_s() - t0;
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
            fprintf(stderr, "symbench: %s failed\n", argv[0]);
            return 1;
        }
    }
    printf("median_ms %.2f\nmin_ms %.2f\n", 1e3 * median(t, reps), 1e3 * vmin(t, reps));
    free(t);
    return 0;
}

#ifndef NO_LIBTCC
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(1);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *s = malloc((size_t)n + 1);
    if (fread(s, 1, (size_t)n, f) != (size_t)n) {
        perror(path);
        exit(1);
    }
    s[n] = 0;
    fclose(f);
    return s;
}

static void tcc_err(void *opaque, const char *msg)
{
    (void)opaque;
    fprintf(stderr, "libtcc: %s\n", msg);
}

static TCCState *tcc_build(const char *text, const char *incdir)
{
    TCCState *s = tcc_new();
    if (!s) {
        return NULL;
    }
    tcc_set_error_func(s, NULL, tcc_err);
    tcc_set_output_type(s, TCC_OUTPUT_MEMORY);
    tcc_add_include_path(s, incdir);
    tcc_add_library(s, "m");
    if (tcc_compile_string(s, text) < 0 || tcc_relocate(s, TCC_RELOCATE_AUTO) < 0) {
        tcc_delete(s);
        return NULL;
    }
    return s;
}

#else
typedef struct TCCState TCCState;
static void tcc_delete(TCCState *s)
{
    (void)s;
}
#endif

enum { NS = 1024 };

struct variant {
    rhs_fn f, jac;
    energy_fn energy;
    TCCState *tcc;
    double compile_ms; /* libtcc only; < 0 otherwise */
};

/* SOURCE:SYMBOL -> a loaded variant (0) or -1 */
static int load(const char *spec, int reps, struct variant *v)
{
    char source[4096], *colon;
    snprintf(source, sizeof source, "%s", spec);
    colon = strrchr(source, ':');
    if (!colon) {
        fprintf(stderr, "symbench: %s: expected SOURCE:SYMBOL\n", spec);
        return -1;
    }
    *colon = 0;
    const char *symbol = colon + 1;
    memset(v, 0, sizeof *v);
    v->compile_ms = -1;
    if (strncmp(source, "libtcc=", 7) == 0) {
#ifdef NO_LIBTCC
        (void)reps;
        fprintf(stderr, "symbench: built without libtcc\n");
        return -1;
#else
        const char *path = source + 7;
        char *text = slurp(path), incdir[4096];
        snprintf(incdir, sizeof incdir, "%s", path);
        char *slash = strrchr(incdir, '/');
        if (slash) {
            *slash = 0;
        } else {
            snprintf(incdir, sizeof incdir, ".");
        }
        double *t = malloc(sizeof(double) * (size_t)reps);
        for (int r = 0; r < reps; r++) {
            double t0 = now_s();
            TCCState *st = tcc_build(text, incdir);
            t[r] = now_s() - t0;
            if (!st) {
                fprintf(stderr, "symbench: libtcc failed on %s\n", path);
                return -1;
            }
            if (r + 1 < reps) {
                tcc_delete(st);
            } else {
                v->tcc = st;
            }
        }
        v->compile_ms = 1e3 * median(t, reps);
        free(t);
        free(text);
        v->f = (rhs_fn)tcc_get_symbol(v->tcc, symbol);
        v->jac = (rhs_fn)tcc_get_symbol(v->tcc, "jac");
        v->energy = (energy_fn)tcc_get_symbol(v->tcc, "energy");
#endif
    } else {
        void *h = dlopen(source, RTLD_NOW | RTLD_LOCAL);
        if (!h) {
            fprintf(stderr, "symbench: %s\n", dlerror());
            return -1;
        }
        v->f = (rhs_fn)dlsym(h, symbol);
        v->jac = (rhs_fn)dlsym(h, "jac");
        v->energy = (energy_fn)dlsym(h, "energy");
    }
    if (!v->f) {
        fprintf(stderr, "symbench: no %s in %s\n", symbol, source);
        return -1;
    }
    return 0;
}

static int rhs_mode(const char *sys, long calls, int reps, int nv, char **specs)
{
    int sp = strcmp(sys, "sp") == 0;
    int ny = sp ? SP_NY : LZ_NY;
    const double *p = sp ? sp_pval : lz_pval;
    rhs_fn hand = sp ? rhs_sp_hand : rhs_lz_hand;
    struct variant *vs = calloc((size_t)nv, sizeof *vs);
    for (int k = 0; k < nv; k++) {
        if (load(specs[k], reps, &vs[k]) < 0) {
            return 1;
        }
    }

    static double ys[NS][4];
    srand(12345);
    for (int s = 0; s < NS; s++) {
        if (sp) {
            ys[s][0] = urand(-M_PI, M_PI);
            ys[s][1] = urand(-3, 3);
            ys[s][2] = urand(0, 2 * M_PI);
            ys[s][3] = urand(-3, 3);
        } else {
            ys[s][0] = urand(-20, 20);
            ys[s][1] = urand(-25, 25);
            ys[s][2] = urand(0, 50);
        }
    }

    for (int k = 0; k < nv; k++) {
        struct variant *v = &vs[k];
        double rel = 0, rel_e = 0, rel_j = 0;
        for (int s = 0; s < NS; s++) {
            double fh[4], fg[4], nf = 0, nd = 0;
            hand(0, ys[s], fh, p);
            v->f(0, ys[s], fg, p);
            for (int i = 0; i < ny; i++) {
                nf = fmax(nf, fabs(fh[i]));
                nd = fmax(nd, fabs(fg[i] - fh[i]));
            }
            rel = fmax(rel, nd / nf);
            if (sp && v->energy) {
                double eh = energy_sp_hand(0, ys[s], p);
                rel_e = fmax(rel_e, fabs(v->energy(0, ys[s], p) - eh) / fabs(eh));
            }
            if (v->jac) {
                double J[16], nj = 0, dj = 0;
                v->jac(0, ys[s], J, p);
                for (int j = 0; j < ny; j++) {
                    double yp[4], ym[4], fp[4], fm[4];
                    double h = 1e-5 * fmax(1, fabs(ys[s][j]));
                    memcpy(yp, ys[s], sizeof yp);
                    memcpy(ym, ys[s], sizeof ym);
                    yp[j] += h;
                    ym[j] -= h;
                    hand(0, yp, fp, p);
                    hand(0, ym, fm, p);
                    for (int i = 0; i < ny; i++) {
                        double fd = (fp[i] - fm[i]) / (2 * h);
                        nj = fmax(nj, fabs(J[ny * i + j]));
                        dj = fmax(dj, fabs(J[ny * i + j] - fd));
                    }
                }
                rel_j = fmax(rel_j, dj / nj);
            }
        }
        if (v->compile_ms >= 0) {
            printf("%d compile_ms %.2f\n", k, v->compile_ms);
        }
        printf("%d agree_rhs %.1e\n", k, rel);
        if (sp && v->energy) {
            printf("%d agree_energy %.1e\n", k, rel_e);
        }
        if (v->jac) {
            printf("%d agree_jac_fd %.1e\n", k, rel_j);
        }
    }

    /* round robin over the variants, so that a change of load hits them all alike */
    double *ns = malloc(sizeof(double) * (size_t)reps * (size_t)nv), sink = 0, fo[4];
    for (int r = 0; r < reps; r++) {
        for (int k = 0; k < nv; k++) {
            rhs_fn f = vs[k].f;
            double t0 = now_s();
            for (long c = 0; c < calls; c++) {
                f(0, ys[c & (NS - 1)], fo, p);
                sink += fo[1] + fo[ny - 1];
            }
            ns[(size_t)k * (size_t)reps + (size_t)r] = 1e9 * (now_s() - t0) / (double)calls;
        }
    }
    for (int k = 0; k < nv; k++) {
        double *v = ns + (size_t)k * (size_t)reps;
        printf("%d ns_min %.1f\n", k, vmin(v, reps));
        printf("%d ns %.1f\n", k, median(v, reps));
        if (vs[k].tcc) {
            tcc_delete(vs[k].tcc);
        }
    }
    fprintf(stderr, "(checksum %g)\n", sink);
    free(ns);
    free(vs);
    return 0;
}

static int dlopen_mode(int reps, const char *path)
{
    double *t = malloc(sizeof(double) * (size_t)reps);
    for (int r = 0; r < reps; r++) {
        double t0 = now_s();
        void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (!h || !dlsym(h, "rhs") || !dlsym(h, "jac") || !dlsym(h, "energy")) {
            fprintf(stderr, "symbench: %s: %s\n", path, dlerror());
            return 1;
        }
        t[r] = now_s() - t0;
        dlclose(h);
    }
    double first = t[0];
    printf("median_us %.1f\nfirst_us %.1f\n", 1e6 * median(t, reps), 1e6 * first);
    free(t);
    return 0;
}

static int nan_mode(const char *path)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    int (*isbad)(double) = h ? (int (*)(double))dlsym(h, "isbad") : NULL;
    if (!isbad) {
        fprintf(stderr, "symbench: %s: %s\n", path, dlerror());
        return 1;
    }
    printf("isbad_nan %d\nisbad_inf %d\nisbad_one %d\n", isbad(NAN), isbad(INFINITY), isbad(1.0));
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 4 && strcmp(argv[1], "time-cmd") == 0) {
        return time_cmd(atoi(argv[2]), argv + 3);
    }
    if (argc >= 6 && strcmp(argv[1], "rhs") == 0) {
        return rhs_mode(argv[2], atol(argv[3]), atoi(argv[4]), argc - 5, argv + 5);
    }
    if (argc == 4 && strcmp(argv[1], "dlopen") == 0) {
        return dlopen_mode(atoi(argv[2]), argv[3]);
    }
    if (argc == 3 && strcmp(argv[1], "nan") == 0) {
        return nan_mode(argv[2]);
    }
    fprintf(stderr, "usage: see the comment at the top of symbench.c\n");
    return 2;
}
