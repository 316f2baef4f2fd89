/* run.h - the seams of a run, internal to the library: row buffers, the plan of a scene's
 * datasets, one member's results, the analysis plug-ins and the sweep executors.
 *
 * Data flows one way: the scene becomes a plan (which analyses, which datasets with which
 * columns, which surfaces), each member is integrated by run.c into a struct cl_member (flat:
 * row buffers and numbers, so any executor can move it between threads or processes), and the
 * members are collected in member order into the output file. Adding an analysis is a file
 * analysis_<name>.c defining a struct cl_analysis plus one row in cl_analyses (registry.c);
 * adding an executor is a file sweep_<name>.c defining a struct cl_executor. */
#ifndef CL_RUN_H
#define CL_RUN_H

#include "chaoslab.h"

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
};

void cl_table_col(struct cl_table_spec *t, const char *name, const char *unit);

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
};

/* Fold the energy at an exact point (t, y) of the true trajectory into the member's maxima. */
void cl_member_note_energy(struct cl_member_run *c, const double *y);

/* Integrate one member of plan P (its scene sc, swept values swept[P->swept]) into mb; the status
 * is in mb->st. is_single: the only member (the sample hook and progress of o apply). Rows go to
 * the sinks already set in mb->rows, else into the buffers. */
void cl_run_member(const struct cl_plan *P, const struct cl_scene *sc, const double *swept,
                   const struct cl_run_opts *o, int is_single, struct cl_member *mb);

/* ===== Collecting members in member order ===== */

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
};

/* ===== Analyses ===== */

/* An analysis: hooks the run loop calls; NULL hooks are skipped. Index a is the analysis's
 * position in the plan (its rows are mb->rows[a], its state c->state[a]). */
struct cl_analysis {
    const char *name;
    const char *doc;
    /* 1 when the scene asks for it. */
    int (*wanted)(const struct cl_scene *sc);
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
};

extern const struct cl_analysis cl_analysis_trajectory; /* analysis_trajectory.c */
extern const struct cl_analysis cl_analysis_section;    /* analysis_section.c */
extern const struct cl_analysis cl_analysis_strobe;     /* analysis_section.c */
extern const struct cl_analysis cl_analysis_bifurcation; /* analysis_section.c */
extern const struct cl_analysis cl_analysis_sensitivity; /* analysis_sensitivity.c */
extern const struct cl_analysis cl_analysis_verify;     /* analysis_verify.c (last: it compares the others' rows) */
extern const struct cl_analysis cl_analysis_lyapunov;   /* analysis_lyapunov.c */
extern const struct cl_analysis cl_analysis_chaos;      /* analysis_chaos.c (after lyapunov: its tangent columns follow) */
extern const struct cl_analysis *const cl_analyses[];    /* registry.c, NULL-terminated */

/* ===== Sweep executors ===== */

/* What an executor runs: n members, each into its own struct cl_member, handed back in member
 * order. */
struct cl_sweep_job {
    int n;                       /* members */
    int threads;                 /* threads the executor may use (0: all cores) */
    int threads_used;            /* set by the executor */
    /* Integrate member i into mb (zeroed by the executor); the status is kept in mb->st. */
    void (*run)(void *user, int i, struct cl_member *mb);
    /* Member i's finished buffer, in member order (0, 1, ...); returns the first failure. */
    enum cl_status (*collect)(void *user, int i, struct cl_member *mb, struct cl_error *e);
    void *user;
    cl_progress_fn progress;     /* fraction of members collected; may be NULL */
    void *progress_user;
    int first;                   /* the scene's index of member 0 (members before it were resumed from the
                                    journal): processes exchange scene indices, member i of the job is
                                    first + i (default 0) */
};

struct cl_executor {
    const char *name;
    const char *doc;
    /* Run every member of the job; stops at the first member whose collect fails. Frees every
     * member buffer it made. */
    enum cl_status (*run)(struct cl_sweep_job *job, struct cl_error *e);
};

extern const struct cl_executor cl_executor_openmp; /* sweep_openmp.c */
extern const struct cl_executor cl_executor_serial; /* sweep_serial.c */
#ifdef CL_HAVE_MPI
extern const struct cl_executor cl_executor_mpi;    /* sweep_mpi.c (built with MPI) */
#endif
extern const struct cl_executor *const cl_executors[]; /* registry.c, NULL-terminated; [0] the default */
const struct cl_executor *cl_registry_executor(const char *name); /* NULL: unknown */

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

/* ===== The output file (output_file.c) ===== */

/* One output file being written: under a temporary name beside the target, renamed into place
 * on success; a run that stopped part-way is kept as TARGET.incomplete.h5 (complete = 0). */
struct cl_output {
    char target[CL_PATH_MAX];      /* the file asked for */
    char tmp[CL_PATH_MAX + 32];    /* the temporary file while writing */
    struct cl_h5 *h;               /* open while writing, else NULL */
    char *tmp_name;                /* caller's buffer told the temporary name ("" after), or NULL */
    size_t tmp_name_len;
};

/* Check the target (a name, not there or a regular file, its directory writable) and create the
 * temporary file TARGET.tmp.PID.RANDOM exclusively; on failure nothing is left behind. */
enum cl_status cl_output_open(struct cl_output *o, const char *target, char *tmp_name, size_t tmp_name_len,
                              struct cl_error *e);
