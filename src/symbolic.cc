/* symbolic.cc - the equations of a scene-defined system, by GiNaC 1.8 (symbolic.h says what is
 * generated). Everything symbolic is GiNaC's: expressions, differentiation, the determinant of
 * the mass matrix. What is written here is the C printing: common subexpressions become
 * temporaries (a subexpression that occurs twice is computed once), integer and half-integer
 * powers become products and sqrt (GCC turns pow(x, 0.5) into sqrt only under -ffast-math,
 * which chaoslab does not use), and every symbol becomes an array element (y[3], p[0]), so no
 * name from a scene ever reaches the C text.
 *
 * Lagrangian (Goldstein, Classical Mechanics, 3rd ed., §1.4-1.5): with p_i = dL/dq_dot_i,
 *   M_ij = d2L/dq_dot_i dq_dot_j,  b_i = dL/dq_i - sum_j d2L/dq_dot_i dq_j q_dot_j - d2L/dq_dot_i dt,
 *   M q'' = b + Q - dR/dq_dot (effects),  E = sum q_dot_i p_i - L (when L does not depend on t).
 * A diagonal M gives q_i'' = b_i / M_ii explicitly, and the Jacobian by differentiation; otherwise
 * the caller solves with M and uses d(M^-1 b) = M^-1 (db - dM M^-1 b). */
#include "symbolic.h"

#include <ginac/ginac.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace GiNaC;

namespace {

struct failure {
    cl_sym_part part;
    int index;
    std::string what;
};

/* The GiNaC symbols of a system and their C spellings. */
struct symtab {
    std::vector<realsymbol> sym;              /* one per cl_sym_system name */
    std::map<ex, std::string, ex_is_less> c;  /* symbol -> "y[2]" */
    realsymbol t;
    std::vector<ex> y;                        /* the state, y[i] */
};

/* An exact rational for a double read from the scene: 0.1 is the double nearest 1/10, so
 * arithmetic on it is exact until the final rounding to double when C is printed. */
ex exact(double v)
{
    if (v == std::floor(v) && std::fabs(v) < 9007199254740992.0) {
        return numeric((long)v);
    }
    int e;
    double m = std::frexp(v, &e); /* v = m 2^e, 0.5 <= |m| < 1 */
    long long im = (long long)std::ldexp(m, 53);
    e -= 53;
    numeric r(im);
    return e >= 0 ? ex(r * pow(numeric(2), e)) : ex(r / pow(numeric(2), -e));
}

ex tree(const cl_sym_expr &x, int node, const symtab &st)
{
    const cl_expr_node &n = x.nodes[node];
    switch (n.op) {
    case CL_EX_NUM: return exact(n.num);
    case CL_EX_VAR: return st.sym[n.ix];
    case CL_EX_PI: return Pi;
    case CL_EX_E: return exp(ex(1));
    case CL_EX_ADD: return tree(x, n.a, st) + tree(x, n.b, st);
    case CL_EX_SUB: return tree(x, n.a, st) - tree(x, n.b, st);
    case CL_EX_MUL: return tree(x, n.a, st) * tree(x, n.b, st);
    case CL_EX_DIV: return tree(x, n.a, st) / tree(x, n.b, st);
    case CL_EX_POW: return pow(tree(x, n.a, st), tree(x, n.b, st));
    case CL_EX_NEG: return -tree(x, n.a, st);
    case CL_EX_FUN: {
        ex a = tree(x, n.a, st);
        switch (n.ix) {
        case 0: return sqrt(a);
        case 1: return sin(a);
        case 2: return cos(a);
        case 3: return tan(a);
        case 4: return exp(a);
        case 5: return log(a);
        default: return abs(a);
        }
    }
    }
    return 0;
}

ex build(const cl_sym_expr &x, const symtab &st)
{
    return x.root < 0 ? ex(0) : tree(x, x.root, st);
}

bool present(const cl_sym_expr &x)
{
    return x.root >= 0;
}

/* ---- C printing with common subexpressions ---- */

/* A hash of an expression that does not depend on where the process was loaded. GiNaC orders the
 * terms of a sum or product by hash values seeded with type_info addresses, so with address
 * space randomisation the same scene would print its sums in another order on every run: other
 * round-off, other bits, and another cache key each time. The printer orders the operands of
 * sums and products by this hash instead (symbols by their C spelling, numbers by their exact
 * value), so the C text is a function of the scene alone. */
struct canon {
    const symtab &st;
    std::map<ex, unsigned long long, ex_is_less> memo;
    explicit canon(const symtab &s) : st(s) {}

