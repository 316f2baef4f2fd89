/* test_scene.c - the scene reader against a second copy of its defaults: every default a minimal
 * scene resolves to equals the value written here by hand from the documented key table (the
 * table in src/scene/scene.c drives parsing, --help, the manual and the provenance alike, so only a copy
 * kept apart from it tells a wrong default from an intended one; a default changed on purpose is
 * changed here too); range() and list sweeps have the members their definition gives, in order;
 * values that are expressions of other keys (docs/manual/scenes.md, "Values from other keys") have, in
 * every member, the value their expression gives from that member's values, whatever the order of the
 * keys in the file, and a cycle, an unknown name or a value without a real value is refused with the
 * line and the key. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>

static int load(const char *text, struct cl_scene *sc)
{
    struct cl_error e = {CL_OK, ""};
    if (cl_scene_load_text(sc, "t.ini", text, strlen(text), NULL, 0, &e) != CL_OK) {
        check_true(0, "scene '%s' loads: %s", text, e.msg);
        return -1;
    }
    return 0;
}

/* The defaults, copied by hand from the key table's default column (`chaoslab run --help`). */
static void test_defaults(void)
{
    struct cl_scene sc;
    if (load("[time]\nend = 1\n", &sc) != 0) {
        return;
    }
    check_true(strcmp(sc.system, "spring_pendulum") == 0 && sc.sys && strcmp(sc.sys->name, "spring_pendulum") == 0,
               "system = spring_pendulum (%s)", sc.system);
    static const double par[7] = {20, 2, 2, 1, 1, 1, 3}; /* k, m1, m2, r1, r2, l0, M */
    static const char *pn[7] = {"k", "m1", "m2", "r1", "r2", "l0", "M"};
    for (int i = 0; i < 7; i++) {
        check_true(strcmp(sc.sys->params[i].name, pn[i]) == 0 && sc.param[i] == par[i], "parameters.%s = %g (%g)", pn[i],
                   par[i], sc.param[i]);
    }
    check_true(sc.initial[0] == 0 && sc.initial[1] == 0 && sc.initial[2] == M_PI && sc.initial[3] == 0,
               "initial = 0, 0, pi, 0 (%g %g %g %g)", sc.initial[0], sc.initial[1], sc.initial[2], sc.initial[3]);
    /* effects: gravity g = 9.81, gravity_angle = 0; damping c1 = c2 = 0.1; drive 1, 1; all off */
    static const double eff[3][2] = {{9.81, 0}, {0.1, 0.1}, {1, 1}};
    for (int i = 0; i < 3; i++) {
        check_true(!sc.effect_on[i] && sc.effect_param[i][0] == eff[i][0] && sc.effect_param[i][1] == eff[i][1],
                   "effects.%s off, parameters %g, %g (%g, %g)", sc.sys->effects[i].name, eff[i][0], eff[i][1],
                   sc.effect_param[i][0], sc.effect_param[i][1]);
    }
    check_true(strcmp(sc.method, "vern98") == 0 && sc.meth == cl_registry_method("vern98"), "integrator.method = vern98 (%s)",
               sc.method);
    check_true(sc.rtol == 1e-10 && sc.atol == 1e-10, "integrator.rtol = atol = 1e-10 (%g, %g)", sc.rtol, sc.atol);
    check_true(sc.dt == 0 && sc.h0 == 0 && sc.max_steps == 100000000 && sc.max_order == 0,
               "integrator.dt = 0, h0 = 0, max_steps = 1e8, max_order = 0 (%g %g %ld %ld)", sc.dt, sc.h0, sc.max_steps,
               sc.max_order);
    check_true(strcmp(sc.outputs, "auto") == 0, "integrator.outputs = auto (%s)", sc.outputs);
    check_true(sc.t_start == 0 && sc.t_end == 1 && sc.samples == 1001 && sc.transient == 0,
               "time.start = 0, samples = 1001, transient = 0 (%g %ld %g)", sc.t_start, sc.samples, sc.transient);
    check_true(!sc.has_section && !sc.has_bifurcation && strcmp(sc.section_direction, "up") == 0 && strcmp(sc.bifurcation_direction, "both") == 0,
               "no section or bifurcation; section.direction = up, bifurcation.direction = both (%s, %s)", sc.section_direction,
               sc.bifurcation_direction);
    check_true(sc.sensitivity_threshold == 0 && sc.sweep_n == 0, "sensitivity.threshold = 0, no sweep");
    check_true(sc.lyapunov_exponents == 0 && strcmp(sc.lyapunov_method, "tangent") == 0, "lyapunov.exponents = 0, method = tangent (%s)",
               sc.lyapunov_method);
    check_true(sc.lyapunov_tau == 1 && strcmp(sc.lyapunov_basis, "random") == 0 && sc.lyapunov_seed == 1,
               "lyapunov.tau = 1, basis = random, seed = 1 (%g %s %ld)", sc.lyapunov_tau, sc.lyapunov_basis, sc.lyapunov_seed);
    check_true(sc.lyapunov_delta0 == 1e-8 && sc.lyapunov_target_error == 0 && sc.lyapunov_blocks == 10,
               "lyapunov.delta0 = 1e-8, target_error = 0, blocks = 10 (%g %g %ld)", sc.lyapunov_delta0, sc.lyapunov_target_error,
               sc.lyapunov_blocks);
    check_true(sc.precision_repeats == 5 && strcmp(sc.precision_methods, "vern98,pd87,dop853,rk45,verner65,fehlberg78,rk8pd,cvode_adams") == 0,
               "precision.repeats = 5, methods = the eight of the README (%s)", sc.precision_methods);
    check_true(strcmp(sc.trajectory_text, "auto") == 0 && sc.trajectory == 1 && sc.work == 0,
               "output.trajectory = auto (on without a section), work = off (%s %d %d)", sc.trajectory_text, sc.trajectory,
               sc.work);
    cl_scene_free(&sc);
}

