#include "host/scene/scene_loader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "host/parser/parser.h"
#include "host/parser/spectra.h"

namespace lc {
namespace {

constexpr int kStartTransformBit = 1, kEndTransformBit = 2, kAllTransformBits = 3;

std::string folderOf(const std::string& path) {
    size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
}

// What AttributeBegin saves and AttributeEnd restores (pbrt-v4's GraphicsState).
struct GraphicsState {
    Transform ctm[2];
    int activeTransformBits = kAllTransformBits;
    bool reverseOrientation = false;
    std::shared_ptr<Material> material;
    std::optional<SceneEntity> areaLight;
    std::string insideMedium, outsideMedium;
    std::map<std::string, ParsedParameterVector> attributeDefaults;  // "shape", "light", ...
    std::string colorSpace = "srgb";
};

struct ObjectDefinition {
    int id = -1;
    FileLoc loc;
};

class SceneBuilder : public ParserTarget {
  public:
    SceneBuilder(Scene* scene, const SceneOverrides& overrides, std::string baseDir)
        : scene_(scene), overrides_(overrides), baseDir_(std::move(baseDir)) {
        gs_.material = createMaterial("diffuse", ParameterDictionary({}, {}), scene_->textures, namedMaterials_, {});
        scene_->materials.push_back(gs_.material);
        setColorSpace("srgb");
    }

    // --- Options block ---
    void option(const std::string& name, const std::string& value, FileLoc loc) override {
        if (name == "seed") {
            // An integer, as pbrt-v4's Option "integer seed" (from_chars: no exceptions, no locale).
            long long v = 0;
            auto r = std::from_chars(value.data(), value.data() + value.size(), v);
            if (r.ec != std::errc() || r.ptr != value.data() + value.size())
                errorAt(loc, "Option \"seed\" needs an integer, got \"" + value + "\"");
            seed_ = uint64_t(v);
        } else if (name == "disablepixeljitter" || name == "disabletexturefiltering" ||
                   name == "disablewavelengthjitter" || name == "wavefront" || name == "rendercoordsys" ||
                   name == "forcediffuse" || name == "displacementedgescale" || name == "msereferenceimage" ||
                   name == "msereferenceout") {
            warnOnce(loc, "Option \"" + name + "\" is accepted and ignored");
        } else {
            errorAt(loc, "unknown option \"" + name + "\"");
        }
    }
    void colorSpace(const std::string& name, FileLoc loc) override {
        if (!setColorSpace(name))
            errorAt(loc, "unknown color space \"" + name + "\" (supported: srgb, rec2020, aces2065-1, dci-p3)");
        gs_.colorSpace = name;
    }

