/* symbolic.cc - the equations of a scene-defined system, by GiNaC 1.8 (symbolic.h says what is
 * generated): the scene's trees as GiNaC expressions, Lagrange's equations, energies, Jacobians
 * and the bounds of a derivation. Everything symbolic is GiNaC's: expressions, differentiation,
 * the determinant of the mass matrix. The C text is cprint.cc's, with every symbol an array
 * element (y[3], p[0]), so no name from a scene ever reaches it.
 *
 * Lagrangian (Goldstein, Classical Mechanics, 3rd ed., §1.4-1.5): with p_i = dL/dq_dot_i,
 *   M_ij = d2L/dq_dot_i dq_dot_j,  b_i = dL/dq_i - sum_j d2L/dq_dot_i dq_j q_dot_j - d2L/dq_dot_i dt,
 *   M q'' = b + Q - dR/dq_dot (effects),  E = sum q_dot_i p_i - L (when L does not depend on t).
 * A diagonal M gives q_i'' = b_i / M_ii explicitly, and the Jacobian by differentiation; otherwise
 * the caller solves with M and uses d(M^-1 b) = M^-1 (db - dM M^-1 b). */
#include "system/user/symbolic.h"
#include "system/user/cprint.h"

#include <ginac/ginac.h>

#include <malloc.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <map>
#include <new>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace GiNaC;

namespace {

struct failure {
    cl_sym_part part;
    int index;
    std::string what;
    const cl_expr_node *at = nullptr; /* the scene expression it concerns, when not the part's own */
};

/* ---- the bounds of a derivation (CL_SYM_MAX_TERMS, CL_SYM_MAX_MB) ----
 * Between GiNaC's operations every derived expression is measured (derivation::bounded); within one
 * (an expansion, a determinant) only its allocations can be seen: while a derivation runs on this
 * thread, operator new (below) adds what it hands out to the derivation's budget and throws
 * over_budget beyond CL_SYM_MAX_MB. The same calls look at the clock now and then, for the note
 * after a second and over_time beyond the time bound. */
struct over_budget : std::bad_alloc {
    const char *what() const noexcept override { return "over the derivation's memory budget"; }
};
struct over_time : std::bad_alloc {
    const char *what() const noexcept override { return "over the derivation's time budget"; }
};

double seconds_now()
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Where a derivation is, for the messages: kept outside the derivation, which is gone when its
 * exception is caught. */
struct place {
    std::string doing = "the equations";    /* what is being derived */
    const cl_sym_expr *blame = nullptr;      /* the scene expression it comes from (nullptr: the model) */
    cl_sym_part part = CL_SYM_PART_MODEL;
    int index = 0;
};

struct budget {
    long long live = 0;          /* bytes handed out and not yet freed since the start */
    long long limit = (long long)CL_SYM_MAX_MB << 20;
    unsigned long calls = 0;     /* allocations since the last look at the clock */
    double t0 = seconds_now();   /* s, the start */
    double max_seconds = CL_SYM_MAX_SECONDS; /* s, the time bound */
    bool noted = false;          /* the note "takes a while" is printed */
    std::string *doing = nullptr; /* what is being derived (place::doing) */

    void tick()
    {
        double dt = seconds_now() - t0;
        if (dt > max_seconds) {
            throw over_time();
        }
        if (noted || dt < 1.0) {
            return;
        }
        noted = true;
        /* GiNaC's operations cannot return to report progress: a note to main's sink. */
        cl_note("the derivation of the equations takes a while (now: %s; it is refused beyond "
                "%d terms per expression, %d MB or %g s)", doing ? doing->c_str() : "the equations",
                CL_SYM_MAX_TERMS, CL_SYM_MAX_MB, max_seconds);
    }
};

thread_local budget *active = nullptr;

} // namespace

/* Every allocation of the program goes through these; they cost one thread-local test unless a
 * derivation runs on this thread. Every replaceable form that is not over-aligned is defined here,
 * on malloc and free: a sanitizer's runtime supplies the forms a program leaves out, and its
 * nothrow new freed by this delete would be a mismatch. */
