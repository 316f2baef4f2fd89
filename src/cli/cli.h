/* cli.h - what the commands of the command line share: messages with the program name and exit
 * codes, progress on stderr, the signal state. main.c dispatches to one cli/<command>.c per
 * command; these files are the only code that prints and chooses exit codes. */
#ifndef CL_CLI_H
#define CL_CLI_H

#include "chaoslab.h"

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

extern const char *const cl_cli_prog; /* "chaoslab" */

/* The first SIGINT/SIGTERM sets cl_cli_interrupted (runs stop at the next RHS evaluation and keep
 * what they computed); a second removes cl_cli_tmp_file (the run's temporary file, "" if none)
 * and exits at once. */
extern volatile sig_atomic_t cl_cli_interrupted;
extern char cl_cli_tmp_file[CL_PATH_MAX + 32];
void cl_cli_on_signal(int sig);

/* Print "chaoslab: MESSAGE" for e; the exit code of its status. */
int cl_cli_fail(const struct cl_error *e);
/* The data directories (cli/datadir.c): the gnuplot scripts and the example scenes, from $CHAOSLAB_DATA,
 * else relative to the binary (PREFIX/bin -> PREFIX/share/chaoslab), else, for a binary in its build
 * tree, the source tree; NULL when none holds the scripts. cl_datadir_where: where they were found and
 * how, or where they were looked for (for --version and messages). */
const char *cl_datadir_scripts(void);
const char *cl_datadir_scenes(void);
const char *cl_datadir_where(void);
/* The gnuplot scripts' directory (cl_datadir_scripts), or NULL after a message saying where chaoslab looked
 * ("chaoslab CMD: ..."; the caller exits 1). For help text: cl_cli_scripts_shown(). */
const char *cl_cli_scripts(const char *cmd);
const char *cl_cli_scripts_shown(void);
/* The example scenes' directory for help text. */
const char *cl_cli_scenes_shown(void);
/* 1 while `chaoslab man` writes: help text names the installed layout (PREFIX/share/chaoslab/...),
 * not this binary's data directory (default 0). */
extern int cl_cli_generic_paths;
/* Print a usage error for command cmd (NULL: none) pointing to its --help; returns 2. */
int cl_cli_usage(const char *cmd, const char *msg);
/* The usage error "unknown option 'OPT'"; returns 2. */
int cl_cli_unknown_option(const char *cmd, const char *opt);
/* 0 when arg, the value after --set, is GROUP.KEY=VALUE; else a usage error (returns 2) that
 * shows how to write it: `--set initial.gamma 1` would otherwise take 1 for a second scene. */
int cl_cli_check_set(const char *cmd, const char *arg);

/* Progress on stderr (cl_progress_fn; user: struct cl_cli_progress): on a terminal a line rewritten
 * in place every 0.25 s after the first second, else (a batch job's log) a line a minute after the
 * first minute. CHAOSLAB_PROGRESS_EVERY=S (seconds, >= 0) sets both the interval and the wait before
 * the first report: 0 reports at every call (the tests: a line whatever the machine's speed). */
struct cl_cli_progress {
    int tty;     /* 1: stderr is a terminal */
    double last; /* last report [s, monotonic] */
    double t0;   /* start [s, monotonic] */
    int members; /* a sweep's members (0: not a sweep): reports count members and members/s */
    double t_start, t_end; /* one run's span (t_end > t_start): fraction f is at t_start + f (t_end - t_start),
                              and reports give t, simulated time per wall second; else a percentage */
    const char *time_name; /* the independent variable ("t"; NULL: "t") */
    const char *time_unit; /* its unit ("s"; NULL or "": none) */
    double base_wall, base_frac; /* the first report's time and fraction: rates count from it (not the
                                    set-up before the integration, nor a sweep's resumed members) */
    int based;   /* 1 once base_* are set */
    int width;   /* characters of the last line on a terminal (to clear it) */
    double every; /* seconds between reports and before the first, from CHAOSLAB_PROGRESS_EVERY once read
                     (default: 0.25 after 1 s on a terminal, 60 after 60 s otherwise) */
    int every_read; /* 1 once every is set (default 0: read at the first report) */
};
int cl_cli_progress(double frac, void *user);
/* The report at fraction frac and monotonic time now, without the program name: "t = 1.2e+04 of 3e+04 s
 * (40.0%), 1.05e+03 s/s, elapsed 11.5 s, remaining ~17 s"; "120 of 600 members, ..."; "40.0%, ...". */