/* range(a, b, h) has the members a + i h, i = 0 .. floor((b - a)/h) (docs/manual/sweeps.md: the stop is
 * included when it lies on the grid; the index, not a running sum, gives each member). */
static void check_range(const char *range, int n, double a, double h)
{
    char text[256];
    snprintf(text, sizeof text, "[initial]\ngamma = %s\n[time]\nend = 1\n", range);
    struct cl_scene sc;
    if (load(text, &sc) != 0) {
        return;
    }
    int bad = 0;
    for (int i = 0; i < sc.sweep_n && i < n; i++) {
        bad += sc.sweep_vals[0][i] != a + i * h;
    }
    check_true(sc.sweep_n == n && bad == 0 && strcmp(sc.sweep_keys[0], "initial.gamma") == 0,
               "%s: %d members a + i h (got %d, %d differ)", range, n, sc.sweep_n, bad);
    cl_scene_free(&sc);
}

static void test_sweeps(void)
{
    check_range("range(0, 1, 0.1)", 11, 0, 0.1);       /* 1/0.1 = 10 in exact arithmetic, stop on the grid */
    check_range("range(0.3, 3.1, 0.4)", 8, 0.3, 0.4);  /* (3.1 - 0.3)/0.4 = 7 */
    check_range("range(0, 1, 0.3)", 4, 0, 0.3);        /* 0, 0.3, 0.6, 0.9: the stop is off the grid */
    check_range("range(1.5, 1.5, 0.1)", 1, 1.5, 0.1);  /* start = stop: one member */
    check_range("range(1, 0, -0.25)", 5, 1, -0.25);    /* a negative step counts down */
    /* a list keeps its order */
    struct cl_scene sc;
    if (load("[parameters]\nk = [30, 10, 20, 1/4]\n[time]\nend = 1\n", &sc) == 0) {
        check_true(sc.sweep_n == 4 && sc.sweep_vals[0][0] == 30 && sc.sweep_vals[0][1] == 10 && sc.sweep_vals[0][2] == 20 &&
                       sc.sweep_vals[0][3] == 0.25 && strcmp(sc.sweep_keys[0], "parameters.k") == 0,
                   "[30, 10, 20, 1/4]: 4 members in the order written");
        /* member i is the scene with the swept key set to value i */
        struct cl_scene m;
        struct cl_error e = {CL_OK, ""};
        check_true(cl_scene_member(&sc, 2, &m, &e) == CL_OK && m.param[0] == 20, "member 2 has parameters.k = 20 (%s)", e.msg);
        cl_scene_free(&sc);
    }
}

