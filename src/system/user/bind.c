/* bind.c - a system written in the scene made runnable: the derivation (symbolic.cc) of what
 * read.c read, the compiled code (compiled.c), and the struct cl_system (and its effects) the
 * rest of chaoslab sees, whose callbacks call the compiled functions (or a factory's struct
 * cl_user_ops when the equations stay implicit). */
#include "system/user/user.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the instance's callbacks: the compiled functions behind the system's signatures ---- */

static int u_rhs(double t, const double *y, double *f, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    return u->bind.rhs(t, y, f, p);
}

static void u_jac(double t, const double *y, double *J, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    u->bind.jac(t, y, J, p);
}

static double u_energy(const double *y, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    return u->bind.energy(y, p);
}

static void u_grad(const double *y, double *g, const double *p, const void *ctx)
{
    const struct cl_user *u = ctx;
    u->bind.grad(y, g, p);
}

/* An effect's callbacks: ctx is its own struct cl_user_effect (u->bind.eff[k]). */
static void e_rhs(double t, const double *y, double *f, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    x->rhs(t, y, f, p, q);
}

static void e_jac(double t, const double *y, double *J, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    x->jac(t, y, J, p, q);
}

static double e_power(double t, const double *y, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    return x->power(t, y, p, q);
}

static double e_energy(const double *y, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    return x->energy(y, p, q);
}

static void e_grad(const double *y, double *g, const double *p, const double *q, const void *ctx)
{
    const struct cl_user_effect *x = ctx;
    x->grad(y, g, p, q);
}

/* The callbacks of explicit equations (dy/dt = f compiled as it is). */
static const struct cl_user_ops explicit_ops = {u_rhs, u_jac, e_rhs, e_jac};

static void *need(struct cl_user *u, const char *name, int *missing)
{
    void *f = cl_compiled_sym(&u->bind.code, name);
    if (!f) {
        *missing = 1;
    }
    return f;
}

/* Only the enabled effects are derived and compiled: on[] (their cl_sym_effect, non of them) and
 * u->bind.ecompiled; the effect parameters' names re-indexed to the compiled effects. */
static int select_effects(struct cl_user *u, struct cl_sym_effect *on)
{
    int non = 0;
    for (int k = 0; k < u->read.neff; k++) {
        if (u->read.eon[k]) {
            u->bind.ecompiled[k] = non;
            on[non] = u->read.symeff[k];
            on[non].name = u->read.ename[k];
            non++;
        }
    }
    for (int k = 0; k < u->read.nnames; k++) {
        if (u->read.names[k].role == CL_SYM_EPARAM) {
            u->read.names[k].eff = u->bind.ecompiled[u->read.names[k].eff];
        }
    }
    return non;
}

/* The entry a failed derivation's message names: the expression whose derivation failed, else the
 * effect's, the invariant's or the model's first entry. */
static const struct cl_scene_entry *failed_entry(const struct cl_user *u, const struct cl_sym_result *r)
{
    const struct cl_scene_entry *en = NULL;
    if (r->part == CL_SYM_PART_EFFECT) {
        int k = 0, seen = -1;
        for (; k < u->read.neff; k++) {
            seen += u->read.eon[k];
            if (seen == r->part_index) {
                break;
            }
        }
        en = k < u->read.neff && u->read.effect_expr_from[k] < u->read.effect_expr_to[k]
                 ? u->read.expr[u->read.effect_expr_from[k]].ent : NULL;
    } else if (r->part == CL_SYM_PART_ENERGY) {
        for (int x = 0; x < u->read.nexpr; x++) {
            if (strstr(u->read.expr[x].ent->key, "invariant.")) {
                en = u->read.expr[x].ent;
            }
        }
    } else if (u->read.nexpr > 0) {
        en = u->read.expr[0].ent; /* the model: L, T or the first equation */
        for (int x = 0; x < u->read.nexpr; x++) {
            if (strcmp(u->read.expr[x].ent->key, "lagrangian.L") == 0 || strcmp(u->read.expr[x].ent->key, "lagrangian.T") == 0) {
                en = u->read.expr[x].ent;
                break;
            }
        }
    }
    for (int x = 0; r->at && x < u->read.nexpr; x++) { /* the expression whose derivation failed */
        en = u->read.expr[x].nodes == r->at ? u->read.expr[x].ent : en;
    }
    return en;
}

