/* cli.c — shared command-line plumbing; the only place core status codes become exit codes. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <time.h>

#include "wrap.h"
#include "../core/atomic_file.h"
#include "../core/segmenter.h"

void cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("peakseg: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_report(const ps_error *e)
{
    cli_error("%s", e->msg[0] ? e->msg : "unknown error");
    return cli_exit_code(e);
}

int cli_exit_code(const ps_error *e)
{
    switch (e->code) {
    case PS_EUSAGE: return EXIT_USAGE;
    case PS_EINPUT: return EXIT_INPUT;
    case PS_OK: return EXIT_OK;
    default: return EXIT_FAIL;
    }
}

const char *cli_input_path(const char *path) { return path && strcmp(path, "-") == 0 ? "/dev/stdin" : path; }

const char *cli_output_path(const char *path, const ps_globals *g, char *buf, size_t cap)
{
    if (path && strcmp(path, "-") == 0)
        path = "/dev/stdout";
    if (!path || g->out == stdout || ps_afile_descriptor(path) != 1)
        return path;
    snprintf(buf, cap, "/dev/fd/%d", fileno(g->out));
    return buf;
}

int cli_is_terminal(const char *path)
{
    /* by the device's major number, without opening it (opening some devices acts: a tape rewinds, a
     * watchdog arms): 4 virtual consoles and serial lines, 5 /dev/tty and the console, 136-143 ptys. A
     * descriptor's path (/dev/stdout, /dev/fd/N) is followed to the device it is open on. */
    struct stat st;
    if (!path || stat(path, &st) != 0 || !S_ISCHR(st.st_mode))
        return 0;
    unsigned maj = major(st.st_rdev);
    return maj == 4 || maj == 5 || (maj >= 136 && maj <= 143);
}

void cli_print_reflowed(FILE *f, void (*emit)(FILE *, const void *), const void *arg)
{
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len); /* the whole text first, to reflow it */
    if (m)
        emit(m, arg);
    if (m && fclose(m) == 0 && text)
        wrap_print(f, text, wrap_width(f));
    else
        emit(f, arg);
    free(text);
}

static void usage_text(FILE *f, const void *arg)
{
    const ps_command *c = arg;
    fprintf(f, "usage: peakseg %s %s", c->name, c->usage);
    if (c->more_help)
        c->more_help(f);
}

/* After a usage error: the synopsis alone (the help up to its first blank line), so the error above it
 * stays in sight, and where the rest is. */
static void synopsis_text(FILE *f, const void *arg)
{
    const ps_command *c = arg;
    const char *end = strstr(c->usage, "\n\n");
    int n = end ? (int)(end - c->usage) + 1 : (int)strlen(c->usage);
    fprintf(f, "usage: peakseg %s %.*s(peakseg %s --help tells more)\n", c->name, n, c->usage, c->name);
}

int cli_usage(const ps_command *c, int to_stdout)
{
    cli_print_reflowed(to_stdout ? stdout : stderr, to_stdout ? usage_text : synopsis_text, c);
    return to_stdout ? EXIT_OK : EXIT_USAGE;
}

double cli_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++)
        if (*s == '"' || *s == '\\')
            fprintf(f, "\\%c", *s);
        else if ((unsigned char)*s < 0x20)
            fprintf(f, "\\u%04x", *s);
        else
            fputc(*s, f);
    fputc('"', f);
}

void cli_json_num(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.6f", x);
    else
        fputs("null", f);
}

int cli_int(const char *opt, const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (!*s || *end || errno || v < lo || v > hi) {
        cli_error("%s: expected an integer in %ld..%ld, got '%s'", opt, lo, hi, s);
        return 0;
    }
    *out = v;
    return 1;
}

int cli_double(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (!*s || *end || errno || !isfinite(v) || v < lo || v > hi) {
        cli_error("%s: expected a number in %g..%g, got '%s'", opt, lo, hi, s);
        return 0;
    }
    *out = v;
    return 1;
}

