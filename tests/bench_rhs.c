/* bench_rhs.c - cost of one right-hand side evaluation of the spring pendulum (not a test).
 *
 * Times, in a tight loop, the function every engine integrates (cl_model_rhs on a model with the
 * thesis default parameters and no effects), the bare system function (sys->rhs) and the same
 * model call behind a SUNDIALS-style callback taking N_Vectors through a function pointer (what
 * ARKODE calls). The state changes slightly on every call (nothing can be hoisted) and a checksum
 * of the results is printed (nothing can be dropped). Each variant runs REPS times; the median
 * and the minimum per call are printed as machine-readable lines "key value" for bench/bench:
 *   rhs_ns, rhs_ns_min          cl_model_rhs, independent calls (throughput)
 *   sys_rhs_ns, sys_rhs_ns_min  sys->rhs, independent calls
 *   sundials_rhs_ns, ..._min    N_Vector callback -> cl_model_rhs, independent calls
 *   rhs_chain_ns, ..._min       cl_model_rhs where each state depends on the previous result
 *                               (latency: Runge-Kutta stages depend on each other like this)
 * The repetitions go round robin over the variants.
 * Usage: bench_rhs [--scene SCENE [--compare SYSTEM]] [CALLS [REPS [STATES.txt]]]   (defaults
 * 2000000, 9, and one state near the Fig 2.6 initial state). STATES.txt: `chaoslab dump OUT.h5
 * /trajectory` text; its states are evaluated in turn, which gives the cost along that orbit.
 *
 * --scene SCENE: the system of a scene (its parameters and effects; a 4-dimensional state) instead
 * of the built-in spring pendulum; for a system the scene defines (system = lagrangian, ode) also
 *   derive_s, code_s, code_cached   the derivation's wall time (GiNaC), the compile or cache-load
 *                                   time of its code (compiled.c), 1 when it came from the cache
 *   mb_ns, mb_ns_min                a Lagrangian with a non-diagonal mass matrix: the generated
 *                                   M and b alone (the rest of sys_rhs_ns is the Cholesky solve)
 * --compare SYSTEM: f of the scene's system against the built-in SYSTEM (same parameter values by
 * name) at 10000 random states (angles uniform in [-pi, pi], velocities in [-3, 3]):
 *   check_max_rel_diff   max over states of max_i |f_i - f_ref,i| / max_i |f_ref,i| */
#include "chaoslab.h"
#include "run.h"
#include "model_default.h"
#include "system/user/user.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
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

/* The states evaluated: the rows of a trajectory file, or else one state near the Fig 2.6
 * initial state [1.82, 0, pi, 0]. The cost of sin/cos depends on the angles (glibc reduces
 * larger arguments differently), so states from the actual orbit give the representative cost. */
#define MAX_STATES 100000
static double states[MAX_STATES][4];
static long nstates = 0;

/* Read rows "t gamma gamma_dot theta theta_dot ..." (chaoslab dump text; '#' lines skipped). */
static int load_states(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        perror(path);
        return -1;
    }
    char line[4096];
    while (nstates < MAX_STATES && fgets(line, sizeof line, f)) {
        double t, *y = states[nstates];
        if (line[0] == '#') {
            continue;
        }
        if (sscanf(line, "%lf %lf %lf %lf %lf", &t, &y[0], &y[1], &y[2], &y[3]) == 5) {
            nstates++;
        }
    }
    fclose(f);
    if (nstates == 0) {
        fprintf(stderr, "bench_rhs: %s: no state rows (expected t gamma gamma_dot theta theta_dot)\n", path);
        return -1;
    }
    return 0;
}

/* State of call i: a stored state (cycling) with a perturbation of at most ~1e-6. */
static void state(long i, double *y)
{
    double d = 1e-9 * (double)(i & 0x3ff);
    if (nstates > 0) {
        const double *s = states[i % nstates];
        y[0] = s[0] + d;
        y[1] = s[1] - d;
        y[2] = s[2] - 0.5 * d;
        y[3] = s[3] + d;
    } else {
        y[0] = 1.82 + d;
        y[1] = 0.3 - d;
        y[2] = M_PI - 0.5 * d;
        y[3] = -0.2 + d;
    }
}

/* Keeps the compiler from treating the callee as known (everything goes through these). */
static int (*volatile sys_rhs_ptr)(double, const double *, double *, const double *, const void *);
static int (*volatile model_rhs_ptr)(double, const double *, double *, struct cl_model *) = cl_model_rhs;

static int sundials_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    return model_rhs_ptr(t, NV_DATA_S(y), NV_DATA_S(ydot), (struct cl_model *)ud);
}
static int (*volatile sundials_rhs_ptr)(sunrealtype, N_Vector, N_Vector, void *) = sundials_rhs;

