/* cost.c - what a run will write and hold, computed before it starts: the rows of every dataset
 * (from the plan and the scene's keys), the size of the output file, the sweep's journal, the
 * memory of the rows and histories kept in memory; and the check that refuses a run that cannot
 * fit where it would write, before anything is written.
 *
 * The file's size model (HDF5 1.10, chunked datasets without compression, output_hdf5.c):
 *   data      a dataset of n rows x ncol doubles is stored in whole chunks of `block` rows, so it
 *             takes ceil(n / block) x block x ncol x 8 bytes (h5stat's "Raw data" equals this);
 *   index     each chunk has an entry in the dataset's v1 B-tree: 64-entry nodes of ~2.6 kB, about
 *             50 bytes per chunk as measured (49.7 kB for 977 chunks, 188 kB for 3907), so 56;
 *   metadata  superblock, root group, object headers and attributes: 9 kB plus 3.5 kB per dataset
 *             (column names, units, descriptions, the analyses' attributes), plus the strings of the
 *             provenance (the scene's text, the resolved configuration, equations) in the global
 *             heap, measured as 11-13 kB beyond the strings for one dataset, 16-18 kB for two or three.
 * tests/test_cost.c holds the estimate against the actual size of real files within 10 % and
 * within 3 kB + 0.1 %.
 *
 * Memory: one member streams its rows into the file (a block of each dataset is buffered); a
 * sweep's members keep all their rows until they are collected in member order (OpenMP: a chunk of
 * 4 x threads at a time), member 0's states are kept for the sensitivity comparison, Lyapunov and
 * MEGNO histories grow with every re-orthonormalisation of a running member, and a finished member
 * is packed once more to append it to the journal. Pages counted are those written (realloc's
 * doubling reserves up to twice as much address space, which costs nothing until touched).
 *
 * Rows are counted per member with the analyses' own rules (rules[] below); crossings of a
 * surface are not known before the integration, so those tables count as "unknown" and the
 * check uses what is known (a lower bound of the size). */
#include "run.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <unistd.h>

#define META_BASE 9000.0      /* bytes of a file with no dataset: superblock, root group, attributes */
#define META_DATASET 3500.0   /* bytes per dataset: object header, attributes, chunk B-tree root */
#define META_CHUNK 56.0       /* bytes per chunk: its share of the v1 B-tree */
#define JOURNAL_HEAD 128.0    /* bytes of the journal's text header */

/* ---- rows per member, one rule per table of an analysis ---- */

/* What one member puts into one table. */
struct est {
    double n;                /* rows */
    enum cl_cost_kind kind;
    char why[200];           /* what drives n (filled for the first member only; may stay "") */
};

/* Output times at or after the transient (run.c: a sample is taken when t >= time.start +
 * time.transient; output k is at time.start + span k/(samples - 1), the last exactly time.end). */
static double samples_kept(const struct cl_scene *sc)
{
    long nout = sc->samples;
    double span = sc->t_end - sc->t_start, t_tr = sc->t_start + sc->transient;
    if (nout < 2 || sc->transient <= 0) {
        return (double)(nout < 2 ? 0 : nout);
    }
#define TOUT(k) ((k) == nout - 1 ? sc->t_end : sc->t_start + span * (double)(k) / (double)(nout - 1))
    double g = ceil(sc->transient * (double)(nout - 1) / span);
    long k0 = g < 0 ? 0 : g > (double)nout ? nout : (long)g;
    while (k0 > 0 && TOUT(k0 - 1) >= t_tr) {
        k0--;
    }
    while (k0 < nout && TOUT(k0) < t_tr) {
        k0++;
    }
#undef TOUT
    return (double)(nout - k0);
}

static void rows_samples(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)i;
    r->n = samples_kept(sc);
    snprintf(r->why, sizeof r->why, "time.samples = %ld output times%s", sc->samples,
             r->n < (double)sc->samples ? " (those in time.transient dropped)" : "");
}

/* Rows for every member but member 0 (the reference it is compared with). */
static void rows_samples_others(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    rows_samples(P, sc, i, r);
    r->n = i == 0 ? 0 : r->n;
    snprintf(r->why, sizeof r->why, "time.samples = %ld output times per member but member 0", sc->samples);
}

static void rows_one(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)sc;
    (void)i;
    r->n = 1;
    snprintf(r->why, sizeof r->why, "one row per member");
}

