// The scene-loader fuzz harness (see scene_harness.h). A first parse with a scanning target decides whether the
// input may be loaded at all: it must not name files the loader would open, and it must not exceed the harness's
// resource cap (a subdivision between 2^18 and 2^24 faces: valid but slow).
#include "fuzz/scene_harness.h"

#include <algorithm>
#include <cmath>

#include "fuzz/null_target.h"
#include "host/parser/spectra.h"
#include "host/scene/scene_loader.h"

namespace lc {

namespace {

const ParsedParameter* findParam(const ParsedParameterVector& ps, const char* name) {
    for (const ParsedParameter& p : ps)
        if (p.name == name) return &p;
    return nullptr;
}

class InputScan : public NullParserTarget {
  public:
    // A "filename" parameter on any directive but Film (whose output file is not touched while loading): PLY
    // meshes, image textures and environment maps, which the loader opens with the PLY reader and OpenImageIO.
    bool opensFiles = false;
    // Would take the loader seconds and hundreds of MB although it is valid (see scan): skipped so that
    // libFuzzer does not report it as a timeout.
    bool exceedsResourceCap = false;

    void pixelFilter(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void camera(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void sampler(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void integrator(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void accelerator(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void makeNamedMedium(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void attribute(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void texture(const std::string&, const std::string&, const std::string&, ParsedParameterVector ps,
                 FileLoc loc) override {
        scanAll(ps, loc);
    }
    void material(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void makeNamedMaterial(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        scanAll(ps, loc);
    }
    void lightSource(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }
    void areaLightSource(const std::string&, ParsedParameterVector ps, FileLoc loc) override {
        scanAll(ps, loc);
    }
    void shape(const std::string&, ParsedParameterVector ps, FileLoc loc) override { scanAll(ps, loc); }

  private:
    void scanAll(const ParsedParameterVector& ps, const FileLoc& loc) {
        directive(loc);
        scan(ps);
    }
    void scan(const ParsedParameterVector& ps) {
        if (findParam(ps, "filename")) opensFiles = true;
        // A resource cap of the harness, not a finding: loopsubdiv refuses more than 2^24 faces at once
        // (regressions/scene/loader-loopsubdiv-levels-12.pbrt), but up to that a subdivision takes seconds and
        // hundreds of MB. Skip inputs between 2^18 and 2^24 faces (faces from this directive's indices, else
        // taken as 1; also for an Attribute "shape" default).
        const ParsedParameter* levels = findParam(ps, "levels");
        if (levels && !levels->ints.empty()) {
            const ParsedParameter* idx = findParam(ps, "indices");
            double faces = std::max(1.0, idx ? double(idx->ints.size() / 3) : 1.0);
            double total = faces * std::pow(4.0, double(std::max(0, levels->ints[0])));
            if (total > double(1 << 18) && total <= double(1 << 24)) exceedsResourceCap = true;
        }
    }
};

}  // namespace

HarnessResult exerciseSceneLoader(const std::string& text) {
    installFuzzFileGuard();
    HarnessResult result;
    if (text.size() > kMaxSceneFuzzInput) {
        result.skipped = true;
        return result;
    }
    InputScan scan;
    try {
        parseString(&scan, text, "<scan>", "fuzz-base");
    } catch (const SceneError&) {
        // The loader's own parse stops at the same error and reports it.
    }
    if (scan.opensFiles || scan.exceedsResourceCap) {
        result.skipped = true;
        return result;
    }
    SceneOverrides overrides;
    overrides.xResolution = overrides.yResolution = 8;  // the film allocates its pixels while loading
    overrides.spp = 1;
    setColorSpace("srgb");
    try {
        std::unique_ptr<Scene> scene = loadSceneFromString(text, overrides, "fuzz-base");
        result.directives = scan.directives();
    } catch (const SceneError& e) {
        result.sceneError = true;
        result.message = e.what();
    }
    setColorSpace("srgb");  // process-wide state the loader leaves behind
    return result;
}

}  // namespace lc
