#include "host/film/film.h"

#include <cmath>

namespace lc {

FilmSettings createFilmSettings(const std::string& name, const ParameterDictionary& params, const FileLoc& loc) {
    if (name != "rgb") {
        if (name == "gbuffer" || name == "spectral")
            warnOnce(loc, "film \"" + name + "\" is rendered as an \"rgb\" film");
        else
            errorAt(loc, "unknown film \"" + name + "\" (supported: rgb, gbuffer, spectral)");
    }
    FilmSettings s;
    s.xResolution = params.getOneInt("xresolution", 1280);
    s.yResolution = params.getOneInt("yresolution", 720);
    if (s.xResolution < 1 || s.yResolution < 1 || s.xResolution > 65536 || s.yResolution > 65536)
        errorAt(loc, "film resolution must be between 1 and 65536 pixels per axis");
    s.filename = params.getOneString("filename", "pbrt.exr");
    s.bounds = {0, 0, s.xResolution, s.yResolution};
    std::vector<float> crop = params.getFloatArray("cropwindow");
    std::vector<int> pb = params.getIntArray("pixelbounds");
    if (!crop.empty() && !pb.empty()) errorAt(loc, "give either \"cropwindow\" or \"pixelbounds\", not both");
    if (!crop.empty()) {
        if (crop.size() != 4) errorAt(params.locationOf("cropwindow"), "\"cropwindow\" needs four values");
        for (float c : crop)
            if (!std::isfinite(c)) errorAt(params.locationOf("cropwindow"), "\"cropwindow\" values must be finite");
        // pbrt-v4: pixel bounds are the ceilings of the crop window corners in raster space.
        s.bounds = {int(std::ceil(s.xResolution * clampf(crop[0], 0, 1))),
                    int(std::ceil(s.yResolution * clampf(crop[2], 0, 1))),
                    int(std::ceil(s.xResolution * clampf(crop[1], 0, 1))),
                    int(std::ceil(s.yResolution * clampf(crop[3], 0, 1)))};
    }
    if (!pb.empty()) {
        if (pb.size() != 4) errorAt(params.locationOf("pixelbounds"), "\"pixelbounds\" needs four values");
        s.bounds = {std::max(0, pb[0]), std::max(0, pb[2]), std::min(s.xResolution, pb[1]),
                    std::min(s.yResolution, pb[3])};
    }
    if (s.bounds.width() <= 0 || s.bounds.height() <= 0) errorAt(loc, "the crop window is empty");
    s.maxComponentValue = params.getOneFloat("maxcomponentvalue", kInfinity);
    if (!(s.maxComponentValue > 0)) errorAt(params.locationOf("maxcomponentvalue"), "must be > 0");
    float iso = params.getOneFloat("iso", 100.f);
    if (!(iso > 0)) errorAt(params.locationOf("iso"), "\"iso\" must be > 0");
    s.imagingRatio = iso / 100.f;
    s.saveFp16 = params.getOneBool("savefp16", true);
    // Accepted for compatibility; an RGB film has no physical sensor size.
    params.markUsed("diagonal");
    std::string sensor = params.getOneString("sensor", "cie1931");
    if (sensor != "cie1931") warnOnce(params.locationOf("sensor"), "sensor \"" + sensor + "\" is not modelled");
    if (params.getOneFloat("whitebalance", 0.f) != 0)
        warnOnce(params.locationOf("whitebalance"), "\"whitebalance\" is not applied by the RGB film");
    return s;
}

Film::Film(const FilmSettings& settings, std::unique_ptr<Filter> filter)
    : settings_(settings), filter_(std::move(filter)), pixels_(size_t(settings.bounds.area())) {}

int Film::addChannel(const std::string& name) {
    aovNames_.push_back(name);
    aovs_.assign(pixels_.size() * aovNames_.size(), 0.0);
    return int(aovNames_.size()) - 1;
}

void Film::addSample(int x, int y, RGB L, float weight) {
    Pixel& p = pixels_[index(x, y)];
    p.count++;
    if (!L.isFinite() || !std::isfinite(weight)) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        p.weight += weight;
        return;
    }
    float m = L.maxComponent();
    if (m > settings_.maxComponentValue) L *= settings_.maxComponentValue / m;
    p.rgb[0] += double(weight) * L.r;
    p.rgb[1] += double(weight) * L.g;
    p.rgb[2] += double(weight) * L.b;
    p.weight += weight;
}

void Film::addWeightedSum(int x, int y, RGB sum) {
    if (!sum.isFinite()) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    Pixel& p = pixels_[index(x, y)];
    p.rgb[0] += sum.r;
    p.rgb[1] += sum.g;
    p.rgb[2] += sum.b;
}

void Film::addAOV(int x, int y, int channel, float value) {
    aovs_[index(x, y) * aovNames_.size() + size_t(channel)] += value;
}

Image Film::toImage() const {
    Image img;
    img.width = settings_.bounds.width();
    img.height = settings_.bounds.height();
    img.channelNames = {"R", "G", "B"};
    for (const std::string& n : aovNames_) img.channelNames.push_back(n);
    size_t nc = img.channelNames.size(), na = aovNames_.size();
    img.pixels.assign(size_t(img.width) * size_t(img.height) * nc, 0.f);
    for (size_t i = 0; i < pixels_.size(); ++i) {
        const Pixel& p = pixels_[i];
        float* out = &img.pixels[i * nc];
        if (p.weight != 0)
            for (int c = 0; c < 3; ++c) out[c] = float(p.rgb[c] / p.weight * settings_.imagingRatio);
        for (size_t a = 0; a < na; ++a) out[3 + a] = p.count ? float(aovs_[i * na + a] / p.count) : 0.f;
    }
    return img;
}

}  // namespace lc
