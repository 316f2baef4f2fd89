/* test_system.c - the spring_pendulum right-hand side equals the Euler-Lagrange equations
 * computed independently (Cartesian positions -> V by hand, dV/dq by central differences) at
 * random states and parameter sets, with every combination of effects on and off; and the
 * analytic Jacobian equals central differences of the right-hand side. For every built-in
 * system: the kinematic rows, the Jacobian against central differences, and dE/dt = the power
 * of the enabled effects. The simple pendulum: f and E from the bob's Cartesian position, and
 * its small-amplitude period with the phi0^2 / 16 correction. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "model_default.h"

#include <stdlib.h>
#include <string.h>

enum { K, M1, M2, R1, R2, L0, MM };

static double urand(double a, double b)
{
    return a + (b - a) * ((double)rand() / RAND_MAX);
}

/* V from Cartesian positions (thesis §1.4), including gravity along (sin a, -cos a). */
static double potential(const double *y, const double *p, int grav, double g, double a)
{
    double x1 = -p[R1] * sin(y[0]), y1 = p[R1] * cos(y[0]);
    double x2 = -p[R2] * sin(y[2]), y2 = p[MM] + p[R2] * cos(y[2]);
    double l = hypot(x2 - x1, y2 - y1);
    double V = 0.5 * p[K] * (l - p[L0]) * (l - p[L0]);
    if (grav) {
        double ax = g * sin(a), ay = -g * cos(a);
        V -= p[M1] * (ax * x1 + ay * y1) + p[M2] * (ax * x2 + ay * y2);
    }
    return V;
}

static void test_rhs(void)
{
    const struct cl_system *sys = cl_registry_system("spring_pendulum");
    double worst[8] = {0};
    for (int combo = 0; combo < 8; combo++) {
        for (int trial = 0; trial < 200; trial++) {
            struct cl_model m = {0};
            m.sys = sys;
            m.neq = 4;
            m.p[K] = urand(1, 50);
            m.p[M1] = urand(0.3, 5);
            m.p[M2] = urand(0.3, 5);
            m.p[R1] = urand(0.3, 2);
            m.p[R2] = urand(0.3, 2);
            m.p[L0] = urand(0, 3);
            m.p[MM] = m.p[R1] + m.p[R2] + urand(0.5, 3); /* masses cannot meet */
            double g = urand(1, 12), a = urand(-M_PI, M_PI), c1 = urand(0, 1), c2 = urand(0, 1);
            double A = urand(-3, 3), w = urand(0.1, 5), t = urand(0, 100);
            for (int e = 0; e < 3; e++) {
                if (combo & (1 << e)) {
                    m.active[m.n_active] = &sys->effects[e];
                    double *q = m.q[m.n_active++];
                    if (e == 0) {
                        q[0] = g, q[1] = a;
                    } else if (e == 1) {
                        q[0] = c1, q[1] = c2;
                    } else {
                        q[0] = A, q[1] = w;
                    }
                }
            }
            double y[4] = {urand(-M_PI, M_PI), urand(-3, 3), urand(-M_PI, M_PI), urand(-3, 3)};
            double f[4];
            if (cl_model_rhs(t, y, f, &m) != 0) { /* M > r1 + r2: the masses cannot meet */
                worst[combo] = NAN;
            }
            /* Euler-Lagrange: m_i r_i^2 q_i'' = -dV/dq_i + Q_i (T is diagonal and constant). */
            double want[4], h = 1e-5;
            for (int i = 0; i < 2; i++) {
                int qi = 2 * i;
                double yp[4], ym[4];
                memcpy(yp, y, sizeof yp);
                memcpy(ym, y, sizeof ym);
                yp[qi] += h;
                ym[qi] -= h;
                double dV = (potential(yp, m.p, combo & 1, g, a) - potential(ym, m.p, combo & 1, g, a)) / (2 * h);
                double Q = 0;
                if (combo & 2) {
                    Q -= (i == 0 ? c1 : c2) * y[qi + 1];
                }
                if ((combo & 4) && i == 0) {
                    Q += A * cos(w * t);
                }
                double inertia = i == 0 ? m.p[M1] * m.p[R1] * m.p[R1] : m.p[M2] * m.p[R2] * m.p[R2];
                want[qi] = y[qi + 1];
                want[qi + 1] = (-dV + Q) / inertia;
            }
            double scale = fabs(want[1]) + fabs(want[3]) + 1e-3;
            for (int i = 0; i < 4; i++) {
                worst[combo] = check_max(worst[combo], fabs(f[i] - want[i]) / scale);
            }
        }
        /* dV/dq by central differences, h = 1e-5: h^2 |V'''| + eps |V| / h ~ 1e-10 .. 1e-11 relative to the scale
         * (1.6e-9 at the worst measured); 1e-6 */
        check_le(worst[combo], 1e-6, "rhs = Euler-Lagrange, 200 random states (gravity %s, damping %s, drive %s)",
                 combo & 1 ? "on" : "off", combo & 2 ? "on" : "off", combo & 4 ? "on" : "off");
    }
}

