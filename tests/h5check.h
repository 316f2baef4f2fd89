/* h5check.h - test helpers: what a chaoslab file must be for other programs (h5py, any HDF5
 * reader). Every string attribute is a variable-length UTF-8 string, a scalar or a 1-D array (h5py
 * reads str, not bytes); every number a scalar (h5py reads a number, not a 1-element array); every
 * dataset has "columns" and "units" as 1-D string arrays with one element per column. The readers
 * here accept only that form, so a test that reads through them fails on any other. */
#ifndef CL_H5CHECK_H
#define CL_H5CHECK_H

#include "check.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>

/* 1 when the open attribute a is a string of the written form: variable length, UTF-8, scalar
 * (rank 0) or 1-D (rank 1); *n = its element count (1 for a scalar). */
__attribute__((unused)) static int h5check_is_vlstr(hid_t a, int rank, hssize_t *n)
{
    hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
    int ok = t >= 0 && sp >= 0 && H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0 &&
             H5Tget_cset(t) == H5T_CSET_UTF8 &&
             (rank == 0 ? H5Sget_simple_extent_type(sp) == H5S_SCALAR
                        : H5Sget_simple_extent_type(sp) == H5S_SIMPLE && H5Sget_simple_extent_ndims(sp) == rank);
    if (n) {
        *n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    }
    if (sp >= 0) {
        H5Sclose(sp);
    }
    if (t >= 0) {
        H5Tclose(t);
    }
    return ok;
}

/* The strings of attribute name of obj when it has the written form with rank 0 (scalar) or 1:
 * *n of them into *out (malloc'ed array of malloc'ed strings; h5check_free). Returns 1, else 0. */
__attribute__((unused)) static int h5check_read(hid_t fh, const char *obj, const char *name, int rank,
                                                char ***out, int *n)
{
    *out = NULL;
    *n = 0;
    if (H5Aexists_by_name(fh, obj, name, H5P_DEFAULT) <= 0) {
        return 0;
    }
    hid_t a = H5Aopen_by_name(fh, obj, name, H5P_DEFAULT, H5P_DEFAULT), mt = H5Tcopy(H5T_C_S1), sp = H5Aget_space(a);
    hssize_t np = 0;
    int ok = a >= 0 && h5check_is_vlstr(a, rank, &np) && np >= 0 && H5Tset_size(mt, H5T_VARIABLE) >= 0 &&
             H5Tset_cset(mt, H5T_CSET_UTF8) >= 0;
    char **raw = ok ? calloc((size_t)np + 1, sizeof *raw) : NULL, **v = ok ? calloc((size_t)np + 1, sizeof *v) : NULL;
    if (ok && raw && v && H5Aread(a, mt, raw) >= 0) {
        for (hssize_t i = 0; i < np; i++) {
            v[i] = strdup(raw[i] ? raw[i] : "");
        }
        H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, raw);
        *out = v;
        *n = (int)np;
        v = NULL;
    } else {
        ok = 0;
    }
    free(raw);
    free(v);
    H5Sclose(sp);
    H5Tclose(mt);
    if (a >= 0) {
        H5Aclose(a);
    }
    return ok;
}

__attribute__((unused)) static void h5check_free(char **v, int n)
{
    for (int i = 0; v && i < n; i++) {
        free(v[i]);
    }
    free(v);
}

/* A scalar string attribute into buf (truncated to len). Returns 1 when it has the written form. */
__attribute__((unused)) static int h5check_string(hid_t fh, const char *obj, const char *name, char *buf, size_t len)
{
    char **v;
    int n;
    buf[0] = '\0';
    if (!h5check_read(fh, obj, name, 0, &v, &n)) {
        return 0;
    }
    snprintf(buf, len, "%s", v[0]);
    h5check_free(v, n);
    return 1;
}

struct h5check_walk {
    char bad[1024]; /* attributes not of the written form */
};

