/* png.h — PNG files through the OpenImageIO plugin, loaded on first use (see png_oiio.cpp). Writes are
 * atomic: a temporary file next to the target, renamed into place only when complete. */
#ifndef PS_PNG_H
#define PS_PNG_H

#include "../core/ps_error.h"
#include "image.h"

/* Writes img to path. Errors: PS_EFAIL naming path (unwritable, plugin missing). */
int ps_png_write(const ps_image *img, const char *path, ps_error *err);

/* Reads path into *img. Errors: PS_EINPUT naming path. */
int ps_png_read(const char *path, ps_image *img, ps_error *err);

/* The plugin file that was loaded (after a successful read or write), for diagnostics. */
const char *ps_png_plugin_path(void);

#endif
