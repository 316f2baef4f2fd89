/* man.c - `chaoslab man`, the manual page in roff (man(7) macros), made from the same data as a
 * command's --help (cl_cli_help, cli.c): the command table (cl_cli_commands: usage, the describe text, the
 * options), the scene key table (cl_scene_keys), the systems' keys (cl_system_keys) and the exit
 * statuses (CL_STATUS_LIST). Nothing of it is written twice, so the page cannot drift from --help.
 *
 * The describe text is plain: lines filled into paragraphs, a blank line between paragraphs,
 * lines starting with two spaces verbatim. roff_text turns it into roff, escaping what roff would
 * read as requests or escapes: a backslash, a dot or apostrophe at the start of a line, hyphens
 * (\-, so that commands and options copy as ASCII), quotes and bytes beyond ASCII (\[uXXXX]). */
#include "cli/cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- roff ---- */

/* Write s[0..n) as roff text; at_line_start: s begins an output line. */
static void roff_put(FILE *f, const char *s, size_t n, int at_line_start)
{
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (at_line_start && i == 0 && (ch == '.' || ch == '\'')) {
            fputs("\\&", f); /* not a request */
        }
        if (ch == '\\') {
            fputs("\\e", f);
        } else if (ch == '-') {
            fputs("\\-", f);
        } else if (ch == '\'') {
            fputs("\\(aq", f);
        } else if (ch == '`') {
            fputs("\\(ga", f);
        } else if (ch == '"') {
            fputs("\\(dq", f);
        } else if (ch >= 0x80) { /* UTF-8: one code point as \[uXXXX] */
            int len = ch >= 0xf0 ? 4 : ch >= 0xe0 ? 3 : ch >= 0xc0 ? 2 : 1;
            unsigned long cp = len == 1 ? '?' : ch & (0x3fu >> (len - 1));
            for (int k = 1; k < len && i + 1 < n; k++) {
                cp = (cp << 6) | ((unsigned char)s[++i] & 0x3fu);
            }
            fprintf(f, "\\[u%04lX]", cp);
        } else {
            fputc(ch, f);
        }
    }
}

static void roff_str(FILE *f, const char *s, int at_line_start)
{
    roff_put(f, s, strlen(s), at_line_start);
}

/* Plain text (the describe text's rules) as roff paragraphs. */
static void roff_text(FILE *f, const char *text)
{
    int verbatim = 0, para = 1; /* in a verbatim block; a paragraph has just begun */
    for (const char *l = text; *l;) {
        const char *nl = strchr(l, '\n');
        size_t n = nl ? (size_t)(nl - l) : strlen(l);
        if (n == 0) {
            if (verbatim) {
                fputs(".fi\n", f);
                verbatim = 0;
            }
            if (!para) {
                fputs(".PP\n", f);
                para = 1;
            }
        } else if (n >= 2 && l[0] == ' ' && l[1] == ' ') {
            if (!verbatim) {
                fputs(".nf\n", f);
                verbatim = 1;
            }
            fputs("\\&", f); /* keep the leading spaces, and no request */
            roff_put(f, l, n, 0);
            fputc('\n', f);
            para = 0;
        } else {
            if (verbatim) {
                fputs(".fi\n", f);
                verbatim = 0;
            }
            roff_put(f, l, n, 1);
            fputc('\n', f);
            para = 0;
        }
        l += n + (nl != NULL);
    }
    if (verbatim) {
        fputs(".fi\n", f);
    }
}

/* A command's describe text, as a string (owned by the caller, free it); NULL without one. */
static char *describe_text(const struct cl_cli_command *c)
{
    char *buf = NULL;
    size_t len = 0;
    if (!c->describe) {
        return NULL;
    }
    FILE *m = open_memstream(&buf, &len);
    if (!m) {
        return NULL;
    }
    c->describe(m);
    fclose(m);
    return buf;
}

/* "\fB\-o\fR, \fB\-\-output\fR \fIOUT.h5\fR" */
static void roff_flags(FILE *f, const struct cl_cli_option *o)
{
    for (const char *p = o->flag; *p;) {
        size_t n = strcspn(p, ",");
        fputs("\\fB", f);
        roff_put(f, p, n, 0);
        fputs("\\fR", f);
        p += n;
        if (*p == ',') {
            fputs(", ", f);
            p += strspn(p, ", ");
        }
    }
    if (o->arg) {
        fputs(" \\fI", f);
        roff_str(f, o->arg, 0);
        fputs("\\fR", f);
    }
}