/* The compiled functions of the system and of each declared effect, and the struct cl_effect
 * of each, with ops's effect callbacks and its own ctx u->bind.eff[k]. 1 when one is missing. */
static int bind_functions(struct cl_user *u, const struct cl_sym_result *r, const struct cl_user_ops *ops)
{
    int missing = 0;
    if (u->bind.general) {
        u->bind.mb = (cl_u_mb_fn)need(u, "cl_u_mb", &missing);
        u->bind.dmb = (cl_u_dmb_fn)need(u, "cl_u_dmb", &missing);
    } else {
        u->bind.rhs = (cl_u_rhs_fn)need(u, "cl_u_rhs", &missing);
        u->bind.jac = (cl_u_jac_fn)need(u, "cl_u_jac", &missing);
    }
    if (r->has_energy) {
        u->bind.energy = (cl_u_energy_fn)need(u, "cl_u_energy", &missing);
        u->bind.grad = (cl_u_grad_fn)need(u, "cl_u_grad", &missing);
    }
    for (int k = 0; k < u->read.neff; k++) {
        struct cl_effect *ef = &u->bind.effects[k];
        struct cl_user_effect *x = &u->bind.eff[k];
        x->u = u;
        snprintf(u->bind.edoc[k], sizeof u->bind.edoc[k], "effect [effect.%s] of the scene", u->read.ename[k]);
        *ef = (struct cl_effect){.name = u->read.ename[k], .doc = u->bind.edoc[k], .params = u->read.eparams[k],
                                 .rhs = ops->effect_rhs, .jac = ops->effect_jac, .separable = 0,
                                 .not_separable = "has terms that depend on the velocities (or a state-dependent mass matrix)",
                                 .ctx = x};
        int c = u->bind.ecompiled[k];
        if (c < 0) {
            continue; /* off: nothing compiled, never called */
        }
        char nm[64];
#define SYM(field, type, suffix)                                                                                       \
    snprintf(nm, sizeof nm, "cl_u_e%d_%s", c, suffix);                                                                 \
    x->field = (type)need(u, nm, &missing)
        if (u->bind.general) {
            SYM(g, cl_u_eg_fn, "g");
            SYM(dg, cl_u_eg_fn, "dg");
        } else {
            SYM(rhs, cl_u_erhs_fn, "rhs");
            SYM(jac, cl_u_erhs_fn, "jac");
        }
        if (r->eff_power[c]) {
            SYM(power, cl_u_epower_fn, "power");
            ef->power = e_power;
        }
        if (r->eff_energy[c]) {
            SYM(energy, cl_u_eenergy_fn, "energy");
            SYM(grad, cl_u_egrad_fn, "grad");
            ef->energy = e_energy;
            ef->grad = e_grad;
        }
#undef SYM
        ef->separable = r->eff_separable[c];
    }
    return missing;
}

