/* test_user_system.c SOURCE_DIR - a system written in a scene gives the built-in's numbers:
 * data/scenes/lagrangian_spring_pendulum.ini (system = lagrangian, L of the spring pendulum with
 * gravity, damping and drive as [effect.NAME] sections) against system = spring_pendulum
 * (src/system/spring_pendulum.c, hand-written equations).
 *
 * What is compared, and why the tolerances:
 * - f, J and E at random states, parameters and effect parameters, for all 8 combinations of the
 *   effects: the same functions written twice (GiNaC's derivation vs the hand-written formulas),
 *   evaluated in different operation orders, so they differ by round-off. 1e-13 relative to the
 *   row's largest term (a component can cancel to near 0, so the scale is the size of what was
 *   summed, here max |f| over the velocity rows or |E|) is ~500 ulps.
 * - Trajectories of IC [1.82, 0, pi, 0] to t = 40 (DOP853, rtol = atol = 1e-12): the two
 *   integrations take the same steps with f differing by ~1e-16 relative, which the flow then
 *   amplifies. The reference for that amplification is the built-in itself with gamma(0) moved by
 *   1e-15 (rel.): measured below, it stays under 1e-11, so 1e-10 (the agreement asked of the
 *   scene system) is 10x the built-in's own round-off sensitivity.
 * - The Fig 3.8 section (IC gamma = 1.4, 1000 s): the same crossings, row by row, to 1e-9; the
 *   built-in's own crossings move by ~6e-10 when gamma(0) moves by 1e-15 (checked as the
 *   reference), and the energies at the crossings agree to twice the integration's energy error.
 * - Damping + drive: the work W and the balance E - E0 - W to 1e-10.
 * - Separability: the scene's system is separable (constant M, forces of the positions and t),
 *   so leapfrog runs on it and matches the built-in's leapfrog (dt = 1e-3, 10 s) to 1e-11.
 * - A non-diagonal mass matrix (the double pendulum) with two effects: f against the closed form,
 *   J against differences of f. */
#include "chaoslab.h"
#include "run.h"
#include "check.h"
#include "runscene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char scene_user[1024], scene_fig38[1024], dir[] = "/tmp/test_user_system.XXXXXX";

static double urand(double a, double b)
{
    return a + (b - a) * ((double)rand() / RAND_MAX);
}

static int load(struct cl_scene *sc, const char *path, const char *const *sets, int n)
{
    struct cl_error e = {CL_OK, ""};
    if (cl_scene_load(sc, path, sets, n, &e) != CL_OK) {
        check_true(0, "load %s: %s", path, e.msg);
        return -1;
    }
    return 0;
}

/* Run a loaded scene into DIR/name.h5 and read dataset ds back: rows x cols doubles (malloc'ed). */
static double *run_read(struct cl_scene *sc, const char *name, const char *ds, long *rows, int cols,
                        struct cl_run_result *r)
{
    char h5[1200];
    struct cl_error e = {CL_OK, ""};
    snprintf(h5, sizeof h5, "%s/%s.h5", dir, name);
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .threads = 1};
    if (cl_run_scene(sc, &o, r, &e) != CL_OK) {
        check_true(0, "run %s: %s", name, e.msg);
        *rows = 0;
        return NULL;
    }
    size_t len = 0;
    double *d = (double *)dataset_bytes(h5, ds, &len);
    *rows = (long)(len / sizeof(double) / (size_t)cols);
    return d;
}

/* The eight effect combinations as --set lines. */
static int effect_sets(int mask, const char **sets, char buf[3][64])
{
    static const char *const names[] = {"gravity", "damping", "drive"};
    for (int i = 0; i < 3; i++) {
        snprintf(buf[i], sizeof buf[i], "effects.%s=%s", names[i], mask >> i & 1 ? "on" : "off");
        sets[i] = buf[i];
    }
    return 3;
}