/* A spring-pendulum model with random parameters (p: a copy of them; M > r1 + r2, so the masses
 * cannot meet) and no effects. */
static void random_model(struct cl_model *m, const struct cl_system *sys, double *p)
{
    memset(m, 0, sizeof *m);
    m->sys = sys;
    m->neq = 4;
    double q[7] = {urand(1, 50), urand(0.3, 5), urand(0.3, 5), urand(0.3, 2), urand(0.3, 2), urand(0, 3), 0};
    q[MM] = q[R1] + q[R2] + urand(0.5, 3);
    memcpy(p, q, sizeof q);
    memcpy(m->p, q, sizeof q);
}

static void test_jacobian(void)
{
    const struct cl_system *sys = cl_registry_system("spring_pendulum");
    for (int combo = 0; combo < 8; combo++) {
        double worst = 0;
        for (int trial = 0; trial < 200; trial++) {
            struct cl_model m;
            double p[7];
            random_model(&m, sys, p);
            for (int e = 0; e < 3; e++) {
                if (combo & (1 << e)) {
                    m.active[m.n_active] = &sys->effects[e];
                    m.q[m.n_active][0] = urand(0.1, 5);
                    m.q[m.n_active][1] = urand(-2, 2);
                    m.n_active++;
                }
            }
            double y[4] = {urand(-M_PI, M_PI), urand(-3, 3), urand(-M_PI, M_PI), urand(-3, 3)};
            double J[16], t = urand(0, 10), jmax = 0;
            if (cl_model_jac(t, y, J, &m) != 0) {
                worst = NAN;
            }
            for (int i = 0; i < 16; i++) {
                jmax = check_max(jmax, fabs(J[i]));
            }
            for (int j = 0; j < 4; j++) {
                double yp[4], ym[4], fp[4], fm[4], h = 1e-6 * (1 + fabs(y[j]));
                memcpy(yp, y, sizeof yp);
                memcpy(ym, y, sizeof ym);
                yp[j] += h;
                ym[j] -= h;
                if (cl_model_rhs(t, yp, fp, &m) != 0 || cl_model_rhs(t, ym, fm, &m) != 0) {
                    worst = NAN;
                }
                for (int i = 0; i < 4; i++) {
                    double fd = (fp[i] - fm[i]) / (2 * h);
                    worst = check_max(worst, fabs(J[i * 4 + j] - fd) / jmax);
                }
            }
        }
        /* h = 1e-6 (1 + |y_j|): h^2 |f'''| + eps |f| / h ~ 2e-10 relative to max |J| (1.2e-9 at the worst measured) */
        check_le(worst, 1e-7, "analytic Jacobian = central differences, 200 random states (effects mask %d)", combo);
    }
}

/* Effects that are off cost nothing: the model's effect list is empty and f equals the bare
 * system's f bit for bit. */
static void test_effects_off(void)
{
    struct cl_model m;
    model_default(&m);
    const struct cl_system *sys = m.sys;
    double y[4] = {2.385, -0.7, 3.0, 0.4}, f[4], g[4];
    int rc = cl_model_rhs(1.25, y, f, &m) | sys->rhs(1.25, y, g, m.p, sys->ctx);
    check_true(rc == 0 && m.n_active == 0 && memcmp(f, g, sizeof f) == 0, "no effect enabled: model rhs == system rhs bit for bit");
}

/* The kinematic rows a system declares (rate_of: dy_i/dt = y_j) hold exactly, for every system,
 * with every effect combination, at random states: section roots rely on them instead of f. */
