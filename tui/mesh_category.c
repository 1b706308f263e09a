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

/* A layout that tells a mesh's category: key() writes the category of path into buf (a PSB category's
 * name; a COSEG set's folder, "" for a bare shapes/) and returns 1, or returns 0 when path is not laid out
 * so. The message shows a key's last component. */
typedef struct layout {
    const char *kind, *hint;
    int (*key)(const char *path, char *buf, size_t cap);
} layout;

static int psb_key(const char *path, char *buf, size_t cap)
{
    const psb_category *c = psb_category_of_id(mesh_psb_id(path));
    return c && snprintf(buf, cap, "%s", c->name) >= 0;
}

static int coseg_key(const char *path, char *buf, size_t cap)
{
    const char *b = strrchr(path, '/');
    if (!b || b - path < 6 || strncmp(b - 6, "shapes", 6) != 0 || (b - 6 > path && b[-7] != '/'))
        return 0;
    snprintf(buf, cap, "%.*s", b - 6 > path ? (int)(b - 7 - path) : 0, path);
    return 1;
}

static const layout layouts[] = {
    {"PSB categories by their ids",
     "keep one category's meshes (from a PSB tree, --category NAME), or give --category all to take them all as "
     "one (a dataset of your own in the PSB layout, whatever its ids)",
     psb_key},
    {"COSEG sets", "give one set's folder, or --category all to take them all as one", coseg_key},
};

enum { SHOWN = 4, KEY_MAX = 4200 };

/* Prints the refusal for a list whose meshes first[0..n) (indices into l) are each the first of their
 * category in layout L. */
static void refuse(const char *cmd, const mesh_list *l, const size_t *first, size_t n, const layout *L)
{
    char buf[2048], key[KEY_MAX];
    size_t len = 0;
    for (size_t c = 0; c < n && c < SHOWN; c++) {
        const char *p = l->path[first[c]], *base = strrchr(p, '/'), *kb;
        L->key(p, key, sizeof key);
        kb = strrchr(key, '/');
        len += (size_t)snprintf(buf + len, sizeof buf - len, "%s%s: %s", c ? ", " : "",
                                kb ? kb + 1 : key[0] ? key : ".", base ? base + 1 : p);
        if (len >= sizeof buf)
            len = sizeof buf - 1;
    }
    if (n > SHOWN)
        snprintf(buf + len, sizeof buf - len, ", and %zu more", n - SHOWN);
    cli_error("%s: these meshes are of %zu %s (%s), and a model is made for one category: %s", cmd, n, L->kind, buf,
              L->hint);
}

/* EXIT_OK when l holds one category as far as its paths tell, else prints why and returns EXIT_USAGE. */
static int one_category(const mesh_list *l, const char *cmd)
{
    size_t *first = malloc((l->n + 1) * sizeof *first);
    if (!first) {
        cli_error("out of memory");
        return EXIT_FAIL;
    }
    int rc = EXIT_OK;
    for (size_t q = 0; rc == EXIT_OK && q < sizeof layouts / sizeof *layouts; q++) {
        const layout *L = &layouts[q];
        size_t n = 0; /* the first mesh of each category met */
        char ki[KEY_MAX], kj[KEY_MAX];
        for (size_t i = 0; i < l->n; i++) {
            if (!L->key(l->path[i], ki, sizeof ki))
                continue;
            size_t j = 0;
            while (j < n && (L->key(l->path[first[j]], kj, sizeof kj), strcmp(ki, kj) != 0))
                j++;
            if (j == n)
                first[n++] = i;
        }
        if (n > 1) {
            refuse(cmd, l, first, n, L);
            rc = EXIT_USAGE;
        }
    }
    free(first);
    return rc;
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
