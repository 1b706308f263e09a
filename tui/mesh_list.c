/* mesh_list.c — folder expansion for train / segment / label. */
#include "mesh_list.h"
#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../core/io/mesh_load.h"

static int push(mesh_list *l, const char *p)
{
    char **np = realloc(l->path, (l->n + 1) * sizeof *np);
    if (!np)
        return -1;
    l->path = np;
    l->path[l->n] = strdup(p);
    return l->path[l->n++] ? 0 : -1;
}

static int numeric_stem(const char *p, long *v)
{
    const char *b = strrchr(p, '/');
    b = b ? b + 1 : p;
    char *end;
    *v = strtol(b, &end, 10);
    return end != b && *end == '.';
}

static int by_name(const void *a, const void *b)
{
    const char *x = *(char *const *)a, *y = *(char *const *)b;
    long u, v;
    if (numeric_stem(x, &u) && numeric_stem(y, &v) && u != v)
        return u < v ? -1 : 1;
    return strcmp(x, y);
}

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int add_dir(mesh_list *l, const char *dir)
{
    char sub[4096];
    const char *use = dir;
    snprintf(sub, sizeof sub, "%s/data/off", dir); /* PSB */
    if (is_dir(sub))
        use = sub;
    else {
        snprintf(sub, sizeof sub, "%s/shapes", dir); /* COSEG */
        if (is_dir(sub))
            use = sub;
    }
    DIR *d = opendir(use);
    if (!d) {
        cli_error("%s: cannot read the folder: %s", use, strerror(errno));
        return -1;
    }
    size_t first = l->n;
    struct dirent *de;
    while ((de = readdir(d))) {
        if (de->d_name[0] == '.' || ps_format_from_path(de->d_name) == PS_FMT_UNKNOWN)
            continue;
        char p[4096 + 256];
        snprintf(p, sizeof p, "%s/%s", use, de->d_name);
        if (push(l, p)) {
            closedir(d);
            cli_error("out of memory");
            return -1;
        }
    }
    closedir(d);
    if (l->n == first) {
        cli_error("%s: no mesh files (.off, .obj, .ply, .stl) in the folder", use);
        return -1;
    }
    qsort(l->path + first, l->n - first, sizeof *l->path, by_name);
    return 0;
}

int mesh_list_expand(char **args, size_t nargs, mesh_list *out)
{
    out->path = NULL, out->n = 0;
    for (size_t i = 0; i < nargs; i++) {
        int rc = is_dir(args[i]) ? add_dir(out, args[i]) : push(out, args[i]);
        if (rc) {
            mesh_list_free(out);
            return -1;
        }
    }
    return 0;
}

void mesh_list_free(mesh_list *l)
{
    for (size_t i = 0; i < l->n; i++)
        free(l->path[i]);
    free(l->path);
    l->path = NULL, l->n = 0;
}

void mesh_list_stem(const char *path, char *out, size_t cap)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(out, cap, "%s", b);
    char *dot = strrchr(out, '.');
    if (dot && dot != out)
        *dot = 0;
}

typedef struct stem_at {
    char stem[256];
    size_t i;
} stem_at;

static int by_stem(const void *a, const void *b)
{
    const stem_at *x = a, *y = b;
    int c = strcmp(x->stem, y->stem);
    return c ? c : (x->i > y->i) - (x->i < y->i);
}

int mesh_list_unique_stems(const mesh_list *l, const char *dir)
{
    stem_at *s = malloc((l->n + 1) * sizeof *s);
    if (!s) {
        cli_error("out of memory");
        return -1;
    }
    for (size_t i = 0; i < l->n; i++)
        mesh_list_stem(l->path[i], s[i].stem, sizeof s[i].stem), s[i].i = i;
    qsort(s, l->n, sizeof *s, by_stem);
    int rc = 0;
    for (size_t i = 1; i < l->n && !rc; i++)
        if (strcmp(s[i].stem, s[i - 1].stem) == 0) {
            cli_error("%s and %s would both write %s/%s.seg; give meshes whose names differ", l->path[s[i - 1].i],
                      l->path[s[i].i], dir, s[i].stem);
            rc = -1;
        }
    free(s);
    return rc;
}
