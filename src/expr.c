/* expr.c - constant expressions in scene values: "pi", "3*pi/4", "1e-10", "2^-20", "sqrt(2)/2".
 * Recursive descent over the grammar
 *   expr := term (('+'|'-') term)*      term := unary (('*'|'/') unary)*
 *   unary := ('+'|'-') unary | power    power := atom ('^' unary)?      (right-associative)
 *   atom := number | name | name '(' expr ')' | '(' expr ')'
 * The whole text must be consumed; the result must be finite. */
#include "chaoslab.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct parser {
    const char *s;   /* current position */
    const char *start;
    char *why;
    size_t why_len;
    int failed;
    int depth;       /* nesting depth, bounded so hostile input cannot exhaust the stack */
};

#define EXPR_MAX_DEPTH 64

static double parse_expr(struct parser *p);

static void fail(struct parser *p, const char *what)
{
    if (!p->failed) {
        snprintf(p->why, p->why_len, "%s at column %d", what, (int)(p->s - p->start) + 1);
        p->failed = 1;
    }
}

static void skip_ws(struct parser *p)
{
    while (*p->s == ' ' || *p->s == '\t') {
        p->s++;
    }
}

static const struct {
    const char *name;
    double (*fn)(double);
} functions[] = {
    {"sqrt", sqrt}, {"sin", sin}, {"cos", cos}, {"tan", tan},
    {"exp", exp},   {"log", log}, {"abs", fabs}, {NULL, NULL},
};

/* Parse "expr )" after an opening parenthesis. */
static double parse_group(struct parser *p)
{
    double v = parse_expr(p);
    skip_ws(p);
    if (*p->s != ')') {
        fail(p, "missing ')'");
        return 0;
    }
    p->s++;
    return v;
}

static double parse_atom(struct parser *p)
{
    skip_ws(p);
    if (*p->s == '(') {
        p->s++;
        return parse_group(p);
    }
    if (isdigit((unsigned char)*p->s) || *p->s == '.') {
        char *end;
        double v = strtod(p->s, &end);
        if (end == p->s) {
            fail(p, "bad number");
            return 0;
        }
        p->s = end;
        return v;
    }
    if (isalpha((unsigned char)*p->s) || *p->s == '_') {
        const char *b = p->s;
        while (isalnum((unsigned char)*p->s) || *p->s == '_') {
            p->s++;
        }
        size_t n = (size_t)(p->s - b);
        if (n == 2 && strncmp(b, "pi", 2) == 0) {
            return M_PI;
        }
        if (n == 1 && *b == 'e') {
            return M_E;
        }
        for (int i = 0; functions[i].name; i++) {
            if (strlen(functions[i].name) == n && strncmp(b, functions[i].name, n) == 0) {
                skip_ws(p);
                if (*p->s != '(') {
                    fail(p, "expected '(' after function name");
                    return 0;
                }
                p->s++;
                return functions[i].fn(parse_group(p));
            }
        }
        p->s = b;
        fail(p, "unknown name (known: pi, e, sqrt, sin, cos, tan, exp, log, abs)");
        return 0;
    }
    fail(p, *p->s ? "unexpected character" : "unexpected end");
    return 0;
}

static double parse_unary(struct parser *p);

static double parse_power(struct parser *p)
{
    double base = parse_atom(p);
    skip_ws(p);
    if (*p->s == '^') {
        p->s++;
        double ex = parse_unary(p);
        return pow(base, ex);
    }
    return base;
}

static double parse_unary(struct parser *p)
{
    skip_ws(p);
    if (++p->depth > EXPR_MAX_DEPTH) {
        fail(p, "expression nested too deeply");
        return 0;
    }
    double v;
    if (*p->s == '-') {
        p->s++;
        v = -parse_unary(p);
    } else if (*p->s == '+') {
        p->s++;
        v = parse_unary(p);
    } else {
        v = parse_power(p);
    }
    p->depth--;
    return v;
}

static double parse_term(struct parser *p)
{
    double v = parse_unary(p);
    for (;;) {
        skip_ws(p);
        if (p->failed) {
            return v;
        }
        if (*p->s == '*') {
            p->s++;
            v *= parse_unary(p);
        } else if (*p->s == '/') {
            p->s++;
            v /= parse_unary(p);
        } else {
            return v;
        }
    }
}

static double parse_expr(struct parser *p)
{
    if (++p->depth > EXPR_MAX_DEPTH) {
        fail(p, "expression nested too deeply");
        return 0;
    }
    double v = parse_term(p);
    for (;;) {
        skip_ws(p);
        if (p->failed) {
            break;
        }
        if (*p->s == '+') {
            p->s++;
            v += parse_term(p);
        } else if (*p->s == '-') {
            p->s++;
            v -= parse_term(p);
        } else {
            break;
        }
    }
    p->depth--;
    return v;
}

int cl_expr_eval(const char *text, double *out, char *why, size_t why_len)
{
    struct parser p = {text, text, why, why_len, 0, 0};
    skip_ws(&p);
    if (!*p.s) {
        snprintf(why, why_len, "empty value");
        return -1;
    }
    double v = parse_expr(&p);
    skip_ws(&p);
    if (!p.failed && *p.s) {
        fail(&p, "unexpected trailing text");
    }
    if (p.failed) {
        return -1;
    }
    if (!isfinite(v)) {
        snprintf(why, why_len, "value is not finite (%g)", v);
        return -1;
    }
    *out = v;
    return 0;
}