    // --- Transforms ---
    template <typename F>
    void forActive(F f) {
        for (int i = 0; i < 2; ++i)
            if (gs_.activeTransformBits & (1 << i)) gs_.ctm[i] = f(gs_.ctm[i]);
    }
    void applyOrError(const FileLoc& loc, const std::function<Transform()>& make) {
        Transform t;
        try {
            t = make();
        } catch (const std::invalid_argument& e) {
            errorAt(loc, e.what());
        }
        forActive([&](const Transform& ctm) { return ctm * t; });
    }
    void identity(FileLoc) override { forActive([](const Transform&) { return Transform(); }); }
    void translate(float dx, float dy, float dz, FileLoc loc) override {
        applyOrError(loc, [&] { return lc::translate(Vec3(dx, dy, dz)); });
    }
    void scale(float sx, float sy, float sz, FileLoc loc) override {
        applyOrError(loc, [&] { return lc::scale(sx, sy, sz); });
    }
    void rotate(float angle, float ax, float ay, float az, FileLoc loc) override {
        applyOrError(loc, [&] { return lc::rotate(angle, Vec3(ax, ay, az)); });
    }
    void lookAt(float ex, float ey, float ez, float lx, float ly, float lz, float ux, float uy, float uz,
                FileLoc loc) override {
        applyOrError(loc, [&] { return lc::lookAt(Point3(ex, ey, ez), Point3(lx, ly, lz), Vec3(ux, uy, uz)); });
    }
    static Transform fromColumnMajor(const std::array<float, 16>& m) {
        // pbrt's Transform/ConcatTransform list the matrix column by column.
        Matrix4 mat;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) mat.m[i][j] = m[size_t(j * 4 + i)];
        return Transform(mat);
    }
    void concatTransform(const std::array<float, 16>& m, FileLoc loc) override {
        applyOrError(loc, [&] { return fromColumnMajor(m); });
    }
    void transform(const std::array<float, 16>& m, FileLoc loc) override {
        Transform t;
        try {
            t = fromColumnMajor(m);
        } catch (const std::invalid_argument& e) {
            errorAt(loc, e.what());
        }
        forActive([&](const Transform&) { return t; });
    }
    void coordinateSystem(const std::string& name, FileLoc) override {
        namedCoordinateSystems_[name] = {gs_.ctm[0], gs_.ctm[1]};
    }
    void coordSysTransform(const std::string& name, FileLoc loc) override {
        auto it = namedCoordinateSystems_.find(name);
        if (it == namedCoordinateSystems_.end()) errorAt(loc, "unknown coordinate system \"" + name + "\"");
        gs_.ctm[0] = it->second.first;
        gs_.ctm[1] = it->second.second;
    }
    void activeTransformAll(FileLoc) override { gs_.activeTransformBits = kAllTransformBits; }
    void activeTransformEndTime(FileLoc) override { gs_.activeTransformBits = kEndTransformBit; }
    void activeTransformStartTime(FileLoc) override { gs_.activeTransformBits = kStartTransformBit; }
    void transformTimes(float start, float end, FileLoc loc) override {
        if (!(end >= start)) errorAt(loc, "TransformTimes: end time must not precede start time");
        time0_ = start;
        time1_ = end;
    }
    void transformBegin(FileLoc) override { transformStack_.push_back({gs_.ctm[0], gs_.ctm[1]}); }
    void transformEnd(FileLoc loc) override {
        if (transformStack_.empty()) errorAt(loc, "TransformEnd without matching TransformBegin");
        gs_.ctm[0] = transformStack_.back().first;
        gs_.ctm[1] = transformStack_.back().second;
        transformStack_.pop_back();
    }
    void reverseOrientation(FileLoc) override { gs_.reverseOrientation = !gs_.reverseOrientation; }

    // --- Rendering options (before WorldBegin) ---
    void requireOptionsBlock(const char* what, const FileLoc& loc) {
        if (inWorld_) errorAt(loc, std::string(what) + " is not allowed after WorldBegin");
    }
    void requireWorldBlock(const char* what, const FileLoc& loc) {
        if (!inWorld_) errorAt(loc, std::string(what) + " is only allowed after WorldBegin");
    }
    void camera(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireOptionsBlock("Camera", loc);
        camera_ = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
        cameraFromWorld_ = {gs_.ctm[0], gs_.ctm[1]};
        // Render space is world space translated to the camera's position (pbrt-v4's default "cameraworld"):
        // a scene far from the origin gets small coordinates again, so float hit points and ray offsets stay
        // accurate. The camera position comes from the stored inverse (for LookAt: the eye point, exactly).
        renderFromWorld_ = lc::translate(-inverse(gs_.ctm[0]).applyPoint(Point3(0, 0, 0)));
        cameraMedium_ = gs_.outsideMedium;
        namedCoordinateSystems_["camera"] = {inverse(gs_.ctm[0]), inverse(gs_.ctm[1])};
    }
    void sampler(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireOptionsBlock("Sampler", loc);
        sampler_ = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
    }
    void film(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireOptionsBlock("Film", loc);
        film_ = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
    }
    void pixelFilter(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireOptionsBlock("PixelFilter", loc);
        filter_ = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
    }
    void integrator(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireOptionsBlock("Integrator", loc);
        scene_->integrator = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
    }
    void accelerator(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireOptionsBlock("Accelerator", loc);
        ParameterDictionary dict(std::move(params), loc);
        for (const ParsedParameter& p : dict.parameters()) dict.markUsed(p.name);
        warnOnce(loc, "Accelerator \"" + name + "\" is ignored: geometry is always on Embree's BVH");
    }
    void makeNamedMedium(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        ParameterDictionary dict(std::move(params), loc);
        addDefaults(dict, "medium");
        std::string type = dict.getOneString("type", "");
        if (type.empty()) errorAt(loc, "MakeNamedMedium \"" + name + "\" needs a \"string type\"");
        if (media_.count(name)) errorAt(loc, "medium \"" + name + "\" is defined twice");
        auto medium = createMedium(type, dict, toRender(gs_.ctm[0]), loc);
        dict.checkUnused();
        media_[name] = medium;
        scene_->media.push_back(medium);
    }
    void mediumInterface(const std::string& inside, const std::string& outside, FileLoc) override {
        gs_.insideMedium = inside;
        gs_.outsideMedium = outside;
    }

