/* runscene.h - test helpers: write a scene text into a directory, load and run it, and read a
 * dataset back through the same dump code the command line uses. */
#ifndef CL_RUNSCENE_H
#define CL_RUNSCENE_H

#include "chaoslab.h"
#include "run.h"
#include "check.h"

#include <stdio.h>
#include <stdlib.h>

/* Write text to DIR/NAME.ini, load it with the --set overrides, run it into DIR/NAME_THREADS.h5
 * (path in h5). Returns 0, or -1 with the message printed (the scene is freed then). */
__attribute__((unused)) static int scene_run(const char *dir, const char *name, const char *text,
                                             const char *const *sets, int nsets, struct cl_scene *sc,
                                             struct cl_run_result *r, int threads, char *h5, size_t h5len)
{
    char path[512];
    struct cl_error e = {CL_OK, ""};
    snprintf(path, sizeof path, "%s/%s.ini", dir, name);
    snprintf(h5, h5len, "%s/%s_%d.h5", dir, name, threads);
    FILE *f = fopen(path, "w");
    if (!f) {
        printf("cannot write %s\n", path);
        return -1;
    }
    fputs(text, f);
    fclose(f);
    if (cl_scene_load(sc, path, sets, nsets, &e) != CL_OK) {
        printf("scene %s: %s\n", name, e.msg);
        return -1;
    }
    struct cl_run_opts o = {.out_path = h5, .repeats = 1, .threads = threads};
    if (cl_run_scene(sc, &o, r, &e) != CL_OK) {
        printf("run %s: %s\n", name, e.msg);
        cl_scene_free(sc);
        return -1;
    }
    return 0;
}

/* A dataset as raw doubles (the binary dump), malloc'ed; *len in bytes. A dataset that cannot be
 * read is a failed check (an empty buffer would otherwise pass every "for each row" check). */
__attribute__((unused)) static char *dataset_bytes(const char *h5, const char *ds, size_t *len)
{
    char *buf = NULL;
    struct cl_error e = {CL_OK, ""};
    FILE *m = open_memstream(&buf, len);
    if (!m) {
        check_true(0, "open_memstream for %s", ds);
        *len = 0;
        return NULL;
    }
    if (cl_h5_dump(h5, ds, 1, m, &e) != CL_OK) {
        check_true(0, "dump %s %s: %s", h5, ds, e.msg);
    }
    fclose(m);
    return buf;
}

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

/* Run a scene text in a child process; its peak RSS [KiB], and the section rows, steps and
 * energy error it reported through a pipe. */
struct child_result {
    long section_rows, steps;
    double max_energy_error;
    int ok;
};

__attribute__((unused)) static long child_peak_rss(const char *dir, const char *name, const char *text,
                                                    struct child_result *out)
{
    int fd[2];
    if (pipe(fd) != 0) {
        return -1;
    }
    pid_t pid = fork();
    if (pid == 0) {
        struct cl_scene sc;
        struct cl_run_result r;
        char h5[600];
        struct child_result c = {0, 0, 0, 0};
        if (scene_run(dir, name, text, NULL, 0, &sc, &r, 1, h5, sizeof h5) == 0) {
            c = (struct child_result){(long)cl_report_value(&r.report, "section_rows"), r.stats.steps, r.max_rel_energy_error, 1};
        }
        if (write(fd[1], &c, sizeof c) != (ssize_t)sizeof c) {
            _exit(2);
        }
        _exit(0);
    }
    int status = 0;
    struct rusage ru = {0};
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        read(fd[0], out, sizeof *out) != (ssize_t)sizeof *out) {
        out->ok = 0; /* no child, or it crashed: not a result */
    }
    close(fd[0]);
    close(fd[1]);
    return ru.ru_maxrss;
}

#endif
