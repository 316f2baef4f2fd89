/* report.c - a run's report: the summary lines the analyses give and the numbers behind them
 * (struct cl_report, chaoslab.h), filled by each analysis's report hook after the run. */
#include "analysis/analysis.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void cl_report_line(struct cl_report *rep, const char *label, const char *fmt, ...)
{
    if (rep->nline >= CL_REPORT_LINES) {
        return;
    }
    struct cl_report_line *l = &rep->line[rep->nline++];
    snprintf(l->label, sizeof l->label, "%s", label);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(l->text, sizeof l->text, fmt, ap);
    va_end(ap);
}

void cl_report_set(struct cl_report *rep, const char *name, double v)
{
    int i = 0;
    while (i < rep->nvalue && strcmp(rep->value[i].name, name) != 0) {
        i++;
    }
    if (i == rep->nvalue) {
        if (rep->nvalue == CL_REPORT_VALUES) {
            return;
        }
        rep->nvalue++;
        snprintf(rep->value[i].name, sizeof rep->value[i].name, "%s", name);
    }
    rep->value[i].v = v;
}

double cl_report_value(const struct cl_report *rep, const char *name)
{
    for (int i = 0; i < rep->nvalue; i++) {
        if (strcmp(rep->value[i].name, name) == 0) {
            return rep->value[i].v;
        }
    }
    return NAN;
}

void cl_report_plan(const struct cl_plan *P, struct cl_report *rep)
{
    size_t n = strlen(rep->exact_points);
    for (int a = 0; a < P->n_an; a++) {
        const char *w = P->an[a]->exact_points;
        if (w && !strstr(rep->exact_points, w) && n < sizeof rep->exact_points) {
            n += (size_t)snprintf(rep->exact_points + n, sizeof rep->exact_points - n, "%s%s", n ? ", " : "", w);
        }
        if (P->an[a]->without_work && !rep->without_work) {
            rep->without_work = P->an[a]->without_work;
        }
    }
}

void cl_report_member(const struct cl_collect *C, char *buf, size_t len)
{
    const struct cl_scene *sc = C->P->sc;
    char name[512];
    if (!sc->sweep_n) {
        if (len) {
            buf[0] = '\0';
        }
    } else if (C->lead < 0) {
        snprintf(buf, len, " (no member finished)");
    } else if (C->lead == 0) {
        snprintf(buf, len, " (member 0)");
    } else {
        cl_scene_member_name(sc, C->lead, name, sizeof name);
        if (C->lead == 1) {
            snprintf(buf, len, " (member 1, %s: the first that finished; member 0 failed)", name);
        } else {
            snprintf(buf, len, " (member %d, %s: the first that finished; members 0 to %d failed)", C->lead, name,
                     C->lead - 1);
        }
    }
}
