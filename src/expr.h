/* expr.h - expressions with named variables: evaluation, linear forms and trees (expr.c). */
#ifndef CL_EXPR_H
#define CL_EXPR_H

#include "chaoslab.h"

/* The same with n named variables names[i] = values[i] (they shadow pi, e and the functions'
 * names); an unknown name's message lists them. */
int cl_expr_eval_vars(const char *text, const char *const *names, const double *values, int n, double *out,
                      char *why, size_t why_len);
/* cl_expr_eval_vars, with a value that is not real told apart: 0 and *out; -1 on a syntax error or an
 * unknown name (why as cl_expr_eval_vars); -2 when the value has no finite real value at these values:
 * why says the first operation that has none, with its operands ("sqrt of -0.0123", "log of 0",
 * "division by zero (1/0)", "(-8)^0.333333: a negative number to a fractional power", "exp of 800
 * overflows"). */
int cl_expr_eval_real(const char *text, const char *const *names, const double *values, int n, double *out,
                      char *why, size_t why_len);
/* text as a linear form c + sum a[i] names[i] (n <= CL_MAX_DIM), exactly: the coefficients by
 * forward differentiation, c its value with every variable 0 (either may be non-finite: the
 * caller checks). Returns 0; -1 on a syntax error (why); -2 when text is not linear in the
 * variables: term[term_len] is its first top-level term that is not, why says so; -3 when it
 * uses an unknown name: term is that name, why says so. */
int cl_expr_linear(const char *text, const char *const *names, int n, double *a, double *c, char *term,
                   size_t term_len, char *why, size_t why_len);

/* An expression as a tree (cl_expr_parse), for the computer algebra of scene-defined systems
 * (symbolic.cc): nodes in an array, children before parents. */
enum cl_expr_op {
    CL_EX_NUM, CL_EX_VAR, CL_EX_PI, CL_EX_E,             /* leaves: num; variable names[ix]; pi; e */
    CL_EX_ADD, CL_EX_SUB, CL_EX_MUL, CL_EX_DIV, CL_EX_POW, /* a op b */
    CL_EX_NEG,                                           /* -a */
    CL_EX_FUN                                            /* function ix of sqrt sin cos tan exp log abs, of a */
};
struct cl_expr_node {
    enum cl_expr_op op;
    int a, b;   /* children (node indices), -1 where none */
    double num; /* CL_EX_NUM: the number as read */
    int ix;     /* CL_EX_VAR: index into names; CL_EX_FUN: function index */
};
/* Parse text (the language of cl_expr_eval_vars) into at most max_nodes nodes of tree, *root the
 * top one. Returns the node count; -1 on a syntax error (why, with the column); -3 for an
 * unknown name (unknown[unknown_len] is the name, why says where). */
int cl_expr_parse(const char *text, const char *const *names, int n, struct cl_expr_node *tree, int max_nodes,
                  int *root, char *unknown, size_t unknown_len, char *why, size_t why_len);

#endif /* CL_EXPR_H */
