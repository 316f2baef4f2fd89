/* test_scene.c - the scene reader against a second copy of its defaults: every default a minimal
 * scene resolves to equals the value written here by hand from the documented key table (the
 * table in src/scene/scene.c drives parsing, --help, the manual and the provenance alike, so only a copy
 * kept apart from it tells a wrong default from an intended one; a default changed on purpose is
 * changed here too); range() and list sweeps have the members their definition gives, in order. */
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
    return check_summary();
}
