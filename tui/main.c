/* main.c — global options (-q, --threads, --version, --help) and dispatch to the command table. */
#include "cli.h"
#include "command.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "../core/atomic_file.h"
#include "../core/parallel.h"

#ifndef PEAKSEG_VERSION
#define PEAKSEG_VERSION "unknown"
#endif

static const ps_command *const commands[] = {&cmd_info, &cmd_features, &cmd_demo_data, &cmd_render, &cmd_eval, &cmd_train, &cmd_segment, &cmd_bench, &cmd_label};
static const size_t ncommands = sizeof commands / sizeof commands[0];

static void help_text(FILE *f, const void *unused)
{
    (void)unused;
    fprintf(f, "peakseg %s — semi-supervised 3D mesh segmentation by soft density peaks\n\n"
               "usage: peakseg [-q] [--threads N] COMMAND [ARGS...]\n\ncommands:\n",
            PEAKSEG_VERSION);
    for (size_t i = 0; i < ncommands; i++)
        fprintf(f, "  %-12s %s\n", commands[i]->name, commands[i]->summary);
    fprintf(f, "\nglobal options:\n"
               "  -q, --quiet     no progress or notes on stderr\n"
               "  --threads N     worker threads (default: all CPUs; results do not depend on N)\n"
               "  --version       print the version\n"
               "  -h, --help      this help; 'peakseg COMMAND --help' for a command\n\n"
               "exit codes: 0 ok, 1 failure, 2 usage error, 3 bad input\n");
}

static void help(FILE *f) /* reflowed to the terminal, as every command's */
{
    cli_print_reflowed(f, help_text, NULL);
}

/* Ctrl-C, a kill or a dropped link during a command: its temporary files go, then the signal takes its
 * default course (the exit status says which). The workstation installs its own handlers, which end its
 * loop and save. */
static void on_fatal_signal(int sig)
{
    ps_afile_remove_pending();
    raise(sig); /* SA_RESETHAND put the default back */
}

static void remove_temporaries_on_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal_signal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction old;
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN) /* nohup's SIGHUP stays ignored */
            sigaction(sigs[i], &sa, NULL);
    }
}

/* The commands that run the engine write their output through a descriptor of their own, and fd 1 points at
 * stderr while they run (at /dev/null under -q), so that a library printing on stdout cannot mix into their
 * table or JSON: METIS prints "Cannot bisect a graph with 0 vertices!" with printf when a small uneven mesh
 * leaves it empty parts. Paths naming stdout are mapped to that descriptor (cli_output_path). Where this
 * cannot be arranged (fd 1 or 2 closed), the output is plain stdout. The workstation keeps its terminal
 * apart itself (label/term_io.c). */
static FILE *own_output(int quiet)
{
    int fd = fcntl(1, F_DUPFD_CLOEXEC, 3);
    if (fd < 0)
        return stdout;
    FILE *f = fdopen(fd, "w");
    int sink = quiet ? open("/dev/null", O_WRONLY | O_CLOEXEC) : 2;
    if (!f || sink < 0 || (fflush(stdout), dup2(sink, 1)) < 0) {
        f ? fclose(f) : close(fd);
        if (quiet && sink >= 0)
            close(sink);
        return stdout;
    }
    if (quiet)
        close(sink);
    return f;
}

int main(int argc, char **argv)
{
    remove_temporaries_on_signals();
    ps_globals g = {0, ps_default_threads(), 0, stdout};
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-q") == 0 || strcmp(a, "--quiet") == 0) {
            g.quiet = 1;
        } else if (strcmp(a, "--threads") == 0 || strncmp(a, "--threads=", 10) == 0) {
            const char *v = a[9] == '=' ? a + 10 : (i + 1 < argc ? argv[++i] : NULL);
            long n;
            if (!v) {
                cli_error("--threads needs a value");
                return EXIT_USAGE;
            }
            if (!cli_int("--threads", v, 1, 64, &n))
                return EXIT_USAGE;
            g.threads = (int)n;
        } else if (strcmp(a, "--version") == 0) {
            printf("peakseg %s\n", PEAKSEG_VERSION);
            return EXIT_OK;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            help(stdout);
            return EXIT_OK;
        } else {
            cli_error("unknown option '%s' (see peakseg --help)", a);
            return EXIT_USAGE;
        }
    }
    if (i >= argc) {
        help(stderr);
        return EXIT_USAGE;
    }
    g.progress = !g.quiet && isatty(2);
    for (size_t c = 0; c < ncommands; c++)
        if (strcmp(argv[i], commands[c]->name) == 0) {
            for (int k = i + 1; k < argc; k++) {
                if (strcmp(argv[k], "--") == 0)
                    break;
                if (strcmp(argv[k], "-h") == 0 || strcmp(argv[k], "--help") == 0)
                    return cli_usage(commands[c], 1);
            }
            if (commands[c] == &cmd_train || commands[c] == &cmd_segment || commands[c] == &cmd_bench)
                g.out = own_output(g.quiet); /* the commands that run METIS; the workstation guards its own */
            return commands[c]->run(argc - i, argv + i, &g);
        }
    cli_error("unknown command '%s' (see peakseg --help)", argv[i]);
    return EXIT_USAGE;
}
