/* ginac_probe.cc - GiNaC 1.8 as the computer-algebra side of user-defined systems (a probe, not
 * part of chaoslab).
 *
 * Spring pendulum: parses the Lagrangian text over a strict symbol table of realsymbols, derives
 * M = d2L/dqdot2, b_i = dL/dq_i - sum_j d2L/(dqdot_i dq_j) qdot_j, the energy
 * E = sum_i qdot_i dL/dqdot_i - L, the first-order system f = (gamma_dot, b_0/M_00, theta_dot,
 * b_1/M_11) (M is constant and diagonal here; checked) and its 4 x 4 Jacobian. Lorenz: parses the
 * three right-hand sides and derives the 3 x 3 Jacobian. Times each phase (median of REPS fresh
 * runs, and the first run), reports expression sizes and what simplification GiNaC does, and
 * writes C for rhs/jac/energy twice into OUTDIR:
 *   *_csrc.c  GiNaC's own print_csrc_double output, one assignment per component;
 *   *_cse.c   a small printer of the same trees: common subexpressions (nodes that occur more than
 *             once over all outputs) bound once to const doubles, x^2 as x*x, x^(1/2) as sqrt(x),
 *             x^(-1/2) as 1/sqrt(x), negative powers as divisions.
 * GiNaC orders the terms of sums and products by hash values seeded from an address (the type's
 * name string), so under address-space randomisation the same input gives differently ordered, and
 * differently rounded, C in different processes; bench/bench-symbolic counts the distinct texts.
 * Usage: ginac_probe OUTDIR [REPS]   Prints markdown. */
#include <ginac/ginac.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include "systems.h"
}

using namespace GiNaC;

static double now_s()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

static double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static std::string str(const ex &e)
{
    std::ostringstream os;
    os << e;
    return os.str();
}

static size_t nodes(const ex &e)
{
    size_t n = 0;
    for (const_preorder_iterator i = e.preorder_begin(); i != e.preorder_end(); ++i) {
        n++;
    }
    return n;
}

/* ---- the C printer with common-subexpression elimination ---- */

struct CsePrinter {
    std::map<ex, std::string, ex_is_less> names;  /* symbols -> y[i]/p[i]; hoisted nodes -> tN */
    std::map<ex, int, ex_is_less> count;
    std::ostringstream body;
    int ntemp = 0;

    void count_nodes(const ex &e)
    {
        if (is_a<symbol>(e) || is_a<numeric>(e)) {
            return;
        }
        if (count[e]++ > 0) {
            return; /* children already counted once for this shared node */
        }
        if (is_a<power>(e) && is_a<numeric>(e.op(1)) && ex_to<numeric>(e.op(1)).is_negative()) {
            count_nodes(pow(e.op(0), -e.op(1))); /* printed as 1/(base^-exponent): share that */
            return;
        }
        for (size_t i = 0; i < e.nops(); i++) {
            count_nodes(e.op(i));
        }
    }

    static std::string num(const numeric &n)
    {
        std::ostringstream os;
        os.precision(17);
        os << n.to_double();
        std::string s = os.str();
        if (s.find_first_of(".e") == std::string::npos) {
            s += ".0";
        }
        return n.to_double() < 0 ? "(" + s + ")" : s;
    }

    std::string ipow(const std::string &b, long n)
    {
        std::string s = b;
        for (long i = 1; i < n; i++) {
            s += "*" + b;
        }
        return n > 1 ? "(" + s + ")" : s;
    }

    /* A factor of a product as numerator text, or as denominator text when its exponent is
     * negative (returns true in *denom). */
    std::string factor(const ex &f, bool *denom)
    {
        *denom = false;
        if (is_a<power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative()) {
            *denom = true;
            return print(pow(f.op(0), -f.op(1)));
        }
        return print(f);
    }