static void rows_one_others(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)sc;
    r->n = i == 0 ? 0 : 1;
    snprintf(r->why, sizeof r->why, "one row per member but member 0");
}

/* One row per Lyapunov exponent (/verify_lyapunov). */
static void rows_exponents(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)i;
    r->n = (double)sc->lyapunov_exponents;
    snprintf(r->why, sizeof r->why, "lyapunov.exponents = %ld rows per member", sc->lyapunov_exponents);
}

static void rows_crossings(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)sc;
    (void)i;
    r->n = 0;
    r->kind = CL_COST_UNKNOWN;
    snprintf(r->why, sizeof r->why, "one row per crossing: not known before the integration");
}

/* Re-orthonormalisations counted (analysis_lyapunov.c: every tau, those starting after the
 * transient): jren = *first .. nren, at t = time.start + tau jren. */
static double lyap_counted(const struct cl_scene *sc, long *first)
{
    long nren = (long)floor((sc->t_end - sc->t_start) / sc->lyapunov_tau * (1 + 1e-12));
    double t_tr = sc->t_start + sc->transient, eps = 1e-12 * (1 + fabs(t_tr));
    long j = 1;
    if (sc->transient > 0) { /* the first j with tprev = t_start + tau (j - 1) >= t_tr - eps */
        double g = floor((t_tr - eps - sc->t_start) / sc->lyapunov_tau);
        j = g < 0 ? 1 : g > (double)nren ? nren + 1 : (long)g + 1;
        while (j > 1 && sc->t_start + sc->lyapunov_tau * (double)(j - 2) >= t_tr - eps) {
            j--;
        }
        while (j <= nren && sc->t_start + sc->lyapunov_tau * (double)(j - 1) < t_tr - eps) {
            j++;
        }
    }
    if (first) {
        *first = j;
    }
    return (double)(nren - j + 1);
}

/* The history keeps every counted one, or when there are more than 20000, a log-spaced subset
 * (analysis_lyapunov.c rows()): the first, then each at or after factor x the last kept
 * (factor^2000 = t_last/t_first), and the last. Found here by jumping from kept to kept: at
 * most 2002 steps. */
static void rows_lyap_history(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)i;
    long j0;
    double n = lyap_counted(sc, &j0);
#define HIST_T(m) (sc->t_start + sc->lyapunov_tau * (double)(j0 + (m)))
    double t0 = n > 0 ? HIST_T(0) : 0, t1 = n > 0 ? HIST_T((long)n - 1) : 0;
    double factor = n > 20000 && t0 > 0 ? pow(t1 / t0, 1.0 / 2000.0) : 0.0;
    r->n = n;
    if (factor > 0.0) {
        long m = 0, last = (long)n - 1, kept = 1;
        while (m < last) {
            double next = HIST_T(m) * factor;
            double g = ceil((next - sc->t_start) / sc->lyapunov_tau) - (double)j0;
            long k = g < (double)(m + 1) ? m + 1 : g > (double)last ? last : (long)g;
            while (k > m + 1 && HIST_T(k - 1) >= next) {
                k--;
            }
            while (k < last && HIST_T(k) < next) {
                k++;
            }
            m = k;
            kept++;
        }
        r->n = (double)kept;
    }
#undef HIST_T
    r->kind = sc->lyapunov_target_error > 0 ? CL_COST_AT_MOST : CL_COST_EXACT;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/lyapunov.tau = %.6g re-orthonormalisations%s%s", n,
             r->n < n ? ", log-spaced" : "", sc->lyapunov_target_error > 0 ? " (fewer when lyapunov.target_error stops it)" : "");
}

/* analysis_chaos.c: a row at every rescaling and one at the end unless it falls on the last. */
static void rows_chaos_series(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)i;
    long nstop = (long)floor((sc->t_end - sc->t_start) / sc->chaos_tau * (1 + 1e-12));
    double t_last = sc->t_start + sc->chaos_tau * (double)nstop;
    int end_row = nstop == 0 || sc->t_end > t_last * (1 + 1e-14) + 1e-14;
    r->n = (double)nstop + end_row;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/chaos.tau = %ld rescalings%s", nstop,
             end_row ? " and the end" : "");
}

/* analysis_section.c: records at t_start + phase + k period from the first after the transient
 * up to time.end. */
