/* model_default.h - the model most unit tests integrate: the built-in spring pendulum with the
 * defaults of its parameter table (thesis §3.2), no effects, no tangent vectors, neq = its 4 states. */
#ifndef CL_MODEL_DEFAULT_H
#define CL_MODEL_DEFAULT_H

#include "chaoslab.h"

#include <string.h>

static inline void model_default(struct cl_model *m)
{
    memset(m, 0, sizeof *m);
    m->sys = cl_registry_system("spring_pendulum");
    for (int i = 0; m->sys->params[i].name; i++) {
        m->p[i] = m->sys->params[i].def;
    }
    m->neq = m->sys->dim;
}

#endif
