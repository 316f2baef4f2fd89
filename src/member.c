/* member.c - what one member of a run produces, as plain data: row buffers (streamed into a
 * dataset, or kept until collected) and struct cl_member, which packs into one flat byte buffer
 * and back, so an executor can move members between threads or processes (member order and
 * bytes preserved). */
#include "run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum cl_status cl_rows_push(struct cl_rows *b, const double *row, struct cl_error *e)
{
    for (int i = 0; i < b->ncol; i++) {
        if (!isfinite(row[i])) { /* never into a dataset */
            return cl_error_set(e, CL_ERR_SOLVER, "a non-finite value (%g) would be written (column %d of a row "
                                "starting %.17g): stopping", row[i], i, row[0]);
        }
    }
    if (b->sink) {
        return cl_h5_table_append(b->sink, row, e);
    }
    if (b->n == b->cap) {
        long cap = b->cap ? 2 * b->cap : 256;
        double *d = realloc(b->d, (size_t)(cap * b->ncol) * sizeof *d);
        if (!d) {
            return cl_error_set(e, CL_ERR_NOMEM, "out of memory buffering %ld rows", b->n);
        }
        b->d = d;
        b->cap = cap;
    }
    memcpy(b->d + b->n * b->ncol, row, (size_t)b->ncol * sizeof *row);
    b->n++;
    return CL_OK;
}

enum cl_status cl_rows_drain(struct cl_rows *b, struct cl_h5_table *t, struct cl_error *e)
{
    enum cl_status st = CL_OK;
    for (long i = 0; t && st == CL_OK && i < b->n; i++) {
        st = cl_h5_table_append(t, b->d + i * b->ncol, e);
    }
    cl_rows_free(b);
    return st;
}

void cl_rows_free(struct cl_rows *b)
{
    free(b->d);
    b->d = NULL;
    b->n = b->cap = 0;
}

int cl_member_lead(const struct cl_member *mb, double *row)
{
    memcpy(row, mb->swept, (size_t)mb->nswept * sizeof *row);
    return mb->nswept;
}

void cl_member_free(struct cl_member *mb)
{
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            cl_rows_free(&mb->rows[a][j]);
        }
    }
}

/* The packed form (no pointers): the header struct cl_member, as 8-byte words of which only those
 * not zero are stored, after a bitmap of which ones they are (a header is about 4 kB, mostly
 * unused tables, scalars and message buffer: a typical member packs it into a few hundred bytes),
 * then every table's n x ncol rows in table order. */
#define HEAD_WORDS ((sizeof(struct cl_member) + 7) / 8)
#define HEAD_MAP ((HEAD_WORDS + 7) / 8)

/* The header as packed into w (HEAD_WORDS words): pointers cleared, capacities = rows, the bytes
 * of the strings after their NUL zeroed. */
static void head_words(const struct cl_member *mb, unsigned char *w)
{
    struct cl_member head;
    memcpy(&head, mb, sizeof head);
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            head.rows[a][j].d = NULL;
            head.rows[a][j].sink = NULL;
            head.rows[a][j].cap = head.rows[a][j].n;
        }
    }
    size_t k = strnlen(head.err.msg, sizeof head.err.msg);
    memset(head.err.msg + k, 0, sizeof head.err.msg - k);
    k = strnlen(head.note, sizeof head.note);
    memset(head.note + k, 0, sizeof head.note - k);
    memset(w, 0, HEAD_WORDS * 8);
    memcpy(w, &head, sizeof head);
}

/* The packed header of w into out (NULL: only its size); returns its bytes. */
static size_t head_pack(const unsigned char *w, unsigned char *out)
{
    static const unsigned char zero[8];
    size_t n = HEAD_MAP;
    if (out) {
        memset(out, 0, HEAD_MAP);
    }
    for (size_t i = 0; i < HEAD_WORDS; i++) {
        if (memcmp(w + 8 * i, zero, 8) != 0) {
            if (out) {
                out[i / 8] |= (unsigned char)(1u << (i % 8));
                memcpy(out + n, w + 8 * i, 8);
            }
            n += 8;
        }
    }
    return n;
}

static size_t rows_bytes(const struct cl_member *mb)
{
    size_t n = 0;
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            n += (size_t)(mb->rows[a][j].n * mb->rows[a][j].ncol) * sizeof(double);
        }
    }
    return n;
}

size_t cl_member_packed_size(const struct cl_member *mb)
{
    unsigned char w[HEAD_WORDS * 8];
    head_words(mb, w);
    return head_pack(w, NULL) + rows_bytes(mb);
}

void cl_member_pack(const struct cl_member *mb, unsigned char *buf)
{
    unsigned char w[HEAD_WORDS * 8];
    head_words(mb, w);
    unsigned char *p = buf + head_pack(w, buf);
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            const struct cl_rows *r = &mb->rows[a][j];
            size_t len = (size_t)(r->n * r->ncol) * sizeof(double);
            if (len) {
                memcpy(p, r->d, len);
            }
            p += len;
        }
    }
}

