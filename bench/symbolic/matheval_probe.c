/* matheval_probe.c - GNU libmatheval 1.1.11 as the computer-algebra side (a probe, not part of
 * chaoslab).
 *
 * The same derivations as ginac_probe.cc. libmatheval has no API to build expressions: sums and
 * products of derived expressions are made by pasting their evaluator_get_string text and
 * creating a new evaluator from it (which is what a user of the library has to do). Times parse +
 * derive (median of REPS), reports the derived text sizes and what simplification happens, and
 * the cost of evaluating the derived spring pendulum right-hand side with evaluator_evaluate (the
 * library's tree interpreter; it has no C printer) against hand.c.
 * Usage: matheval_probe [REPS [CALLS]]   (defaults 21, 20000; the interpreted call takes tens of
 * microseconds) Prints markdown. */
#include "hand.h"
#include "systems.h"

#include <math.h>
#include <matheval.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

static void *create(const char *s)
{
    char *c = strdup(s);
    void *e = evaluator_create(c);
    free(c);
    if (!e) {
        fprintf(stderr, "matheval_probe: evaluator_create failed on %.80s...\n", s);
        exit(1);
    }
    return e;
}

static void *deriv(void *e, const char *name)
{
    return evaluator_derivative(e, (char *)name);
}

static const char *text(void *e)
{
    return evaluator_get_string(e);
}

/* sprintf into a fresh buffer */
static char *fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
#include <stdarg.h>
static char *fmt(const char *f, ...)
{
    va_list a, b;
    va_start(a, f);
    va_copy(b, a);
    int n = vsnprintf(NULL, 0, f, a);
    va_end(a);
    char *s = malloc((size_t)n + 1);
    vsnprintf(s, (size_t)n + 1, f, b);
    va_end(b);
    return s;
}

struct sp {
    void *L, *M[2][2], *b[2], *E, *f[4], *J[16];
};

static void derive_sp(struct sp *d)
{
    d->L = create(SP_LAGRANGIAN);
    void *dLdqd[2], *dLdq[2];
    for (int i = 0; i < 2; i++) {
        dLdqd[i] = deriv(d->L, sp_qdot[i]);
        dLdq[i] = deriv(d->L, sp_q[i]);
    }
    for (int i = 0; i < 2; i++) {
        void *A[2];
        for (int j = 0; j < 2; j++) {
            d->M[i][j] = deriv(dLdqd[i], sp_qdot[j]);
            A[j] = deriv(dLdqd[i], sp_q[j]);
        }
        char *s = fmt("(%s)-((%s)*%s+(%s)*%s)", text(dLdq[i]), text(A[0]), sp_qdot[0], text(A[1]), sp_qdot[1]);
        d->b[i] = create(s);
        free(s);
        evaluator_destroy(A[0]);
        evaluator_destroy(A[1]);
    }
    char *s = fmt("%s*(%s)+%s*(%s)-(%s)", sp_qdot[0], text(dLdqd[0]), sp_qdot[1], text(dLdqd[1]), text(d->L));
    d->E = create(s);
    free(s);
    d->f[0] = create(sp_y[1]);
    d->f[2] = create(sp_y[3]);
    for (int i = 0; i < 2; i++) {
        s = fmt("(%s)/(%s)", text(d->b[i]), text(d->M[i][i]));
        d->f[2 * i + 1] = create(s);
        free(s);
    }
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            d->J[4 * i + j] = deriv(d->f[i], sp_y[j]);
        }
    }
    for (int i = 0; i < 2; i++) {
        evaluator_destroy(dLdqd[i]);
        evaluator_destroy(dLdq[i]);
    }
}

static void free_sp(struct sp *d)
{
    evaluator_destroy(d->L);
    evaluator_destroy(d->E);
    for (int i = 0; i < 2; i++) {
        evaluator_destroy(d->b[i]);
        for (int j = 0; j < 2; j++) {
            evaluator_destroy(d->M[i][j]);
        }
    }
    for (int i = 0; i < 4; i++) {
        evaluator_destroy(d->f[i]);
    }
    for (int i = 0; i < 16; i++) {
        evaluator_destroy(d->J[i]);
    }
}

struct lz {
    void *f[3], *J[9];
};

static void derive_lz(struct lz *d)
{
    for (int i = 0; i < 3; i++) {
        d->f[i] = create(lz_rhs[i]);
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d->J[3 * i + j] = deriv(d->f[i], lz_y[j]);
        }
    }
}

static void free_lz(struct lz *d)
{
    for (int i = 0; i < 3; i++) {
        evaluator_destroy(d->f[i]);
    }
    for (int i = 0; i < 9; i++) {
        evaluator_destroy(d->J[i]);
    }
}

static size_t total(void **e, int n)
{
    size_t s = 0;
    for (int i = 0; i < n; i++) {
        s += strlen(text(e[i]));
    }
    return s;
}

