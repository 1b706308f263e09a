/* mesh_category.c — see mesh_category.h. Categories are read off the paths only, never off the shapes:
 * two categories can look alike to any descriptor, and a refusal on a guess would stop a real dataset. */
#include "mesh_category.h"
#include "cli.h"
#include "command.h"
#include "psb_categories.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int mesh_psb_id(const char *path)
{
    const char *b = strrchr(path, '/');
    if (!b || b - path < 8 || strncmp(b - 8, "data/off", 8) != 0 || (b - 8 > path && b[-9] != '/'))
        return -1;
    char *end;
    long id = strtol(b + 1, &end, 10);
    if (end == b + 1 || *end != '.' || b[1] < '0' || b[1] > '9' || id < 1 || id > 100000)
        return -1;
    return (int)id;
}

/* The length of the COSEG set folder of path (.../<set>/shapes/<n>.ext: the part before "/shapes/"),
 * 0 for a bare shapes/<n>.ext, or -1 when path is not laid out so. */
static long coseg_set_len(const char *path)
{
    const char *b = strrchr(path, '/');
    if (!b || b - path < 6 || strncmp(b - 6, "shapes", 6) != 0)
        return -1;
    if (b - 6 == path)
        return 0;
    return b[-7] == '/' ? (long)(b - 7 - path) : -1;
}

enum { SHOWN = 4 };

/* Prints the refusal for a list whose meshes first[0..n) (indices into l) are each the first of their
 * category, described by what(i). */
static void refuse(const char *cmd, const mesh_list *l, const size_t *first, size_t n, const char *kind,
                   const char *(*what)(const char *, char *, size_t), const char *hint)
{
    char buf[2048], name[512];
    size_t len = 0;
    for (size_t c = 0; c < n && c < SHOWN; c++) {
        const char *p = l->path[first[c]], *base = strrchr(p, '/');
        len += (size_t)snprintf(buf + len, sizeof buf - len, "%s%s: %s", c ? ", " : "", what(p, name, sizeof name),
                                base ? base + 1 : p);
        if (len >= sizeof buf)
            len = sizeof buf - 1;
    }
    if (n > SHOWN)
        snprintf(buf + len, sizeof buf - len, ", and %zu more", n - SHOWN);
    cli_error("%s: these meshes are of %zu %s (%s), and a model is made for one category: %s", cmd, n, kind, buf, hint);
}

static const char *psb_what(const char *p, char *buf, size_t cap)
{
    const psb_category *c = psb_category_of_id(mesh_psb_id(p));
    snprintf(buf, cap, "%s", c ? c->name : "?");
    return buf;
}

static const char *coseg_what(const char *p, char *buf, size_t cap)
{
    long n = coseg_set_len(p);
    if (n <= 0)
        snprintf(buf, cap, ".");
    else {
        const char *s = p + n;
        while (s > p && s[-1] != '/')
            s--;
        snprintf(buf, cap, "%.*s", (int)(p + n - s), s);
    }
    return buf;
}

/* EXIT_OK when l holds one category as far as its paths tell, else prints why and returns EXIT_USAGE. */
static int one_category(const mesh_list *l, const char *cmd)
{
    size_t *first = malloc((l->n + 1) * sizeof *first);
    if (!first) {
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    /* PSB categories by id */
    size_t n = 0;
    for (size_t i = 0; i < l->n; i++) {
        const psb_category *c = psb_category_of_id(mesh_psb_id(l->path[i]));
        if (!c)
            continue;
        size_t j = 0;
        while (j < n && psb_category_of_id(mesh_psb_id(l->path[first[j]])) != c)
            j++;
        if (j == n)
            first[n++] = i;
    }
    if (n > 1) {
        refuse(cmd, l, first, n, "PSB categories by their ids", psb_what,
               "keep one category's meshes (from a PSB tree, --category NAME), or give --category all to take "
               "them all as one (a dataset of your own in the PSB layout, whatever its ids)");
        free(first);
        return EXIT_USAGE;
    }
    /* COSEG sets by folder */
    n = 0;
    for (size_t i = 0; i < l->n; i++) {
        long len = coseg_set_len(l->path[i]);
        if (len < 0)
            continue;
        size_t j = 0;
        while (j < n) {
            const char *q = l->path[first[j]];
            if (coseg_set_len(q) == len && strncmp(q, l->path[i], (size_t)len) == 0)
                break;
            j++;
        }
        if (j == n)
            first[n++] = i;
    }
    if (n > 1) {
        refuse(cmd, l, first, n, "COSEG sets", coseg_what,
               "give one set's folder, or --category all to take them all as one");
        free(first);
        return EXIT_USAGE;
    }
    free(first);
    return EXIT_OK;
}

/* The meshes of PSB category c in the tree root: data/off/<id>.off for its 20 ids, those present. */
static int psb_category_meshes(const char *root, const psb_category *c, mesh_list *out)
{
    char **files = calloc(21, sizeof *files);
    size_t nf = 0;
    if (!files) {
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    for (int id = c->first; id < c->first + 20; id++) {
        char path[4200];
        snprintf(path, sizeof path, "%.4000s/data/off/%d.off", root, id);
        if (access(path, R_OK) == 0 && !(files[nf++] = strdup(path))) {
            out->path = files, out->n = nf - 1;
            mesh_list_free(out);
            cli_error("out of memory");
            return EXIT_FAIL;
        }
    }
    if (!nf) {
        cli_error("%s: no meshes of %s (expected data/off/%d.off ... %d.off)", root, c->name, c->first, c->first + 19);
        free(files);
        return EXIT_INPUT;
    }
    out->path = files, out->n = nf;
    return EXIT_OK;
}

int mesh_list_category(char **args, size_t nargs, const char *category, const char *cmd, mesh_list *out)
{
    out->path = NULL, out->n = 0;
    if (category && strcmp(category, "all") != 0) {
        const psb_category *c = psb_category_find(category);
        if (!c) {
            cli_error("--category: no PSB category '%s' (Human, Cup, Glasses, Airplane, Ant, Chair, ...; or all)",
                      category);
            return EXIT_USAGE;
        }
        if (nargs != 1) {
            cli_error("--category needs the PSB folder (the one holding data/off) as its one argument");
            return EXIT_USAGE;
        }
        return psb_category_meshes(args[0], c, out);
    }
    if (mesh_list_expand(args, nargs, out))
        return EXIT_INPUT;
    int rc = category ? EXIT_OK : one_category(out, cmd);
    if (rc)
        mesh_list_free(out);
    return rc;
}
