/* test_integrators.c - every explicit method reaches its nominal order, and so does its
 * embedded method, on the thesis's Fig 2.1 problem y' = y x^2 - y, y(1) = 1 (exact solution
 * exp((x^3 - 3x + 2)/3), non-autonomous so wrong stage times show). It guards any SUNDIALS:
 * ERKStep before 6.7.0 reused the last stage of every table with c[s-1] = 1 as f(y_{n+1})
 * (false FSAL), and RK4 then showed order 3, DOP853 order 5. Observed order from fixed steps
 * h, h/2: log2(e(h)/e(h/2)).
 * Also: exact outputs against interpolated outputs for DOP853 on the spring pendulum; every name a
 * method answers to (its name, alias and former name) finds that method and no other. */
#include "chaoslab.h"
#include "run.h"
#include "engine/methods.h"
#include "check.h"
#include "model_default.h"

#include <arkode/arkode_butcher_erk.h>
#include <float.h>
#include <stdlib.h>
#include <string.h>

static double global_error(const struct cl_method *meth, int nsteps)
{
    struct cl_model m = {0};
    m.sys = cl_registry_system("thesis_ivp");
    m.neq = 1;
    double x0 = 1.0, x1 = 3.0, y0 = 1.0, y1 = 0, exact;
    struct cl_integrator_opts o = {.dt = (x1 - x0) / nsteps, .max_steps = 100000000, .exact_outputs = 1};
    struct cl_error e = {CL_OK, ""};
    if (cl_run_integrate(&m, meth, &o, x0, &y0, x1, &y1, NULL, &e) != CL_OK) {
        printf("  %s N=%d: %s\n", meth->name, nsteps, e.msg);
        return NAN;
    }
    m.sys->exact(x1, &exact, m.p, m.sys->ctx);
    return fabs(y1 - exact) / fabs(exact);
}

/* Observed order on x in [1, 3]: halve the step from N = 2 steps until the relative error falls
 * below the round-off floor 20 N eps, and report the order of the last pair with both errors in
 * [20 N eps, 1e-2], i.e. the most asymptotic pair still clear of round-off. */
static double observed_order(const struct cl_method *meth, double *err_lo, int *n_lo)
{
    double prev = NAN, order = NAN;
    for (int n = 2; n <= 1 << 16; n *= 2) {
        double err = global_error(meth, n);
        if (!isfinite(err)) {
            return NAN;
        }
        double floor_ = 20.0 * n * DBL_EPSILON; /* accumulated round-off */
        if (isfinite(prev) && prev <= 1e-2 && err >= floor_) {
            order = log2(prev / err);
            *err_lo = err;
            *n_lo = n;
        }
        if (err < floor_) {
            break;
        }
        prev = err;
    }
    return order;
}

/* The embedded method of a table as a method of its own: b := d, order p. */
static int embedded_method(const struct cl_method *meth, struct cl_method *em, struct cl_tableau *tab,
                           double **store)
{
    int s;
    const double *c, *d;
    double *A;
    ARKodeButcherTable B = NULL;
    if (meth->tab) {
        s = meth->tab->s;
        c = meth->tab->c;
        d = meth->tab->d;
        A = malloc((size_t)(s * s) * sizeof *A);
        memcpy(A, meth->tab->A, (size_t)(s * s) * sizeof *A);
    } else {
        B = ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)meth->variant);
        s = B->stages;
        c = B->c;
        d = B->d;
        A = malloc((size_t)(s * s) * sizeof *A);
        for (int i = 0; i < s; i++) {
            for (int j = 0; j < s; j++) {
                A[i * s + j] = B->A[i][j];
            }
        }
    }
    double *cc = malloc((size_t)s * sizeof *cc), *bb = malloc((size_t)s * sizeof *bb);
    memcpy(cc, c, (size_t)s * sizeof *cc);
    memcpy(bb, d, (size_t)s * sizeof *bb);
    if (B) {
        ARKodeButcherTable_Free(B);
    }
    *tab = (struct cl_tableau){s, meth->p, 0, cc, A, bb, NULL};
    *em = *meth;
    em->variant = -1;
    em->tab = tab;
    em->q = meth->p;
    em->p = 0;
    store[0] = cc;
    store[1] = A;
    store[2] = bb;
    return 0;
}

