/* atomic_file.c — temporary file, fsync, rename: nothing half written survives a failure or a kill. The
 * temporary name is created with O_EXCL, so a link planted under it (in /tmp, say) is never written
 * through; a device or pipe is written in place, as a shell redirection would. Its one process-wide state
 * is the list of temporaries open now, for signal handlers, and a counter that keeps their names apart. */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The temporaries open now, for ps_afile_remove_pending: state 0 free, 1 being written, 2 listed. A slot's
 * path is complete before its state says 2, and the state goes back to 0 only after the rename or
 * unlink, so a handler removes at worst a name that is already gone. */
enum { PENDING = 64 };
static char pending_path[PENDING][4160];
static atomic_int pending_state[PENDING];

static int pending_add(const char *tmp)
{
    for (int i = 0; i < PENDING; i++) {
        int free_slot = 0;
        if (atomic_compare_exchange_strong(&pending_state[i], &free_slot, 1)) {
            snprintf(pending_path[i], sizeof pending_path[i], "%s", tmp);
            atomic_store(&pending_state[i], 2);
            return i;
        }
    }
    return -1;
}

static void pending_drop(int slot)
{
    if (slot >= 0)
        atomic_store(&pending_state[slot], 0);
}

int ps_afile_list_pending(const char *tmp) { return pending_add(tmp); }
void ps_afile_unlist(int slot) { pending_drop(slot); }

void ps_afile_remove_pending(void)
{
    for (int i = 0; i < PENDING; i++)
        if (atomic_load(&pending_state[i]) == 2)
            unlink(pending_path[i]);
}

/* A uniquifier for temporary names within this process (the pid tells processes apart); it only has to
 * differ between calls, so its value never reaches any output. */
static atomic_uint tmp_serial;

/* Creates a fresh temporary file next to dest, ending in suffix; its descriptor, or -1 with errno set. */
static int create_tmp(const char *dest, const char *suffix, char *tmp, size_t cap)
{
    for (int tries = 0; tries < 1000; tries++) {
        unsigned n = atomic_fetch_add(&tmp_serial, 1);
        if ((size_t)snprintf(tmp, cap, "%s.tmp.%ld.%u%s", dest, (long)getpid(), n, suffix) >= cap) {
            errno = ENAMETOOLONG;
            return -1;
        }
        int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    errno = EEXIST;
    return -1;
}

/* A path naming a descriptor is written through a duplicate of it, at its offset: reopening it would
 * truncate what the rest of a shell redirection wrote before (`{ echo x; peakseg ... -o /dev/stdout; }
 * >f`), and a rename would swap the redirection's file for a new one, so what came after was lost. */
long ps_afile_descriptor(const char *path)
{
    if (strcmp(path, "/dev/stdin") == 0) /* named so it is refused, not followed to the file it reads */
        return 0;
    if (strcmp(path, "/dev/stdout") == 0)
        return 1;
    if (strcmp(path, "/dev/stderr") == 0)
        return 2;
    const char *d = strncmp(path, "/dev/fd/", 8) == 0          ? path + 8
                    : strncmp(path, "/proc/self/fd/", 14) == 0 ? path + 14
                                                               : NULL;
    if (!d || *d < '0' || *d > '9')
        return -1;
    long n = 0;
    for (; *d >= '0' && *d <= '9'; d++)
        if ((n = n * 10 + (*d - '0')) > INT_MAX)
            return -1;
    return *d ? -1 : n;
}

/* What writing path means: in place (a device, pipe or socket, or a descriptor named: *fd), or a rename
 * over dest with mode bits. */
static int classify(const char *path, int *in_place, int *fd, char *dest, size_t cap, int *mode, ps_error *err)
{
    struct stat ls, st;
    *in_place = 0, *mode = -1, *fd = -1;
    if (strlen(path) >= cap)
        return ps_fail(err, PS_EUSAGE, "%s: path too long", path);
    snprintf(dest, cap, "%s", path);
    long n = ps_afile_descriptor(path);
    if (n >= 0) { /* never the path: with the descriptor closed, /dev/stdout is a link to nothing */
        int fl = fcntl((int)n, F_GETFL);
        if (fl == -1)
            return ps_fail(err, PS_EFAIL, "%s: cannot write: descriptor %ld is not open", path, n);
        if ((fl & O_ACCMODE) == O_RDONLY)
            return ps_fail(err, PS_EFAIL, "%s: cannot write: descriptor %ld is open for reading only", path, n);
        *in_place = 1, *fd = (int)n;
        return PS_OK;
    }
    if (lstat(path, &ls) != 0)
        return errno == ENOENT ? PS_OK : ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
    if (stat(path, &st) != 0) /* a link to nothing: the link itself is replaced */
        return PS_OK;
    if (S_ISDIR(st.st_mode))
        return ps_fail(err, PS_EFAIL, "%s: cannot write: it is a directory", path);
    if (!S_ISREG(st.st_mode)) {
        *in_place = 1;
        return PS_OK;
    }
    *mode = (int)(st.st_mode & 07777);
    if (S_ISLNK(ls.st_mode)) {
        char real[PATH_MAX];
        if (!realpath(path, real))
            return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
        if (strlen(real) >= cap)
            return ps_fail(err, PS_EUSAGE, "%s: the file it links to has too long a path", path);
        snprintf(dest, cap, "%s", real);
    }
    return PS_OK;
}

int ps_afile_reserve(const char *path, const char *suffix, int *in_place, char *dest, size_t dest_cap, char *tmp,
                     size_t tmp_cap, int *mode, ps_error *err)
{
    int named;
    int rc = classify(path, in_place, &named, dest, dest_cap, mode, err);
    if (rc || *in_place) {
        if (tmp_cap)
            tmp[0] = 0;
        return rc;
    }
    int fd = create_tmp(dest, suffix, tmp, tmp_cap);
    if (fd < 0)
        return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
    if (*mode >= 0 && fchmod(fd, (mode_t)*mode) != 0) {
        int e = errno;
        close(fd), unlink(tmp);
        return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(e));
    }
    close(fd);
    return PS_OK;
}