/* f, J, E of the two models at random states and parameters. */
static void test_functions(void)
{
    const char *sets[3];
    char buf[3][64];
    for (int mask = 0; mask < 8; mask++) {
        struct cl_scene sb, su;
        int n = effect_sets(mask, sets, buf);
        if (load(&sb, "builtin.ini", sets, n) || load(&su, scene_user, sets, n)) {
            return;
        }
        struct cl_model mb, mu;
        cl_model_from_scene(&sb, &mb);
        cl_model_from_scene(&su, &mu);
        int same = mb.n_active == mu.n_active && cl_system_nparams(mb.sys) == cl_system_nparams(mu.sys);
        for (int k = 0; same && k < mb.n_active; k++) {
            same = strcmp(mb.active[k]->name, mu.active[k]->name) == 0;
            for (int j = 0; same && mb.active[k]->params[j].name; j++) {
                same = mu.active[k]->params[j].name && strcmp(mb.active[k]->params[j].name, mu.active[k]->params[j].name) == 0 &&
                       mb.q[k][j] == mu.q[k][j];
            }
        }
        for (int j = 0; same && mb.sys->params[j].name; j++) {
            same = strcmp(mb.sys->params[j].name, mu.sys->params[j].name) == 0 && mb.p[j] == mu.p[j];
        }
        check_true(same, "mask %d: the scene's parameters and effects are the built-in's, in the same order, with the same defaults", mask);
        double wf = 0, wj = 0, we = 0;
        for (int trial = 0; trial < 500 && same; trial++) {
            double p[7] = {urand(5, 40), urand(0.5, 3), urand(0.5, 3), urand(0.5, 1.5), urand(0.5, 1.5), urand(0.2, 2),
                           urand(3.1, 5)}; /* M > r1 + r2: the masses never meet */
            memcpy(mb.p, p, sizeof p);
            memcpy(mu.p, p, sizeof p);
            for (int k = 0; k < mb.n_active; k++) {
                for (int j = 0; mb.active[k]->params[j].name; j++) {
                    mb.q[k][j] = mu.q[k][j] = urand(0.05, 12) * (j == 1 && k == 0 ? 0.3 : 1);
                }
            }
            double y[4] = {urand(-7, 7), urand(-4, 4), urand(-7, 7), urand(-4, 4)}, t = urand(0, 50);
            double fb[4], fu[4], Jb[16], Ju[16];
            if (cl_model_rhs(t, y, fb, &mb) != 0 || cl_model_rhs(t, y, fu, &mu) != 0 ||
                cl_model_jac(t, y, Jb, &mb) != 0 || cl_model_jac(t, y, Ju, &mu) != 0) {
                check_true(0, "mask %d: f and J defined at a state where the masses are apart", mask);
                break;
            }
            double sf = fmax(fabs(fb[1]), fabs(fb[3])) + fabs(fb[0]) + fabs(fb[2]), sj = 0;
            for (int i = 0; i < 16; i++) {
                sj = fmax(sj, fabs(Jb[i]));
            }
            for (int i = 0; i < 4; i++) {
                wf = check_max(wf, fabs(fu[i] - fb[i]) / sf);
            }
            for (int i = 0; i < 16; i++) {
                wj = check_max(wj, fabs(Ju[i] - Jb[i]) / sj);
            }
            if (cl_model_has_energy(&mb)) {
                /* scale: the terms summed (gravity's can cancel the rest) */
                double eb = cl_model_energy(&mb, y), eu = cl_model_energy(&mu, y), se = fabs(eb);
                if (mask & 1) {
                    se += mb.q[0][0] * (p[1] * p[3] + p[2] * (p[4] + p[6]));
                }
                we = check_max(we, fabs(eu - eb) / se);
            }
        }
        /* the derived C and the built-in's hand-written C compute the same terms in another order: a few eps of
         * the scale (4.6e-15 at the worst measured); 1e-13 = 450 eps */
        check_le(wf, 1e-13, "mask %d (gravity %d damping %d drive %d): f equals the built-in's, 500 random states", mask,
                 mask & 1, mask >> 1 & 1, mask >> 2 & 1);
        check_le(wj, 1e-13, "mask %d: J equals the built-in's", mask);
        check_true(cl_model_has_energy(&mb) == cl_model_has_energy(&mu), "mask %d: energy exists in both", mask);
        check_le(we, 1e-13, "mask %d: E equals the built-in's", mask);
        char wb[200], wu[200];
        int sepb = cl_model_separable(&mb, wb, sizeof wb), sepu = cl_model_separable(&mu, wu, sizeof wu);
        check_true(sepb == sepu && sepu == !(mask & 2), "mask %d: separable %d as the built-in (%d) (%s)", mask, sepu,
                   sepb, sepu ? "" : wu);
        cl_scene_free(&sb);
        cl_scene_free(&su);
    }
}

