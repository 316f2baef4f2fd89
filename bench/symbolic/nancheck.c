/* nancheck.c - the check chaoslab relies on before writing a state (a probe for bench/bench-symbolic):
 * compiled with the generated code's flags, it must still see NaN and inf. */
#include <math.h>

int isbad(double x);

int isbad(double x)
{
    return isnan(x) || !isfinite(x);
}