static void test_rate_of(void)
{
    for (int k = 0; cl_system_factories[k]; k++) {
        const struct cl_system *sys = cl_system_factories[k]->builtin;
        if (!sys || !sys->rate_of) {
            continue;
        }
        int ne = 0, bad = 0, rows = 0;
        while (sys->effects && sys->effects[ne].name) {
            ne++;
        }
        for (int combo = 0; combo < (1 << ne); combo++) {
            for (int trial = 0; trial < 100; trial++) {
                struct cl_model m = {0};
                m.sys = sys;
                m.neq = sys->dim;
                for (int i = 0; sys->params[i].name; i++) {
                    m.p[i] = sys->params[i].def * urand(0.8, 1.2);
                }
                for (int e = 0; e < ne; e++) {
                    if (combo & (1 << e)) {
                        m.active[m.n_active] = &sys->effects[e];
                        for (int q = 0; q < CL_MAX_EFFECT_PARAMS; q++) {
                            m.q[m.n_active][q] = urand(0.1, 2);
                        }
                        m.n_active++;
                    }
                }
                double y[CL_MAX_DIM], f[CL_MAX_NEQ];
                for (int i = 0; i < sys->dim; i++) {
                    y[i] = sys->initial[i] + urand(-1, 1);
                }
                if (cl_model_rhs(urand(0, 10), y, f, &m) != 0) {
                    continue;
                }
                for (int i = 0; i < sys->dim; i++) {
                    if (sys->rate_of[i] >= 0) {
                        rows++;
                        bad += f[i] != y[sys->rate_of[i]];
                    }
                }
            }
        }
        check_true(bad == 0 && rows > 0, "%s: kinematic rows dy_i/dt = y_j exact, %d rows checked over %d effect "
                   "combinations (%d differ)", sys->name, rows, 1 << ne, bad);
    }
}

/* A system made at run time: a factory reads its equation's constant from the scene's entries
 * into a ctx, and every system callback sees that ctx through the model (an effect's callbacks
 * see the effect's own). */
struct osc_ctx {
    double w2;   /* omega^2 [1/s^2], from the entry oscillator.omega */
    int magic;
};
static const char *const osc_names[] = {"x", "v"};
static const char *const osc_units[] = {"m", "m/s"};
static const double osc_initial[] = {1.0, 0.0};
static const struct cl_param osc_params[] = {{"m", 1.0, "kg", CL_POSITIVE, "mass"}, {NULL, 0, NULL, CL_ANY, NULL}};
static const struct cl_param osc_push_params[] = {{"push", 0.5, "N", CL_ANY, "constant force"},
                                                  {NULL, 0, NULL, CL_ANY, NULL}};
static int osc_rhs(double t, const double *y, double *dydt, const double *p, const void *ctx)
{
    (void)t;
    (void)p;
    const struct osc_ctx *c = ctx;
    if (!c || c->magic != 2385) {
        return 1;
    }
    dydt[0] = y[1];
    dydt[1] = -c->w2 * y[0];
    return 0;
}
static double osc_energy(const double *y, const double *p, const void *ctx)
{
    const struct osc_ctx *c = ctx;
    return 0.5 * p[0] * (y[1] * y[1] + c->w2 * y[0] * y[0]);
}
static void osc_jac(double t, const double *y, double *J, const double *p, const void *ctx)
{
    (void)t;
    (void)y;
    (void)p;
    const struct osc_ctx *c = ctx;
    J[0] = 0, J[1] = 1, J[2] = -c->w2, J[3] = 0;
}
/* The effect's own ctx (struct cl_effect.ctx), not the system's. */
static const struct osc_ctx push_ctx = {0.0, 4711};
static void push_rhs(double t, const double *y, double *dydt, const double *p, const double *q, const void *ctx)
{
    (void)t;
    (void)y;
    const struct osc_ctx *c = ctx;
    dydt[1] += c->magic == 4711 ? q[0] / p[0] : NAN;
}
static double push_power(double t, const double *y, const double *p, const double *q, const void *ctx)
{
    (void)t;
    (void)p;
    const struct osc_ctx *c = ctx;
    return c->magic == 4711 ? q[0] * y[1] : NAN;
}
static const struct cl_effect osc_effects[] = {
    {"push", "constant force", osc_push_params, push_rhs, NULL, push_power, NULL, NULL, 1, NULL, &push_ctx},
    {NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL},
};

static struct cl_system *osc_create(const struct cl_system_factory *f, struct cl_scene_entry *ent, int n,
                                    const char *path, struct cl_error *e)
{
    struct osc_ctx *c = malloc(sizeof *c);
    struct cl_system *s = malloc(sizeof *s);
    if (!c || !s) {
        free(c);
        free(s);
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return NULL;
    }
    c->w2 = -1;
    c->magic = 2385;
    for (int i = 0; i < n; i++) {
        char why[256];
        double w;
        if (strcmp(ent[i].key, "oscillator.omega") == 0) {
            if (cl_expr_eval(ent[i].value, &w, why, sizeof why) != 0) {
                cl_error_set(e, CL_ERR_SCENE, "%s:%d: oscillator.omega: %s", path, ent[i].line, why);
                free(c);
                free(s);
                return NULL;
            }
            c->w2 = w * w;
            ent[i].used = 1;
        }
    }
    *s = (struct cl_system){.name = f->name, .doc = f->doc, .dim = 2, .state_names = osc_names,
                            .state_units = osc_units, .initial = osc_initial, .params = osc_params,
                            .effects = osc_effects, .time_name = "t", .rhs = osc_rhs, .energy = osc_energy,
                            .jac = osc_jac, .ctx = c};
    return s;
}
static void osc_destroy(struct cl_system *s)
{
    if (s) {
        free((void *)s->ctx);
        free(s);
    }
}

