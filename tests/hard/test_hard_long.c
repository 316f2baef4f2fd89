/* test_hard_long.c (ctest labels "hard" and "long") - a 1e5 s chaotic section run: peak memory
 * grows less than the extra crossings would take (they stream to the file), the crossing rate the same, and the energy drift
 * within the bound the tolerance gives: each accepted step's local error is below rtol in the
 * WRMS norm, the energy is smooth with |grad E| |x| / |E| of order 1 here, so after N steps
 * |dE/E0| <= N rtol (errors of one sign: the worst case). */
#include "chaoslab.h"
#include "run.h"
#include "../check.h"
#include "../runscene.h"

int main(void)
{
    char dir[] = "/tmp/cl_test_hard_long_XXXXXX";
    if (!mkdtemp(dir)) {
        return 1;
    }
    const double rtol = 1e-10;
    struct child_result a, b;
    char text[512];
    snprintf(text, sizeof text, "[initial]\ngamma = 3.1\ntheta = pi\n[integrator]\nrtol = %g\natol = %g\n"
                                "[time]\nend = 1e4\n[section]\nsurface = gamma = 0\n", rtol, rtol);
    long ra = child_peak_rss(dir, "long4", text, &a);
    snprintf(text, sizeof text, "[initial]\ngamma = 3.1\ntheta = pi\n[integrator]\nrtol = %g\natol = %g\n"
                                "[time]\nend = 1e5\n[section]\nsurface = gamma = 0\n", rtol, rtol);
    long rb = child_peak_rss(dir, "long5", text, &b);
    printf("1e4 s: %ld crossings, %ld steps, peak RSS %ld KiB, max |dE/E0| %.3e\n", a.section_rows, a.steps, ra,
           a.max_energy_error);
    printf("1e5 s: %ld crossings, %ld steps, peak RSS %ld KiB, max |dE/E0| %.3e (bound N rtol = %.2e)\n",
           b.section_rows, b.steps, rb, b.max_energy_error, b.steps * rtol);
    check_true(a.ok && b.ok && b.section_rows > 5 * a.section_rows, "both runs complete; the long one records %ld crossings",
               b.section_rows);
    /* Held in memory, the extra crossings (6 doubles each) would grow the peak RSS by at least
     * their size (up to twice with doubling buffers); streamed, by HDF5's chunk index and caches
     * only (measured 0.4 of it): at most 3/4 of that size. */
    double extra_kib = (double)(b.section_rows - a.section_rows) * 6 * 8 / 1024.0;
    check_le((double)(rb - ra), 0.75 * extra_kib, "peak RSS at 1e5 s grows by less than 3/4 of the extra crossings' "
             "size (%.0f KiB): they stream to the file", extra_kib);
    check_le(b.max_energy_error, b.steps * rtol, "energy drift over 1e5 s within N rtol");
    /* On one chaotic orbit the number of crossings grows with the time: the crossing rate of
     * gamma = 0 is an average over the chaotic sea, the same over both spans to the statistical
     * error of ~5000 returns (1/sqrt(5000) = 1.4 %; sticky episodes near islands correlate the
     * returns and widen that a few times): 10 %. */
    check_rel((double)b.section_rows / (double)a.section_rows, 10.0, 0.1,
              "crossings per second the same over 1e4 s and 1e5 s (ratio of counts)");
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) {
        printf("could not remove %s\n", dir);
    }
    return check_summary();
}