/* ---- Order conditions (Butcher): a table has order q iff b . Phi(t) = 1 / gamma(t) for every
 * rooted tree t with at most q nodes, Phi the elementary-weight vector over the stages. The
 * trees come from Beyer and Hedetniemi's level-sequence generator (SIAM J. Comput. 9 (1980)
 * 706-712), each once; their counts 1, 1, 2, 4, 9, 20, 48, 115, 286 are checked too. ---- */
#define OC_MAXN 10
#define OC_MAXS 24

/* Residual max over the trees with n nodes of |b . Phi(t) gamma(t) - 1| (relative). */
static double oc_residual(int s, const double *A, const double *b, int n, int *ntrees)
{
    int L[OC_MAXN]; /* level sequence, root at level 1: the path 1, 2, ..., n first */
    for (int i = 0; i < n; i++) {
        L[i] = i + 1;
    }
    double worst = 0;
    *ntrees = 0;
    for (;;) {
        /* the tree: parent of i = the last j < i one level up; post-order via reverse index */
        double v[OC_MAXN][OC_MAXS];
        int size[OC_MAXN];
        for (int i = 0; i < n; i++) {
            size[i] = 1;
            for (int k = 0; k < s; k++) {
                v[i][k] = 1.0;
            }
        }
        double gamma = 1.0;
        for (int i = n - 1; i >= 0; i--) {
            gamma *= size[i];
            if (i == 0) {
                break;
            }
            int par = i - 1;
            while (L[par] != L[i] - 1) {
                par--;
            }
            size[par] += size[i];
            for (int k = 0; k < s; k++) { /* v[par] *= A v[i] */
                double a = 0;
                for (int j = 0; j < s; j++) {
                    a += A[k * s + j] * v[i][j];
                }
                v[par][k] *= a;
            }
        }
        double phi = 0;
        for (int k = 0; k < s; k++) {
            phi += b[k] * v[0][k];
        }
        worst = check_max(worst, fabs(phi * gamma - 1.0));
        ++*ntrees;
        /* successor: p = last index with level > 2, q = last index before p one level up */
        int pp = n - 1;
        while (pp > 0 && L[pp] <= 2) {
            pp--;
        }
        if (pp <= 0) {
            break;
        }
        int q = pp - 1;
        while (L[q] != L[pp] - 1) {
            q--;
        }
        for (int i = pp; i < n; i++) {
            L[i] = L[i - (pp - q)];
        }
    }
    return worst;
}

/* Every Runge-Kutta table (chaoslab's and ARKODE's) satisfies the conditions of its stated
 * order q to round-off and fails some of order q + 1 (so q is not understated), and the same for
 * its embedding and p. Round-off: the sums run over up to 16 stages with |a_ij| <= 36. */
