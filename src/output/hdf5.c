/* output_hdf5.c - the HDF5 file: extendible 2-D datasets written in blocks (memory does not grow
 * with run length), string and number attributes, and the readers behind `dump` and `info`.
 * Every string attribute is a variable-length UTF-8 string (h5py reads str, not bytes), every
 * number a scalar. Every dataset carries "description" and the 1-D string arrays "columns" and
 * "units", one element per column. Files use the 1.8 format or later so attributes may exceed
 * 64 KiB (docs/sections.md, "Memory").
 *
 * The readers print a string array on one line, its elements separated by one space and a space
 * inside an element printed as U+00B7 '·' ("N m s/rad" -> "N·m·s/rad") and an empty one as "-", so that splitting the
 * line at blanks gives the elements back (scripts/gnuplot/lib.gp). They read fixed-length and scalar
 * strings too (files of earlier versions). */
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
};

static void h5_quiet(void)
{
    static int done = 0;
    if (!done) {
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
        done = 1;
    }
}

struct cl_h5 *cl_h5_create(const char *path, struct cl_error *e)
{
    h5_quiet();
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

/* Strings as one attribute, replacing one of the same name: n < 0 a scalar (values[0]), else a
 * 1-D array of n. */
static enum cl_status attr_strings(struct cl_h5 *h, const char *obj, const char *name, int n,
                                   const char *const *values, struct cl_error *e)
{
    hsize_t dim = n < 0 ? 1 : (hsize_t)n;
    hid_t o = H5Oopen(h->file, obj, H5P_DEFAULT), t = vlstr_type(), a = -1;
    hid_t sp = n < 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, NULL);
    herr_t rc = -1;
    int ok = 1;
    for (int i = 0; i < (n < 0 ? 1 : n); i++) {
        ok &= values[i] != NULL;
    }
    if (ok && o >= 0 && t >= 0 && sp >= 0 && (H5Aexists(o, name) <= 0 || H5Adelete(o, name) >= 0) &&
        (a = H5Acreate2(o, name, t, sp, H5P_DEFAULT, H5P_DEFAULT)) >= 0) {
        rc = H5Awrite(a, t, values);
    }
    if (a >= 0) {
        H5Aclose(a);
    }
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (t >= 0) {
        H5Tclose(t);
    }
    if (o >= 0) {
        H5Oclose(o);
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
    hid_t o = H5Oopen(h->file, obj, H5P_DEFAULT), sp = H5Screate(H5S_SCALAR), a = -1;
    herr_t rc = -1;
    if (o >= 0 && sp >= 0 && (H5Aexists(o, name) <= 0 || H5Adelete(o, name) >= 0) &&
        (a = H5Acreate2(o, name, type, sp, H5P_DEFAULT, H5P_DEFAULT)) >= 0) {
        rc = H5Awrite(a, type, value);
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
    if (rc < 0) {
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
    hid_t o = H5Oopen(h->file, obj, H5P_DEFAULT), sp = H5Screate_simple(1, &dim, NULL), a = -1;
    herr_t rc = -1;
    if (n >= 1 && o >= 0 && sp >= 0 && (H5Aexists(o, name) <= 0 || H5Adelete(o, name) >= 0) &&
        (a = H5Acreate2(o, name, H5T_NATIVE_LONG, sp, H5P_DEFAULT, H5P_DEFAULT)) >= 0) {
        rc = H5Awrite(a, H5T_NATIVE_LONG, values);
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
    if (rc < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: writing attribute %s failed", h->path, name);
    }
    return CL_OK;
}

/* An integer attribute of at most 64 values on one line, space-separated. Returns 0, or -1. */
static int print_longs(hid_t a, FILE *out)
{
    hid_t sp = H5Aget_space(a);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    long v[64];
    H5Sclose(sp);
    if (n < 1 || n > 64 || H5Aread(a, H5T_NATIVE_LONG, v) < 0) {
        return -1;
    }
    for (hssize_t i = 0; i < n; i++) {
        fprintf(out, "%s%ld", i ? " " : "", v[i]);
    }
    fputc('\n', out);
    return 0;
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

enum cl_status cl_h5_table_append(struct cl_h5_table *t, const double *row, struct cl_error *e)
{
    memcpy(t->buf + t->nbuf * (size_t)t->ncol, row, (size_t)t->ncol * sizeof *row);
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
    errno = 0;
    if (H5Dclose(t->ds) < 0 && st == CL_OK) {
        st = cl_error_set(e, CL_ERR_IO, "%s: closing %s failed%s", t->h->path, t->name, io_reason(errno));
    }
    free(t->buf);
    free(t);
    return st;
}

/* ---- readers ---- */

static hid_t open_read(const char *path, struct cl_error *e)
{
    h5_quiet();
    FILE *f = fopen(path, "rb");
    if (!f) {
        cl_error_set(e, CL_ERR_IO, "%s: cannot open: no such file or not readable", path);
        return -1;
    }
    fclose(f);
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) {
        cl_error_set(e, CL_ERR_IO, "%s: not an HDF5 file (or damaged)", path);
    }
    return file;
}

static void free_strings(char **v, size_t n)
{
    for (size_t i = 0; v && i < n; i++) {
        free(v[i]);
    }
    free(v);
}

/* The strings of an open string attribute, scalar or 1-D, variable or fixed length: *n of them
 * into *out (each malloc'ed; free with free_strings), *scalar = 1 for a scalar. Returns 0, or -1
 * when it is not a string attribute or cannot be read. */
static int attr_read_strings(hid_t a, char ***out, int *n, int *scalar)
{
    hid_t ft = H5Aget_type(a), sp = H5Aget_space(a), mt = -1;
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    char **v = NULL;
    int rc = -1;
    *out = NULL;
    *n = 0;
    *scalar = sp >= 0 && H5Sget_simple_extent_type(sp) == H5S_SCALAR;
    if (ft >= 0 && H5Tget_class(ft) == H5T_STRING && np >= 0 && H5Sget_simple_extent_ndims(sp) <= 1 &&
        (v = calloc((size_t)np + 1, sizeof *v)) != NULL) {
        if (H5Tis_variable_str(ft) > 0) {
            char **raw = calloc((size_t)np + 1, sizeof *raw);
            if (raw && (mt = H5Tcopy(H5T_C_S1)) >= 0 && H5Tset_size(mt, H5T_VARIABLE) >= 0 &&
                H5Tset_cset(mt, H5Tget_cset(ft)) >= 0 && H5Aread(a, mt, raw) >= 0) {
                rc = 0;
                for (hssize_t i = 0; i < np; i++) {
                    rc |= (v[i] = strdup(raw[i] ? raw[i] : "")) ? 0 : -1;
                }
                H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, raw);
            }
            free(raw);
        } else {
            size_t sz = H5Tget_size(ft);
            char *raw = malloc((size_t)np * sz + 1);
            if (raw && H5Aread(a, ft, raw) >= 0) {
                rc = 0;
                for (hssize_t i = 0; i < np; i++) {
                    rc |= (v[i] = strndup(raw + (size_t)i * sz, sz)) ? 0 : -1;
                }
            }
            free(raw);
        }
    }
    if (rc == 0) {
        *out = v;
        *n = (int)np;
    } else {
        free_strings(v, np > 0 ? (size_t)np : 0);
    }
    if (mt >= 0) {
        H5Tclose(mt);
    }
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (ft >= 0) {
        H5Tclose(ft);
    }
    return rc;
}

/* Strings as one line (malloc'ed): a scalar as it is; the elements of an array separated by one
 * space, each space inside an element written as U+00B7 (see the top of the file). */
static char *strings_line(char *const *v, int n, int scalar)
{
    static const char dot[] = "\xc2\xb7";
    size_t len = 1;
    for (int i = 0; i < n; i++) {
        len += 2 + strlen(v[i]) * (sizeof dot - 1);
    }
    char *line = malloc(len), *p = line;
    if (!line) {
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        if (i) {
            *p++ = ' ';
        }
        if (!scalar && !v[i][0]) {
            *p++ = '-'; /* an empty element (an unknown unit) stays one word */
        }
        for (const char *c = v[i]; *c; c++) {
            if (*c == ' ' && !scalar) {
                memcpy(p, dot, sizeof dot - 1);
                p += sizeof dot - 1;
            } else {
                *p++ = *c;
            }
        }
    }
    *p = '\0';
    return line;
}

/* A string attribute of an open attribute as one line (strings_line), or NULL. */
static char *attr_line(hid_t a)
{
    char **v = NULL, *line = NULL;
    int n = 0, scalar = 0;
    if (attr_read_strings(a, &v, &n, &scalar) == 0) {
        line = strings_line(v, n, scalar);
        free_strings(v, (size_t)n);
    }
    return line;
}

/* The string attribute name of obj as one line into *out (malloc'ed). Returns 0, or -1 when
 * there is none. */
static int read_attr_string(hid_t loc, const char *obj, const char *name, char **out)
{
    *out = NULL;
    if (H5Aexists_by_name(loc, obj, name, H5P_DEFAULT) <= 0) {
        return -1;
    }
    hid_t a = H5Aopen_by_name(loc, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0) {
        return -1;
    }
    *out = attr_line(a);
    H5Aclose(a);
    return *out ? 0 : -1;
}

enum cl_status cl_h5_dump(const char *path, const char *dataset, int binary, FILE *out,
                          struct cl_error *e)
{
    hid_t file = open_read(path, e);
    if (file < 0) {
        return CL_ERR_IO;
    }
    enum cl_status st = CL_OK;
    char *cols = NULL;
    double *buf = NULL;
    hid_t ds = -1, fs = -1;
    if (H5LTfind_dataset(file, dataset[0] == '/' ? dataset + 1 : dataset) <= 0 ||
        (ds = H5Dopen2(file, dataset, H5P_DEFAULT)) < 0) {
        char list[4096];
        cl_h5_list(path, list, sizeof list, e);
        for (char *c = list; *c; c++) {
            if (*c == '\n') {
                *c = ' ';
            }
        }
        st = cl_error_set(e, CL_ERR_USAGE, "%s: no dataset %s (the file has: %s)", path, dataset, list);
        goto done;
    }
    fs = H5Dget_space(ds);
    int rank = H5Sget_simple_extent_ndims(fs);
    hsize_t dims[2] = {0, 1};
    if (rank < 1 || rank > 2) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: %s is not a table (rank %d)", path, dataset, rank);
        goto done;
    }
    H5Sget_simple_extent_dims(fs, dims, NULL);
    if (rank == 1) {
        dims[1] = 1;
    }
    if (!binary) {
        if (read_attr_string(file, dataset, "columns", &cols) == 0) {
            fprintf(out, "# %s\n", cols);
        }
    }
    hsize_t block = 65536, ncol = dims[1];
    buf = malloc(block * ncol * sizeof *buf);
    if (!buf) {
        st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (hsize_t r0 = 0; r0 < dims[0]; r0 += block) {
        hsize_t n = dims[0] - r0 < block ? dims[0] - r0 : block;
        hsize_t start[2] = {r0, 0}, count[2] = {n, ncol};
        hid_t ms = H5Screate_simple(rank, count, NULL);
        H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
        herr_t rc = H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, buf);
        H5Sclose(ms);
        if (rc < 0) {
            st = cl_error_set(e, CL_ERR_IO, "%s: reading %s failed", path, dataset);
            goto done;
        }
        if (binary) {
            if (fwrite(buf, sizeof *buf, n * ncol, out) != n * ncol) {
                st = cl_error_set(e, CL_ERR_IO, "writing the dump failed");
                goto done;
            }
        } else {
            for (hsize_t i = 0; i < n; i++) {
                for (hsize_t j = 0; j < ncol; j++) {
                    fprintf(out, j ? " %.17g" : "%.17g", buf[i * ncol + j]);
                }
                fputc('\n', out);
            }
        }
    }
    if (fflush(out) != 0) {
        st = cl_error_set(e, CL_ERR_IO, "writing the dump failed");
    }
done:
    free(buf);
    free(cols);
    if (fs >= 0) {
        H5Sclose(fs);
    }
    if (ds >= 0) {
        H5Dclose(ds);
    }
    H5Fclose(file);
    return st;
}

struct walk {
    FILE *out;
    char *list;
    size_t len, n;
};

static herr_t print_attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *ud)
{
    struct walk *w = ud;
    (void)info;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    H5T_class_t cls = H5Tget_class(t);
    fprintf(w->out, "    %-24s ", name);
    if (cls == H5T_STRING) {
        char *s = attr_line(a);
        if (s) {
            if (strchr(s, '\n')) {
                fputs("|\n", w->out);
                for (char *l = strtok(s, "\n"); l; l = strtok(NULL, "\n")) {
                    fprintf(w->out, "        %s\n", l);
                }
            } else {
                fprintf(w->out, "%s\n", s);
            }
        }
        free(s);
    } else if (cls == H5T_INTEGER && n >= 1 && n <= 64) {
        print_longs(a, w->out);
    } else if (cls == H5T_FLOAT && n == 1) {
        double v = 0;
        H5Aread(a, H5T_NATIVE_DOUBLE, &v);
        fprintf(w->out, "%.17g\n", v);
    } else {
        fprintf(w->out, "(%lld values)\n", (long long)n);
    }
    H5Sclose(sp);
    H5Tclose(t);
    H5Aclose(a);
    return 0;
}

/* Dataset attributes other than the three every dataset has. */
static herr_t print_dsattr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *ud)
{
    if (strcmp(name, "columns") == 0 || strcmp(name, "units") == 0 || strcmp(name, "description") == 0) {
        return 0;
    }
    return print_attr_cb(loc, name, info, ud);
}

