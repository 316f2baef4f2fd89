/* analysis.h - the analysis family: row buffers, the plan of a scene's datasets, one member's results,
 * the integration of a member as an analysis sees it, collecting members, and struct cl_analysis.
 * An analysis never includes engine/engine.h: what it needs of a crossing is in system/surface.h. */
#ifndef CL_ANALYSIS_H
#define CL_ANALYSIS_H

#include "system/surface.h"
#include "output/hdf5.h"
#include "scene/scene.h"

/* ===== Row buffers: streamed into a dataset (one member) or kept until collected (sweeps) ===== */

struct cl_rows {
    double *d;                /* n x ncol rows, owned */
    long n, cap;              /* rows held, rows allocated */
    int ncol;                 /* values per row */
    struct cl_h5_table *sink; /* when set, rows go straight to this dataset (not owned) */
};

/* Append a row; a non-finite value is refused (never into a dataset). */
enum cl_status cl_rows_push(struct cl_rows *b, const double *row, struct cl_error *e);
/* Append every held row to t (if not NULL), then empty b. */
enum cl_status cl_rows_drain(struct cl_rows *b, struct cl_h5_table *t, struct cl_error *e);
void cl_rows_free(struct cl_rows *b);

/* ===== The plan: what a scene computes and writes ===== */

#define CL_ANALYSES_MAX 8 /* analyses a scene can run at once */
#define CL_TABLES_MAX 4   /* row tables per analysis */
_Static_assert(CL_COST_TABLES == CL_ANALYSES_MAX * (CL_TABLES_MAX + 2) + 4,
               "struct cl_cost (chaoslab.h) holds every analysis's tables and the passes outside them");

#define CL_COLS_MAX (2 * CL_MAX_DIM + 8)

/* One table of rows an analysis produces: a dataset, or an internal buffer (dataset NULL). */
struct cl_table_spec {
    const char *dataset;  /* "/trajectory", or NULL: rows kept for collect() only */
    const char *doc;      /* the dataset's one-line description */
    size_t block;         /* rows per HDF5 write */
    int member_rows;      /* 1: members push rows into it; 0: written by collect() only */
    int ncol;
    const char *cols[CL_COLS_MAX];
    const char *units[CL_COLS_MAX];
    /* What the verification compares with its reference run (verify.c), columns counted from 0
     * with the swept ones: */
    int source;           /* > 0: the rows are points of the true trajectory (crossings, records), named
                             source in /verify_crossings (1 /section, 2 /bifurcation); 0: not compared */
    int time_col;         /* source > 0: the column of the independent variable; -1: none recorded
                             (the rows are paired in order) */
    int state_col, nstate;/* source > 0: the compared coordinates, nstate columns from state_col */
    int value_col, nvalue;/* nvalue > 0: estimates with errors, nvalue values from value_col and their
                             errors right after them (/lyapunov); 0: none */
    int angle[CL_COLS_MAX]; /* 1: the column is an angle of the state (cl_system_angle), named by the dataset's
                               attribute angle_columns (default 0) */
    int wrap;             /* 1: its angle columns are written wrapped to (-pi, pi] (output.wrap_angles = on;
                             /section and /bifurcation) and named by wrapped_columns; the rows, which verify
                             compares, keep the integration state. 0 (default): written as integrated */
};

void cl_plan_table_col(struct cl_table_spec *t, const char *name, const char *unit);
/* A column of state variable i of s, marked as an angle when it is one. */
void cl_plan_table_state(struct cl_table_spec *t, const struct cl_system *s, int i);

struct cl_analysis;

struct cl_plan {
    const struct cl_scene *sc;
    int n_an;                                          /* active analyses */
    const struct cl_analysis *an[CL_ANALYSES_MAX];     /* in registry order */
    int ntab[CL_ANALYSES_MAX];
    struct cl_table_spec tab[CL_ANALYSES_MAX][CL_TABLES_MAX];
    int nsurf;                                         /* surfaces of section in the integration */
    struct cl_surface surf[CL_MAX_SURFACES];
    int surf_owner[CL_MAX_SURFACES];                   /* analysis index that records its crossings */
    int need_samples;   /* 1: the state is sampled at every output time (else at start and end only) */
    int exact_stops;    /* 1: an analysis modifies the state at its stops (the engine stops exactly) */
    int keep_rows;      /* 1: a member's rows are kept until it is collected, never streamed (an analysis
                           compares them at the member's end: verify.on; default 0) */
    int swept;          /* swept keys (0 without a sweep): every dataset starts with their columns */
    int has_energy, with_work;
    int e0_zero;        /* 1: some member starts with E0 = 0 (energy error is absolute) */
    const char *time_unit; /* "s" for t, "1" for other independent variables */
    int sample_ncol;    /* values in a sample row: t, state, [work], [energy, error, [balance]] */
};

