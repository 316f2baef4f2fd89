/* hdf5.h - the HDF5 writer: files, attributes and extendible tables written in blocks (hdf5.c); the
 * readers the library alone uses, typed attribute getters (hdf5_read.c; the commands' readers, dump,
 * info and the text of an attribute, are in chaoslab.h). */
#ifndef CL_OUTPUT_HDF5_H
#define CL_OUTPUT_HDF5_H

#include "chaoslab.h"

/* ===== HDF5 output (hdf5.c) ===== */

/* Silence HDF5's own error printing (once): every call is checked and reported by chaoslab. */
void cl_h5_quiet(void);

struct cl_h5;                      /* an open output file */
struct cl_h5_table;                /* an extendible 2-D dataset written in blocks */

/* Create a new file at path, which must not exist yet (O_CREAT|O_EXCL: never through a symbolic
 * link); on failure errno is EEXIST when something is at path already. */
struct cl_h5 *cl_h5_create(const char *path, struct cl_error *e);
enum cl_status cl_h5_close(struct cl_h5 *h, struct cl_error *e);
/* Attributes of obj ("/" or a dataset), replacing one of the same name. Strings are
 * variable-length UTF-8 (h5py reads str): one as a scalar, n as a 1-D array; numbers are scalars
 * (cl_h5_attr_longs: a 1-D integer array). */
enum cl_status cl_h5_attr_string(struct cl_h5 *h, const char *obj, const char *name,
                                 const char *value, struct cl_error *e);
enum cl_status cl_h5_attr_strings(struct cl_h5 *h, const char *obj, const char *name, int n,
                                  const char *const *values, struct cl_error *e);
enum cl_status cl_h5_attr_double(struct cl_h5 *h, const char *obj, const char *name,
                                 double value, struct cl_error *e);
enum cl_status cl_h5_attr_long(struct cl_h5 *h, const char *obj, const char *name, long value,
                               struct cl_error *e);
/* n >= 1 integers as a 1-D array attribute (printed space-separated by `chaoslab info`). */
enum cl_status cl_h5_attr_longs(struct cl_h5 *h, const char *obj, const char *name, int n, const long *values,
                                struct cl_error *e);
/* fn(name, user) for each attribute of obj in name order; fn returns 0 to go on, else the walk
 * stops with CL_ERR_IO in e. */
enum cl_status cl_h5_attr_each(struct cl_h5 *h, const char *obj, int (*fn)(const char *name, void *user), void *user,
                               struct cl_error *e);
/* Create dataset name with ncol columns (names and units are stored as the string-array
 * attributes "columns" and "units", ncol elements each; doc as "description"). Rows are buffered
 * and written in blocks of block_rows. */
struct cl_h5_table *cl_h5_table_create(struct cl_h5 *h, const char *name, int ncol,
                                       const char *const *cols, const char *const *units,
                                       const char *doc, size_t block_rows, struct cl_error *e);
/* Wrap the columns c with wrap[c] = 1 (ncol flags, copied) to (-pi, pi] in every row appended from now on
 * (cl_system_wrap_angle: angles, output.wrap_angles); the caller's rows are not changed. Closing the table
 * writes the attribute wrapped_values: for each wrapped column in order, how many values the wrap changed. */
enum cl_status cl_h5_table_wrap(struct cl_h5_table *t, const int *wrap, struct cl_error *e);
enum cl_status cl_h5_table_append(struct cl_h5_table *t, const double *row, struct cl_error *e);
enum cl_status cl_h5_table_flush(struct cl_h5_table *t, struct cl_error *e);
enum cl_status cl_h5_table_close(struct cl_h5_table *t, struct cl_error *e); /* flushes */
long cl_h5_table_rows(const struct cl_h5_table *t);

/* ===== Readers (hdf5_read.c) ===== */

/* Print a dataset's "columns" attribute (space-separated names) and a newline. */
enum cl_status cl_h5_print_columns(const char *path, const char *dataset, FILE *out,
                                   struct cl_error *e);
/* Getters of one attribute of a result file by type (cl_h5_attr_get_text, chaoslab.h, gives any as
 * text): attr is "NAME", a root attribute, or "/DATASET/NAME" one of a dataset's. They return CL_OK, or
 * fill e: CL_ERR_USAGE when there is no such dataset or attribute, CL_ERR_IO when the file cannot
 * be read or the attribute is not of the type asked. A *value string is malloc'ed (free it).
 * _string: a string attribute as one line (a string array's elements separated by a space, a space
 * inside one written as U+00B7, an empty one as "-"); _double: a number (an integer converted);
 * _longs: 1 .. max integers into values (*n of them); _long: one integer. */
enum cl_status cl_h5_attr_get_string(const char *path, const char *attr, char **value, struct cl_error *e);
enum cl_status cl_h5_attr_get_double(const char *path, const char *attr, double *value, struct cl_error *e);
enum cl_status cl_h5_attr_get_longs(const char *path, const char *attr, long *values, int max, int *n,
                                    struct cl_error *e);
enum cl_status cl_h5_attr_get_long(const char *path, const char *attr, long *value, struct cl_error *e);

#endif /* CL_OUTPUT_HDF5_H */
