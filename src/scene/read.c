/* read.c - a scene's text to entries: reading the file (regular file or pipe, with the checks inih
 * cannot do), inih's pass over it that collects every (key, value, line) with duplicate and syntax
 * checks, continuation lines, and the --set overrides, which replace a file's value. Comments start
 * with '#' or ';' at the start of a line or after whitespace. */
#include "scene/scene_int.h"

#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <poll.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *stream_reader(char *str, int num, void *stream)
{
    struct reader *r = stream;
    if (!*r->pos) {
        return NULL;
    }
    const char *nl = strchr(r->pos, '\n');
    size_t len = nl ? (size_t)(nl - r->pos) + 1 : strlen(r->pos);
    if (len >= (size_t)num) {
        len = (size_t)num - 1; /* cannot happen: lines were length-checked before */
    }
    memcpy(str, r->pos, len);
    str[len] = '\0';
    r->indented = str[0] == ' ' || str[0] == '\t';
    r->pos += len;
    r->line++;
    return str;
}

static int add_entry(struct reader *r, const char *key, const char *value, int line)
{
    char wb[640];
    if (strlen(key) >= sizeof r->ent[0].key || strlen(value) >= MAX_VALUE) {
        snprintf(r->msg, sizeof r->msg, "%s: %.60s: key or value too long (expected at most %d characters)",
                 cl_util_where(r->sc->path, line, wb, sizeof wb), key, MAX_VALUE - 1);
        return 0;
    }
    for (int i = 0; i < r->n; i++) {
        if (strcmp(r->ent[i].key, key) == 0) {
            if (line == 0) { /* --set replaces the file's value */
                snprintf(r->ent[i].value, MAX_VALUE, "%s", value);
                r->ent[i].line = 0;
                return 1;
            }
            snprintf(r->msg, sizeof r->msg, "%s: %s: duplicate key (first given on line %d)",
                     cl_util_where(r->sc->path, line, wb, sizeof wb), key, r->ent[i].line);
            return 0;
        }
    }
    if (r->n >= MAX_ENTRIES) {
        snprintf(r->msg, sizeof r->msg, "%s: %s: too many keys (expected at most %d)",
                 cl_util_where(r->sc->path, line, wb, sizeof wb), key, MAX_ENTRIES);
        return 0;
    }
    struct cl_scene_entry *en = &r->ent[r->n++];
    snprintf(en->key, sizeof en->key, "%s", key);
    snprintf(en->value, sizeof en->value, "%s", value);
    cl_util_trim(en->value);
    en->line = line;
    en->used = 0;
    return 1;
}

static int collect_handler(void *user, const char *section, const char *name, const char *value)
{
    struct reader *r = user;
    char key[160];
    if (r->msg[0]) {
        return 0; /* keep only the first error */
    }
    if (section[0]) {
        snprintf(key, sizeof key, "%s.%s", section, name);
    } else {
        snprintf(key, sizeof key, "%s", name);
    }
    if (r->indented && r->n > 0 && strcmp(r->ent[r->n - 1].key, key) == 0) {
        /* an indented line continues the value above it (long expressions) */
        struct cl_scene_entry *en = &r->ent[r->n - 1];
        size_t have = strlen(en->value), cut = 0;
        while (value[cut] && !((value[cut] == '#' || value[cut] == ';') && (cut == 0 || value[cut - 1] == ' ' ||
                                                                            value[cut - 1] == '\t'))) {
            cut++; /* inih leaves the inline comment of a continuation line */
        }
        if (have + 1 + cut >= MAX_VALUE) {
            char wb[640];
            snprintf(r->msg, sizeof r->msg, "%s: %s: value too long (expected at most %d characters)",
                     cl_util_where(r->sc->path, r->line, wb, sizeof wb), key, MAX_VALUE - 1);
            r->err_line = r->line;
            return 0;
        }
        snprintf(en->value + have, MAX_VALUE - have, " %.*s", (int)cut, value);
        cl_util_trim(en->value);
        return 1;
    }
    if (!add_entry(r, key, value, r->line)) {
        r->err_line = r->line;
        return 0;
    }
    return 1;
}

int cl_read_find(const struct cl_scene_entry *ent, int n, const char *key)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(ent[i].key, key) == 0) {
            return i;
        }
    }
    return -1;
}

#define SCENE_READ_WAIT 10 /* s, how long a pipe may stay silent */

/* Read the file into sc->text with the checks inih cannot do: a directory, binary data,
 * overlong lines (inih r55 would cut them silently). A pipe (`chaoslab run <(cat S)`, a FIFO) is
 * read as it comes; opened without blocking and polled, so a FIFO nobody writes cannot hang the
 * command: it is given up after SCENE_READ_WAIT s of silence. Devices and sockets are refused. */