/* A scene that must be refused: the message contains each of want[] (NULL-terminated). */
static void check_refused(const char *what, const char *text, const char *const *want)
{
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    enum cl_status st = cl_scene_load_text(&sc, "t.ini", text, strlen(text), NULL, 0, &e);
    int has = st == CL_ERR_SCENE;
    for (int i = 0; want[i]; i++) {
        has = has && strstr(e.msg, want[i]) != NULL;
    }
    check_true(has, "%s: refused naming the line and the key (%s)", what, e.msg);
    if (st == CL_OK) {
        cl_scene_free(&sc);
    }
}

/* Values from other keys. The expected values are the same operations done here in C on the member's
 * values, so they are equal bit for bit (one IEEE operation each: 3*r2, 10*m1, theta/4). */
static void test_derived(void)
{
    struct cl_scene sc, m;
    struct cl_error e = {CL_OK, ""};
    /* k uses m1, which uses the swept r2, and both come before r2 in the file: evaluated in dependency order
     * (r2, then m1, then k) for every member; gamma uses the swept theta. param[]: k, m1, m2, r1, r2, ...;
     * initial[]: gamma, gamma_dot, theta, theta_dot (chaoslab list). */
    if (load("[parameters]\nk = 10*m1\nm1 = 3*r2\nr2 = [1, 2.5]\n[initial]\ngamma = theta/4\ntheta = [1, 2, 3]\n"
             "[time]\nend = 1\n", &sc) == 0) {
        check_true(sc.sweep_n == 6, "r2 x theta: 6 members (%d)", sc.sweep_n);
        for (int i = 0; i < sc.sweep_n; i++) {
            e = (struct cl_error){CL_OK, ""};
            if (cl_scene_member(&sc, i, &m, &e) != CL_OK) {
                check_true(0, "member %d: %s", i, e.msg);
                continue;
            }
            double r2 = sc.sweep_vals[0][i / 3], th = sc.sweep_vals[1][i % 3];
            check_true(m.param[4] == r2 && m.param[1] == 3 * r2 && m.param[0] == 10 * (3 * r2) && m.initial[2] == th &&
                           m.initial[0] == th / 4,
                       "member %d: r2 = %g, m1 = 3 r2 = %g, k = 10 m1 = %g, theta = %g, gamma = theta/4 = %g (got %g %g %g "
                       "%g %g)", i, r2, 3 * r2, 30 * r2, th, th / 4, m.param[4], m.param[1], m.param[0], m.initial[2],
                       m.initial[0]);
        }
        cl_scene_free(&sc);
    }
    /* without a sweep: a parameter naming a parameter and an effect parameter (of an effect that is on) */
    if (load("[parameters]\nk = m1*g + 1\nm1 = 3\n[effects]\ngravity = on\ng = 9.5\n[time]\nend = 1\n", &sc) == 0) {
        check_true(sc.param[0] == 3 * 9.5 + 1 && sc.param[1] == 3, "k = m1*g + 1 = %g (%g)", 3 * 9.5 + 1, sc.param[0]);
        cl_scene_free(&sc);
    }
    /* a member where a value has no real value fails (CL_ERR_SOLVER) with the key, the reason and the values
     * it used; the other members have theirs */
    if (load("[parameters]\nm1 = [2, 4]\nk = sqrt(m1 - 3)\n[time]\nend = 1\n", &sc) == 0) {
        e = (struct cl_error){CL_OK, ""};
        enum cl_status st = cl_scene_member(&sc, 0, &m, &e);
        check_true(st == CL_ERR_SOLVER && strstr(e.msg, "parameters.k = sqrt(m1 - 3): no real value (sqrt of -1) for m1 = 2"),
                   "member 0 (m1 = 2): fails with the key and the reason (%d: %s)", st, e.msg);
        e = (struct cl_error){CL_OK, ""};
        st = cl_scene_member(&sc, 1, &m, &e);
        check_true(st == CL_OK && m.param[0] == 1, "member 1 (m1 = 4): k = sqrt(1) = 1 (%d: %g %s)", st, m.param[0], e.msg);
        cl_scene_free(&sc);
    }
    check_refused("a cycle", "[parameters]\nk = 20\nm1 = m2 + 1\nm2 = 2*m1\n[time]\nend = 1\n",
                  (const char *const[]){"t.ini:3: parameters.m1: its value depends on itself",
                                        "parameters.m1 = m2 + 1 -> parameters.m2 = 2*m1 -> parameters.m1", NULL});
    check_refused("a cycle of two", "[parameters]\nm2 = m1\nm1 = m2\n[time]\nend = 1\n",
                  (const char *const[]){"t.ini:2: parameters.m2: its value depends on itself",
                                        "parameters.m2 = m1 -> parameters.m1 = m2 -> parameters.m2", NULL});
    check_refused("a key naming itself", "[initial]\ngamma = gamma + 1\n[time]\nend = 1\n",
                  (const char *const[]){"t.ini:2: initial.gamma: its value depends on itself", NULL});
    check_refused("an unknown name", "[parameters]\nk = 20\nm1 = 2*zz\n[time]\nend = 1\n",
                  (const char *const[]){"t.ini:3: parameters.m1: '2*zz': unknown name 'zz'", NULL});
    check_refused("an effect parameter of an effect that is off", "[parameters]\nk = 2*c1\n[time]\nend = 1\n",
                  (const char *const[]){"t.ini:2: parameters.k:", "c1 is a parameter of the effect damping, which is off",
                                        NULL});
    check_refused("no real value without a sweep", "[parameters]\nm1 = 2\nk = log(m1 - 2)\n[time]\nend = 1\n",
                  (const char *const[]){"t.ini:3: parameters.k = log(m1 - 2): no real value (log of 0) for m1 = 2", NULL});
}