static double urand(double a, double b)
{
    return a + (b - a) * ((double)rand() / RAND_MAX);
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 21;
    if (reps < 1) {
        reps = 1;
    }
    long calls = argc > 2 ? atol(argv[2]) : 20000;

    /* simplification */
    const char *probe[][2] = {{"x^2", "x"}, {"sin(x)^2+cos(x)^2", "x"}, {"x*1+0*y+2*3", NULL}, {"(x+y)^2-(x+y)^2", NULL}};
    printf("libmatheval simplification:");
    for (int i = 0; i < 4; i++) {
        void *e = create(probe[i][0]);
        void *d = probe[i][1] ? deriv(e, probe[i][1]) : NULL;
        printf("%s %s%s -> `%s`", i ? ";" : "", probe[i][1] ? "d/dx " : "", probe[i][0], text(d ? d : e));
        if (d) {
            evaluator_destroy(d);
        }
        evaluator_destroy(e);
    }
    printf("\n\n");

    double *t = malloc(sizeof(double) * (size_t)reps), first_sp = 0, first_lz = 0;
    struct sp d = {0};
    for (int r = 0; r < reps; r++) {
        double t0 = now_s();
        derive_sp(&d);
        t[r] = now_s() - t0;
        if (r == 0) {
            first_sp = t[r];
        }
        if (r + 1 < reps) {
            free_sp(&d);
        }
    }
    double med_sp = median(t, reps);
    struct lz z = {0};
    for (int r = 0; r < reps; r++) {
        double t0 = now_s();
        derive_lz(&z);
        t[r] = now_s() - t0;
        if (r == 0) {
            first_lz = t[r];
        }
        if (r + 1 < reps) {
            free_lz(&z);
        }
    }
    double med_lz = median(t, reps);

    printf("libmatheval spring pendulum: M_00 is %zu B of text, beginning `%.100s...`; M_01 is %zu B (both constant "
           "only by evaluation: 0*x terms are kept)\n\n",
           strlen(text(d.M[0][0])), text(d.M[0][0]), strlen(text(d.M[0][1])));
    printf("libmatheval spring pendulum derived text: f %zu B, J %zu B, b %zu B, E %zu B; d f_1/d gamma alone: %zu B\n\n",
           total(d.f, 4), total(d.J, 16), total(d.b, 2), strlen(text(d.E)), strlen(text(d.J[4])));
    printf("libmatheval Lorenz derived text: f %zu B, J %zu B; J = [", total(z.f, 3), total(z.J, 9));
    for (int i = 0; i < 9; i++) {
        printf("%s`%s`", i ? ", " : "", text(z.J[i]));
    }
    printf("]\n\n");

    /* the interpreted right-hand side against hand.c */
    char *names[SP_NY + SP_NP];
    double vals[SP_NY + SP_NP];
    for (int i = 0; i < SP_NY; i++) {
        names[i] = (char *)sp_y[i];
    }
    for (int i = 0; i < SP_NP; i++) {
        names[SP_NY + i] = (char *)sp_p[i];
        vals[SP_NY + i] = sp_pval[i];
    }
    enum { NS = 1024 };
    static double ys[NS][4];
    srand(12345);
    double maxrel = 0, maxrel_e = 0;
    for (int s = 0; s < NS; s++) {
        ys[s][0] = urand(-M_PI, M_PI);
        ys[s][1] = urand(-3, 3);
        ys[s][2] = urand(0, 2 * M_PI);
        ys[s][3] = urand(-3, 3);
        double fh[4], fm[4], nf = 0, nd = 0;
        rhs_sp_hand(0, ys[s], fh, sp_pval);
        memcpy(vals, ys[s], sizeof ys[s]);
        for (int i = 0; i < 4; i++) {
            fm[i] = evaluator_evaluate(d.f[i], SP_NY + SP_NP, names, vals);
            nf = fmax(nf, fabs(fh[i]));
            nd = fmax(nd, fabs(fm[i] - fh[i]));
        }
        maxrel = fmax(maxrel, nd / nf);
        double eh = energy_sp_hand(0, ys[s], sp_pval), em = evaluator_evaluate(d.E, SP_NY + SP_NP, names, vals);
        maxrel_e = fmax(maxrel_e, fabs(em - eh) / fabs(eh));
    }
    double ns[9], sink = 0;
    for (int r = 0; r < 9; r++) {
        double t0 = now_s();
        for (long c = 0; c < calls; c++) {
            memcpy(vals, ys[c & (NS - 1)], sizeof ys[0]);
            sink += evaluator_evaluate(d.f[1], SP_NY + SP_NP, names, vals);
            sink += evaluator_evaluate(d.f[3], SP_NY + SP_NP, names, vals);
        }
        ns[r] = 1e9 * (now_s() - t0) / (double)calls;
    }
    printf("| libmatheval 1.1.11 (median of %d) | parse + derive M, b, E, f, J | first run | derived text f + J + E | "
           "rhs by evaluator_evaluate | rhs agreement with hand.c (max rel, 1024 states) | energy agreement |\n",
           reps);
    printf("|:---|---:|---:|---:|---:|---:|---:|\n");
    printf("| spring pendulum | %.3f ms | %.3f ms | %zu B | %.0f ns/call | %.1e | %.1e |\n", 1e3 * med_sp, 1e3 * first_sp,
           total(d.f, 4) + total(d.J, 16) + strlen(text(d.E)), median(ns, 9), maxrel, maxrel_e);
    printf("| Lorenz | %.3f ms | %.3f ms | %zu B | | | |\n\n", 1e3 * med_lz, 1e3 * first_lz, total(z.f, 3) + total(z.J, 9));
    fprintf(stderr, "(checksum %g)\n", sink);
    free_sp(&d);
    free_lz(&z);
    free(t);
    return 0;
}