    std::string raw(const ex &e)
    {
        if (is_a<numeric>(e)) {
            return num(ex_to<numeric>(e));
        }
        if (is_a<add>(e)) {
            std::string s;
            for (size_t i = 0; i < e.nops(); i++) {
                s += (i ? " + " : "") + print(e.op(i));
            }
            return "(" + s + ")";
        }
        if (is_a<mul>(e)) {
            std::string n, d;
            for (size_t i = 0; i < e.nops(); i++) {
                bool den;
                std::string t = factor(e.op(i), &den);
                std::string &s = den ? d : n;
                s += (s.empty() ? "" : "*") + t;
            }
            if (n.empty()) {
                n = "1.0";
            }
            return d.empty() ? "(" + n + ")" : "(" + n + "/(" + d + "))";
        }
        if (is_a<power>(e)) {
            std::string b = print(e.op(0));
            const ex &x = e.op(1);
            if (is_a<numeric>(x)) {
                const numeric &n = ex_to<numeric>(x);
                if (n.is_pos_integer() && n.to_long() <= 4) {
                    return ipow(b, n.to_long());
                }
                if (n.is_negative()) {
                    return "(1.0/" + print(pow(e.op(0), -x)) + ")";
                }
                if (n == numeric(1, 2)) {
                    return "sqrt(" + b + ")";
                }
                if (n == numeric(3, 2)) {
                    return "(" + b + "*sqrt(" + b + "))";
                }
            }
            return "pow(" + b + ", " + print(x) + ")";
        }
        if (is_a<function>(e)) {
            std::string s = ex_to<function>(e).get_name() + "(";
            for (size_t i = 0; i < e.nops(); i++) {
                s += (i ? ", " : "") + print(e.op(i));
            }
            return s + ")";
        }
        throw std::runtime_error("cse printer: unexpected " + str(e));
    }

    std::string print(const ex &e)
    {
        auto it = names.find(e);
        if (it != names.end()) {
            return it->second;
        }
        if (is_a<symbol>(e)) {
            throw std::runtime_error("cse printer: unknown symbol " + str(e));
        }
        std::string s = raw(e);
        if (!is_a<numeric>(e) && count[e] > 1) {
            std::string t = "t" + std::to_string(ntemp++);
            body << "    const double " << t << " = " << s << ";\n";
            names[e] = t;
            return t;
        }
        return s;
    }

    /* One function: out[i] = e[i]. */
    std::string emit(const std::string &head, const std::string &out, const std::vector<ex> &es)
    {
        std::map<ex, std::string, ex_is_less> saved = names;
        count.clear();
        body.str("");
        ntemp = 0;
        for (const ex &e : es) {
            count_nodes(e);
        }
        std::ostringstream assigns;
        for (size_t i = 0; i < es.size(); i++) {
            std::string s = print(es[i]);
            if (out == "return") {
                assigns << "    return " << s << ";\n";
            } else {
                assigns << "    " << out << "[" << i << "] = " << s << ";\n";
            }
        }
        names = saved;
        return head + "\n{\n    (void)t;\n" + body.str() + assigns.str() + (out == "return" ? "" : "    return 0;\n") + "}\n";
    }
};

/* ---- GiNaC's own C printer ---- */

static std::string csrc_function(const std::string &head, const std::string &out, const std::vector<ex> &es,
                                 const exmap &to_c)
{
    std::ostringstream os;
    os << head << "\n{\n    (void)t;\n";
    for (size_t i = 0; i < es.size(); i++) {
        ex c = es[i].subs(to_c);
        if (out == "return") {
            os << "    return ";
        } else {
            os << "    " << out << "[" << i << "] = ";
        }
        c.print(print_csrc_double(os));
        os << ";\n";
    }
    if (out != "return") {
        os << "    return 0;\n";
    }
    os << "}\n";
    return os.str();
}

static const char *HEAD_RHS = "int rhs(double t, const double *y, double *f, const double *p)";
static const char *HEAD_JAC = "int jac(double t, const double *y, double *J, const double *p)";
static const char *HEAD_ENERGY = "double energy(double t, const double *y, const double *p)";
static const char *PRELUDE = "/* generated */\n#include <math.h>\n"
                             "int rhs(double t, const double *y, double *f, const double *p);\n"
                             "int jac(double t, const double *y, double *J, const double *p);\n"
                             "double energy(double t, const double *y, const double *p);\n";

struct Derived {
    std::vector<ex> f, J, E; /* E empty for Lorenz */
    ex M[2][2], b[2];
    double t_parse, t_derive, t_jac;
};

static symtab make_table(const char *const *ys, int ny, const char *const *ps, int np,
                         std::vector<symbol> &ysym, std::vector<symbol> &psym)
{
    symtab table;
    ysym.clear();
    psym.clear();
    for (int i = 0; i < ny; i++) {
        ysym.push_back(realsymbol(ys[i]));
        table[ys[i]] = ysym.back();
    }
    for (int i = 0; i < np; i++) {
        psym.push_back(realsymbol(ps[i]));
        table[ps[i]] = psym.back();
    }
    return table;
}

