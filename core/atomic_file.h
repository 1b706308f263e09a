/* atomic_file.h — writing an output file so that readers only ever see the old file or the complete new
 * one: data goes to "path.tmp.<pid>" next to it, is flushed and fsync'd, then renamed over path. */
#ifndef PS_ATOMIC_FILE_H
#define PS_ATOMIC_FILE_H

#include <stdio.h>

#include "ps_error.h"

typedef struct ps_afile {
    FILE *f;
    char path[4096];
    char tmp[4120];
} ps_afile;

/* Opens the temporary file. Errors: PS_EFAIL naming path and the system's reason. */
int ps_afile_open(ps_afile *a, const char *path, ps_error *err);
/* Flushes, fsyncs, closes and renames into place; on any failure removes the temporary file. */
int ps_afile_commit(ps_afile *a, ps_error *err);
/* Closes and removes the temporary file (path is left untouched). */
void ps_afile_abort(ps_afile *a);

#endif
