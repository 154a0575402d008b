// A loaded scene: geometry on Embree, lights, camera, film, sampler and the integrator the file asks for.
// Owns every object that the integrators see through raw pointers.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/sampling.h"
#include "host/accel/scene_geometry.h"
#include "host/cameras/camera.h"
#include "host/film/film.h"
#include "host/lights/light.h"
#include "host/materials/material.h"
#include "host/media/medium.h"
#include "host/parser/params.h"
#include "host/samplers/sampler.h"

namespace lc {

// A directive kept as written, for objects created after the whole file is read (integrator) or whose
// creation depends on command-line overrides (film, sampler).
struct SceneEntity {
    std::string name;
    ParameterDictionary params;
    FileLoc loc;
};

class Scene {
  public:
    std::string filename;   // the scene file ("" for scenes from strings)
    SceneGeometry geometry;
    std::vector<std::shared_ptr<Light>> lights;     // every light, area lights included
    std::vector<const Light*> infiniteLights;       // escaped rays gather these
    std::unique_ptr<Camera> camera;
    std::unique_ptr<Film> film;
    std::unique_ptr<Sampler> sampler;
    SceneEntity integrator;                          // the Integrator directive (default: volpath)
    Distribution1D lightDistribution;                // lights chosen in proportion to their power
    float rayOffsetFloor = 1;                        // min(1, largest geometry coordinate): interaction.h
    bool hasMedia = false;                           // any medium in the scene (camera or interface)
    FileLoc mediaLoc;                                // where the first medium enters (a shape's or the camera's)
    std::string colorSpace = "srgb";                 // the film's RGB space (ColorSpace before WorldBegin)

    // Owned storage for what the pointers above refer to.
    std::vector<std::shared_ptr<Material>> materials;
    std::vector<std::shared_ptr<Medium>> media;
    NamedTextures textures;

    // Light selection for next-event estimation (power-proportional, as pbrt-v4's "power" light sampler).
    const Light* sampleLight(float u, float* pmf) const;
    float lightPmf(const Light* light) const;
    // Finishes setup after all geometry is committed: light preprocess and the selection distribution.
    void finalize();

  private:
    std::vector<std::pair<const Light*, size_t>> lightIndex_;  // sorted by pointer, for lightPmf
};

}  // namespace lc