int ps_afile_open(ps_afile *a, const char *path, ps_error *err)
{
    memset(a, 0, sizeof *a);
    a->slot = -1;
    int in_place, mode, named;
    if (strlen(path) >= sizeof a->path)
        return ps_fail(err, PS_EUSAGE, "%s: path too long", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    int rc = classify(path, &in_place, &named, a->dest, sizeof a->dest, &mode, err);
    if (rc)
        return rc;
    if (named >= 0) { /* fdopen's "w" does not truncate; closing the stream closes only the duplicate */
        int d = fcntl(named, F_DUPFD_CLOEXEC, 0);
        if (d < 0 || !(a->f = fdopen(d, "wb"))) {
            int e = errno;
            if (d >= 0)
                close(d);
            return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(e));
        }
        return PS_OK;
    }
    if (in_place) {
        a->f = fopen(path, "wb");
        if (!a->f)
            return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
        return PS_OK;
    }
    int fd = create_tmp(a->dest, "", a->tmp, sizeof a->tmp);
    if (fd >= 0 && mode >= 0 && fchmod(fd, (mode_t)mode) != 0) { /* the old file's bits from the start */
        int e = errno;
        close(fd), unlink(a->tmp);
        fd = -1, errno = e;
    }
    if (fd >= 0 && !(a->f = fdopen(fd, "wb"))) {
        int e = errno;
        close(fd), unlink(a->tmp);
        fd = -1, errno = e;
    }
    if (fd < 0) {
        a->tmp[0] = 0;
        return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
    }
    a->slot = pending_add(a->tmp);
    return PS_OK;
}

int ps_afile_commit(ps_afile *a, ps_error *err)
{
    int in_place = !a->tmp[0];
    /* a device or pipe has nothing to make durable (fsync on one fails with EINVAL) */
    int bad = ferror(a->f) || fflush(a->f) != 0 || (!in_place && fsync(fileno(a->f)) != 0);
    int e = errno;
    if (fclose(a->f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    a->f = NULL;
    if (!bad && !in_place && rename(a->tmp, a->dest) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad && !in_place)
        unlink(a->tmp);
    pending_drop(a->slot);
    a->slot = -1;
    if (bad)
        return ps_fail(err, PS_EFAIL, "%s: write failed: %s", a->path, strerror(e));
    return PS_OK;
}

void ps_afile_abort(ps_afile *a)
{
    if (a->f)
        fclose(a->f);
    a->f = NULL;
    if (a->tmp[0])
        unlink(a->tmp);
    pending_drop(a->slot);
    a->slot = -1;
}
