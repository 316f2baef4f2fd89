/* info.c - `chaoslab info`: a result file's datasets and root attributes, or one attribute. */
#include "cli/cli.h"

#include <stdio.h>
#include <string.h>

static void describe_info(FILE *f)
{
    fprintf(f, "Shows the datasets (shape, columns, units) and the root attributes: the scene text,\n"
           "the resolved configuration, method, tolerances, counters, wall time, versions.\n"
           "--attr NAME prints only that root attribute's value (for scripts); --attr /DATASET/NAME\n"
           "one of a dataset's attributes (e.g. /section/max_residual). A string array (columns,\n"
           "units, /precision/methods) is one line, one word per element: a space inside an element\n"
           "is printed as \xc2\xb7 (the unit \"N m s/rad\" as N\xc2\xb7m\xc2\xb7s/rad).\n");
}

static const struct cl_cli_option info_options[] = {
    {"--attr", "NAME", "print only the root attribute NAME, or /DATASET/NAME a dataset's", 0},
    {NULL, NULL, NULL, 0},
};

const struct cl_cli_command cl_cli_command_info = {
    .name = "info", .operands = "OUT.h5", .brief = "datasets, columns, units, provenance", .run = cl_cli_info,
    .describe = describe_info, .options = info_options,
};

static void help_info(void)
{
    cl_cli_help(&cl_cli_command_info, stdout);
}

int cl_cli_info(int argc, char **argv)
{
    const char *file = NULL, *attr = NULL;
    struct cl_error e = {CL_OK, ""};
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help_info();
            return 0;
        } else if (strcmp(argv[i], "--attr") == 0 || strcmp(argv[i], "-a") == 0) {
            if (++i >= argc) {
                return cl_cli_usage("info", "--attr needs a name");
            }
            attr = argv[i];
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cl_cli_unknown_option("info", argv[i]);
        } else if (!file) {
            file = argv[i];
        } else {
            return cl_cli_usage("info", "too many arguments");
        }
    }
    if (!file) {
        return cl_cli_usage("info", "expected OUT.h5");
    }
    enum cl_status st = cl_cli_check_result(file, &e);
    if (st == CL_OK) {
        st = attr ? cl_h5_print_attr(file, attr, stdout, &e) : cl_h5_info(file, stdout, &e);
    }
    return st == CL_OK ? 0 : cl_cli_fail(&e);
}
