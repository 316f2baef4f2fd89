/* hdf5_read.c - the HDF5 readers: a result file's attributes by getters (strings, numbers, a
 * dataset's columns), and the printers behind `dump` and `info` built on them. `plot`, `animate`
 * and the re-created scene of a drawing (frames.c) read the same getters.
 *
 * A string array is read as one line, its elements separated by one space and a space inside an
 * element written as U+00B7 '·' ("N m s/rad" -> "N·m·s/rad") and an empty one as "-", so that
 * splitting the line at blanks gives the elements back (scripts/lib.gp). Fixed-length and scalar
 * strings are read too (files of earlier versions). */
#include "output/hdf5.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static hid_t open_read(const char *path, struct cl_error *e)
{
    cl_h5_quiet();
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

/* The integers of an open integer attribute, 1 .. max of them, into v (*n). Returns 0, or -1. */
static int attr_longs(hid_t a, long *v, int max, int *n)
{
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    int ok = t >= 0 && H5Tget_class(t) == H5T_INTEGER && np >= 1 && np <= max && H5Aread(a, H5T_NATIVE_LONG, v) >= 0;
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (t >= 0) {
        H5Tclose(t);
    }
    *n = ok ? (int)np : 0;
    return ok ? 0 : -1;
}

/* The first number of an open attribute read as a double (HDF5 converts integers; 0 when it
 * cannot be read, as `info` has always shown it). */
static double attr_first_double(hid_t a)
{
    hid_t sp = H5Aget_space(a);
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    double v = 0, *all = np > 1 ? calloc((size_t)np, sizeof *all) : NULL;
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (np > 1 && all && H5Aread(a, H5T_NATIVE_DOUBLE, all) >= 0) {
        v = all[0];
    } else if (np <= 1) {
        H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    }
    free(all);
    return v;
}

/* Integers as one line (malloc'ed), space-separated. */
static char *longs_line(const long *v, int n)
{
    char *line = malloc((size_t)n * 24 + 1);
    size_t k = 0;
    for (int i = 0; line && i < n; i++) {
        k += (size_t)sprintf(line + k, "%s%ld", i ? " " : "", v[i]);
    }
    if (line) {
        line[k] = '\0';
    }
    return line;
}

/* Open attribute attr of file ("NAME" a root attribute, "/DATASET/NAME" one of a dataset; obj and
 * *name receive the two parts), or -1 with e filled (CL_ERR_USAGE: no such dataset or attribute). */
static hid_t attr_open(hid_t file, const char *path, const char *attr, char *obj, size_t len, const char **name,
                       struct cl_error *e)
{
    const char *slash = strrchr(attr, '/');
    snprintf(obj, len, "/");
    *name = attr;
    if (slash && slash != attr) {
        snprintf(obj, len, "%.*s", (int)(slash - attr), attr);
        *name = slash + 1;
    } else if (slash == attr) {
        *name = attr + 1;
    }
    if (H5Lexists(file, obj, H5P_DEFAULT) <= 0 && strcmp(obj, "/") != 0) {
        cl_error_set(e, CL_ERR_USAGE, "%s: no dataset %s (see `chaoslab info %s`)", path, obj, path);
        return -1;
    }
    if (H5Aexists_by_name(file, obj, *name, H5P_DEFAULT) <= 0) {
        cl_error_set(e, CL_ERR_USAGE, "%s: no attribute '%s' on %s (see `chaoslab info %s`)", path, *name, obj, path);
        return -1;
    }
    hid_t a = H5Aopen_by_name(file, obj, *name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0) {
        cl_error_set(e, CL_ERR_IO, "%s: reading attribute '%s' of %s failed", path, *name, obj);
    }
    return a;
}

/* What a getter reads of an open attribute (struct get.kind). */
enum get_kind { GET_TEXT, GET_STRING, GET_DOUBLE, GET_LONGS };

struct get {
    enum get_kind kind;
    char **text;  /* GET_TEXT, GET_STRING: the value as one line (malloc'ed) */
    double *x;    /* GET_DOUBLE */
    long *v;      /* GET_LONGS: max of them, *n read */
    int max, *n;
};

/* A getter of an open attribute a (named name of obj in messages): CL_OK, or e filled. */
static enum cl_status get_open(hid_t a, const char *path, const char *obj, const char *name, const struct get *g,
                               struct cl_error *e)
{
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    H5T_class_t cls = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    enum cl_status st = CL_OK;
    long v[64];
    int n = 0;
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (t >= 0) {
        H5Tclose(t);
    }
    switch (g->kind) {
    case GET_STRING:
    case GET_TEXT:
        if (cls == H5T_STRING) {
            if (!(*g->text = attr_line(a))) {
                st = cl_error_set(e, CL_ERR_IO, "%s: reading attribute '%s' of %s failed", path, name, obj);
            }
        } else if (g->kind == GET_STRING) {
            st = cl_error_set(e, CL_ERR_IO, "%s: attribute '%s' of %s is not a string", path, name, obj);
        } else if (cls == H5T_INTEGER) {
            if (attr_longs(a, v, 64, &n) != 0) {
                st = cl_error_set(e, CL_ERR_IO, "%s: attribute '%s' of %s is not a short integer list", path, name, obj);
            } else if (!(*g->text = longs_line(v, n))) {
                st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
            }
        } else {
            char num[32];
            snprintf(num, sizeof num, "%.17g", attr_first_double(a));
            if (!(*g->text = strdup(num))) {
                st = cl_error_set(e, CL_ERR_NOMEM, "out of memory");
            }
        }
        break;
    case GET_DOUBLE:
        if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || np != 1 || H5Aread(a, H5T_NATIVE_DOUBLE, g->x) < 0) {
            st = cl_error_set(e, CL_ERR_IO, "%s: attribute '%s' of %s is not a number", path, name, obj);
        }
        break;
    case GET_LONGS:
        if (attr_longs(a, g->v, g->max, g->n) != 0) {
            char what[64];
            snprintf(what, sizeof what, g->max == 1 ? "an integer" : "a list of at most %d integers", g->max);
            st = cl_error_set(e, CL_ERR_IO, "%s: attribute '%s' of %s is not %s", path, name, obj, what);
        }
        break;
    }
    return st;
}

