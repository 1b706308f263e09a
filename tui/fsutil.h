/* fsutil.h — directory creation for commands that write trees of files (demo-data, later sessions). */
#ifndef PS_FSUTIL_H
#define PS_FSUTIL_H

/* mkdir -p; returns 0 or prints "peakseg: PATH: reason" and returns -1. */
int fs_mkdirs(const char *path);

#endif
