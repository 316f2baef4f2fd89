/* main.c - the command line: the table of commands (cl_cli_commands) dispatches run, precision,
 * dump, info, plot, animate, list, show, man and complete to their cli_*.c files, which are the
 * only code that prints messages and chooses exit codes (0 success, 1 the run failed, 2 bad usage
 * or bad scene). The same table makes `chaoslab --help`, the manual page and the completion. */
#include "cli/cli.h"

#include <stdio.h>
#include <string.h>

const char cl_cli_about[] = "simulate chaotic mechanical systems from scene files (HDF5 out, gnuplot figures)";

/* The commands in the order of `chaoslab --help` and the manual page. */
const struct cl_cli_command *const cl_cli_commands[] = {
    &cl_cli_command_run, &cl_cli_command_dump, &cl_cli_command_info, &cl_cli_command_plot,
    &cl_cli_command_animate, &cl_cli_command_precision, &cl_cli_command_list, &cl_cli_command_show,
    &cl_cli_command_man, &cl_cli_command_complete, NULL,
};

const struct cl_cli_command *cl_cli_command_find(const char *name)
{
    for (int i = 0; cl_cli_commands[i]; i++) {
        if (strcmp(cl_cli_commands[i]->name, name) == 0) {
            return cl_cli_commands[i];
        }
    }
    return NULL;
}

static void help_main(void)
{
    printf("%s - %s\n\nusage: chaoslab COMMAND [ARGS]\n\ncommands:\n", cl_cli_prog, cl_cli_about);
    for (int i = 0; cl_cli_commands[i]; i++) {
        const struct cl_cli_command *c = cl_cli_commands[i];
        char head[64];
        if (c->hidden) {
            continue;
        }
        snprintf(head, sizeof head, "%s%s%s", c->name, c->operands[0] ? " " : "", c->operands);
        printf("  %-22s %s\n", head, c->brief);
    }
    static const struct {
        int exit_status;
        const char *text;
    } statuses[] = {
#define CL_X_EXIT(code, exit_status, text) {exit_status, text},
        CL_STATUS_LIST(CL_X_EXIT)
#undef CL_X_EXIT
    };
    printf("\noptions: --help (also after a command: its options), --version\nexit codes:");
    for (int code = 0; code <= 2; code++) { /* "0 success; 1 integrator failed, ...; 2 ..." */
        int n = 0;
        for (size_t i = 0; i < sizeof statuses / sizeof statuses[0]; i++) {
            if (statuses[i].exit_status == code) {
                printf("%s", n ? ", " : code ? "; " : " ");
                if (n++ == 0) {
                    printf("%d ", code);
                }
                printf("%s", statuses[i].text);
            }
        }
    }
    printf("\n"
           "Scenes are INI files; see `chaoslab run --help` for every key and %s for examples\n"
           "(--version says where chaoslab found its data); `chaoslab man | man -l -` is the manual.\n",
           cl_cli_scenes_shown());
}


static int command(int argc, char **argv)
{
    if (argc < 2) {
        help_main();
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        help_main();
        return 0;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
        printf("chaoslab %s\n%s\ndata: %s\n", cl_version(), cl_versions_libs(), cl_datadir_where());
        return 0;
    }
    const struct cl_cli_command *c = cl_cli_command_find(cmd);
    if (c) {
        return c->run(argc - 2, argv + 2);
    }
    char msg[512];
    size_t n = (size_t)snprintf(msg, sizeof msg, "unknown command '%.100s' (expected", cmd);
    for (int i = 0; cl_cli_commands[i] && n < sizeof msg; i++) {
        if (!cl_cli_commands[i]->hidden) {
            n += (size_t)snprintf(msg + n, sizeof msg - n, " %s", cl_cli_commands[i]->name);
        }
    }
    if (n < sizeof msg) {
        snprintf(msg + n, sizeof msg - n, ")");
    }
    return cl_cli_usage(NULL, msg);
}


static void print_note(const char *line)
{
    fprintf(stderr, "%s: %s\n", cl_cli_prog, line);
}

/* Started by the launcher of an executor that spans processes (cl_sweep_start), `run` runs on
 * every process (the collecting one prints and writes, the workers integrate sweep members and
 * stay silent); any other command runs on the collecting process only. */
int main(int argc, char **argv)
{
    cl_note_set(print_note);
    struct cl_error e = {CL_OK, ""};
    if (cl_sweep_start(&argc, &argv, &e) != CL_OK) {
        fprintf(stderr, "%s: %s\n", cl_cli_prog, e.msg);
        return 1;
    }
    int code = 0, worker = cl_sweep_is_worker();
    if (worker) {
        /* silent: what a worker has to say (a failed member, a scene it could not load) goes to
         * the collecting process, which prints one message */
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) {
            code = 1;
        }
    }
    if (!worker || (argc >= 2 && strcmp(argv[1], "run") == 0)) {
        code = command(argc, argv);
    }
    cl_sweep_stop();
    return worker ? 0 : code;
}
