/* outputs_helper edit IN OUT | create PATH - for tests/test_outputs.sh.
 *
 * edit: the journal record IN (one packed member, as cl_member_pack writes it)
 * with the first table that has more than one column reshaped to one column (n x ncol rows
 * become n*ncol x 1: the same bytes, a header that no longer matches the plan), packed to OUT;
 * on stderr "header H bytes", what the record holds beside the rows.
 *
 * create: cl_h5_create(PATH), which must refuse whatever is at PATH already (a symbolic link
 * among them: never followed); prints "created" or "refused (errno EEXIST): MESSAGE".
 * For tests/test_outputs.sh, which finds the record and recomputes its checksum: the layout of
 * the packed form comes from the code, never from offsets written in the test. */
#include "run.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int create(const char *path)
{
    struct cl_error e = {CL_OK, ""};
    errno = 0;
    struct cl_h5 *h = cl_h5_create(path, &e);
    if (h) {
        cl_h5_close(h, NULL);
        printf("created\n");
        return 0;
    }
    printf("refused (errno %s): %s\n", errno == EEXIST ? "EEXIST" : strerror(errno), e.msg);
    return 1;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "create") == 0) {
        return create(argv[2]);
    }
    if (argc != 4 || strcmp(argv[1], "edit") != 0) {
        fprintf(stderr, "usage: outputs_helper edit IN OUT | create PATH\n");
        return 2;
    }
    argv++;
    FILE *f = fopen(argv[1], "rb");
    static unsigned char buf[1 << 24];
    size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
    if (f) {
        fclose(f);
    }
    struct cl_member *mb = calloc(1, sizeof *mb);
    struct cl_error e = {CL_OK, ""};
    if (!mb || cl_member_unpack(buf, n, mb, &e) != CL_OK) {
        fprintf(stderr, "outputs_helper: %s: %s\n", argv[1], e.msg);
        free(mb);
        return 1;
    }
    size_t rows = 0;
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            rows += (size_t)(mb->rows[a][j].n * mb->rows[a][j].ncol) * sizeof(double);
        }
    }
    fprintf(stderr, "header %zu bytes\n", n - rows); /* the packed member beside its rows */
    for (int a = 0; a < CL_ANALYSES_MAX; a++) {
        for (int j = 0; j < CL_TABLES_MAX; j++) {
            struct cl_rows *r = &mb->rows[a][j];
            if (r->n > 0 && r->ncol > 1) {
                printf("table %d.%d: %ld x %d -> %ld x 1\n", a, j, r->n, r->ncol, r->n * r->ncol);
                r->n *= r->ncol;
                r->ncol = 1;
                size_t len = cl_member_packed_size(mb);
                unsigned char *out = malloc(len);
                cl_member_pack(mb, out);
                FILE *g = fopen(argv[2], "wb");
                int ok = g && fwrite(out, 1, len, g) == len;
                if (g) {
                    fclose(g);
                }
                free(out);
                cl_member_free(mb);
                free(mb);
                return ok ? 0 : 1;
            }
        }
    }
    fprintf(stderr, "outputs_helper: no table with rows of more than one column\n");
    cl_member_free(mb);
    free(mb);
    return 1;
}