/* Open path, find attr, run the getter g; CL_OK, or e filled. */
static enum cl_status get(const char *path, const char *attr, const struct get *g, struct cl_error *e)
{
    hid_t file = open_read(path, e);
    if (file < 0) {
        return CL_ERR_IO;
    }
    char obj[256];
    const char *name;
    hid_t a = attr_open(file, path, attr, obj, sizeof obj, &name, e);
    enum cl_status st = a < 0 ? e->code : get_open(a, path, obj, name, g, e);
    if (a >= 0) {
        H5Aclose(a);
    }
    H5Fclose(file);
    return st;
}

enum cl_status cl_h5_attr_get_text(const char *path, const char *attr, char **text, struct cl_error *e)
{
    struct get g = {.kind = GET_TEXT, .text = text};
    *text = NULL;
    return get(path, attr, &g, e);
}

enum cl_status cl_h5_attr_get_string(const char *path, const char *attr, char **value, struct cl_error *e)
{
    struct get g = {.kind = GET_STRING, .text = value};
    *value = NULL;
    return get(path, attr, &g, e);
}

enum cl_status cl_h5_attr_get_double(const char *path, const char *attr, double *value, struct cl_error *e)
{
    struct get g = {.kind = GET_DOUBLE, .x = value};
    return get(path, attr, &g, e);
}

enum cl_status cl_h5_attr_get_longs(const char *path, const char *attr, long *values, int max, int *n,
                                    struct cl_error *e)
{
    struct get g = {.kind = GET_LONGS, .v = values, .max = max, .n = n};
    *n = 0;
    return get(path, attr, &g, e);
}

enum cl_status cl_h5_attr_get_long(const char *path, const char *attr, long *value, struct cl_error *e)
{
    int n;
    return cl_h5_attr_get_longs(path, attr, value, 1, &n, e);
}

