/* fsutil.h — directory creation for commands that write trees of files (demo-data, sessions), and checks of
 * outputs made before long work. */
#ifndef PS_FSUTIL_H
#define PS_FSUTIL_H

/* mkdir -p; returns 0 or prints "peakseg: PATH: reason" and returns -1. */
int fs_mkdirs(const char *path);
/* 0 when an atomic write of the file path can be expected to succeed: path names a descriptor, or its
 * folder exists and can be written in and path is not a folder; else prints why and returns -1. */
int fs_file_writable(const char *path);
/* 0 when fs_mkdirs(path) and writing in it can be expected to succeed, creating nothing: the nearest part
 * of path that exists is a folder that can be written in; else prints why and returns -1. */
int fs_dir_creatable(const char *path);

#endif