static Derived derive_sp(std::vector<symbol> &y, std::vector<symbol> &p)
{
    Derived d;
    double t0 = now_s();
    symtab table = make_table(sp_y, SP_NY, sp_p, SP_NP, y, p);
    parser reader(table);
    reader.strict = true;
    ex L = reader(SP_LAGRANGIAN);
    double t1 = now_s();
    const symbol &g = y[0], &gd = y[1], &th = y[2], &thd = y[3];
    symbol q[2] = {g, th}, qd[2] = {gd, thd};
    ex dLdqd[2], dLdq[2];
    for (int i = 0; i < 2; i++) {
        dLdqd[i] = L.diff(qd[i]);
        dLdq[i] = L.diff(q[i]);
    }
    for (int i = 0; i < 2; i++) {
        ex s = 0;
        for (int j = 0; j < 2; j++) {
            d.M[i][j] = dLdqd[i].diff(qd[j]);
            s += dLdqd[i].diff(q[j]) * qd[j];
        }
        d.b[i] = dLdq[i] - s;
    }
    d.E.push_back(gd * dLdqd[0] + thd * dLdqd[1] - L);
    /* M is checked to be constant and diagonal in run() */
    d.f = {gd, d.b[0] / d.M[0][0], thd, d.b[1] / d.M[1][1]};
    double t2 = now_s();
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            d.J.push_back(d.f[i].diff(y[j]));
        }
    }
    double t3 = now_s();
    d.t_parse = t1 - t0;
    d.t_derive = t2 - t1;
    d.t_jac = t3 - t2;
    return d;
}

static Derived derive_lz(std::vector<symbol> &y, std::vector<symbol> &p)
{
    Derived d;
    double t0 = now_s();
    symtab table = make_table(lz_y, LZ_NY, lz_p, LZ_NP, y, p);
    parser reader(table);
    reader.strict = true;
    for (int i = 0; i < LZ_NY; i++) {
        d.f.push_back(reader(lz_rhs[i]));
    }
    double t1 = now_s();
    for (int i = 0; i < LZ_NY; i++) {
        for (int j = 0; j < LZ_NY; j++) {
            d.J.push_back(d.f[i].diff(y[j]));
        }
    }
    double t2 = now_s();
    d.t_parse = t1 - t0;
    d.t_derive = 0;
    d.t_jac = t2 - t1;
    return d;
}

static size_t text_size(const std::vector<ex> &es)
{
    size_t n = 0;
    for (const ex &e : es) {
        n += str(e).size();
    }
    return n;
}

static size_t node_count(const std::vector<ex> &es)
{
    size_t n = 0;
    for (const ex &e : es) {
        n += nodes(e);
    }
    return n;
}

static void write_file(const std::string &path, const std::string &text)
{
    std::ofstream o(path);
    o << text;
    if (!o) {
        throw std::runtime_error("cannot write " + path);
    }
}

struct Result {
    double parse_ms, derive_ms, jac_ms, total_ms, first_ms, csrc_ms, cse_ms;
    size_t csrc_bytes, cse_bytes, ntemps;
};