enum cl_status cl_h5_columns(const char *path, const char *dataset, char **value, struct cl_error *e)
{
    hid_t file = open_read(path, e);
    *value = NULL;
    if (file < 0) {
        return CL_ERR_IO;
    }
    enum cl_status st = CL_OK;
    if (read_attr_string(file, dataset, "columns", value) != 0) {
        st = cl_error_set(e, CL_ERR_USAGE, "%s: %s has no columns attribute", path, dataset);
    }
    H5Fclose(file);
    return st;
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

/* The root's index of units and descriptions (attribute_names, attribute_units,
 * attribute_descriptions: provenance.c), as read; NULL arrays in a file without it. */
struct root_index {
    char **names, **units, **docs;
    int nn, nu, nd;
};

struct walk {
    FILE *out;
    char *list;
    size_t len, n;
    const struct root_index *ix; /* root attributes: their units (NULL: a dataset's attributes) */
    int descriptions;            /* 1: info --long, each root attribute's description too */
};

static int index_name(const char *name)
{
    return strcmp(name, "attribute_names") == 0 || strcmp(name, "attribute_units") == 0 ||
           strcmp(name, "attribute_descriptions") == 0;
}

/* The unit and description of root attribute name from the file's index ("" when it has none). */
static void index_lookup(const struct root_index *ix, const char *name, const char **unit, const char **doc)
{
    *unit = *doc = "";
    for (int i = 0; ix && i < ix->nn; i++) {
        if (strcmp(ix->names[i], name) == 0) {
            *unit = i < ix->nu ? ix->units[i] : "";
            *doc = i < ix->nd ? ix->docs[i] : "";
            return;
        }
    }
}

static void index_read(hid_t file, struct root_index *ix)
{
    const char *names[3] = {"attribute_names", "attribute_units", "attribute_descriptions"};
    char ***v[3] = {&ix->names, &ix->units, &ix->docs};
    int *n[3] = {&ix->nn, &ix->nu, &ix->nd};
    for (int i = 0; i < 3; i++) {
        int scalar = 0;
        hid_t a = H5Aexists_by_name(file, "/", names[i], H5P_DEFAULT) > 0 ? H5Aopen(file, names[i], H5P_DEFAULT) : -1;
        if (a < 0 || attr_read_strings(a, v[i], n[i], &scalar) != 0) {
            *v[i] = NULL;
            *n[i] = 0;
        }
        if (a >= 0) {
            H5Aclose(a);
        }
    }
}

static void index_free(struct root_index *ix)
{
    free_strings(ix->names, (size_t)ix->nn);
    free_strings(ix->units, (size_t)ix->nu);
    free_strings(ix->docs, (size_t)ix->nd);
}

/* One attribute of info's listing: a string (several lines indented below a '|'), up to 64
 * integers, a number, or how many values it holds; a root attribute's unit after its value
 * (none for "-") and with --long its description after a '#'. The index itself is not listed. */
static herr_t print_attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *ud)
{
    struct walk *w = ud;
    (void)info;
    if (w->ix && index_name(name)) {
        return 0;
    }
    const char *unit, *doc;
    index_lookup(w->ix, name, &unit, &doc);
    char tail[1200] = "";
    snprintf(tail, sizeof tail, "%s%s%s%s", *unit && strcmp(unit, "-") ? " " : "", strcmp(unit, "-") ? unit : "",
             w->descriptions && *doc ? "  # " : "", w->descriptions ? doc : "");
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    H5T_class_t cls = H5Tget_class(t);
    long v[64];
    int nv = 0;
    fprintf(w->out, "    %-24s ", name);
    if (cls == H5T_STRING) {
        char *s = attr_line(a);
        if (s) {
            if (strchr(s, '\n')) {
                fprintf(w->out, "|%s\n", tail);
                for (char *l = strtok(s, "\n"); l; l = strtok(NULL, "\n")) {
                    fprintf(w->out, "        %s\n", l);
                }
            } else {
                fprintf(w->out, "%s%s\n", s, tail);
            }
        }
        free(s);
    } else if (cls == H5T_INTEGER && n >= 1 && n <= 64) {
        char *s = attr_longs(a, v, 64, &nv) == 0 ? longs_line(v, nv) : NULL;
        if (s) {
            fprintf(w->out, "%s%s\n", s, tail);
        }
        free(s);
    } else if (cls == H5T_FLOAT && n == 1) {
        fprintf(w->out, "%.17g%s\n", attr_first_double(a), tail);
    } else {
        fprintf(w->out, "(%lld values)%s\n", (long long)n, tail);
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
    struct walk w = {NULL, buf, len, 0, NULL, 0};
    H5Literate(file, H5_INDEX_NAME, H5_ITER_INC, NULL, list_cb, &w);
    H5Fclose(file);
    return CL_OK;
}

enum cl_status cl_h5_info(const char *path, FILE *out, int descriptions, struct cl_error *e)
{
    char list[4096];
    if (cl_h5_list(path, list, sizeof list, e) != CL_OK) {
        return CL_ERR_IO;
    }
    hid_t file = open_read(path, e);
    if (file < 0) {
        return CL_ERR_IO;
    }
    struct walk w = {out, NULL, 0, 0, NULL, 0};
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
    struct root_index ix = {NULL, NULL, NULL, 0, 0, 0};
    index_read(file, &ix);
    w.ix = &ix;
    w.descriptions = descriptions;
    fprintf(out, "  attributes:\n");
    H5Aiterate_by_name(file, "/", H5_INDEX_NAME, H5_ITER_INC, NULL, print_attr_cb, &w, H5P_DEFAULT);
    index_free(&ix);
    H5Fclose(file);
    return CL_OK;
}

/* ---- printers ---- */

enum cl_status cl_h5_print_attr(const char *path, const char *attr, FILE *out, struct cl_error *e)
{
    char *text = NULL;
    enum cl_status st = cl_h5_attr_get_text(path, attr, &text, e);
    if (st == CL_OK) {
        fprintf(out, "%s\n", text);
    }
    free(text);
    return st;
}

enum cl_status cl_h5_print_columns(const char *path, const char *dataset, FILE *out,
                                   struct cl_error *e)
{
    char *cols = NULL;
    enum cl_status st = cl_h5_columns(path, dataset, &cols, e);
    if (st == CL_OK) {
        fprintf(out, "%s\n", cols);
    }
    free(cols);
    return st;
}