static herr_t list_cb(hid_t g, const char *name, const H5L_info_t *info, void *ud)
{
    struct walk *w = ud;
    H5O_info_t oi;
    (void)info;
    if (H5Oget_info_by_name2(g, name, &oi, H5O_INFO_BASIC, H5P_DEFAULT) >= 0 &&
        oi.type == H5O_TYPE_DATASET && w->n < w->len) {
        w->n += (size_t)snprintf(w->list + w->n, w->len - w->n, "%s/%s", w->n ? "\n" : "", name);
    }
    return 0;
}

enum cl_status cl_h5_list(const char *path, char *buf, size_t len, struct cl_error *e)
{
    hid_t file = open_read(path, e);
    buf[0] = '\0';
    if (file < 0) {
        return CL_ERR_IO;
    }
    struct walk w = {NULL, buf, len, 0};
    H5Literate(file, H5_INDEX_NAME, H5_ITER_INC, NULL, list_cb, &w);
    H5Fclose(file);
    return CL_OK;
}

enum cl_status cl_h5_info(const char *path, FILE *out, struct cl_error *e)
{
    char list[4096];
    if (cl_h5_list(path, list, sizeof list, e) != CL_OK) {
        return CL_ERR_IO;
    }
    hid_t file = open_read(path, e);
    if (file < 0) {
        return CL_ERR_IO;
    }
    struct walk w = {out, NULL, 0, 0};
    fprintf(out, "%s\n  datasets:\n", path);
    for (char *name = strtok(list, "\n"); name; name = strtok(NULL, "\n")) {
        hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
        if (ds < 0) {
            continue;
        }
        hid_t sp = H5Dget_space(ds);
        /* H5S_MAX_RANK dimensions: a received file may hold a dataset of any rank (the readers refuse it). */
        hsize_t dims[H5S_MAX_RANK] = {0};
        int rank = H5Sget_simple_extent_ndims(sp);
        if (rank >= 0 && rank <= H5S_MAX_RANK) {
            H5Sget_simple_extent_dims(sp, dims, NULL);
        }
        char *cols = NULL, *units = NULL, *doc = NULL;
        read_attr_string(file, name, "columns", &cols);
        read_attr_string(file, name, "units", &units);
        read_attr_string(file, name, "description", &doc);
        if (rank > 2) {
            fprintf(out, "  %s  rank %d (not a chaoslab table)  %s\n", name, rank, doc ? doc : "");
        } else {
            fprintf(out, "  %s  %llu x %llu  %s\n", name, (unsigned long long)dims[0],
                    (unsigned long long)(rank > 1 ? dims[1] : 1), doc ? doc : "");
        }
        fprintf(out, "    columns: %s\n    units:   %s\n", cols ? cols : "?", units ? units : "?");
        H5Aiterate_by_name(file, name, H5_INDEX_NAME, H5_ITER_INC, NULL, print_dsattr_cb, &w, H5P_DEFAULT);
        free(cols);
        free(units);
        free(doc);
        H5Sclose(sp);
        H5Dclose(ds);
    }
    fprintf(out, "  attributes:\n");
    H5Aiterate_by_name(file, "/", H5_INDEX_NAME, H5_ITER_INC, NULL, print_attr_cb, &w, H5P_DEFAULT);
    H5Fclose(file);
    return CL_OK;
}

