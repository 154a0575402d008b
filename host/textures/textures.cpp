// Procedural and constant textures and the texture-parameter lookups (pbrt-v4 book chapter 10.4-10.5; the
// parameter names and defaults are pbrt-v4's). Texture evaluation has no ray differentials: patterns are
// point-sampled.
#include <cmath>
#include <functional>
#include <map>

#include "host/core/error.h"
#include "host/textures/texture_impl.h"

namespace lc {

namespace {

template <typename T>
class ConstantTexture final : public TextureOf<T> {
  public:
    explicit ConstantTexture(T v) : v_(v) {}
    T evaluate(const TextureEvalContext&) const override { return v_; }
    bool isConstant(T* value) const override {
        *value = v_;
        return true;
    }

  private:
    T v_;
};

template <typename T>
class ScaleTexture final : public TextureOf<T> {
  public:
    ScaleTexture(std::shared_ptr<TextureOf<T>> tex, std::shared_ptr<FloatTexture> scale)
        : tex_(std::move(tex)), scale_(std::move(scale)) {}
    T evaluate(const TextureEvalContext& ctx) const override {
        float s = scale_->evaluate(ctx);
        if (s == 0) return T(0);
        return tex_->evaluate(ctx) * s;
    }

  private:
    std::shared_ptr<TextureOf<T>> tex_;
    std::shared_ptr<FloatTexture> scale_;
};

template <typename T>
class MixTexture final : public TextureOf<T> {
  public:
    MixTexture(std::shared_ptr<TextureOf<T>> t1, std::shared_ptr<TextureOf<T>> t2,
               std::shared_ptr<FloatTexture> amt)
        : t1_(std::move(t1)), t2_(std::move(t2)), amount_(std::move(amt)) {}
    T evaluate(const TextureEvalContext& ctx) const override {
        float a = amount_->evaluate(ctx);
        T v1 = a != 1 ? t1_->evaluate(ctx) : T(0);
        T v2 = a != 0 ? t2_->evaluate(ctx) : T(0);
        return v1 * (1 - a) + v2 * a;
    }

  private:
    std::shared_ptr<TextureOf<T>> t1_, t2_;
    std::shared_ptr<FloatTexture> amount_;
};

// tex1 where the shading normal is along "dir", tex2 where it is perpendicular (pbrt-v4 "directionmix").
template <typename T>
class DirectionMixTexture final : public TextureOf<T> {
  public:
    DirectionMixTexture(std::shared_ptr<TextureOf<T>> t1, std::shared_ptr<TextureOf<T>> t2, const Vec3& dir)
        : t1_(std::move(t1)), t2_(std::move(t2)), dir_(dir) {}
    T evaluate(const TextureEvalContext& ctx) const override {
        float a = absDot(ctx.n, dir_);
        return t1_->evaluate(ctx) * a + t2_->evaluate(ctx) * (1 - a);
    }

  private:
    std::shared_ptr<TextureOf<T>> t1_, t2_;
    Vec3 dir_;
};

template <typename T>
class BilerpTexture final : public TextureOf<T> {
  public:
    BilerpTexture(const TextureMapping& m, T v00, T v01, T v10, T v11)
        : map_(m), v00_(v00), v01_(v01), v10_(v10), v11_(v11) {}
    T evaluate(const TextureEvalContext& ctx) const override {
        Point2 st = map_.map(ctx);
        float s = st.x, t = st.y;
        return v00_ * ((1 - s) * (1 - t)) + v10_ * (s * (1 - t)) + v01_ * ((1 - s) * t) + v11_ * (s * t);
    }

  private:
    TextureMapping map_;
    T v00_, v01_, v10_, v11_;
};

// 2D: tex1 where floor(s) + floor(t) is even; 3D: the same with the texture-space point.
template <typename T>
class CheckerboardTexture final : public TextureOf<T> {
  public:
    CheckerboardTexture(const TextureMapping& m, std::shared_ptr<TextureOf<T>> t1,
                        std::shared_ptr<TextureOf<T>> t2)
        : map_(m), t1_(std::move(t1)), t2_(std::move(t2)) {}
    CheckerboardTexture(const Transform& textureFromRender, std::shared_ptr<TextureOf<T>> t1,
                        std::shared_ptr<TextureOf<T>> t2)
        : is3D_(true), textureFromRender_(textureFromRender), t1_(std::move(t1)), t2_(std::move(t2)) {}
    T evaluate(const TextureEvalContext& ctx) const override {
        long long sum;
        if (is3D_) {
            Point3 p = textureFromRender_.applyPoint(ctx.p);
            sum = (long long)std::floor(p.x) + (long long)std::floor(p.y) + (long long)std::floor(p.z);
        } else {
            Point2 st = map_.map(ctx);
            sum = (long long)std::floor(st.x) + (long long)std::floor(st.y);
        }
        return (sum & 1) == 0 ? t1_->evaluate(ctx) : t2_->evaluate(ctx);
    }