static void rows_strobe(const struct cl_plan *P, const struct cl_scene *sc, int i, struct est *r)
{
    (void)P;
    (void)i;
    double T = sc->section_period, t0 = sc->t_start + sc->section_phase, t_tr = sc->t_start + sc->transient;
#define STROBE(k) (sc->t_start + sc->section_phase + (double)(k) * T)
    double g0 = ceil((t_tr - t0) / T), g1 = floor((sc->t_end - t0) / T);
    long k0 = g0 > 0 ? (long)g0 : 0, k1 = g1 > -1 ? (long)g1 : -1;
    while (k0 > 0 && STROBE(k0 - 1) >= t_tr) {
        k0--;
    }
    while (STROBE(k0) < t_tr) {
        k0++;
    }
    while (STROBE(k1 + 1) <= sc->t_end) {
        k1++;
    }
    while (k1 >= 0 && STROBE(k1) > sc->t_end) {
        k1--;
    }
#undef STROBE
    r->n = k1 >= k0 ? (double)(k1 - k0 + 1) : 0;
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/section.period = %.6g records", r->n);
}

/* The rule of each table: the analysis, the table's dataset (NULL: rows kept for collect() only),
 * the rows one member gives it. A table without a rule counts as unknown. */
static const struct rule {
    const struct cl_analysis *an;
    const char *dataset;
    void (*rows)(const struct cl_plan *P, const struct cl_scene *sc, int member, struct est *r);
} rules[] = {
    {&cl_analysis_trajectory, "/trajectory", rows_samples},
    {&cl_analysis_section, "/section", rows_crossings},
    {&cl_analysis_strobe, "/section", rows_strobe},
    {&cl_analysis_bifurcation, "/bifurcation", rows_crossings},
    {&cl_analysis_sensitivity, NULL, rows_samples},
    {&cl_analysis_sensitivity, "/separation", rows_samples_others},
    {&cl_analysis_sensitivity, "/sensitivity", rows_one_others},
    {&cl_analysis_lyapunov, "/lyapunov", rows_one},
    {&cl_analysis_lyapunov, "/lyapunov_history", rows_lyap_history},
    {&cl_analysis_chaos, "/chaos", rows_one},
    {&cl_analysis_chaos, "/chaos_series", rows_chaos_series},
    {&cl_analysis_verify, "/verify", rows_samples},
    {&cl_analysis_verify, "/verify_crossings", rows_crossings},
    {&cl_analysis_verify, "/verify_lyapunov", rows_exponents},
    {&cl_analysis_verify, NULL, rows_samples}, /* the reference's samples (and /verify_crossings, /verify_lyapunov
                                                  when the scene has none: no rows) */
};

/* What an analysis holds in memory beyond its rows while a member runs, as rows of doubles. */
static void held_lyap(const struct cl_scene *sc, struct est *r)
{
    r->n = lyap_counted(sc, NULL); /* lyapunov.c: the time and the k sums at every counted one */
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/lyapunov.tau = %.6g re-orthonormalisations", r->n);
}

static void held_chaos(const struct cl_scene *sc, struct est *r)
{
    double nstop = floor((sc->t_end - sc->t_start) / sc->chaos_tau * (1 + 1e-12));
    r->n = sc->chaos_mask & CL_CHAOS_MEGNO ? nstop + 1 : 0; /* (t, <Y>) at every rescaling and the end */
    snprintf(r->why, sizeof r->why, "(time.end - time.start)/chaos.tau = %.6g rescalings", nstop);
}

static const struct held {
    const struct cl_analysis *an;
    const char *name;
    void (*rows)(const struct cl_scene *sc, struct est *r);
    int ncol_k;     /* columns: ncol + ncol_k x (lyapunov.exponents) */
    int ncol;
} helds[] = {
    {&cl_analysis_lyapunov, "Lyapunov history in memory", held_lyap, 1, 1},
    {&cl_analysis_chaos, "MEGNO history in memory", held_chaos, 0, 2},
};

static int same(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

double cl_cost_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                    enum cl_cost_kind *kind, char *why, size_t why_len)
{
    struct est r = {0, CL_COST_EXACT, ""};
    const struct rule *u = NULL;
    for (size_t k = 0; k < sizeof rules / sizeof rules[0] && !u; k++) {
        if (rules[k].an == P->an[a] && same(rules[k].dataset, P->tab[a][j].dataset)) {
            u = &rules[k];
        }
    }
    if (u) {
        u->rows(P, msc, member, &r);
    } else {
        r.kind = CL_COST_UNKNOWN;
        snprintf(r.why, sizeof r.why, "not estimated (no rule in cost.c)");
    }
    if (kind) {
        *kind = r.kind;
    }
    if (why && why_len) {
        snprintf(why, why_len, "%s", r.why);
    }
    return r.n;
}

