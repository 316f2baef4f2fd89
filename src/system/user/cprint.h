/* cprint.h - GiNaC expressions printed as C text, in a canonical form with common subexpressions
 * (cprint.cc), and for people in the expression language. Generic (C++): it knows GiNaC, not the
 * systems; symbolic.cc prints the generated code with it.
 *
 * GiNaC orders the operands of sums and products by hashes seeded from addresses; the text here
 * depends on the mathematics alone, so the same expressions give the same text in every process
 * (the compiled-code cache's key is its hash). */
#ifndef CL_CPRINT_H
#define CL_CPRINT_H

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

/* What cannot be printed (a complex or non-finite number, a function C lacks), thrown by the two
 * functions below. internal: a symbol without a C spelling (the caller's omission). */
struct cl_cprint_error {
    std::string what;
    bool internal = false;
};

/* Each symbol's C spelling ("y[2]", "t"). */
using cl_cprint_names = std::map<GiNaC::ex, std::string, GiNaC::ex_is_less>;

/* One output of a function: lhs = value (lhs "f[0]" or a declaration "double E"). */
struct cl_cprint_output {
    std::string lhs;
    GiNaC::ex value;
};

/* One C function: sig, then "{", the temporaries, each "lhs = value;" (add: "lhs += value;", zero
 * values skipped), tail, "}" and a blank line. Symbols are printed by c. */
std::string cl_cprint_function(const cl_cprint_names &c, const std::string &sig,
                               const std::vector<cl_cprint_output> &outs, bool add, const std::string &tail);
/* e for people: symbols by their own names, 1/2*m*v^2, sqrt(...), fractions p/q up to 6 digits. */
std::string cl_cprint_readable(const GiNaC::ex &e);

#endif
