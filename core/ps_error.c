/* ps_error.c — formatting of core error messages. */
#include "ps_error.h"

#include <stdarg.h>
#include <stdio.h>

int ps_fail(ps_error *e, int code, const char *fmt, ...)
{
    if (!e)
        return code;
    e->code = code;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    return code;
}

void ps_error_clear(ps_error *e)
{
    if (!e)
        return;
    e->code = PS_OK;
    e->msg[0] = '\0';
}

int ps_first_error(const int *rc, const ps_error *errs, unsigned long n, ps_error *err)
{
    for (unsigned long i = 0; i < n; i++)
        if (rc[i]) {
            if (err)
                *err = errs[i];
            return rc[i];
        }
    return PS_OK;
}