/* Build the plan for a scene (the analyses it asks for, their datasets, the surfaces). */
enum cl_status cl_plan_make(const struct cl_scene *sc, struct cl_plan *P, struct cl_error *e);
/* The unit of swept key k. */
const char *cl_plan_sweep_unit(const struct cl_scene *sc, int k);
/* Add the swept keys' columns to t (none without a sweep): every table of an analysis starts so. */
void cl_plan_swept_cols(const struct cl_plan *P, struct cl_table_spec *t);

/* What one member gives a table, or holds in memory while it runs, estimated before the run from
 * its scene (cost.c sums the members' estimates into the totals). */
struct cl_estimate {
    double n;                /* rows (doubles x ncol each) */
    enum cl_cost_kind kind;  /* how well n is known (preset: CL_COST_EXACT) */
    char why[200];           /* what drives n: "time.samples = 1001 output times" (may stay "") */
    const char *name;        /* held rows only: what they are, "Lyapunov history in memory" */
    int ncol;                /* held rows only: values per row */
};

/* The output times at or after the transient: the rows a table of samples gets from one member. */
void cl_plan_rows_samples(const struct cl_scene *sc, struct cl_estimate *r);
/* A table of crossings: one row per crossing, not known before the integration. */
void cl_plan_rows_crossings(struct cl_estimate *r);

/* ===== One member's results ===== */

#define CL_MEMBER_SCALARS (2 * CL_MAX_DIM + 4)

struct cl_member {
    enum cl_status st;          /* the member's status (CL_OK: finished) */
    struct cl_error err;        /* its error, without the member prefix */
    int nswept;                 /* swept keys (0 without a sweep) */
    double swept[CL_SWEEP_KEYS_MAX]; /* the member's value of each */
    struct cl_stats stats;      /* integrator counters */
    double e0;                  /* initial energy [J] (NAN without energy) */
    double max_rel, max_bal;    /* max |E - E0|/|E0| (or |E - E0|), max |E - E0 - W| at exact points */
    double max_res;             /* max |surface(x*)| over the recorded crossings */
    long dup, breaks;           /* crossings dropped as duplicates; direction breaks */
    double t_reached;           /* last time the integration reached */
    char note[256];             /* how the engine produced the outputs */
    int exact;                  /* 1: exact stops at the outputs */
    struct cl_rows rows[CL_ANALYSES_MAX][CL_TABLES_MAX];   /* each analysis's rows */
    double scalars[CL_ANALYSES_MAX][CL_MEMBER_SCALARS];    /* each analysis's summary numbers */
};

void cl_member_free(struct cl_member *mb);
/* Write the member's swept values at the start of row; returns how many (the offset of the rest). */
int cl_member_lead(const struct cl_member *mb, double *row);
/* A member as one flat byte buffer (no pointers), e.g. to send it to another process:
 * cl_member_packed_size bytes, written by cl_member_pack; cl_member_unpack makes a member with
 * its own row buffers from it (free with cl_member_free). */
size_t cl_member_packed_size(const struct cl_member *mb);
void cl_member_pack(const struct cl_member *mb, unsigned char *buf);
enum cl_status cl_member_unpack(const unsigned char *buf, size_t len, struct cl_member *mb, struct cl_error *e);
/* Member i as read back from a journal against the plan: a kept status, its swept keys and values,
 * every table's columns as planned (unplanned tables empty); the reason in e (CL_ERR_USAGE). */
enum cl_status cl_member_check(const struct cl_member *mb, const struct cl_plan *P, int i, struct cl_error *e);

/* ===== The integration of one member, as the analyses see it ===== */