/* Final states of the two systems, and the built-in's own sensitivity to a 1e-15 change. */
static void test_trajectory(void)
{
    const char *common[] = {"integrator.method=dop853", "integrator.rtol=1e-12", "integrator.atol=1e-12",
                            "time.end=40", "time.samples=401", "initial.gamma=1.82", "initial.theta=pi"};
    const char *pert[8];
    memcpy(pert, common, sizeof common);
    pert[7] = "initial.gamma=1.82*(1 + 1e-15)";
    struct cl_scene sb, su, sp;
    struct cl_run_result rb, ru, rp;
    if (load(&sb, "builtin.ini", common, 7) || load(&su, scene_user, common, 7) || load(&sp, "builtin.ini", pert, 8)) {
        return;
    }
    long nb, nu, np;
    int cols = 7; /* t, 4 states, energy, energy_rel_error */
    double *b = run_read(&sb, "traj_b", "/trajectory", &nb, cols, &rb);
    double *u = run_read(&su, "traj_u", "/trajectory", &nu, cols, &ru);
    double *q = run_read(&sp, "traj_p", "/trajectory", &np, cols, &rp);
    if (check_true(b && u && q && nb == 401 && nu == 401 && np == 401, "401 rows each (%ld %ld %ld)", nb, nu, np)) {
        double d = 0, dp = 0, de = 0;
        for (long r = 0; r < nb; r++) {
            for (int c = 1; c <= 4; c++) {
                d = check_max(d, fabs(u[r * cols + c] - b[r * cols + c]));
                dp = check_max(dp, fabs(q[r * cols + c] - b[r * cols + c]));
            }
            de = check_max(de, fabs(u[r * cols + 5] - b[r * cols + 5]) / fabs(b[5]));
        }
        /* the two right-hand sides differ by rounding, which the orbit amplifies as it does a 1e-15 change of
         * gamma(0): dp measures that amplification (3.5e-12), bounded at 1e-11; d gets 10 times more room */
        check_le(dp, 1e-11, "reference: the built-in moved by 1e-15 in gamma(0) differs by this over t = 0..40");
        check_le(d, 1e-10, "IC [1.82, 0, pi, 0], t = 0..40: the scene's trajectory equals the built-in's (max abs over the state)");
        check_le(de, 1e-13, "the energy columns agree (relative to E0)");
        /* round-off moves an error estimate across the acceptance threshold now and then */
        check_le(fabs((double)ru.stats.steps / (double)rb.stats.steps - 1), 0.01,
                 "nearly the same number of steps (%ld, %ld)", ru.stats.steps, rb.stats.steps);
    }
    free(b);
    free(u);
    free(q);
    cl_scene_free(&sb);
    cl_scene_free(&su);
    cl_scene_free(&sp);
}