    static unsigned long long mix(unsigned long long h, unsigned long long v)
    {
        h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
        return h * 0x100000001b3ULL;
    }
    static unsigned long long text(const std::string &s)
    {
        unsigned long long h = 0xcbf29ce484222325ULL;
        for (unsigned char c : s) {
            h = (h ^ c) * 0x100000001b3ULL;
        }
        return h;
    }

    unsigned long long of(const ex &e)
    {
        auto it = memo.find(e);
        if (it != memo.end()) {
            return it->second;
        }
        unsigned long long h;
        if (is_a<symbol>(e)) {
            auto c = st.c.find(e);
            h = mix(1, text(c != st.c.end() ? c->second : ex_to<symbol>(e).get_name()));
        } else if (is_a<numeric>(e) || is_a<constant>(e)) {
            std::ostringstream os;
            os << e;
            h = mix(2, text(os.str()));
        } else if (is_a<add>(e) && sign_of_sum(e) < 0) {
            h = of(-e); /* a sum and its negation: one hash (sign_of_sum) */
        } else if (is_a<mul>(e)) {
            numeric coef;
            unsigned long long rest;
            split(e, coef, rest);
            h = mix(4, mix(of(coef), rest));
        } else {
            std::vector<unsigned long long> kids;
            for (size_t i = 0; i < e.nops(); i++) {
                kids.push_back(of(e.op(i)));
            }
            if (is_a<add>(e)) {
                std::sort(kids.begin(), kids.end());
            }
            std::string head = is_a<add>(e) ? "+" : is_a<mul>(e) ? "*" : is_a<power>(e) ? "^"
                             : is_a<function>(e) ? ex_to<function>(e).get_name() : "?";
            h = mix(3, text(head));
            for (auto k : kids) {
                h = mix(h, k);
            }
        }
        memo[e] = h;
        return h;
    }

    /* A term t = coef * rest as printed: coef the numeric coefficient with the signs of the sums
     * among the factors (canon::sign_of_sum), rest's hash without them. */
    void split(const ex &t, numeric &coef, unsigned long long &rest)
    {
        coef = 1;
        if (is_a<numeric>(t)) {
            coef = ex_to<numeric>(t);
            rest = 5;
            return;
        }
        if (!is_a<mul>(t)) {
            rest = of(t);
            return;
        }
        std::vector<unsigned long long> kids;
        for (size_t i = 0; i < t.nops(); i++) {
            const ex &f = t.op(i);
            if (is_a<numeric>(f)) {
                coef *= ex_to<numeric>(f);
                continue;
            }
            ex b = is_a<power>(f) ? f.op(0) : f, x = is_a<power>(f) ? f.op(1) : ex(1);
            if (is_a<add>(b) && is_a<numeric>(x) && ex_to<numeric>(x).is_integer() && sign_of_sum(b) < 0 &&
                ex_to<numeric>(x).is_odd()) {
                coef = -coef;
            }
            kids.push_back(mix(of(b), of(x)));
        }
        std::sort(kids.begin(), kids.end());
        rest = 6;
        for (auto k : kids) {
            rest = mix(rest, k);
        }
    }

    /* -1 when the sum s is to be printed as -(-s): its first term in this order (of the terms
     * without their numeric coefficients) has a negative coefficient. GiNaC moves the sign of a
     * sum that is a factor between the sum and the product's coefficient as its address-seeded
     * order says (-(a - b) x or (b - a) x); the printer writes every sum in the one form this
     * rule picks and carries the sign to the product. Negation is exact in floating point: the
     * text changes, never a value. */
    int sign_of_sum(const ex &s)
    {
        unsigned long long best = 0;
        int sign = 1;
        for (size_t i = 0; i < s.nops(); i++) {
            numeric c;
            unsigned long long h;
            split(s.op(i), c, h);
            if (i == 0 || h < best) {
                best = h;
                sign = c.is_negative() ? -1 : 1;
            }
        }
        return sign;
    }

    /* e with sums in the sign sign_of_sum picks: *sign = -1 when the result is -e. */
    ex turned(const ex &e, int *sign)
    {
        *sign = 1;
        if (is_a<add>(e) && sign_of_sum(e) < 0) {
            *sign = -1;
            return -e;
        }
        return e;
    }

