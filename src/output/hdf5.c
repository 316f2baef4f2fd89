/* hdf5.c - the HDF5 writer: extendible 2-D datasets written in blocks (memory does not grow
 * with run length), string and number attributes (the readers behind `dump`, `info`, `plot` and
 * `animate`: hdf5_read.c). Every string attribute is a variable-length UTF-8 string (h5py reads
 * str, not bytes), every number a scalar. Every dataset carries "description" and the 1-D string
 * arrays "columns" and "units", one element per column. Files use the 1.8 format or later so
 * attributes may exceed 64 KiB (docs/sections.md, "Memory"). */
#include "output/hdf5.h"

#include <hdf5.h>
#include <errno.h>
#include <fcntl.h>
#include <hdf5_hl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct cl_h5 {
    hid_t file;
    char path[CL_PATH_MAX];
};

struct cl_h5_table {
    struct cl_h5 *h;     /* not owned */
    hid_t ds;
    char name[128];
    int ncol;
    size_t block;        /* rows per block */
    size_t nbuf;         /* rows buffered */
    double *buf;         /* block x ncol, owned */
    hsize_t rows;        /* rows written to the file */
    int *wrap;           /* ncol flags, owned: 1 wraps the column to (-pi, pi] as it is appended (NULL: none) */
    long *changed;       /* ncol counts, owned with wrap: values the wrap changed (attribute wrapped_values) */
};

void cl_h5_quiet(void)
{
    static int done = 0;
    if (!done) {
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
        done = 1;
    }
}

struct cl_h5 *cl_h5_create(const char *path, struct cl_error *e)
{
    cl_h5_quiet();
    struct cl_h5 *h = calloc(1, sizeof *h);
    if (!h) {
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return NULL;
    }
    snprintf(h->path, sizeof h->path, "%s", path);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    h->file = H5Fcreate(path, H5F_ACC_EXCL, H5P_DEFAULT, fapl); /* O_CREAT|O_EXCL: never through a link */
    H5Pclose(fapl);
    if (h->file < 0) {
        /* Why: HDF5 keeps errno to itself, so ask the file system the same question. */
        struct stat st;
        int err = 0;
        if (lstat(path, &st) == 0) {
            err = EEXIST;
        } else {
            int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
            err = fd < 0 ? errno : 0;
            if (fd >= 0) {
                close(fd);
                unlink(path);
            }
        }
        if (err) {
            cl_error_set(e, CL_ERR_IO, "%s: cannot create the HDF5 file: %s", path, strerror(err));
        } else {
            cl_error_set(e, CL_ERR_IO, "%s: cannot create the HDF5 file", path);
        }
        free(h);
        errno = err;
        return NULL;
    }
    return h;
}

/* ": REASON" for a failed write or close whose cause HDF5 does not pass on, when errno names one
 * of the file system's (disk full, quota, I/O error, too large), else "". */
static const char *io_reason(int err)
{
    static char buf[128];
    if (err == ENOSPC || err == EDQUOT || err == EIO || err == EFBIG) {
        snprintf(buf, sizeof buf, ": %s", strerror(err));
        return buf;
    }
    return "";
}

enum cl_status cl_h5_close(struct cl_h5 *h, struct cl_error *e)
{
    if (!h) {
        return CL_OK;
    }
    enum cl_status st = CL_OK;
    errno = 0;
    if (H5Fclose(h->file) < 0) {
        st = cl_error_set(e, CL_ERR_IO, "%s: closing the HDF5 file failed%s", h->path, io_reason(errno));
    }
    free(h);
    return st;
}

/* The type of every string written: variable-length, UTF-8. */
static hid_t vlstr_type(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t >= 0 && (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
        H5Tclose(t);
        t = -1;
    }
    return t;
}

/* Attribute name of obj, replacing one of the same name: values of type in the dataspace sp
 * (scalar, or 1-D). Closes sp. Returns H5Awrite's status, < 0 when anything failed (ok = 0: the
 * caller refuses the values; nothing is written). */
static herr_t attr_write(struct cl_h5 *h, const char *obj, const char *name, hid_t type, hid_t sp,
                         const void *values, int ok)
{
    hid_t o = H5Oopen(h->file, obj, H5P_DEFAULT), a = -1;
    herr_t rc = -1;
    if (ok && o >= 0 && type >= 0 && sp >= 0 && (H5Aexists(o, name) <= 0 || H5Adelete(o, name) >= 0) &&
        (a = H5Acreate2(o, name, type, sp, H5P_DEFAULT, H5P_DEFAULT)) >= 0) {
        rc = H5Awrite(a, type, values);
    }
    if (a >= 0) {
        H5Aclose(a);
    }
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (o >= 0) {
        H5Oclose(o);
    }
    return rc;
}

