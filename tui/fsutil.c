/* fsutil.c — mkdir -p with a clear message on the component that failed, and the checks that let a long
 * command refuse an output it could not write before its work rather than after. */
#include "fsutil.h"
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../core/atomic_file.h"

int fs_mkdirs(const char *path)
{
    char buf[4096];
    size_t n = strlen(path);
    if (n == 0 || n >= sizeof buf) {
        cli_error("%s: bad directory path", path);
        return -1;
    }
    memcpy(buf, path, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        char c = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            cli_error("%s: cannot create directory: %s", buf, strerror(errno));
            return -1;
        }
        struct stat st;
        if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
            cli_error("%s: exists and is not a directory", buf);
            return -1;
        }
        buf[i] = c;
    }
    return 0;
}

/* The folder part of path ("." for a bare name) into out. */
static void parent_of(const char *path, char *out, size_t cap)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(out, cap, ".");
    else if (slash == path)
        snprintf(out, cap, "/");
    else
        snprintf(out, cap, "%.*s", (int)(slash - path), path);
}

/* 0 when dir is a folder this process can write in; else prints "path: <what>: dir <isnt>" (or why it
 * cannot be written in) and returns -1. */
static int folder_to_write(const char *path, const char *dir, const char *what, const char *isnt)
{
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        cli_error("%s: %s: %s %s", path, what, dir, isnt);
        return -1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        cli_error("%s: cannot write in %s: %s", path, dir, strerror(errno));
        return -1;
    }
    return 0;
}

int fs_file_writable(const char *path)
{
    if (ps_afile_descriptor(path) >= 0) /* written through the descriptor, which the write itself checks */
        return 0;
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        cli_error("%s: cannot write: it is a folder", path);
        return -1;
    }
    char dir[4096];
    parent_of(path, dir, sizeof dir);
    return folder_to_write(path, dir, "cannot write", "is not a folder that exists");
}

int fs_dir_creatable(const char *path)
{
    char buf[4096];
    struct stat st;
    if (!*path || strlen(path) >= sizeof buf) {
        cli_error("%s: bad directory path", path);
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", path);
    /* the nearest part of the path that exists must be a folder this process can write in */
    while (stat(buf, &st) != 0) {
        char up[4096];
        parent_of(buf, up, sizeof up);
        if (strcmp(up, buf) == 0)
            break;
        snprintf(buf, sizeof buf, "%s", up);
    }
    return folder_to_write(path, buf, "cannot create the folder", "is not a folder");
}