    /* The operands of e, sums and products in hash order. */
    std::vector<ex> operands(const ex &e)
    {
        std::vector<ex> v;
        for (size_t i = 0; i < e.nops(); i++) {
            v.push_back(e.op(i));
        }
        if (is_a<add>(e) || is_a<mul>(e)) {
            std::stable_sort(v.begin(), v.end(), [this](const ex &a, const ex &b) { return of(a) < of(b); });
        }
        return v;
    }
};

struct emitter {
    const symtab &st;
    std::map<ex, int, ex_is_less> count;
    std::map<ex, std::string, ex_is_less> temp;
    std::ostringstream body;
    int ntemp = 0;
    canon order;
    explicit emitter(const symtab &s) : st(s), order(s) {}

    /* The key of an integer power of a sum among the subexpressions: the turned sum (canon) to
     * the exponent's magnitude, which is what is printed; other expressions are their own key.
     * A key is looked up, never printed: GiNaC may evaluate it into another form. */
    ex power_key(const ex &f)
    {
        if (is_a<power>(f) && is_a<add>(f.op(0)) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_integer()) {
            int sg;
            return pow(order.turned(f.op(0), &sg), abs(ex_to<numeric>(f.op(1))));
        }
        return f;
    }

    /* b^x, x an integer of either sign, printed as b^|x| with b turned: a temporary when the
     * power occurs more than once. */
    std::string power_piece(const ex &b, const ex &xa)
    {
        ex key = pow(b, xa); /* b is turned already, xa > 0: power_key of b^(+-xa) */
        auto hit = temp.find(key);
        if (hit != temp.end()) {
            return hit->second;
        }
        std::string s = power_c(b, xa);
        auto c = count.find(key);
        return c != count.end() && c->second > 1 ? declare(key, s) : s;
    }

    static bool leaf(const ex &e) { return is_a<symbol>(e) || is_a<numeric>(e) || is_a<constant>(e); }

    void tally(const ex &e0)
    {
        if (leaf(e0)) {
            return;
        }
        int sg;
        ex e = order.turned(e0, &sg); /* a sum and its negation are one subexpression */
        if (is_a<power>(e0)) {
            e = power_key(e0);
        }
        if (count[e]++ > 0) {
            return; /* its parts are counted once, where it is computed */
        }
        for (size_t i = 0; i < e.nops(); i++) {
            tally(e.op(i));
        }
    }

    static std::string number(double d)
    {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%.17g", d);
        std::string s(buf);
        if (s.find_first_of(".eni") == std::string::npos) {
            s += ".0";
        }
        return d < 0 ? "(" + s + ")" : s;
    }

    /* The C of e as an operand: a temporary, a leaf, or a parenthesised expression. */
    std::string operand(const ex &e)
    {
        std::string s = emit(e);
        return s;
    }

    /* e as a named value (a temporary unless it is a leaf): for a base used several times. */
    std::string named(const ex &e0)
    {
        int sg;
        ex e = order.turned(e0, &sg);
        std::string s = emit(e);
        if (!leaf(e) && !temp.count(e)) {
            s = declare(e, s);
        }
        return sg < 0 ? "(-" + s + ")" : s;
    }

    std::string declare(const ex &e, const std::string &s)
    {
        std::string nm = "t" + std::to_string(ntemp++);
        body << "    const double " << nm << " = " << s << ";\n";
        temp[e] = nm;
        return nm;
    }

    std::string power_c(const ex &base, const ex &expo)
    {
        if (is_a<numeric>(expo)) {
            numeric k = ex_to<numeric>(expo);
            if (k.is_integer() && abs(k) <= 8) {
                long n = k.to_long();
                long a = n < 0 ? -n : n;
                int sg;
                std::string b = named(order.turned(base, &sg)), s;
                if (a == 1) {
                    s = b;
                } else {
                    std::string sq = "(" + b + " * " + b + ")"; /* x^a by squaring: a <= 8 */
                    if (a == 2) s = sq;
                    else if (a == 3) s = "(" + sq + " * " + b + ")";
                    else if (a == 4) s = "(" + sq + " * " + sq + ")";
                    else {
                        std::string q4 = "(" + sq + " * " + sq + ")";
                        s = a == 5 ? "(" + q4 + " * " + b + ")" : a == 6 ? "(" + q4 + " * " + sq + ")"
                          : a == 7 ? "(" + q4 + " * " + sq + " * " + b + ")" : "(" + q4 + " * " + q4 + ")";
                    }
                }
                s = n < 0 ? "(1.0 / " + s + ")" : s;
                /* GiNaC writes an odd power of a sum as -1 times the power when it turns the sum,
                 * so this reaches the product's branch; kept for a power printed on its own */
                return sg < 0 && (a & 1) ? "(-" + s + ")" : s;
            }
            if (k.is_rational() && k.denom() == 2 && abs(k.numer()) <= 7) {
                long n = k.numer().to_long(), a = n < 0 ? -n : n;
                std::string b = named(base), r = "sqrt(" + b + ")";
                if (a > 1) {
                    r = "(" + r + " * " + power_c(base, numeric((a - 1) / 2)) + ")";
                }
                return n < 0 ? "(1.0 / " + r + ")" : r;
            }
        }
        return "pow(" + emit(base) + ", " + emit(expo) + ")";
    }