/* Fig 3.8: the gamma = 0 section of IC 1.4, 1000 s. */
static void test_section(void)
{
    const char *fig[] = {"time.end=1000", "initial.gamma=1.4*(1 + 1e-15)"};
    const char *user[] = {"time.end=1000", "initial.gamma=1.4", "section.surface=gamma = 0", "section.direction=up",
                          "integrator.rtol=1e-13", "integrator.atol=1e-13"};
    struct cl_scene sb, su, sp;
    struct cl_run_result rb, ru, rp;
    if (load(&sb, scene_fig38, fig, 1) || load(&su, scene_user, user, 6) || load(&sp, scene_fig38, fig, 2)) {
        return;
    }
    long nb, nu, np;
    int cols = 6; /* t, 4 states, direction */
    double *b = run_read(&sb, "sec_b", "/section", &nb, cols, &rb);
    double *u = run_read(&su, "sec_u", "/section", &nu, cols, &ru);
    double *q = run_read(&sp, "sec_p", "/section", &np, cols, &rp);
    if (check_true(b && u && q && nb > 50 && nb == nu && np == nb && (long)cl_report_value(&rb.report, "section_rows") == nb,
                   "the same number of crossings (%ld, %ld, %ld)", nb, nu, np)) {
        double d = 0, dp = 0, de = 0;
        for (long r = 0; r < nb; r++) {
            for (int c = 0; c < 5; c++) {
                d = check_max(d, fabs(u[r * cols + c] - b[r * cols + c]));
                dp = check_max(dp, fabs(q[r * cols + c] - b[r * cols + c]));
            }
            struct cl_model mb, mu; /* each system's energy at its own crossing */
            cl_model_from_scene(&sb, &mb);
            cl_model_from_scene(&su, &mu);
            double eb = cl_model_energy(&mb, &b[r * cols + 1]), eu = cl_model_energy(&mu, &u[r * cols + 1]);
            de = check_max(de, fabs(eu - eb) / fabs(eb));
        }
        /* as above over 1000 s: a 1e-15 shift moves the crossings by 3.5e-10, bounded at 1e-9 for both */
        check_le(dp, 1e-9, "reference: the built-in's crossings move by this when gamma(0) moves by 1e-15");
        check_le(d, 1e-9, "Fig 3.8 section, %ld crossings in 1000 s: t and the state equal the built-in's", nb);
        /* each is E0 to its integration error (max_rel_energy_error, ~1e-13): equal to twice that */
        check_le(de, 5e-13, "the energies at the crossings are equal");
        check_le(fabs(ru.max_rel_energy_error - rb.max_rel_energy_error), 1e-13, "the same max energy error (%.3g, %.3g)",
                 ru.max_rel_energy_error, rb.max_rel_energy_error);
    }
    free(b);
    free(u);
    free(q);
    cl_scene_free(&sb);
    cl_scene_free(&su);
    cl_scene_free(&sp);
}

/* Damping and drive on: W and the balance E - E0 - W. */
static void test_work(void)
{
    const char *sets[] = {"effects.damping=on", "effects.drive=on", "effects.c1=0.3", "effects.drive_amplitude=2.385",
                          "effects.drive_omega=1.7", "integrator.method=dop853", "integrator.rtol=1e-12",
                          "integrator.atol=1e-12", "time.end=40", "time.samples=401", "initial.gamma=1.82",
                          "initial.theta=pi"};
    struct cl_scene sb, su;
    struct cl_run_result rb, ru;
    if (load(&sb, "builtin.ini", sets, 12) || load(&su, scene_user, sets, 12)) {
        return;
    }
    long nb, nu;
    int cols = 9; /* t, 4 states, work, energy, energy_rel_change, energy_balance_error */
    double *b = run_read(&sb, "work_b", "/trajectory", &nb, cols, &rb);
    double *u = run_read(&su, "work_u", "/trajectory", &nu, cols, &ru);
    if (check_true(b && u && nb == 401 && nu == 401, "401 rows with the work column (%ld, %ld)", nb, nu)) {
        double dw = 0, db = 0, wmax = 0;
        for (long r = 0; r < nb; r++) {
            dw = check_max(dw, fabs(u[r * cols + 5] - b[r * cols + 5]));
            db = check_max(db, fabs(u[r * cols + 8]));
            wmax = check_max(wmax, fabs(b[r * cols + 5]));
        }
        check_true(wmax > 1, "the effects do work (max |W| = %.3g J)", wmax);
        /* W is integrated as a state at rtol 1e-10: the two runs differ by their rounding, amplified as above
         * (5.3e-14 measured) under 1e-10 = rtol; the balance is C rtol, C of order 1 (1.2e-13 J measured): 1e-9 J */
        check_le(dw / wmax, 1e-10, "damping + drive: W equals the built-in's (relative to max |W|)");
        check_le(db, 1e-9, "the scene's balance E - E0 - W stays at the tolerance (J)");
        check_le(fabs(ru.max_balance_error - rb.max_balance_error), 1e-9, "the same max balance error (%.3g, %.3g J)",
                 ru.max_balance_error, rb.max_balance_error);
    }
    free(b);
    free(u);
    cl_scene_free(&sb);
    cl_scene_free(&su);
}

