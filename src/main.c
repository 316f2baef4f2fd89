/* main.c - the command line: dispatches run, precision, dump, info, plot, animate, list, show to their
 * cli_*.c files, which are the only code that prints messages and chooses exit codes (0 success,
 * 1 the run failed, 2 bad usage or bad scene). */
#include "cli.h"
#include "sweep_mpi.h"

#include <stdio.h>
#include <string.h>

static void help_main(void)
{
    printf("chaoslab - simulate chaotic mechanical systems from scene files (HDF5 out, gnuplot figures)\n\n"
           "usage: chaoslab COMMAND [ARGS]\n\n"
           "commands:\n"
           "  run SCENE [-o OUT.h5] [--set GROUP.KEY=VALUE]... [--threads N]   run a scene\n"
           "  dump OUT.h5 DATASET [--binary]      print a dataset as columns (gnuplot reads it)\n"
           "  info OUT.h5 [--attr NAME]           datasets, columns, units, provenance\n"
           "  plot OUT.h5 [-o DIR]                render the figures that fit the file (PNG)\n"
           "  animate OUT.h5 [-o FILE.gif]        the motion of a mechanical system as an animated GIF\n"
           "  precision SCENE [--methods ...] [--tols ...]   work-precision study: error against cost\n"
           "  list                                systems, effects, methods, outputs\n"
           "  show SCENE [--set GROUP.KEY=VALUE]  the system of a scene: state, values, derived equations\n\n"
           "options: --help (also after a command), --version\n"
           "exit codes: 0 success, 1 the run failed (solver, I/O), 2 bad usage or bad scene\n"
           "Scenes are INI files; see `chaoslab run --help` for every key and %s for examples\n"
           "(--version says where chaoslab found its data).\n", cl_scenes_dir() ? cl_scenes_dir() : "data/scenes/");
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
        printf("chaoslab %s\n%s\ndata: %s\n", cl_version(), cl_versions_libs(), cl_data_where());
        return 0;
    }
    if (strcmp(cmd, "run") == 0) {
        return cl_cli_run(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "dump") == 0) {
        return cl_cli_dump(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "precision") == 0) {
        return cl_cli_precision(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "info") == 0) {
        return cl_cli_info(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "plot") == 0) {
        return cl_cli_plot(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "animate") == 0) {
        return cl_cli_animate(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "list") == 0) {
        return cl_cli_list(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "show") == 0) {
        return cl_cli_show(argc - 2, argv + 2);
    }
    char msg[256];
    snprintf(msg, sizeof msg, "unknown command '%s' (expected run, precision, dump, info, plot, animate, list or show)", cmd);
    return cl_cli_usage(NULL, msg);
}


/* Under mpirun (or srun), MPI is initialised: `run` runs on every rank (rank 0 prints and writes,
 * the others integrate sweep members and stay silent); any other command runs on rank 0 only. */
int main(int argc, char **argv)
{
    if (cl_mpi_start(&argc, &argv) != 0) {
        fprintf(stderr, "%s: MPI could not be initialised\n", cl_cli_prog);
        return 1;
    }
    int code = 0, worker = cl_mpi_rank() > 0;
    if (worker) {
        /* silent: what a worker has to say (a failed member, a scene it could not load) goes to
         * rank 0, which prints one message */
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) {
            code = 1;
        }
    }
    if (!worker || (argc >= 2 && strcmp(argv[1], "run") == 0)) {
        code = command(argc, argv);
    }
    cl_mpi_stop();
    return worker ? 0 : code;
}