struct cl_member_run {
    const struct cl_plan *P;
    const struct cl_scene *sc;  /* the member's scene (sweep value applied) */
    struct cl_member *mb;
    struct cl_model m;
    double t, y[CL_MAX_NEQ];    /* where the integration stands */
    double e0;                  /* initial energy */
    double t_tr;                /* end of the transient: earlier outputs and crossings are dropped */
    int off;                    /* swept keys: the first off columns of every row are the swept values */
    void *state[CL_ANALYSES_MAX]; /* each analysis's working state for this member (owned by it) */
    /* Integrate another member of this plan (scene sc, swept values swept) into mb: for an analysis
     * that needs a second run of the same member, as verify's reference (run.c sets cl_run_member). */
    void (*rerun)(const struct cl_plan *P, const struct cl_scene *sc, const double *swept,
                  const struct cl_run_opts *o, int is_single, struct cl_member *mb);
};

/* Fold the energy at an exact point (t, y) of the true trajectory into the member's maxima. */
void cl_run_note_energy(struct cl_member_run *c, const double *y);

/* ===== Collecting members in member order ===== */

#define CL_COLLECT_SCALARS 48

struct cl_collect {
    const struct cl_plan *P;
    struct cl_h5_table *T[CL_ANALYSES_MAX][CL_TABLES_MAX]; /* open datasets (NULL: internal) */
    long nrows[CL_ANALYSES_MAX][CL_TABLES_MAX];           /* rows written, read before closing */
    struct cl_run_result *r;
    struct cl_rows ref[CL_ANALYSES_MAX];  /* member 0's rows, for analyses that compare with it */
    struct cl_journal *journal;           /* a sweep's finished members as they are collected, or NULL */
    struct cl_h5_table *failures;         /* sweep.on_failure = record: /failures, one row per failed member */
    char *fail_msgs;                      /* its attribute messages, one line per failed member (owned) */
    size_t fail_len;
    double max_res;                       /* max |surface(x*)| over the recorded crossings, all members */
    long dup, breaks;                     /* crossings dropped as duplicates; direction breaks (all members) */
    double sum[CL_ANALYSES_MAX][CL_COLLECT_SCALARS]; /* each analysis's numbers over the members, zero
                                                        before the lead member (its layout; read by its report) */
    int lead;                             /* the first member that finished, in member order: the one whose
                                             numbers the summary gives (0 unless member 0 failed under
                                             sweep.on_failure = record; -1 before any, or when none did) */
};

/* " (member 0)" for a sweep, "" without; " (member 2, the first that finished: members 0 to 1 failed)"
 * when earlier members failed; " (no member finished)" without a lead: how a report names the member
 * whose numbers it gives. */
void cl_report_member(const struct cl_collect *C, char *buf, size_t len);

/* The rows written to dataset ds of the plan (-1: none planned). */
long cl_plan_collect_rows(const struct cl_collect *C, const char *ds);

/* ===== Analyses ===== */

/* An analysis: hooks the run loop calls; NULL hooks are skipped. Index a is the analysis's
 * position in the plan (its rows are mb->rows[a], its state c->state[a]). */
