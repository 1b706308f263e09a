/* ps_error.h — the one error type every core routine reports through.
 * Core never prints or exits: it fills a ps_error (code + message naming the file and line where it
 * knows them) and returns the code; only tui/ turns that into text on stderr and an exit status. */
#ifndef PS_ERROR_H
#define PS_ERROR_H

enum ps_status {
    PS_OK = 0,
    PS_EFAIL = 1,  /* internal failure: out of memory, a library error, an I/O error while writing */
    PS_EUSAGE = 2, /* the caller asked for something meaningless (bad option value) */
    PS_EINPUT = 3, /* the input file or data is malformed, unreadable or unsupported */
};

typedef struct ps_error {
    int code;
    char msg[768];
} ps_error;

/* Sets e->code and formats e->msg (printf-style). Returns code so callers can `return ps_fail(...)`.
 * e may be NULL, in which case only the code is returned. */
int ps_fail(ps_error *e, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* The results of n independent tasks (rc[i], errs[i]), as one: the first failure in task order is copied
 * to *err (may be NULL) and its code returned, so the report does not depend on which thread ran what.
 * PS_OK when none failed. */
int ps_first_error(const int *rc, const ps_error *errs, unsigned long n, ps_error *err);

/* Clears an error to PS_OK with an empty message. */
void ps_error_clear(ps_error *e);

#endif