enum variant { V_MODEL, V_SYS, V_SUNDIALS, V_CHAIN, V_MB, NV };
static const char *const vname[NV] = {"rhs_ns", "sys_rhs_ns", "sundials_rhs_ns", "rhs_chain_ns", "mb_ns"};
static cl_u_mb_fn volatile mb_ptr; /* V_MB: the generated M, b of a general Lagrangian */

/* One timed repetition of `calls` evaluations; returns seconds, adds to *sum. */
static double run(enum variant v, long calls, struct cl_model *m, N_Vector ny, N_Vector ndy,
                  double *sum, int *fails)
{
    double y[CL_MAX_DIM], dy[CL_MAX_DIM], acc = 0.0;
    int bad = 0;
    double t0 = now();
    switch (v) {
    case V_MODEL:
        for (long i = 0; i < calls; i++) {
            state(i, y);
            bad += model_rhs_ptr(0.0, y, dy, m);
            acc += dy[1] + dy[3];
        }
        break;
    case V_SYS: {
        int (*f)(double, const double *, double *, const double *, const void *) = sys_rhs_ptr;
        for (long i = 0; i < calls; i++) {
            state(i, y);
            bad += f(0.0, y, dy, m->p, m->sys->ctx);
            acc += dy[1] + dy[3];
        }
        break;
    }
    case V_SUNDIALS: {
        double *py = NV_DATA_S(ny), *pdy = NV_DATA_S(ndy);
        for (long i = 0; i < calls; i++) {
            state(i, py);
            bad += sundials_rhs_ptr(0.0, ny, ndy, m);
            acc += pdy[1] + pdy[3];
        }
        break;
    }
    case V_CHAIN:
        /* Each state depends on the previous derivative, as the stages of one step do. */
        state(0, y);
        for (long i = 0; i < calls; i++) {
            bad += model_rhs_ptr(0.0, y, dy, m);
            for (int j = 0; j < 4; j++) {
                y[j] += 1e-9 * dy[j];
            }
            acc += dy[1];
            if ((i & 0x3ff) == 0x3ff) {
                state(i, y); /* stay near the stored states */
            }
        }
        break;
    case V_MB: {
        double M[CL_MAX_DIM * CL_MAX_DIM], b[CL_MAX_DIM];
        cl_u_mb_fn f = mb_ptr;
        for (long i = 0; i < calls; i++) {
            state(i, y);
            bad += f(0.0, y, m->p, M, b);
            acc += b[0] + M[1];
        }
        break;
    }
    default:
        break;
    }
    double dt = now() - t0;
    *sum += acc;
    *fails += bad;
    return dt;
}

/* max over random states of max_i |f_i - g_i| / max_i |g_i|, f of m, g of the built-in ref with
 * the parameters of the same names (defaults for the others). -1 when ref is unknown. */
static double compare(const struct cl_model *m, const char *ref_name)
{
    const struct cl_system *ref = cl_registry_system(ref_name);
    if (!ref || ref->dim != m->sys->dim) {
        return -1.0;
    }
    double rp[CL_MAX_PARAMS];
    for (int i = 0; i < cl_system_nparams(ref); i++) {
        rp[i] = ref->params[i].def;
        for (int j = 0; j < cl_system_nparams(m->sys); j++) {
            if (strcmp(ref->params[i].name, m->sys->params[j].name) == 0) {
                rp[i] = m->p[j];
            }
        }
    }
    unsigned long long x = 88172645463325252ULL; /* xorshift64 */
    double worst = 0.0;
    for (int s = 0; s < 10000; s++) {
        double y[CL_MAX_DIM], f[CL_MAX_DIM], g[CL_MAX_DIM], num = 0.0, den = 0.0;
        for (int i = 0; i < ref->dim; i++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            double u = (double)(x >> 11) * 0x1.0p-53;
            y[i] = i % 2 == 0 ? M_PI * (2.0 * u - 1.0) : 3.0 * (2.0 * u - 1.0);
        }
        if (m->sys->rhs(0.0, y, f, m->p, m->sys->ctx) != 0 || ref->rhs(0.0, y, g, rp, ref->ctx) != 0) {
            continue;
        }
        for (int i = 0; i < ref->dim; i++) {
            num = fmax(num, fabs(f[i] - g[i]));
            den = fmax(den, fabs(g[i]));
        }
        worst = fmax(worst, num / den);
    }
    return worst;
}