static int count_keys(const struct cl_syskey *k, void *user)
{
    char *names = user;
    strcat(names, k->name);
    strcat(names, " ");
    return 0;
}

static void test_runtime_system(void)
{
    const struct cl_system_factory f = {"oscillator", "harmonic oscillator with omega from the scene", NULL,
                                        osc_create, osc_destroy};
    struct cl_scene_entry ent[2] = {{"time.end", "1", 3, 0}, {"oscillator.omega", "2*1.5", 7, 0}};
    struct cl_error e = {0};
    struct cl_system *sys = f.create(&f, ent, 2, "osc.ini", &e);
    check_true(sys && ent[1].used && !ent[0].used, "a factory makes an instance from the scene's entries and marks "
               "the entries it read");
    if (!sys) {
        return;
    }
    struct cl_model m = {0};
    m.sys = sys;
    m.p[0] = 2.0;
    m.neq = 2;
    double y[2] = {0.7, -0.3}, f1[2], J[4], y3[3] = {0.7, -0.3, 0}, f3[3];
    int rc = cl_model_rhs(0.0, y, f1, &m);
    check_true(rc == 0 && f1[0] == -0.3 && f1[1] == -9.0 * 0.7, "rhs sees the instance's ctx (omega^2 = 9)");
    check_true(cl_model_jac(0.0, y, J, &m) == 0 && J[2] == -9.0, "jac sees the ctx");
    check_true(cl_model_energy(&m, y) == 0.5 * 2.0 * (y[1] * y[1] + 9.0 * y[0] * y[0]), "energy sees the ctx");
    m.active[0] = &sys->effects[0];
    m.q[0][0] = 0.5;
    m.n_active = 1;
    m.with_work = 1;
    m.neq = 3;
    rc = cl_model_rhs(0.0, y3, f3, &m);
    check_true(rc == 0 && f3[1] == -9.0 * 0.7 + 0.25 && f3[2] == 0.5 * -0.3,
               "effect rhs and power see the effect's own ctx");
    char names[512] = "";
    cl_system_keys(sys, count_keys, names);
    check_true(strcmp(names, "parameters.m initial.x initial.v effects.push effects.push ") == 0,
               "cl_system_keys walks the instance's keys: %s", names);
    struct cl_scene_entry badent[1] = {{"oscillator.omega", "2*", 9, 0}};
    check_true(!f.create(&f, badent, 1, "osc.ini", &e) && strstr(e.msg, "osc.ini:9: oscillator.omega: ") == e.msg,
               "a factory's error names file:line: key (%s)", e.msg);
    f.destroy(sys);
}

/* A scene owns the instance its factory made; sweep members share it. */
static void test_scene_instance(void)
{
    static const char text[] = "[time]\nend = 1\n[initial]\ngamma = [1, 2.385]\n";
    struct cl_scene *sc = calloc(2, sizeof *sc);
    struct cl_error e = {0};
    if (!sc || cl_scene_load_text(&sc[0], "inst.ini", text, sizeof text - 1, NULL, 0, &e) != CL_OK) {
        check_true(0, "scene loads: %s", e.msg);
        free(sc);
        return;
    }
    const struct cl_system *tmpl = cl_registry_system("spring_pendulum");
    check_true(sc[0].sys && sc[0].sys != tmpl && sc[0].sys->rhs == tmpl->rhs && sc[0].sys_factory &&
                   strcmp(sc[0].sys_factory->name, "spring_pendulum") == 0,
               "the scene's system is an instance made by the spring_pendulum factory");
    check_true(cl_scene_member(&sc[0], 1, &sc[1], &e) == CL_OK && sc[1].sys == sc[0].sys && sc[1].initial[0] == 2.385,
               "a sweep member shares the scene's instance");
    cl_scene_free(&sc[0]);
    check_true(sc[0].sys == NULL && sc[0].text == NULL, "cl_scene_free destroys the instance");
    free(sc);
}

/* The energy the model reports is T + V with V from the Cartesian positions (potential() above,
 * written independently of the system's formulas), every term included: constants too, since
 * energy_rel_error divides by E0. Round-off: a few ulps of the largest term. */