void *operator new(std::size_t n)
{
    budget *b = active;
    if (b) {
        if (b->live + (long long)n > b->limit) {
            throw over_budget();
        }
        if (++b->calls >= 65536) { /* before the allocation: what tick throws leaks nothing */
            b->calls = 0;
            b->tick();
        }
    }
    void *p = std::malloc(n ? n : 1);
    if (!p) {
        throw std::bad_alloc();
    }
    if (b) {
        b->live += (long long)malloc_usable_size(p);
    }
    return p;
}

void operator delete(void *p) noexcept
{
    if (p && active) {
        active->live -= (long long)malloc_usable_size(p);
    }
    std::free(p);
}

void operator delete(void *p, std::size_t) noexcept
{
    ::operator delete(p);
}

void *operator new[](std::size_t n)
{
    return ::operator new(n);
}

void *operator new(std::size_t n, const std::nothrow_t &) noexcept
{
    try {
        return ::operator new(n);
    } catch (...) {
        return nullptr;
    }
}

void *operator new[](std::size_t n, const std::nothrow_t &) noexcept
{
    return ::operator new(n, std::nothrow);
}

void operator delete[](void *p) noexcept
{
    ::operator delete(p);
}

void operator delete[](void *p, std::size_t) noexcept
{
    ::operator delete(p);
}

void operator delete(void *p, const std::nothrow_t &) noexcept
{
    ::operator delete(p);
}

void operator delete[](void *p, const std::nothrow_t &) noexcept
{
    ::operator delete(p);
}

