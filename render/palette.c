/* palette.c — the bright set first, so the first labels of a segmentation are the most distinct. */
#include "palette.h"

static const uint32_t colours[PS_PALETTE_SIZE] = {
    0x4477AA, 0xEE6677, 0x228833, 0xCCBB44, 0x66CCEE, 0xAA3377,                     /* bright */
    0x332288, 0xDDCC77, 0x117733, 0x88CCEE, 0x882255, 0x44AA99, 0x999933, 0xAA4499, /* muted */
    0xCC6677, 0x77AADD, 0xEE8866, 0xEEDD88, 0xFFAABB, 0x99DDFF, 0x44BB99, 0xBBCC33, 0xAAAA00, /* light */
};

void ps_palette_rgb(uint32_t label, uint8_t rgb[3])
{
    uint32_t c = label == PS_UNLABELED ? 0xC8CCD2 : colours[label % PS_PALETTE_SIZE];
    rgb[0] = (uint8_t)(c >> 16), rgb[1] = (uint8_t)(c >> 8), rgb[2] = (uint8_t)c;
}

void ps_palette_background(uint8_t rgb[3])
{
    rgb[0] = 0x22, rgb[1] = 0x24, rgb[2] = 0x2A;
}
