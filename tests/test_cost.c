/* test_cost.c - what a run will write, estimated before it starts (cost.c), against the files
 * real runs write: every dataset's rows (exact where the estimate says exact, an upper bound where
 * it says "at most"; crossings are set from the run, as they are not known in advance) and the
 * file's size within 10 %. The data part of the size is exact (whole chunks, as h5stat's "Raw
 * data"); the margin is the metadata model's (9 kB + 4 kB per dataset + the provenance strings,
 * measured 11-18 kB beyond the strings), a few kB, which is under 10 % of files from 30 kB up.
 * Scenes: a trajectory (with and without a transient), a Poincare section, a stroboscopic
 * section, Lyapunov exponents (counted after a transient; a history thinned to a log-spaced subset), chaos
 * indicators with their series over a sweep of two keys, a Lyapunov sweep, a sensitivity sweep, a
 * bifurcation sweep, a sweep whose members' stroboscopic period differs. Usage: test_cost SCENES_DIR TMPDIR */
#include "run.h"
#include "check.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Rows of dataset ds in file path (-1: none). */
static double rows_of(const char *path, const char *ds)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    double n = -1;
    if (f >= 0 && H5Lexists(f, ds, H5P_DEFAULT) > 0) {
        hid_t d = H5Dopen2(f, ds, H5P_DEFAULT), sp = H5Dget_space(d);
        hsize_t dims[2] = {0, 0};
        if (sp >= 0 && H5Sget_simple_extent_dims(sp, dims, NULL) == 2) {
            n = (double)dims[0];
        }
        H5Sclose(sp);
        H5Dclose(d);
    }
    if (f >= 0) {
        H5Fclose(f);
    }
    return n;
}

/* Estimate scene (with sets) into tmp/name.h5, run it, hold the estimate against the file. */
static void case_run(const char *scenes, const char *tmp, const char *scene, const char *name,
                     const char *const *sets, int nsets)
{
    char path[1024], out[1024];
    struct cl_scene *sc = calloc(1, sizeof *sc);
    struct cl_cost *c = calloc(1, sizeof *c);
    struct cl_run_result *r = calloc(1, sizeof *r);
    struct cl_error e = {CL_OK, ""};
    snprintf(path, sizeof path, "%s/%s", scenes, scene);
    snprintf(out, sizeof out, "%s/%s.h5", tmp, name);
    struct cl_run_opts o = {.out_path = out, .repeats = 1, .threads = 2};
    if (!sc || !c || !r || !check_true(cl_scene_load(sc, path, sets, nsets, &e) == CL_OK, "%s: load: %s", name, e.msg)) {
        goto end;
    }
    if (!check_true(cl_cost_scene(sc, &o, c, &e) == CL_OK, "%s: estimate: %s", name, e.msg) ||
        !check_true(cl_run_scene(sc, &o, r, &e) == CL_OK, "%s: run: %s", name, e.msg)) {
        cl_scene_free(sc);
        goto end;
    }
    double before = c->file;
    for (int t = 0; t < c->ntab; t++) {
        const struct cl_cost_table *T = &c->tab[t];
        if (!T->dataset) {
            continue;
        }
        double got = rows_of(out, T->dataset), want = T->rows;
        if (T->kind == CL_COST_EXACT) {
            check_true(got == want, "%s: %s has %.0f rows, estimated exactly %.0f (%s)", name, T->dataset, got, want,
                       T->why);
        } else if (T->kind == CL_COST_AT_MOST) {
            check_true(got >= 0 && got <= want && got >= 0.99 * want, "%s: %s has %.0f rows, estimated at most %.0f "
                       "(and within 1 %%: %s)", name, T->dataset, got, want, T->why);
        } else {
            check_true(got >= 0, "%s: %s (rows not known in advance: %.0f in the file)", name, T->dataset, got);
            cl_cost_set_rows(c, T->dataset, got);
        }
    }
    struct stat st;
    double size = stat(out, &st) == 0 ? (double)st.st_size : -1;
    /* 10 %: src/cost.c's size model takes its metadata from measured ranges (11-13 kB, 16-18 kB), +-1 kB of
     * files as small as ~20 kB (+-2.1 % at the worst measured) */
    check_rel(c->file, size, 0.10, "%s: file %.0f bytes, estimated %.0f (%.0f before the crossings were known), "
              "%+.1f %%", name, size, c->file, before, 100 * (c->file - size) / size);
    /* the metadata model's margin: a few kB (9 kB + 3.5 kB per dataset fitted to 11-18 kB), 0.1 % of the chunks' index */
    check_abs(c->file, size, 3000 + 1e-3 * size, "%s: estimate within 3 kB + 0.1 %% of the file", name);
    printf("size: %s", scene); /* for dev/readme-numbers */
    for (int i = 0; i < nsets; i++) {
        printf(" --set %s", sets[i]);
    }
    printf(" | %.0f | %.0f\n", size, c->file);
    cl_scene_free(sc);
end:
    free(sc);
    free(c);
    free(r);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_cost SCENES_DIR TMPDIR\n");
        return 2;
    }
    const char *S = argv[1], *T = argv[2];
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    case_run(S, T, "fig2_6_dop853_precise.ini", "trajectory", NULL, 0);
    {
        const char *s[] = {"time.samples=123457", "time.transient=12.5%"};
        case_run(S, T, "fig2_6_dop853_precise.ini", "trajectory_transient", s, 2);
    }
    {
        const char *s[] = {"time.end=3000"};
        case_run(S, T, "fig3_9_section_gamma3_1.ini", "section", s, 1);
    }
    {
        const char *s[] = {"time.end=3000", "time.transient=10%"};
        case_run(S, T, "driven_pendulum_strobe.ini", "strobe", s, 2);
    }
    {
        const char *s[] = {"time.end=1000", "time.transient=100"};
        case_run(S, T, "fig3_6_convergence.ini", "lyapunov", s, 2);
    }
    {
        const char *s[] = {"time.end=300", "lyapunov.tau=0.01"}; /* 30000 re-orthonormalisations: thinned */
        case_run(S, T, "fig3_6_convergence.ini", "lyapunov_thinned", s, 2);
    }
    {
        const char *s[] = {"time.end=50"};
        case_run(S, T, "fig3_6_mle_sweep.ini", "lyapunov_sweep", s, 1);
    }
    {
        const char *s[] = {"time.end=40", "chaos.series=on", "chaos.tau=0.7", "initial.gamma=range(0.05, 3.1, 0.5)",
                           "initial.theta=[3.0, 3.5]"};
        case_run(S, T, "megno_map.ini", "chaos_sweep", s, 5);
    }
    case_run(S, T, "fig3_2_sensitivity.ini", "sensitivity", NULL, 0);
    case_run(S, T, "fig3_10_bifurcation.ini", "bifurcation_sweep", NULL, 0);
    {
        /* a swept key that changes the rows: section.period = 2*pi/drive_omega */
        const char *s[] = {"time.end=500", "effects.drive_omega=[0.5, 2/3, 1.234]"};
        case_run(S, T, "driven_pendulum_strobe.ini", "strobe_sweep", s, 2);
    }
    {
        /* verify.on: /verify at the outputs, /verify_crossings (crossings), /verify_lyapunov */
        const char *s[] = {"time.end=300", "verify.on=on", "lyapunov.exponents=2"};
        case_run(S, T, "fig3_9_section_gamma3_1.ini", "verify", s, 3);
    }
    return check_summary();
}