static Result run(const char *sysname, bool sp, const std::string &outdir, int reps)
{
    std::vector<double> tp, td, tj, tt;
    double first = 0;
    Derived d;
    std::vector<symbol> y, p;
    for (int r = 0; r < reps; r++) {
        d = sp ? derive_sp(y, p) : derive_lz(y, p);
        double tot = d.t_parse + d.t_derive + d.t_jac;
        if (r == 0) {
            first = tot;
        }
        tp.push_back(d.t_parse);
        td.push_back(d.t_derive);
        tj.push_back(d.t_jac);
        tt.push_back(tot);
    }
    if (sp) {
        if (!d.M[0][1].is_zero() || !d.M[1][0].is_zero() || d.M[0][0].has(y[0]) || d.M[0][0].has(y[1]) ||
            d.M[0][0].has(y[2]) || d.M[0][0].has(y[3]) || d.M[1][1].has(y[0]) || d.M[1][1].has(y[2])) {
            std::fprintf(stderr, "ginac_probe: M is not constant diagonal: %s\n", str(d.M[0][0]).c_str());
            std::exit(1);
        }
        std::printf("GiNaC %s: M = [[%s, %s], [%s, %s]] (constant, diagonal)\n\n", sysname, str(d.M[0][0]).c_str(),
                    str(d.M[0][1]).c_str(), str(d.M[1][0]).c_str(), str(d.M[1][1]).c_str());
    }

    /* C text, both printers; timed as median of reps too */
    exmap to_c;
    CsePrinter cp;
    for (size_t i = 0; i < y.size(); i++) {
        std::string n = "y[" + std::to_string(i) + "]";
        to_c[y[i]] = symbol(n);
        cp.names[y[i]] = n;
    }
    for (size_t i = 0; i < p.size(); i++) {
        std::string n = "p[" + std::to_string(i) + "]";
        to_c[p[i]] = symbol(n);
        cp.names[p[i]] = n;
    }
    std::string csrc, cse;
    std::vector<double> tc, te;
    size_t ntemps = 0;
    for (int r = 0; r < reps; r++) {
        double t0 = now_s();
        csrc = PRELUDE;
        csrc += csrc_function(HEAD_RHS, "f", d.f, to_c) + csrc_function(HEAD_JAC, "J", d.J, to_c);
        csrc += sp ? csrc_function(HEAD_ENERGY, "return", d.E, to_c)
                   : std::string(HEAD_ENERGY) + "\n{\n    (void)t; (void)y; (void)p;\n    return 0.0;\n}\n";
        double t1 = now_s();
        cse = PRELUDE;
        cse += cp.emit(HEAD_RHS, "f", d.f);
        ntemps = cp.ntemp;
        cse += cp.emit(HEAD_JAC, "J", d.J);
        cse += sp ? cp.emit(HEAD_ENERGY, "return", d.E)
                  : std::string(HEAD_ENERGY) + "\n{\n    (void)t; (void)y; (void)p;\n    return 0.0;\n}\n";
        double t2 = now_s();
        tc.push_back(t1 - t0);
        te.push_back(t2 - t1);
    }
    std::string base = outdir + "/" + (sp ? "sp" : "lz");
    write_file(base + "_csrc.c", csrc);
    write_file(base + "_cse.c", cse);

    std::printf("GiNaC %s expression sizes (GiNaC's own text; nodes in parentheses): f %zu B (%zu), J %zu B (%zu)",
                sysname, text_size(d.f), node_count(d.f), text_size(d.J), node_count(d.J));
    if (sp) {
        std::printf(", b %zu B, E %zu B (%zu)", text_size({d.b[0], d.b[1]}), text_size(d.E), node_count(d.E));
    }
    std::printf("\n\n");

    Result res;
    res.parse_ms = 1e3 * median(tp);
    res.derive_ms = 1e3 * median(td);
    res.jac_ms = 1e3 * median(tj);
    res.total_ms = 1e3 * median(tt);
    res.first_ms = 1e3 * first;
    res.csrc_ms = 1e3 * median(tc);
    res.cse_ms = 1e3 * median(te);
    res.csrc_bytes = csrc.size();
    res.cse_bytes = cse.size();
    res.ntemps = ntemps;
    return res;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: ginac_probe OUTDIR [REPS]\n");
        return 2;
    }
    std::string outdir = argv[1];
    int reps = argc > 2 ? std::atoi(argv[2]) : 21;
    try {
        /* simplification: what diff returns without any further call */
        symbol x("x"), yy("y");
        std::printf("GiNaC simplification on construction: d/dx x^2 -> `%s`; d/dx (sin(x)^2 + cos(x)^2) -> `%s`; "
                    "x*1 + 0*y + 2*3 -> `%s`; (x+y)^2 - (x+y)^2 -> `%s`; expand((x+y)^2) - x^2 - 2*x*y - y^2 -> `%s`\n\n",
                    str(pow(x, 2).diff(x)).c_str(), str((pow(sin(x), 2) + pow(cos(x), 2)).diff(x)).c_str(),
                    str(x * 1 + 0 * yy + 2 * 3).c_str(), str(pow(x + yy, 2) - pow(x + yy, 2)).c_str(),
                    str(expand(pow(x + yy, 2)) - pow(x, 2) - 2 * x * yy - pow(yy, 2)).c_str());
        Result sp = run("spring pendulum", true, outdir, reps);
        Result lz = run("Lorenz", false, outdir, reps);
        std::printf("| GiNaC 1.8 (median of %d) | parse | derive M, b, E, f | Jacobian | total | first run | "
                    "C print (csrc) | C print (CSE) | C text csrc / CSE | CSE temporaries in rhs |\n",
                    reps);
        std::printf("|:---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        const Result *rs[2] = {&sp, &lz};
        const char *nm[2] = {"spring pendulum", "Lorenz"};
        for (int i = 0; i < 2; i++) {
            const Result &r = *rs[i];
            std::printf("| %s | %.3f ms | %.3f ms | %.3f ms | %.3f ms | %.3f ms | %.3f ms | %.3f ms | %zu B / %zu B | %zu |\n",
                        nm[i], r.parse_ms, r.derive_ms, r.jac_ms, r.total_ms, r.first_ms, r.csrc_ms, r.cse_ms,
                        r.csrc_bytes, r.cse_bytes, r.ntemps);
        }
        std::printf("\n");
    } catch (const std::exception &e) {
        std::fprintf(stderr, "ginac_probe: %s\n", e.what());
        return 1;
    }
    return 0;
}