namespace {

/* The GiNaC symbols of a system and their C spellings. */
struct symtab {
    std::vector<realsymbol> sym;              /* one per cl_sym_system name */
    std::map<ex, std::string, ex_is_less> c;  /* symbol -> "y[2]" */
    realsymbol t;
    std::vector<ex> y;                        /* the state, y[i] */
};

/* An exact rational for a double read from the scene: 0.1 is the double nearest 1/10, so
 * arithmetic on it is exact until the final rounding to double when C is printed. v is finite. */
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
    case CL_EX_NUM:
        if (!std::isfinite(n.num)) { /* cl_expr_parse refuses these; exact() of one would be undefined */
            throw failure{CL_SYM_PART_MODEL, 0, "a number is not finite", x.nodes};
        }
        return exact(n.num);
    case CL_EX_VAR: return st.sym[n.ix];
    case CL_EX_PI: return Pi;
    case CL_EX_E: return exp(ex(1));
    case CL_EX_ADD: return tree(x, n.a, st) + tree(x, n.b, st);
    case CL_EX_SUB: return tree(x, n.a, st) - tree(x, n.b, st);
    case CL_EX_MUL: return tree(x, n.a, st) * tree(x, n.b, st);
    case CL_EX_DIV: return tree(x, n.a, st) / tree(x, n.b, st);
    case CL_EX_POW: {
        ex b = tree(x, n.a, st), k = tree(x, n.b, st);
        if (is_a<numeric>(b) && is_a<numeric>(k) && !ex_to<numeric>(b).is_zero() && ex_to<numeric>(k).is_rational()) {
            /* a number to a number is computed exactly: 2^(10^10) would need 10^10 bits and hours */
            const numeric &nb = ex_to<numeric>(b);
            double bits = std::fabs(ex_to<numeric>(k).to_double()) *
                          (double)std::max(nb.numer().int_length(), nb.denom().int_length());
            if (bits > 65536) {
                std::ostringstream os;
                os << b << "^" << k;
                std::string t = os.str();
                throw failure{CL_SYM_PART_MODEL, 0, "the number " + (t.size() > 60 ? t.substr(0, 60) + "..." : t) +
                                                    " is beyond the range of a double", x.nodes};
            }
        }
        return pow(b, k);
    }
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

/* One C function of the generated code (cl_cprint_function), what is being derived noted for the
 * messages; what cannot be printed fails the model. */
using output = cl_cprint_output;

std::string function_c(const symtab &st, const std::string &sig, const std::vector<output> &outs, bool add,
                       const std::string &tail)
{
    if (active && active->doing) {
        *active->doing = "the C code of " + sig.substr(0, sig.find('('));
    }
    try {
        return cl_cprint_function(st.c, sig, outs, add, tail);
    } catch (const cl_cprint_error &x) {
        throw failure{x.internal ? CL_SYM_PART_NONE : CL_SYM_PART_MODEL, 0, x.what};
    }
}

std::string unused(const char *names)
{
    return std::string("    ") + names + "\n";
}

/* For people: e in the scene's names and the expression language (cl_cprint_readable). */
std::string readable(const ex &e)
{
    try {
        return cl_cprint_readable(e);
    } catch (const cl_cprint_error &x) {
        throw failure{x.internal ? CL_SYM_PART_NONE : CL_SYM_PART_MODEL, 0, x.what};
    }
}

/* No power of a sum above the 4th in e: expanding it stays cheap. */
bool small_powers(const ex &e)
{
    if (is_a<power>(e) && is_a<add>(e.op(0)) &&
        (!is_a<numeric>(e.op(1)) || abs(ex_to<numeric>(e.op(1))) > 4)) {
        return false;
    }
    for (size_t i = 0; i < e.nops(); i++) {
        if (!small_powers(e.op(i))) {
            return false;
        }
    }
    return true;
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

/* The nodes of e's tree, counted up to lim + 1. */
size_t nodes_upto(const ex &e, size_t lim, size_t n = 0)
{
    n++;
    for (size_t i = 0; i < e.nops() && n <= lim; i++) {
        n = nodes_upto(e.op(i), lim, n);
    }
    return n;
}

/* ---- which coordinates are angles (cl_sym_result.periodic) ----
 * What is inferred: a coordinate q is an angle, periodic with period 2 pi, when every occurrence of q
 * in the system's expressions (a Lagrangian's L as built from L, T, V and the point masses, the
 * masses' m and positions as written, and its enabled effects' R, V and Q; an ODE's right-hand
 * sides, its invariant and its enabled effects' terms) lies inside sin(k q + c) or cos(k q + c)
 * with k a nonzero integer and c free of q: then q -> q + 2 pi changes none of them, so the motion, the energy and every figure are the same
 * modulo 2 pi. q bare anywhere else (a length r, q^2, q sin q, sin(q/2), tan q) is no angle. Nested
 * forms (sin(sin q), sqrt(1 - cos q)) count: the occurrence is inside a sine or cosine of q. A
 * coordinate that occurs nowhere (a free particle's x) is not inferred: its shift symmetry says
 * nothing about a period. The test is on GiNaC's forms, conservative: an expression periodic in
 * another way (sin(q)^2 written 1 - cos(q)^2 is fine; q - 2 pi floor(q / 2 pi) is not an
 * expression of the language) is simply not inferred, and the scene may declare the angle. */
struct periodicity {
    int inside = 0;     /* occurrences of q inside sin/cos of k q + c */
    bool bare = false;  /* an occurrence of q elsewhere */
};

void scan_periodic(const ex &e, const ex &q, periodicity &p)
{
    if (p.bare || !e.has(q)) {
        return;
    }
    if (e.is_equal(q)) {
        p.bare = true;
        return;
    }
    if (is_ex_the_function(e, sin) || is_ex_the_function(e, cos)) {
        const ex &a = e.op(0);
        ex k = a.diff(ex_to<symbol>(q));
        if (is_a<numeric>(k) && ex_to<numeric>(k).is_integer() && !k.is_zero() && !(a - k * q).expand().has(q)) {
            p.inside++;
            return;
        }
    }
    for (size_t i = 0; i < e.nops(); i++) {
        scan_periodic(e.op(i), q, p);
    }
}

/* 1 when every expression of es is 2 pi-periodic in q as above and q occurs in one of them. */
int periodic_in(const std::vector<ex> &es, const ex &q)
{
    periodicity p;
    for (const ex &e : es) {
        scan_periodic(e, q, p);
    }
    return !p.bare && p.inside > 0;
}

struct derivation {
    const cl_sym_system &s;
    cl_sym_result &r;
    place &at;
    symtab st;
    std::ostringstream src, show;
    int dim;
    explicit derivation(const cl_sym_system &sys, cl_sym_result &res, place &where)
        : s(sys), r(res), at(where), dim(sys.dim) {}

    /* e, the derivation of what: refused when its tree has more than lim nodes. */
    const ex &bounded(const ex &e, const std::string &what, size_t lim = CL_SYM_MAX_TERMS)
    {
        at.doing = what;
        if (active) {
            active->tick();
        }
        if (nodes_upto(e, lim) > lim) {
            throw failure{at.part, at.index, "the derivation of " + what + " grows beyond " + std::to_string(lim) +
                                             " terms (the bound of every derived expression)",
                          at.blame ? at.blame->nodes : nullptr};
        }
        return e;
    }

    /* Where the next steps come from: the scene expression x (nullptr: the model), part, index. */
    void from(const cl_sym_expr *x, cl_sym_part part = CL_SYM_PART_MODEL, int index = 0)
    {
        at.blame = x;
        at.part = part;
        at.index = index;
    }

    std::string state_name(int k) const { return s.names[k].name; }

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

    /* of: what f is ("", "effect NAME's "); rows: the scene expression of each f[i], or nullptr. */
    std::vector<ex> jacobian_of(const std::vector<ex> &f, const std::string &of = "",
                                const std::vector<const cl_sym_expr *> *rows = nullptr)
    {
        std::vector<ex> J(f.size() * dim);
        for (size_t i = 0; i < f.size(); i++) {
            if (rows) {
                from((*rows)[i]);
            }
            for (int k = 0; k < dim; k++) {
                J[i * dim + k] = bounded(f[i].diff(ex_to<symbol>(st.y[k])), "the Jacobian entry d(" + of + "d " +
                                         state_name((int)i) + "/dt)/d " + state_name(k));
            }
        }
        return J;
    }

    std::vector<ex> gradient_of(const ex &E, const std::string &what = "E")
    {
        std::vector<ex> g(dim);
        for (int k = 0; k < dim; k++) {
            g[k] = bounded(E.diff(ex_to<symbol>(st.y[k])), "the gradient entry d" + what + "/d " + state_name(k));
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

    /* rhs and jac of an explicit f (dim entries); rows as jacobian_of. */
    void explicit_system(const std::vector<ex> &f, const std::vector<const cl_sym_expr *> *rows = nullptr)
    {
        std::string fin = "    return !(";
        for (int i = 0; i < dim; i++) {
            fin += (i ? " && " : "") + std::string("isfinite(f[") + std::to_string(i) + "])";
        }
        fin += ");\n";
        src << function_c(st, "int cl_u_rhs(double t, const double *y, double *f, const double *p)", outs("f", f), false,
                          unused("(void)t;") + fin);
        src << function_c(st, "void cl_u_jac(double t, const double *y, double *J, const double *p)",
                          outs("J", jacobian_of(f, "", rows)), false, unused("(void)t;"));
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
        std::vector<const cl_sym_expr *> rows(dim);
        for (int i = 0; i < dim; i++) {
            rows[i] = &s.rhs[i];
            from(rows[i]);
            f[i] = bounded(build(s.rhs[i], st), "d " + state_name(i) + "/dt");
        }
        explicit_system(f, &rows);
        ex E;
        if (present(s.energy)) {
            from(&s.energy, CL_SYM_PART_ENERGY);
            E = bounded(build(s.energy, st), "the invariant");
            if (E.has(st.t)) {
                throw failure{CL_SYM_PART_ENERGY, 0, "depends on t (expected a conserved quantity of the state)"};
            }
            energy_functions(E);
        }
        snprintf(r.not_separable, sizeof r.not_separable, "is a first-order system with no positions and velocities");
        for (int k = 0; k < s.neff; k++) {
            std::vector<ex> g(dim);
            ex power = 0;
            from(nullptr, CL_SYM_PART_EFFECT, k);
            std::string of = "effect " + std::string(s.eff[k].name) + "'s ";
            for (int i = 0; i < dim; i++) {
                g[i] = bounded(build(s.eff[k].term[i], st), of + "d " + state_name(i) + "/dt");
                if (r.has_energy) {
                    power += E.diff(ex_to<symbol>(st.y[i])) * g[i]; /* dW/dt = grad E . g */
                    bounded(power, of + "power");
                }
            }
            effect_common(k, g, power, 0, ex(0));
            r.eff_separable[k] = 0;
        }
        std::vector<ex> all(f);
        if (present(s.energy)) {
            all.push_back(E);
        }
        for (int k = 0; k < s.neff; k++) {
            for (int i = 0; i < dim; i++) {
                all.push_back(build(s.eff[k].term[i], st));
            }
        }
        for (int i = 0; i < dim; i++) {
            r.periodic[i] = periodic_in(all, st.y[i]);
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
                          outs("J", jacobian_of(g, "effect " + std::string(s.eff[k].name) + "'s ")), true,
                          unused("(void)t; (void)p; (void)q; (void)y;"));
        if (!power.is_zero()) {
            r.eff_power[k] = 1;
            src << function_c(st, "double " + K + "_power(double t, const double *y, " + pq, {{"double P", power}},
                              false, unused("(void)t; (void)p; (void)q; (void)y;") + "    return P;\n");
        }
        if (has_v) {
            r.eff_energy[k] = 1;
            src << function_c(st, "double " + K + "_energy(const double *y, " + pq, {{"double V", V}}, false,
                              unused("(void)p; (void)q; (void)y;") + "    return V;\n");
            src << function_c(st, "void " + K + "_grad(const double *y, double *g, " + pq,
                              outs("g", gradient_of(V, "V of effect " + std::string(s.eff[k].name))), true,
                              unused("(void)p; (void)q; (void)y;"));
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

    /* L; what follows from it is blamed on L, on T, or on the mass position with the largest velocity. */
    ex lagrangian()
    {
        if (present(s.L)) {
            from(&s.L);
            return bounded(build(s.L, st), "L");
        }
        from(present(s.T) ? &s.T : nullptr);
        ex T = bounded(build(s.T, st), "T");
        const cl_sym_expr *largest = at.blame;
        size_t most = 0;
        for (int a = 0; a < s.nmass; a++) { /* T = sum m |r'|^2 / 2, r' = sum_i dr/dq_i q_dot_i */
            const cl_sym_mass &m = s.mass[a];
            ex v2 = 0;
            for (const cl_sym_expr *c : {&m.x, &m.y, &m.z}) {
                if (!present(*c)) {
                    continue;
                }
                from(c);
                ex x = build(*c, st), xd = x.diff(st.t);
                for (int i = 0; i < s.ncoord; i++) {
                    xd += x.diff(ex_to<symbol>(st.y[2 * i])) * st.y[2 * i + 1];
                }
                bounded(xd, "the velocity of this position");
                size_t z = nodes_upto(xd, CL_SYM_MAX_TERMS);
                if (z > most) {
                    most = z;
                    largest = c;
                }
                v2 += pow(xd, 2);
            }
            from(&m.m);
            T += bounded(build(m.m, st) * v2 / 2, "the kinetic energy of this mass");
        }
        from(largest);
        bounded(T, "the kinetic energy T");
        if (s.nmass && small_powers(T)) { /* positions in sines and cosines: sin^2 = 1 - cos^2 collapses |r'|^2 (x = l sin q,
                          y = -l cos q gives l^2 q_dot^2, not l^2 (sin^2 + cos^2) q_dot^2) */
            at.doing = "the expanded kinetic energy T";
            T = bounded(T.expand(), at.doing);
            T = T.subs(pow(sin(wild(0)), 2) == 1 - pow(cos(wild(0)), 2), subs_options::algebraic).expand();
            bounded(T, at.doing);
        }
        return bounded(T - build(s.V, st), "the Lagrangian T - V");
    }

    /* 150 lines: one derivation whose steps (M, b, E, then the explicit or the general form, the
     * angles) share its symbols, matrices and the place its messages name. */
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
            std::string qi = state_name(2 * i), ij = "[" + std::to_string(i) + "][";
            pmom[i] = bounded(L.diff(ex_to<symbol>(v[i])), "the momentum dL/d " + state_name(2 * i + 1));
            for (int j = 0; j < n; j++) {
                M(i, j) = bounded(pmom[i].diff(ex_to<symbol>(v[j])), "the mass matrix entry M" + ij + std::to_string(j) + "]");
            }
            std::string bi = "b[" + std::to_string(i) + "] (the equation of " + qi + ")";
            b[i] = bounded(L.diff(ex_to<symbol>(qs[i])) - pmom[i].diff(st.t), bi);
            for (int j = 0; j < n; j++) {
                b[i] -= pmom[i].diff(ex_to<symbol>(qs[j])) * v[j];
                bounded(b[i], bi);
            }
        }
        at.doing = "the determinant of the mass matrix";
        ex det = bounded(M.determinant(), at.doing, 8 * (size_t)CL_SYM_MAX_TERMS); /* only tested for 0 */
        if (det.normal().is_zero()) {
            throw failure{CL_SYM_PART_MODEL, 0, "the mass matrix d2L/dq_dot^2 is singular (its determinant is 0): every "
                                                "velocity must enter L quadratically"};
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
                f[2 * i + 1] = bounded(b[i] / M(i, i), "d " + state_name(2 * i + 1) + "/dt");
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
                    std::string by = "/d " + state_name(k), ij = "[" + std::to_string(i) + "][";
                    for (int j = 0; j < n; j++) {
                        od.push_back({"dM[" + std::to_string(k * n * n + i * n + j) + "]",
                                      bounded(M(i, j).diff(yk), "dM" + ij + std::to_string(j) + "]" + by)});
                    }
                    od.push_back({"db[" + std::to_string(k * n + i) + "]",
                                  bounded(b[i].diff(yk), "db[" + std::to_string(i) + "]" + by)});
                }
            }
            src << function_c(st, "void cl_u_dmb(double t, const double *y, const double *p, double *dM, double *db)",
                              od, false, unused("(void)t;"));
            for (int i = 0; i < n; i++) {
                show << "d " << s.names[2 * i].name << "/dt = " << s.names[2 * i + 1].name << "\n";
            }
            show << "M d/dt (";
            for (int i = 0; i < n; i++) {
                show << (i ? ", " : "") << s.names[2 * i + 1].name;
            }
            show << ") = b, solved at every step (Cholesky), with\n";
            for (int i = 0; i < n; i++) {
                show << "b[" << i << "] = " << readable(b[i]) << "\n";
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
            energy_functions(bounded(E, "the energy E"));
        }
        for (int k = 0; k < s.neff; k++) {
            const cl_sym_effect &ef = s.eff[k];
            from(nullptr, CL_SYM_PART_EFFECT, k);
            std::string of = "effect " + std::string(ef.name) + "'s ";
            ex R = build(ef.R, st), V = build(ef.V, st), power = 0;
            std::vector<ex> Q(n);
            bool vdep = false;
            for (int i = 0; i < n; i++) {
                ex nc = build(ef.term[i], st) - R.diff(ex_to<symbol>(v[i])); /* non-conservative part */
                Q[i] = bounded(nc - V.diff(ex_to<symbol>(qs[i])), of + "force Q_" + state_name(2 * i));
                power += nc * v[i];
                bounded(power, of + "power");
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
                    g[2 * i + 1] = bounded(Q[i] / M(i, i), of + "d " + state_name(2 * i + 1) + "/dt");
                }
                effect_common(k, g, power.expand().is_zero() ? ex(0) : power, present(ef.V), V);
            } else {
                effect_general(k, Q, power, present(ef.V), V);
            }
        }
        std::vector<ex> all{L};
        for (int a = 0; a < s.nmass; a++) { /* the positions as written: sin^2 + cos^2 may have left L */
            for (const cl_sym_expr *c : {&s.mass[a].m, &s.mass[a].x, &s.mass[a].y, &s.mass[a].z}) {
                all.push_back(build(*c, st));
            }
        }
        for (int k = 0; k < s.neff; k++) {
            all.push_back(build(s.eff[k].R, st));
            all.push_back(build(s.eff[k].V, st));
            for (int i = 0; i < n; i++) {
                all.push_back(build(s.eff[k].term[i], st));
            }
        }
        for (int i = 0; i < n; i++) {
            r.periodic[2 * i] = periodic_in(all, qs[i]);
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
                od.push_back({"dg[" + std::to_string(kk * n + i) + "]",
                              bounded(Q[i].diff(ex_to<symbol>(st.y[kk])), "effect " + std::string(s.eff[k].name) +
                                      "'s dQ_" + state_name(2 * i) + "/d " + state_name(kk))});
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
                              outs("g", gradient_of(V, "V of effect " + std::string(s.eff[k].name))), true,
                              unused("(void)p; (void)q; (void)y;"));
        }
        for (int i = 0; i < n; i++) {
            if (!Q[i].is_zero()) {
                show << "effect " << s.eff[k].name << ": Q_" << s.names[2 * i].name << " += " << readable(Q[i]) << "\n";
            }
        }
    }
};

} // namespace