static void test_energy_formula(void)
{
    const struct cl_system *sys = cl_registry_system("spring_pendulum");
    for (int grav = 0; grav < 2; grav++) {
        double worst = 0;
        for (int trial = 0; trial < 200; trial++) {
            struct cl_model m;
            double p[7];
            random_model(&m, sys, p);
            double g = urand(1, 12), a = urand(-M_PI, M_PI);
            if (grav) {
                m.active[0] = &sys->effects[0]; /* gravity */
                m.q[0][0] = g;
                m.q[0][1] = a;
                m.n_active = 1;
            }
            double y[4] = {urand(-M_PI, M_PI), urand(-3, 3), urand(-M_PI, M_PI), urand(-3, 3)};
            double T = 0.5 * p[M1] * p[R1] * p[R1] * y[1] * y[1] + 0.5 * p[M2] * p[R2] * p[R2] * y[3] * y[3];
            double V = potential(y, p, grav, g, a);
            double scale = fabs(T) + fabs(V) + (grav ? g * (p[M1] * p[R1] + p[M2] * (p[R2] + p[MM])) : 0);
            worst = check_max(worst, fabs(cl_model_energy(&m, y) - (T + V)) / scale);
        }
        /* the same energy by another sum of the same terms: a few eps of the scale (2.7e-15 measured); 450 eps */
        check_le(worst, 1e-13, "energy = T + V from Cartesian positions, 200 random states (gravity %s)",
                 grav ? "on" : "off");
    }
}

/* A model of a built-in system with every parameter at its default times urand(0.9, 1.2) (for
 * the spring pendulum M >= 2.7 > r1 + r2: l >= 0.3, far from the singularity), the effects of
 * mask combo on with parameters urand(0.1, 2), and a random state initial + urand(-2, 2). */
static void random_instance(struct cl_model *m, const struct cl_system *sys, int combo, double *y)
{
    memset(m, 0, sizeof *m);
    m->sys = sys;
    m->neq = sys->dim;
    for (int i = 0; sys->params[i].name; i++) {
        m->p[i] = sys->params[i].def * urand(0.9, 1.2);
    }
    for (int e = 0; sys->effects && sys->effects[e].name; e++) {
        if (combo & (1 << e)) {
            m->active[m->n_active] = &sys->effects[e];
            for (int q = 0; q < CL_MAX_EFFECT_PARAMS; q++) {
                m->q[m->n_active][q] = urand(0.1, 2);
            }
            m->n_active++;
        }
    }
    for (int i = 0; i < sys->dim; i++) {
        y[i] = sys->initial[i] + urand(-2, 2);
    }
}

static int effect_count(const struct cl_system *sys)
{
    int ne = 0;
    while (sys->effects && sys->effects[ne].name) {
        ne++;
    }
    return ne;
}

/* Every built-in system's analytic Jacobian (system plus enabled effects) equals central
 * differences of its f, with every effect combination. With h = 1e-6 (1 + |y_j|) the difference
 * quotient is off by h^2 |f'''| / 6 (about 1e-12 here) plus the round-off eps |f| / h (about
 * 1e-9 |J|max for |f| up to ten times |J|max): the bound 1e-7 of the largest entry leaves a
 * factor 50, and a wrong sign or factor in any term is an O(1) error of its entry. */
static void test_jacobian_all(void)
{
    for (int k = 0; cl_system_factories[k]; k++) {
        const struct cl_system *sys = cl_system_factories[k]->builtin;
        if (!sys || !sys->jac) {
            continue;
        }
        int n = sys->dim, ne = effect_count(sys);
        for (int combo = 0; combo < (1 << ne); combo++) {
            double worst = 0;
            for (int trial = 0; trial < 200; trial++) {
                struct cl_model m;
                double y[CL_MAX_DIM] = {0}, J[CL_MAX_DIM * CL_MAX_DIM], t = urand(0, 10), jmax = 0;
                random_instance(&m, sys, combo, y);
                if (cl_model_jac(t, y, J, &m) != 0) {
                    worst = NAN;
                }
                for (int i = 0; i < n * n; i++) {
                    jmax = check_max(jmax, fabs(J[i]));
                }
                for (int j = 0; j < n; j++) {
                    double yp[CL_MAX_DIM], ym[CL_MAX_DIM], fp[CL_MAX_NEQ], fm[CL_MAX_NEQ];
                    double h = 1e-6 * (1 + fabs(y[j]));
                    memcpy(yp, y, sizeof yp);
                    memcpy(ym, y, sizeof ym);
                    yp[j] += h;
                    ym[j] -= h;
                    if (cl_model_rhs(t, yp, fp, &m) != 0 || cl_model_rhs(t, ym, fm, &m) != 0) {
                        worst = NAN;
                    }
                    for (int i = 0; i < n; i++) {
                        worst = check_max(worst, fabs(J[i * n + j] - (fp[i] - fm[i]) / (2 * h)) / jmax);
                    }
                }
            }
            check_le(worst, 1e-7, "%s: analytic Jacobian = central differences of f, 200 random states (effects "
                     "mask %d of %d)", sys->name, combo, (1 << ne) - 1);
        }
    }
}

