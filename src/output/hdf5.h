/* hdf5.h - the HDF5 writer: files, attributes and extendible tables written in blocks (hdf5.c);
 * the readers are declared in chaoslab.h (hdf5_read.c). */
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

#endif /* CL_OUTPUT_HDF5_H */
