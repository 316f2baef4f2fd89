/* expr.c - constant expressions in scene values: "pi", "3*pi/4", "1e-10", "2^-20", "sqrt(2)/2",
 * and the same with named variables ("2*gamma - theta/2").
 * Recursive descent over the grammar
 *   expr := term (('+'|'-') term)*      term := unary (('*'|'/') unary)*
 *   unary := ('+'|'-') unary | power    power := atom ('^' unary)?      (right-associative)
 *   atom := number | name | name '(' expr ')' | '(' expr ')'
 * The whole text must be consumed; the result must be finite.
 *
 * Linear forms (cl_expr_linear): every value carries, besides its number, its derivatives with
 * respect to the variables and the set of variables it depends on (forward differentiation).
 * A product of two dependent values, a division by one, a power or a function of one is not
 * linear; otherwise the derivatives are the exact coefficients, computed by the same operations
 * as by hand (2*gamma/3 -> 2/3), so no tolerance is needed. */
#include "expr.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct val {
    double v;             /* the value (variables at their values; linear forms: at 0) */
    double d[CL_MAX_DIM]; /* linear forms: d v / d var_k, for k in dep */
    unsigned dep;         /* bit k: depends on variable k */
    int nonlinear;        /* 1: not linear in the variables */
    int node;             /* tree mode (cl_expr_parse): its node, or -1 */
};

struct parser {
    const char *s;   /* current position */
    const char *start;
    char *why;
    size_t why_len;
    int failed;
    int depth;       /* nesting depth, bounded so hostile input cannot exhaust the stack */
    const char *const *names; /* n variable names, or NULL */
    const double *values;     /* their values (NULL in linear mode: all 0) */
    int n;
    int nd;          /* derivatives tracked: n in linear mode, else 0 */
    int level;       /* parse_expr nesting: 1 is the top level */
    const char *nl_b, *nl_e; /* the first top-level term that is not linear */
    const char *un_b;        /* the first unknown name, un_n characters (NULL: none) */
    size_t un_n;
    struct cl_expr_node *tree; /* tree mode: the nodes built so far (NULL: no tree) */
    int ntree, max_tree;
    char dom[128];   /* the first operation of finite operands without a finite real value, e.g. "sqrt of -2"
                        ("" = none; cl_expr_eval_real) */
};

#define EXPR_MAX_DEPTH 64

static struct val parse_expr(struct parser *p);

static struct val constant(double v)
{
    struct val r;
    r.v = v;
    r.dep = 0;
    r.nonlinear = 0;
    r.node = -1;
    return r;
}

static void fail(struct parser *p, const char *what);

/* Tree mode: append a node (children a, b: node indices or -1) and return its index; -1 when not
 * building a tree or after a failure. */
static int node(struct parser *p, enum cl_expr_op op, int a, int b, double num, int ix)
{
    if (!p->tree || p->failed) {
        return -1;
    }
    if (p->ntree >= p->max_tree) {
        fail(p, "expression too long");
        return -1;
    }
    p->tree[p->ntree] = (struct cl_expr_node){op, a, b, num, ix};
    return p->ntree++;
}

static void fail(struct parser *p, const char *what)
{
    if (!p->failed) {
        snprintf(p->why, p->why_len, "%s at column %d", what, (int)(p->s - p->start) + 1);
        p->failed = 1;
    }
}

/* An operation of finite operands a (and b) gave r: when r is not finite, note why in p->dom (the first
 * such operation only): sqrt and log of a negative number, log of 0, a division by zero, a negative
 * base to a fractional power, 0 to a negative power, or an overflow. */