/* Every built-in system with an energy: along f, dE/dt = grad E . f (grad E by central
 * differences of the model's energy, conservative effects included) equals the power of the
 * enabled non-conservative effects, dW/dt, which the model integrates with output.work = on;
 * both 0 without effects. Error of the difference quotient: eps |E| / h relative to
 * sum |dE/dy_i f_i| (h = 1e-6 (1 + |y_i|); measured up to 5e-8, E holding constants such as the
 * spring pendulum's gravity term); bound 1e-6, while a wrong term of E or of a power is O(1). */
static void test_energy_rate_all(void)
{
    for (int k = 0; cl_system_factories[k]; k++) {
        const struct cl_system *sys = cl_system_factories[k]->builtin;
        if (!sys || !sys->energy) {
            continue;
        }
        int n = sys->dim, ne = effect_count(sys);
        for (int combo = 0; combo < (1 << ne); combo++) {
            double worst = 0, pmax = 0;
            for (int trial = 0; trial < 200; trial++) {
                struct cl_model m;
                double y[CL_MAX_NEQ] = {0}, f[CL_MAX_NEQ], t = urand(0, 10);
                random_instance(&m, sys, combo, y);
                m.with_work = 1;
                m.neq = n + 1;
                if (cl_model_rhs(t, y, f, &m) != 0) {
                    worst = NAN;
                    continue;
                }
                double dE = 0, scale = fabs(f[n]);
                for (int i = 0; i < n; i++) {
                    double yp[CL_MAX_NEQ], ym[CL_MAX_NEQ], h = 1e-6 * (1 + fabs(y[i]));
                    memcpy(yp, y, sizeof yp);
                    memcpy(ym, y, sizeof ym);
                    yp[i] += h;
                    ym[i] -= h;
                    double term = (cl_model_energy(&m, yp) - cl_model_energy(&m, ym)) / (2 * h) * f[i];
                    dE += term;
                    scale += fabs(term);
                }
                worst = check_max(worst, fabs(dE - f[n]) / scale);
                pmax = check_max(pmax, fabs(f[n]));
            }
            check_le(worst, 1e-6, "%s: dE/dt along f = power of the enabled effects (max |P| %.3g W), 200 random "
                     "states (effects mask %d of %d)", sys->name, pmax, combo, (1 << ne) - 1);
        }
    }
}

/* Every built-in system with an energy, every combination of its effects: the analytic gradient
 * (system plus conservative effects, what relaxation uses) equals central differences of the
 * model's energy. Error of the quotient: h^2 |E'''| + eps |E| / h with h = 1e-5 (1 + |y_i|),
 * relative to max_i |dE/dy_i| + 1 (measured up to 2.5e-8); bound 1e-6, while a wrong term or sign
 * is O(1). */
static void test_energy_grad_all(void)
{
    for (int k = 0; cl_system_factories[k]; k++) {
        const struct cl_system *sys = cl_system_factories[k]->builtin;
        if (!sys || !sys->energy) {
            continue;
        }
        check_true(sys->grad != NULL, "%s: a system with an energy has its gradient", sys->name);
        int n = sys->dim, ne = effect_count(sys);
        for (int combo = 0; combo < (1 << ne); combo++) {
            double worst = 0;
            for (int trial = 0; trial < 200; trial++) {
                struct cl_model m;
                double y[CL_MAX_NEQ] = {0}, g[CL_MAX_DIM] = {0};
                random_instance(&m, sys, combo, y);
                if (cl_model_energy_grad(&m, y, g) != 0) {
                    worst = NAN;
                    continue;
                }
                double d[CL_MAX_DIM], scale = 1;
                for (int i = 0; i < n; i++) {
                    double yp[CL_MAX_NEQ], ym[CL_MAX_NEQ], h = 1e-5 * (1 + fabs(y[i]));
                    memcpy(yp, y, sizeof yp);
                    memcpy(ym, y, sizeof ym);
                    yp[i] += h;
                    ym[i] -= h;
                    d[i] = (cl_model_energy(&m, yp) - cl_model_energy(&m, ym)) / (2 * h);
                    scale = check_max(scale, fabs(d[i]));
                }
                for (int i = 0; i < n; i++) {
                    worst = check_max(worst, fabs(g[i] - d[i]) / scale);
                }
            }
            check_le(worst, 1e-6, "%s: analytic energy gradient = central differences of E, 200 random states "
                     "(effects mask %d of %d)", sys->name, combo, (1 << ne) - 1);
        }
    }
}

/* --- the simple pendulum --- */
enum { PM, PR, PG };