static void test_order_conditions(void)
{
    static const int counts[OC_MAXN] = {1, 1, 2, 4, 9, 20, 48, 115, 286, 719};
    for (int n = 1; n <= OC_MAXN; n++) {
        double A1 = 0, b1 = 1;
        int nt = 0;
        oc_residual(1, &A1, &b1, n, &nt);
        check_true(nt == counts[n - 1], "order conditions: %d rooted trees with %d nodes (want %d)", nt, n,
              counts[n - 1]);
    }
    for (int i = 0; cl_methods[i].name; i++) {
        const struct cl_method *m = &cl_methods[i];
        if (!cl_method_can(m, CL_CAP_ERK_TABLE)) {
            continue;
        }
        struct cl_tableau tab = {0};
        double *store[4] = {NULL, NULL, NULL, NULL};
        const double *b = NULL;
        if (m->tab) {
            tab = *m->tab;
        } else { /* an ARKODE table: a copy */
            ARKodeButcherTable B = ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)m->variant);
            int ns = B->stages;
            double *A = store[0] = calloc((size_t)(ns * ns), sizeof *A);
            double *bd = store[1] = calloc((size_t)(2 * ns), sizeof *bd);
            for (int r = 0; r < ns; r++) {
                for (int c = 0; c < ns; c++) {
                    A[r * ns + c] = B->A[r][c];
                }
                bd[r] = B->b[r];
                bd[ns + r] = B->p > 0 ? B->d[r] : 0.0;
            }
            tab = (struct cl_tableau){ns, B->q, B->p, NULL, A, bd, bd + ns};
            ARKodeButcherTable_Free(B);
        }
        b = tab.b;
        for (int pass = 0; pass < 2 && tab.s <= OC_MAXS; pass++) {
            int order = pass ? m->p : m->q, nt;
            const double *w = pass ? tab.d : b;
            if (pass && m->p <= 0) {
                break;
            }
            double in = 0;
            for (int n = 1; n <= order; n++) {
                in = check_max(in, oc_residual(tab.s, tab.A, w, n, &nt));
            }
            double out = order < OC_MAXN ? oc_residual(tab.s, tab.A, w, order + 1, &nt) : 1;
            check_true(in < 1e-12, "%s%s: order conditions up to order %d hold (max relative residual %.1e)",
                  m->name, pass ? " (embedding)" : "", order, in);
            check_true(out > 1e-6, "%s%s: some order-%d condition fails (max relative residual %.1e)", m->name,
                  pass ? " (embedding)" : "", order + 1, out);
        }
        for (int k = 0; k < 4; k++) {
            free(store[k]);
        }
    }
}

static void test_orders(void)
{
    for (int i = 0; cl_methods[i].name; i++) {
        const struct cl_method *m = &cl_methods[i];
        if (!cl_method_can(m, CL_CAP_FIXED_STEP) || cl_method_can(m, CL_CAP_SYMPLECTIC)) {
            continue; /* observed_order takes fixed steps; the thesis IVP is not separable (test_sprk) */
        }
        double err = 0;
        int n = 0;
        double q = observed_order(m, &err, &n);
        /* the order fitted to successive halvings is q + O(h) from the next error term (q - 0.16 at the worst
         * measured, ARK548's 4.84); 0.2 tells q from q - 1 */
        check_abs(q, m->q, 0.2, "%s: observed order (error %.2e at %d steps)", m->name, err, n);
        if (cl_method_can(m, CL_CAP_EMBEDDED) && cl_method_can(m, CL_CAP_ERK_TABLE)) {
            struct cl_method em;
            struct cl_tableau tab;
            double *store[3];
            embedded_method(m, &em, &tab, store);
            /* Embeddings are built to estimate the main method's error, so their order-(p+1) terms
             * are large and the observed order approaches p from above (vern98: 8.3 at the
             * round-off floor); test_order_conditions pins the order exactly. */
            double qe = observed_order(&em, &err, &n);
            check_true(qe > m->p - 0.2 && qe < m->p + 0.5,
                  "%s: observed order of the embedded method %.2f in [p - 0.2, p + 0.5], p = %d "
                  "(error %.2e at %d steps)", m->name, qe, m->p, err, n);
            for (int k = 0; k < 3; k++) {
                free(store[k]);
            }
        }
    }
}

/* Interpolated outputs cap DOP853's accuracy (Hermite degree <= 5); exact outputs do not.
 * Reference: DOP853 at rtol = atol = 1e-13 with exact outputs. */
