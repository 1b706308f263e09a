/* palette.h — label colours: Paul Tol's qualitative schemes (bright, muted, light; greys removed), 23
 * colours designed to stay distinguishable for colour-blind viewers. Label k takes colour k mod 23. */
#ifndef PS_PALETTE_H
#define PS_PALETTE_H

#include <stdint.h>

#define PS_PALETTE_SIZE 23
#define PS_UNLABELED UINT32_MAX

/* RGB of label id (PS_UNLABELED gives the neutral surface colour). */
void ps_palette_rgb(uint32_t label, uint8_t rgb[3]);

/* The background colour of renders. */
void ps_palette_background(uint8_t rgb[3]);

#endif
