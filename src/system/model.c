/* model.c - a system with its parameter values and the effects a scene switched on.
 * cl_model_rhs is what every engine integrates: the conservative f, then each enabled effect
 * (none: the loop does not run), then dW/dt only when the scene asked for the work. */
#include "system/system.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The effects on the second trajectory of the two-trajectory method. */
static int twin_effects(double t, const double *y, double *dydt, const struct cl_model *m)
{
    for (int i = 0; i < m->n_active; i++) {
        m->active[i]->rhs(t, y + m->sys->dim, dydt + m->sys->dim, m->p, m->q[i], m->active[i]->ctx);
    }
    return 0;
}

int cl_model_tangent_init(struct cl_model *m, int k)
{
    const struct cl_system *s = m->sys;
    int n = s->dim;
    if (!s->jac) {
        return -1;
    }
    /* Structural nonzeros: the union over three unremarkable states (an exact zero at all three
     * by accident is not credible). */
    static const double probe[3][3] = {{0.731, -1.234, 2.385}, {-2.017, 0.577, 1.618}, {1.414, 2.718, -0.369}};
    unsigned char nz[CL_MAX_DIM * CL_MAX_DIM] = {0};
    for (int p = 0; p < 3; p++) {
        double y[CL_MAX_DIM], J[CL_MAX_DIM * CL_MAX_DIM];
        for (int i = 0; i < n; i++) {
            y[i] = s->initial[i] + probe[p][i % 3] * (1.0 + 0.1 * i);
        }
        s->jac(1.25 + p, y, J, m->p, s->ctx);
        for (int i = 0; i < m->n_active; i++) {
            if (m->active[i]->jac) {
                m->active[i]->jac(1.25 + p, y, J, m->p, m->q[i], m->active[i]->ctx);
            }
        }
        for (int i = 0; i < n * n; i++) {
            nz[i] |= J[i] != 0.0;
        }
    }
    m->jac_nnz = 0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            if (nz[i * n + j]) {
                m->jac_i[m->jac_nnz] = (unsigned char)i;
                m->jac_j[m->jac_nnz++] = (unsigned char)j;
            }
        }
    }
    m->ntan = k;
    m->with_work = 0;
    m->nquad = 0;
    m->neq = n + k * n;
    return 0;
}

void cl_model_quad_init(struct cl_model *m, int n, cl_model_quad_fn fn, void *ctx)
{
    m->nquad = n;
    m->quad = fn;
    m->quad_ctx = ctx;
    m->neq = m->sys->dim + m->ntan * m->sys->dim + n;
}

void cl_model_twin_init(struct cl_model *m)
{
    m->twin = 1;
    m->ntan = 0;
    m->with_work = 0;
    m->neq = 2 * m->sys->dim;
}

int cl_model_interrupted(const struct cl_model *m)
{
    return m->interrupt && *m->interrupt;
}

