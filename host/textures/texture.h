// Float and RGB textures evaluated at a surface point (pbrt-v4 chapter 10, without ray differentials).
#pragma once

#include <map>
#include <memory>
#include <string>

#include "base/rgb.h"
#include "base/rng.h"
#include "base/vecmath.h"
#include "host/core/transform.h"
#include "host/parser/params.h"

namespace lc {

struct TextureEvalContext {
    Point3 p;    // render-space position
    Normal3 n;   // shading normal
    Point2 uv;
};

class FloatTexture {
  public:
    virtual ~FloatTexture() = default;
    virtual float evaluate(const TextureEvalContext& ctx) const = 0;
    // True, with the value, for a texture that is the same everywhere ("constant" and plain values).
    virtual bool isConstant(float* /*value*/) const { return false; }
};

class RGBTexture {
  public:
    virtual ~RGBTexture() = default;
    virtual RGB evaluate(const TextureEvalContext& ctx) const = 0;
    virtual bool isConstant(RGB* /*value*/) const { return false; }
};

struct NamedTextures {
    std::map<std::string, std::shared_ptr<FloatTexture>> floats;
    std::map<std::string, std::shared_ptr<RGBTexture>> rgbs;
};

// Everything a texture factory needs besides its parameters.
struct TextureCreateContext {
    Transform renderFromTexture;  // the CTM at the Texture directive
    std::string baseDir;          // folder of the scene file, for relative "filename"s
    const NamedTextures* named = nullptr;
};

// Texture "name" "float"|"spectrum" "class" ...: imagemap, constant, scale, mix, checkerboard.
// Unknown class or bad parameters: SceneError at the directive or parameter.
std::shared_ptr<FloatTexture> createFloatTexture(const std::string& texClass, const ParameterDictionary& params,
                                                 const TextureCreateContext& ctx);
std::shared_ptr<RGBTexture> createRGBTexture(const std::string& texClass, const ParameterDictionary& params,
                                             const TextureCreateContext& ctx);

// Material/texture parameter that may be a value or a "texture" reference: constant textures for values.
// Returns nullptr when absent and def is null; SceneError when it names an unknown texture.
std::shared_ptr<FloatTexture> getFloatTexture(const ParameterDictionary& params, const std::string& name,
                                              std::optional<float> def, const NamedTextures& named);
std::shared_ptr<RGBTexture> getRGBTexture(const ParameterDictionary& params, const std::string& name,
                                          std::optional<RGB> def, SpectrumType type, const NamedTextures& named);

// pbrt-v4's alpha cutout test (shape parameter "alpha"): a hole where alpha <= 0, solid where alpha >= 1 (and
// NaN), and in between a hole with probability 1 - alpha, decided by `key` (a hash of the ray or the point), so
// that the same query always gets the same answer.
inline bool alphaMasked(float alpha, uint64_t key) {
    if (!(alpha < 1)) return false;
    if (alpha <= 0) return true;
    return float(key >> 40) * 0x1p-24f >= alpha;
}
// The key of the alpha test at a point (emitters' holes; pbrt-v4 hashes the point).
inline uint64_t alphaPointKey(const Point3& p) {
    return hashValues(floatBits(p.x) << 32 | floatBits(p.y), floatBits(p.z));
}

// Textures with one value everywhere.
std::shared_ptr<FloatTexture> makeConstantTexture(float value);
std::shared_ptr<RGBTexture> makeConstantTexture(const RGB& value);

}  // namespace lc
