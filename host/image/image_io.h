// Image files through OpenImageIO; display-referred output through OpenColorIO.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "base/rgb.h"

namespace lc {

// Float image, channels interleaved per pixel, row 0 at the top.
struct Image {
    int width = 0, height = 0;
    std::vector<std::string> channelNames;  // e.g. {"R","G","B"} then AOVs such as "cutsize"
    std::vector<float> pixels;              // width * height * channelNames.size()
    int channels() const { return int(channelNames.size()); }
    float& at(int x, int y, int c) { return pixels[(size_t(y) * width + x) * channelNames.size() + c]; }
    float at(int x, int y, int c) const { return pixels[(size_t(y) * width + x) * channelNames.size() + c]; }
};

// Reads any format OpenImageIO reads (EXR, HDR, PFM, PNG, JPEG, TGA, ...) as float RGB (alpha dropped,
// gray expanded). 8-bit and 16-bit images are decoded from sRGB to linear when `srgbDecode`, as pbrt-v4
// does for color textures. Throws std::runtime_error naming the file on failure.
Image readImageRGB(const std::string& path, bool srgbDecode);

// Reads every channel of the first subimage as stored (no decoding, channel names as in the file) and, when
// `metadata` is given, the file's string attributes (EXR header strings, PNG text, ...). For tools and tests.
Image readImage(const std::string& path, std::map<std::string, std::string>* metadata = nullptr);

struct OutputSettings {
    std::string ocioConfig;   // path; empty: $OCIO, else the config shipped with the project
    std::string display;      // empty: the config's default display
    std::string view;         // empty: the display's default view
    std::string colorSpace;   // OCIO colour space of the pixels (e.g. "Linear Rec.2020"); empty: scene_linear role
    std::map<std::string, std::string> metadata;  // written as string attributes (EXR header, PNG text)
    bool exrColorAsHalf = true;  // EXR: R, G, B as half (pbrt-v4's "savefp16"); false: float
};

// Writes the image by extension: .exr keeps scene-linear float data with every channel (half for RGB unless
// settings.exrColorAsHalf is false, float for AOVs); .png/.jpg/.jpeg/.tif apply the OCIO display/view transform from scene-linear to
// display-referred 8-bit RGB. The file is written to a temporary beside the target and renamed on success,
// so a failure never leaves a clobbered or half-written target. Throws std::runtime_error on failure.
void writeImage(const std::string& path, const Image& image, const OutputSettings& settings);
// Whether writeImage accepts this path's extension (so a run can refuse a bad --outfile before rendering).
bool isWritableImagePath(const std::string& path);

// The OCIO config the project ships (found next to the executable's install tree or the source tree).
std::string defaultOcioConfigPath();

}  // namespace lc