    std::string emit(const ex &e)
    {
        if (is_a<symbol>(e)) {
            auto it = st.c.find(e);
            if (it == st.c.end()) {
                throw failure{CL_SYM_PART_NONE, 0, "internal: a symbol without a C name"};
            }
            return it->second;
        }
        if (is_a<numeric>(e)) {
            numeric v = ex_to<numeric>(e);
            if (!v.is_real()) {
                throw failure{CL_SYM_PART_MODEL, 0, "the equations are complex-valued"};
            }
            return number(v.to_double());
        }
        if (is_a<constant>(e)) {
            return number(ex_to<numeric>(e.evalf()).to_double());
        }
        if (is_a<add>(e)) { /* a sum and its negation share one text (canon::sign_of_sum) */
            int sg;
            ex k = order.turned(e, &sg);
            auto hit = temp.find(k);
            std::string s;
            if (hit != temp.end()) {
                s = hit->second;
            } else {
                s = "(";
                std::vector<ex> terms = order.operands(k);
                for (size_t i = 0; i < terms.size(); i++) {
                    s += (i ? " + " : "") + emit(terms[i]);
                }
                s += ")";
                auto c = count.find(k);
                if (c != count.end() && c->second > 1) {
                    s = declare(k, s);
                }
            }
            return sg < 0 ? "(-" + s + ")" : s;
        }
        auto hit = temp.find(e);
        if (hit != temp.end()) {
            return hit->second;
        }
        std::string s;
        if (is_a<mul>(e)) {
            /* the numeric coefficient first, with the signs of the sums among the factors */
            std::string num, den;
            numeric coef(1);
            for (const ex &f : order.operands(e)) {
                if (is_a<numeric>(f)) {
                    coef *= ex_to<numeric>(f);
                    continue;
                }
                ex b = is_a<power>(f) ? f.op(0) : f, x = is_a<power>(f) ? f.op(1) : ex(1);
                int sg = 1;
                if (is_a<numeric>(x) && ex_to<numeric>(x).is_integer()) {
                    b = order.turned(b, &sg);
                    if (sg < 0 && ex_to<numeric>(x).is_odd()) {
                        coef = -coef;
                    }
                }
                /* no new GiNaC power here: its evaluation may turn the sum back into a product
                 * with -1, and printing that would come back to this factor */
                bool integer = is_a<numeric>(x) && ex_to<numeric>(x).is_integer();
                if (is_a<numeric>(x) && ex_to<numeric>(x).is_negative()) {
                    ex xa = -x;
                    den += (den.empty() ? "" : " * ") +
                           (xa.is_equal(1) ? emit(b) : integer && is_a<add>(b) ? power_piece(b, xa) : power_c(b, xa));
                } else {
                    num += (num.empty() ? "" : " * ") +
                           (x.is_equal(1) ? emit(b) : integer && is_a<add>(b) ? power_piece(b, x) : emit(f));
                }
            }
            if (!coef.is_equal(1)) {
                num = (coef.is_equal(-1) ? std::string("(-1.0)") : emit(coef)) + (num.empty() ? "" : " * ") + num;
            }
            if (num.empty()) {
                num = "1.0";
            }
            s = den.empty() ? "(" + num + ")" : "(" + num + " / (" + den + "))";
        } else if (is_a<power>(e)) {
            s = power_c(e.op(0), e.op(1));
        } else if (is_a<function>(e)) {
            std::string fn = ex_to<function>(e).get_name(), c;
            if (fn == "sin" || fn == "cos" || fn == "tan" || fn == "exp" || fn == "log") c = fn;
            else if (fn == "abs") c = "fabs";
            else throw failure{CL_SYM_PART_MODEL, 0, "the equations need the function " + fn +
                                                   ", which chaoslab cannot print as C"};
            s = c + "(" + emit(e.op(0)) + ")";
            return declare(e, s); /* every call once: sin and cos are the expensive part */
        } else {
            std::ostringstream os;
            os << e;
            throw failure{CL_SYM_PART_MODEL, 0, "cannot print '" + os.str() + "' as C"};
        }
        auto c = count.find(e);
        if (c != count.end() && c->second > 1) {
            return declare(e, s);
        }
        return s;
    }
};

/* One C function: its signature, the outputs out[i] = e[i] (zeros skipped when add or zero_all
 * already cleared them), add: "+=" instead of "=". */
struct output {
    std::string lhs;
    ex value;
};

std::string function_c(const symtab &st, const std::string &sig, const std::vector<output> &outs, bool add,
                       const std::string &tail)
{
    emitter em(st);
    for (auto &o : outs) {
        em.tally(o.value);
    }
    std::ostringstream lines;
    for (auto &o : outs) {
        if (add && o.value.is_zero()) {
            continue;
        }
        std::string v = em.emit(o.value);
        lines << "    " << o.lhs << (add ? " += " : " = ") << v << ";\n";
    }
    std::ostringstream f;
    f << sig << "\n{\n" << em.body.str() << lines.str() << tail << "}\n\n";
    return f.str();
}

std::string unused(const char *names)
{
    return std::string("    ") + names + "\n";
}

std::string readable(const ex &e)
{
    std::ostringstream os;
    os << e;
    return os.str();
}

bool depends_on_any(const ex &e, const std::vector<ex> &syms)
{
    for (auto &s : syms) {
        if (e.has(s)) {
            return true;
        }
    }
    return false;
}

char *dup(const std::string &s)
{
    char *p = (char *)std::malloc(s.size() + 1);
    if (p) {
        std::memcpy(p, s.c_str(), s.size() + 1);
    }
    return p;
}

struct derivation {
    const cl_sym_system &s;
    cl_sym_result &r;
    symtab st;
    std::ostringstream src, show;
    int dim;
    explicit derivation(const cl_sym_system &sys, cl_sym_result &res) : s(sys), r(res), dim(sys.dim) {}