/* ---- the estimate ---- */

double cl_cost_chunked(double rows, int ncol, size_t block)
{
    double b = block ? (double)block : 1.0;
    return ceil(rows / b) * b * ncol * sizeof(double);
}

void cl_cost_human(double bytes, char *buf, size_t len)
{
    static const char *units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
    int u = 0;
    double v = bytes;
    while (fabs(v) >= 1000.0 && u < 6) {
        v /= 1000.0;
        u++;
    }
    if (u == 0) {
        snprintf(buf, len, "%.0f bytes", v);
    } else {
        snprintf(buf, len, "%.*f %s", v < 10 ? 2 : v < 100 ? 1 : 0, v, units[u]);
    }
}

/* The totals from the tables (after a table's rows changed). */
static void totals(struct cl_cost *c)
{
    double data = 0;
    int nds = 0;
    c->unknown = 0;
    c->mem = c->mem_pack;
    for (int t = 0; t < c->ntab; t++) {
        struct cl_cost_table *T = &c->tab[t];
        c->mem += T->mem;
        if (!T->dataset) {
            continue;
        }
        c->unknown += T->kind == CL_COST_UNKNOWN;
        T->bytes = cl_cost_chunked(T->rows, T->ncol, T->block);
        data += T->bytes + META_CHUNK * ceil(T->rows / (double)T->block);
        nds++;
    }
    c->meta = META_BASE + META_DATASET * nds + c->strings;
    c->file = c->meta + data;
    c->disk = c->file + c->journal;
}

void cl_cost_set_rows(struct cl_cost *c, const char *dataset, double rows)
{
    for (int t = 0; t < c->ntab; t++) {
        if (c->tab[t].dataset && strcmp(c->tab[t].dataset, dataset) == 0) {
            c->tab[t].rows = rows;
            c->tab[t].kind = CL_COST_EXACT;
        }
    }
    totals(c);
}

enum cl_status cl_cost_add(struct cl_cost *c, const char *name, const char *dataset, int ncol, size_t block,
                           double rows, double mem_rows, enum cl_cost_kind kind, const char *why, struct cl_error *e)
{
    if (c->ntab == CL_COST_TABLES) {
        return cl_error_set(e, CL_ERR_USAGE, "more than %d tables in the cost of a run", CL_COST_TABLES);
    }
    struct cl_cost_table *T = &c->tab[c->ntab++];
    memset(T, 0, sizeof *T);
    T->name = name ? name : dataset;
    T->dataset = dataset;
    T->ncol = ncol;
    T->block = block ? block : 1024;
    T->rows = rows;
    T->kind = kind;
    T->mem_rows = mem_rows;
    T->at_once = 1;
    /* rows held, and a dataset's write buffer of one block (output_hdf5.c) */
    T->mem = (mem_rows + (dataset ? (double)T->block : 0.0)) * ncol * sizeof(double);
    snprintf(T->why, sizeof T->why, "%s", why ? why : "");
    totals(c);
    return CL_OK;
}

/* Swept keys that can change how many rows a member gives (its times, intervals, period); the
 * others (initial state, parameters, tolerances) cannot, except the period of a stroboscopic
 * section, an expression that may use the parameters. */
static int rows_vary(const struct cl_scene *sc)
{
    static const char *const groups[] = {"time.", "lyapunov.", "chaos.", "section."};
    if (sc->has_strobe) {
        return 1;
    }
    for (int k = 0; k < sc->sweep_nkeys; k++) {
        for (size_t g = 0; g < sizeof groups / sizeof groups[0]; g++) {
            if (strncmp(sc->sweep_keys[k], groups[g], strlen(groups[g])) == 0) {
                return 1;
            }
        }
    }
    return 0;
}

static double mem_available(void)
{
    FILE *f = fopen("/proc/meminfo", "r");
    char line[256];
    double kb = NAN;
    while (f && fgets(line, sizeof line, f)) {
        if (sscanf(line, "MemAvailable: %lf kB", &kb) == 1) {
            break;
        }
    }
    if (f) {
        fclose(f);
    }
    if (isnan(kb)) {
        long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
        return pages > 0 && size > 0 ? (double)pages * (double)size : NAN;
    }
    return kb * 1024.0;
}

