// pp_image.cc: C shim over OpenImageIO. Every entry point catches exceptions.
#include "pp_image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>
#include <unistd.h>

using namespace OIIO;

namespace {

pp_result alloc_pixels(pp_image *out, uint32_t w, uint32_t h, uint32_t c, pp_diag *diag) {
    size_t n = 0;
    if (!pp_size_mul((size_t)w * h, c, &n) || w == 0 || h == 0 || c == 0 || c > 4)
        return pp_diag_set(diag, PP_ERR_INVALID_ARGUMENT, nullptr, 0, 0,
                           "image %ux%u with %u channels is not supported", w, h, c);
    out->pixels = static_cast<uint8_t *>(std::malloc(n));
    if (!out->pixels) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "out of memory for image");
    out->width = w;
    out->height = h;
    out->channels = c;
    return PP_OK;
}

pp_result read_from(std::unique_ptr<ImageInput> in, const char *name, pp_image *out, pp_diag *diag) {
    if (!in)
        return pp_diag_set(diag, PP_ERR_PARSE, name, 0, 0, "cannot read image: %s",
                           OIIO::geterror().c_str());
    const ImageSpec &spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.width > 16384 ||
        spec.height > 16384)
        return pp_diag_set(diag, PP_ERR_CORRUPT, name, 0, 0, "image has invalid size %dx%d",
                           spec.width, spec.height);
    uint32_t c = (uint32_t)std::min(spec.nchannels, 4);
    pp_result r = alloc_pixels(out, (uint32_t)spec.width, (uint32_t)spec.height, c, diag);
    if (r != PP_OK) return r;
    if (!in->read_image(0, 0, 0, (int)c, TypeDesc::UINT8, out->pixels)) {
        std::string err = in->geterror();
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_CORRUPT, name, 0, 0, "cannot decode image: %s", err.c_str());
    }
    in->close();
    return PP_OK;
}

}  // namespace

extern "C" pp_result pp_image_read_file(const char *path, pp_image *out, pp_diag *diag) {
    *out = pp_image{};
    try {
        return read_from(ImageInput::open(path), path, out, diag);
    } catch (const std::exception &e) {
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "OpenImageIO: %s", e.what());
    } catch (...) {
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "OpenImageIO: unknown exception");
    }
}

extern "C" pp_result pp_image_read_memory(const void *bytes, size_t size, const char *name,
                                          pp_image *out, pp_diag *diag) {
    *out = pp_image{};
    if (!bytes || size == 0) return pp_diag_set(diag, PP_ERR_TRUNCATED, name, 0, 0, "empty image data");
    try {
        Filesystem::IOMemReader mem(const_cast<void *>(bytes), size);
        ImageSpec config;
        void *proxy = &mem;
        config.attribute("oiio:ioproxy", TypeDesc::PTR, &proxy);
        // Format is sniffed from the bytes; the name only picks the first plugin tried.
        const unsigned char *b = static_cast<const unsigned char *>(bytes);
        std::string fake = (size >= 4 && b[0] == 0x89 && b[1] == 'P') ? "mem.png" : "mem.jpg";
        return read_from(ImageInput::open(fake, &config), name ? name : "image", out, diag);
    } catch (const std::exception &e) {
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_INTERNAL, name, 0, 0, "OpenImageIO: %s", e.what());
    } catch (...) {
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_INTERNAL, name, 0, 0, "OpenImageIO: unknown exception");
    }
}

extern "C" pp_result pp_image_resize(const pp_image *src, uint32_t width, uint32_t height,
                                     pp_image *out, pp_diag *diag) {
    *out = pp_image{};
    try {
        ImageSpec sspec((int)src->width, (int)src->height, (int)src->channels, TypeDesc::UINT8);
        ImageBuf in(sspec, src->pixels);
        ImageSpec dspec((int)width, (int)height, (int)src->channels, TypeDesc::UINT8);
        ImageBuf dst(dspec);
        if (!ImageBufAlgo::resize(dst, in))
            return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "resize failed: %s",
                               dst.geterror().c_str());
        pp_result r = alloc_pixels(out, width, height, src->channels, diag);
        if (r != PP_OK) return r;
        dst.get_pixels(ROI::All(), TypeDesc::UINT8, out->pixels);
        return PP_OK;
    } catch (const std::exception &e) {
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "OpenImageIO: %s", e.what());
    } catch (...) {
        pp_image_free(out);
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "OpenImageIO: unknown exception");
    }
}

extern "C" pp_result pp_image_write(const char *path, const pp_image *img, pp_diag *diag) {
    try {
        std::string target(path);
        std::string ext = Filesystem::extension(target);
        std::string tmp = target + ".tmp" + std::to_string((long)getpid()) + ext;
        auto outp = ImageOutput::create(target);
        if (!outp)
            return pp_diag_set(diag, PP_ERR_UNSUPPORTED, path, 0, 0, "no image writer for this extension");
        ImageSpec spec((int)img->width, (int)img->height, (int)img->channels, TypeDesc::UINT8);
        if (!outp->open(tmp, spec))
            return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot write image: %s", outp->geterror().c_str());
        bool ok = outp->write_image(TypeDesc::UINT8, img->pixels);
        ok = outp->close() && ok;
        if (!ok || std::rename(tmp.c_str(), path) != 0) {
            std::remove(tmp.c_str());
            return pp_diag_set(diag, PP_ERR_IO, path, 0, 0, "cannot write image");
        }
        return PP_OK;
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "OpenImageIO: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, path, 0, 0, "OpenImageIO: unknown exception");
    }
}

extern "C" pp_result pp_image_encode_png(const pp_image *img, uint8_t **out_bytes, size_t *out_size,
                                         pp_diag *diag) {
    *out_bytes = nullptr;
    *out_size = 0;
    try {
        std::vector<unsigned char> buf;
        Filesystem::IOVecOutput vec(buf);
        auto outp = ImageOutput::create("mem.png");
        if (!outp) return pp_diag_set(diag, PP_ERR_UNSUPPORTED, nullptr, 0, 0, "no PNG writer");
        outp->set_ioproxy(&vec);
        ImageSpec spec((int)img->width, (int)img->height, (int)img->channels, TypeDesc::UINT8);
        if (!outp->open("mem.png", spec) || !outp->write_image(TypeDesc::UINT8, img->pixels) || !outp->close())
            return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "PNG encode failed");
        *out_bytes = static_cast<uint8_t *>(std::malloc(buf.size()));
        if (!*out_bytes) return pp_diag_set(diag, PP_ERR_OUT_OF_MEMORY, nullptr, 0, 0, "out of memory");
        std::memcpy(*out_bytes, buf.data(), buf.size());
        *out_size = buf.size();
        return PP_OK;
    } catch (const std::exception &e) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "OpenImageIO: %s", e.what());
    } catch (...) {
        return pp_diag_set(diag, PP_ERR_INTERNAL, nullptr, 0, 0, "OpenImageIO: unknown exception");
    }
}

extern "C" void pp_image_free(pp_image *img) {
    if (!img) return;
    std::free(img->pixels);
    *img = pp_image{};
}