/* The scene's system is separable; leapfrog runs on it (also with gravity and the drive). */
static void test_leapfrog(void)
{
    const char *sets[] = {"integrator.method=leapfrog", "integrator.dt=1e-3", "time.end=10", "time.samples=101",
                          "initial.gamma=1.82", "initial.theta=pi", "effects.gravity=on", "effects.drive=on"};
    for (int eff = 0; eff < 2; eff++) {
        struct cl_scene sb, su;
        struct cl_run_result rb, ru;
        int n = eff ? 8 : 6;
        if (load(&sb, "builtin.ini", sets, n) || load(&su, scene_user, sets, n)) {
            return;
        }
        check_true(su.sys->separable == 1, "system = lagrangian of the spring pendulum is separable");
        long nb, nu;
        int cols = 7; /* t, 4 states, energy, its error or change */
        double *b = run_read(&sb, eff ? "lf_be" : "lf_b", "/trajectory", &nb, cols, &rb);
        double *u = run_read(&su, eff ? "lf_ue" : "lf_u", "/trajectory", &nu, cols, &ru);
        if (check_true(b && u && nb == 101 && nu == 101, "leapfrog runs on both (%ld, %ld rows)", nb, nu)) {
            double d = 0;
            for (long r = 0; r < nb; r++) {
                for (int c = 1; c <= 4; c++) {
                    d = check_max(d, fabs(u[r * cols + c] - b[r * cols + c]));
                }
            }
            /* fixed steps, the same sequence: only the right-hand sides' rounding differs, 1e4 steps x ~1e-15 with
             * the regular orbit's linear growth (2.3e-13 measured); 1e-11 */
            check_le(d, 1e-11, "leapfrog dt = 1e-3, 10 s%s: the scene's trajectory equals the built-in's",
                     eff ? " (gravity and drive on)" : "");
        }
        free(b);
        free(u);
        cl_scene_free(&sb);
        cl_scene_free(&su);
    }
}

/* The printer's signs: sums that it writes as -(-s) (either of s and -s is one of them) in odd
 * and even powers, as factors and divisors, against the same formulas in C. */
static void test_printer(void)
{
    static const char text[] = "system = ode\n[equations]\n"
                               "x = (x - 2*y)^3 + (2*y - x)^2*z - 3/(x - z)^3\n"
                               "y = (2*y - x)^3*(z - y) / (y - z - 4) + sqrt((z - x)^2 + 1)\n"
                               "z = -(x - y)*(y - x)^5 + (z - 2*x)^(-1) - (2*x - z)^(-2)\n"
                               "u = (y - x)^3\nv = (x - y)^3\n" /* alone: not a term or a factor */
                               "[initial]\nx = 1\ny = 0\nz = 0\nu = 0\nv = 0\n[time]\nend = 1\n";
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    if (cl_scene_load_text(&sc, "printer.ini", text, sizeof text - 1, NULL, 0, &e) != CL_OK) {
        check_true(0, "printer.ini: %s", e.msg);
        return;
    }
    struct cl_model m;
    cl_model_from_scene(&sc, &m);
    double worst = 0;
    for (int trial = 0; trial < 200; trial++) {
        double x = urand(-2, 2), y = urand(-2, 2), z = urand(6, 9), f[5], w[5];
        double y3[5] = {x, y, z, 0, 0};
        w[0] = pow(x - 2 * y, 3) + pow(2 * y - x, 2) * z - 3 / pow(x - z, 3);
        w[1] = pow(2 * y - x, 3) * (z - y) / (y - z - 4) + sqrt(pow(z - x, 2) + 1);
        w[2] = -(x - y) * pow(y - x, 5) + 1 / (z - 2 * x) - 1 / pow(2 * x - z, 2);
        w[3] = pow(y - x, 3);
        w[4] = pow(x - y, 3);
        if (cl_model_rhs(0, y3, f, &m) != 0) {
            check_true(0, "printer.ini: f defined");
            break;
        }
        for (int i = 0; i < 5; i++) {
            worst = check_max(worst, fabs(f[i] - w[i]) / (fabs(w[i]) + 1));
        }
    }
    /* the parsed expressions against the same formulas in C: rounding of a few operations (1.7e-15 measured) */
    check_le(worst, 1e-13, "odd and even powers, factors and divisors of sums of either sign: f equals the C formulas");
    cl_scene_free(&sc);
}

