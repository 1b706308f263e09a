/* session.h — a labeling session as a folder: session.txt (the document, doc.h; written last, atomically,
 * so it is the commit point), blobs, .seg/.labels, the model and history, and the lock that lets one
 * workstation write it. Every write goes through a temporary file and a rename. */
#ifndef LB_SESSION_H
#define LB_SESSION_H

#include <stdint.h>

#include "doc.h"

typedef struct lb_session {
    char dir[4000];
    size_t ns;
    char **path; /* mesh files as given */
    char **stem; /* unique names for the session's files */
    ps_seg_params params;
    uint64_t next_serial;
    uint64_t legend_key; /* the names labels/label-names.txt was last written for (0: not yet this run) */
    uint64_t model_file; /* the serial model.psm holds (0: none; UINT64_MAX: not known yet this run) */
} lb_session;

/* Opens dir: resumes session.txt when it exists (the meshes given, if any, must be the same list), else
 * starts one over paths with params. *resumed says which. Errors name the file and line. */
int lb_session_open(lb_session *s, lb_doc *d, const char *dir, char **paths, size_t n, const ps_seg_params *params,
                    int *resumed, ps_error *err);
void lb_session_close(lb_session *s);
/* PS_EUSAGE when the arguments cannot open or start a session: dir holds no session.txt and no meshes are
 * given, or a mesh path holds a line break (session.txt keeps one per line). lb_session_open asks it; a
 * caller asks it first too, before lb_session_lock creates dir, so a refusal leaves nothing behind. */
int lb_session_check_args(const char *dir, char **paths, size_t n, ps_error *err);

/* One workstation writes a session: two would each save after every action, and the later would silently
 * undo the other's work. Takes dir/lock (creating dir) with flock, which the kernel drops when the process
 * ends, however it ends, so no stale lock survives a kill -9 or a dropped SSH connection. The file holds
 * the holder's pid and host for the message. *fd gets the lock's descriptor for lb_session_unlock.
 * Errors: PS_EFAIL naming the holder when another process holds it, or the system's reason. */
int lb_session_lock(const char *dir, int *fd, ps_error *err);
void lb_session_unlock(int fd);

/* Writes what is new in d (blobs, model), then session.txt atomically, then labels/label-names.txt (each
 * named label's id and name) when there are names. */
int lb_session_save(lb_session *s, const lb_doc *d, ps_error *err);
/* Appends one line to history.log and fsyncs it. */
int lb_session_log(lb_session *s, const char *line, ps_error *err);

/* The model a session's accepted shapes give (the workstation's 'm' and `peakseg train --session` both
 * call this, so their models are identical): shapes[ns] prepared, d->lab[i] non-NULL for training shapes.
 * With the parameter tune-folds, an accepted shape's DIR/reference/<stem>.seg (a painted segmentation,
 * one id per face of the file) is what the tuning agrees with instead of its trained labels.
 * Errors: PS_EUSAGE with fewer than 2 accepted shapes or one label in all; PS_EINPUT naming a reference's
 * file and line, or a mesh file that changed after its shape was accepted. */
/* The model carries the document's label names. */
int lb_session_train(const lb_session *s, const ps_prepared *shapes, const lb_doc *d, ps_progress_fn progress,
                     void *pctx, ps_model *out, ps_error *err);

#endif
