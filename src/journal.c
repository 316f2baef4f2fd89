/* journal.c - the finished members of a sweep, kept beside its target as they are collected
 * (TARGET without .h5, plus .resume), so that a run stopped part-way (SIGTERM at the end of a batch
 * slot, SIGINT, a failure) can be continued: `chaoslab run --resume` feeds the journal's members
 * to the analyses again, in member order, and computes only the rest. The file it writes then
 * equals an uninterrupted run's, because the analyses see the same members (cl_member_pack).
 *
 * Format: a text header "chaoslab resume 1\nidentity HEX\nmembers N\n" (HEX: the SHA-256 of the
 * scene's text and resolved configuration, so a journal never continues another scene), then one
 * record per member in member order: its packed length (8 bytes, little-endian), the packed
 * member, and the FNV-1a hash of those bytes (8 bytes). A record cut short (a kill mid-write) or
 * with a wrong hash ends the journal there; appending starts after the last good record. Every
 * record is flushed to the kernel when written (it survives SIGKILL, not a power cut). */
#include "run.h"

#include <errno.h>
#include <nettle/sha2.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define JOURNAL_MAGIC "chaoslab resume 1\n"

struct cl_journal {
    FILE *f;
    char path[CL_PATH_MAX + 16];
    long good;  /* file offset after the last good record */
    int have;   /* members in the journal */
    int read;   /* members read back so far */
};

void cl_journal_path(const char *target, char *buf, size_t len)
{
    cl_output_sibling(target, ".resume", buf, len);
}

static void identity(const struct cl_scene *sc, char *hex)
{
    struct sha256_ctx ctx;
    uint8_t d[SHA256_DIGEST_SIZE];
    const char *text = sc->text ? sc->text : "";
    sha256_init(&ctx);
    sha256_update(&ctx, strlen(text) + 1, (const uint8_t *)text);
    sha256_update(&ctx, strlen(sc->config) + 1, (const uint8_t *)sc->config);
    sha256_digest(&ctx, sizeof d, d);
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
}

static uint64_t fnv1a(const unsigned char *b, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++) {
        h = (h ^ b[i]) * 1099511628211ull;
    }
    return h;
}

static void put64(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) {
        p[i] = (unsigned char)(v >> (8 * i));
    }
}

static uint64_t get64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++) {
        v |= (uint64_t)p[i] << (8 * i);
    }
    return v;
}

/* The next record's packed member into *buf (malloc'ed) and its length; 0, or -1 at the end of
 * the good records. */
static int next_record(FILE *f, unsigned char **buf, size_t *len)
{
    unsigned char h[8];
    if (fread(h, 1, 8, f) != 8) {
        return -1;
    }
    uint64_t n = get64(h);
    if (n == 0 || n > ((uint64_t)1 << 40)) {
        return -1;
    }
    unsigned char *b = malloc((size_t)n);
    if (!b || fread(b, 1, (size_t)n, f) != n || fread(h, 1, 8, f) != 8 || get64(h) != fnv1a(b, (size_t)n)) {
        free(b);
        return -1;
    }
    *buf = b;
    *len = (size_t)n;
    return 0;
}

enum cl_status cl_journal_open(const struct cl_scene *sc, const char *target, int resume, struct cl_journal **out,
                               int *have, struct cl_error *e)
{
    char hex[2 * SHA256_DIGEST_SIZE + 1], line[256];
    struct cl_journal *j = calloc(1, sizeof *j);
    *out = NULL;
    *have = 0;
    if (!j) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    identity(sc, hex);
    cl_journal_path(target, j->path, sizeof j->path);
    if (resume && (j->f = fopen(j->path, "r+b"))) {
        char want[256];
        snprintf(want, sizeof want, JOURNAL_MAGIC "identity %s\nmembers %d\n", hex, sc->sweep_n);
        size_t wl = strlen(want);
        if (fread(line, 1, wl, j->f) != wl || memcmp(line, want, wl) != 0) {
            fclose(j->f);
            free(j);
            return cl_error_set(e, CL_ERR_USAGE, "%s: --resume: this journal belongs to another scene, configuration or "
                                "sweep (run without --resume to start over)", target);
        }
        j->good = (long)wl;
        unsigned char *b;
        size_t n;
        while (j->have < sc->sweep_n && next_record(j->f, &b, &n) == 0) {
            free(b);
            j->have++;
            j->good = ftell(j->f);
        }
        if (fflush(j->f) != 0 || ftruncate(fileno(j->f), j->good) != 0 || fseek(j->f, (long)wl, SEEK_SET) != 0) {
            fclose(j->f);
            free(j);
            return cl_error_set(e, CL_ERR_IO, "%s: cannot read: %s", j->path, strerror(errno));
        }
        *have = j->have;
        *out = j;
        return CL_OK;
    }
    if (!(j->f = fopen(j->path, "wb"))) {
        free(j);
        return cl_error_set(e, CL_ERR_IO, "%s: cannot write the sweep's journal: %s", target, strerror(errno));
    }
    if (fprintf(j->f, JOURNAL_MAGIC "identity %s\nmembers %d\n", hex, sc->sweep_n) < 0 || fflush(j->f) != 0) {
        fclose(j->f);
        unlink(j->path);
        free(j);
        return cl_error_set(e, CL_ERR_IO, "%s: cannot write the sweep's journal", target);
    }
    j->good = ftell(j->f);
    *out = j;
    return CL_OK;
}

enum cl_status cl_journal_read(struct cl_journal *j, struct cl_member *mb, struct cl_error *e)
{
    unsigned char *b;
    size_t n;
    if (j->read >= j->have || next_record(j->f, &b, &n) != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: a member vanished while it was read back", j->path);
    }
    j->read++;
    enum cl_status st = cl_member_unpack(b, n, mb, e);
    free(b);
    if (j->read == j->have && fseek(j->f, j->good, SEEK_SET) != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: %s", j->path, strerror(errno));
    }
    return st;
}

enum cl_status cl_journal_append(struct cl_journal *j, const struct cl_member *mb, struct cl_error *e)
{
    if (j->read < j->have) {
        return cl_error_set(e, CL_ERR_IO, "%s: members appended before the journal was read back", j->path);
    }
    size_t n = cl_member_packed_size(mb);
    unsigned char *b = malloc(n + 16);
    if (!b) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    put64(b, n);
    cl_member_pack(mb, b + 8);
    put64(b + 8 + n, fnv1a(b + 8, n));
    int ok = fseek(j->f, j->good, SEEK_SET) == 0 && fwrite(b, 1, n + 16, j->f) == n + 16 && fflush(j->f) == 0;
    free(b);
    if (!ok) {
        return cl_error_set(e, CL_ERR_IO, "%s: cannot write: %s", j->path, strerror(errno));
    }
    j->good = ftell(j->f);
    j->have++;
    j->read++;
    return CL_OK;
}

int cl_journal_members(const struct cl_journal *j)
{
    return j ? j->have : 0;
}

const char *cl_journal_name(const struct cl_journal *j)
{
    return j ? j->path : "";
}

void cl_journal_close(struct cl_journal *j, int remove)
{
    if (!j) {
        return;
    }
    fclose(j->f);
    if (remove) {
        unlink(j->path);
    }
    free(j);
}