enum cl_status cl_h5_print_attr(const char *path, const char *attr, FILE *out, struct cl_error *e)
{
    hid_t file = open_read(path, e);
    if (file < 0) {
        return CL_ERR_IO;
    }
    /* "name" is a root attribute, "/dataset/name" one of a dataset. */
    char obj[256] = "/";
    const char *name = attr, *slash = strrchr(attr, '/');
    if (slash && slash != attr) {
        snprintf(obj, sizeof obj, "%.*s", (int)(slash - attr), attr);
        name = slash + 1;
    } else if (slash == attr) {
        name = attr + 1;
    }
    enum cl_status st = CL_OK;
    if (H5Lexists(file, obj, H5P_DEFAULT) <= 0 && strcmp(obj, "/") != 0) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: no dataset %s (see `chaoslab info %s`)", path, obj, path);
    } else if (H5Aexists_by_name(file, obj, name, H5P_DEFAULT) <= 0) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: no attribute '%s' on %s (see `chaoslab info %s`)", path, name, obj, path);
    } else {
        hid_t a = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
        hid_t t = H5Aget_type(a);
        H5T_class_t cls = H5Tget_class(t);
        if (cls == H5T_STRING) {
            char *s = attr_line(a);
            if (s) {
                fprintf(out, "%s\n", s);
            } else {
                st = cl_error_set(e, CL_ERR_IO, "%s: reading attribute '%s' of %s failed", path, name, obj);
            }
            free(s);
        } else if (cls == H5T_INTEGER) {
            if (print_longs(a, out) != 0) {
                st = cl_error_set(e, CL_ERR_IO, "%s: attribute '%s' of %s is not a short integer list", path, name, obj);
            }
        } else {
            double v = 0;
            H5Aread(a, H5T_NATIVE_DOUBLE, &v);
            fprintf(out, "%.17g\n", v);
        }
        H5Tclose(t);
        H5Aclose(a);
    }
    H5Fclose(file);
    return st;
}

enum cl_status cl_h5_print_columns(const char *path, const char *dataset, FILE *out,
                                   struct cl_error *e)
{
    hid_t file = open_read(path, e);
    char *cols = NULL;
    if (file < 0) {
        return CL_ERR_IO;
    }
    enum cl_status st = CL_OK;
    if (read_attr_string(file, dataset, "columns", &cols) == 0) {
        fprintf(out, "%s\n", cols);
    } else {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: %s has no columns attribute", path, dataset);
    }
    free(cols);
    H5Fclose(file);
    return st;
}
