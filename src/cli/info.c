/* info.c - `chaoslab info`: a result file's datasets and root attributes, or one attribute. */
#include "cli/cli.h"

#include <stddef.h>
#include <stdio.h>

static void describe_info(FILE *f)
{
    fprintf(f, "Shows the datasets (shape, columns, units) and the root attributes: the scene text,\n"
           "the resolved configuration, method, tolerances, counters, wall time, versions.\n"
           "--attr NAME prints only that root attribute's value (for scripts); --attr /DATASET/NAME\n"
           "one of a dataset's attributes (e.g. /section/max_residual). A string array (columns,\n"
           "units, /precision/methods) is one line, one word per element: a space inside an element\n"
           "is printed as \xc2\xb7 (the unit \"N m s/rad\" as N\xc2\xb7m\xc2\xb7s/rad). Each root attribute's\n"
           "unit follows its value (none for a count, a ratio or a text); --long adds what it holds\n"
           "after a '#'. A file keeps both in its root attributes attribute_names, attribute_units and\n"
           "attribute_descriptions (string arrays, element i for the attribute named i).\n");
}

/* What the options of info set. */
struct info_args {
    const char *attr; /* --attr NAME (default NULL: everything) */
    int descriptions; /* --long: each root attribute's description too (default 0) */
};

static const struct cl_cli_option info_options[] = {
    {"--attr", "NAME", "print only the root attribute NAME, or /DATASET/NAME a dataset's", 0, .take = cl_cli_take_string,
     .at = offsetof(struct info_args, attr), .missing = "--attr needs a name", .also = "-a"},
    {"--long", NULL, "also what each root attribute holds (its description)", 0, .take = cl_cli_take_flag,
     .at = offsetof(struct info_args, descriptions), .also = "-l"},
    {.flag = NULL},
};

const struct cl_cli_command cl_cli_command_info = {
    .name = "info", .operands = "OUT.h5", .brief = "datasets, columns, units, provenance", .run = cl_cli_info,
    .describe = describe_info, .options = info_options,
};

int cl_cli_info(int argc, char **argv)
{
    struct info_args a = {NULL, 0};
    const char *file;
    int nopd, rc = cl_cli_parse(&cl_cli_command_info, argc, argv, &a, &file, 1, &nopd, "too many arguments");
    struct cl_error e = {CL_OK, ""};
    if (rc >= 0) {
        return rc;
    }
    if (nopd < 1) {
        return cl_cli_usage("info", "expected OUT.h5");
    }
    enum cl_status st = cl_cli_check_result(file, &e);
    if (st == CL_OK) {
        st = a.attr ? cl_h5_print_attr(file, a.attr, stdout, &e) : cl_h5_info(file, stdout, a.descriptions, &e);
    }
    return st == CL_OK ? 0 : cl_cli_fail(&e);
}
