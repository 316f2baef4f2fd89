/* test_cli_parse.c - the option parser every command uses (cl_cli_parse, src/cli/cli.c) on a table of
 * its own: each row's value lands in its own field (a flag, a string, a count in its range, the
 * --set values in order, also as --set=VALUE, taken unchecked); aliases shown and hidden
 * ("-o, --output", .also "-n") select the same row; operands are kept in order up to their count;
 * --help stops with 0; an unknown option, a missing value, a count out of range and one operand
 * too many stop with 2. */
#include "cli/cli.h"
#include "check.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

struct args {
    const char *out;
    int quiet, dry, count;
    struct cl_cli_sets sets;
};

static const struct cl_cli_option options[] = {
    {"-o, --output", "OUT", "the output", 0, .take = cl_cli_take_string, .at = offsetof(struct args, out),
     .missing = "-o needs a file name"},
    {"--quiet, -q", NULL, "quiet", 0, .take = cl_cli_take_flag, .at = offsetof(struct args, quiet)},
    {"--dry-run", NULL, "dry", 0, .take = cl_cli_take_flag, .at = offsetof(struct args, dry), .also = "-n"},
    {"--count", "N", "a count", 0, .take = cl_cli_take_count, .at = offsetof(struct args, count),
     .bad = "--count needs a count from 1 to 9", .min = 1, .max = 9},
    {"--set", "K=V", "a value", 1, .take = cl_cli_take_set, .at = offsetof(struct args, sets), .joined = 1},
    {.flag = NULL},
};

static const struct cl_cli_command command = {
    .name = "parse", .operands = "A B", .brief = "the parser under test", .options = options,
};

/* Parse the words of line (at most 16, space-separated) into a; the parser's return value. */
static int parse(const char *line, struct args *a, const char **opd, int *n)
{
    static char buf[512];
    static const char *sets[8];
    char *argv[16];
    int argc = 0;
    snprintf(buf, sizeof buf, "%s", line);
    for (char *w = strtok(buf, " "); w && argc < 16; w = strtok(NULL, " ")) {
        argv[argc++] = w;
    }
    *a = (struct args){.sets = {sets, 0, 8}};
    return cl_cli_parse(&command, argc, argv, a, opd, 2, n, "too many arguments");
}

int main(void)
{
    struct args a;
    const char *opd[2] = {NULL, NULL};
    int n = -1;
    int rc = parse("x --output f.h5 -q --count 3 --set a.b=1 --set=c.d=2 y", &a, opd, &n);
    check_true(rc == -1, "a full line goes on (rc %d)", rc);
    check_true(a.out && strcmp(a.out, "f.h5") == 0, "--output is the -o row: '%s'", a.out ? a.out : "(null)");
    check_true(a.quiet == 1 && a.dry == 0, "-q sets quiet (%d), not dry (%d)", a.quiet, a.dry);
    check_true(a.count == 3, "--count 3: %d", a.count);
    check_true(a.sets.n == 2 && strcmp(a.sets.v[0], "a.b=1") == 0 && strcmp(a.sets.v[1], "c.d=2") == 0,
               "--set and --set= in order: %d values", a.sets.n);
    check_true(n == 2 && strcmp(opd[0], "x") == 0 && strcmp(opd[1], "y") == 0, "two operands in order (%d)", n);
    rc = parse("-n -o g.h5 -", &a, opd, &n);
    check_true(rc == -1 && a.dry == 1 && a.quiet == 0 && a.out && strcmp(a.out, "g.h5") == 0 && n == 1 &&
               strcmp(opd[0], "-") == 0, "the hidden alias -n sets dry; -o; '-' is an operand (rc %d, n %d)", rc, n);
    fprintf(stderr, "(usage messages expected below)\n");
    check_true(parse("x --bogus", &a, opd, &n) == 2, "an unknown option: 2");
    check_true(parse("x -o", &a, opd, &n) == 2, "a missing value: 2");
    check_true(parse("--count 0", &a, opd, &n) == 2 && parse("--count 10", &a, opd, &n) == 2 &&
               parse("--count 3x", &a, opd, &n) == 2, "a count out of its range or not a number: 2");
    check_true(parse("--set novalue", &a, opd, &n) == 2, "--set without '=': 2");
    rc = parse("--set=novalue", &a, opd, &n);
    check_true(rc == -1 && a.sets.n == 1, "--set=VALUE is taken as it is (the scene judges it): rc %d", rc);
    check_true(parse("a b c", &a, opd, &n) == 2, "one operand too many: 2");
    if (!freopen("/dev/null", "w", stdout)) {
        return 1;
    }
    check_true(parse("x --help --bogus", &a, opd, &n) == 0, "--help stops with 0 before a later unknown option");
    return check_summary();
}