static void domain(struct parser *p, const char *op, double a, double b, double r)
{
    char *d = p->dom;
    size_t n = sizeof p->dom;
    if (isfinite(r) || d[0] || p->failed || !isfinite(a) || !isfinite(b)) {
        return;
    }
    if (strcmp(op, "/") == 0 && b == 0) {
        snprintf(d, n, "division by zero (%.6g/0)", a);
    } else if (strcmp(op, "^") == 0 && a < 0 && b != floor(b)) {
        snprintf(d, n, "(%.6g)^%.6g: a negative number to a fractional power", a, b);
    } else if (strcmp(op, "^") == 0 && a == 0) {
        snprintf(d, n, "0^%.6g: 0 to a negative power (division by zero)", b);
    } else if ((strcmp(op, "sqrt") == 0 || strcmp(op, "log") == 0) && a <= 0) {
        snprintf(d, n, "%s of %.6g", op, a);
    } else if (strlen(op) == 1) {
        snprintf(d, n, "%.6g %s %.6g overflows", a, op, b);
    } else {
        snprintf(d, n, "%s of %.6g overflows", op, a);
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
static struct val parse_group(struct parser *p)
{
    struct val v = parse_expr(p);
    skip_ws(p);
    if (*p->s != ')') {
        fail(p, "missing ')'");
        return constant(0);
    }
    p->s++;
    return v;
}

static void unknown_name(struct parser *p)
{
    char known[512];
    size_t k = 0;
    known[0] = '\0';
    for (int i = 0; i < p->n && k < sizeof known; i++) {
        k += (size_t)snprintf(known + k, sizeof known - k, "%s, ", p->names[i]);
    }
    char what[640];
    snprintf(what, sizeof what, "unknown name (known: %spi, e, sqrt, sin, cos, tan, exp, log, abs)", known);
    fail(p, what);
}

static struct val parse_atom(struct parser *p)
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
            return constant(0);
        }
        if (!isfinite(v)) { /* 1e999, 0x1p99999, 400 digits: strtod gives inf, which would be taken for a number */
            char what[96];
            int len = (int)(end - p->s);
            snprintf(what, sizeof what, "number %.*s%s is not finite (beyond the range of a double)", len > 24 ? 24 : len,
                     p->s, len > 24 ? "…" : "");
            fail(p, what);
            return constant(0);
        }
        p->s = end;
        struct val r = constant(v);
        r.node = node(p, CL_EX_NUM, -1, -1, v, 0);
        return r;
    }
    if (isalpha((unsigned char)*p->s) || *p->s == '_') {
        const char *b = p->s;
        while (isalnum((unsigned char)*p->s) || *p->s == '_') {
            p->s++;
        }
        size_t n = (size_t)(p->s - b);
        for (int i = 0; i < p->n; i++) { /* variables first: they may shadow pi, e, ... */
            if (strlen(p->names[i]) == n && strncmp(b, p->names[i], n) == 0) {
                struct val r = constant(p->values ? p->values[i] : 0.0);
                if (p->nd) {
                    for (int k = 0; k < p->nd; k++) {
                        r.d[k] = 0.0;
                    }
                    r.d[i] = 1.0;
                    r.dep = 1u << i;
                }
                r.node = node(p, CL_EX_VAR, -1, -1, 0.0, i);
                return r;
            }
        }
        if (n == 2 && strncmp(b, "pi", 2) == 0) {
            struct val r = constant(M_PI);
            r.node = node(p, CL_EX_PI, -1, -1, M_PI, 0);
            return r;
        }
        if (n == 1 && *b == 'e') {
            struct val r = constant(M_E);
            r.node = node(p, CL_EX_E, -1, -1, M_E, 0);
            return r;
        }
        for (int i = 0; functions[i].name; i++) {
            if (strlen(functions[i].name) == n && strncmp(b, functions[i].name, n) == 0) {
                skip_ws(p);
                if (*p->s != '(') {
                    fail(p, "expected '(' after function name");
                    return constant(0);
                }
                p->s++;
                struct val a = parse_group(p);
                struct val r = constant(functions[i].fn(a.v));
                domain(p, functions[i].name, a.v, 0.0, r.v);
                r.nonlinear = a.nonlinear || a.dep;
                r.node = node(p, CL_EX_FUN, a.node, -1, 0.0, i);
                return r;
            }
        }
        p->s = b;
        if (!p->failed) {
            p->un_b = b;
            p->un_n = n;
        }
        unknown_name(p);
        return constant(0);
    }
    char what[96];
    if (*p->s) {
        snprintf(what, sizeof what, isprint((unsigned char)*p->s) ? "unexpected '%c'" : "unexpected byte 0x%02x",
                 isprint((unsigned char)*p->s) ? *p->s : (unsigned char)*p->s);
    } else {
        snprintf(what, sizeof what, "unexpected end");
    }
    fail(p, what);
    if (p->failed && strlen(p->why) + 60 < p->why_len) {
        strcat(p->why, " (expected a number, a name, a function or '(')");
    }
    return constant(0);
}

static struct val parse_unary(struct parser *p);

