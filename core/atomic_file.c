/* atomic_file.c — temporary file, fsync, rename: nothing half written survives a failure or a kill. */
#include "atomic_file.h"

#include <errno.h>
#include <string.h>
#include <unistd.h>

int ps_afile_open(ps_afile *a, const char *path, ps_error *err)
{
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path)
        return ps_fail(err, PS_EUSAGE, "%s: path too long", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    snprintf(a->tmp, sizeof a->tmp, "%s.tmp.%ld", path, (long)getpid());
    a->f = fopen(a->tmp, "wb");
    if (!a->f)
        return ps_fail(err, PS_EFAIL, "%s: cannot write: %s", path, strerror(errno));
    return PS_OK;
}

int ps_afile_commit(ps_afile *a, ps_error *err)
{
    int bad = ferror(a->f) || fflush(a->f) != 0 || fsync(fileno(a->f)) != 0;
    int e = errno;
    if (fclose(a->f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    a->f = NULL;
    if (!bad && rename(a->tmp, a->path) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        unlink(a->tmp);
        return ps_fail(err, PS_EFAIL, "%s: write failed: %s", a->path, strerror(e));
    }
    return PS_OK;
}

void ps_afile_abort(ps_afile *a)
{
    if (a->f)
        fclose(a->f);
    a->f = NULL;
    if (a->tmp[0])
        unlink(a->tmp);
}
