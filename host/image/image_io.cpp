#include "host/image/image_io.h"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/half.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <system_error>

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

namespace lc {

namespace {

std::string inQuotes(const std::string& s) { return "\"" + s + "\""; }

std::string lowerExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// IEC 61966-2-1 sRGB decoding (8/16-bit textures are stored encoded, as pbrt-v4 assumes).
float srgbToLinear(float v) {
    if (v <= 0.04045f) return v / 12.92f;
    return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

bool isIntegerFormat(OIIO::TypeDesc t) {
    switch (t.basetype) {
    case OIIO::TypeDesc::UINT8:
    case OIIO::TypeDesc::INT8:
    case OIIO::TypeDesc::UINT16:
    case OIIO::TypeDesc::INT16: return true;
    default: return false;
    }
}

int findChannel(const std::vector<std::string>& names, const char* name) {
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return int(i);
    return -1;
}

// Source channels for R, G and B: named channels when present, else the first three, else gray.
void rgbChannels(const std::vector<std::string>& names, int nc, int out[3]) {
    int r = findChannel(names, "R"), g = findChannel(names, "G"), b = findChannel(names, "B");
    if (r >= 0 && g >= 0 && b >= 0) {
        out[0] = r, out[1] = g, out[2] = b;
    } else if (nc >= 3) {
        out[0] = 0, out[1] = 1, out[2] = 2;
    } else {
        int y = std::max(0, findChannel(names, "Y"));  // gray, or gray + alpha
        out[0] = out[1] = out[2] = y;
    }
}

// Removes the temporary file unless released (after a successful rename).
struct TempFileGuard {
    std::string path;
    bool active = true;
    ~TempFileGuard() {
        if (!active) return;
        std::error_code ec;
        fs::remove(path, ec);
    }
};

std::string temporaryPath(const std::string& path, const std::string& ext) {
    // Keep the extension last so OpenImageIO still picks the writer by it; the counter keeps concurrent writes
    // from threads of one process apart.
    static std::atomic<unsigned> counter{0};
    return path + ".tmp-" + std::to_string(long(::getpid())) + "-" + std::to_string(counter++) + ext;
}

const char* kSupported = ".exr, .png, .jpg, .jpeg, .tif, .tiff";

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + inQuotes(names[i]);
    return s;
}

std::string resolveConfigPath(const OutputSettings& settings) {
    if (!settings.ocioConfig.empty()) return settings.ocioConfig;
    if (const char* env = std::getenv("OCIO"); env && *env) return env;
    std::string shipped = defaultOcioConfigPath();
    if (shipped.empty())
        throw std::runtime_error(
            "no OpenColorIO config: set OutputSettings::ocioConfig or $OCIO (the shipped ocio/config.ocio "
            "was not found)");
    return shipped;
}

// Scene-linear RGB -> display-referred RGB through the config's display/view transform.
void applyDisplayView(std::vector<float>& rgb, int width, int height, const OutputSettings& settings) {
    std::string configPath = resolveConfigPath(settings);
    OCIO::ConstConfigRcPtr config;
    try {
        config = OCIO::Config::CreateFromFile(configPath.c_str());
    } catch (const OCIO::Exception& e) {
        throw std::runtime_error("cannot load OpenColorIO config " + inQuotes(configPath) + ": " + e.what());
    }

    std::vector<std::string> displays;
    for (int i = 0; i < config->getNumDisplays(); ++i) displays.push_back(config->getDisplay(i));
    std::string display = settings.display.empty() ? config->getDefaultDisplay() : settings.display;
    if (std::find(displays.begin(), displays.end(), display) == displays.end())
        throw std::runtime_error("unknown OpenColorIO display " + inQuotes(display) + " in " +
                                 inQuotes(configPath) + "; available displays: " + joinNames(displays));

    std::vector<std::string> views;
    for (int i = 0; i < config->getNumViews(display.c_str()); ++i)
        views.push_back(config->getView(display.c_str(), i));
    std::string view = settings.view.empty() ? config->getDefaultView(display.c_str()) : settings.view;
    if (std::find(views.begin(), views.end(), view) == views.end())
        throw std::runtime_error("unknown OpenColorIO view " + inQuotes(view) + " for display " +
                                 inQuotes(display) + " in " + inQuotes(configPath) +
                                 "; available views: " + joinNames(views));

    std::string src = settings.colorSpace.empty() ? OCIO::ROLE_SCENE_LINEAR : settings.colorSpace;
    if (!config->getColorSpace(src.c_str())) {
        std::vector<std::string> spaces;
        for (int i = 0; i < config->getNumColorSpaces(); ++i) spaces.push_back(config->getColorSpaceNameByIndex(i));
        throw std::runtime_error("unknown OpenColorIO colour space " + inQuotes(src) + " in " +
                                 inQuotes(configPath) + "; available colour spaces: " + joinNames(spaces));
    }

    try {
        auto transform = OCIO::DisplayViewTransform::Create();
        transform->setSrc(src.c_str());
        transform->setDisplay(display.c_str());
        transform->setView(view.c_str());
        auto cpu = config->getProcessor(transform)->getDefaultCPUProcessor();
        OCIO::PackedImageDesc desc(rgb.data(), width, height, 3);
        cpu->apply(desc);
    } catch (const OCIO::Exception& e) {
        throw std::runtime_error("OpenColorIO display " + inQuotes(display) + " view " + inQuotes(view) +
                                 " failed: " + e.what());
    }
}

// Writes `data` (already in the spec's per-channel or single format) to `file`; false with *err on failure.
bool writeWithOIIO(const std::string& file, const OIIO::ImageSpec& spec, OIIO::TypeDesc dataType,
                   const void* data, std::string* err) {
    auto out = OIIO::ImageOutput::create(file);
    if (!out) {
        *err = OIIO::geterror();
        return false;
    }
    if (!spec.channelformats.empty() && !out->supports("channelformats")) {
        *err = "writer does not support per-channel formats";
        return false;
    }
    bool ok = out->open(file, spec) && out->write_image(dataType, data);
    ok = out->close() && ok;
    if (!ok) *err = out->geterror();
    return ok;
}

uint8_t toByte(float v) {
    if (!(v > 0)) return 0;  // NaN and negatives
    if (v >= 1) return 255;
    return uint8_t(std::lround(v * 255.f));
}

}  // namespace

namespace {

// The first subimage's pixels as float, with its spec.
struct RawImage {
    OIIO::ImageSpec spec;
    std::vector<float> data;
};

RawImage readRaw(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw std::runtime_error("cannot read image " + inQuotes(path) + ": no such file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw std::runtime_error("cannot read image " + inQuotes(path) + ": " + OIIO::geterror());
    RawImage raw{in->spec(), {}};
    const OIIO::ImageSpec& spec = raw.spec;
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw std::runtime_error("cannot read image " + inQuotes(path) + ": empty image");
    // A corrupt or hostile header can claim any size: refuse, before allocating, what cannot fit (a float per
    // channel, and the callers' copies) rather than let the allocation fail or the kernel kill the process.
    double mib = double(spec.width) * double(spec.height) * double(spec.nchannels) * sizeof(float) / 1048576.0;
    double physicalMib = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE)) / 1048576.0;
    if (physicalMib > 0 && mib > physicalMib / 4)
        throw std::runtime_error("cannot read image " + inQuotes(path) + ": " + std::to_string(spec.width) + "x" +
                                 std::to_string(spec.height) + " pixels of " + std::to_string(spec.nchannels) +
                                 " channels would take " + std::to_string((long long)mib) +
                                 " MiB as floats, more than a quarter of the physical memory");
    raw.data.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, raw.data.data())) {
        std::string err = in->geterror();
        throw std::runtime_error("cannot read image " + inQuotes(path) + ": " + err);
    }
    in->close();
    return raw;
}

}  // namespace

