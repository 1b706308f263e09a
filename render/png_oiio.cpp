// png_oiio.cpp — the PNG plugin: the only file that includes OpenImageIO. Built as a shared module and
// opened with dlopen on the first PNG written, because OpenImageIO pulls in some 260 shared libraries and
// half a second of start-up that commands writing no image must not pay. Every exception is caught.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

using namespace OIIO;

extern "C" {

// Writes an 8-bit RGB image as PNG to path (the caller makes it atomic). 0 on success, else msg set.
int ps_plugin_png_write(const char *path, int w, int h, const unsigned char *rgb, char *msg, size_t msglen)
{
    try {
        auto out = ImageOutput::create("png");
        if (!out) {
            std::snprintf(msg, msglen, "OpenImageIO has no PNG writer: %s", OIIO::geterror().c_str());
            return 1;
        }
        ImageSpec spec(w, h, 3, TypeDesc::UINT8);
        spec.attribute("png:compressionLevel", 6);
        if (!out->open(path, spec) || !out->write_image(TypeDesc::UINT8, rgb) || !out->close()) {
            std::snprintf(msg, msglen, "%s", out->geterror().c_str());
            return 1;
        }
        return 0;
    } catch (const std::exception &e) {
        std::snprintf(msg, msglen, "OpenImageIO failed: %s", e.what());
    } catch (...) {
        std::snprintf(msg, msglen, "OpenImageIO failed with an unknown exception");
    }
    return 1;
}

// Reads an image as 8-bit RGB (malloc'd into *rgb). 0 on success.
int ps_plugin_png_read(const char *path, int *w, int *h, unsigned char **rgb, char *msg, size_t msglen)
{
    *rgb = nullptr;
    try {
        auto in = ImageInput::open(path);
        if (!in) {
            std::snprintf(msg, msglen, "%s", OIIO::geterror().c_str());
            return 1;
        }
        const ImageSpec &spec = in->spec();
        if (spec.width <= 0 || spec.height <= 0 || spec.width > 65536 || spec.height > 65536) {
            std::snprintf(msg, msglen, "unsupported image size %dx%d", spec.width, spec.height);
            return 1;
        }
        size_t n = size_t(spec.width) * size_t(spec.height);
        unsigned char *p = static_cast<unsigned char *>(std::malloc(3 * n));
        if (!p) {
            std::snprintf(msg, msglen, "out of memory");
            return 1;
        }
        // channels 0..2 (grey images give their one channel; OIIO fills missing channels with 0)
        if (!in->read_image(0, 0, 0, 3, TypeDesc::UINT8, p)) {
            std::snprintf(msg, msglen, "%s", in->geterror().c_str());
            std::free(p);
            return 1;
        }
        *w = spec.width, *h = spec.height, *rgb = p;
        return 0;
    } catch (const std::exception &e) {
        std::snprintf(msg, msglen, "OpenImageIO failed: %s", e.what());
    } catch (...) {
        std::snprintf(msg, msglen, "OpenImageIO failed with an unknown exception");
    }
    return 1;
}
}