static void roff_synopsis(FILE *f, const struct cl_cli_command *c)
{
    fprintf(f, "\\fB%s %s\\fR", cl_cli_prog, c->name);
    if (c->operands[0]) {
        fputs(" \\fI", f);
        roff_str(f, c->operands, 0);
        fputs("\\fR", f);
    }
    for (const struct cl_cli_option *o = c->options; o && o->flag; o++) {
        size_t n = strcspn(o->flag, ",");
        fputs(" [\\fB", f);
        roff_put(f, o->flag, n, 0);
        fputs("\\fR", f);
        if (o->arg) {
            fputs(" \\fI", f);
            roff_str(f, o->arg, 0);
            fputs("\\fR", f);
        }
        fputs(o->repeats ? "]..." : "]", f);
    }
    fputc('\n', f);
}

static const char *type_name(enum cl_type t)
{
    switch (t) {
    case CL_T_DOUBLE: return "number";
    case CL_T_LONG: return "integer";
    case CL_T_STRING: return "text";
    case CL_T_BOOL: return "on or off";
    case CL_T_CHOICE: return "choice";
    }
    return "?";
}

/* One key: ".TP", the name in bold, then "(type, unit, default)" and the doc. */
static void roff_key(FILE *f, const char *name, const char *type, const char *unit, const char *def,
                     const char *choices, const char *doc)
{
    fputs(".TP\n\\fB", f);
    roff_str(f, name, 0);
    fputs("\\fR (", f);
    roff_str(f, type, 0);
    if (unit && unit[0]) {
        fputs("; unit ", f);
        roff_str(f, unit, 0);
    }
    fputs("; ", f);
    roff_str(f, def, 0);
    if (choices) {
        fputs("; one of ", f);
        roff_str(f, choices, 0);
    }
    fputs(")\n", f);
    roff_str(f, doc, 1);
    fputc('\n', f);
}

static int roff_syskey(const struct cl_syskey *k, void *user)
{
    FILE *f = user;
    char def[48];
    if (k->kind == CL_SK_EFFECT) {
        roff_key(f, k->name, "on or off", "", "default off", NULL, k->doc);
    } else {
        snprintf(def, sizeof def, "default %.6g", k->def);
        roff_key(f, k->name, k->kind == CL_SK_INITIAL ? "number, initial state" : "number", k->unit, def, NULL,
                 k->doc);
    }
    return 0;
}

static void roff_keys(FILE *f)
{
    fputs(".SH \"SCENE KEYS\"\n"
          "A scene is an INI file: \\fB[group]\\fR, then \\fBkey = value\\fR lines; on the command line "
          "\\fB\\-\\-set group.key=value\\fR. Numbers may be expressions (3*pi/4). These are the keys of every "
          "scene, from the table that parses them; \\fBchaoslab run \\-\\-help\\fR prints the same table.\n", f);
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        char name[128], def[160];
        snprintf(name, sizeof name, "%s%s%s", k->group, k->group[0] ? "." : "", k->name);
        snprintf(def, sizeof def, "%s%s", k->def ? "default " : "required",
                 k->def ? (k->def[0] ? k->def : "(see text)") : "");
        roff_key(f, name, type_name(k->type), k->unit, def, k->choices, k->doc);
    }
    fputs(".SS \"The systems' keys\"\n"
          "A built\\-in system adds its parameters (\\fBparameters.*\\fR), its initial state (\\fBinitial.*\\fR) "
          "and its effects (\\fBeffects.*\\fR: a switch, then the effect's parameters); a system written in the "
          "scene takes them from the scene.\n", f);
    for (int s = 0; cl_system_factories[s]; s++) {
        const struct cl_system_factory *fac = cl_system_factories[s];
        fputs(".TP\n\\fBsystem = ", f);
        roff_str(f, fac->name, 0);
        fputs("\\fR\n", f);
        roff_str(f, fac->doc, 1);
        fputs(fac->builtin ? "\n" : " (its keys come from the scene)\n", f);
        if (fac->builtin) {
            fputs(".RS\n", f);
            cl_system_keys(fac->builtin, roff_syskey, f);
            fputs(".RE\n", f);
        }
    }
}

