#pragma once

#include "host/integrators/integrator.h"

namespace lc {

// Integrator "path" (pbrt-v4 13.4): parameters and defaults in PathSettings (path_tracer.h).
std::unique_ptr<Integrator> createPathIntegrator(const ParameterDictionary& params, const Scene& scene);
// Integrator "volpath" (pbrt-v4 14.2): path tracing through participating media; same parameters as "path" and
// the same code (path_tracer.cpp).
std::unique_ptr<Integrator> createVolPathIntegrator(const ParameterDictionary& params, const Scene& scene);

}  // namespace lc