static void test_output_modes(void)
{
    const struct cl_method *dop = cl_registry_method("dop853");
    struct cl_model m;
    model_default(&m);
    double y0[4] = {1.82, 0, M_PI, 0};
    const int nout = 101;
    double ref[101][4], maxerr[2] = {0, 0};
    struct cl_error e = {CL_OK, ""};
    for (int pass = -1; pass < 2; pass++) {
        struct cl_integrator_opts o = {.rtol = pass < 0 ? 1e-13 : 1e-10, .atol = pass < 0 ? 1e-13 : 1e-10,
            .max_steps = 100000000, .exact_outputs = pass != 0};
        const struct cl_engine *eng = dop->engine;
        void *s = eng->create(&m, dop, &o, 0.0, y0, &e);
        if (!check_true(s != NULL, "dop853 output-mode run %d: create (%s)", pass, e.msg)) {
            return;
        }
        double y[4], t;
        for (int k = 1; k < nout; k++) {
            if (eng->advance(s, 40.0 * k / (nout - 1), &t, y, &e) != CL_OK) {
                check_true(0, "dop853 output-mode run %d: advance to %g: %s", pass, 40.0 * k / (nout - 1), e.msg);
                maxerr[pass < 0 ? 0 : pass] = NAN;
                break;
            }
            for (int j = 0; j < 4; j++) {
                if (pass < 0) {
                    ref[k][j] = y[j];
                } else {
                    maxerr[pass] = check_max(maxerr[pass], fabs(y[j] - ref[k][j]));
                }
            }
        }
        eng->free(s);
    }
    printf("dop853 rtol 1e-10, 100 outputs over 40 s: max error interpolated %.2e, exact %.2e\n",
           maxerr[0], maxerr[1]);
    /* against the 1e-13 run: dop853's global error on this regular orbit, ~C rtol with C of order 1 over 40 s
     * (5.4e-12 measured); 1e-9 = 10 rtol */
    check_le(maxerr[1], 1e-9, "dop853 exact outputs at rtol 1e-10 are accurate to 1e-9");
    check_true(maxerr[0] > 10 * maxerr[1],
               "dop853 interpolated outputs are limited by the interpolant (%.1e vs %.1e exact)",
               maxerr[0], maxerr[1]);
    check_true(cl_method_exact_default(dop, 0) && dop->dense_degree < dop->q - 1,
               "so outputs are exact by default for dop853: its interpolant (degree %d) is below q - 1 = %d",
               dop->dense_degree, dop->q - 1);
}

/* The time where the exact solution of the Fig 2.1 problem crosses y = c in [lo, hi]: bisection
 * on ln y(x) - ln c = (x^3 - 3x + 2)/3 - ln c, independent of every engine. */
