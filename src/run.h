/* run.h - the core of a run, internal to the library: one member's integration (run.c), the journal of
 * a sweep's finished members (journal.c), the cost estimate's internals (cost.c) and the bare
 * integration for tests and benchmarks. The analyses' seam is analysis/analysis.h, the executors'
 * sweep/sweep.h, the output file's output/output.h.
 *
 * Data flows one way: the scene becomes a plan (which analyses, which datasets with which columns,
 * which surfaces), each member is integrated by run.c into a struct cl_member (flat: row buffers and
 * numbers, so any executor can move it between threads or processes), and the members are collected
 * in member order into the output file. */
#ifndef CL_RUN_H
#define CL_RUN_H

#include "analysis/analysis.h"
#include "engine/engine.h"

/* Integrate one member of plan P (its scene sc, swept values swept[P->swept]) into mb; the status
 * is in mb->st. is_single: the only member (the sample hook and progress of o apply). Rows go to
 * the sinks already set in mb->rows, else into the buffers. */
void cl_run_member(const struct cl_plan *P, const struct cl_scene *sc, const double *swept,
                   const struct cl_run_opts *o, int is_single, struct cl_member *mb);
/* The integrator options a scene asks for: tolerances, step, limits, SPRK sums, relaxation, the
 * controller and the stability limit (exact_outputs 0 and no surfaces: the caller's; run.c and
 * precision.c, which overrides what its study varies). */
struct cl_integrator_opts cl_run_integrator_opts(const struct cl_scene *sc);

/* ===== The journal of a sweep's finished members (journal.c) ===== */

struct cl_journal;
/* TARGET's journal path (TARGET without .h5, plus .resume) into buf. */
void cl_journal_path(const char *target, char *buf, size_t len);
/* Open the journal of sweep sc writing TARGET: with resume, an existing one of this scene and
 * configuration (*have = its members, read back with cl_journal_read before appending; none:
 * *have = 0); else a new, empty one. */
enum cl_status cl_journal_open(const struct cl_scene *sc, const char *target, int resume, struct cl_journal **j,
                               int *have, struct cl_error *e);
/* The next journal member, in member order. */
enum cl_status cl_journal_read(struct cl_journal *j, struct cl_member *mb, struct cl_error *e);
/* Append a finished member (flushed). */
enum cl_status cl_journal_append(struct cl_journal *j, const struct cl_member *mb, struct cl_error *e);
int cl_journal_members(const struct cl_journal *j);
const char *cl_journal_name(const struct cl_journal *j);
/* Close; remove: delete the file (the run finished). Accepts NULL. */
void cl_journal_close(struct cl_journal *j, int remove);

/* ===== The cost estimate (cost.c; the tables it fills are in chaoslab.h) ===== */

/* The rows member `member` (its scene msc) gives table j of analysis a, by the analysis's
 * estimate_rows hook; *kind says how well it is known, why (if not NULL) what drives it. */
double cl_cost_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                    enum cl_cost_kind *kind, char *why, size_t why_len);
/* Estimate what plan P run with o writes to target and holds in memory, and the free space and
 * memory there are. */
enum cl_status cl_cost_estimate(const struct cl_plan *P, const struct cl_run_opts *o, const char *target,
                                struct cl_cost *c, struct cl_error *e);
/* Add a table (a pass outside the analyses that writes or holds rows); the totals follow. */
enum cl_status cl_cost_add(struct cl_cost *c, const char *name, const char *dataset, int ncol, size_t block,
                           double rows, double mem_rows, enum cl_cost_kind kind, const char *why, struct cl_error *e);
/* Set a dataset's rows (e.g. the crossings a finished run found) and recompute the totals. */
void cl_cost_set_rows(struct cl_cost *c, const char *dataset, double rows);

/* Integrate m from (t0, y0) to t1 with meth and opts, no output (tests, benchmarks).
 * y0 has m->neq entries; y1 receives the final state. */
enum cl_status cl_run_integrate(struct cl_model *m, const struct cl_method *meth,
                                const struct cl_integrator_opts *o, double t0,
                                const double *y0, double t1, double *y1,
                                struct cl_stats *st, struct cl_error *e);


#endif /* CL_RUN_H */
