#include "host/integrators/integrator.h"
#include "host/integrators/many_lights/host_adapter.h"
#include "host/integrators/path/path.h"

namespace lc {

const std::vector<IntegratorInfo>& integratorRegistry() {
    // Adding an integrator: one folder under integrators/ and one line here.
    static const std::vector<IntegratorInfo> registry = {
        {"path", "unidirectional path tracing with next-event estimation and MIS", createPathIntegrator},
        {"volpath", "path tracing with participating media (homogeneous)", createVolPathIntegrator},
        {"vpl", "brute force over every virtual point light (the reference of lightcuts)", createVPLIntegrator},
        {"lightcuts", "lightcuts over virtual point lights (Walter et al. 2005)", createLightcutsIntegrator},
        {"mdlc", "multidimensional lightcuts: one cut per pixel over its gather points (Walter et al. 2006)",
         createMdlcIntegrator},
        {"mrcs", "matrix row-column sampling: sampled rows, clustered columns over the image (Hasan et al. 2007)",
         createMrcsIntegrator},
    };
    return registry;
}

std::unique_ptr<Integrator> createIntegrator(const SceneEntity& entity, const Scene& scene) {
    for (const IntegratorInfo& info : integratorRegistry()) {
        if (info.name != entity.name) continue;
        std::unique_ptr<Integrator> integrator = info.create(entity.params, scene);
        entity.params.checkUnused();
        return integrator;
    }
    std::string names;
    for (const IntegratorInfo& info : integratorRegistry()) names += (names.empty() ? "" : ", ") + info.name;
    errorAt(entity.loc, "integrator \"" + entity.name + "\" is not available (available: " + names +
                            "); choose another with --integrator NAME");
}

}  // namespace lc
