/* check.h - minimal test helpers in the style of GSL's gsl_test: each check prints a PASS or
 * FAIL line with its context; main returns check_summary(): 0 when every check passed, 1 when any
 * failed (the count is printed; an exit status would wrap at 256). */
#ifndef CL_CHECK_H
#define CL_CHECK_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int check_failures = 0;

/* Line-buffered stdout: the PASS/FAIL lines before a crash or a ctest timeout still reach the log. */
__attribute__((constructor, unused)) static void check_line_buffered(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
}

static void check_report(int ok, const char *fmt, va_list ap)
{
    printf("%s: ", ok ? "PASS" : "FAIL");
    vprintf(fmt, ap);
    printf("\n");
    if (!ok) {
        check_failures++;
    }
}

/* |got - want| <= tol * |want| */
__attribute__((format(printf, 4, 5), unused)) static int check_rel(double got, double want, double tol,
                                                           const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok = fabs(got - want) <= tol * fabs(want) && isfinite(got);
    printf("[got %.10g, want %.10g, rel tol %.2g] ", got, want, tol);
    check_report(ok, fmt, ap);
    va_end(ap);
    return ok;
}

/* |got - want| <= tol */
__attribute__((format(printf, 4, 5), unused)) static int check_abs(double got, double want, double tol,
                                                           const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok = fabs(got - want) <= tol && isfinite(got);
    printf("[got %.10g, want %.10g, abs tol %.2g] ", got, want, tol);
    check_report(ok, fmt, ap);
    va_end(ap);
    return ok;
}

/* got <= bound */
__attribute__((format(printf, 3, 4), unused)) static int check_le(double got, double bound, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok = got <= bound && !isnan(got);
    printf("[got %.4g, bound %.4g] ", got, bound);
    check_report(ok, fmt, ap);
    va_end(ap);
    return ok;
}

__attribute__((format(printf, 2, 3), unused)) static int check_true(int cond, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    check_report(cond, fmt, ap);
    va_end(ap);
    return cond;
}

/* max(a, b), but NaN when either is NaN: fmax() drops a NaN argument, so a running maximum built
 * with it would pass a bound however many NaNs it saw. */
__attribute__((unused)) static double check_max(double a, double b)
{
    return isnan(a) || isnan(b) ? NAN : fmax(a, b);
}

static int check_summary(void)
{
    printf("%d failure(s)\n", check_failures);
    return check_failures ? 1 : 0;
}

#endif
