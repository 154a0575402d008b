#include "host/render/render_job.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include "host/core/interaction.h"
#include "host/integrators/integrator.h"
#include "host/core/progress.h"

namespace lc {

static bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

std::string defaultScenePath() {
    const std::string rel = "scenes/cornell-box/scene-v4.pbrt";
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
    if (n > 0) {
        std::string dir(exe, size_t(n));
        dir = dir.substr(0, dir.find_last_of('/'));
        for (const std::string& c : {dir + "/../share/lightcuts/" + rel, dir + "/../../" + rel, dir + "/../" + rel})
            if (fileExists(c)) return c;
    }
    return std::string(LC_SOURCE_DIR) + "/" + rel;
}

static std::string partialName(const std::string& path) {
    size_t dot = path.find_last_of('.');
    size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ".partial";
    return path.substr(0, dot) + ".partial" + path.substr(dot);
}

RenderResult renderScene(Scene& scene, const RenderOptions& options, const std::atomic<bool>* cancel) {
    RenderResult result;
    auto t1 = std::chrono::steady_clock::now();
    rayOffsetFloor() = scene.rayOffsetFloor;  // before the integrator's preprocessing traces rays
    std::unique_ptr<Integrator> integrator = createIntegrator(scene.integrator, scene);
    int nThreads = options.nThreads > 0 ? options.nThreads : int(std::max(1u, std::thread::hardware_concurrency()));
    const PixelBounds& b = scene.film->bounds();
    ProgressReporter progress(b.area(), "Rendering", options.quiet);
    RenderContext ctx{scene, *scene.film, *scene.sampler, nThreads, &progress, cancel, &result.stats};
    integrator->render(ctx);
    progress.finish();
    auto t2 = std::chrono::steady_clock::now();
    result.cancelled = cancel && cancel->load();
    result.image = scene.film->toImage();

    Stats& st = result.stats;
    st.set("scene", scene.filename);
    st.set("integrator", integrator->name());
    st.set("integrator_settings", integrator->toString());
    st.set("sampler", scene.sampler->name());
    st.set("spp", double(scene.sampler->samplesPerPixel()));
    st.set("resolution", std::to_string(scene.film->settings().xResolution) + "x" +
                             std::to_string(scene.film->settings().yResolution));
    st.set("pixels_rendered", double(b.area()));
    st.set("threads", double(nThreads));
    st.set("render_seconds", std::chrono::duration<double>(t2 - t1).count());
    st.set("light_count", double(scene.lights.size()));
    st.set("primitive_count", double(scene.geometry.primitiveCount()));
    st.set("dropped_nonfinite_samples", double(scene.film->droppedSamples()));
    st.set("cancelled", result.cancelled ? 1.0 : 0.0);
    integrator->reportStats(st);
    result.integratorDescription = integrator->toString();
    return result;
}

static void checkOutputExtension(const std::string& outfile, const std::string& sceneFile) {
    // Fail before rendering, not after, when the output format is unknown (the writer's own test: a name
    // such as "dir/.exr" has no extension).
    if (!isWritableImagePath(outfile))
        errorAt(FileLoc{sceneFile}, "output file \"" + outfile +
                                        "\" has an unsupported extension (use .exr, .png, .jpg or .tif)");
}

RenderResult runRender(const RenderOptions& options, const std::atomic<bool>* cancel) {
    auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<Scene> scene = loadScene(options.sceneFile, options.overrides);
    const std::string outfile = scene->film->settings().filename;
    checkOutputExtension(outfile, options.sceneFile);
    double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    RenderResult result = renderScene(*scene, options, cancel);
    Stats& st = result.stats;
    st.set("scene_load_seconds", loadSeconds);
    result.outputFile = result.cancelled ? partialName(outfile) : outfile;
    if (options.writeImage) {
        OutputSettings out = options.output;
        out.exrColorAsHalf = scene->film->settings().saveFp16;
        // The pixels are linear RGB in the film's space: name it so the OCIO display transform starts right.
        static const std::map<std::string, std::string> ocioSpaces = {{"srgb", "Linear Rec.709"},
                                                                     {"rec2020", "Linear Rec.2020"},
                                                                     {"aces2065-1", "ACES2065-1"},
                                                                     {"dci-p3", "Linear P3-D65"}};
        if (out.colorSpace.empty() && scene->colorSpace != "srgb" && ocioSpaces.count(scene->colorSpace))
            out.colorSpace = ocioSpaces.at(scene->colorSpace);
        out.metadata["lightcuts:colorspace"] = scene->colorSpace;
        out.metadata["lightcuts:integrator"] = result.integratorDescription;
        out.metadata["lightcuts:spp"] = std::to_string(scene->sampler->samplesPerPixel());
        out.metadata["lightcuts:render_seconds"] = std::to_string(st.number("render_seconds"));
        out.metadata["lightcuts:scene"] = options.sceneFile;
        if (result.cancelled) out.metadata["lightcuts:partial"] = "cancelled before completion";
        writeImage(result.outputFile, result.image, out);
    }
    st.set("total_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!options.statsFile.empty()) {
        std::string tmp = options.statsFile + ".tmp";
        {
            std::ofstream f(tmp);
            f << st.toJson();
            if (!f) throw std::runtime_error("cannot write statistics file \"" + options.statsFile + "\"");
        }
        if (std::rename(tmp.c_str(), options.statsFile.c_str()) != 0)
            throw std::runtime_error("cannot write statistics file \"" + options.statsFile + "\"");
    }
    return result;
}

}  // namespace lc
