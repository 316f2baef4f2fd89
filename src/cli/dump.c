/* dump.c - `chaoslab dump`: a dataset of a result file as columns, or raw doubles. */
#include "cli/cli.h"

#include <stdio.h>
#include <string.h>

static void describe_dump(FILE *f)
{
    fprintf(f, "Prints DATASET (e.g. /trajectory) as whitespace-separated columns, first line\n"
           "'# name name ...', every value with 17 significant digits (exact round trip).\n"
           "--binary writes raw little-endian doubles, row by row, without a header; gnuplot reads\n"
           "them with binary format='%%Ndouble' (N = number of columns, see `chaoslab info`).\n");
}

static const struct cl_cli_option dump_options[] = {
    {"--binary", NULL, "raw little-endian doubles, row by row, without a header", 0},
    {NULL, NULL, NULL, 0},
};

const struct cl_cli_command cl_cli_command_dump = {
    .name = "dump", .operands = "OUT.h5 DATASET", .brief = "print a dataset as columns (gnuplot reads it)",
    .run = cl_cli_dump, .describe = describe_dump, .options = dump_options,
};

static void help_dump(void)
{
    cl_cli_help(&cl_cli_command_dump, stdout);
}

int cl_cli_dump(int argc, char **argv)
{
    const char *file = NULL, *ds = NULL;
    int binary = 0;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_dump();
            return 0;
        } else if (strcmp(argv[i], "--binary") == 0 || strcmp(argv[i], "-b") == 0) {
            binary = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cl_cli_unknown_option("dump", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else if (!ds) {
            ds = argv[i];
        } else {
            return cl_cli_usage("dump", "too many arguments");
        }
    }
    if (!file || !ds) {
        return cl_cli_usage("dump", "expected OUT.h5 DATASET");
    }
    if (cl_cli_check_result(file, &e) != CL_OK || cl_h5_dump(file, ds, binary, stdout, &e) != CL_OK) {
        return cl_cli_fail(&e);
    }
    return 0;
}