  private:
    bool is3D_ = false;
    TextureMapping map_;
    Transform textureFromRender_;
    std::shared_ptr<TextureOf<T>> t1_, t2_;
};

// A float texture used where an RGB one is expected (gray).
class FloatAsRGBTexture final : public RGBTexture {
  public:
    explicit FloatAsRGBTexture(std::shared_ptr<FloatTexture> t) : t_(std::move(t)) {}
    RGB evaluate(const TextureEvalContext& ctx) const override { return RGB(t_->evaluate(ctx)); }

  private:
    std::shared_ptr<FloatTexture> t_;
};

const NamedTextures& namedOrEmpty(const TextureCreateContext& ctx) {
    static const NamedTextures empty;
    return ctx.named ? *ctx.named : empty;
}

template <typename T>
std::shared_ptr<TextureOf<T>> createTexture(const std::string& texClass, const ParameterDictionary& params,
                                            const TextureCreateContext& ctx) {
    const NamedTextures& named = namedOrEmpty(ctx);
    using Factory = std::function<std::shared_ptr<TextureOf<T>>()>;
    const std::map<std::string, Factory> factories = {
        {"constant",
         [&] { return std::make_shared<ConstantTexture<T>>(getValueParam<T>(params, "value", T(1))); }},
        {"scale",
         [&] {
             return std::make_shared<ScaleTexture<T>>(getTextureParam<T>(params, "tex", T(1), named),
                                                      getFloatTexture(params, "scale", 1.f, named));
         }},
        {"mix",
         [&] {
             auto t1 = getTextureParam<T>(params, "tex1", T(0), named);
             auto t2 = getTextureParam<T>(params, "tex2", T(1), named);
             return std::make_shared<MixTexture<T>>(t1, t2, getFloatTexture(params, "amount", 0.5f, named));
         }},
        {"directionmix",
         [&] {
             auto t1 = getTextureParam<T>(params, "tex1", T(0), named);
             auto t2 = getTextureParam<T>(params, "tex2", T(1), named);
             Vec3 dir = ctx.renderFromTexture.applyVector(params.getOneVector3("dir", Vec3(0, 1, 0)));
             if (lengthSquared(dir) == 0)
                 errorAt(params.locationOf("dir"), "directionmix: \"dir\" must be nonzero");
             return std::make_shared<DirectionMixTexture<T>>(t1, t2, normalize(dir));
         }},
        {"bilerp",
         [&] {
             TextureMapping m = readTextureMapping(params, ctx.renderFromTexture);
             return std::make_shared<BilerpTexture<T>>(
                 m, getValueParam<T>(params, "v00", T(0)), getValueParam<T>(params, "v01", T(1)),
                 getValueParam<T>(params, "v10", T(0)), getValueParam<T>(params, "v11", T(1)));
         }},
        {"checkerboard",
         [&]() -> std::shared_ptr<TextureOf<T>> {
             int dim = params.getOneInt("dimension", 2);
             if (dim != 2 && dim != 3)
                 errorAt(params.locationOf("dimension"),
                         "checkerboard: \"dimension\" must be 2 or 3, not " + std::to_string(dim));
             auto t1 = getTextureParam<T>(params, "tex1", T(1), named);
             auto t2 = getTextureParam<T>(params, "tex2", T(0), named);
             if (dim == 3) return std::make_shared<CheckerboardTexture<T>>(inverse(ctx.renderFromTexture), t1, t2);
             TextureMapping m = readTextureMapping(params, ctx.renderFromTexture);
             return std::make_shared<CheckerboardTexture<T>>(m, t1, t2);
         }},
        {"imagemap",
         [&]() -> std::shared_ptr<TextureOf<T>> {
             if constexpr (std::is_same_v<T, float>)
                 return createFloatImageTexture(params, ctx);
             else
                 return createRGBImageTexture(params, ctx);
         }},
    };
    auto it = factories.find(texClass);
    if (it == factories.end()) {
        std::string names;
        for (const auto& f : factories) names += (names.empty() ? "" : ", ") + f.first;
        errorAt(params.directiveLocation(),
                "unsupported texture class \"" + texClass + "\" (supported: " + names + ")");
    }
    return it->second();
}

}  // namespace

Point2 TextureMapping::mapPoint(const Point3& p) const {
    switch (kind) {
        case Spherical: {
            float len = length(p);
            if (!(len > 0)) return {0, 0};
            Vec3 w = p / len;
            float theta = std::acos(clampf(w.z, -1, 1)), phi = std::atan2(w.y, w.x);
            if (phi < 0) phi += 2 * kPi;
            return {theta * kInvPi, phi * (0.5f * kInvPi)};
        }
        case Cylindrical: return {(kPi + std::atan2(p.y, p.x)) * (0.5f * kInvPi), p.z};
        case Planar: return {du + dot(p, v1), dv + dot(p, v2)};
        default: return {0, 0};
    }
}

TextureMapping readTextureMapping(const ParameterDictionary& params, const Transform& renderFromTexture) {
    std::string mapping = params.getOneString("mapping", "uv");
    TextureMapping m;
    if (mapping == "uv") {
        m.su = params.getOneFloat("uscale", 1);
        m.sv = params.getOneFloat("vscale", 1);
    } else if (mapping == "spherical") {
        m.kind = TextureMapping::Spherical;
    } else if (mapping == "cylindrical") {
        m.kind = TextureMapping::Cylindrical;
    } else if (mapping == "planar") {
        m.kind = TextureMapping::Planar;
        m.v1 = params.getOneVector3("v1", Vec3(1, 0, 0));
        m.v2 = params.getOneVector3("v2", Vec3(0, 1, 0));
    } else {
        errorAt(params.locationOf("mapping"), "unknown texture mapping \"" + mapping +
                                                  "\" (uv, spherical, cylindrical, planar)");
    }
    // pbrt-v4 reads the deltas for uv and planar mappings only.
    if (m.kind == TextureMapping::UV || m.kind == TextureMapping::Planar) {
        m.du = params.getOneFloat("udelta", 0);
        m.dv = params.getOneFloat("vdelta", 0);
    }
    m.textureFromRender = inverse(renderFromTexture);
    return m;
}

std::shared_ptr<FloatTexture> createFloatTexture(const std::string& texClass, const ParameterDictionary& params,
                                                 const TextureCreateContext& ctx) {
    return createTexture<float>(texClass, params, ctx);
}

std::shared_ptr<RGBTexture> createRGBTexture(const std::string& texClass, const ParameterDictionary& params,
                                             const TextureCreateContext& ctx) {
    return createTexture<RGB>(texClass, params, ctx);
}

std::shared_ptr<FloatTexture> makeConstantTexture(float value) {
    return std::make_shared<ConstantTexture<float>>(value);
}
std::shared_ptr<RGBTexture> makeConstantTexture(const RGB& value) {
    return std::make_shared<ConstantTexture<RGB>>(value);
}

std::shared_ptr<FloatTexture> getFloatTexture(const ParameterDictionary& params, const std::string& name,
                                              std::optional<float> def, const NamedTextures& named) {
    std::string type = params.typeOf(name);
    if (type.empty()) return def ? std::make_shared<ConstantTexture<float>>(*def) : nullptr;
    if (type == "texture") {
        std::string tex = params.getTexture(name);
        auto it = named.floats.find(tex);
        if (it != named.floats.end()) return it->second;
        if (named.rgbs.count(tex))
            errorAt(params.locationOf(name), "\"" + name + "\" needs a float texture, but \"" + tex +
                                                 "\" is a spectrum texture");
        errorAt(params.locationOf(name), "unknown float texture \"" + tex + "\" for \"" + name + "\"");
    }
    return std::make_shared<ConstantTexture<float>>(params.getOneFloat(name, def.value_or(0)));
}

std::shared_ptr<RGBTexture> getRGBTexture(const ParameterDictionary& params, const std::string& name,
                                          std::optional<RGB> def, SpectrumType type, const NamedTextures& named) {
    std::string ptype = params.typeOf(name);
    if (ptype.empty()) return def ? std::make_shared<ConstantTexture<RGB>>(*def) : nullptr;
    if (ptype == "texture") {
        std::string tex = params.getTexture(name);
        auto it = named.rgbs.find(tex);
        if (it != named.rgbs.end()) return it->second;
        auto ft = named.floats.find(tex);
        if (ft != named.floats.end()) return std::make_shared<FloatAsRGBTexture>(ft->second);
        errorAt(params.locationOf(name), "unknown spectrum texture \"" + tex + "\" for \"" + name + "\"");
    }
    // A plain number stands for a constant gray.
    if (ptype == "float" || ptype == "integer")
        return std::make_shared<ConstantTexture<RGB>>(RGB(params.getOneFloat(name, 0)));
    std::optional<RGB> v = params.getOneRGB(name, type);
    return std::make_shared<ConstantTexture<RGB>>(v.value_or(def.value_or(RGB())));
}

}  // namespace lc