    // --- World block ---
    void worldBegin(FileLoc loc) override {
        requireOptionsBlock("WorldBegin", loc);
        inWorld_ = true;
        scene_->colorSpace = gs_.colorSpace;
        gs_.ctm[0] = gs_.ctm[1] = Transform();
        gs_.activeTransformBits = kAllTransformBits;
        namedCoordinateSystems_["world"] = {Transform(), Transform()};
    }
    void attributeBegin(FileLoc loc) override {
        stack_.push_back(gs_);
        stackLocs_.push_back(loc);
    }
    void attributeEnd(FileLoc loc) override {
        if (stack_.empty()) errorAt(loc, "AttributeEnd without matching AttributeBegin");
        gs_ = std::move(stack_.back());
        stack_.pop_back();
        stackLocs_.pop_back();
        setColorSpace(gs_.colorSpace);
    }
    void attribute(const std::string& target, ParsedParameterVector params, FileLoc loc) override {
        static const std::set<std::string> targets = {"shape", "light", "material", "medium", "texture"};
        if (!targets.count(target))
            errorAt(loc, "Attribute target \"" + target + "\" unknown (shape, light, material, medium, texture)");
        for (ParsedParameter& p : params) {
            p.isDefault = true;
            gs_.attributeDefaults[target].push_back(std::move(p));
        }
    }
    void addDefaults(ParameterDictionary& dict, const std::string& target) const {
        auto it = gs_.attributeDefaults.find(target);
        if (it != gs_.attributeDefaults.end()) dict.addDefaults(it->second);
    }
    void texture(const std::string& name, const std::string& type, const std::string& texClass,
                 ParsedParameterVector params, FileLoc loc) override {
        requireWorldBlock("Texture", loc);
        ParameterDictionary dict(std::move(params), loc);
        addDefaults(dict, "texture");
        TextureCreateContext ctx{toRender(gs_.ctm[0]), baseDir_, &scene_->textures};
        if (type == "float") {
            if (scene_->textures.floats.count(name)) warn(loc, "float texture \"" + name + "\" redefined");
            scene_->textures.floats[name] = createFloatTexture(texClass, dict, ctx);
        } else if (type == "spectrum" || type == "color" || type == "rgb") {
            if (scene_->textures.rgbs.count(name)) warn(loc, "spectrum texture \"" + name + "\" redefined");
            scene_->textures.rgbs[name] = createRGBTexture(texClass, dict, ctx);
        } else {
            errorAt(loc, "texture type \"" + type + "\" unknown (float or spectrum)");
        }
        dict.checkUnused();
    }
    void material(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireWorldBlock("Material", loc);
        ParameterDictionary dict(std::move(params), loc);
        addDefaults(dict, "material");
        gs_.material = createMaterial(name, dict, scene_->textures, namedMaterials_, loc, baseDir_);
        dict.checkUnused();
        scene_->materials.push_back(gs_.material);
    }
    void makeNamedMaterial(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireWorldBlock("MakeNamedMaterial", loc);
        ParameterDictionary dict(std::move(params), loc);
        addDefaults(dict, "material");
        std::string type = dict.getOneString("type", "");
        if (type.empty()) errorAt(loc, "MakeNamedMaterial \"" + name + "\" needs a \"string type\"");
        if (namedMaterials_.count(name)) errorAt(loc, "named material \"" + name + "\" redefined");
        auto m = createMaterial(type, dict, scene_->textures, namedMaterials_, loc, baseDir_);
        dict.checkUnused();
        namedMaterials_[name] = m;
        scene_->materials.push_back(m);
    }
    void namedMaterial(const std::string& name, FileLoc loc) override {
        requireWorldBlock("NamedMaterial", loc);
        auto it = namedMaterials_.find(name);
        if (it == namedMaterials_.end()) errorAt(loc, "named material \"" + name + "\" is not defined");
        gs_.material = it->second;
    }
    void lightSource(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireWorldBlock("LightSource", loc);
        ParameterDictionary dict(std::move(params), loc);
        addDefaults(dict, "light");
        if (gs_.ctm[0] != gs_.ctm[1]) warnOnce(loc, "animated lights are placed at their start transform");
        auto light = createLight(name, dict, LightCreateContext{toRender(gs_.ctm[0]), baseDir_, loc});
        dict.checkUnused();
        if (light->type() == LightType::Infinite) scene_->infiniteLights.push_back(light.get());
        scene_->lights.push_back(light);
    }
    void areaLightSource(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireWorldBlock("AreaLightSource", loc);
        if (name != "diffuse") errorAt(loc, "unknown area light \"" + name + "\" (supported: diffuse)");
        gs_.areaLight = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
        addDefaults(gs_.areaLight->params, "light");
    }