__attribute__((unused)) static herr_t h5check_attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *ud)
{
    struct h5check_walk *w = ud;
    (void)info;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a), sp = H5Aget_space(a);
    H5T_class_t cls = H5Tget_class(t);
    int ok = cls == H5T_STRING ? h5check_is_vlstr(a, 0, NULL) || h5check_is_vlstr(a, 1, NULL)
                               : ((cls == H5T_INTEGER || cls == H5T_FLOAT) && H5Sget_simple_extent_type(sp) == H5S_SCALAR) ||
                                     (cls == H5T_INTEGER && H5Sget_simple_extent_ndims(sp) == 1); /* sweep_shape */
    if (!ok) {
        size_t k = strlen(w->bad);
        snprintf(w->bad + k, sizeof w->bad - k, " %s", name);
    }
    H5Sclose(sp);
    H5Tclose(t);
    H5Aclose(a);
    return 0;
}

__attribute__((unused)) static herr_t h5check_ds_cb(hid_t g, const char *name, const H5L_info_t *info, void *ud)
{
    (void)info;
    H5O_info_t oi;
    if (H5Oget_info_by_name2(g, name, &oi, H5O_INFO_BASIC, H5P_DEFAULT) >= 0 && oi.type == H5O_TYPE_DATASET) {
        char **v = ud;
        size_t k = strlen(*v);
        snprintf(*v + k, 2048 - k, "%s%s", k ? "\n" : "", name);
    }
    return 0;
}

/* Check the file at path (what names it in the messages): every attribute of the root and of
 * every dataset is of the written form, and each dataset's columns and units have one element per
 * column. Returns the number of datasets checked. */
__attribute__((unused)) static int h5check_file(const char *path, const char *what)
{
    hid_t fh = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (!check_true(fh >= 0, "%s: %s opens", what, path)) {
        return 0;
    }
    struct h5check_walk w = {""};
    H5Aiterate2(fh, H5_INDEX_NAME, H5_ITER_INC, NULL, h5check_attr_cb, &w);
    check_true(w.bad[0] == '\0', "%s: root attributes are UTF-8 variable-length strings, scalar numbers or integer lists%s%s", what,
               w.bad[0] ? "; not:" : "", w.bad);
    static char list[2048];
    char *lp = list;
    list[0] = '\0';
    H5Literate(fh, H5_INDEX_NAME, H5_ITER_INC, NULL, h5check_ds_cb, &lp);
    int nds = 0;
    for (char *name = strtok(list, "\n"); name; name = strtok(NULL, "\n"), nds++) {
        hid_t ds = H5Dopen2(fh, name, H5P_DEFAULT), sp = H5Dget_space(ds);
        hsize_t dims[2] = {0, 1};
        int rank = H5Sget_simple_extent_dims(sp, dims, NULL);
        long ncol = rank == 2 ? (long)dims[1] : 1;
        w.bad[0] = '\0';
        H5Aiterate2(ds, H5_INDEX_NAME, H5_ITER_INC, NULL, h5check_attr_cb, &w);
        check_true(w.bad[0] == '\0', "%s: attributes of %s are UTF-8 variable-length strings, scalar numbers or integer lists%s%s", what,
                   name, w.bad[0] ? "; not:" : "", w.bad);
        char **cols = NULL, **units = NULL, desc[256];
        int nc = 0, nu = 0, empty = 0;
        int okc = h5check_read(ds, ".", "columns", 1, &cols, &nc), oku = h5check_read(ds, ".", "units", 1, &units, &nu);
        for (int i = 0; i < nc; i++) {
            empty += cols[i][0] == '\0';
        }
        for (int i = 0; i < nu; i++) {
            empty += units[i][0] == '\0';
        }
        check_true(okc && oku && nc == ncol && nu == ncol && empty == 0,
                   "%s: %s has %ld columns, %d names and %d units (1-D string arrays: %s, %s; %d empty)", what, name,
                   ncol, nc, nu, okc ? "yes" : "no", oku ? "yes" : "no", empty);
        check_true(h5check_string(ds, ".", "description", desc, sizeof desc) && desc[0],
                   "%s: %s has a description (a scalar string)", what, name);
        h5check_free(cols, nc);
        h5check_free(units, nu);
        H5Sclose(sp);
        H5Dclose(ds);
    }
    H5Fclose(fh);
    return nds;
}

#endif