/* Close and create the temporary file anew (repeated timing runs). */
enum cl_status cl_output_restart(struct cl_output *o, struct cl_error *e);
/* The provenance every chaoslab file carries (scene, configuration, versions, time, system). */
enum cl_status cl_output_provenance(struct cl_output *o, const struct cl_scene *sc, struct cl_error *e);
/* Mark the file complete (attribute complete = 1), close it and move it into place. */
enum cl_status cl_output_commit(struct cl_output *o, struct cl_error *e);
/* Keep a run that stopped part-way (message in e): attributes complete = 0, error = e->msg and
 * t_reached, then TARGET.incomplete.h5; e->msg gains "; WHAT in FILE (marked incomplete)", what
 * ending in its verb ("what was computed up to t = 3 is").
 * Returns CL_OK when kept (the caller then returns its failure), else discards nothing itself. */
enum cl_status cl_output_keep(struct cl_output *o, double t_reached, const char *what, struct cl_error *e);
/* TARGET without .h5, plus suffix (".incomplete.h5", ".resume"): the files kept beside a target. */
void cl_output_sibling(const char *target, const char *suffix, char *buf, size_t len);
/* The temporary files TARGET.tmp.PID[.RANDOM] beside target of runs that were killed (SIGKILL):
 * our own regular files whose process is gone are removed, those of a running process left; one
 * line each to note (may be NULL). */
void cl_output_clean_stale(const char *target, void (*note)(const char *line, void *user), void *user);
/* Close and remove the temporary file; e->msg names the target instead of the temporary file. */
void cl_output_discard(struct cl_output *o, struct cl_error *e);

/* ===== What a run will write and hold, before it starts (cost.c) ===== */

enum cl_cost_kind {
    CL_COST_EXACT,   /* the rows a finished run writes */
    CL_COST_AT_MOST, /* an upper bound (thinned or stopped early) */
    CL_COST_UNKNOWN  /* not known before the integration (crossings): counted as 0 */
};

/* One table: a dataset, or rows held in memory only. */
struct cl_cost_table {
    const char *name;     /* the dataset, or what is held ("the Lyapunov history in memory"); static */
    const char *dataset;  /* "/trajectory"; NULL: held in memory only */
    int ncol;             /* values per row */
    size_t block;         /* rows per HDF5 chunk */
    double rows;          /* rows in the file, all members */
    enum cl_cost_kind kind;
    double bytes;         /* in the file: ceil(rows/block) x block x ncol x 8 [bytes] */
    double mem_rows;      /* rows in memory at the peak */
    double mem;           /* bytes in memory at the peak: mem_rows and the write block */
    int at_once;          /* members whose rows mem_rows counts (1 without a sweep) */
    char why[200];        /* what drives the rows: "time.samples = 1001 output times" */
};

#define CL_COST_TABLES (CL_ANALYSES_MAX * (CL_TABLES_MAX + 2) + 4)

struct cl_cost {
    char target[CL_PATH_MAX];   /* the output file */
    char dir[CL_PATH_MAX];      /* its directory (where the temporary file and the journal go too) */
    int members;                /* 1 without a sweep */
    int in_flight;              /* members whose rows are held at once (OpenMP: 4 x threads) */
    int running;                /* members integrated at once (threads) */
    int ntab;
    struct cl_cost_table tab[CL_COST_TABLES];
    int unknown;                /* datasets whose rows are not known in advance */
    double strings;             /* provenance strings: scene text, configuration, equations [bytes] */
    double meta;                /* the file's metadata [bytes] (model in cost.c) */
    double file;                /* the output file [bytes]: meta and every dataset's chunks */
    double journal;             /* a sweep's journal TARGET.resume while it runs [bytes] (0: none) */
    double disk;                /* file + journal: what the target's file system must hold [bytes] */
    double free_disk;           /* free there for this user (statvfs f_bavail) [bytes]; NAN: unknown (a file
                                   system that reports no blocks, e.g. /proc) */
    double mem_pack;            /* memory of a member packed for the journal (or the serial executor) [bytes] */
    double mem;                 /* memory at the peak [bytes]: every table's mem and mem_pack */
    double mem_avail;           /* MemAvailable of /proc/meminfo [bytes], NAN: unknown */
};

/* The rows member `member` (its scene msc) gives table j of analysis a, by the rule of cost.c
 * for that table; *kind says how well it is known, why (if not NULL) what drives it. */
double cl_cost_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                    enum cl_cost_kind *kind, char *why, size_t why_len);
/* Estimate what plan P run with o writes to target and holds in memory, and the free space and
 * memory there are. */
enum cl_status cl_cost_estimate(const struct cl_plan *P, const struct cl_run_opts *o, const char *target,
                                struct cl_cost *c, struct cl_error *e);
/* The same from a scene (makes its plan): `chaoslab run --dry-run`. */
enum cl_status cl_cost_scene(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_cost *c,
                             struct cl_error *e);
/* Add a table (a pass outside the analyses that writes or holds rows); the totals follow. */
enum cl_status cl_cost_add(struct cl_cost *c, const char *name, const char *dataset, int ncol, size_t block,
                           double rows, double mem_rows, enum cl_cost_kind kind, const char *why, struct cl_error *e);
/* Set a dataset's rows (e.g. the crossings a finished run found) and recompute the totals. */
void cl_cost_set_rows(struct cl_cost *c, const char *dataset, double rows);
/* CL_ERR_USAGE (exit 2) with one message naming the keys when the file and journal exceed the
 * free space of the target's file system, or the memory what is available; else CL_OK. */
enum cl_status cl_cost_check(const struct cl_cost *c, const struct cl_scene *sc, struct cl_error *e);
/* Bytes in whole chunks: ceil(rows/block) x block x ncol x 8. */
double cl_cost_chunked(double rows, int ncol, size_t block);
/* "74.3 kB", "56.0 GB" (decimal units: 1 kB = 1000 bytes). */
void cl_cost_human(double bytes, char *buf, size_t len);

#endif /* CL_RUN_H */