int cl_model_rhs(double t, const double *y, double *dydt, struct cl_model *m)
{
    const struct cl_system *s = m->sys;
    m->nrhs++;
    if (m->interrupt && *m->interrupt) {
        return 2;
    }
    if (s->rhs(t, y, dydt, m->p, s->ctx) != 0) {
        return 1;
    }
    for (int i = 0; i < m->n_active; i++) {
        m->active[i]->rhs(t, y, dydt, m->p, m->q[i], m->active[i]->ctx);
    }
    if (m->ntan) {
        /* V' = J(x) V over the structural nonzeros of J (4 of 16 for the spring pendulum, plus
         * the unit entries of dq/dt = q_dot). */
        double J[CL_MAX_DIM * CL_MAX_DIM];
        int n = s->dim;
        s->jac(t, y, J, m->p, s->ctx);
        for (int i = 0; i < m->n_active; i++) {
            if (m->active[i]->jac) {
                m->active[i]->jac(t, y, J, m->p, m->q[i], m->active[i]->ctx);
            }
        }
        for (int c = 0; c < m->ntan; c++) {
            const double *v = y + n + c * n;
            double *dv = dydt + n + c * n;
            for (int i = 0; i < n; i++) {
                dv[i] = 0.0;
            }
            for (int z = 0; z < m->jac_nnz; z++) {
                dv[m->jac_i[z]] += J[m->jac_i[z] * n + m->jac_j[z]] * v[m->jac_j[z]];
            }
        }
        if (m->nquad) { /* an analysis's quadratures over the state and the tangent vectors */
            m->quad(t, y, dydt, dydt + n + m->ntan * n, m, m->quad_ctx);
        }
        return 0;
    }
    if (m->twin) {
        return s->rhs(t, y + s->dim, dydt + s->dim, m->p, s->ctx) != 0 ? 1 : (m->n_active ? twin_effects(t, y, dydt, m) : 0);
    }
    if (m->with_work) {
        double w = 0.0;
        for (int i = 0; i < m->n_active; i++) {
            if (m->active[i]->power) {
                w += m->active[i]->power(t, y, m->p, m->q[i], m->active[i]->ctx);
            }
        }
        dydt[s->dim] = w;
    }
    return 0;
}

/* The system's dim x dim Jacobian with its enabled effects' terms, row-major into Js. */
static void state_jac(double t, const double *y, double *Js, const struct cl_model *m)
{
    const struct cl_system *s = m->sys;
    s->jac(t, y, Js, m->p, s->ctx);
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->jac) {
            m->active[i]->jac(t, y, Js, m->p, m->q[i], m->active[i]->ctx);
        }
    }
}

double cl_model_trace(double t, const double *y, const struct cl_model *m)
{
    int n = m->sys->dim;
    if (!m->sys->jac) {
        return NAN;
    }
    double Js[CL_MAX_DIM * CL_MAX_DIM], tr = 0;
    state_jac(t, y, Js, m);
    for (int i = 0; i < n; i++) {
        tr += Js[i * n + i];
    }
    return tr;
}

int cl_model_jac(double t, const double *y, double *J, const struct cl_model *m)
{
    const struct cl_system *s = m->sys;
    int n = s->dim, N = m->neq;
    if (!s->jac || m->ntan || m->twin) {
        return -1; /* the extended systems' Jacobians need second derivatives: none here */
    }
    double Js[CL_MAX_DIM * CL_MAX_DIM];
    state_jac(t, y, Js, m);
    memset(J, 0, (size_t)(N * N) * sizeof *J);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            J[i * N + j] = Js[i * n + j];
        }
    }
    if (m->with_work) {
        /* d(dW/dt)/dy by central differences of the power: the power is a low-degree
         * polynomial in the velocities, so h = 1e-6 is accurate to ~1e-10 relative. */
        double yp[CL_MAX_DIM + 1];
        for (int j = 0; j < n; j++) {
            double h = 1e-6 * (1.0 + fabs(y[j])), wp = 0, wm = 0;
            memcpy(yp, y, (size_t)n * sizeof *yp);
            yp[j] = y[j] + h;
            for (int i = 0; i < m->n_active; i++) {
                if (m->active[i]->power) {
                    wp += m->active[i]->power(t, yp, m->p, m->q[i], m->active[i]->ctx);
                }
            }
            yp[j] = y[j] - h;
            for (int i = 0; i < m->n_active; i++) {
                if (m->active[i]->power) {
                    wm += m->active[i]->power(t, yp, m->p, m->q[i], m->active[i]->ctx);
                }
            }
            J[n * N + j] = (wp - wm) / (2.0 * h);
        }
    }
    return 0;
}

int cl_model_has_energy(const struct cl_model *m)
{
    return m->sys->energy != NULL;
}


