/* cost.c - what a run will write and hold, computed before it starts: the rows of every dataset
 * (from the plan and the scene's keys), the size of the output file, the sweep's journal, the
 * memory of the rows and histories kept in memory; and the check that refuses a run that cannot
 * fit where it would write, before anything is written.
 *
 * The file's size model (HDF5 1.10, chunked datasets without compression, output/hdf5.c):
 *   data      a dataset of n rows x ncol doubles is stored in whole chunks of `block` rows, so it
 *             takes ceil(n / block) x block x ncol x 8 bytes (h5stat's "Raw data" equals this);
 *   index     each chunk has an entry in the dataset's v1 B-tree: 64-entry nodes of ~2.6 kB, about
 *             50 bytes per chunk as measured (49.7 kB for 977 chunks, 188 kB for 3907), so 56;
 *   metadata  superblock, root group, object headers and attributes: 9 kB plus 3.5 kB per dataset
 *             (column names, units, descriptions, the analyses' attributes), plus the strings of the
 *             provenance (the scene's text, the resolved configuration, equations) in the global
 *             heap, measured as 11-13 kB beyond the strings for one dataset, 16-18 kB for two or three;
 *             and 11.5 kB for the root's index of units and descriptions (META_INDEX).
 * tests/test_cost.c holds the estimate against the actual size of real files within 10 % and
 * within 3 kB + 0.1 %.
 *
 * Memory: one member streams its rows into the file (a block of each dataset is buffered); a
 * sweep's members keep all their rows until they are collected in member order (the executor's
 * in_flight at a time), member 0's states are kept for the sensitivity comparison, Lyapunov and
 * MEGNO histories grow with every re-orthonormalisation of a running member, and a finished member
 * is packed once more to append it to the journal. Pages counted are those written (realloc's
 * doubling reserves up to twice as much address space, which costs nothing until touched).
 *
 * Rows are counted per member by the analyses themselves (their estimate_rows and estimate_held
 * hooks, analysis.h); crossings of a surface are not known before the integration, so those tables count as "unknown" and the
 * check uses what is known (a lower bound of the size). */
#include "run.h"
#include "sweep/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <unistd.h>

#define META_BASE 9000.0      /* bytes of a file with no dataset: superblock, root group, attributes */
#define META_DATASET 3500.0   /* bytes per dataset: object header, attributes, chunk B-tree root */
#define META_CHUNK 56.0       /* bytes per chunk: its share of the v1 B-tree */
/* bytes of the root's index of units and descriptions (attribute_names, attribute_units,
 * attribute_descriptions: three variable-length string arrays of ~50 elements, each in global-heap
 * collections of at least 4 kB), measured as 11.3-11.9 kB on the files of tests/test_cost.c */
#define META_INDEX 11500.0
#define JOURNAL_HEAD 128.0    /* bytes of the journal's text header */

/* ---- rows per member: each analysis's estimate_rows hook ---- */

