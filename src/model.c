/* model.c - a system with its parameter values and the effects a scene switched on.
 * cl_model_rhs is what every engine integrates: the conservative f, then each enabled effect
 * (none: the loop does not run), then dW/dt only when the scene asked for the work. */
#include "chaoslab.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int cl_model_rhs(double t, const double *y, double *dydt, struct cl_model *m)
{
    const struct cl_system *s = m->sys;
    m->nrhs++;
    if (s->rhs(t, y, dydt, m->p) != 0) {
        return 1;
    }
    for (int i = 0; i < m->n_active; i++) {
        m->active[i]->rhs(t, y, dydt, m->p, m->q[i]);
    }
    if (m->with_work) {
        double w = 0.0;
        for (int i = 0; i < m->n_active; i++) {
            if (m->active[i]->power) {
                w += m->active[i]->power(t, y, m->p, m->q[i]);
            }
        }
        dydt[s->dim] = w;
    }
    return 0;
}

int cl_model_jac(double t, const double *y, double *J, const struct cl_model *m)
{
    const struct cl_system *s = m->sys;
    int n = s->dim, N = m->neq;
    if (!s->jac) {
        return -1;
    }
    double Js[CL_MAX_DIM * CL_MAX_DIM];
    s->jac(t, y, Js, m->p);
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->jac) {
            m->active[i]->jac(t, y, Js, m->p, m->q[i]);
        }
    }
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
                    wp += m->active[i]->power(t, yp, m->p, m->q[i]);
                }
            }
            yp[j] = y[j] - h;
            for (int i = 0; i < m->n_active; i++) {
                if (m->active[i]->power) {
                    wm += m->active[i]->power(t, yp, m->p, m->q[i]);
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

int cl_model_has_power(const struct cl_model *m)
{
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->power) {
            return 1;
        }
    }
    return 0;
}

double cl_model_energy(const struct cl_model *m, const double *y)
{
    if (!m->sys->energy) {
        return NAN;
    }
    double E = m->sys->energy(y, m->p);
    for (int i = 0; i < m->n_active; i++) {
        if (m->active[i]->energy) {
            E += m->active[i]->energy(y, m->p, m->q[i]);
        }
    }
    return E;
}

void cl_model_format_state(const struct cl_model *m, const double *y, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < m->sys->dim && n < len; i++) {
        n += (size_t)snprintf(buf + n, len - n, "%s%s = %.17g", i ? ", " : "", m->sys->state_names[i], y[i]);
    }
}
