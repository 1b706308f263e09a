/* atomic_file.h — writing an output file so that readers only ever see the old file or the complete new
 * one: data goes to a fresh "path.tmp.<pid>.<n>" next to it (created exclusively, never through a link
 * someone left there), is flushed and fsync'd, then renamed over path. A path that names a device, a pipe
 * or a socket (/dev/null, a FIFO) is written in place instead: renaming over it would replace the device
 * with a plain file. A path that names an open descriptor (/dev/stdout, /dev/fd/N) is written through it,
 * at its offset, whatever it is open on, as a shell redirection is. A symbolic link is followed, so the
 * file it points to is replaced and the link stays; an existing file keeps its permission bits. Open
 * temporaries are listed process-wide, so a signal handler can remove them (ps_afile_remove_pending). */
#ifndef PS_ATOMIC_FILE_H
#define PS_ATOMIC_FILE_H

#include <stdio.h>

#include "ps_error.h"

typedef struct ps_afile {
    FILE *f;
    char path[4096]; /* as given, for messages */
    char dest[4096]; /* what the rename replaces: path, or the file a link at path points to */
    char tmp[4160];  /* empty when writing in place */
    int slot;        /* its entry among the pending temporaries (ps_afile_remove_pending), or -1 */
} ps_afile;

/* Opens the temporary file (or, for a device, pipe or socket, path itself). Errors: PS_EUSAGE for a path
 * too long, PS_EFAIL naming path and the system's reason (a directory, a folder that cannot be written). */
int ps_afile_open(ps_afile *a, const char *path, ps_error *err);
/* Flushes, fsyncs, closes and renames into place; on any failure removes the temporary file. */
int ps_afile_commit(ps_afile *a, ps_error *err);
/* Closes and removes the temporary file (path is left untouched; in place, what was written stays). */
void ps_afile_abort(ps_afile *a);

/* The descriptor path names (/dev/stdin, /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N; open or
 * not), else -1: such a path is written through the descriptor, never reopened or replaced. */
long ps_afile_descriptor(const char *path);

/* Removes every temporary file of this process's ps_afile writes still open, for a SIGINT or SIGTERM
 * handler (async-signal-safe: unlink only), so an interrupted command leaves no FILE.tmp.* behind. The
 * list is process-wide, as signals are; a write that finds it full (64 at once) is just not listed. */
void ps_afile_remove_pending(void);
/* For a writer with its own temporary file (the PNG plugin's): lists tmp for ps_afile_remove_pending and
 * returns its slot (-1: the list is full), which ps_afile_unlist frees once tmp is renamed or removed. */
int ps_afile_list_pending(const char *tmp);
void ps_afile_unlist(int slot);

/* Where a writer that cannot take a FILE * (the PNG plugin writes to a path) should write for path:
 * *in_place set when path is a device, pipe or socket; else dest gets the file the rename must replace
 * (links followed) and tmp a fresh file next to it, created exclusively (ending in suffix, which may be
 * ""). *mode gets the permission bits dest should end with (-1: leave the new file's). Errors as
 * ps_afile_open. */
int ps_afile_reserve(const char *path, const char *suffix, int *in_place, char *dest, size_t dest_cap, char *tmp,
                     size_t tmp_cap, int *mode, ps_error *err);

#endif
