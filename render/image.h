/* image.h — an 8-bit RGB image: the renderer's output and the PNG plugin's input. Row-major, top row
 * first, 3 bytes a pixel, no padding: rgb holds exactly 3*w*h bytes. */
#ifndef PS_IMAGE_H
#define PS_IMAGE_H

#include <stdint.h>

typedef struct ps_image {
    int w, h;
    uint8_t *rgb;
} ps_image;

void ps_image_free(ps_image *img);

#endif
