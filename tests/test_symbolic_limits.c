/* test_symbolic_limits.c - cl_sym_derive (src/system/user/symbolic.cc) on trees the parser would refuse:
 * a number that is not finite (1e999 read past cl_expr_parse) is refused, never converted to an
 * integer (undefined behaviour; on x86-64 it became -1024); and cl_expr_parse itself refuses the
 * literal, naming it; and cl_compiled_load refuses generated C beyond CL_CC_MAX_C without compiling it. */
#include "chaoslab.h"
#include "run.h"
#include "system/user/compiled.h"
#include "system/user/symbolic.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int fails;

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    /* x' = inf * x: the tree as a parser without the check would give it */
    struct cl_expr_node nodes[3] = {
        {CL_EX_NUM, -1, -1, INFINITY, 0}, {CL_EX_VAR, -1, -1, 0.0, 0}, {CL_EX_MUL, 0, 1, 0.0, 0}};
    struct cl_sym_name names[1] = {{"x", CL_SYM_STATE, 0, 0}};
    struct cl_sym_system s;
    memset(&s, 0, sizeof s);
    s.kind = CL_SYM_ODE;
    s.dim = 1;
    s.nnames = 1;
    s.names = names;
    s.rhs[0] = (struct cl_sym_expr){nodes, 2};
    s.energy.root = s.L.root = s.T.root = s.V.root = -1;
    struct cl_sym_result r;
    char why[300] = "";
    int rc = cl_sym_derive(&s, &r, why, sizeof why);
    if (rc == 0) {
        printf("FAIL: x' = inf*x derived: %s\n", r.show);
        fails++;
        cl_sym_result_free(&r);
    } else if (!strstr(why, "a number is not finite")) {
        printf("FAIL: x' = inf*x: '%s' (want 'a number is not finite')\n", why);
        fails++;
    } else {
        printf("PASS: x' = inf*x refused: %s\n", why);
    }
    nodes[0].num = -INFINITY;
    rc = cl_sym_derive(&s, &r, why, sizeof why);
    if (rc == 0 || !strstr(why, "not finite")) {
        printf("FAIL: x' = -inf*x: rc %d '%s'\n", rc, rc == 0 ? r.show : why);
        fails++;
        if (rc == 0) {
            cl_sym_result_free(&r);
        }
    } else {
        printf("PASS: x' = -inf*x refused\n");
    }
    /* the parser refuses the literal, naming it and its column */
    const char *nm[1] = {"x"};
    struct cl_expr_node t[16];
    int root;
    char unknown[32];
    rc = cl_expr_parse("2 - 1e999*x", nm, 1, t, 16, &root, unknown, sizeof unknown, why, sizeof why);
    if (rc != -1 || !strstr(why, "number 1e999 is not finite") || !strstr(why, "at column 5")) {
        printf("FAIL: cl_expr_parse('2 - 1e999*x'): rc %d '%s'\n", rc, why);
        fails++;
    } else {
        printf("PASS: cl_expr_parse refuses 1e999: %s\n", why);
    }
    /* C one byte over the cap: refused with its size before the compiler (here one that always fails, so
     * a missing check shows as the compiler's failure) or the cache is touched */
    size_t big = CL_CC_MAX_C + 1;
    char *src = malloc(big + 1), cache[] = "/tmp/test_symbolic_limits.XXXXXX";
    if (!src || !mkdtemp(cache)) {
        printf("FAIL: no memory or scratch folder\n");
        return fails + 1;
    }
    memset(src, ' ', big);
    memcpy(src, "/*", 2);
    memcpy(src + big - 2, "*/", 2);
    src[big] = '\0';
    setenv("XDG_CACHE_HOME", cache, 1);
    setenv("CHAOSLAB_CC", "/bin/false", 1);
    struct cl_compiled c;
    struct cl_error e = {CL_OK, ""};
    enum cl_status st = cl_compiled_load(src, &c, &e);
    if (st != CL_ERR_SCENE || !strstr(e.msg, "too large to compile: 8.0 MB of C (at most 8 MB)")) {
        printf("FAIL: %zu bytes of C: status %d '%s'\n", big, (int)st, e.msg);
        fails++;
        if (st == CL_OK) {
            cl_compiled_close(&c);
        }
    } else {
        printf("PASS: %zu bytes of C refused: %s\n", big, e.msg);
    }
    free(src);
    if (rmdir(cache) != 0) { /* still empty: the refusal came before the cache was made */
        printf("FAIL: the refused C left something in %s\n", cache);
        fails++;
    }
    printf("%d failure(s)\n", fails);
    return fails;
}
