/* complete.c - `chaoslab complete`: the word lists the shell completion
 * (data/completion/chaoslab.bash) asks for, one word a line, from the tables that also make --help
 * and the manual page, so the completion knows every command, option, key and method the binary
 * knows. Prints nothing (exit 0) when there is nothing to offer, e.g. a file it cannot read. */
#include "cli/cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void describe_complete(FILE *f)
{
    fprintf(f, "Prints one word a line, for shell completion (data/completion/chaoslab.bash):\n"
               "  commands              the commands of `chaoslab --help`\n"
               "  options CMD           CMD's options (every alias)\n"
               "  argument CMD OPTION   the placeholder of OPTION's value (OUT.h5, GROUP.KEY=VALUE; none: nothing)\n"
               "  operands CMD          CMD's positional arguments (SCENE; OUT.h5 DATASET)\n"
               "  keys [SCENE]          the scene keys, with the system keys of SCENE (else of spring_pendulum)\n"
               "  values KEY [SCENE]    the values KEY takes: its choices, on/off, methods, systems\n"
               "  methods               every method name, alias and former name `chaoslab list` shows\n"
               "  systems               the system names\n"
               "  datasets FILE         the datasets of a result file\n");
}

const struct cl_cli_command cl_cli_command_complete = {
    .name = "complete", .operands = "WHAT [ARG]...", .brief = "word lists for shell completion",
    .run = cl_cli_complete, .describe = describe_complete, .hidden = 1,
};

/* Print the words of list, separated by any of seps. */
static void print_split(const char *list, const char *seps)
{
    for (const char *p = list; *p;) {
        size_t n = strcspn(p, seps);
        if (n) {
            printf("%.*s\n", (int)n, p);
        }
        p += n + (p[n] != '\0');
    }
}

static int print_syskey(const struct cl_syskey *k, void *user)
{
    (void)user;
    printf("%s\n", k->name);
    return 0;
}

/* Looks up a system key by name (find_syskey). */
struct find_key {
    const char *key;
    int found;
    enum cl_syskey_kind kind;
};

static int find_syskey(const struct cl_syskey *k, void *user)
{
    struct find_key *fk = user;
    if (strcmp(k->name, fk->key) == 0) {
        fk->found = 1;
        fk->kind = k->kind;
        return 1;
    }
    return 0;
}

/* Call fn over the system keys of the scene at path (NULL or unloadable: spring_pendulum's). */
static void scene_syskeys(const char *path, int (*fn)(const struct cl_syskey *k, void *user), void *user)
{
    struct cl_scene *sc = path ? calloc(1, sizeof *sc) : NULL;
    struct cl_error e = {CL_OK, ""};
    if (sc && cl_scene_load(sc, path, NULL, 0, &e) == CL_OK) {
        cl_system_keys(sc->sys, fn, user);
        cl_scene_free(sc);
        free(sc);
        return;
    }
    free(sc);
    const struct cl_system *sys = cl_registry_system("spring_pendulum");
    if (sys) {
        cl_system_keys(sys, fn, user);
    }
}

/* Every name integrator.method takes, as `chaoslab list` shows them: each method's name, its alias
 * and the name it had before (still accepted). */
static void print_methods(void)
{
    for (int i = 0; cl_registry_method_at(i); i++) {
        struct cl_method_about ab, *m = &ab;
        cl_method_describe(cl_registry_method_at(i), &ab);
        printf("%s\n", m->name);
        if (m->alias) {
            printf("%s\n", m->alias);
        }
        if (m->former) {
            printf("%s\n", m->former);
        }
    }
}