static struct val parse_power(struct parser *p)
{
    struct val base = parse_atom(p);
    skip_ws(p);
    if (*p->s == '^') {
        p->s++;
        struct val ex = parse_unary(p);
        struct val r = constant(pow(base.v, ex.v));
        domain(p, "^", base.v, ex.v, r.v);
        r.nonlinear = base.nonlinear || ex.nonlinear || base.dep || ex.dep;
        r.node = node(p, CL_EX_POW, base.node, ex.node, 0.0, 0);
        return r;
    }
    return base;
}

static struct val negate(struct val u, int nd)
{
    u.v = -u.v;
    for (int k = 0; k < nd; k++) {
        if (u.dep & (1u << k)) {
            u.d[k] = -u.d[k];
        }
    }
    return u;
}

static struct val parse_unary(struct parser *p)
{
    skip_ws(p);
    if (++p->depth > EXPR_MAX_DEPTH) {
        fail(p, "expression nested too deeply");
        return constant(0);
    }
    struct val v;
    if (*p->s == '-') {
        p->s++;
        v = negate(parse_unary(p), p->nd);
        v.node = node(p, CL_EX_NEG, v.node, -1, 0.0, 0);
    } else if (*p->s == '+') {
        p->s++;
        v = parse_unary(p);
    } else {
        v = parse_power(p);
    }
    p->depth--;
    return v;
}

/* u * w, or u / w when div; derivatives only where a variable enters. */
static struct val product(struct val u, struct val w, int div, int nd)
{
    struct val r = constant(div ? u.v / w.v : u.v * w.v);
    r.nonlinear = u.nonlinear || w.nonlinear || (u.dep && w.dep) || (div && w.dep);
    r.dep = u.dep | w.dep;
    for (int k = 0; k < nd && !r.nonlinear; k++) {
        unsigned bit = 1u << k;
        r.d[k] = (u.dep & bit) ? (div ? u.d[k] / w.v : u.d[k] * w.v) : (w.dep & bit) ? u.v * w.d[k] : 0.0;
    }
    return r;
}

static struct val sum(struct val u, struct val w, int sub, int nd)
{
    struct val r = constant(sub ? u.v - w.v : u.v + w.v);
    r.nonlinear = u.nonlinear || w.nonlinear;
    r.dep = u.dep | w.dep;
    for (int k = 0; k < nd; k++) {
        double a = (u.dep & (1u << k)) ? u.d[k] : 0.0, b = (w.dep & (1u << k)) ? w.d[k] : 0.0;
        r.d[k] = sub ? a - b : a + b;
    }
    return r;
}

static struct val parse_term(struct parser *p)
{
    struct val v = parse_unary(p);
    for (;;) {
        skip_ws(p);
        if (p->failed) {
            return v;
        }
        if (*p->s == '*') {
            p->s++;
            struct val w = parse_unary(p);
            int a = v.node;
            double x = v.v;
            v = product(v, w, 0, p->nd);
            domain(p, "*", x, w.v, v.v);
            v.node = node(p, CL_EX_MUL, a, w.node, 0.0, 0);
        } else if (*p->s == '/') {
            p->s++;
            struct val w = parse_unary(p);
            int a = v.node;
            double x = v.v;
            v = product(v, w, 1, p->nd);
            domain(p, "/", x, w.v, v.v);
            v.node = node(p, CL_EX_DIV, a, w.node, 0.0, 0);
        } else {
            return v;
        }
    }
}

/* One term of the top level, noting the first one that is not linear. */
static struct val top_term(struct parser *p)
{
    skip_ws(p);
    const char *b = p->s;
    struct val t = parse_term(p);
    if (p->level == 1 && t.nonlinear && !p->nl_b) {
        const char *e = p->s;
        while (e > b && (e[-1] == ' ' || e[-1] == '\t')) {
            e--;
        }
        p->nl_b = b;
        p->nl_e = e;
    }
    return t;
}

static struct val parse_expr(struct parser *p)
{
    if (++p->depth > EXPR_MAX_DEPTH) {
        fail(p, "expression nested too deeply");
        return constant(0);
    }
    p->level++;
    struct val v = top_term(p);
    for (;;) {
        skip_ws(p);
        if (p->failed) {
            break;
        }
        if (*p->s == '+') {
            p->s++;
            struct val w = top_term(p);
            int a = v.node;
            double x = v.v;
            v = sum(v, w, 0, p->nd);
            domain(p, "+", x, w.v, v.v);
            v.node = node(p, CL_EX_ADD, a, w.node, 0.0, 0);
        } else if (*p->s == '-') {
            p->s++;
            struct val w = top_term(p);
            int a = v.node;
            double x = v.v;
            v = sum(v, w, 1, p->nd);
            domain(p, "-", x, w.v, v.v);
            v.node = node(p, CL_EX_SUB, a, w.node, 0.0, 0);
        } else {
            break;
        }
    }
    p->level--;
    p->depth--;
    return v;
}