struct cl_analysis {
    const char *name;
    const char *doc;
    /* 1 when the scene asks for it. */
    int (*wanted)(const struct cl_scene *sc);
    unsigned traits;    /* enum cl_analysis_trait bits (default 0: none) */
    const char *key;    /* the key that asks for it, as refusals name it ("lyapunov.exponents"); NULL: none */
    const char *noun;   /* what a refusal calls it ("a Lyapunov analysis"); NULL: "the KEY analysis" */
    /* Add its tables to P->tab[a] (after the swept keys' columns, cl_plan_swept_cols), its surfaces, and
     * what it needs from the integration (P->need_samples, P->exact_stops). */
    enum cl_status (*plan)(struct cl_plan *P, int a, struct cl_error *e);
    /* Per member, before the integration starts (the initial state is in c->y and may be
     * extended, e.g. by tangent vectors). */
    enum cl_status (*begin)(struct cl_member_run *c, int a, struct cl_error *e);
    /* The next time it needs the integration to stop exactly (INFINITY: none). */
    double (*next_stop)(const struct cl_member_run *c, int a);
    /* At that stop: may change c->y (*reset = 1 then) or end the member early (*halt = 1). */
    enum cl_status (*at_stop)(struct cl_member_run *c, int a, int *reset, int *halt, struct cl_error *e);
    /* An output sample after the transient: row (after the swept columns) = t, state, work,
     * energy, error, balance as P->sample_ncol says; full is the row with the swept columns. */
    enum cl_status (*at_sample)(struct cl_member_run *c, int a, const double *full, struct cl_error *e);
    /* A crossing of one of its surfaces after the transient, in the surface's direction. */
    enum cl_status (*at_crossing)(struct cl_member_run *c, int a, const struct cl_crossing *x,
                                  struct cl_error *e);
    /* After the integration (st: how it ended); frees c->state[a]. */
    enum cl_status (*end)(struct cl_member_run *c, int a, enum cl_status st, struct cl_error *e);
    /* Fold member i into the result and write what its rows do not (in member order). The
     * member's rows are drained into their datasets by the caller afterwards. */
    enum cl_status (*collect)(struct cl_collect *C, int a, int i, struct cl_member *mb, struct cl_error *e);
    /* After all members: attributes of its datasets and its summary numbers in the result. */
    enum cl_status (*finish)(struct cl_h5 *h, struct cl_collect *C, int a, struct cl_error *e);
    /* The rows member `member` (its scene msc) gives table j of P->tab[a], before the run (cost.c).
     * NULL: its tables count as unknown. */
    void (*estimate_rows)(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                          struct cl_estimate *r);
    /* What a running member holds in memory beyond its rows (histories), r->n rows of r->ncol
     * values named r->name (r->n = 0: nothing). NULL: nothing. */
    void (*estimate_held)(const struct cl_plan *P, int a, const struct cl_scene *msc, struct cl_estimate *r);
    /* After finish: its lines of the summary and their numbers (cl_report_line, cl_report_set),
     * from what collect and finish stored. NULL: it reports nothing. */
    void (*report)(const struct cl_collect *C, int a, struct cl_report *rep);
    /* Before the attributes are written: its warnings about the run (a result likely worthless),
     * one per line ending in a newline, appended to buf[len]. NULL: none. */
    void (*warn)(const struct cl_collect *C, int a, char *buf, size_t len);
    /* `chaoslab list`: its keys and what it computes (a line after the first continues it). NULL:
     * not listed among the analyses. */
    const char *list_doc;
    /* `chaoslab list`: its datasets and their columns, ended by {NULL}. NULL: none listed. */
    const struct cl_doc_row *outputs_doc;
    /* `chaoslab list --columns`: every column of its datasets, ended by {NULL}. NULL: none. */
    const struct cl_column_doc *columns_doc;
    /* `chaoslab plot`: the figures drawn from its datasets, ended by {NULL}. NULL: none. */
    const struct cl_figure *figures;
    /* The summary's energy line: what its exact points of the trajectory are called ("rescalings",
     * shared names said once). NULL: it has none. */
    const char *exact_points;
    /* The summary's balance line: why the work W is not integrated while it runs ("a Lyapunov
     * analysis"; the first such analysis is named). NULL: it does not keep W out. */
    const char *without_work;
    /* The relations of its own keys, after every key of the scene is read (scene/checks.c calls every
     * analysis's in registry order, wanted or not): resolves what they leave open into sc and refuses
     * what cannot run with cl_scene_refuse ("SCENE:LINE: KEY: ..."). */
    enum cl_status (*check)(struct cl_scene *sc, const struct cl_scene_read *rd, struct cl_error *e);
};

extern const struct cl_analysis *const cl_analyses[];    /* registry.c, NULL-terminated */

/* ===== The summary's report (report.c) ===== */

/* Add a line to rep (label "" continues the one above); silently dropped beyond CL_REPORT_LINES. */
void cl_report_line(struct cl_report *rep, const char *label, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Set the number called name (replacing one of that name). */
void cl_report_set(struct cl_report *rep, const char *name, double v);
/* The number called name; NAN when the run reported none. */
double cl_report_value(const struct cl_report *rep, const char *name);
/* The report's words from the plan's analyses (exact_points, without_work of struct cl_report). */
void cl_report_plan(const struct cl_plan *P, struct cl_report *rep);

#endif /* CL_ANALYSIS_H */