/* Numbers in messages: the fewest significant digits (15..17) that read back as the value, so a
 * user's -0.1 is echoed as -0.1, and every value still reads back exactly. */
static void test_format(void)
{
    const struct {
        double x;
        const char *want;
    } cases[] = {{-0.1, "-0.1"}, {1e-20, "1e-20"}, {1e-17, "1e-17"}, {1.0 / 3.0, "0.3333333333333333"},
                 {2.0 / 3.0, "0.6666666666666666"}, {0.1 + 0.2, "0.30000000000000004"}, {20, "20"}};
    char buf[32];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cl_expr_format(cases[i].x, buf, sizeof buf);
        check_true(strcmp(buf, cases[i].want) == 0, "format %.17g as %s (got %s)", cases[i].x, cases[i].want, buf);
    }
    int bad = 0;
    srand(2385);
    for (int i = 0; i < 100000; i++) {
        double x = ((double)rand() / RAND_MAX - 0.5) * pow(10.0, rand() % 40 - 20);
        bad += strtod(cl_expr_format(x, buf, sizeof buf), NULL) != x;
    }
    check_true(bad == 0, "100000 random values read back exactly from their short form (%d did not)", bad);
}

int main(void)
{
    test_defaults();
    test_sweeps();
    test_format();
    test_derived();
    return check_summary();
}