/* The directory the target goes into ("." when it names none). */
static void target_dir(const char *target, char *dir, size_t len)
{
    const char *slash = strrchr(target, '/');
    if (!slash) {
        snprintf(dir, len, ".");
    } else if (slash == target) {
        snprintf(dir, len, "/");
    } else {
        snprintf(dir, len, "%.*s", (int)(slash - target), target);
    }
}

/* Per plan table and per held history: what the members give, summed and at the peak. */
struct tally {
    double rows[CL_ANALYSES_MAX][CL_TABLES_MAX];  /* all members */
    double buf[CL_ANALYSES_MAX][CL_TABLES_MAX];   /* one member's rows held until collected, the most */
    double ref[CL_ANALYSES_MAX][CL_TABLES_MAX];   /* member 0's rows kept for the whole sweep */
    enum cl_cost_kind kind[CL_ANALYSES_MAX][CL_TABLES_MAX];
    char why[CL_ANALYSES_MAX][CL_TABLES_MAX][200];
    double held[CL_ANALYSES_MAX][sizeof helds / sizeof helds[0]]; /* rows of a running member, the most */
    char held_why[CL_ANALYSES_MAX][sizeof helds / sizeof helds[0]][200];
    double packed;                                 /* bytes of rows in the journal, all members */
    double pack_max;                               /* of one member, the most */
};

/* Member i (scene msc) into the tally, counted weight times. */
static void tally_member(const struct cl_plan *P, const struct cl_scene *msc, int i, double weight, struct tally *y)
{
    const struct cl_scene *sc = P->sc;
    double packed = 0;
    for (int a = 0; a < P->n_an; a++) {
        for (int j = 0; j < P->ntab[a]; j++) {
            const struct cl_table_spec *t = &P->tab[a][j];
            enum cl_cost_kind k;
            double n = cl_cost_rows(P, a, j, msc, i, &k, i == 0 ? y->why[a][j] : NULL, sizeof y->why[a][j]);
            y->rows[a][j] += weight * n;
            y->kind[a][j] = k > y->kind[a][j] ? k : y->kind[a][j];
            if (t->member_rows) {
                y->packed += weight * n * t->ncol * sizeof(double);
                packed += n * t->ncol * sizeof(double);
                /* a sweep buffers every member table; one member streams those with a dataset, unless
                 * an analysis compares them at its end (P->keep_rows: verify.on) */
                if (sc->sweep_n || !t->dataset || P->keep_rows) {
                    y->buf[a][j] = fmax(y->buf[a][j], n);
                }
                if (i == 0 && sc->sweep_n && !t->dataset) {
                    y->ref[a][j] = n; /* sensitivity: member 0's states, compared with every other */
                }
            }
        }
        for (size_t h = 0; h < sizeof helds / sizeof helds[0]; h++) {
            if (helds[h].an == P->an[a]) {
                struct est r = {0, CL_COST_EXACT, ""};
                helds[h].rows(msc, &r);
                y->held[a][h] = fmax(y->held[a][h], r.n);
                if (i == 0) {
                    snprintf(y->held_why[a][h], sizeof y->held_why[a][h], "%s", r.why);
                }
            }
        }
    }
    y->pack_max = fmax(y->pack_max, packed);
}