void cli_args_init(cli_args *a, int argc, char **argv)
{
    a->argc = argc;
    a->argv = argv;
    a->i = 1;
    a->only_pos = 0;
}

const char *cli_next(cli_args *a, int *is_opt)
{
    while (a->i < a->argc) {
        const char *s = a->argv[a->i++];
        if (!a->only_pos && strcmp(s, "--") == 0) {
            a->only_pos = 1;
            continue;
        }
        *is_opt = !a->only_pos && s[0] == '-' && s[1] != '\0';
        return s;
    }
    return NULL;
}

const char *cli_value(cli_args *a, const char *opt)
{
    if (a->i >= a->argc) {
        cli_error("%s needs a value", opt);
        return NULL;
    }
    return a->argv[a->i++];
}

int cli_reader(const char *v, ps_reader *r)
{
    if (strcmp(v, "auto") == 0)
        *r = PS_READER_AUTO;
    else if (strcmp(v, "native") == 0)
        *r = PS_READER_NATIVE;
    else if (strcmp(v, "openmesh") == 0)
        *r = PS_READER_OPENMESH;
    else {
        cli_error("--reader: expected auto, native or openmesh, got '%s'", v);
        return 0;
    }
    return 1;
}

int cli_seg_option(cli_args *a, const char *s, ps_seg_params *p)
{
    const char *v;
    long n;
    if (strcmp(s, "--context") == 0) {
        p->context = 1;
        return 1;
    }
    if (strcmp(s, "--prior-weight") == 0) {
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 100, &p->prior_weight))
            return -1;
        return 1;
    }
    if (strcmp(s, "--self-prior") == 0) {
        p->self_prior = 1;
        return 1;
    }
    if (strcmp(s, "--patches") == 0) {
        if (!(v = cli_value(a, s)) || !cli_int(s, v, 2, 100000, &n))
            return -1;
        p->patches = (size_t)n;
    } else if (strcmp(s, "--iters") == 0) {
        if (!(v = cli_value(a, s)) || !cli_int(s, v, 0, 50, &n))
            return -1;
        p->iters = (int)n;
    } else if (strcmp(s, "--nets") == 0) { /* networks averaged: the alternating one and fresh ones */
        if (!(v = cli_value(a, s)) || !cli_int(s, v, 1, PS_TRAIN_NETS, &n))
            return -1;
        p->nets = (int)n;
    } else if (strcmp(s, "--preset") == 0) { /* named sets of the options below; later options override */
        if (!(v = cli_value(a, s)))
            return -1;
        if (strcmp(v, "psb") == 0) {
            /* the engine side of the best configuration measured on the 13 PSB categories (BENCHMARKS.md,
             * nineteenth session: test 0.1018 with the benchmark's labelling, 0.1071 without the folds) */
            p->nets = 4, p->prior_weight = 10, p->face_gamma = 2, p->split_crease = 12 * M_PI / 180;
            p->feat.sdf_clip = 0.01, p->feat.gc_scale = 0.05, p->tune_folds = 3;
        } else if (strcmp(v, "default") == 0) {
            int threads = p->threads;
            ps_seg_params_default(p);
            p->threads = threads;
        } else {
            cli_error("--preset: expected psb or default, got '%s'", v);
            return -1;
        }
    } else if (strcmp(s, "--tune-folds") == 0) { /* after training: the clean-up tuned on F folds, adopted */
        if (!(v = cli_value(a, s)) || !cli_int(s, v, 0, PS_MAX_FOLDS, &n))
            return -1;
        if (n == 1) {
            cli_error("--tune-folds: 0 (off) or 2 to %d folds, got 1", PS_MAX_FOLDS);
            return -1;
        }
        p->tune_folds = (int)n;
    } else if (strcmp(s, "--seed") == 0) { /* the networks' initialisation and shuffling */
        if (!(v = cli_value(a, s)) || !cli_int(s, v, 0, 2147483647L, &n))
            return -1;
        p->mlp.seed = (uint64_t)n;
    } else if (strcmp(s, "--epochs") == 0) {
        if (!(v = cli_value(a, s)) || !cli_int(s, v, 1, 10000, &n))
            return -1;
        p->mlp.epochs = (int)n;
    } else if (strcmp(s, "--lambda") == 0) {
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 1000, &p->lambda))
            return -1;
    } else if (strcmp(s, "--weights") == 0) { /* AGD,SDF,GC[,ANISO[,TUBE]] scales before clustering and learning */
        double w[PS_N_DESCRIPTORS] = {0, 0, 0, PS_ANISO_WEIGHT, 0};
        char *end;
        if (!(v = cli_value(a, s)))
            return -1;
        const char *q = v;
        for (int i = 0; i < PS_N_DESCRIPTORS; i++) {
            errno = 0;
            w[i] = strtod(q, &end);
            /* the fourth and fifth (the anisotropy, the tube) may be left out: they keep their defaults */
            int last = *end == 0 && i >= 2;
            if (end == q || errno || !(w[i] >= 0 && w[i] <= 100) ||
                (!last && (i == PS_N_DESCRIPTORS - 1 || *end != ','))) {
                cli_error("--weights: expected AGD,SDF,GC[,ANISO[,TUBE]] (numbers in 0..100), got '%s'", v);
                return -1;
            }
            if (last)
                break;
            q = end + 1;
        }
        memcpy(p->weight, w, sizeof w);
    } else if (strcmp(s, "--rep") == 0) { /* a patch's feature: the face closest to its mean, or the mean */
        if (!(v = cli_value(a, s)))
            return -1;
        if (strcmp(v, "closest") == 0)
            p->rep = PS_REP_CLOSEST_TO_MEAN;
        else if (strcmp(v, "mean") == 0)
            p->rep = PS_REP_AREA_MEAN;
        else {
            cli_error("--rep: expected closest or mean, got '%s'", v);
            return -1;
        }
    } else if (strcmp(s, "--min-segment") == 0) { /* share of the area under which pieces are merged */
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 0.5, &p->min_segment))
            return -1;
    } else if (strcmp(s, "--merge-flat") == 0) { /* degrees: borders less concave than this join */
        double deg;
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 90, &deg))
            return -1;
        p->merge_flat = deg * M_PI / 180;
    } else if (strcmp(s, "--split-crease") == 0) { /* degrees: closed loops of sharper concave edges cut */
        double deg;
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 180, &deg))
            return -1;
        p->split_crease = deg * M_PI / 180;
    } else if (strcmp(s, "--gc-scale") == 0) { /* disc radius, share of sqrt(area), GC is averaged over */
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 0.5, &p->feat.gc_scale))
            return -1;
    } else if (strcmp(s, "--sdf-clip") == 0) { /* share of the area clipped at each end of SDF's range */
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 0.49, &p->feat.sdf_clip))
            return -1;
    } else if (strcmp(s, "--gamma") == 0) {
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 1000, &p->gamma))
            return -1;
    } else if (strcmp(s, "--segment-price") == 0) { /* segmentation's price per patch-level segment */
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 1e6, &p->seg_price))
            return -1;
    } else if (strcmp(s, "--face-gamma") == 0) { /* smoothness of segmentation's face-level cut */
        if (!(v = cli_value(a, s)) || !cli_double(s, v, 0, 1000, &p->face_gamma))
            return -1;
    } else {
        return 0;
    }
    return 1;
}

int cli_seg_check(const ps_seg_params *p)
{
    long all = (long)p->nets * (1 + p->tune_folds);
    if (p->tune_folds && all > PS_MAX_NETS) {
        cli_error("--tune-folds %d with --nets %d: the model would hold %ld networks, at most %d", p->tune_folds, p->nets,
                  all, PS_MAX_NETS);
        return 0;
    }
    return 1;
}