int main(int argc, char **argv)
{
    const char *scene = NULL, *ref = NULL;
    while (argc > 2 && (strcmp(argv[1], "--scene") == 0 || strcmp(argv[1], "--compare") == 0)) {
        *(strcmp(argv[1], "--scene") == 0 ? &scene : &ref) = argv[2];
        argv += 2;
        argc -= 2;
    }
    long calls = argc > 1 ? strtol(argv[1], NULL, 10) : 2000000L;
    int reps = argc > 2 ? (int)strtol(argv[2], NULL, 10) : 9;
    if (calls < 1 || reps < 1 || reps > 1000 || argc > 4 || (ref && !scene)) {
        fprintf(stderr, "usage: bench_rhs [--scene SCENE [--compare SYSTEM]] [CALLS [REPS [STATES.txt]]]  (CALLS >= 1, "
                        "1 <= REPS <= 1000)\n");
        return 2;
    }
    if (argc > 3 && load_states(argv[3]) != 0) {
        return 1;
    }
    struct cl_model m;
    memset(&m, 0, sizeof m);
    const struct cl_system *sys;
    const struct cl_user *user = NULL;
    static struct cl_scene sc;
    if (scene) {
        struct cl_error e = {0};
        if (cl_scene_load(&sc, scene, NULL, 0, &e) != CL_OK) {
            fprintf(stderr, "bench_rhs: %s\n", e.msg);
            return 1;
        }
        cl_model_from_scene(&sc, &m);
        sys = m.sys;
        m.with_work = 0;
        m.neq = sys->dim;
        if (strcmp(sys->name, "lagrangian") == 0 || strcmp(sys->name, "ode") == 0) {
            user = sys->ctx;
        }
    } else {
        model_default(&m); /* thesis §3.2 defaults */
        sys = m.sys;
    }
    if (sys->dim != 4) {
        fprintf(stderr, "bench_rhs: %s has %d state variables (4 expected)\n", sys->name, sys->dim);
        return 1;
    }
    sys_rhs_ptr = sys->rhs;
    int nv = V_MB;
    if (user && user->bind.general) {
        mb_ptr = user->bind.mb;
        nv = NV;
    }

    SUNContext ctx = NULL;
    if (SUNContext_Create(SUN_COMM_NULL, &ctx) != 0) {
        fprintf(stderr, "bench_rhs: SUNContext_Create failed\n");
        return 1;
    }
    N_Vector ny = N_VNew_Serial(sys->dim, ctx), ndy = N_VNew_Serial(sys->dim, ctx);
    if (!ny || !ndy) {
        fprintf(stderr, "bench_rhs: out of memory\n");
        return 1;
    }

    double *t = malloc((size_t)NV * (size_t)reps * sizeof *t);
    if (!t) {
        fprintf(stderr, "bench_rhs: out of memory\n");
        return 1;
    }
    double sum = 0.0;
    int fails = 0;
    /* Warm-up (caches, frequency) and a check that the counter counts every call. */
    m.nrhs = 0;
    run(V_MODEL, calls / 10 + 1, &m, ny, ndy, &sum, &fails);
    if (m.nrhs != calls / 10 + 1) {
        fprintf(stderr, "bench_rhs: cl_model_rhs counted %ld calls of %ld\n", m.nrhs, calls / 10 + 1);
    }
    printf("system %s\ncalls %ld\nreps %d\n", sys->name, calls, reps);
    if (user) {
        printf("derive_s %.4f\ncode_s %.4f\ncode_cached %d\n", user->bind.derive_seconds, user->bind.code.seconds, user->bind.code.cached);
    }
    if (ref) {
        printf("check_max_rel_diff %.3e\ncheck_against %s\n", compare(&m, ref), ref);
    }
    if (nstates > 0) {
        printf("states %ld (from %s)\n", nstates, argv[3]);
    } else {
        printf("states 1 (near the Fig 2.6 initial state)\n");
    }
    /* Round robin over the variants, so that a slow phase of the machine hits all alike. */
    for (int r = 0; r < reps; r++) {
        for (int v = 0; v < nv; v++) {
            t[v * reps + r] = run((enum variant)v, calls, &m, ny, ndy, &sum, &fails) / (double)calls * 1e9;
        }
    }
    for (int v = 0; v < nv; v++) {
        double med = median(t + v * reps, reps);
        printf("%s %.2f\n%s_min %.2f\n", vname[v], med, vname[v], t[v * reps]);
    }
    printf("checksum %.17g\n", sum);
    if (fails) {
        fprintf(stderr, "bench_rhs: %d evaluations reported failure\n", fails);
    }
    free(t);
    N_VDestroy(ny);
    N_VDestroy(ndy);
    SUNContext_Free(&ctx);
    return fails ? 1 : 0;
}