static void roff_exit_status(FILE *f)
{
    static const struct {
        const char *name;
        int exit_status;
        const char *text;
    } statuses[] = {
#define CL_X_EXIT(code, exit_status, text) {#code, exit_status, text},
        CL_STATUS_LIST(CL_X_EXIT)
#undef CL_X_EXIT
    };
    enum { N_STATUSES = sizeof statuses / sizeof statuses[0] };
    fputs(".SH \"EXIT STATUS\"\n", f);
    for (int code = 0; code <= 2; code++) {
        int n = 0;
        for (int i = 0; i < N_STATUSES; i++) {
            if (statuses[i].exit_status != code) {
                continue;
            }
            if (n++ == 0) {
                fprintf(f, ".TP\n.B %d\n", code);
            } else {
                fputs(";\n", f);
            }
            roff_str(f, statuses[i].text, 1);
            fputs(" (", f);
            roff_str(f, statuses[i].name, 0);
            fputs(")", f);
        }
        if (n) {
            fputc('\n', f);
        }
    }
}

/* "2025-01-31" from __DATE__ ("Jan 31 2025"), which compilers take from SOURCE_DATE_EPOCH when set. */
static void build_date(char *buf, size_t len)
{
    static const char months[] = "JanFebMarAprMayJunJulAugSepOctNovDec";
    const char *d = __DATE__;
    const char *m = strstr(months, (char[4]){d[0], d[1], d[2], 0});
    unsigned month = m ? (unsigned)(m - months) / 3 + 1 : 1, day = (unsigned)atoi(d + 4) % 32;
    snprintf(buf, len, "%.4s-%02u-%02u", d + 7, month % 13, day);
}

