// One render from start to finish: load the scene, build the integrator, render, write the image safely.
// Shared by the lcrender command line and the integration tests.
#pragma once

#include <atomic>
#include <string>

#include "host/core/stats.h"
#include "host/image/image_io.h"
#include "host/scene/scene_loader.h"

namespace lc {

struct RenderOptions {
    std::string sceneFile;
    SceneOverrides overrides;
    int nThreads = 0;            // 0: all hardware threads
    bool quiet = false;
    std::string statsFile;       // "": no JSON file
    OutputSettings output;       // OCIO config, display and view for PNG/JPEG
    bool writeImage = true;      // tests may keep the image in memory only
};

struct RenderResult {
    Image image;
    Stats stats;
    std::string outputFile;      // the file written (the partial file when cancelled)
    std::string integratorDescription;
    bool cancelled = false;
};

// Renders a loaded scene with its integrator into memory (no file written).
RenderResult renderScene(Scene& scene, const RenderOptions& options, const std::atomic<bool>* cancel = nullptr);

// Throws SceneError for scene problems and std::runtime_error for I/O failures. When `cancel` turns true the
// workers stop after their current tile and the image is written to "<name>.partial<ext>", never the target.
RenderResult runRender(const RenderOptions& options, const std::atomic<bool>* cancel = nullptr);

// The bundled default scene (scenes/cornell-box/scene-v4.pbrt of the source or install tree).
std::string defaultScenePath();

}  // namespace lc
