/* command.h — one entry per peakseg subcommand (tmux's cmd_entry): each cmd_*.c file exports one, and
 * main.c only walks the table. --help text and usage come from the same entry. */
#ifndef PS_COMMAND_H
#define PS_COMMAND_H

#include <stdio.h>

typedef struct ps_globals {
    int quiet;
    int threads;
    int progress; /* stderr is a terminal and not quiet */
    FILE *out;    /* the command's output (tables, JSON, TSV, pictures): the process's stdout, while fd 1 is
                   * pointed at stderr so that what a library prints cannot mix into it (main.c) */
} ps_globals;

typedef struct ps_command {
    const char *name;
    const char *summary;
    const char *usage; /* full help text after the "usage: peakseg NAME" line */
    int (*run)(int argc, char **argv, const ps_globals *g); /* argv[0] is the command name; returns an exit code */
    void (*more_help)(FILE *f); /* help text kept with the code it documents (key tables), or NULL */
} ps_command;

extern const ps_command cmd_info, cmd_features, cmd_demo_data, cmd_render, cmd_eval, cmd_train, cmd_segment, cmd_bench, cmd_label;

/* Exit codes: the contract of every command. */
enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_INPUT = 3 };

#endif