/* A non-diagonal mass matrix (the double pendulum, M q'' = b + Q solved each call) with two
 * effects, a Rayleigh damping and a drive on theta1: f against the closed form, with
 *   M = [[(m1 + m2) l1^2, m2 l1 l2 c], [m2 l1 l2 c, m2 l2^2]], c = cos(theta1 - theta2),
 *   b = (-m2 l1 l2 s w2^2 - (m1 + m2) g l1 sin theta1, m2 l1 l2 s w1^2 - m2 g l2 sin theta2), s = sin(theta1 - theta2),
 *   Q = (-k w1 + A cos(w t), -k w2),
 * to 1e-13 relative (Cramer's rule here, Cholesky there), and J against central differences of f
 * (step 1e-6: truncation ~1e-12, round-off ~1e-10 relative to the row's scale; 1e-7 asked). */
static void test_massmatrix(void)
{
    static const char text[] = "system = lagrangian\n[lagrangian]\ncoordinates = theta1, theta2\n"
                               "V = -(m1 + m2)*g*l1*cos(theta1) - m2*g*l2*cos(theta2)\n"
                               "[mass.bob1]\nm = m1\nx = l1*sin(theta1)\ny = -l1*cos(theta1)\n"
                               "[mass.bob2]\nm = m2\nx = l1*sin(theta1) + l2*sin(theta2)\n"
                               "y = -l1*cos(theta1) - l2*cos(theta2)\n"
                               "[parameters]\nm1 = 1\nm2 = 1\nl1 = 1\nl2 = 1\ng = 9.81\n"
                               "[effect.damping]\nR = 0.5*k*(theta1_dot^2 + theta2_dot^2)\n"
                               "[effect.drive]\nQ.theta1 = A*cos(w*t)\n"
                               "[effects]\ndamping = on\ndrive = on\nk = 0.3\nA = 1.7\nw = 1.3\n"
                               "[initial]\ntheta1 = 1\ntheta2 = 0\n[time]\nend = 1\n";
    struct cl_scene sc;
    struct cl_error e = {CL_OK, ""};
    if (cl_scene_load_text(&sc, "massmatrix.ini", text, sizeof text - 1, NULL, 0, &e) != CL_OK) {
        check_true(0, "massmatrix.ini: %s", e.msg);
        return;
    }
    struct cl_model m;
    cl_model_from_scene(&sc, &m);
    m.with_work = 0; /* the state alone (the scene's effects do work) */
    m.neq = 4;
    double wf = 0, wj = 0;
    check_true(m.n_active == 2, "two effects on (%d)", m.n_active);
    for (int trial = 0; trial < 200 && m.n_active == 2; trial++) {
        double m1 = urand(0.5, 3), m2 = urand(0.5, 3), l1 = urand(0.5, 2), l2 = urand(0.5, 2), g = urand(5, 12);
        double p[5] = {m1, m2, l1, l2, g}, k = urand(0.1, 2), A = urand(0.1, 3), w = urand(0.5, 3);
        memcpy(m.p, p, sizeof p);
        int kd = strcmp(m.active[0]->name, "damping") == 0 ? 0 : 1;
        m.q[kd][0] = k;
        m.q[1 - kd][0] = strcmp(m.active[1 - kd]->params[0].name, "A") == 0 ? A : w;
        m.q[1 - kd][1] = strcmp(m.active[1 - kd]->params[0].name, "A") == 0 ? w : A;
        double y[4] = {urand(-3, 3), urand(-3, 3), urand(-3, 3), urand(-3, 3)}, t = urand(0, 20), f[4], J[16];
        double c = cos(y[0] - y[2]), s = sin(y[0] - y[2]);
        double M11 = (m1 + m2) * l1 * l1, M12 = m2 * l1 * l2 * c, M22 = m2 * l2 * l2, det = M11 * M22 - M12 * M12;
        double r1 = -m2 * l1 * l2 * s * y[3] * y[3] - (m1 + m2) * g * l1 * sin(y[0]) - k * y[1] + A * cos(w * t);
        double r2 = m2 * l1 * l2 * s * y[1] * y[1] - m2 * g * l2 * sin(y[2]) - k * y[3];
        double a[2] = {(M22 * r1 - M12 * r2) / det, (M11 * r2 - M12 * r1) / det};
        if (cl_model_rhs(t, y, f, &m) != 0 || cl_model_jac(t, y, J, &m) != 0) {
            check_true(0, "f and J defined");
            break;
        }
        double sf = fabs(a[0]) + fabs(a[1]) + fabs(y[1]) + fabs(y[3]);
        wf = check_max(wf, fmax(fmax(fabs(f[0] - y[1]), fabs(f[2] - y[3])), fmax(fabs(f[1] - a[0]), fabs(f[3] - a[1]))) / sf);
        for (int j = 0; j < 4; j++) {
            double yp[4], ym[4], fp[4], fm[4], h = 1e-6;
            memcpy(yp, y, sizeof yp);
            memcpy(ym, y, sizeof ym);
            yp[j] += h;
            ym[j] -= h;
            cl_model_rhs(t, yp, fp, &m);
            cl_model_rhs(t, ym, fm, &m);
            for (int i = 0; i < 4; i++) {
                double sj = 1.0;
                for (int q = 0; q < 4; q++) {
                    sj = fmax(sj, fabs(J[i * 4 + q]));
                }
                wj = check_max(wj, fabs(J[i * 4 + j] - (fp[i] - fm[i]) / (2 * h)) / sj);
            }
        }
    }
    check_le(wf, 1e-13, "non-diagonal mass matrix with damping and drive: f = M^-1 (b + Q), 200 random states");
    check_le(wj, 1e-7, "non-diagonal mass matrix with damping and drive: J equals the differences of f");
    cl_scene_free(&sc);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_user_system SOURCE_DIR\n");
        return 2;
    }
    snprintf(scene_user, sizeof scene_user, "%s/data/scenes/lagrangian_spring_pendulum.ini", argv[1]);
    snprintf(scene_fig38, sizeof scene_fig38, "%s/data/scenes/fig3_8_section_gamma1_4.ini", argv[1]);
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 2;
    }
    char cache[600], builtin[600];
    snprintf(cache, sizeof cache, "%s/cache", dir);
    setenv("XDG_CACHE_HOME", cache, 1);
    /* the built-in with the same defaults as the scene (time.end given by each test) */
    snprintf(builtin, sizeof builtin, "%s/builtin.ini", dir);
    FILE *f = fopen(builtin, "w");
    if (!f || fputs("system = spring_pendulum\n[time]\nend = 40\n", f) < 0 || fclose(f) != 0) {
        perror(builtin);
        return 2;
    }
    if (chdir(dir) != 0) {
        perror(dir);
        return 2;
    }
    srand(2385);
    test_printer();
    test_massmatrix();
    test_functions();
    test_trajectory();
    test_section();
    test_work();
    test_leapfrog();
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) {
        printf("cannot remove %s\n", dir);
    }
    return check_summary();
}
