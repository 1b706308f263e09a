/* png.c — finds and opens the plugin: $PEAKSEG_PLUGIN_DIR, then next to the executable, then the build
 * tree's render/ and an installed lib/peakseg/ relative to it. The handle is opened once and kept: a
 * process-wide cache of a read-only library, the one piece of static state in render/. */
#include "png.h"
#include "../core/atomic_file.h"

#include <dlfcn.h>
#include <stdint.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PLUGIN "peakseg-png.so"

typedef int (*write_fn)(const char *, int, int, const unsigned char *, char *, size_t);
typedef int (*read_fn)(const char *, int *, int *, unsigned char **, char *, size_t);

static void *handle;
static char loaded[PATH_MAX + 64];

static int load(ps_error *err)
{
    if (handle)
        return 0;
    char exe[PATH_MAX], dir[PATH_MAX], cand[5][PATH_MAX + 64];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    exe[n > 0 ? n : 0] = 0;
    snprintf(dir, sizeof dir, "%s", exe);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = 0;
    int nc = 0;
    const char *env = getenv("PEAKSEG_PLUGIN_DIR");
    if (env && *env)
        snprintf(cand[nc++], sizeof cand[0], "%.4000s/%s", env, PLUGIN);
    snprintf(cand[nc++], sizeof cand[0], "%.4000s/%s", dir, PLUGIN);
    snprintf(cand[nc++], sizeof cand[0], "%.4000s/../render/%s", dir, PLUGIN);
    snprintf(cand[nc++], sizeof cand[0], "%.4000s/../lib/peakseg/%s", dir, PLUGIN);
    snprintf(cand[nc++], sizeof cand[0], "%.4000s/../lib/x86_64-linux-gnu/peakseg/%s", dir, PLUGIN);
    const char *why = "not found";
    for (int i = 0; i < nc; i++) {
        if (access(cand[i], R_OK) != 0)
            continue;
        handle = dlopen(cand[i], RTLD_NOW | RTLD_LOCAL);
        if (handle) {
            snprintf(loaded, sizeof loaded, "%.4100s", cand[i]);
            return 0;
        }
        why = dlerror();
    }
    return ps_fail(err, PS_EFAIL, "cannot load the PNG plugin %s (%s; set PEAKSEG_PLUGIN_DIR)", PLUGIN, why ? why : "?");
}

const char *ps_png_plugin_path(void) { return loaded; }

/* Copies the finished PNG at src into path, a device or pipe, and removes src. */
static int copy_into(const char *src, const char *path, ps_error *err)
{
    FILE *in = fopen(src, "rb");
    ps_afile out;
    int rc = in ? ps_afile_open(&out, path, err) : ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
    char buf[65536];
    size_t n;
    while (rc == PS_OK && (n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out.f) != n)
            break;
    if (rc == PS_OK)
        rc = ferror(in) ? (ps_afile_abort(&out), ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno)))
                        : ps_afile_commit(&out, err);
    if (in)
        fclose(in);
    unlink(src);
    return rc;
}

int ps_png_write(const ps_image *img, const char *path, ps_error *err)
{
    int rc = load(err);
    if (rc)
        return rc;
    write_fn w = (write_fn)(uintptr_t)dlsym(handle, "ps_plugin_png_write");
    if (!w)
        return ps_fail(err, PS_EFAIL, "%s: the PNG plugin lacks ps_plugin_png_write", loaded);
    /* the plugin writes to a path: to a fresh file next to the destination, renamed over it once complete
     * (ps_afile's rules); for a device or pipe, to a fresh file in $TMPDIR, then copied in */
    char dest[4096], tmp[4160], msg[512] = "";
    int in_place, mode;
    if ((rc = ps_afile_reserve(path, ".png", &in_place, dest, sizeof dest, tmp, sizeof tmp, &mode, err)))
        return rc;
    if (in_place) {
        const char *dir = getenv("TMPDIR");
        snprintf(tmp, sizeof tmp, "%s/peakseg-XXXXXX.png", dir && *dir ? dir : "/tmp");
        int fd = mkstemps(tmp, 4);
        if (fd < 0)
            return ps_fail(err, PS_EFAIL, "%s: cannot write: no temporary file in %s: %s", path, dir && *dir ? dir : "/tmp",
                           strerror(errno));
        close(fd);
    }
    int slot = ps_afile_list_pending(tmp); /* so a Ctrl-C meanwhile removes it */
    if (w(tmp, img->w, img->h, img->rgb, msg, sizeof msg) != 0) {
        unlink(tmp);
        rc = ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, msg);
    } else if (in_place) {
        rc = copy_into(tmp, path, err);
    } else {
        FILE *f = fopen(tmp, "rb+");
        int ok = f != NULL;
        if (f) { /* durable before the rename, like every other output */
            ok = fflush(f) == 0 && fsync(fileno(f)) == 0 && (mode < 0 || fchmod(fileno(f), (mode_t)mode) == 0);
            ok = fclose(f) == 0 && ok;
        }
        if (!ok || rename(tmp, dest) != 0) {
            int e = errno;
            unlink(tmp);
            rc = ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(e));
        }
    }
    ps_afile_unlist(slot);
    return rc;
}

int ps_png_read(const char *path, ps_image *img, ps_error *err)
{
    img->rgb = NULL;
    img->w = img->h = 0;
    int rc = load(err);
    if (rc)
        return rc;
    read_fn r = (read_fn)(uintptr_t)dlsym(handle, "ps_plugin_png_read");
    if (!r)
        return ps_fail(err, PS_EFAIL, "%s: the PNG plugin lacks ps_plugin_png_read", loaded);
    char msg[512] = "";
    if (r(path, &img->w, &img->h, &img->rgb, msg, sizeof msg) != 0)
        return ps_fail(err, PS_EINPUT, "%s: cannot read the image: %s", path, msg);
    return PS_OK;
}