double cl_model_energy(const struct cl_model *m, const double *y)
{
    if (!m->sys->energy) {
        return NAN;
    }
    double E = m->sys->energy(y, m->p, m->sys->ctx);
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->energy) {
            E += m->active[i]->energy(y, m->p, m->q[i], m->active[i]->ctx);
        }
    }
    return E;
}

int cl_model_energy_grad(const struct cl_model *m, const double *y, double *g)
{
    const struct cl_system *s = m->sys;
    if (!s->energy || !s->grad) {
        return -1;
    }
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->energy && !m->active[i]->grad) {
            return -1;
        }
    }
    s->grad(y, g, m->p, s->ctx);
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->grad) {
            m->active[i]->grad(y, g, m->p, m->q[i], m->active[i]->ctx);
        }
    }
    return 0;
}

void cl_model_format_state(const struct cl_model *m, const double *y, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < m->sys->dim && n < len; i++) {
        n += (size_t)snprintf(buf + n, len - n, "%s%s = %.17g", i ? ", " : "", m->sys->state_names[i], y[i]);
    }
}

void cl_model_failure_note(struct cl_rhs_failure *f, int code, double t, const double *y, int neq)
{
    if (code != 0 && f->code == 0) {
        f->code = code;
        f->t = t;
        memcpy(f->y, y, (size_t)neq * sizeof *y);
    }
}

enum cl_status cl_model_rhs_error(const struct cl_model *m, int code, double t, const double *y,
                                  struct cl_error *e)
{
    char st[512];
    cl_model_format_state(m, y, st, sizeof st);
    if (code == 2) {
        return cl_error_set(e, CL_ERR_INTERRUPTED, "interrupted at t = %.17g (%s)", t, st);
    }
    return cl_error_set(e, CL_ERR_SOLVER, "%s is singular at t = %.17g (%s): %s", m->sys->name, t, st,
                        m->sys->singular ? m->sys->singular : "the right-hand side is undefined there");
}

int cl_model_separable(const struct cl_model *m, char *why, size_t len)
{
    const struct cl_system *s = m->sys;
    if (!s->separable || !s->rate_of) {
        snprintf(why, len, "system %s %s, so it is not separable", s->name,
                 s->not_separable ? s->not_separable : "is not declared separable");
        return 0;
    }
    for (int i = 0; i < m->n_active; i++) {
        if (!m->active[i]->separable) {
            snprintf(why, len, "effects.%s %s, so the system is not separable", m->active[i]->name,
                     m->active[i]->not_separable ? m->active[i]->not_separable : "is not declared separable");
            return 0;
        }
    }
    return 1;
}

int cl_model_split(const struct cl_model *m, int *src)
{
    char why[256];
    int n = m->sys->dim;
    if (!cl_model_separable(m, why, sizeof why) || m->with_work || m->nquad) {
        return -1;
    }
    /* The state, then each tangent vector or the second trajectory: blocks of n rows laid out
     * like the state, so each block's position rows take their rates from its own velocity rows
     * (dq'/dt = q_dot' for a trajectory, d dq/dt = d q_dot for a tangent vector). */
    for (int r = 0; r < m->neq; r++) {
        int b = r / n, i = r % n;
        src[r] = m->sys->rate_of[i] >= 0 ? b * n + m->sys->rate_of[i] : -1;
    }
    return 0;
}

/* The model of a scene: its system, parameters and the effects that are on (in the system's order). */
void cl_model_from_scene(const struct cl_scene *sc, struct cl_model *m)
{
    const struct cl_system *sys = sc->sys;
    memset(m, 0, sizeof *m);
    m->sys = sys;
    memcpy(m->p, sc->param, sizeof m->p);
    for (int i = 0; sys->effects && sys->effects[i].name; i++) {
        if (sc->effect_on[i]) {
            m->active[m->n_active] = &sys->effects[i];
            memcpy(m->q[m->n_active], sc->effect_param[i], sizeof m->q[0]);
            m->n_active++;
        }
    }
    m->with_work = sc->work;
    m->neq = sys->dim + m->with_work;
}