Image readImageRGB(const std::string& path, bool srgbDecode) {
    RawImage raw = readRaw(path);
    const OIIO::ImageSpec& spec = raw.spec;
    size_t nc = size_t(spec.nchannels);
    // Every channel of an integer file shares its encoding; float files (EXR, HDR, PFM) are linear.
    bool decode = srgbDecode && isIntegerFormat(spec.format);
    int src[3];
    rgbChannels(spec.channelnames, spec.nchannels, src);

    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.channelNames = {"R", "G", "B"};
    size_t n = size_t(img.width) * size_t(img.height);
    img.pixels.resize(n * 3);
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            float v = raw.data[i * nc + size_t(src[c])];
            img.pixels[i * 3 + size_t(c)] = decode ? srgbToLinear(v) : v;
        }
    return img;
}

Image readImage(const std::string& path, std::map<std::string, std::string>* metadata) {
    RawImage raw = readRaw(path);
    Image img;
    img.width = raw.spec.width;
    img.height = raw.spec.height;
    img.channelNames = raw.spec.channelnames;
    img.pixels = std::move(raw.data);
    if (metadata) {
        metadata->clear();
        for (const OIIO::ParamValue& p : raw.spec.extra_attribs)
            if (p.type() == OIIO::TypeDesc::STRING) (*metadata)[p.name().string()] = p.get_string();
    }
    return img;
}

bool isWritableImagePath(const std::string& path) {
    std::string ext = lowerExtension(path);
    return ext == ".exr" || ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff";
}