/* Strings as one attribute, replacing one of the same name: n < 0 a scalar (values[0]), else a
 * 1-D array of n. */
static enum cl_status attr_strings(struct cl_h5 *h, const char *obj, const char *name, int n,
                                   const char *const *values, struct cl_error *e)
{
    hsize_t dim = n < 0 ? 1 : (hsize_t)n;
    hid_t t = vlstr_type();
    int ok = 1;
    for (int i = 0; i < (n < 0 ? 1 : n); i++) {
        ok &= values[i] != NULL;
    }
    herr_t rc = attr_write(h, obj, name, t, n < 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, NULL), values, ok);
    if (t >= 0) {
        H5Tclose(t);
    }
    if (rc < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: writing attribute %s%s%s failed", h->path, obj,
                            strcmp(obj, "/") ? "/" : "", name);
    }
    return CL_OK;
}

enum cl_status cl_h5_attr_string(struct cl_h5 *h, const char *obj, const char *name,
                                 const char *value, struct cl_error *e)
{
    const char *v = value ? value : "";
    return attr_strings(h, obj, name, -1, &v, e);
}

enum cl_status cl_h5_attr_strings(struct cl_h5 *h, const char *obj, const char *name, int n,
                                  const char *const *values, struct cl_error *e)
{
    return attr_strings(h, obj, name, n < 0 ? 0 : n, values, e);
}

/* A number as a true scalar attribute (dataspace H5S_SCALAR: h5py reads a number, not a
 * 1-element array), replacing one of the same name. */
static enum cl_status attr_scalar(struct cl_h5 *h, const char *obj, const char *name, hid_t type,
                                  const void *value, struct cl_error *e)
{
    if (attr_write(h, obj, name, type, H5Screate(H5S_SCALAR), value, 1) < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: writing attribute %s failed", h->path, name);
    }
    return CL_OK;
}

enum cl_status cl_h5_attr_double(struct cl_h5 *h, const char *obj, const char *name,
                                 double value, struct cl_error *e)
{
    return attr_scalar(h, obj, name, H5T_NATIVE_DOUBLE, &value, e);
}

enum cl_status cl_h5_attr_long(struct cl_h5 *h, const char *obj, const char *name, long value,
                               struct cl_error *e)
{
    return attr_scalar(h, obj, name, H5T_NATIVE_LONG, &value, e);
}

enum cl_status cl_h5_attr_longs(struct cl_h5 *h, const char *obj, const char *name, int n, const long *values,
                                struct cl_error *e)
{
    hsize_t dim = (hsize_t)(n < 1 ? 1 : n);
    if (attr_write(h, obj, name, H5T_NATIVE_LONG, H5Screate_simple(1, &dim, NULL), values, n >= 1) < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: writing attribute %s failed", h->path, name);
    }
    return CL_OK;
}

struct attr_each {
    int (*fn)(const char *name, void *user);
    void *user;
};

static herr_t attr_each_cb(hid_t loc, const char *name, const H5A_info_t *info, void *ud)
{
    struct attr_each *w = ud;
    (void)loc;
    (void)info;
    return w->fn(name, w->user) ? -1 : 0;
}

enum cl_status cl_h5_attr_each(struct cl_h5 *h, const char *obj, int (*fn)(const char *name, void *user), void *user,
                               struct cl_error *e)
{
    struct attr_each w = {fn, user};
    if (H5Aiterate_by_name(h->file, obj, H5_INDEX_NAME, H5_ITER_INC, NULL, attr_each_cb, &w, H5P_DEFAULT) < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: listing the attributes of %s failed", h->path, obj);
    }
    return CL_OK;
}

