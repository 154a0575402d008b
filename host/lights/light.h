// Light sources (pbrt-v4 chapter 12), in RGB. Emitted quantities are radiance (area, infinite), intensity
// (point, spot) or irradiance-like radiance scale (distant), all already multiplied by "scale"/"power".
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/rgb.h"
#include "host/core/interaction.h"
#include "host/core/transform.h"
#include "host/parser/params.h"
#include "host/textures/texture.h"

namespace lc {

class Shape;

enum class LightType {
    DeltaPosition,   // point, spot
    DeltaDirection,  // distant
    Area,            // diffuse area light on one shape primitive
    Infinite,        // uniform or image environment
};

// Where light is sampled from: a surface point (n != 0) or a point in a medium (n == 0).
struct LightSampleContext {
    Point3 p;
    Normal3 n;   // geometric normal, or zero in media
    float time = 0;
};

struct LightLiSample {
    RGB L;            // radiance (or intensity / d^2 for delta lights) arriving at ctx.p along -wi
    Vec3 wi;          // unit direction from ctx.p toward the light
    float pdf = 0;    // solid angle density (1 for delta lights)
    Point3 pLight;    // point on the light (far away along wi for distant and infinite lights)
    Normal3 nLight;   // light normal at pLight (zero for point lights)
    bool isDeltaLight = false;
};

// An emitted ray, for light tracing and VPL generation (issue: lightcuts VPLs).
struct LightLeSample {
    Ray ray;
    RGB L;             // emitted radiance along the ray (intensity for point/spot)
    Normal3 n;         // surface normal at the origin (zero for point/spot/distant/infinite)
    float pdfPos = 0;  // area density of the origin (1 for delta positions)
    float pdfDir = 0;  // solid angle density of the direction (1 for delta directions)
};

class Light {
  public:
    virtual ~Light() = default;
    virtual LightType type() const = 0;
    // Called once the scene bounds are known (distant and infinite lights need the scene's bounding sphere).
    virtual void preprocess(const Bounds3& sceneBounds) { (void)sceneBounds; }
    // Total emitted power (RGB), used for light selection.
    virtual RGB phi() const = 0;
    virtual std::optional<LightLiSample> sampleLi(const LightSampleContext& ctx, Point2 u) const = 0;
    // Solid angle density sampleLi would give for direction wi (0 for delta lights). For area lights, `hit` is
    // the point where the ray along wi hits this light.
    virtual float pdfLi(const LightSampleContext& ctx, const Vec3& wi, const SurfaceInteraction* hit) const = 0;
    // Area lights: radiance leaving point p with normal n in direction w (0 on the back of one-sided lights).
    virtual RGB L(const Point3& p, const Normal3& n, Point2 uv, const Vec3& w) const { return {}; }
    // Infinite lights: radiance arriving along a ray that escapes the scene.
    virtual RGB Le(const Ray& ray) const { return {}; }
    virtual std::optional<LightLeSample> sampleLe(Point2 u1, Point2 u2, float time) const = 0;
    virtual std::string toString() const = 0;
};

struct LightCreateContext {
    Transform renderFromLight;  // CTM at the LightSource / AreaLightSource directive
    std::string baseDir;        // folder of the scene file, for "filename"
    FileLoc loc;
};

// LightSource "name" ...: point, spot, distant, infinite (uniform "L", or "filename": square equal-area images
// as pbrt-v4 writes them, or lat-long (2:1) .exr/.hdr/.pfm maps, detected by aspect ratio), goniometric and
// projection are SceneErrors naming the supported set. Parameters and their normalizations ("power",
// "illuminance") are tabled in light_factory.cpp; ends with params.checkUnused(). The concrete classes are in
// point_light.h, spot_light.h, distant_light.h, infinite_lights.h and diffuse_area_light.h.
std::shared_ptr<Light> createLight(const std::string& name, const ParameterDictionary& params,
                                   const LightCreateContext& ctx);

// AreaLightSource "diffuse" ... on `shape`: one light per primitive. Parameters "L", "twosided", "scale",
// "power" (the power of the whole shape: pi * L * the sum of all primitives' areas, doubled when two-sided).
// "filename" (image emission) is a SceneError for now. Ends with params.checkUnused(). `alpha`: the shape's
// cutout mask (null: none); its holes do not emit.
std::vector<std::shared_ptr<Light>> createDiffuseAreaLights(const ParameterDictionary& params,
                                                            std::shared_ptr<const Shape> shape,
                                                            const LightCreateContext& ctx,
                                                            std::shared_ptr<const FloatTexture> alpha = nullptr);

}  // namespace lc