void writeImage(const std::string& path, const Image& image, const OutputSettings& settings) {
    std::string ext = lowerExtension(path);
    bool exr = ext == ".exr";
    if (!isWritableImagePath(path))
        throw std::runtime_error("cannot write image " + inQuotes(path) + ": unsupported extension " +
                                 inQuotes(ext) + " (supported: " + kSupported + ")");
    int nc = image.channels();
    size_t n = size_t(std::max(0, image.width)) * size_t(std::max(0, image.height));
    if (image.width <= 0 || image.height <= 0 || nc <= 0 || image.pixels.size() != n * size_t(nc))
        throw std::runtime_error("cannot write image " + inQuotes(path) + ": image of " +
                                 std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
                                 std::to_string(nc) + " has " + std::to_string(image.pixels.size()) +
                                 " values");

    OIIO::ImageSpec spec;
    std::vector<unsigned char> bytes;
    OIIO::TypeDesc dataType;
    if (exr) {
        // Colour as half (enough for display-range radiance) unless asked for float, AOVs as float so counts and
        // depths stay exact.
        spec = OIIO::ImageSpec(image.width, image.height, nc, OIIO::TypeDesc::HALF);
        spec.channelnames = image.channelNames;
        bool anyFloat = false;
        std::vector<bool> isHalf(static_cast<size_t>(nc), false);
        size_t pixelBytes = 0;
        for (int c = 0; c < nc; ++c) {
            const std::string& name = image.channelNames[size_t(c)];
            isHalf[size_t(c)] = settings.exrColorAsHalf && (name == "R" || name == "G" || name == "B");
            anyFloat |= !isHalf[size_t(c)];
            pixelBytes += isHalf[size_t(c)] ? sizeof(half) : sizeof(float);
        }
        spec.channelformats.clear();
        for (int c = 0; c < nc; ++c)
            spec.channelformats.push_back(isHalf[size_t(c)] ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
        if (!anyFloat) spec.channelformats.clear();  // all half: a single format is simpler for every reader
        spec.alpha_channel = findChannel(image.channelNames, "A");
        spec.attribute("compression", "zip");
        bytes.resize(n * pixelBytes);
        unsigned char* dst = bytes.data();
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < nc; ++c) {
                float v = image.pixels[i * size_t(nc) + size_t(c)];
                if (isHalf[size_t(c)]) {
                    half h(v);
                    std::memcpy(dst, &h, sizeof(h));
                    dst += sizeof(h);
                } else {
                    std::memcpy(dst, &v, sizeof(v));
                    dst += sizeof(v);
                }
            }
        dataType = spec.channelformats.empty() ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UNKNOWN;
        for (const auto& [key, value] : settings.metadata) spec.attribute(key, value);
    } else {
        if (nc < 3)
            throw std::runtime_error("cannot write image " + inQuotes(path) + ": needs R, G, B channels, has " +
                                     std::to_string(nc));
        int src[3];
        rgbChannels(image.channelNames, nc, src);
        std::vector<float> rgb(n * 3);
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) {
                float v = image.pixels[i * size_t(nc) + size_t(src[c])];
                rgb[i * 3 + c] = std::isnan(v) ? 0.f : v;
            }
        applyDisplayView(rgb, image.width, image.height, settings);
        bytes.resize(n * 3);
        for (size_t i = 0; i < n * 3; ++i) bytes[i] = toByte(rgb[i]);
        spec = OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
        dataType = OIIO::TypeDesc::UINT8;
        if (ext == ".jpg" || ext == ".jpeg") spec.attribute("Compression", "jpeg:95");
        for (const auto& [key, value] : settings.metadata) spec.attribute(key, value);
        // JPEG and TIFF keep only standard tags: carry the rest in the description (the JPEG comment).
        if ((ext != ".png") && !settings.metadata.empty() && !settings.metadata.count("ImageDescription")) {
            std::string text;
            for (const auto& [key, value] : settings.metadata) text += key + ": " + value + "\n";
            spec.attribute("ImageDescription", text);
        }
    }

    std::string tmp = temporaryPath(path, ext);
    TempFileGuard guard{tmp};
    std::string err;
    if (!writeWithOIIO(tmp, spec, dataType, bytes.data(), &err))
        throw std::runtime_error("cannot write image " + inQuotes(path) + ": " + err);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error("cannot write image " + inQuotes(path) + ": rename failed: " + ec.message());
    guard.active = false;
}

std::string defaultOcioConfigPath() {
    std::vector<fs::path> candidates;
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        fs::path dir = exe.parent_path();
        candidates.push_back(dir / ".." / "share" / "lightcuts" / "ocio" / "config.ocio");
        candidates.push_back(dir / "ocio" / "config.ocio");
    }
#ifdef LC_SOURCE_DIR
    candidates.push_back(fs::path(LC_SOURCE_DIR) / "ocio" / "config.ocio");
#endif
    for (const fs::path& p : candidates)
        if (fs::is_regular_file(p, ec)) return fs::weakly_canonical(p, ec).string();
    return "";
}

}  // namespace lc