    void symbols()
    {
        st.t = realsymbol("t");
        st.c[st.t] = "t";
        st.y.assign(dim, ex(0));
        for (int i = 0; i < s.nnames; i++) {
            const cl_sym_name &n = s.names[i];
            if (n.role == CL_SYM_TIME) {
                st.sym.push_back(st.t);
                continue;
            }
            realsymbol x(n.name);
            st.sym.push_back(x);
            std::string c = n.role == CL_SYM_STATE ? "y[" : n.role == CL_SYM_PARAM ? "p[" : "q[";
            st.c[x] = c + std::to_string(n.ix) + "]";
            if (n.role == CL_SYM_STATE) {
                st.y[n.ix] = x;
            }
        }
    }

    std::vector<ex> jacobian_of(const std::vector<ex> &f) const
    {
        std::vector<ex> J(f.size() * dim);
        for (size_t i = 0; i < f.size(); i++) {
            for (int k = 0; k < dim; k++) {
                J[i * dim + k] = f[i].diff(ex_to<symbol>(st.y[k]));
            }
        }
        return J;
    }

    std::vector<ex> gradient_of(const ex &E) const
    {
        std::vector<ex> g(dim);
        for (int k = 0; k < dim; k++) {
            g[k] = E.diff(ex_to<symbol>(st.y[k]));
        }
        return g;
    }

    static std::vector<output> outs(const char *arr, const std::vector<ex> &v)
    {
        std::vector<output> o;
        for (size_t i = 0; i < v.size(); i++) {
            o.push_back({std::string(arr) + "[" + std::to_string(i) + "]", v[i]});
        }
        return o;
    }

    /* rhs and jac of an explicit f (dim entries). */
    void explicit_system(const std::vector<ex> &f)
    {
        std::string fin = "    return !(";
        for (int i = 0; i < dim; i++) {
            fin += (i ? " && " : "") + std::string("isfinite(f[") + std::to_string(i) + "])";
        }
        fin += ");\n";
        src << function_c(st, "int cl_u_rhs(double t, const double *y, double *f, const double *p)", outs("f", f), false,
                          unused("(void)t;") + fin);
        src << function_c(st, "void cl_u_jac(double t, const double *y, double *J, const double *p)",
                          outs("J", jacobian_of(f)), false, unused("(void)t;"));
        for (int i = 0; i < dim; i++) {
            show << "d " << s.names[i].name << "/dt = " << readable(f[i]) << "\n";
        }
    }