static const struct cl_effect *pendulum_effect(const struct cl_system *sys, const char *name)
{
    for (int i = 0; sys->effects && sys->effects[i].name; i++) {
        if (strcmp(sys->effects[i].name, name) == 0) {
            return &sys->effects[i];
        }
    }
    return NULL;
}

/* f and E of the pendulum from the bob at (x, y) = (r sin phi, -r cos phi): the torque about the
 * pivot of the weight (0, -m g) is x F_y - y F_x = -m g r sin phi, plus -c phi_dot and
 * A cos(omega t), over the moment of inertia m r^2; V = m g (y + r), zero hanging at rest. */
static void test_pendulum_formulas(void)
{
    const struct cl_system *sys = cl_registry_system("pendulum");
    if (!check_true(sys && sys->dim == 2 && cl_system_nparams(sys) == 3 && strcmp(sys->state_names[0], "phi") == 0 &&
                        strcmp(sys->state_names[1], "phi_dot") == 0 && strcmp(sys->params[PM].name, "m") == 0 &&
                        strcmp(sys->params[PR].name, "r") == 0 && strcmp(sys->params[PG].name, "g") == 0 &&
                        pendulum_effect(sys, "damping") && pendulum_effect(sys, "drive"),
                    "pendulum is registered: state phi, phi_dot; parameters m, r, g; effects damping, drive")) {
        return;
    }
    for (int combo = 0; combo < 4; combo++) {
        double worst = 0;
        for (int trial = 0; trial < 200; trial++) {
            struct cl_model m = {0};
            m.sys = sys;
            m.neq = 2;
            m.p[PM] = urand(0.2, 5);
            m.p[PR] = urand(0.2, 3);
            m.p[PG] = urand(0, 25);
            double c = urand(0, 2), A = urand(-3, 3), w = urand(0.1, 5), t = urand(0, 100);
            if (combo & 1) {
                m.active[m.n_active] = pendulum_effect(sys, "damping");
                m.q[m.n_active++][0] = c;
            }
            if (combo & 2) {
                m.active[m.n_active] = pendulum_effect(sys, "drive");
                m.q[m.n_active][0] = A;
                m.q[m.n_active++][1] = w;
            }
            double y[2] = {urand(-2 * M_PI, 2 * M_PI), urand(-5, 5)}, f[2];
            double bx = m.p[PR] * sin(y[0]), by = -m.p[PR] * cos(y[0]), Fx = 0, Fy = -m.p[PM] * m.p[PG];
            double torque = bx * Fy - by * Fx, tmax = fabs(torque), inertia = m.p[PM] * m.p[PR] * m.p[PR];
            if (combo & 1) {
                torque -= c * y[1];
                tmax += fabs(c * y[1]);
            }
            if (combo & 2) {
                torque += A * cos(w * t);
                tmax += fabs(A);
            }
            if (cl_model_rhs(t, y, f, &m) != 0) {
                worst = NAN;
            }
            worst = check_max(worst, fabs(f[0] - y[1]));
            worst = check_max(worst, fabs(f[1] - torque / inertia) / (tmax / inertia + 1e-300));
        }
        /* the torque from the bob's position against the closed form: rounding only (4.3e-16 measured) */
        check_le(worst, 1e-13, "pendulum: f = (phi_dot, torque / (m r^2)) from the bob's position, 200 random states "
                 "(damping %s, drive %s)", combo & 1 ? "on" : "off", combo & 2 ? "on" : "off");
    }
    double worst = 0;
    for (int trial = 0; trial < 200; trial++) {
        struct cl_model m = {0};
        m.sys = sys;
        m.neq = 2;
        m.p[PM] = urand(0.2, 5);
        m.p[PR] = urand(0.2, 3);
        m.p[PG] = urand(0, 25);
        double y[2] = {urand(-2 * M_PI, 2 * M_PI), urand(-5, 5)};
        double by = -m.p[PR] * cos(y[0]);
        double T = 0.5 * m.p[PM] * m.p[PR] * m.p[PR] * y[1] * y[1], V = m.p[PM] * m.p[PG] * (by + m.p[PR]);
        /* V's round-off is that of by + r: a few ulps of m g r */
        worst = check_max(worst, fabs(cl_model_energy(&m, y) - (T + V)) / (T + m.p[PM] * m.p[PG] * m.p[PR]));
    }
    check_le(worst, 1e-14, "pendulum: E = m r^2 phi_dot^2 / 2 + m g (y_bob + r), 200 random states");
    struct cl_model m0 = {0};
    m0.sys = sys;
    m0.neq = 2;
    m0.p[PM] = 2.385, m0.p[PR] = 0.7, m0.p[PG] = 9.81;
    double rest[2] = {0, 0}, top[2] = {M_PI, 0}, small[2] = {1e-4, 0};
    check_true(cl_model_energy(&m0, rest) == 0.0, "pendulum: E = 0 hanging at rest");
    /* a product of four doubles both ways, two roundings each: 1e-15 = 4.5 eps; below, the series' next term
     * phi^4 / 360 = 3e-19 relative, so rounding again (with no cancellation in 1 - cos): 1e-14 */
    check_rel(cl_model_energy(&m0, top), 2 * 2.385 * 9.81 * 0.7, 1e-15, "pendulum: E = 2 m g r upside down at rest");
    check_rel(cl_model_energy(&m0, small), 0.5 * 2.385 * 9.81 * 0.7 * 1e-8 * (1 - 1e-8 / 12), 1e-14,
              "pendulum: E = m g r phi^2 / 2 (1 - phi^2 / 12) at phi = 1e-4 (no cancellation in 1 - cos phi)");
}