/* Parse all of text with p set up; -1 with p->why filled on a syntax error. */
static int parse_all(struct parser *p, struct val *out)
{
    skip_ws(p);
    if (!*p->s) {
        snprintf(p->why, p->why_len, "empty value");
        return -1;
    }
    *out = parse_expr(p);
    skip_ws(p);
    if (!p->failed && *p->s) {
        fail(p, "unexpected trailing text");
    }
    return p->failed ? -1 : 0;
}

int cl_expr_eval_vars(const char *text, const char *const *names, const double *values, int n, double *out,
                      char *why, size_t why_len)
{
    struct parser p = {text, text, why, why_len, 0, 0, names, values, n, 0, 0, NULL, NULL, NULL, 0, NULL, 0, 0, ""};
    struct val v;
    if (parse_all(&p, &v) != 0) {
        return -1;
    }
    if (!isfinite(v.v)) {
        snprintf(why, why_len, "value is not finite (%g)", v.v);
        return -1;
    }
    *out = v.v;
    return 0;
}

int cl_expr_eval_real(const char *text, const char *const *names, const double *values, int n, double *out,
                      char *why, size_t why_len)
{
    struct parser p = {text, text, why, why_len, 0, 0, names, values, n, 0, 0, NULL, NULL, NULL, 0, NULL, 0, 0, ""};
    struct val v;
    if (parse_all(&p, &v) != 0) {
        return -1;
    }
    if (!isfinite(v.v)) {
        snprintf(why, why_len, "%s", p.dom[0] ? p.dom : "not finite");
        return -2;
    }
    *out = v.v;
    return 0;
}

int cl_expr_eval(const char *text, double *out, char *why, size_t why_len)
{
    return cl_expr_eval_vars(text, NULL, NULL, 0, out, why, why_len);
}

int cl_expr_linear(const char *text, const char *const *names, int n, double *a, double *c, char *term,
                   size_t term_len, char *why, size_t why_len)
{
    if (n > CL_MAX_DIM) {
        snprintf(why, why_len, "more than %d variables", CL_MAX_DIM);
        return -1;
    }
    struct parser p = {text, text, why, why_len, 0, 0, names, NULL, n, n, 0, NULL, NULL, NULL, 0, NULL, 0, 0, ""};
    struct val v;
    if (parse_all(&p, &v) != 0) {
        if (p.un_b) {
            snprintf(term, term_len, "%.*s", (int)p.un_n, p.un_b);
            return -3;
        }
        return -1;
    }
    if (v.nonlinear) {
        snprintf(term, term_len, "%.*s", (int)(p.nl_e - p.nl_b), p.nl_b);
        snprintf(why, why_len, "term '%s' is not linear", term);
        return -2;
    }
    for (int k = 0; k < n; k++) {
        a[k] = (v.dep & (1u << k)) ? v.d[k] : 0.0;
    }
    *c = v.v;
    return 0;
}

int cl_expr_parse(const char *text, const char *const *names, int n, struct cl_expr_node *tree, int max_nodes,
                  int *root, char *unknown, size_t unknown_len, char *why, size_t why_len)
{
    struct parser p = {text, text, why, why_len, 0, 0, names, NULL, n, 0, 0, NULL, NULL, NULL, 0, tree, 0, max_nodes, ""};
    struct val v;
    if (unknown_len) {
        unknown[0] = '\0';
    }
    if (parse_all(&p, &v) != 0) {
        if (p.un_b) {
            snprintf(unknown, unknown_len, "%.*s", (int)p.un_n, p.un_b);
            return -3;
        }
        return -1;
    }
    *root = v.node;
    return p.ntree;
}

const char *cl_expr_format(double x, char *buf, size_t len)
{
    for (int digits = 15; digits <= 17; digits++) { /* the shortest that reads back as x */
        snprintf(buf, len, "%.*g", digits, x);
        if (strtod(buf, NULL) == x || digits == 17) {
            break;
        }
    }
    return buf;
}