/* u->sys, the struct cl_system the rest of chaoslab sees. */
static void fill_system(struct cl_user *u, const struct cl_sym_result *r, const struct cl_user_ops *ops)
{
    u->read.params[u->read.np] = (struct cl_param){NULL, 0, NULL, CL_ANY, NULL};
    for (int k = 0; k < u->read.neff; k++) {
        u->read.eparams[k][u->read.neparam[k]] = (struct cl_param){NULL, 0, NULL, CL_ANY, NULL};
    }
    struct cl_system *s = &u->sys;
    s->dim = u->read.dim;
    s->state_names = u->read.state_ptr;
    s->state_units = u->read.unit_ptr;
    s->initial = u->read.initial;
    s->params = u->read.params;
    s->effects = u->read.neff ? u->bind.effects : NULL;
    s->rhs = ops->rhs;
    s->jac = ops->jac;
    s->energy = r->has_energy ? u_energy : NULL;
    s->grad = r->has_energy ? u_grad : NULL;
    s->singular = "the right-hand side is not finite there (a division by zero, sqrt or log of a negative number, "
                  "or a singular mass matrix)";
    s->rate_of = u->kind == CL_SYM_LAGRANGIAN ? u->read.rate_of : NULL;
    s->separable = u->kind == CL_SYM_LAGRANGIAN && r->separable;
    snprintf(u->bind.not_sep, sizeof u->bind.not_sep, "%s", r->not_separable);
    s->not_separable = u->bind.not_sep;
    if (u->bind.code.cached) {
        snprintf(u->bind.code_note, sizeof u->bind.code_note, "equations derived in %.3f s; code from the cache (%s.so), "
                 "loaded in %.3f s", u->bind.derive_seconds, u->bind.code.key, u->bind.code.seconds);
    } else {
        snprintf(u->bind.code_note, sizeof u->bind.code_note, "equations derived in %.3f s; compiled by %.200s in %.3f s "
                 "(cache key %s)", u->bind.derive_seconds, u->bind.code.compiler, u->bind.code.seconds, u->bind.code.key);
    }
    s->code_note = u->bind.code_note;
    s->equations = u->bind.equations;
    s->energy_unit = u->read.eunit;
    for (int i = 0; i < u->read.dim && !u->read.angles_declared; i++) { /* declared (only those), else inferred; */
        u->read.angle[i] = r->periodic[i] ? CL_ANGLE_INFERRED : CL_ANGLE_NONE;   /* [units] rad alone makes none */
    }
    s->angles = u->read.angle;
    s->ctx = u;
}

enum cl_status cl_user_finish(struct cl_user *u, const struct cl_user_ops *general, struct cl_error *e)
{
    char why[1200];
    enum cl_status st = cl_user_read_owners(u, e);
    if (st != CL_OK) {
        return st;
    }
    struct cl_sym_effect on[CL_MAX_EFFECTS]; /* u->read.sym.eff during the derivation */
    int non = select_effects(u, on);
    u->read.sym.kind = u->kind;
    u->read.sym.dim = u->read.dim;
    u->read.sym.ncoord = u->read.ncoord;
    u->read.sym.nnames = u->read.nnames;
    u->read.sym.names = u->read.names;
    u->read.sym.neff = non;
    u->read.sym.eff = on;
    struct cl_sym_result r;
    if (cl_sym_time_bound() < 0) {
        return cl_error_set(e, CL_ERR_USAGE, "CHAOSLAB_DERIVE_TIMEOUT=%.100s is not a positive number of seconds",
                            getenv("CHAOSLAB_DERIVE_TIMEOUT"));
    }
    double t0 = cl_util_clock_now();
    int drc = cl_sym_derive(&u->read.sym, &r, why, sizeof why);
    u->bind.derive_seconds = cl_util_clock_now() - t0;
    if (drc != 0) {
        return cl_user_fail(u, failed_entry(u, &r), e, why);
    }
    st = cl_compiled_load(r.source, &u->bind.code, e);
    if (st != CL_OK) {
        cl_sym_result_free(&r);
        return st;
    }
    u->bind.equations = r.show;
    r.show = NULL;
    u->bind.general = r.general;
    u->bind.has_energy = r.has_energy;
    const struct cl_user_ops *ops = r.general ? general : &explicit_ops;
    if (!ops || bind_functions(u, &r, ops)) {
        cl_sym_result_free(&r);
        return cl_error_set(e, CL_ERR_IO, "%s: the compiled system lacks a function it should define", u->path);
    }
    fill_system(u, &r, ops);
    cl_sym_result_free(&r);
    return CL_OK;
}

void cl_user_destroy(struct cl_system *sys)
{
    struct cl_user *u = (struct cl_user *)sys;
    if (!u) {
        return;
    }
    for (int i = 0; i < u->draw.ndraw; i++) {
        free(u->draw.draw_text[i][0]);
        free(u->draw.draw_text[i][1]);
    }
    for (int i = 0; i < u->read.nexpr; i++) {
        free(u->read.expr[i].nodes);
    }
    cl_compiled_close(&u->bind.code);
    free(u->bind.equations);
    free(u);
}