enum cl_status cl_cost_estimate(const struct cl_plan *P, const struct cl_run_opts *o, const char *target,
                                struct cl_cost *c, struct cl_error *e)
{
    const struct cl_scene *sc = P->sc;
    int members = sc->sweep_n ? sc->sweep_n : 1;
    int repeats = o && o->repeats > 0 ? o->repeats : 1;
    struct tally *y = calloc(1, sizeof *y);
    struct cl_scene *msc = malloc(sizeof *msc);
    enum cl_status st = CL_OK;
    memset(c, 0, sizeof *c);
    if (!y || !msc) {
        free(y);
        free(msc);
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    snprintf(c->target, sizeof c->target, "%s", target);
    target_dir(target, c->dir, sizeof c->dir);
    char *abs = realpath(c->dir, NULL); /* "." says little in a message */
    if (abs) {
        snprintf(c->dir, sizeof c->dir, "%s", abs);
        free(abs);
    }
    c->members = members;
    c->strings = (double)(strlen(sc->path) + (sc->text ? strlen(sc->text) : 0) + strlen(sc->config) +
                          (sc->sys->equations ? strlen(sc->sys->equations) : 0) +
                          (sc->sys->code_note ? strlen(sc->sys->code_note) : 0) + strlen(sc->warnings));
    /* Members hold their rows until collected: without a sweep rows stream into the file; the
     * OpenMP executor runs a chunk of 4 x threads and collects it, the serial one one member. */
    int threads = o && o->threads > 0 ? o->threads : omp_get_max_threads();
    int serial = o && o->executor && strcmp(o->executor, "serial") == 0;
    c->in_flight = !sc->sweep_n || serial ? 1 : (4 * threads < members ? 4 * threads : members);
    c->running = !sc->sweep_n || serial ? 1 : (threads < members ? threads : members);
    /* Every member when a swept key changes its rows; else member 0, and member 1 for the others. */
    int vary = sc->sweep_n && rows_vary(sc);
    int nm = vary ? members : (members > 1 ? 2 : 1);
    for (int i = 0; i < nm && st == CL_OK; i++) {
        if ((st = cl_scene_member(sc, i, msc, e)) == CL_OK) {
            tally_member(P, msc, i, vary || i == 0 ? 1.0 : (double)(members - 1), y);
        }
    }
    if (sc->sweep_n && repeats == 1) {
        c->journal = JOURNAL_HEAD + members * (sizeof(struct cl_member) + 16.0) + y->packed;
        c->mem_pack = sizeof(struct cl_member) + y->pack_max; /* a member packed to append it */
    }
    if (sc->sweep_n && serial) {
        c->mem_pack += sizeof(struct cl_member) + 2 * y->pack_max; /* packed and unpacked again */
    }
    for (int a = 0; a < P->n_an && st == CL_OK; a++) {
        for (int j = 0; j < P->ntab[a] && st == CL_OK; j++) {
            const struct cl_table_spec *t = &P->tab[a][j];
            const char *name = t->dataset ? t->dataset : "member states in memory";
            st = cl_cost_add(c, name, t->dataset, t->ncol, t->block, t->dataset ? y->rows[a][j] : 0,
                             c->in_flight * y->buf[a][j] + y->ref[a][j], y->kind[a][j], y->why[a][j], e);
            c->tab[c->ntab - 1].at_once = y->buf[a][j] > 0 ? c->in_flight : 1;
        }
        for (size_t h = 0; h < sizeof helds / sizeof helds[0] && st == CL_OK; h++) {
            if (helds[h].an == P->an[a] && y->held[a][h] > 0) {
                int ncol = helds[h].ncol + helds[h].ncol_k * (int)sc->lyapunov_exponents;
                st = cl_cost_add(c, helds[h].name, NULL, ncol, 0, 0, c->running * y->held[a][h], CL_COST_EXACT,
                                 y->held_why[a][h], e);
                c->tab[c->ntab - 1].at_once = c->running;
            }
        }
    }
    if (st == CL_OK && sc->sweep_n && strcmp(sc->on_failure, "record") == 0) {
        st = cl_cost_add(c, "/failures", "/failures", P->swept + 3, 64, 0, 0, CL_COST_UNKNOWN,
                         "one row per failed member", e);
    }
    /* verify.on: while a member runs, its reference (integrated first) holds every row it gave,
     * as many as the member's own, in memory (analysis_verify.c). */
    if (st == CL_OK && sc->verify) {
        st = cl_cost_add(c, "verify reference in memory", NULL, 1, 0, 0,
                         c->running * y->pack_max / sizeof(double), CL_COST_EXACT,
                         "verify.on: the reference run's rows of one member, per running member", e);
        c->tab[c->ntab - 1].at_once = c->running;
        /* /verify's ~20 attributes (reference, tolerances, horizon, counters, the definition text):
         * ~5 kB in the file, measured on fig3_9_section_gamma3_1.ini (HDF5 1.10, compact storage) */
        c->strings += 5000;
    }
    free(y);
    free(msc);
    if (st != CL_OK) {
        return st;
    }
    struct statvfs fs;
    /* A file system that reports no blocks at all (procfs, some FUSE mounts) says nothing about
     * its space: unknown, and writing there fails or not on its own. */
    c->free_disk = statvfs(c->dir, &fs) == 0 && fs.f_blocks > 0 ? (double)fs.f_bavail * (double)fs.f_frsize : NAN;
    c->mem_avail = mem_available();
    totals(c);
    return CL_OK;
}

/* The table that weighs most in the file (by_mem = 0: datasets only) or in memory; NULL: none. */
static const struct cl_cost_table *heaviest(const struct cl_cost *c, int by_mem)
{
    const struct cl_cost_table *best = NULL;
    for (int t = 0; t < c->ntab; t++) {
        double w = by_mem ? c->tab[t].mem : c->tab[t].bytes;
        if ((by_mem || c->tab[t].dataset) && (!best || w > (by_mem ? best->mem : best->bytes))) {
            best = &c->tab[t];
        }
    }
    return best;
}

enum cl_status cl_cost_check(const struct cl_cost *c, const struct cl_scene *sc, struct cl_error *e)
{
    char need[32], have[32], part[32], extra[128] = "";
    /* Fixed steps: the step count is known before the run (the engine would stop at max_steps after
     * integrating that far; 4e13 steps of dt = 1e-12 over 40 s is minutes of work to learn it). */
    double span = sc->t_end - sc->t_start, steps = sc->dt > 0.0 ? ceil(span / sc->dt * (1.0 - 1e-12)) : 0.0;
    if (sc->dt > 0.0 && steps > (double)sc->max_steps) {
        return cl_error_set(e, CL_ERR_USAGE,
                            "%s: the run needs (time.end - time.start) / integrator.dt = (%g - %g) / %g = %.4g fixed "
                            "steps, more than integrator.max_steps = %ld; raise integrator.dt or integrator.max_steps",
                            sc->path, sc->t_end, sc->t_start, sc->dt, steps, sc->max_steps);
    }
    if (!isnan(c->free_disk) && c->disk > c->free_disk) {
        const struct cl_cost_table *T = heaviest(c, 0);
        if (!T) { /* metadata alone */
            cl_cost_human(c->disk, need, sizeof need);
            cl_cost_human(c->free_disk, have, sizeof have);
            return cl_error_set(e, CL_ERR_USAGE, "%s: the run would write %s into %s, which has %s free", sc->path,
                                need, c->dir, have);
        }
        cl_cost_human(c->disk, need, sizeof need);
        cl_cost_human(c->free_disk, have, sizeof have);
        cl_cost_human(T->bytes, part, sizeof part);
        if (c->journal > 0) {
            char jr[32];
            cl_cost_human(c->journal, jr, sizeof jr);
            snprintf(extra, sizeof extra, ", and the sweep's journal %s while it runs", jr);
        }
        return cl_error_set(e, CL_ERR_USAGE,
                            "%s: the run would write %s%s into %s, which has %s free: %s %s (%s x %d member%s = %.4g "
                            "rows x %d columns x 8 bytes)%s; lower those keys, or write elsewhere with -o "
                            "(`chaoslab run --dry-run` shows the plan)", sc->path, c->unknown ? "at least " : "", need,
                            c->dir, have, T->name, part, T->why, c->members, c->members == 1 ? "" : "s", T->rows,
                            T->ncol, extra);
    }
    const struct cl_cost_table *M = heaviest(c, 1);
    if (!isnan(c->mem_avail) && c->mem > c->mem_avail && M) {
        const struct cl_cost_table *T = M;
        cl_cost_human(c->mem, need, sizeof need);
        cl_cost_human(c->mem_avail, have, sizeof have);
        cl_cost_human(T->mem, part, sizeof part);
        return cl_error_set(e, CL_ERR_USAGE,
                            "%s: the run would hold %s in memory, more than the %s available: %s %s (%s x %d member%s "
                            "at a time = %.4g rows x %d columns x 8 bytes); lower those keys (`chaoslab run --dry-run` "
                            "shows the plan)", sc->path, need, have, T->name, part, T->why, T->at_once,
                            T->at_once == 1 ? "" : "s", T->mem_rows, T->ncol);
    }
    return CL_OK;
}

enum cl_status cl_cost_scene(const struct cl_scene *sc, const struct cl_run_opts *o, struct cl_cost *c,
                             struct cl_error *e)
{
    struct cl_plan *P = malloc(sizeof *P);
    enum cl_status st;
    if (!P) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    if ((st = cl_plan_make(sc, P, e)) == CL_OK) {
        st = cl_cost_estimate(P, o, o && o->out_path ? o->out_path : sc->output_file, c, e);
    }
    free(P);
    return st;
}