void cl_cli_progress_line(const struct cl_cli_progress *p, double frac, double now, char *buf, size_t len);
double cl_cli_now(void);                               /* monotonic clock [s] */
void cl_cli_human_time(double s, char *buf, size_t len); /* "12.3 us", "4.56 ms", "7.89 s" */

/* Run gnuplot on script with the variables vars ("a='x'; b=2", given to -e) and stdin from
 * /dev/null; its stderr goes to the file errlog (NULL: ours). Returns its exit status, -1 when it
 * could not run or was killed (gnuplot.c). */
int cl_cli_gnuplot(const char *script, const char *vars, const char *errlog);
/* Append "; NAME='VALUE'" (no "; " at the start of vars) to the -e text vars[len], VALUE as a
 * gnuplot single-quoted string (' written ''; nothing is substituted inside). Returns 0, or -1
 * when it does not fit or VALUE holds a control character (a newline would end the command). */
int cl_cli_gp_assign(char *vars, size_t len, const char *name, const char *value);

/* 0 when path is a finished chaoslab result file (the root attribute complete, 1 or 0: an
 * OUT.incomplete.h5 is one too); else fills e (CL_ERR_IO: not readable, not HDF5, or no complete
 * attribute: the temporary file of a killed run) and returns its status (cli.c). */
enum cl_status cl_cli_check_result(const char *path, struct cl_error *e);

/* The private temporary folder of `plot` and `animate` (gnuplot.c): PREFIX.tmp.XXXXXX made
 * with mkdtemp (mode 0700, a name nobody can guess), beside the output. Its files are created
 * there with O_CREAT|O_EXCL|O_NOFOLLOW, gnuplot writes the figure there, and the finished figure
 * is renamed into place: nothing is opened by a predictable name in the output folder. One
 * folder per process; SIGINT/SIGTERM (cl_cli_tmpdir_on_signal) remove it and exit. */
#define CL_CLI_TMPDIR_FILES 4
enum cl_status cl_cli_tmpdir_make(const char *prefix, struct cl_error *e);
/* The path of file name (a plain name) in the folder, remembered in slot 0 .. CL_CLI_TMPDIR_FILES - 1
 * for the removal. */
const char *cl_cli_tmpdir_path(int slot, const char *name);
/* Create that file for writing (O_EXCL|O_NOFOLLOW, mode 0600); NULL with e filled. */
FILE *cl_cli_tmpdir_create(int slot, const char *name, struct cl_error *e);
void cl_cli_tmpdir_remove(void); /* its files and itself; nothing when none was made */
void cl_cli_tmpdir_on_signal(int sig);

struct cl_cli_take;
struct cl_cli_command;

/* A command's option as --help, the manual page and the completion show it, and as cl_cli_parse
 * reads it: the same row. */
struct cl_cli_option {
    const char *flag; /* "--set", or with aliases "-o, --output" */
    const char *arg;  /* its value's placeholder ("OUT.h5", "GROUP.KEY=VALUE"); NULL: takes none */
    const char *doc;  /* one sentence */
    int repeats;      /* 1: may be given more than once */
    /* what cl_cli_parse does with it */
    int (*take)(const struct cl_cli_take *t); /* stores the value: 0, or the exit code after a usage message */
    size_t at;           /* where: offsetof(the command's struct of values, the field take fills) */
    const char *missing; /* the usage message when the value is missing (NULL: "FLAG needs a value") */
    const char *bad;     /* what take says of a value it refuses (cl_cli_take_count: the usage message) */
    long min, max;       /* cl_cli_take_count: the range of the count */
    const char *also;    /* aliases --help does not show ("-b"; NULL: none) */
    int joined;          /* 1: also "FLAG=VALUE" in one word (the value then is not checked by take) */
};