    void energy_functions(const ex &E)
    {
        r.has_energy = 1;
        src << function_c(st, "double cl_u_energy(const double *y, const double *p)", {{"double E", E}}, false,
                          "    return E;\n");
        src << function_c(st, "void cl_u_grad(const double *y, double *g, const double *p)", outs("g", gradient_of(E)),
                          false, "");
        show << "E = " << readable(E) << "\n";
    }

    std::vector<ex> velocities() const
    {
        std::vector<ex> v;
        for (int i = 0; i < s.ncoord; i++) {
            v.push_back(st.y[2 * i + 1]);
        }
        return v;
    }

    void ode()
    {
        std::vector<ex> f(dim);
        for (int i = 0; i < dim; i++) {
            f[i] = build(s.rhs[i], st);
        }
        explicit_system(f);
        ex E;
        if (present(s.energy)) {
            E = build(s.energy, st);
            if (E.has(st.t)) {
                throw failure{CL_SYM_PART_ENERGY, 0, "depends on t (expected a conserved quantity of the state)"};
            }
            energy_functions(E);
        }
        snprintf(r.not_separable, sizeof r.not_separable, "is a first-order system with no positions and velocities");
        for (int k = 0; k < s.neff; k++) {
            std::vector<ex> g(dim);
            ex power = 0;
            for (int i = 0; i < dim; i++) {
                g[i] = build(s.eff[k].term[i], st);
                if (r.has_energy) {
                    power += E.diff(ex_to<symbol>(st.y[i])) * g[i]; /* dW/dt = grad E . g */
                }
            }
            effect_common(k, g, power, 0, ex(0));
            r.eff_separable[k] = 0;
        }
    }

    /* The functions of effect k: its contribution g to f (added), its Jacobian, its power and its
     * potential V (when has_v). */
    void effect_common(int k, const std::vector<ex> &g, const ex &power, int has_v, const ex &V)
    {
        std::string K = "cl_u_e" + std::to_string(k);
        const char *pq = "const double *p, const double *q)";
        src << function_c(st, "void " + K + "_rhs(double t, const double *y, double *f, " + pq, outs("f", g), true,
                          unused("(void)t; (void)p; (void)q; (void)y;"));
        src << function_c(st, "void " + K + "_jac(double t, const double *y, double *J, " + pq,
                          outs("J", jacobian_of(g)), true, unused("(void)t; (void)p; (void)q; (void)y;"));
        if (!power.is_zero()) {
            r.eff_power[k] = 1;
            src << function_c(st, "double " + K + "_power(double t, const double *y, " + pq, {{"double P", power}},
                              false, unused("(void)t; (void)p; (void)q; (void)y;") + "    return P;\n");
        }
        if (has_v) {
            r.eff_energy[k] = 1;
            src << function_c(st, "double " + K + "_energy(const double *y, " + pq, {{"double V", V}}, false,
                              unused("(void)p; (void)q; (void)y;") + "    return V;\n");
            src << function_c(st, "void " + K + "_grad(const double *y, double *g, " + pq, outs("g", gradient_of(V)),
                              true, unused("(void)p; (void)q; (void)y;"));
        }
        for (int i = 0; i < (int)g.size(); i++) {
            if (!g[i].is_zero()) {
                show << "effect " << s.eff[k].name << ": d " << s.names[i].name << "/dt += " << readable(g[i]) << "\n";
            }
        }
        if (!power.is_zero()) {
            show << "effect " << s.eff[k].name << ": dW/dt = " << readable(power) << "\n";
        }
    }

    ex lagrangian() const
    {
        if (present(s.L)) {
            return build(s.L, st);
        }
        ex T = build(s.T, st);
        for (int a = 0; a < s.nmass; a++) { /* T = sum m |r'|^2 / 2, r' = sum_i dr/dq_i q_dot_i */
            const cl_sym_mass &m = s.mass[a];
            ex v2 = 0;
            for (const cl_sym_expr *c : {&m.x, &m.y, &m.z}) {
                if (!present(*c)) {
                    continue;
                }
                ex x = build(*c, st), xd = x.diff(st.t);
                for (int i = 0; i < s.ncoord; i++) {
                    xd += x.diff(ex_to<symbol>(st.y[2 * i])) * st.y[2 * i + 1];
                }
                v2 += pow(xd, 2);
            }
            T += build(m.m, st) * v2 / 2;
        }
        return T - build(s.V, st);
    }