static double ivp_crossing(double lo, double hi, double c)
{
    double glo = (lo * lo * lo - 3 * lo + 2) / 3 - log(c);
    for (int i = 0; i < 200 && hi - lo > 1e-15; i++) {
        double mid = 0.5 * (lo + hi), g = (mid * mid * mid - 3 * mid + 2) / 3 - log(c);
        if ((g > 0) == (glo > 0)) {
            lo = mid, glo = g;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

/* Every method does what cl_method_can says, no more: its engine refuses fixed steps, adaptive
 * steps or crossings it cannot do, and where it accepts them, fixed steps are exactly dt and the
 * one crossing of y = 2.385 is found, in the right direction, on the surface, at the exact
 * solution's crossing time. On [1.25, 3] y rises through it (x_c ~ 1.83), on [-0.875, 0.875]
 * it falls (x_c ~ -0.21); s' = y (x^2 - 1) has no zero there, so there is nothing to graze.
 * Bounds on the time: fixed steps dt = 1/512 (the grid points are binary, so 896 steps exactly):
 * Euler, the lowest order, has a global error <= (h M / 2L)(exp(L dx) - 1) (M = max |y''| <= 22,
 * L = max |f_y| <= 2.4 up to x_c on the rising leg): <= 0.03 in y, so <= 5e-3 in x where y' ~ 5.6
 * (falling leg: <= 3e-3): bound 1e-2. Adaptive at rtol = atol = 1e-8: the global error is a
 * modest multiple of the tolerance (amplification exp(L dx) <= 4 here), so the time is good to
 * ~1e-8: bound 1e-6. The Henon step puts the point on the surface to round-off: 1e-12. */
static void test_capabilities(void)
{
    const struct cl_system *sys = cl_registry_system("thesis_ivp");
    const double c = 2.385, dt = 1.0 / 512;
    const struct {
        double x0, x1;
        int dir;
    } legs[2] = {{1.25, 3.0, +1}, {-0.875, 0.875, -1}};
    struct cl_surface S = {.direction = 0};
    char why[160] = "";
    check_true(cl_surface_parse(sys, "y = 2.385", &S, why, sizeof why) == 0, "surface y = 2.385 (%s)", why);
    for (int i = 0; cl_methods[i].name; i++) {
        const struct cl_method *me = &cl_methods[i];
        const struct cl_engine *eng = me->engine;
        if (cl_method_can(me, CL_CAP_SYMPLECTIC)) {
            continue; /* the thesis IVP is not separable: test_sprk */
        }
        for (int mode = 0; mode < 4; mode++) {
            int fixed = mode & 1, surf = mode >> 1;
            int can = cl_method_can(me, fixed ? CL_CAP_FIXED_STEP : CL_CAP_ADAPTIVE) &&
                      (!surf || cl_method_can(me, CL_CAP_CROSSINGS));
            const char *what = fixed ? (surf ? "fixed steps, crossings" : "fixed steps")
                                     : (surf ? "adaptive, crossings" : "adaptive");
            for (int l = 0; l < 2; l++) {
                struct cl_model md = {0};
                md.sys = sys;
                md.neq = 1;
                struct cl_integrator_opts o = {.rtol = 1e-8, .atol = 1e-8, .dt = fixed ? dt : 0,
                    .max_steps = 10000000, .exact_outputs = 1, .nsurf = surf, .surf = surf ? &S : NULL};
                struct cl_error e = {CL_OK, ""};
                double y0, y = 0, t = 0, tc = NAN, res = NAN;
                sys->exact(legs[l].x0, &y0, md.p, sys->ctx);
                void *st = eng->create(&md, me, &o, legs[l].x0, &y0, &e);
                if (!can) {
                    check_true(st == NULL, "%s cannot do %s: refused (%s)", me->name, what, e.msg);
                    if (st) {
                        eng->free(st);
                    }
                    break;
                }
                if (!check_true(st != NULL, "%s can do %s: accepted (%s)", me->name, what, e.msg)) {
                    break;
                }
                struct cl_crossing cr;
                int n = 0, dir = 0;
                enum cl_status rc;
                while ((rc = eng->advance(st, legs[l].x1, &t, &y, &e)) == CL_OK && eng->crossing(st, &cr)) {
                    n++;
                    tc = cr.t, dir = cr.direction, res = cr.residual;
                }
                struct cl_stats stats;
                eng->stats(st, &stats);
                eng->free(st);
                check_true(rc == CL_OK && t == legs[l].x1, "%s, %s, x in [%g, %g]: reaches the end (%s)", me->name,
                           what, legs[l].x0, legs[l].x1, e.msg);
                /* BDF is the one method defined with a Newton iteration (its doc), which needs J */
                int newton = strstr(me->doc, "Newton") != NULL;
                check_true(cl_method_can(me, CL_CAP_JACOBIAN) == newton && (stats.jac_evals > 0) == newton,
                           "%s, %s: %ld Jacobian evaluations (Newton iteration: %s)", me->name, what, stats.jac_evals,
                           newton ? "yes" : "no");
                check_true((stats.root_evals > 0) == (surf && cl_method_can(me, CL_CAP_ROOT_FINDING)),
                           "%s, %s: %ld root-function evaluations by a root finder", me->name, what, stats.root_evals);
                if (fixed) {
                    check_true(stats.steps == 896, "%s, %s: %ld steps of dt = 1/512 over 1.75 (want 896)", me->name,
                               what, stats.steps);
                }
                if (surf) {
                    double xc = ivp_crossing(legs[l].x0, legs[l].x1, c);
                    check_true(n == 1 && dir == legs[l].dir, "%s, %s: %d crossing(s) of y = 2.385, direction %+d (want 1, %+d)",
                               me->name, what, n, dir, legs[l].dir);
                    /* fixed dt = 1/512: Euler's global error, ~dt t |y''| / 2 = 4e-4 measured, under 1e-2; adaptive
                     * at rtol 1e-8: the time error is the state error over |y'|, 2e-7 at the worst measured
                     * (ARK437), under 1e-6. On the surface: the Henon step's rounding, far under 1e-12. */
                    check_abs(tc, xc, fixed ? 1e-2 : 1e-6, "%s, %s: crossing time", me->name, what);
                    check_le(res, 1e-12, "%s, %s: crossing on the surface", me->name, what);
                }
            }
        }
    }
}

/* A pair of crossings inside one step: y = exp((x - 1)^2 (x + 2)/3) has its minimum 1 at x = 1,
 * so y = 1.000625 is crossed down and up again at x ~ 1 -+ 0.025, both inside the fixed step
 * [1 - 1/32, 1 + 1/32] (grid from 0.90625, dt = 1/16). s' = y (x^2 - 1) changes sign at x = 1:
 * a root finder that splits the step there (CL_CAP_ROOT_FINDING) finds both, a step-end sign
 * test finds neither and flags the step (stats.suspect). Methods of order >= 4: their global
 * error at x = 1 (~h^5 per step, h^4 = 1.5e-5 times a small constant) is well below the dip
 * 6.25e-4. Time bound: a state error <= 1e-6 over |y'| = 0.05 near the crossings: 2e-5 -> 1e-4. */
static void test_crossing_pairs(void)
{
    const struct cl_system *sys = cl_registry_system("thesis_ivp");
    const double eps = 6.25e-4, x0 = 0.90625, x1 = x0 + 0.25;
    struct cl_surface S = {.direction = 0};
    char why[160] = "";
    check_true(cl_surface_parse(sys, "y = 1.000625", &S, why, sizeof why) == 0, "surface y = 1.000625 (%s)", why);
    const double want[2] = {ivp_crossing(0.95, 1.0, 1 + eps), ivp_crossing(1.0, 1.05, 1 + eps)};
    for (int i = 0; cl_methods[i].name; i++) {
        const struct cl_method *me = &cl_methods[i];
        if (!cl_method_can(me, CL_CAP_FIXED_STEP) || !cl_method_can(me, CL_CAP_CROSSINGS) || me->q < 4 ||
            cl_method_can(me, CL_CAP_SYMPLECTIC)) {
            continue; /* SPRK: the thesis IVP is not separable (test_sprk) */
        }
        const struct cl_engine *eng = me->engine;
        struct cl_model md = {0};
        md.sys = sys;
        md.neq = 1;
        struct cl_integrator_opts o = {.rtol = 1e-8, .atol = 1e-8, .dt = 1.0 / 16, .max_steps = 100000,
            .exact_outputs = 1, .nsurf = 1, .surf = &S};
        struct cl_error e = {CL_OK, ""};
        double y0, y = 0, t = 0, tc[2] = {NAN, NAN};
        int dir[2] = {0, 0}, n = 0;
        sys->exact(x0, &y0, md.p, sys->ctx);
        void *st = eng->create(&md, me, &o, x0, &y0, &e);
        if (!check_true(st != NULL, "%s: created (%s)", me->name, e.msg)) {
            continue;
        }
        struct cl_crossing cr;
        while (eng->advance(st, x1, &t, &y, &e) == CL_OK && eng->crossing(st, &cr)) {
            if (n < 2) {
                tc[n] = cr.t, dir[n] = cr.direction;
            }
            n++;
        }
        struct cl_stats stats;
        eng->stats(st, &stats);
        eng->free(st);
        if (cl_method_can(me, CL_CAP_ROOT_FINDING)) {
            check_true(n == 2 && dir[0] == -1 && dir[1] == 1,
                       "%s: a root finder finds both crossings of a pair inside one step (%d found)", me->name, n);
            check_abs(tc[0], want[0], 1e-4, "%s: the first (down)", me->name);
            check_abs(tc[1], want[1], 1e-4, "%s: the second (up)", me->name);
        } else {
            check_true(n == 0 && stats.suspect >= 1,
                       "%s: a step-end sign test misses the pair (%d found) and flags the step (%ld suspect)",
                       me->name, n, stats.suspect);
        }
    }
}

/* One adaptive run of meth with step controller c (k: Soderlind parameters) on the Fig 2.1 problem
 * at rtol = atol = tol: the relative error at x = 3, and the steps and RHS evaluations. */
static double controller_run(const struct cl_method *meth, int c, const double *k, double tol, long *steps,
                             long *rhs, double *y1)
{
    struct cl_model m = {0};
    m.sys = cl_registry_system("thesis_ivp");
    m.neq = 1;
    double x0 = 1.0, x1 = 3.0, y0 = 1.0, y = 0, t = 0, exact;
    struct cl_integrator_opts o = {.rtol = tol, .atol = tol, .max_steps = 100000000, .exact_outputs = 1,
        .controller = c};
    memcpy(o.soderlind, k, sizeof o.soderlind);
    struct cl_error e = {CL_OK, ""};
    const struct cl_engine *eng = meth->engine;
    void *s = eng->create(&m, meth, &o, x0, &y0, &e);
    if (!s) {
        printf("  %s %s: %s\n", meth->name, cl_controllers[c].name, e.msg);
        return NAN;
    }
    for (int i = 1; i <= 20 && eng->advance(s, x0 + (x1 - x0) * i / 20.0, &t, &y, &e) == CL_OK; i++) {
    }
    struct cl_stats st;
    eng->stats(s, &st);
    eng->free(s);
    *steps = st.steps;
    *rhs = st.rhs_evals;
    *y1 = y;
    m.sys->exact(x1, &exact, m.p, m.sys->ctx);
    return t == x1 ? fabs(y - exact) / fabs(exact) : NAN;
}

/* integrator.controller: every controller reaches its tolerance (within 100x) with each of the
 * default ERK methods; each named one is the SUNDIALS controller of that name: PID, PI, I,
 * ExpGus and ImpGus are Soderlind controllers with fixed parameters (SUNDIALS' guide,
 * SUNAdaptController_Soderlind), so a run with soderlind and those parameters must take the same
 * steps to the same bit; ImExGus is its own kind and differs from all of them. */
static void test_controllers(void)
{
    static const double zero[5] = {0}, sod[5] = {1.25, 0.5, -0.75, 0.25, 0.75};
    static const struct {
        const char *name;
        double k[5];
    } same[] = {{"pid", {0.58, -0.21, 0.1, 0, 0}}, {"pi", {0.8, -0.31, 0, 0, 0}}, {"i", {1, 0, 0, 0, 0}},
                {"expgus", {0.367 + 0.268, -0.268, 0, 0, 0}}, {"impgus", {0.98 + 0.95, -0.95, 0, 1, 0}}};
    const char *meths[] = {"vern98", "pd87", "dop853"};
    for (int im = 0; im < 3; im++) {
        const struct cl_method *me = cl_registry_method(meths[im]);
        for (int c = 0; cl_controllers[c].name; c++) {
            for (double tol = 1e-6; tol >= 1e-10; tol *= 1e-2) {
                long steps, rhs;
                double y1, err = controller_run(me, c, sod, tol, &steps, &rhs, &y1);
                check_true(err <= 100 * tol, "%s, controller %s, tol %.0e: error %.2e <= 100 tol (%ld steps)",
                           me->name, cl_controllers[c].name, tol, err, steps);
            }
        }
        long s_im = 0, r_im = 0;
        double y_im = 0;
        controller_run(me, cl_controller_find("imexgus"), zero, 1e-10, &s_im, &r_im, &y_im);
        for (size_t j = 0; j < sizeof same / sizeof same[0]; j++) {
            long s1, r1, s2, r2;
            double y1, y2;
            int c = cl_controller_find(same[j].name);
            check_true(c > 0, "controller %s is known", same[j].name);
            controller_run(me, c, zero, 1e-10, &s1, &r1, &y1);
            controller_run(me, CL_CTRL_SODERLIND, same[j].k, 1e-10, &s2, &r2, &y2);
            check_true(s1 == s2 && r1 == r2 && y1 == y2,
                       "%s: %s = soderlind(%g, %g, %g, %g, %g): %ld/%ld steps, %ld/%ld RHS, y %.17g/%.17g", me->name,
                       same[j].name, same[j].k[0], same[j].k[1], same[j].k[2], same[j].k[3], same[j].k[4], s1, s2, r1,
                       r2, y1, y2);
            check_true(s1 != s_im || y1 != y_im, "%s: imexgus differs from %s", me->name, same[j].name);
        }
    }
    check_true(cl_controller_find("nonsense") == -1, "an unknown controller is -1");
}

/* Names: each of a row's names (name, alias, former name) finds that row, no name belongs to two rows,
 * and the renamed methods answer to their former names (scenes that name them run the same method). */
static void test_names(void)
{
    int clash = 0, lost = 0;
    for (const struct cl_method *m = cl_methods; m->name; m++) {
        const char *names[3] = {m->name, m->alias, m->former};
        for (int k = 0; k < 3; k++) {
            lost += names[k] && cl_registry_method(names[k]) != m;
            for (const struct cl_method *o = cl_methods; names[k] && o->name; o++) {
                clash += o != m && (strcmp(o->name, names[k]) == 0 || (o->alias && strcmp(o->alias, names[k]) == 0) ||
                                    (o->former && strcmp(o->former, names[k]) == 0));
            }
        }
    }
    check_true(lost == 0 && clash == 0, "every name finds its own method (%d lost, %d shared)", lost, clash);
    /* the capabilities that were engine comparisons: ERKStep's rows, all of them, and no other */
    int wrong = 0;
    for (const struct cl_method *m = cl_methods; m->name; m++) {
        int erk = m->engine == &cl_engine_arkode_erk;
        int bad = cl_method_can(m, CL_CAP_CONTROLLER) != erk || cl_method_can(m, CL_CAP_STABILITY_LIMIT) != erk ||
                  cl_method_can(m, CL_CAP_ERK_TABLE) != erk;
        if (bad) {
            printf("  %s: controller %d, stability limit %d, ERK table %d on engine %s\n", m->name,
                   cl_method_can(m, CL_CAP_CONTROLLER), cl_method_can(m, CL_CAP_STABILITY_LIMIT),
                   cl_method_can(m, CL_CAP_ERK_TABLE), cl_method_engine_name(m));
        }
        wrong += bad;
    }
    check_true(wrong == 0, "controllers, the stability limit and relaxation's tables are ERKStep's rows (%d wrong)", wrong);
    static const struct {
        const char *former, *name, *alias;
    } renamed[] = {
        {"verner98", "ARKODE_VERNER_16_8_9", "arkode_verner98"},
        {"heun_euler", "ARKODE_HEUN_EULER_2_1_2", "arkode_heun_euler"},
        {"forward_euler", "ARKODE_FORWARD_EULER_1_1", "arkode_euler"},
        {"rk8pd", "gsl_rk8pd", NULL},
    };
    for (size_t i = 0; i < sizeof renamed / sizeof renamed[0]; i++) {
        const struct cl_method *m = cl_registry_method(renamed[i].former);
        check_true(m && strcmp(m->name, renamed[i].name) == 0 && m->former && strcmp(m->former, renamed[i].former) == 0 &&
                       (renamed[i].alias ? m->alias && strcmp(m->alias, renamed[i].alias) == 0 : !m->alias),
                   "%s is the former name of %s (alias %s): found %s", renamed[i].former, renamed[i].name,
                   renamed[i].alias ? renamed[i].alias : "none", m ? m->name : "nothing");
    }
    /* chaoslab's own tables keep their plain names; the same methods from other tables or engines differ */
    check_true(cl_registry_method("vern98") != cl_registry_method("verner98") &&
                   cl_registry_method("pd87") != cl_registry_method("rk8pd") &&
                   cl_registry_method("heun") != cl_registry_method("heun_euler") &&
                   cl_registry_method("euler") != cl_registry_method("forward_euler") &&
                   cl_registry_method("vern98")->tab && cl_registry_method("pd87")->tab,
               "vern98, pd87, heun, euler are chaoslab's tables, apart from ARKODE's and GSL's");
}

int main(void)
{
    test_names();
    test_order_conditions();
    test_orders();
    test_output_modes();
    test_capabilities();
    test_crossing_pairs();
    test_controllers();
    return check_summary();
}
