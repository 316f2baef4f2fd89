/* cprint.cc - GiNaC expressions printed as C (and, for people, in the expression language), in a
 * canonical form with common subexpressions (cprint.h): a subexpression that occurs twice is
 * computed once (a temporary), integer and half-integer powers become products and sqrt (GCC
 * turns pow(x, 0.5) into sqrt only under -ffast-math, which chaoslab does not use), and every
 * symbol becomes the C spelling its caller gives (y[3], p[0]), so no name from a scene ever
 * reaches the C text. Generic: it knows GiNaC, not the systems (symbolic.cc). */
#include "system/user/cprint.h"

extern "C" {
#include "chaoslab.h"
}

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

using namespace GiNaC;

namespace {

/* ---- C printing with common subexpressions, in a canonical form ----
 *
 * GiNaC orders the operands of sums and products by hashes seeded from addresses, which differ
 * from process to process, and normalises (a - b)^2 to (b - a)^2 by whichever term comes first.
 * Printed as GiNaC holds it, the same scene would give another C text (another cache entry) and
 * other roundings in every run. So the expressions are first rewritten into a canonical form of
 * their own (struct cnode), which depends on the mathematics alone: a sum is c times a sum whose
 * first term (in the order of the terms' canonical texts) has coefficient 1; a product is c
 * times its non-numeric factors, each with its exponent, in canonical order; an integer power
 * takes the coefficient of its base out. Equal subexpressions have equal keys; a key met twice
 * is computed once (a temporary), and every function call once. */

struct cnode;
using cref = std::shared_ptr<cnode>;

/* c * n: n == nullptr is the number c itself. */
struct cval {
    numeric c;
    cref n;
};

struct cnode {
    enum kind { SYM, ADD, MUL, POW, FUN } k;
    std::string key;                             /* canonical text */
    std::string name;                            /* SYM: its C spelling; FUN: the function */
    std::vector<std::pair<numeric, cref>> terms; /* ADD: coefficient, term; the first coefficient 1 */
    numeric constant;                            /* ADD: its number term */
    std::vector<std::pair<cref, numeric>> fac;   /* MUL: factor, integer or rational exponent */
    cval base;                                   /* POW (symbolic exponent), FUN (argument) */
    cval expo;                                   /* POW: the exponent */
};

std::string numkey(const numeric &v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

struct canonizer {
    const cl_cprint_names *spell;     /* symbol -> its C spelling; nullptr: symbols by their own names (for people) */
    std::map<std::string, cref> pool; /* one node per key */
    explicit canonizer(const cl_cprint_names *c) : spell(c) {}

    cref intern(cnode &&n)
    {
        auto it = pool.find(n.key);
        if (it != pool.end()) {
            return it->second;
        }
        auto p = std::make_shared<cnode>(std::move(n));
        pool[p->key] = p;
        return p;
    }

    cref sym(const std::string &cname)
    {
        cnode n;
        n.k = cnode::SYM;
        n.name = cname;
        n.key = cname;
        return intern(std::move(n));
    }

    static std::string vkey(const cval &v)
    {
        return v.n ? (v.c == 1 ? v.n->key : numkey(v.c) + "*" + v.n->key) : "#" + numkey(v.c);
    }

    /* A product of factors with exponents (merged by key), times c. */
    cval product(numeric c, std::vector<std::pair<cref, numeric>> fs)
    {
        std::map<std::string, std::pair<cref, numeric>> m;
        for (auto &f : fs) {
            if (f.first->k == cnode::MUL) { /* flatten */
                for (auto &g : f.first->fac) {
                    auto &slot = m[g.first->key];
                    slot.first = g.first;
                    slot.second += g.second * f.second;
                }
                continue;
            }
            auto &slot = m[f.first->key];
            slot.first = f.first;
            slot.second += f.second;
        }
        cnode n;
        n.k = cnode::MUL;
        for (auto &kv : m) {
            if (!kv.second.second.is_zero()) {
                n.fac.push_back(kv.second);
            }
        }
        if (n.fac.empty()) {
            return {c, nullptr};
        }
        if (n.fac.size() == 1 && n.fac[0].second == 1) {
            return {c, n.fac[0].first};
        }
        n.key = "*(";
        for (auto &f : n.fac) {
            n.key += f.first->key + "^" + numkey(f.second) + ",";
        }
        n.key += ")";
        return {c, intern(std::move(n))};
    }

    cval sum(const std::vector<cval> &ts)
    {
        std::map<std::string, std::pair<numeric, cref>> m;
        numeric constant = 0;
        for (auto &t : ts) {
            if (!t.n) {
                constant += t.c;
                continue;
            }
            if (t.n->k == cnode::ADD) { /* flatten c * (sum) */
                constant += t.c * t.n->constant;
                for (auto &u : t.n->terms) {
                    auto &slot = m[u.second->key];
                    slot.first += t.c * u.first;
                    slot.second = u.second;
                }
                continue;
            }
            auto &slot = m[t.n->key];
            slot.first += t.c;
            slot.second = t.n;
        }
        std::vector<std::pair<numeric, cref>> terms;
        for (auto &kv : m) {
            if (!kv.second.first.is_zero()) {
                terms.push_back(kv.second);
            }
        }
        if (terms.empty()) {
            return {constant, nullptr};
        }
        if (terms.size() == 1 && constant.is_zero()) {
            return {terms[0].first, terms[0].second};
        }
        numeric lead = terms[0].first; /* map order: the smallest key first */
        cnode n;
        n.k = cnode::ADD;
        n.constant = constant / lead;
        n.key = "+(";
        for (auto &t : terms) {
            n.terms.push_back({t.first / lead, t.second});
            n.key += numkey(t.first / lead) + "*" + t.second->key + ",";
        }
        n.key += numkey(n.constant) + ")";
        return {lead, intern(std::move(n))};
    }

    /* The node of c * n with c inside (n a sum: its coefficients times c), or nullptr. */
    cref scaled(const cval &v)
    {
        if (v.c == 1) {
            return v.n;
        }
        if (v.n->k != cnode::ADD) {
            return nullptr;
        }
        cnode n;
        n.k = cnode::ADD;
        n.constant = v.n->constant * v.c;
        n.key = "+(";
        for (auto &t : v.n->terms) {
            n.terms.push_back({t.first * v.c, t.second});
            n.key += numkey(t.first * v.c) + "*" + t.second->key + ",";
        }
        n.key += numkey(n.constant) + ")";
        return intern(std::move(n));
    }

    cval of(const ex &e)
    {
        if (is_a<numeric>(e)) {
            numeric v = ex_to<numeric>(e);
            if (!v.is_real()) {
                throw cl_cprint_error{"the equations are complex-valued"};
            }
            return {v, nullptr};
        }
        if (is_a<constant>(e)) {
            return {ex_to<numeric>(e.evalf()), nullptr};
        }
        if (is_a<symbol>(e)) {
            if (!spell) {
                return {1, sym(ex_to<symbol>(e).get_name())};
            }
            auto it = spell->find(e);
            if (it == spell->end()) {
                throw cl_cprint_error{"internal: a symbol without a C name", true};
            }
            return {1, sym(it->second)};
        }
        if (is_a<add>(e)) {
            std::vector<cval> ts;
            for (size_t i = 0; i < e.nops(); i++) {
                ts.push_back(of(e.op(i)));
            }
            return sum(ts);
        }
        if (is_a<mul>(e)) {
            numeric c = 1;
            std::vector<std::pair<cref, numeric>> fs;
            for (size_t i = 0; i < e.nops(); i++) {
                cval f = of(e.op(i));
                c *= f.c;
                if (f.n) {
                    fs.push_back({f.n, 1});
                }
            }
            return product(c, fs);
        }
        if (is_a<power>(e)) {
            cval b = of(e.op(0)), x = of(e.op(1));
            if (!x.n && b.n && x.c.is_rational()) {
                if (x.c.is_integer()) { /* (c b)^k = c^k b^k */
                    return product(b.c.power(x.c), {{b.n, x.c}});
                }
                cref sb = scaled(b); /* a fractional power of a definite base: no sign to normalise */
                if (sb) {
                    return product(1, {{sb, x.c}});
                }
            }
            if (!x.n && !b.n) {
                return {ex_to<numeric>(pow(b.c, x.c).evalf()), nullptr};
            }
            cnode n;
            n.k = cnode::POW;
            n.base = b;
            n.expo = x;
            n.key = "^(" + vkey(b) + "," + vkey(x) + ")";
            return {1, intern(std::move(n))};
        }
        if (is_a<function>(e)) {
            std::string fn = ex_to<function>(e).get_name(), c;
            if (fn == "sin" || fn == "cos" || fn == "tan" || fn == "exp" || fn == "log") c = fn;
            else if (fn == "abs") c = "fabs";
            else throw cl_cprint_error{"the equations need the function " + fn +
                                                   ", which chaoslab cannot print as C"};
            cnode n;
            n.k = cnode::FUN;
            n.name = c;
            n.base = of(e.op(0));
            n.key = c + "(" + vkey(n.base) + ")";
            return {1, intern(std::move(n))};
        }
        std::ostringstream os;
        os << e;
        throw cl_cprint_error{"cannot print '" + os.str() + "' as C"};
    }
};

struct emitter {
    std::map<std::string, int> count;
    std::map<std::string, std::string> temp;
    std::ostringstream body;
    int ntemp = 0;

    static std::string number(const numeric &v)
    {
        char buf[48];
        double d = v.to_double();
        if (!std::isfinite(d)) {
            throw cl_cprint_error{"the equations hold a number beyond the range of a double (" +
                                                numkey(v).substr(0, 40) + (numkey(v).size() > 40 ? "..." : "") +
                                                "): rescale the parameters or the exponents"};
        }
        std::snprintf(buf, sizeof buf, "%.17g", d);
        std::string s(buf);
        if (s.find_first_of(".eni") == std::string::npos) {
            s += ".0";
        }
        return d < 0 ? "(" + s + ")" : s;
    }

    void tally(const cref &n)
    {
        if (!n || n->k == cnode::SYM) {
            return;
        }
        if (count[n->key]++ > 0) {
            return; /* its parts are counted once, where it is computed */
        }
        if (n->k == cnode::ADD) {
            for (auto &t : n->terms) tally(t.second);
        } else if (n->k == cnode::MUL) {
            for (auto &f : n->fac) tally(f.first);
        } else {
            tally(n->base.n);
            tally(n->expo.n);
        }
    }

    std::string declare(const cref &n, const std::string &s)
    {
        std::string nm = "t" + std::to_string(ntemp++);
        body << "    const double " << nm << " = " << s << ";\n";
        temp[n->key] = nm;
        return nm;
    }

    /* n as a named value (a temporary unless a symbol): for a base used several times. */
    std::string named(const cref &n)
    {
        std::string s = emit(n);
        if (n->k == cnode::SYM || temp.count(n->key)) {
            return s;
        }
        return declare(n, s);
    }

    std::string val(const cval &v)
    {
        if (!v.n) {
            return number(v.c);
        }
        std::string s = emit(v.n);
        return v.c == 1 ? s : v.c == -1 ? "(-" + s + ")" : "(" + number(v.c) + " * " + s + ")";
    }

    /* b^k for a rational k: products for |k| <= 8, sqrt for halves, pow otherwise. */
    std::string power_c(const cref &b, const numeric &k)
    {
        numeric a = abs(k);
        std::string r;
        if (k.is_integer() && a <= 8) {
            long n = a.to_long();
            std::string x = named(b), sq = "(" + x + " * " + x + ")";
            r = n == 1 ? x : n == 2 ? sq : n == 3 ? "(" + sq + " * " + x + ")" : n == 4 ? "(" + sq + " * " + sq + ")"
              : n == 5 ? "(" + sq + " * " + sq + " * " + x + ")" : n == 6 ? "(" + sq + " * " + sq + " * " + sq + ")"
              : n == 7 ? "(" + sq + " * " + sq + " * " + sq + " * " + x + ")"
                       : "(" + sq + " * " + sq + " * " + sq + " * " + sq + ")";
        } else if (k.is_rational() && k.denom() == 2 && a <= 8) {
            std::string x = named(b), sk = "sqrt:" + b->key;
            auto hit = temp.find(sk);
            if (hit != temp.end()) {
                r = hit->second;
            } else { /* every square root once */
                r = "t" + std::to_string(ntemp++);
                body << "    const double " << r << " = sqrt(" << x << ");\n";
                temp[sk] = r;
            }
            if (a > 1) {
                r = "(" + r + " * " + power_c(b, (a - numeric(1, 2))) + ")";
            }
        } else {
            return "pow(" + emit(b) + ", " + number(k) + ")";
        }
        return k.is_negative() ? "(1.0 / " + r + ")" : r;
    }

    std::string emit(const cref &n)
    {
        if (n->k == cnode::SYM) {
            return n->name;
        }
        auto hit = temp.find(n->key);
        if (hit != temp.end()) {
            return hit->second;
        }
        std::string s;
        switch (n->k) {
        case cnode::ADD:
            s = "(";
            for (size_t i = 0; i < n->terms.size(); i++) {
                s += (i ? " + " : "") + val({n->terms[i].first, n->terms[i].second});
            }
            if (!n->constant.is_zero()) {
                s += " + " + number(n->constant);
            }
            s += ")";
            break;
        case cnode::MUL: {
            std::string num, den;
            for (auto &f : n->fac) {
                if (f.second.is_negative()) {
                    den += (den.empty() ? "" : " * ") + power_c(f.first, -f.second);
                } else {
                    num += (num.empty() ? "" : " * ") + power_c(f.first, f.second);
                }
            }
            s = num.empty() ? "(1.0 / (" + den + "))" : den.empty() ? "(" + num + ")" : "(" + num + " / (" + den + "))";
            break;
        }
        case cnode::POW:
            s = "pow(" + val(n->base) + ", " + val(n->expo) + ")";
            break;
        case cnode::FUN:
            return declare(n, n->name + "(" + val(n->base) + ")"); /* every call once */
        default:
            break;
        }
        auto c = count.find(n->key);
        if (c != count.end() && c->second > 1) {
            return declare(n, s);
        }
        return s;
    }
};

/* For people: the canonical form (so the text, like the C, is the same in every process) in the
 * scene's names and the expression language: 1/2*m*v^2, sqrt(...), fractions p/q up to 6 digits. */
struct infix {
    static std::string number(const numeric &v)
    {
        if (v.is_integer() || (v.is_rational() && abs(v.denom()) < 1000000 && abs(v.numer()) < 1000000)) {
            return numkey(v);
        }
        char b[40];
        return cl_expr_format(v.to_double(), b, sizeof b);
    }

    static std::string power(const std::string &b, const numeric &k, bool atom)
    {
        if (k == numeric(1, 2)) return "sqrt(" + b + ")";
        std::string base = atom ? b : "(" + b + ")";
        if (k == 1) return base;
        return base + "^" + (k.is_negative() || !k.is_integer() ? "(" + number(k) + ")" : number(k));
    }

    static bool is_atom(const cref &n) { return n->k != cnode::ADD; }

    static std::string product(const cref &n)
    {
        std::string num, den;
        for (auto &f : n->fac) {
            std::string b = node(f.first);
            bool atom = is_atom(f.first);
            if (f.second.is_negative()) {
                den += (den.empty() ? "" : "*") + power(b, -f.second, atom);
            } else {
                num += (num.empty() ? "" : "*") + power(b, f.second, atom);
            }
        }
        int nden = 0;
        for (auto &f : n->fac) {
            nden += f.second.is_negative();
        }
        return (num.empty() ? "1" : num) + (den.empty() ? "" : nden > 1 ? "/(" + den + ")" : "/" + den);
    }

    /* c * (the text of n), with its sign in front. */
    static std::string term(const numeric &c, const cref &n)
    {
        std::string body = n->k == cnode::ADD ? "(" + node(n) + ")" : node(n);
        if (c == 1) return body;
        if (c == -1) return "-" + body;
        return number(c) + "*" + body;
    }

    static std::string node(const cref &n)
    {
        switch (n->k) {
        case cnode::SYM: return n->name;
        case cnode::FUN: return n->name + "(" + val(n->base) + ")";
        case cnode::POW: return "(" + val(n->base) + ")^(" + val(n->expo) + ")";
        case cnode::MUL: return product(n);
        case cnode::ADD: {
            std::string s;
            for (auto &t : n->terms) {
                std::string x = term(t.first, t.second);
                s += s.empty() ? x : (x[0] == '-' ? " - " + x.substr(1) : " + " + x);
            }
            if (!n->constant.is_zero()) {
                std::string x = number(n->constant);
                s += x[0] == '-' ? " - " + x.substr(1) : " + " + x;
            }
            return s;
        }
        }
        return "?";
    }

    static std::string val(const cval &v)
    {
        if (!v.n) return number(v.c);
        return term(v.c, v.n);
    }
};

} // namespace

std::string cl_cprint_function(const cl_cprint_names &c, const std::string &sig, const std::vector<cl_cprint_output> &outs,
                               bool add, const std::string &tail)
{
    canonizer cz(&c);
    emitter em;
    std::vector<cval> vals;
    for (auto &o : outs) {
        vals.push_back(cz.of(o.value));
        em.tally(vals.back().n);
    }
    std::ostringstream lines;
    for (size_t i = 0; i < outs.size(); i++) {
        const cl_cprint_output &o = outs[i];
        if (add && o.value.is_zero()) {
            continue;
        }
        std::string v = em.val(vals[i]);
        lines << "    " << o.lhs << (add ? " += " : " = ") << v << ";\n";
    }
    std::ostringstream f;
    f << sig << "\n{\n" << em.body.str() << lines.str() << tail << "}\n\n";
    return f.str();
}

std::string cl_cprint_readable(const ex &e)
{
    canonizer cz(nullptr);
    cval v = cz.of(e);
    return v.n && v.n->k == cnode::ADD && v.c == 1 ? infix::node(v.n) : infix::val(v);
}