    const Medium* findMedium(const std::string& name, const FileLoc& loc) const {
        if (name.empty()) return nullptr;
        auto it = media_.find(name);
        if (it == media_.end()) errorAt(loc, "medium \"" + name + "\" is not defined");
        return it->second.get();
    }

    // A shape's "alpha": a float in [0, 1] (1, solid, needs no mask; above 1 counts as 1, as in pbrt-v4) or a
    // float texture.
    std::shared_ptr<const FloatTexture> readAlpha(const ParameterDictionary& dict) const {
        if (!dict.has("alpha")) return nullptr;
        if (dict.typeOf("alpha") == "texture")
            return getFloatTexture(dict, "alpha", std::nullopt, scene_->textures);
        float a = dict.getOneFloat("alpha", 1);
        if (!(a >= 0)) errorAt(dict.locationOf("alpha"), "\"alpha\" must be a number in [0, 1]");
        return a < 1 ? makeConstantTexture(a) : nullptr;
    }

    void shape(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        requireWorldBlock("Shape", loc);
        ParameterDictionary dict(std::move(params), loc);
        addDefaults(dict, "shape");
        bool animated = gs_.ctm[0] != gs_.ctm[1];
        // Shapes of an object definition stay in the object's space: the instance carries render space.
        Transform objectToTarget = currentObject_ ? gs_.ctm[0] : toRender(gs_.ctm[0]);
        ShapeCreateContext ctx{animated ? Transform() : objectToTarget, gs_.reverseOrientation, baseDir_, loc};
        if (animated && gs_.ctm[0].swapsHandedness()) ctx.reverseOrientation = !ctx.reverseOrientation;
        std::vector<std::shared_ptr<Shape>> shapes = createShapes(name, dict, ctx);
        // The area light's parameters are read (and checked) once per shape.
        PrimitiveAttributes base;
        base.alpha = readAlpha(dict);
        base.material = gs_.material.get();
        const Medium* inside = findMedium(gs_.insideMedium, loc);
        const Medium* outside = findMedium(gs_.outsideMedium, loc);
        base.mediumInterface = {inside, outside};
        base.hasMediumInterface = inside != outside;
        if (base.hasMediumInterface && !scene_->hasMedia) scene_->hasMedia = true, scene_->mediaLoc = loc;
        for (auto& shape : shapes) {
            PrimitiveAttributes attrs = base;
            if (gs_.areaLight) {
                if (currentObject_) {
                    warnOnce(loc, "area lights inside object instances are ignored (as in pbrt-v4)");
                } else if (animated) {
                    errorAt(loc, "animated area lights are not supported");
                } else {
                    auto lights = createDiffuseAreaLights(
                        gs_.areaLight->params, shape,
                        LightCreateContext{toRender(gs_.ctm[0]), baseDir_, gs_.areaLight->loc}, base.alpha);
                    for (auto& l : lights) {
                        attrs.areaLights.push_back(l.get());
                        scene_->lights.push_back(l);
                    }
                }
            }
            if (currentObject_)
                scene_->geometry.addShapeToObject(currentObject_->id, shape, std::move(attrs));
            else if (animated)
                scene_->geometry.addAnimatedShape(
                    shape, std::move(attrs),
                    AnimatedTransform{toRender(gs_.ctm[0]), toRender(gs_.ctm[1]), time0_, time1_});
            else
                scene_->geometry.addShape(shape, std::move(attrs));
        }
        // A shape that made no primitives (a mesh of zero-area triangles, dropped with a warning) created no
        // light, so its area light's parameters were never read: they are not misspelled.
        if (gs_.areaLight && !shapes.empty()) gs_.areaLight->params.checkUnused();
        dict.checkUnused();
    }
    void objectBegin(const std::string& name, FileLoc loc) override {
        requireWorldBlock("ObjectBegin", loc);
        if (currentObject_) errorAt(loc, "ObjectBegin inside another object definition");
        if (objects_.count(name)) errorAt(loc, "object \"" + name + "\" redefined");
        attributeBegin(loc);
        currentObject_ = ObjectDefinition{scene_->geometry.createObject(name), loc};
        objects_[name] = *currentObject_;
    }
    void objectEnd(FileLoc loc) override {
        if (!currentObject_) errorAt(loc, "ObjectEnd without ObjectBegin");
        currentObject_.reset();
        attributeEnd(loc);
    }
    void objectInstance(const std::string& name, FileLoc loc) override {
        requireWorldBlock("ObjectInstance", loc);
        if (currentObject_) errorAt(loc, "ObjectInstance inside an object definition");
        auto it = objects_.find(name);
        if (it == objects_.end()) errorAt(loc, "object \"" + name + "\" is not defined");
        scene_->geometry.addObjectInstance(
            it->second.id, AnimatedTransform{toRender(gs_.ctm[0]), toRender(gs_.ctm[1]), time0_, time1_});
    }

