/* journal.c - the finished members of a sweep, kept beside its target as they are collected
 * (TARGET without .h5, plus .resume), so that a run stopped part-way (SIGTERM at the end of a batch
 * slot, SIGINT, a failure) can be continued: `chaoslab run --resume` feeds the journal's members
 * to the analyses again, in member order, and computes only the rest. The file it writes then
 * equals an uninterrupted run's, because the analyses see the same members (cl_member_pack).
 *
 * Format: a text header "chaoslab resume 2\nversion V\nidentity HEX\nmembers N\n" (V: chaoslab's
 * version, git revision and the executable's build id, so that only the build that wrote a journal
 * reads it (the packed members are its structs); HEX: the SHA-256 of the scene's text and
 * resolved configuration, so a journal never continues another scene), then one
 * record per member in member order: its packed length (8 bytes, little-endian), the packed
 * member, and the FNV-1a hash of those bytes (8 bytes). A record cut short (a kill mid-write) or
 * with a wrong hash ends the journal there; appending starts after the last good record. Every
 * record is flushed to the kernel when written (it survives SIGKILL, not a power cut). A record's
 * hash is a checksum, not a signature: run_scene.c checks every member read back against the plan.
 *
 * The journal is created with O_CREAT|O_EXCL|O_NOFOLLOW (whatever was at its name, a regular file
 * or a symbolic link, is removed first; anything else is refused), and an existing one is opened
 * with O_NOFOLLOW and must be a regular file: a link planted at its name is never followed. */
#define _GNU_SOURCE /* dl_iterate_phdr */
#include "run.h"
#include "output/output.h"

#include <errno.h>
#include <fcntl.h>
#include <link.h>
#include <nettle/sha2.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define JOURNAL_MAGIC "chaoslab resume 2\n"
#define JOURNAL_MAGIC_ANY "chaoslab resume "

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

/* The GNU build id of the running executable (dl_iterate_phdr: its first object), as hex. */
static int build_id_of(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size;
    char *hex = data;
    for (int i = 0; i < info->dlpi_phnum; i++) {
        const ElfW(Phdr) *ph = &info->dlpi_phdr[i];
        if (ph->p_type != PT_NOTE) {
            continue;
        }
        const unsigned char *p = (const unsigned char *)(info->dlpi_addr + ph->p_vaddr), *end = p + ph->p_memsz;
        while (p + sizeof(ElfW(Nhdr)) <= end) {
            const ElfW(Nhdr) *nh = (const ElfW(Nhdr) *)(const void *)p;
            const unsigned char *name = p + sizeof *nh, *desc = name + ((nh->n_namesz + 3) & ~3u);
            if (desc + nh->n_descsz > end) {
                break;
            }
            if (nh->n_type == NT_GNU_BUILD_ID && nh->n_namesz == 4 && memcmp(name, "GNU", 4) == 0) {
                for (unsigned k = 0; k < nh->n_descsz && k < 32; k++) {
                    snprintf(hex + 2 * k, 3, "%02x", desc[k]);
                }
                return 1;
            }
            p = desc + ((nh->n_descsz + 3) & ~3u);
        }
    }
    return 1; /* the executable only */
}

/* "V (git REV) build ID": the build whose structs the journal's records are. */
static const char *journal_version(void)
{
    static char v[200];
    if (!v[0]) {
        char id[80] = "unknown";
        dl_iterate_phdr(build_id_of, id);
        snprintf(v, sizeof v, "%s build %s", cl_version(), id);
    }
    return v;
}

/* One header line (at most len - 1 bytes with its '\n') into line; 0, or -1 (end of file first). */
static int header_line(FILE *f, char *line, size_t len)
{
    if (!fgets(line, (int)len, f) || !strchr(line, '\n')) {
        return -1;
    }
    return 0;
}