double cl_cost_rows(const struct cl_plan *P, int a, int j, const struct cl_scene *msc, int member,
                    enum cl_cost_kind *kind, char *why, size_t why_len)
{
    struct cl_estimate r = {0, CL_COST_EXACT, "", NULL, 0};
    if (P->an[a]->estimate_rows) {
        P->an[a]->estimate_rows(P, a, j, msc, member, &r);
    } else {
        r.kind = CL_COST_UNKNOWN;
        snprintf(r.why, sizeof r.why, "not estimated (no estimate_rows in analysis %s)", P->an[a]->name);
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

void cl_cost_unknown(const struct cl_cost *c, char *buf, size_t len)
{
    size_t n = 0;
    int k = 0;
    if (len) {
        buf[0] = '\0';
    }
    for (int t = 0; t < c->ntab && n < len; t++) {
        const struct cl_cost_table *T = &c->tab[t];
        if (T->dataset && T->kind == CL_COST_UNKNOWN) {
            k++;
            n += (size_t)snprintf(buf + n, len - n, "%s%s", k == 1 ? "" : k == c->unknown ? " and " : ", ", T->dataset);
        }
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
    c->meta = META_BASE + META_INDEX + META_DATASET * nds + c->strings;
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
    /* rows held, and a dataset's write buffer of one block (output/hdf5.c) */
    T->mem = (mem_rows + (dataset ? (double)T->block : 0.0)) * ncol * sizeof(double);
    snprintf(T->why, sizeof T->why, "%s", why ? why : "");
    totals(c);
    return CL_OK;
}

/* Swept keys that can change how many rows a member gives (its times, intervals, period): any
 * but the initial state, the parameters (system and effect) and the integrator's tolerances,
 * except the period of a stroboscopic section, an expression that may use the parameters. */
static int rows_vary(const struct cl_scene *sc)
{
    static const char *const fixed[] = {"initial.", "parameters.", "effects.", "integrator."};
    if (sc->has_strobe) {
        return 1;
    }
    for (int k = 0; k < sc->sweep_nkeys; k++) {
        int f = 0;
        for (size_t g = 0; g < sizeof fixed / sizeof fixed[0]; g++) {
            f |= strncmp(sc->sweep_keys[k], fixed[g], strlen(fixed[g])) == 0;
        }
        if (!f) {
            return 1;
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
    double held[CL_ANALYSES_MAX];                  /* rows of a running member, the most */
    struct cl_estimate held_first[CL_ANALYSES_MAX]; /* member 0's: its name, columns, what drives it */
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
        if (P->an[a]->estimate_held) {
            struct cl_estimate r = {0, CL_COST_EXACT, "", NULL, 0};
            P->an[a]->estimate_held(P, a, msc, &r);
            y->held[a] = fmax(y->held[a], r.n);
            if (i == 0) {
                y->held_first[a] = r;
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
    /* Members hold their rows until collected: without a sweep rows stream into the file; a sweep
     * holds the executor's in_flight (an unknown executor, refused by the run, counts as the default),
     * integrating at most one member per thread. */
    const struct cl_executor *ex = cl_sweep_executor(o ? o->executor : NULL);
    ex = ex ? ex : cl_sweep_executor(NULL);
    int threads = o ? o->threads : 0;
    c->in_flight = !sc->sweep_n ? 1 : ex->in_flight(threads, members);
    c->running = !sc->sweep_n ? 1 : cl_sweep_threads(threads, c->in_flight);
    /* Every member when a swept key changes its rows; else member 0, and member 1 for the others. */
    int vary = sc->sweep_n && rows_vary(sc);
    int nm = vary ? members : (members > 1 ? 2 : 1);
    for (int i = 0; i < nm && st == CL_OK; i++) {
        if ((st = cl_scene_member(sc, i, msc, e)) == CL_ERR_SOLVER) {
            st = CL_OK; /* a member without a value for a key fails when it runs: counted as if it ran */
        }
        if (st == CL_OK) {
            tally_member(P, msc, i, vary || i == 0 ? 1.0 : (double)(members - 1), y);
        }
    }
    if (sc->sweep_n && repeats == 1) {
        c->journal = JOURNAL_HEAD + members * (sizeof(struct cl_member) + 16.0) + y->packed;
        c->mem_pack = sizeof(struct cl_member) + y->pack_max; /* a member packed to append it */
    }
    if (sc->sweep_n && ex->round_trip) {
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
        const struct cl_estimate *h = &y->held_first[a];
        if (st == CL_OK && P->an[a]->estimate_held && y->held[a] > 0) {
            st = cl_cost_add(c, h->name, NULL, h->ncol, 0, 0, c->running * y->held[a], CL_COST_EXACT, h->why, e);
            c->tab[c->ntab - 1].at_once = c->running;
        }
    }
    if (st == CL_OK && sc->sweep_n && strcmp(sc->on_failure, "record") == 0) {
        st = cl_cost_add(c, "/failures", "/failures", P->swept + 3, 64, 0, 0, CL_COST_UNKNOWN,
                         "one row per failed member", e);
    }
    /* verify.on: while a member runs, its reference (integrated first) holds every row it gave,
     * as many as the member's own, in memory (analysis/verify.c). */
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

/* The plan of sc and its cost, nothing run: `chaoslab run --dry-run`. */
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
