/* output.h - the output file: a temporary file beside the target, renamed into place on success (file.c),
 * and the provenance it carries (provenance.c). */
#ifndef CL_OUTPUT_H
#define CL_OUTPUT_H

#include "output/hdf5.h"

/* ===== The output file (file.c, provenance.c) ===== */

/* One output file being written: under a temporary name beside the target, renamed into place
 * on success; a run that stopped part-way is kept as TARGET.incomplete.h5 (complete = 0). */
struct cl_output {
    char target[CL_PATH_MAX];      /* the file asked for */
    char tmp[CL_PATH_MAX + 32];    /* the temporary file while writing */
    struct cl_h5 *h;               /* open while writing, else NULL */
    char *tmp_name;                /* caller's buffer told the temporary name ("" after), or NULL */
    size_t tmp_name_len;
    char energy_unit[64];          /* the system's energy unit, for the root attributes' units
                                      (set by cl_provenance_write; default "": J) */
};

/* Check the target (a name, not there or a regular file, its directory writable) and create the
 * temporary file TARGET.tmp.PID.RANDOM exclusively; on failure nothing is left behind. */
enum cl_status cl_output_open(struct cl_output *o, const char *target, char *tmp_name, size_t tmp_name_len,
                              struct cl_error *e);
/* Close and create the temporary file anew (repeated timing runs). */
enum cl_status cl_output_restart(struct cl_output *o, struct cl_error *e);
/* The provenance every chaoslab file carries (scene, configuration, versions, time, system;
 * provenance.c). */
enum cl_status cl_provenance_write(struct cl_output *o, const struct cl_scene *sc, struct cl_error *e);
/* A run's file: cl_provenance_write, then the method, tolerances, wall times, counters, threads,
 * the processes (ps: their number and its attribute) and the sweep's keys (provenance.c). */
enum cl_status cl_provenance_write_run(struct cl_output *o, const struct cl_scene *sc, const struct cl_run_result *r,
                                       const struct cl_sweep_processes *ps, struct cl_error *e);
/* The unit and description of every root attribute, from the one table of provenance.c, written
 * as three string arrays of equal length at the root: attribute_names (every root attribute, these
 * three included, in name order), attribute_units ("-": none) and attribute_descriptions. A name
 * the table lacks gets "" for both (tests/test_root_attrs.py fails on it). Called last, by
 * cl_output_commit and cl_output_keep. */
enum cl_status cl_provenance_describe(struct cl_output *o, struct cl_error *e);
/* Mark the file complete (attribute complete = 1), close it and move it into place. */
enum cl_status cl_output_commit(struct cl_output *o, struct cl_error *e);
/* Keep a run that stopped part-way (message in e): attributes complete = 0, error = e->msg and
 * t_reached, then TARGET.incomplete.h5; e->msg gains "; WHAT in FILE (marked incomplete)", what
 * ending in its verb ("what was computed up to t = 3 is").
 * Returns CL_OK when kept (the caller then returns its failure), else discards nothing itself. */
enum cl_status cl_output_keep(struct cl_output *o, double t_reached, const char *what, struct cl_error *e);
/* TARGET without .h5, plus suffix (".incomplete.h5", ".resume"): the files kept beside a target. */
void cl_output_sibling(const char *target, const char *suffix, char *buf, size_t len);
/* The temporary files TARGET.tmp.PID[.RANDOM] beside target of runs that were killed (SIGKILL):
 * our own regular files whose process is gone are removed, those of a running process left; one
 * line each to note (may be NULL). */
void cl_output_clean_stale(const char *target, void (*note)(const char *line, void *user), void *user);
/* Close and remove the temporary file; e->msg names the target instead of the temporary file. */
void cl_output_discard(struct cl_output *o, struct cl_error *e);

#endif /* CL_OUTPUT_H */
