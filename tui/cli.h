/* cli.h — what every command shares: error printing ("peakseg: FILE:LINE: what"), mapping core status
 * codes to exit codes, strict number parsing for option values, and a small getopt-like walker. */
#ifndef PS_CLI_H
#define PS_CLI_H

#include <stddef.h>

#include "../core/io/mesh_load.h"
#include "../core/ps_error.h"
#include "command.h"

/* Prints "peakseg: <msg>" to stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Prints the core error and returns the matching exit code. */
int cli_report(const ps_error *e);
/* The exit code for a core error: EXIT_USAGE, EXIT_INPUT or EXIT_FAIL (EXIT_OK for none). */
int cli_exit_code(const ps_error *e);

/* An output path as given, "-" as /dev/stdout (the Unix convention), and where it names the process's
 * stdout (/dev/stdout, /dev/fd/1, /proc/self/fd/1) while main.c has moved it (g->out), the path of
 * g->out's descriptor, in buf. */
const char *cli_output_path(const char *path, const ps_globals *g, char *buf, size_t cap);
/* An input path as given, "-" as /dev/stdin. */
const char *cli_input_path(const char *path);

/* Whether path is a terminal (a tty device, or a descriptor open on one, as /dev/stdout is when nothing
 * redirects it): binary output there (a model, a PNG) only garbles the screen, so it is refused. */
int cli_is_terminal(const char *path);

/* Seconds on the monotonic clock, for the times commands report. */
double cli_seconds(void);

/* A JSON string (escaped) and a score (%.6f; null for NaN or infinity, which JSON lacks). */
void cli_json_str(FILE *f, const char *s);
void cli_json_num(FILE *f, double x);

/* Writes what emit(m, arg) writes to f, reflowed to f's terminal width (wrap.h: a pipe gets it verbatim). */
void cli_print_reflowed(FILE *f, void (*emit)(FILE *, const void *), const void *arg);

/* Prints the command's help and returns EXIT_OK (to stdout, for --help), or its synopsis alone and
 * EXIT_USAGE (to stderr, after a usage error); reflowed to the terminal. */
int cli_usage(const ps_command *c, int to_stdout);

/* Parse an integer / double option value strictly (whole string, in range); on failure prints a
 * usage error naming opt and returns 0. */
int cli_int(const char *opt, const char *s, long lo, long hi, long *out);
int cli_double(const char *opt, const char *s, double lo, double hi, double *out);

/* Parses a --reader value (auto, native, openmesh); prints an error and returns 0 otherwise. */
int cli_reader(const char *v, ps_reader *r);

/* The engine's options shared by train, label and bench: --patches N, --iters N, --epochs N, --nets N,
 * --seed N, --lambda X, --gamma X, --face-gamma X, --weights A,S,G[,T[,U]], --rep closest|mean,
 * --min-segment X, --split-crease DEG, --sdf-clip Q, --gc-scale R, --prior-weight X, --tune-folds F,
 * --preset psb|default, --context, --self-prior and the rest cli.c names. Returns 1 if opt was one of them
 * (its value consumed from a), 0 if not, -1 on a bad value (message printed). */
struct ps_seg_params;
struct cli_args;
int cli_seg_option(struct cli_args *a, const char *opt, struct ps_seg_params *p);
/* The combinations of engine options one option's range cannot catch (the networks --tune-folds adds to
 * --nets'); prints the message and returns 0 when they do not fit. */
int cli_seg_check(const struct ps_seg_params *p);

/* Walks argv: returns the index of the next positional/option, handling "--" */
typedef struct cli_args {
    int argc, i;
    char **argv;
    int only_pos; /* after "--" */
} cli_args;

void cli_args_init(cli_args *a, int argc, char **argv);
/* Next argument or NULL at the end. *is_opt says whether it is an option ("-x", "--xx"). */
const char *cli_next(cli_args *a, int *is_opt);
/* The value of the option just returned (next argv element), or NULL with an error printed. */
const char *cli_value(cli_args *a, const char *opt);

#endif