static int complete_values(const char *key, const char *scene)
{
    if (strcmp(key, "system") == 0) {
        for (int s = 0; cl_system_factories[s]; s++) {
            printf("%s\n", cl_system_factories[s]->name);
        }
        return 0;
    }
    if (strcmp(key, "integrator.method") == 0 || strcmp(key, "verify.method") == 0 ||
        strcmp(key, "precision.methods") == 0) {
        if (strcmp(key, "verify.method") == 0) {
            printf("auto\n");
        }
        print_methods();
        return 0;
    }
    if (strcmp(key, "precision.controllers") == 0) {
        key = "integrator.controller";
    }
    for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
        size_t g = strlen(k->group);
        int match = g ? strncmp(key, k->group, g) == 0 && key[g] == '.' && strcmp(key + g + 1, k->name) == 0
                      : strcmp(key, k->name) == 0;
        if (!match) {
            continue;
        }
        if (k->type == CL_T_CHOICE && k->choices) {
            print_split(k->choices, "|");
        } else if (k->type == CL_T_BOOL) {
            printf("on\noff\n");
        }
        return 0;
    }
    struct find_key fk = {key, 0, CL_SK_PARAM};
    scene_syskeys(scene, find_syskey, &fk);
    if (fk.found && fk.kind == CL_SK_EFFECT) {
        printf("on\noff\n");
    }
    return 0;
}

int cl_cli_complete(int argc, char **argv)
{
    const char *what = argc > 0 ? argv[0] : "";
    const struct cl_cli_command *c = argc > 1 ? cl_cli_command_find(argv[1]) : NULL;
    if (strcmp(what, "--help") == 0 || strcmp(what, "-h") == 0) {
        cl_cli_help(&cl_cli_command_complete, stdout);
        return 0;
    }
    if (strcmp(what, "commands") == 0) {
        for (int i = 0; cl_cli_commands[i]; i++) {
            if (!cl_cli_commands[i]->hidden) {
                printf("%s\n", cl_cli_commands[i]->name);
            }
        }
    } else if (strcmp(what, "options") == 0 || strcmp(what, "argument") == 0 || strcmp(what, "operands") == 0) {
        if (!c) {
            return cl_cli_usage("complete", "expected a command after options, argument or operands");
        }
        if (strcmp(what, "operands") == 0) {
            print_split(c->operands, " ");
            return 0;
        }
        if (strcmp(what, "options") == 0) {
            printf("--help\n");
        }
        for (const struct cl_cli_option *o = c->options; o && o->flag; o++) {
            if (strcmp(what, "options") == 0) {
                print_split(o->flag, ", ");
                continue;
            }
            for (const char *p = o->flag; argc > 2 && *p;) { /* argument: is argv[2] one of the aliases? */
                size_t n = strcspn(p, ",");
                if (strlen(argv[2]) == n && strncmp(p, argv[2], n) == 0) {
                    if (o->arg) {
                        printf("%s\n", o->arg);
                    }
                    return 0;
                }
                p += n;
                p += strspn(p, ", ");
            }
        }
    } else if (strcmp(what, "keys") == 0) {
        for (const struct cl_key *k = cl_scene_keys; k->group; k++) {
            printf("%s%s%s\n", k->group, k->group[0] ? "." : "", k->name);
        }
        scene_syskeys(argc > 1 ? argv[1] : NULL, print_syskey, NULL);
    } else if (strcmp(what, "values") == 0 && argc > 1) {
        return complete_values(argv[1], argc > 2 ? argv[2] : NULL);
    } else if (strcmp(what, "methods") == 0) {
        print_methods();
    } else if (strcmp(what, "systems") == 0) {
        return complete_values("system", NULL);
    } else if (strcmp(what, "datasets") == 0 && argc > 1) {
        char list[8192];
        struct cl_error e = {CL_OK, ""};
        if (cl_h5_list(argv[1], list, sizeof list, &e) == CL_OK) {
            print_split(list, "\n");
        }
    } else {
        return cl_cli_usage("complete", "expected commands, options CMD, argument CMD OPTION, operands CMD, "
                                        "keys [SCENE], values KEY [SCENE], methods, systems or datasets FILE");
    }
    return 0;
}
