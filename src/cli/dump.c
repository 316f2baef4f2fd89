/* dump.c - `chaoslab dump`: a dataset of a result file as columns, or raw doubles. */
#include "cli/cli.h"

#include <stddef.h>
#include <stdio.h>

static void describe_dump(FILE *f)
{
    fprintf(f, "Prints DATASET (e.g. /trajectory) as whitespace-separated columns, first line\n"
           "'# name name ...', every value with 17 significant digits (exact round trip).\n"
           "--binary writes raw little-endian doubles, row by row, without a header; gnuplot reads\n"
           "them with binary format='%%Ndouble' (N = number of columns, see `chaoslab info`).\n");
}

/* What the options of dump set. */
struct dump_args {
    int binary; /* 1: --binary (default 0: text) */
};

static const struct cl_cli_option dump_options[] = {
    {"--binary", NULL, "raw little-endian doubles, row by row, without a header", 0, .take = cl_cli_take_flag,
     .at = offsetof(struct dump_args, binary), .also = "-b"},
    {.flag = NULL},
};

const struct cl_cli_command cl_cli_command_dump = {
    .name = "dump", .operands = "OUT.h5 DATASET", .brief = "print a dataset as columns (gnuplot reads it)",
    .run = cl_cli_dump, .describe = describe_dump, .options = dump_options,
};

int cl_cli_dump(int argc, char **argv)
{
    struct dump_args a = {0};
    const char *opd[2];
    int nopd, rc = cl_cli_parse(&cl_cli_command_dump, argc, argv, &a, opd, 2, &nopd, "too many arguments");
    struct cl_error e = {CL_OK, ""};
    if (rc >= 0) {
        return rc;
    }
    if (nopd < 2) {
        return cl_cli_usage("dump", "expected OUT.h5 DATASET");
    }
    const char *file = opd[0], *ds = opd[1];
    if (cl_cli_check_result(file, &e) != CL_OK || cl_h5_dump(file, ds, a.binary, stdout, &e) != CL_OK) {
        return cl_cli_fail(&e);
    }
    return 0;
}
