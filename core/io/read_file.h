/* read_file.h — reading a whole input file into memory, with the checks every reader needs first.
 * The buffer is NUL-terminated (len excludes it) so text parsers can run to the end safely. */
#ifndef PS_READ_FILE_H
#define PS_READ_FILE_H

#include <stddef.h>

#include "../ps_error.h"

/* Reads path into *buf (malloc'd, caller frees) and its length into *len: a file, or a pipe, FIFO or
 * device read to its end (at most 1 GiB). Refuses directories and unreadable paths with PS_EINPUT and a
 * message naming the path and the system's reason. */
int ps_read_file(const char *path, char **buf, size_t *len, ps_error *err);

#endif