/* 1 when the n bytes of s hold a NUL. */
static int terminated(const char *s, size_t n)
{
    return memchr(s, '\0', n) != NULL;
}

enum cl_status cl_member_unpack(const unsigned char *buf, size_t len, struct cl_member *mb, struct cl_error *e)
{
    unsigned char w[HEAD_WORDS * 8];
    size_t head = HEAD_MAP;
    memset(w, 0, sizeof w);
    memset(mb, 0, sizeof *mb);
    if (len < HEAD_MAP) {
        return cl_error_set(e, CL_ERR_IO, "a packed member of %zu bytes is shorter than its header's map (%zu)", len,
                            (size_t)HEAD_MAP);
    }
    for (size_t i = 0; i < HEAD_WORDS; i++) {
        if (buf[i / 8] & (1u << (i % 8))) {
            if (len - head < 8) {
                return cl_error_set(e, CL_ERR_IO, "a packed member of %zu bytes is shorter than its header", len);
            }
            memcpy(w + 8 * i, buf + head, 8);
            head += 8;
        }
    }
    memcpy(mb, w, sizeof *mb);
    /* What every later reader takes for granted, checked before anything is sized from it. */
    const char *bad = NULL;
    if (!terminated(mb->err.msg, sizeof mb->err.msg) || !terminated(mb->note, sizeof mb->note)) {
        bad = "a string runs past its buffer";
    } else if (mb->nswept < 0 || mb->nswept > CL_SWEEP_KEYS_MAX) {
        bad = "its count of swept keys is out of range";
    }
    size_t rows_len = len - head, need = 0;
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            struct cl_rows *r = &mb->rows[a][j];
            r->d = NULL;
            r->sink = NULL;
            if (!bad && (r->ncol < 0 || r->ncol > CL_COLS_MAX || r->n < 0 ||
                         (r->ncol && (size_t)r->n > rows_len / sizeof(double) / (size_t)r->ncol))) {
                bad = "a table's rows or columns are out of range";
            }
            if (bad) {
                r->n = r->cap = 0;
                continue;
            }
            r->cap = r->n;
            need += (size_t)r->n * (size_t)r->ncol * sizeof(double);
        }
    }
    if (bad) {
        memset(mb->rows, 0, sizeof mb->rows);
        return cl_error_set(e, CL_ERR_IO, "a packed member is malformed: %s", bad);
    }
    if (need != rows_len) {
        memset(mb->rows, 0, sizeof mb->rows);
        return cl_error_set(e, CL_ERR_IO, "a packed member holds %zu bytes of rows where its header says %zu",
                            rows_len, need);
    }
    const unsigned char *p = buf + head;
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            struct cl_rows *r = &mb->rows[a][j];
            size_t n = (size_t)r->n * (size_t)r->ncol * sizeof(double);
            if (n && !(r->d = malloc(n))) {
                cl_member_free(mb);
                return cl_error_set(e, CL_ERR_NOMEM, "out of memory unpacking a member");
            }
            if (n) {
                memcpy(r->d, p, n);
            }
            p += n;
        }
    }
    return CL_OK;
}

enum cl_status cl_member_check(const struct cl_member *mb, const struct cl_plan *P, int i, struct cl_error *e)
{
    const struct cl_scene *sc = P->sc;
    double v[CL_SWEEP_KEYS_MAX] = {0};
    if (mb->st != CL_OK && mb->st != CL_ERR_SOLVER) {
        return cl_error_set(e, CL_ERR_USAGE, "its status is %d, never kept", (int)mb->st);
    }
    if (i < 0 || (sc->sweep_n ? i >= sc->sweep_n : i > 0)) {
        return cl_error_set(e, CL_ERR_USAGE, "member %d is not one of the %d", i, sc->sweep_n);
    }
    if (mb->nswept != P->swept) {
        return cl_error_set(e, CL_ERR_USAGE, "it has %d swept keys, the plan %d", mb->nswept, P->swept);
    }
    if (P->swept) {
        cl_scene_member_values(sc, i, v);
        if (memcmp(v, mb->swept, (size_t)P->swept * sizeof *v) != 0) {
            return cl_error_set(e, CL_ERR_USAGE, "its swept values are not member %d's", i);
        }
    }
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            const struct cl_rows *r = &mb->rows[a][j];
            int planned = a < P->n_an && j < P->ntab[a];
            int want = planned ? P->tab[a][j].ncol : 0;
            if (r->ncol == want || (r->n == 0 && r->ncol == 0)) {
                continue;
            }
            const char *ds = planned && P->tab[a][j].dataset ? P->tab[a][j].dataset : NULL;
            if (!planned) {
                return cl_error_set(e, CL_ERR_USAGE, "it has rows (%ld x %d) in table %d.%d, which the plan has not",
                                    r->n, r->ncol, a, j);
            }
            return cl_error_set(e, CL_ERR_USAGE, "table %s%s has %d columns, the plan %d", ds ? ds : P->an[a]->name,
                                ds ? "" : " (in memory)", r->ncol, want);
        }
    }
    return CL_OK;
}
