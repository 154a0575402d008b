// RGB film (pbrt-v4 RGBFilm, without a spectral sensor): accumulates filter-weighted radiance per pixel
// plus named per-sample AOV channels (averaged), and turns into an Image for output.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "base/rgb.h"
#include "host/film/filter.h"
#include "host/image/image_io.h"
#include "host/parser/params.h"

namespace lc {

struct PixelBounds {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1) in full-resolution raster coordinates
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    long long area() const { return (long long)width() * height(); }
};

struct FilmSettings {
    int xResolution = 1280, yResolution = 720;
    PixelBounds bounds;            // pixels actually rendered (crop window)
    std::string filename = "pbrt.exr";
    float maxComponentValue = kInfinity;  // pbrt-v4's firefly clamp of each sample's RGB
    float imagingRatio = 1;        // ISO/100 times exposure, as pbrt-v4's default sensor applies
    bool saveFp16 = true;          // pbrt-v4's "savefp16": EXR colour as half (false: float)
};

// Film "rgb" (and "gbuffer"/"spectral", rendered as rgb with a warning). Command-line overrides of
// resolution, crop window and output file come in through the arguments that are not empty/negative.
FilmSettings createFilmSettings(const std::string& name, const ParameterDictionary& params, const FileLoc& loc);

class Film {
  public:
    Film(const FilmSettings& settings, std::unique_ptr<Filter> filter);
    const FilmSettings& settings() const { return settings_; }
    const PixelBounds& bounds() const { return settings_.bounds; }
    const Filter& filter() const { return *filter_; }

    // Registers an AOV channel before rendering; returns its index for addAOV.
    int addChannel(const std::string& name);
    const std::vector<std::string>& aovNames() const { return aovNames_; }

    // Adds one sample of pixel (x, y) in raster coordinates. Non-finite radiance is dropped and counted.
    // Each pixel is written by one thread at a time (the render loop owns tiles).
    void addSample(int x, int y, RGB L, float weight);
    // Adds sum_i weight_i L_i of samples whose weights were already added (by addSample with their other
    // radiance): what an integrator that shades a whole pixel's samples at once returns. maxcomponentvalue's
    // per-sample clamp does not apply to it.
    void addWeightedSum(int x, int y, RGB sum);
    void addAOV(int x, int y, int channel, float value);

    // RGB averaged by filter weight, AOVs by sample count; scaled by the imaging ratio.
    Image toImage() const;
    long long droppedSamples() const { return dropped_.load(); }

  private:
    struct Pixel {
        double rgb[3] = {0, 0, 0};
        double weight = 0;
        int count = 0;
    };
    size_t index(int x, int y) const {
        return size_t(y - settings_.bounds.y0) * size_t(settings_.bounds.width()) + size_t(x - settings_.bounds.x0);
    }
    FilmSettings settings_;
    std::unique_ptr<Filter> filter_;
    std::vector<Pixel> pixels_;
    std::vector<std::string> aovNames_;
    std::vector<double> aovs_;  // pixel-major: aovs_[index * aovCount + channel]
    std::atomic<long long> dropped_{0};
};

}  // namespace lc