    void endOfFiles() override {
        if (!stack_.empty()) warn(stackLocs_.back(), "AttributeBegin without matching AttributeEnd");
    }

    // Creates what had to wait for the whole file: film, camera, sampler; then commits geometry.
    void finish(const std::string& filename) {
        scene_->filename = filename;
        uint64_t seed = overrides_.seed.value_or(seed_);

        FilmSettings fs = createFilmSettings(film_.name, film_.params, film_.loc);
        if (overrides_.xResolution > 0) {
            fs.xResolution = overrides_.xResolution;
            fs.yResolution = overrides_.yResolution;
            fs.bounds = {0, 0, fs.xResolution, fs.yResolution};
        }
        if (overrides_.cropWindow) {
            const auto& c = *overrides_.cropWindow;
            fs.bounds = {int(std::ceil(fs.xResolution * c[0])), int(std::ceil(fs.yResolution * c[2])),
                         int(std::ceil(fs.xResolution * c[1])), int(std::ceil(fs.yResolution * c[3]))};
            if (fs.bounds.width() <= 0 || fs.bounds.height() <= 0) errorAt({}, "--cropwindow selects no pixels");
        }
        if (!overrides_.outfile.empty()) fs.filename = overrides_.outfile;
        film_.params.checkUnused();
        std::unique_ptr<Filter> filter = createFilter(filter_.name, filter_.params, filter_.loc);
        filter_.params.checkUnused();
        scene_->film = std::make_unique<Film>(fs, std::move(filter));

        CameraSettings cs;
        cs.xResolution = fs.xResolution;
        cs.yResolution = fs.yResolution;
        cs.shutterOpen = camera_.params.getOneFloat("shutteropen", 0.f);
        cs.shutterClose = camera_.params.getOneFloat("shutterclose", 1.f);
        if (cs.shutterClose < cs.shutterOpen)
            errorAt(camera_.params.locationOf("shutterclose"), "\"shutterclose\" precedes \"shutteropen\"");
        AnimatedTransform renderFromCamera{renderFromWorld_ * inverse(cameraFromWorld_.first),
                                           renderFromWorld_ * inverse(cameraFromWorld_.second), time0_, time1_};
        const Medium* cameraMedium = findMedium(cameraMedium_, camera_.loc);
        if (cameraMedium && !scene_->hasMedia) scene_->hasMedia = true, scene_->mediaLoc = camera_.loc;
        scene_->camera = createCamera(camera_.name, camera_.params, renderFromCamera, cs, cameraMedium, camera_.loc);
        camera_.params.checkUnused();

        scene_->sampler = createSampler(sampler_.name, sampler_.params, overrides_.spp, seed, sampler_.loc);
        sampler_.params.checkUnused();

        if (overrides_.integrator) {
            // The override replaces the file's directive whole; say which of its parameters that drops.
            const ParsedParameterVector& dropped = scene_->integrator.params.parameters();
            if (!dropped.empty()) {
                std::string names;
                for (const ParsedParameter& p : dropped) names += (names.empty() ? "\"" : ", \"") + p.name + "\"";
                warn(scene_->integrator.loc, "--integrator " + overrides_.integrator->name +
                                                 " replaces this Integrator \"" + scene_->integrator.name +
                                                 "\" and its parameters " + names +
                                                 " (give them to --integrator to keep them)");
            }
            scene_->integrator = *overrides_.integrator;
        }

        try {
            scene_->geometry.commit();
        } catch (const std::runtime_error& e) {
            errorAt(FileLoc{filename}, std::string("building the ray-tracing acceleration structure: ") + e.what());
        }
        Bounds3 b = scene_->geometry.bounds();
        if (!b.empty()) {
            float extent = std::max(maxComponent(vabs(b.pMin)), maxComponent(vabs(b.pMax)));
            scene_->rayOffsetFloor = std::clamp(extent, 1e-30f, 1.f);
        }
        scene_->finalize();
    }