/* An existing journal, read up to its last good record; CL_OK with j->f open. */
static enum cl_status open_existing(struct cl_journal *j, const struct cl_scene *sc, const char *hex, int fd,
                                    const char *target, struct cl_error *e)
{
    char line[512], want[256];
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return cl_error_set(e, CL_ERR_USAGE, "journal %s: not a regular file; chaoslab reads only a regular file as "
                            "a journal", j->path);
    }
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    if (!(j->f = fdopen(fd, "r+b"))) {
        close(fd);
        return cl_error_set(e, CL_ERR_IO, "journal %s: %s", j->path, strerror(errno));
    }
    const char *why = NULL;
    if (header_line(j->f, line, sizeof line) != 0) {
        why = "is damaged: its header is cut short (run without --resume to start over)";
    } else if (strcmp(line, JOURNAL_MAGIC) != 0) {
        why = strncmp(line, JOURNAL_MAGIC_ANY, strlen(JOURNAL_MAGIC_ANY)) == 0
                  ? "was written by another version of chaoslab, in another format (run without --resume to start "
                    "over)"
                  : "is not a chaoslab journal (run without --resume to start over)";
    } else if (header_line(j->f, line, sizeof line) != 0) {
        why = "is damaged: its header is cut short (run without --resume to start over)";
    } else if (snprintf(want, sizeof want, "version %s\n", journal_version()) > 0 && strcmp(line, want) != 0) {
        line[strcspn(line, "\n")] = '\0';
        return cl_error_set(e, CL_ERR_USAGE, "journal %s: written by chaoslab %.200s, this is chaoslab %s: only the "
                            "build that wrote a journal reads it (run without --resume to start over)", j->path,
                            strncmp(line, "version ", 8) == 0 ? line + 8 : line, journal_version());
    } else {
        char id[256], mem[64];
        snprintf(want, sizeof want, "identity %s\n", hex);
        snprintf(mem, sizeof mem, "members %d\n", sc->sweep_n);
        if (header_line(j->f, id, sizeof id) != 0 || header_line(j->f, line, sizeof line) != 0) {
            why = "is damaged: its header is cut short (run without --resume to start over)";
        } else if (strcmp(id, want) != 0 || strcmp(line, mem) != 0) {
            return cl_error_set(e, CL_ERR_USAGE, "%s: --resume: this journal belongs to another scene, configuration "
                                "or sweep (run without --resume to start over)", target);
        }
    }
    if (why) {
        return cl_error_set(e, CL_ERR_USAGE, "journal %s %s", j->path, why);
    }
    long head = ftell(j->f);
    j->good = head;
    unsigned char *b;
    size_t n;
    while (j->have < sc->sweep_n && next_record(j->f, &b, &n) == 0) {
        free(b);
        j->have++;
        j->good = ftell(j->f);
    }
    if (fflush(j->f) != 0 || ftruncate(fileno(j->f), j->good) != 0 || fseek(j->f, head, SEEK_SET) != 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: cannot read: %s", j->path, strerror(errno));
    }
    return CL_OK;
}

/* A new, empty journal: what was at its name (a regular file or a link) removed, then created
 * exclusively, never through a link. */
static enum cl_status create_new(struct cl_journal *j, const struct cl_scene *sc, const char *hex,
                                 const char *target, struct cl_error *e)
{
    struct stat st;
    if (lstat(j->path, &st) == 0) {
        if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
            return cl_error_set(e, CL_ERR_IO, "journal %s: exists and is not a regular file; chaoslab replaces only "
                                "regular files", j->path);
        }
        if (unlink(j->path) != 0) {
            return cl_error_set(e, CL_ERR_IO, "%s: cannot replace the sweep's journal %s: %s", target, j->path,
                                strerror(errno));
        }
    }
    int fd = open(j->path, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0 || !(j->f = fdopen(fd, "w+b"))) {
        int err = errno;
        if (fd >= 0) {
            close(fd);
        }
        return cl_error_set(e, CL_ERR_IO, "%s: cannot write the sweep's journal %s: %s", target, j->path,
                            strerror(err));
    }
    if (fprintf(j->f, JOURNAL_MAGIC "version %s\nidentity %s\nmembers %d\n", journal_version(), hex,
                sc->sweep_n) < 0 || fflush(j->f) != 0) {
        int err = errno;
        fclose(j->f);
        j->f = NULL;
        unlink(j->path);
        return cl_error_set(e, CL_ERR_IO, "%s: cannot write the sweep's journal %s: %s", target, j->path,
                            strerror(err));
    }
    j->good = ftell(j->f);
    return CL_OK;
}

enum cl_status cl_journal_open(const struct cl_scene *sc, const char *target, int resume, struct cl_journal **out,
                               int *have, struct cl_error *e)
{
    char hex[2 * SHA256_DIGEST_SIZE + 1];
    struct cl_journal *j = calloc(1, sizeof *j);
    *out = NULL;
    *have = 0;
    if (!j) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    identity(sc, hex);
    cl_journal_path(target, j->path, sizeof j->path);
    enum cl_status st = CL_OK;
    int fd = resume ? open(j->path, O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC) : -1;
    if (fd >= 0) {
        st = open_existing(j, sc, hex, fd, target, e);
    } else if (resume && errno != ENOENT) {
        st = cl_error_set(e, CL_ERR_USAGE, "journal %s: %s", j->path,
                          errno == ELOOP ? "a symbolic link; chaoslab reads only a regular file as a journal"
                                         : strerror(errno));
    } else {
        st = create_new(j, sc, hex, target, e);
    }
    if (st != CL_OK) {
        if (j->f) {
            fclose(j->f);
        }
        free(j);
        return st;
    }
    *have = j->have;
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
    if (st == CL_ERR_IO) { /* its checksum passed: made or edited by hand */
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "journal %.500s: record %d is not a member chaoslab wrote (%.400s); run without "
                 "--resume to start over", j->path,
                 j->read - 1, e->msg);
        st = cl_error_set(e, CL_ERR_USAGE, "%s", msg);
    }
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