enum cl_status cl_read_text(struct cl_scene *sc, const char *path, struct cl_error *e)
{
    int flags = O_RDONLY | O_NOCTTY | O_CLOEXEC;
    flags |= O_NONBLOCK; /* a FIFO without a writer: open returns at once, and poll waits */
    int fd = open(path, flags);
    struct stat stt;
    if (fd < 0 || fstat(fd, &stt) != 0) {
        int err = errno;
        if (fd >= 0) {
            close(fd);
        }
        if (err == EISDIR) {
            return cl_error_set(e, CL_ERR_SCENE, "%s: is a directory (expected a scene file)", path);
        }
        return cl_error_set(e, CL_ERR_SCENE, "%s: cannot read the scene: %s", path, strerror(err));
    }
    if (S_ISDIR(stt.st_mode)) {
        close(fd);
        return cl_error_set(e, CL_ERR_SCENE, "%s: is a directory (expected a scene file)", path);
    }
    if (!S_ISREG(stt.st_mode) && !S_ISFIFO(stt.st_mode)) {
        close(fd);
        return cl_error_set(e, CL_ERR_SCENE, "%s: is a %s, not a regular file or a pipe (expected a scene file)", path,
                            S_ISCHR(stt.st_mode) ? "character device" : S_ISBLK(stt.st_mode) ? "block device"
                            : S_ISSOCK(stt.st_mode) ? "socket" : "special file");
    }
    size_t cap = 1 << 20, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        close(fd);
        return cl_error_set(e, CL_ERR_NOMEM, "%s: out of memory", path);
    }
    int err = 0, silent = 0;
    while (n <= cap) {
        struct pollfd pf = {fd, POLLIN, 0};
        int pr = poll(&pf, 1, SCENE_READ_WAIT * 1000);
        if (pr == 0) {
            silent = 1;
            break;
        }
        if (pr < 0 && errno != EINTR) {
            err = errno;
            break;
        }
        ssize_t k = pr < 0 ? -1 : read(fd, buf + n, cap + 1 - n);
        if (k > 0) {
            n += (size_t)k;
        } else if (k == 0) {
            break; /* the end, or the writer closed the pipe */
        } else if (pr >= 0 && errno != EAGAIN && errno != EINTR) {
            err = errno;
            break;
        }
    }
    close(fd);
    if (silent) {
        free(buf);
        return cl_error_set(e, CL_ERR_SCENE, "%s: nothing %sto read from the %s after %d s (expected a scene file; "
                            "a FIFO needs a writer)", path, n ? "more " : "", S_ISFIFO(stt.st_mode) ? "pipe" : "file",
                            SCENE_READ_WAIT);
    }
    if (err) {
        free(buf);
        return cl_error_set(e, CL_ERR_SCENE, "%s: cannot read the scene: %s", path, strerror(err));
    }
    if (n > cap) {
        free(buf);
        return cl_error_set(e, CL_ERR_SCENE, "%s: scene larger than 1 MiB (expected a small text file)", path);
    }
    buf[n] = '\0';
    enum cl_status st = cl_read_check_text(path, buf, n, e);
    if (st != CL_OK) {
        free(buf);
        return st;
    }
    sc->text = buf;
    return CL_OK;
}

/* What inih cannot check itself: binary data, overlong lines (inih r55 cuts them silently). */
enum cl_status cl_read_check_text(const char *path, const char *buf, size_t n, struct cl_error *e)
{
    int line = 1;
    size_t col = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)buf[i];
        if (c == '\n') {
            line++;
            col = 0;
            continue;
        }
        if (c == 0 || (c < 32 && c != '\t' && c != '\r')) {
            return cl_error_set(e, CL_ERR_SCENE,
                                "%s:%d: binary data (control character 0x%02x) (expected a text scene file)",
                                path, line, c);
        }
        if (++col > 196) {
            return cl_error_set(e, CL_ERR_SCENE,
                                "%s:%d: line longer than 196 characters (expected shorter lines)", path, line);
        }
    }
    return CL_OK;
}

/* Pass 1: every (key, value, line) of the file, then the --set overrides, into r. */
enum cl_status cl_read_entries(struct reader *r, const char *path, const char *const *sets, int nsets,
                               struct cl_error *e)
{
    ini_inline_comment_prefixes = ";#";
    ini_allow_multiline = true; /* an indented line continues the value above it */
    r->pos = r->sc->text;
    int rc = ini_parse_stream(stream_reader, r, collect_handler, r);
    if (r->msg[0]) {
        return cl_error_set(e, CL_ERR_SCENE, "%s", r->msg);
    }
    if (rc > 0) {
        return cl_error_set(e, CL_ERR_SCENE,
                            "%s:%d: syntax error (expected 'key = value', '[group]' or a comment)", path, rc);
    }
    if (rc < 0) {
        return cl_error_set(e, CL_ERR_SCENE, "%s: cannot parse the scene (inih error %d)", path, rc);
    }
    for (int i = 0; i < nsets; i++) {
        const char *eq = strchr(sets[i], '=');
        char key[160];
        if (!eq || eq == sets[i] || (size_t)(eq - sets[i]) >= sizeof key) {
            return cl_error_set(e, CL_ERR_USAGE, "--set %s: expected GROUP.KEY=VALUE", sets[i]);
        }
        memcpy(key, sets[i], (size_t)(eq - sets[i]));
        key[eq - sets[i]] = '\0';
        cl_util_trim(key);
        if (!add_entry(r, key, eq + 1, 0)) {
            return cl_error_set(e, CL_ERR_USAGE, "%s", r->msg);
        }
    }
    return CL_OK;
}
