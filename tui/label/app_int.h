/* app_int.h — what app.c (the document and its actions), app_box.c (the graph and its box's labelling) and
 * app_jobs.c (the background jobs) share of the workstation's state machine, and nobody else uses. Every
 * action is lb_begin, the change, lb_commit. */
#ifndef LB_APP_INT_H
#define LB_APP_INT_H

#include "app.h"

/* Blob b still belongs to prepared shape i (ready): see lb_blob_fits; the fingerprint is cached. */
int lb_fits(const lb_app *a, const lb_blob *b, size_t i);
/* The status line's message. */
void lb_note(lb_app *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The document as it is goes onto the undo stack, and the redo stack is cleared; -1 (noted) when out of
 * memory, and then nothing may change. */
int lb_begin(lb_app *a);
/* Records the action; lb_app_flush writes it (after the frame is drawn, so a slow fsync never delays the
 * screen; before the next key is read, so a kill loses at most this action). */
void lb_commit(lb_app *a, const char *what);

#endif