static void man_page(FILE *f)
{
    char date[32];
    build_date(date, sizeof date);
    fprintf(f, ".\\\" The manual page of chaoslab, printed by `chaoslab man` from the tables that make --help.\n"
               ".TH CHAOSLAB 1 %s \"", date);
    const char *v = cl_version(); /* "0.1.0 (git abc123)": the version number in the footer */
    fputs("chaoslab ", f);
    roff_put(f, v, strcspn(v, " "), 0);
    fputs("\" \"chaoslab manual\"\n.SH NAME\nchaoslab \\- ", f);
    roff_str(f, cl_cli_about, 0);
    fputs("\n.SH SYNOPSIS\n", f);
    for (int i = 0; cl_cli_commands[i]; i++) {
        fputs(i ? ".br\n" : ".nh\n.ad l\n", f);
        roff_synopsis(f, cl_cli_commands[i]);
    }
    fputs(".br\n\\fBchaoslab\\fR \\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR\n.ad\n.hy\n", f);
    fputs(".SH DESCRIPTION\n"
          "\\fBchaoslab\\fR integrates the system a \\fIscene\\fR describes (an INI file: the system, its "
          "parameters and initial state, the method and tolerances, the analyses) and writes the result as "
          "an HDF5 file: the trajectory, Poincar\\['e] sections, bifurcation diagrams, Lyapunov exponents, "
          "chaos indicators, the verification against an independent reference, and the provenance "
          "(the scene text, the resolved configuration, the versions). Other commands read the file: "
          "\\fBdump\\fR prints a dataset as columns for gnuplot, \\fBinfo\\fR describes it, \\fBplot\\fR "
          "renders the figures that fit it, \\fBanimate\\fR draws the motion.\n"
          ".PP\n"
          "A sweep gives a key a list or a range and runs every member; a system may be written in the "
          "scene as a Lagrangian or an ODE, compiled once by the C compiler. Every command takes "
          "\\fB\\-\\-help\\fR. Example scenes are in \\fIshare/chaoslab/scenes\\fR (\\fIdata/scenes\\fR in "
          "the source tree).\n"
          ".SH COMMANDS\n", f);
    for (int i = 0; cl_cli_commands[i]; i++) {
        const struct cl_cli_command *c = cl_cli_commands[i];
        char *text = describe_text(c);
        fprintf(f, ".SS %s\n", c->name);
        roff_synopsis(f, c);
        fputs(".PP\n", f);
        roff_str(f, c->brief, 1);
        fputs(".\n", f);
        if (text) {
            fputs(".PP\n", f);
            roff_text(f, text);
            free(text);
        }
        if (strcmp(c->name, "run") == 0) {
            fputs(".PP\nThe scene keys are under \\fBSCENE KEYS\\fR below.\n", f);
        }
        if (c->options && c->options->flag) {
            fputs(".PP\nOptions:\n", f);
            for (const struct cl_cli_option *o = c->options; o->flag; o++) {
                fputs(".TP\n", f);
                roff_flags(f, o);
                fputc('\n', f);
                roff_str(f, o->doc, 1);
                fputc('\n', f);
            }
        }
    }
    roff_keys(f);
    roff_exit_status(f);
    fputs(".SH ENVIRONMENT\n"
          ".TP\n.B XDG_CACHE_HOME\n"
          "The compiled code of systems written in scenes is cached in \\fI$XDG_CACHE_HOME/chaoslab\\fR "
          "(default \\fI~/.cache/chaoslab\\fR).\n"
          ".TP\n.B CHAOSLAB_CC\n"
          "The C compiler that compiles a scene's system (default \\fBcc\\fR).\n"
          ".TP\n.B CHAOSLAB_CC_TIMEOUT\n"
          "Seconds one compilation may take before the compiler is killed (default 120).\n"
          ".TP\n.B CHAOSLAB_DERIVE_TIMEOUT\n"
          "Seconds the derivation of a scene's system may take before it is refused (default 120).\n"
          ".TP\n.B CHAOSLAB_PROGRESS_EVERY\n"
          "Seconds between progress reports and before the first (default 0.25 after 1 s on a terminal, 60 after "
          "60 s otherwise); 0 reports at every output time, crossing, stop or member.\n"
          ".TP\n.B CHAOSLAB_DATA\n"
          "The directory holding \\fIscripts/\\fR and \\fIscenes/\\fR (default: \\fI../share/chaoslab\\fR "
          "next to the binary).\n"
          ".SH FILES\n"
          ".TP\n.I ~/.cache/chaoslab\n"
          "Compiled systems of scenes, mode 0700, one shared object per derived system.\n"
          ".TP\n.I OUT.incomplete.h5\n"
          "What a failed or interrupted run computed, beside the file it would have written.\n"
          ".TP\n.I OUT.resume\n"
          "A sweep's journal of finished members, removed when the sweep completes; \\fB\\-\\-resume\\fR "
          "reads it.\n"
          ".TP\n.I OUT.h5.tmp.PID.RANDOM\n"
          "The result while it is written, renamed to OUT.h5 when complete; one left by a killed run is "
          "removed by the next run with the same target.\n"
          ".TP\n.I share/chaoslab/scripts/*.gp\n"
          "The gnuplot scripts of \\fBplot\\fR and \\fBanimate\\fR.\n"
          ".TP\n.I share/chaoslab/scenes/*.ini\n"
          "Example scenes.\n"
          ".SH EXAMPLES\n"
          "Run a scene, then look at the file and render its figures:\n"
          ".PP\n.nf\n.RS 4\n"
          "chaoslab run fig3_9_section_gamma3_1.ini \\-o section.h5\n"
          "chaoslab info section.h5\n"
          "chaoslab dump section.h5 /section | head\n"
          "chaoslab plot section.h5 \\-o figures\n"
          ".RE\n.fi\n.PP\n"
          "A sweep of the Lorenz system\\(aqs initial x, with the maximal Lyapunov exponent, on 4 threads:\n"
          ".PP\n.nf\n.RS 4\n"
          "chaoslab run lorenz.ini \\-\\-set \\(aqinitial.x=range(0, 1, 0.1)\\(aq \\e\n"
          "    \\-\\-set lyapunov.exponents=1 \\-\\-threads 4 \\-o sweep.h5\n"
          ".RE\n.fi\n.PP\n"
          "The cost of a run before running it, and a work\\-precision study:\n"
          ".PP\n.nf\n.RS 4\n"
          "chaoslab run lorenz.ini \\-\\-dry\\-run\n"
          "chaoslab precision lorenz.ini \\-\\-methods vern98,dop853 \\-\\-tols 1e\\-6,1e\\-9\n"
          ".RE\n.fi\n"
          ".SH \"SEE ALSO\"\n"
          ".BR gnuplot (1),\n"
          ".BR h5dump (1)\n", f);
}

static void describe_man(FILE *f)
{
    fprintf(f, "Prints this manual page in roff (man(7) macros) on standard output; view it with\n"
               "  chaoslab man | man -l -\n");
}

const struct cl_cli_command cl_cli_command_man = {
    .name = "man", .operands = "", .brief = "the manual page (roff), for man -l", .run = cl_cli_man,
    .describe = describe_man,
};

int cl_cli_man(int argc, char **argv)
{
    if (argc > 0 && (strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0)) {
        cl_cli_help(&cl_cli_command_man, stdout);
        return 0;
    }
    if (argc > 0) {
        return cl_cli_usage("man", "too many arguments");
    }
    cl_cli_generic_paths = 1; /* the page is the same whichever binary writes it */
    man_page(stdout);
    cl_cli_generic_paths = 0;
    return 0;
}