/* Small oscillations without effects: after one linear period T0 = 2 pi sqrt(r / g) from rest at
 * phi0 = 1e-3, phi is back at phi0 up to O(phi0^4). The true period is T0 (1 + phi0^2 / 16 + ...)
 * (Lindstedt-Poincare), so at T0 the bob is still short of its turning point by the phase
 * 2 pi delta, delta = phi0^2 / 16 = 6.25e-8, and phi_dot(T0) = phi0 omega0 2 pi delta (1.5e-9
 * rad/s for r = 1, g = 9.81). Measuring delta to 1e-3 needs phi_dot to 1.5e-12 rad/s (rtol =
 * atol = 1e-14 gives about 1e-16); the next term of the series, 11 phi0^4 / 3072, is 6e-8 of
 * delta. A linearised sin (delta = 0) or a wrong g / r fails it. */
static void test_pendulum_period(void)
{
    const struct cl_system *sys = cl_registry_system("pendulum");
    static const double cases[2][3] = {{1.0, 1.0, 9.81}, {2.385, 0.7, 3.71}}; /* m, r, g */
    for (int c = 0; c < 2 && sys; c++) {
        struct cl_model m = {0};
        m.sys = sys;
        m.neq = 2;
        for (int i = 0; i < 3; i++) {
            m.p[i] = cases[c][i];
        }
        double phi0 = 1e-3, w0 = sqrt(m.p[PG] / m.p[PR]), T0 = 2 * M_PI / w0;
        double y0[2] = {phi0, 0}, y1[2] = {NAN, NAN};
        struct cl_integrator_opts o = {.rtol = 1e-14, .atol = 1e-14, .max_steps = 100000000, .exact_outputs = 1};
        struct cl_error e = {CL_OK, ""};
        if (!check_true(cl_run_integrate(&m, cl_registry_method("vern98"), &o, 0, y0, T0, y1, NULL, &e) == CL_OK,
                        "pendulum m = %g, r = %g, g = %g: one linear period integrates%s%s", m.p[PM], m.p[PR],
                        m.p[PG], e.msg[0] ? ": " : "", e.msg)) {
            continue;
        }
        /* the period shift moves phi(T0) by phi0 (1 - cos(2 pi phi0^2 / 16)) = 8e-14 phi0; vern98 at atol 1e-14 adds
         * at most ~100 steps x 1e-14 = 1e-12 rad, 1e-9 of phi0 (2.3e-13 measured): 1e-8 */
        check_le(fabs(y1[0] - phi0) / phi0, 1e-8, "pendulum r = %g, g = %g, phi0 = 1e-3: phi(T0) = phi0 after one "
                 "linear period T0 = 2 pi sqrt(r/g) = %.6g s", m.p[PR], m.p[PG], T0);
        /* the series' next term, 11 phi0^2 / 192 = 6e-8 relative; phi_dot(T0) = 2 pi phi0 w0 phi0^2 / 16 ~ 1e-9 rad/s
         * carries up to ~1e-12 of integration error (atol 1e-14 x ~100 steps): 1e-3 (1.1e-7 measured) */
        check_rel(y1[1] / (2 * M_PI * phi0 * w0), phi0 * phi0 / 16, 1e-3, "pendulum r = %g, g = %g: period "
                  "correction (T - T0)/T0 = phi0^2 / 16, from phi_dot(T0)", m.p[PR], m.p[PG]);
    }
}

int main(void)
{
    srand(2385);
    test_scene_instance();
    test_runtime_system();
    test_rhs();
    test_jacobian();
    test_effects_off();
    test_rate_of();
    test_energy_formula();
    test_jacobian_all();
    test_energy_rate_all();
    test_energy_grad_all();
    test_pendulum_formulas();
    test_pendulum_period();
    return check_summary();
}