struct cl_h5_table *cl_h5_table_create(struct cl_h5 *h, const char *name, int ncol,
                                       const char *const *cols, const char *const *units,
                                       const char *doc, size_t block_rows, struct cl_error *e)
{
    struct cl_h5_table *t = calloc(1, sizeof *t);
    if (!t || !(t->buf = malloc(block_rows * (size_t)ncol * sizeof *t->buf))) {
        free(t);
        cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        return NULL;
    }
    t->h = h;
    t->ncol = ncol;
    t->block = block_rows;
    snprintf(t->name, sizeof t->name, "%s", name);
    hsize_t dims[2] = {0, (hsize_t)ncol}, maxd[2] = {H5S_UNLIMITED, (hsize_t)ncol};
    hsize_t chunk[2] = {block_rows, (hsize_t)ncol};
    hid_t sp = H5Screate_simple(2, dims, maxd), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    t->ds = H5Dcreate2(h->file, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Sclose(sp);
    H5Pclose(dcpl);
    if (t->ds < 0) {
        cl_error_set(e, CL_ERR_IO, "%s: creating dataset %s failed", h->path, name);
        free(t->buf);
        free(t);
        return NULL;
    }
    if (attr_strings(h, name, "columns", ncol, cols, e) != CL_OK ||
        attr_strings(h, name, "units", ncol, units, e) != CL_OK ||
        cl_h5_attr_string(h, name, "description", doc, e) != CL_OK) {
        goto fail;
    }
    return t;
fail:
    H5Dclose(t->ds);
    free(t->buf);
    free(t);
    return NULL;
}

enum cl_status cl_h5_table_flush(struct cl_h5_table *t, struct cl_error *e)
{
    if (t->nbuf == 0) {
        return CL_OK;
    }
    hsize_t newd[2] = {t->rows + t->nbuf, (hsize_t)t->ncol};
    hsize_t start[2] = {t->rows, 0}, count[2] = {t->nbuf, (hsize_t)t->ncol};
    errno = 0;
    if (H5Dset_extent(t->ds, newd) < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: extending %s failed%s", t->h->path, t->name, io_reason(errno));
    }
    hid_t fs = H5Dget_space(t->ds), ms = H5Screate_simple(2, count, NULL);
    errno = 0;
    herr_t rc = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
    if (rc >= 0) {
        rc = H5Dwrite(t->ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, t->buf);
    }
    int err = errno;
    H5Sclose(fs);
    H5Sclose(ms);
    if (rc < 0) {
        const char *why = io_reason(err);
        return cl_error_set(e, CL_ERR_IO, "%s: writing %s failed%s", t->h->path, t->name, *why ? why : " (disk full?)");
    }
    t->rows += t->nbuf;
    t->nbuf = 0;
    return CL_OK;
}

enum cl_status cl_h5_table_wrap(struct cl_h5_table *t, const int *wrap, struct cl_error *e)
{
    if (!(t->wrap = malloc((size_t)t->ncol * sizeof *t->wrap)) || !(t->changed = calloc((size_t)t->ncol, sizeof *t->changed))) {
        return cl_error_set(e, CL_ERR_NOMEM, "out of memory");
    }
    memcpy(t->wrap, wrap, (size_t)t->ncol * sizeof *wrap);
    return CL_OK;
}

enum cl_status cl_h5_table_append(struct cl_h5_table *t, const double *row, struct cl_error *e)
{
    double *dst = t->buf + t->nbuf * (size_t)t->ncol;
    memcpy(dst, row, (size_t)t->ncol * sizeof *row);
    for (int c = 0; t->wrap && c < t->ncol; c++) {
        double w = t->wrap[c] ? cl_system_wrap_angle(dst[c]) : dst[c];
        t->changed[c] += w != dst[c];
        dst[c] = w;
    }
    if (++t->nbuf == t->block) {
        return cl_h5_table_flush(t, e);
    }
    return CL_OK;
}

long cl_h5_table_rows(const struct cl_h5_table *t)
{
    return (long)(t->rows + t->nbuf);
}

enum cl_status cl_h5_table_close(struct cl_h5_table *t, struct cl_error *e)
{
    if (!t) {
        return CL_OK;
    }
    enum cl_status st = cl_h5_table_flush(t, e);
    long changed[CL_MAX_DIM * 2 + 16];
    int n = 0;
    for (int c = 0; t->wrap && c < t->ncol && n < (int)(sizeof changed / sizeof *changed); c++) {
        if (t->wrap[c]) {
            changed[n++] = t->changed[c];
        }
    }
    if (st == CL_OK && n > 0) { /* one count per column of wrapped_columns, in its order */
        st = cl_h5_attr_longs(t->h, t->name, "wrapped_values", n, changed, e);
    }
    errno = 0;
    if (H5Dclose(t->ds) < 0 && st == CL_OK) {
        st = cl_error_set(e, CL_ERR_IO, "%s: closing %s failed%s", t->h->path, t->name, io_reason(errno));
    }
    free(t->buf);
    free(t->wrap);
    free(t->changed);
    free(t);
    return st;
}
