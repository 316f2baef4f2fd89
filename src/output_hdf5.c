/* output_hdf5.c - the HDF5 file: extendible 2-D datasets written in blocks (memory does not grow
 * with run length), string and number attributes, and the readers behind `dump` and `info`.
 * Every dataset carries the attributes "columns" and "units" (space-separated, one word per
 * column) and "description". Files use the 1.8 format or later so attributes may exceed 64 KiB
 * (docs/sections.md, "Memory"). */
#include "chaoslab.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdlib.h>
#include <string.h>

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
    h->file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (h->file < 0) {
        cl_error_set(e, CL_ERR_IO, "%s: cannot create the HDF5 file", path);
        free(h);
        return NULL;
    }
    return h;
}

enum cl_status cl_h5_close(struct cl_h5 *h, struct cl_error *e)
{
    if (!h) {
        return CL_OK;
    }
    enum cl_status st = CL_OK;
    if (H5Fclose(h->file) < 0) {
        st = cl_error_set(e, CL_ERR_IO, "%s: closing the HDF5 file failed", h->path);
    }
    free(h);
    return st;
}

enum cl_status cl_h5_attr_string(struct cl_h5 *h, const char *obj, const char *name,
                                 const char *value, struct cl_error *e)
{
    if (H5LTset_attribute_string(h->file, obj, name, value) < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: writing attribute %s%s%s failed", h->path, obj,
                            strcmp(obj, "/") ? "/" : "", name);
    }
    return CL_OK;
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

static void join_words(char *buf, size_t len, int n, const char *const *w)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < n && k < len; i++) {
        k += (size_t)snprintf(buf + k, len - k, "%s%s", i ? " " : "", w[i]);
    }
}

struct cl_h5_table *cl_h5_table_create(struct cl_h5 *h, const char *name, int ncol,
                                       const char *const *cols, const char *const *units,
                                       const char *doc, size_t block_rows, struct cl_error *e)
{
    struct cl_h5_table *t = calloc(1, sizeof *t);
    char words[2048];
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
    join_words(words, sizeof words, ncol, cols);
    if (cl_h5_attr_string(h, name, "columns", words, e) != CL_OK) {
        goto fail;
    }
    join_words(words, sizeof words, ncol, units);
    if (cl_h5_attr_string(h, name, "units", words, e) != CL_OK ||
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
    if (H5Dset_extent(t->ds, newd) < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: extending %s failed", t->h->path, t->name);
    }
    hid_t fs = H5Dget_space(t->ds), ms = H5Screate_simple(2, count, NULL);
    herr_t rc = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
    if (rc >= 0) {
        rc = H5Dwrite(t->ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, t->buf);
    }
    H5Sclose(fs);
    H5Sclose(ms);
    if (rc < 0) {
        return cl_error_set(e, CL_ERR_IO, "%s: writing %s failed (disk full?)", t->h->path, t->name);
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
    if (H5Dclose(t->ds) < 0 && st == CL_OK) {
        st = cl_error_set(e, CL_ERR_IO, "%s: closing %s failed", t->h->path, t->name);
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

static int read_attr_string(hid_t loc, const char *obj, const char *name, char **out)
{
    hsize_t dims = 0;
    H5T_class_t cls;
    size_t size = 0;
    if (H5Aexists_by_name(loc, obj, name, H5P_DEFAULT) <= 0) {
        return -1;
    }
    if (H5LTget_attribute_info(loc, obj, name, &dims, &cls, &size) < 0 || cls != H5T_STRING) {
        return -1;
    }
    *out = malloc(size + 1);
    if (!*out || H5LTget_attribute_string(loc, obj, name, *out) < 0) {
        free(*out);
        *out = NULL;
        return -1;
    }
    (*out)[size] = '\0';
    return 0;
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
        size_t sz = H5Tget_size(t);
        char *s = malloc(sz + 1);
        if (s && H5Aread(a, t, s) >= 0) {
            s[sz] = '\0';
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
    } else if (cls == H5T_INTEGER && n == 1) {
        long v = 0;
        H5Aread(a, H5T_NATIVE_LONG, &v);
        fprintf(w->out, "%ld\n", v);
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
        hsize_t dims[2] = {0, 0};
        int rank = H5Sget_simple_extent_dims(sp, dims, NULL);
        char *cols = NULL, *units = NULL, *doc = NULL;
        read_attr_string(file, name, "columns", &cols);
        read_attr_string(file, name, "units", &units);
        read_attr_string(file, name, "description", &doc);
        fprintf(out, "  %s  %llu x %llu  %s\n", name, (unsigned long long)dims[0],
                (unsigned long long)(rank > 1 ? dims[1] : 1), doc ? doc : "");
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
            size_t sz = H5Tget_size(t);
            char *s = malloc(sz + 1);
            if (s && H5Aread(a, t, s) >= 0) {
                s[sz] = '\0';
                fprintf(out, "%s\n", s);
            }
            free(s);
        } else if (cls == H5T_INTEGER) {
            long v = 0;
            H5Aread(a, H5T_NATIVE_LONG, &v);
            fprintf(out, "%ld\n", v);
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