extern "C" double cl_sym_time_bound(void)
{
    const char *lim = std::getenv("CHAOSLAB_DERIVE_TIMEOUT");
    if (!lim || !*lim) {
        return CL_SYM_MAX_SECONDS;
    }
    char *end = nullptr;
    double v = std::strtod(lim, &end);
    return *end || !(v > 0) || !std::isfinite(v) ? -1.0 : v;
}

extern "C" int cl_sym_derive(const struct cl_sym_system *s, struct cl_sym_result *r, char *why, size_t len)
{
    std::memset(r, 0, sizeof *r);
    place where;
    budget bud;
    bud.doing = &where.doing;
    if ((bud.max_seconds = cl_sym_time_bound()) < 0) {
        std::snprintf(why, len, "CHAOSLAB_DERIVE_TIMEOUT=%.100s is not a positive number of seconds",
                      std::getenv("CHAOSLAB_DERIVE_TIMEOUT"));
        return -1;
    }
    struct deactivate {
        ~deactivate() { active = nullptr; }
    } on_return;
    active = &bud;
    try {
        derivation d(*s, *r, where);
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
        r->at = f.at;
        std::snprintf(why, len, "%s", f.what.c_str());
    } catch (const over_budget &) {
        active = nullptr;
        r->part = where.part;
        r->part_index = where.index;
        r->at = where.blame ? where.blame->nodes : NULL;
        std::snprintf(why, len, "the derivation of %s needs more than %d MB of memory (the bound of a derivation)",
                      where.doing.c_str(), CL_SYM_MAX_MB);
    } catch (const over_time &) {
        active = nullptr;
        r->part = where.part;
        r->part_index = where.index;
        r->at = where.blame ? where.blame->nodes : NULL;
        std::snprintf(why, len, "the derivation of %s takes longer than %g s (the bound of a derivation; "
                      "CHAOSLAB_DERIVE_TIMEOUT to change it)", where.doing.c_str(), bud.max_seconds);
    } catch (const std::bad_alloc &) {
        active = nullptr;
        r->part = where.part;
        r->part_index = where.index;
        r->at = where.blame ? where.blame->nodes : NULL;
        std::snprintf(why, len, "out of memory in the derivation of %s", where.doing.c_str());
    } catch (const std::exception &x) {
        r->part = CL_SYM_PART_MODEL;
        std::snprintf(why, len, "cannot derive the equations: %s", x.what());
    }
    return -1;
}

extern "C" const char *cl_sym_version(void)
{
    static char v[32];
    std::snprintf(v, sizeof v, "%d.%d.%d", GINACLIB_MAJOR_VERSION, GINACLIB_MINOR_VERSION, GINACLIB_MICRO_VERSION);
    return v;
}

extern "C" void cl_sym_result_free(struct cl_sym_result *r)
{
    std::free(r->source);
    std::free(r->show);
    r->source = r->show = NULL;
}