    void lagrange()
    {
        int n = s.ncoord;
        ex L = lagrangian();
        std::vector<ex> v = velocities(), qs;
        for (int i = 0; i < n; i++) {
            qs.push_back(st.y[2 * i]);
        }
        matrix M(n, n);
        std::vector<ex> b(n), pmom(n);
        for (int i = 0; i < n; i++) {
            pmom[i] = L.diff(ex_to<symbol>(v[i]));
            for (int j = 0; j < n; j++) {
                M(i, j) = pmom[i].diff(ex_to<symbol>(v[j]));
            }
            b[i] = L.diff(ex_to<symbol>(qs[i])) - pmom[i].diff(st.t);
            for (int j = 0; j < n; j++) {
                b[i] -= pmom[i].diff(ex_to<symbol>(qs[j])) * v[j];
            }
        }
        ex det = M.determinant();
        if (det.normal().is_zero()) {
            throw failure{CL_SYM_PART_MODEL, 0, "the mass matrix d2L/dq_dot^2 is singular (its determinant is " +
                                                readable(det.normal()) + "): every velocity must enter L "
                                                "quadratically, with a positive definite kinetic energy"};
        }
        std::vector<ex> state(st.y);
        bool mconst = true, diagonal = true;
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++) {
                if (depends_on_any(M(i, j), state) || M(i, j).has(st.t)) {
                    mconst = false;
                }
                if (i != j && !M(i, j).expand().is_zero()) {
                    diagonal = false;
                }
            }
        }
        bool bvel = false;
        for (int i = 0; i < n; i++) {
            bvel = bvel || depends_on_any(b[i], v);
        }
        r.separable = mconst && !bvel;
        snprintf(r.not_separable, sizeof r.not_separable, "%s",
                 !mconst ? "has a mass matrix d2L/dq_dot^2 that depends on the state"
                         : "has generalized forces that depend on the velocities");
        if (diagonal) {
            std::vector<ex> f(dim);
            for (int i = 0; i < n; i++) {
                f[2 * i] = v[i];
                f[2 * i + 1] = b[i] / M(i, i);
            }
            explicit_system(f);
        } else {
            r.general = 1;
            std::vector<output> o, od;
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    o.push_back({"M[" + std::to_string(i * n + j) + "]", M(i, j)});
                }
            }
            for (int i = 0; i < n; i++) {
                o.push_back({"b[" + std::to_string(i) + "]", b[i]});
            }
            std::string fin = "    for (int i = 0; i < " + std::to_string(n * n) + "; i++) if (!isfinite(M[i])) return 1;\n"
                              "    for (int i = 0; i < " + std::to_string(n) + "; i++) if (!isfinite(b[i])) return 1;\n"
                              "    return 0;\n";
            src << function_c(st, "int cl_u_mb(double t, const double *y, const double *p, double *M, double *b)", o,
                              false, unused("(void)t;") + fin);
            for (int k = 0; k < dim; k++) {
                const symbol &yk = ex_to<symbol>(st.y[k]);
                for (int i = 0; i < n; i++) {
                    for (int j = 0; j < n; j++) {
                        od.push_back({"dM[" + std::to_string(k * n * n + i * n + j) + "]", M(i, j).diff(yk)});
                    }
                    od.push_back({"db[" + std::to_string(k * n + i) + "]", b[i].diff(yk)});
                }
            }
            src << function_c(st, "void cl_u_dmb(double t, const double *y, const double *p, double *dM, double *db)",
                              od, false, unused("(void)t;"));
            for (int i = 0; i < n; i++) {
                show << "d " << s.names[2 * i].name << "/dt = " << s.names[2 * i + 1].name << "\n";
            }
            for (int i = 0; i < n; i++) {
                show << "sum_j M[" << i << "][j] d q_j_dot/dt = " << readable(b[i]) << "\n";
            }
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    show << "M[" << i << "][" << j << "] = " << readable(M(i, j)) << "\n";
                }
            }
        }
        show << "L = " << readable(L) << "\n";
        if (!L.has(st.t)) {
            ex E = -L;
            for (int i = 0; i < n; i++) {
                E += v[i] * pmom[i];
            }
            energy_functions(E);
        }
        for (int k = 0; k < s.neff; k++) {
            const cl_sym_effect &ef = s.eff[k];
            ex R = build(ef.R, st), V = build(ef.V, st), power = 0;
            std::vector<ex> Q(n);
            bool vdep = false;
            for (int i = 0; i < n; i++) {
                ex nc = build(ef.term[i], st) - R.diff(ex_to<symbol>(v[i])); /* non-conservative part */
                Q[i] = nc - V.diff(ex_to<symbol>(qs[i]));
                power += nc * v[i];
                vdep = vdep || depends_on_any(Q[i], v);
            }
            if (V.has(st.t) || depends_on_any(V, v)) {
                throw failure{CL_SYM_PART_EFFECT, k, "V must depend on the coordinates alone (a time-dependent force is a "
                                                     "generalized force Q)"};
            }
            r.eff_separable[k] = mconst && !vdep;
            if (diagonal) {
                std::vector<ex> g(dim, ex(0));
                for (int i = 0; i < n; i++) {
                    g[2 * i + 1] = Q[i] / M(i, i);
                }
                effect_common(k, g, power.expand().is_zero() ? ex(0) : power, present(ef.V), V);
            } else {
                effect_general(k, Q, power, present(ef.V), V);
            }
        }
    }

    void effect_general(int k, const std::vector<ex> &Q, const ex &power, int has_v, const ex &V)
    {
        int n = s.ncoord;
        std::string K = "cl_u_e" + std::to_string(k);
        const char *pq = "const double *p, const double *q";
        std::vector<output> og, od;
        for (int i = 0; i < n; i++) {
            og.push_back({"g[" + std::to_string(i) + "]", Q[i]});
            for (int kk = 0; kk < dim; kk++) {
                od.push_back({"dg[" + std::to_string(kk * n + i) + "]", Q[i].diff(ex_to<symbol>(st.y[kk]))});
            }
        }
        std::string u = unused("(void)t; (void)p; (void)q; (void)y;");
        src << function_c(st, "void " + K + "_g(double t, const double *y, " + pq + ", double *g)", og, false, u);
        src << function_c(st, "void " + K + "_dg(double t, const double *y, " + pq + ", double *dg)", od, false, u);
        if (!power.expand().is_zero()) {
            r.eff_power[k] = 1;
            src << function_c(st, "double " + K + "_power(double t, const double *y, " + pq + ")", {{"double P", power}},
                              false, u + "    return P;\n");
            show << "effect " << s.eff[k].name << ": dW/dt = " << readable(power) << "\n";
        }
        if (has_v) {
            r.eff_energy[k] = 1;
            src << function_c(st, "double " + K + "_energy(const double *y, " + pq + ")", {{"double V", V}}, false,
                              unused("(void)p; (void)q; (void)y;") + "    return V;\n");
            src << function_c(st, "void " + K + "_grad(const double *y, double *g, " + pq + ")",
                              outs("g", gradient_of(V)), true, unused("(void)p; (void)q; (void)y;"));
        }
        for (int i = 0; i < n; i++) {
            if (!Q[i].is_zero()) {
                show << "effect " << s.eff[k].name << ": Q_" << s.names[2 * i].name << " += " << readable(Q[i]) << "\n";
            }
        }
    }
};

} // namespace

extern "C" int cl_sym_derive(const struct cl_sym_system *s, struct cl_sym_result *r, char *why, size_t len)
{
    std::memset(r, 0, sizeof *r);
    try {
        derivation d(*s, *r);
        d.symbols();
        d.src << "/* generated by chaoslab from a scene; do not edit */\n#include <math.h>\n\n";
        if (s->kind == CL_SYM_ODE) {
            d.ode();
        } else {
            d.lagrange();
        }
        r->source = dup(d.src.str());
        r->show = dup(d.show.str());
        if (!r->source || !r->show) {
            cl_sym_result_free(r);
            std::snprintf(why, len, "out of memory");
            return -1;
        }
        return 0;
    } catch (const failure &f) {
        r->part = f.part;
        r->part_index = f.index;
        std::snprintf(why, len, "%s", f.what.c_str());
    } catch (const std::exception &x) {
        r->part = CL_SYM_PART_MODEL;
        std::snprintf(why, len, "cannot derive the equations: %s", x.what());
    }
    return -1;
}

extern "C" void cl_sym_result_free(struct cl_sym_result *r)
{
    std::free(r->source);
    std::free(r->show);
    r->source = r->show = NULL;
}