  private:
    Scene* scene_;
    SceneOverrides overrides_;
    std::string baseDir_;
    GraphicsState gs_;
    std::vector<GraphicsState> stack_;
    std::vector<FileLoc> stackLocs_;
    std::vector<std::pair<Transform, Transform>> transformStack_;
    std::map<std::string, std::pair<Transform, Transform>> namedCoordinateSystems_;
    NamedMaterials namedMaterials_;
    std::map<std::string, std::shared_ptr<Medium>> media_;
    std::map<std::string, ObjectDefinition> objects_;
    std::optional<ObjectDefinition> currentObject_;
    bool inWorld_ = false;
    float time0_ = 0, time1_ = 1;
    uint64_t seed_ = 0;

    SceneEntity camera_{"perspective", {}, {}};
    SceneEntity film_{"rgb", {}, {}};
    SceneEntity sampler_{"zsobol", {}, {}};
    SceneEntity filter_{"gaussian", {}, {}};
    std::pair<Transform, Transform> cameraFromWorld_;
    Transform renderFromWorld_;  // translation by minus the camera position (see camera())
    Transform toRender(const Transform& worldFromObject) const { return renderFromWorld_ * worldFromObject; }
    std::string cameraMedium_;
};

}  // namespace

static std::unique_ptr<Scene> build(const std::function<void(ParserTarget*)>& parse, const std::string& filename,
                                    const SceneOverrides& overrides, const std::string& baseDir) {
    auto scene = std::make_unique<Scene>();
    scene->integrator = SceneEntity{"volpath", {}, {}};
    SceneBuilder builder(scene.get(), overrides, baseDir);
    parse(&builder);
    builder.finish(filename);
    return scene;
}

std::unique_ptr<Scene> loadScene(const std::string& filename, const SceneOverrides& overrides) {
    if (!std::ifstream(filename).good())
        errorAt(FileLoc{filename}, std::string("cannot open scene file: ") + std::strerror(errno));
    return build([&](ParserTarget* t) { parseFile(t, filename); }, filename, overrides, folderOf(filename));
}

std::unique_ptr<Scene> loadSceneFromString(const std::string& text, const SceneOverrides& overrides,
                                           const std::string& baseDir) {
    return build([&](ParserTarget* t) { parseString(t, text, "<string>", baseDir); }, "", overrides, baseDir);
}

namespace {
// Collects the single Integrator directive of a --integrator spec; anything else is an error.
class IntegratorSpecTarget : public UniformParserTarget {
  public:
    std::optional<SceneEntity> entity;
    void integrator(const std::string& name, ParsedParameterVector params, FileLoc loc) override {
        if (entity) directive(loc);  // a second Integrator is rejected like any other directive
        entity = SceneEntity{name, ParameterDictionary(std::move(params), loc), loc};
    }

  protected:
    [[noreturn]] void directive(const FileLoc& loc) override {
        errorAt(loc, "--integrator takes one integrator name with its parameters only");
    }
};
}  // namespace

SceneEntity parseIntegratorSpec(const std::string& spec) {
    IntegratorSpecTarget target;
    // A bare name is quoted for the user: `--integrator path` and `--integrator '"path"'` both work.
    std::string text = spec;
    size_t first = text.find_first_not_of(" \t");
    if (first != std::string::npos && text[first] != '"') {
        size_t end = text.find_first_of(" \t", first);
        std::string name = text.substr(first, end == std::string::npos ? std::string::npos : end - first);
        text = "\"" + name + "\"" + (end == std::string::npos ? "" : text.substr(end));
    }
    parseString(&target, "Integrator " + text, "--integrator", ".");
    if (!target.entity) errorAt(FileLoc{"--integrator"}, "no integrator name given");
    return *target.entity;
}

}  // namespace lc