/* What an option's take receives. */
struct cl_cli_take {
    const char *cmd;                /* the command ("run") */
    const struct cl_cli_option *o;  /* its row */
    const char *flag;               /* the option as given ("-j") */
    const char *value;              /* its value (NULL: the option takes none) */
    int joined;                     /* 1: given as FLAG=VALUE */
    void *slot;                     /* the command's values + o->at */
};
/* The takes of the usual options: a flag (an int set to 1), a string (a const char * set to the
 * value), a count (an int from o->min to o->max, else the usage message o->bad), a scene value of
 * --set (checked by cl_cli_check_set unless joined; appended to a struct cl_cli_sets). */
int cl_cli_take_flag(const struct cl_cli_take *t);
int cl_cli_take_string(const struct cl_cli_take *t);
int cl_cli_take_count(const struct cl_cli_take *t);
int cl_cli_take_set(const struct cl_cli_take *t);
struct cl_cli_sets {
    const char **v; /* the values (caller's array of max) */
    int n, max;     /* given so far; room (values beyond it are dropped) */
};
/* The options of a table and the operands of a command line, in their order: --help or -h prints c's
 * help; an option of c->options is taken by its row (its value the next word); another word starting
 * with '-' (but "-" alone) is an unknown option; the others are operands, at most max of them
 * (operands[0 .. *n - 1]; one more: the usage message too_many). Returns -1 when the command goes on,
 * else its exit code: 0 after the help, 2 after a usage message. */
int cl_cli_parse(const struct cl_cli_command *c, int argc, char **argv, void *values, const char **operands, int max,
                 int *n, const char *too_many);

/* A command: the table (cl_cli_commands, main.c) drives dispatch, `chaoslab --help`, the manual
 * page and the completion, and its options table the command's parser (cl_cli_parse). The usage line
 * is "chaoslab NAME OPERANDS [OPTION ARG]...", from the options. */
struct cl_cli_command {
    const char *name;     /* "run" */
    const char *operands; /* the positional arguments, space-separated ("SCENE", "OUT.h5 DATASET", "") */
    const char *brief;    /* one line for `chaoslab --help` */
    int (*run)(int argc, char **argv);   /* argc/argv after the command name; returns the exit code */
    /* The text of --help after the usage line, in plain text: paragraphs of lines, a blank line
     * between paragraphs, lines starting with two spaces shown verbatim (the manual page fills the
     * rest). NULL: none. */
    void (*describe)(FILE *f);
    const struct cl_cli_option *options; /* NULL-flag-terminated; NULL: none */
    void (*help_after)(FILE *f); /* more of --help after the options (run: the scene keys); NULL: none */
    int hidden;           /* 1: not in `chaoslab --help` (the manual page documents it) */
};
extern const struct cl_cli_command *const cl_cli_commands[]; /* NULL-terminated, in help order */
const struct cl_cli_command *cl_cli_command_find(const char *name); /* NULL when unknown */
/* Print c's --help: the usage line (wrapped), the describe text, the options, help_after's text. */
void cl_cli_help(const struct cl_cli_command *c, FILE *f);
/* The description of chaoslab itself, also the manual page's (main.c). */
extern const char cl_cli_about[];

/* The commands' tables (each in its command's file under cli/). */
extern const struct cl_cli_command cl_cli_command_run, cl_cli_command_precision, cl_cli_command_dump,
    cl_cli_command_info, cl_cli_command_plot, cl_cli_command_animate, cl_cli_command_list,
    cl_cli_command_show, cl_cli_command_man, cl_cli_command_complete;

/* The commands: argc/argv after the command name; the return value is the exit code. */
int cl_cli_run(int argc, char **argv);        /* run.c */
int cl_cli_precision(int argc, char **argv);  /* precision.c */
int cl_cli_dump(int argc, char **argv);       /* dump.c */
int cl_cli_info(int argc, char **argv);       /* info.c */
int cl_cli_plot(int argc, char **argv);       /* plot.c */
int cl_cli_list(int argc, char **argv);       /* list.c */
int cl_cli_show(int argc, char **argv);       /* show.c */
int cl_cli_animate(int argc, char **argv);    /* animate.c */
int cl_cli_man(int argc, char **argv);        /* man.c: the manual page in roff */
int cl_cli_complete(int argc, char **argv);   /* complete.c: word lists for the shell completion */

#endif /* CL_CLI_H */
