// Scene geometry on Embree 3: one device, a top-level scene of render-space shapes and instances, and one child
// scene per object (an animated shape is a one-shape object behind a motion-blurred instance).
#include "host/accel/scene_geometry.h"

#include <algorithm>
#include <cstring>
#include <mutex>
#include <stdexcept>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lc {

namespace {

struct GeomRecord {
    std::shared_ptr<Shape> shape;  // null for instances
    PrimitiveAttributes attrs;
};

struct Object {
    std::string name;
    RTCScene scene = nullptr;
    std::vector<GeomRecord> records;  // by geomID in `scene`
    Bounds3 bounds;
    size_t primitives = 0;
};

// renderFromInstance at Embree's time steps, spread uniformly over the scene's time range (one step: static).
struct Instance {
    int object = -1;
    std::vector<Matrix4> steps;
    Matrix4 staticInverse;  // inverse of steps[0] when there is one step
};

Point3 xfPoint(const Matrix4& m, const Point3& p) {
    return Transform(m, m).applyPoint(p);  // applyPoint uses only the forward matrix
}

Matrix4 lerpMatrix(float t, const Matrix4& a, const Matrix4& b) {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = (1 - t) * a.m[i][j] + t * b.m[i][j];
    return r;
}

// The transform of `xf` at time t (clamped to its interval): linear interpolation of the matrices, which is
// what Embree does between the time steps of an instance. It is exact for translations and scales; rotations
// shrink toward the middle of the interval, which is acceptable for the small rotations of a shutter interval.
Matrix4 interpolate(const AnimatedTransform& xf, float t) {
    float s;
    if (xf.time1 > xf.time0)
        s = clampf((t - xf.time0) / (xf.time1 - xf.time0), 0, 1);
    else
        s = t >= xf.time1 ? 1.f : 0.f;
    return lerpMatrix(s, xf.start.matrix(), xf.end.matrix());
}

// Fills an Embree ray (t in [tMin, tMax), all masks, no flags). Embree reads origin+tnear and direction+time
// with 16-byte loads, which cannot forward from four separate 4-byte stores (a stall of a dozen cycles per ray),
// so each group of four is written with one 16-byte store where SSE is available.
inline void setEmbreeRay(RTCRay& r, const Ray& ray, float tMax, float time, float tMin = 0) {
#if defined(__SSE2__)
    _mm_store_ps(&r.org_x, _mm_setr_ps(ray.o.x, ray.o.y, ray.o.z, tMin));
    _mm_store_ps(&r.dir_x, _mm_setr_ps(ray.d.x, ray.d.y, ray.d.z, time));
    int tFarBits;
    std::memcpy(&tFarBits, &tMax, sizeof(tFarBits));
    _mm_store_si128(reinterpret_cast<__m128i*>(&r.tfar), _mm_setr_epi32(tFarBits, -1, 0, 0));
#else
    r.org_x = ray.o.x;
    r.org_y = ray.o.y;
    r.org_z = ray.o.z;
    r.tnear = tMin;
    r.dir_x = ray.d.x;  // not normalized: t is measured in units of |d|, as the caller's tMax
    r.dir_y = ray.d.y;
    r.dir_z = ray.d.z;
    r.time = time;
    r.tfar = tMax;
    r.mask = ~0u;
    r.id = 0;
    r.flags = 0;
#endif
}

void toEmbree(const Matrix4& m, float out[12]) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) out[4 * i + j] = m.m[i][j];
}

uint64_t floatPair(float a, float b) { return floatBits(a) << 32 | floatBits(b); }

// The key of the alpha test of one hit: the ray, the primitive and how many holes the ray has passed, so that
// two stacked surfaces of alpha 1/2 let a quarter of the rays through (pbrt-v4 hashes the continuation ray).
uint64_t alphaKey(const Ray& ray, const RTCHit& hit, unsigned holesPassed) {
    uint64_t rayHash =
        hashValues(floatPair(ray.o.x, ray.o.y), floatPair(ray.o.z, ray.d.x), floatPair(ray.d.y, ray.d.z));
    return hashValues(rayHash, uint64_t(hit.geomID) << 32 | hit.primID,
                      uint64_t(hit.instID[0]) << 32 | holesPassed);
}

// A ray passes at most this many alpha holes (and finds at most 4x as many hits); it ends (no hit) after them.
constexpr unsigned kMaxAlphaHoles = 256;

}  // namespace

struct SceneGeometry::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::mutex errorMutex;
    std::string lastError;
    bool hadError = false;

    std::vector<GeomRecord> top;   // by top-level geomID
    std::vector<int> topInstance;  // by top-level geomID: index into instances, or -1
    std::vector<Instance> instances;
    std::vector<Object> objects;
    // Ray times map to Embree's [0, 1] through the time range of the first animated transform.
    bool haveTimeRange = false;
    float time0 = 0, time1 = 1;
    bool hasAlpha = false;  // some shape has an alpha mask: occluded() must look at what it hits

    void setTop(unsigned id, GeomRecord rec, int instance) {
        if (id >= top.size()) {
            top.resize(id + 1);
            topInstance.resize(id + 1, -1);
        }
        top[id] = std::move(rec);
        topInstance[id] = instance;
    }

    float embreeTime(float t) const {
        if (!haveTimeRange) return 0;
        if (time1 > time0) return clampf((t - time0) / (time1 - time0), 0, 1);
        return t >= time1 ? 1.f : 0.f;
    }

    // renderFromInstance and its inverse at Embree time tau.
    void instanceTransform(const Instance& inst, float tau, Matrix4* m, Matrix4* mInv) const {
        if (inst.steps.size() == 1) {
            *m = inst.steps[0];
            *mInv = inst.staticInverse;
            return;
        }
        float x = tau * float(inst.steps.size() - 1);
        size_t seg = std::min(size_t(x), inst.steps.size() - 2);
        *m = lerpMatrix(x - float(seg), inst.steps[seg], inst.steps[seg + 1]);
        if (!invert(*m, mInv)) {
            // The interpolated matrix is singular (e.g. halfway through a half turn): the nearer step's.
            const Matrix4& near = (x - float(seg) < 0.5f) ? inst.steps[seg] : inst.steps[seg + 1];
            *m = near;
            invert(near, mInv);
        }
    }

    // Fills *si from an Embree hit of `ray` (at Embree time tau) and returns the hit shape's record.
    const GeomRecord& hitInteraction(const Ray& ray, float tau, const RTCRayHit& rh, SurfaceInteraction* si) const;
    bool trace(const Ray& ray, float tMin, float tMax, float tau, RTCRayHit* rh) const;
    bool pastHoles(const Ray& ray, float tMax, float tau, RTCRayHit* rh, const GeomRecord& first,
                   SurfaceInteraction* si) const;

    Object& object(int i) {
        if (i < 0 || size_t(i) >= objects.size())
            throw std::out_of_range("SceneGeometry: no object " + std::to_string(i));
        return objects[size_t(i)];
    }

    // Throws the recorded Embree error, if any; `what` (built only then) says what was being done.
    template <typename What>
    void throwOnError(What&& what) {
        std::lock_guard<std::mutex> lock(errorMutex);
        RTCError code = rtcGetDeviceError(device);
        if (!hadError && code == RTC_ERROR_NONE) return;
        std::string msg = lastError.empty() ? "error code " + std::to_string(int(code)) : lastError;
        hadError = false;
        lastError.clear();
        throw std::runtime_error("Embree: " + std::string(what()) + ": " + msg);
    }
};

namespace {

void checkAttributes(const Shape& shape, const PrimitiveAttributes& attrs) {
    if (!attrs.areaLights.empty() && attrs.areaLights.size() != shape.primitiveCount())
        throw std::invalid_argument("SceneGeometry: " + std::to_string(attrs.areaLights.size()) +
                                    " area lights for a shape with " + std::to_string(shape.primitiveCount()) +
                                    " primitives");
}

}  // namespace

SceneGeometry::SceneGeometry() : impl_(new Impl) {
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device)
        throw std::runtime_error("Embree: cannot create a device (error code " +
                                 std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    auto onError = [](void* user, RTCError code, const char* message) {
        auto* impl = static_cast<Impl*>(user);
        std::lock_guard<std::mutex> lock(impl->errorMutex);
        impl->hadError = true;
        impl->lastError = message ? message : ("error code " + std::to_string(int(code)));
    };
    rtcSetDeviceErrorFunction(impl_->device, onError, impl_.get());
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
}

SceneGeometry::~SceneGeometry() {
    for (Object& o : impl_->objects)
        if (o.scene) rtcReleaseScene(o.scene);
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

void SceneGeometry::addShape(std::shared_ptr<Shape> shape, PrimitiveAttributes attrs) {
    if (!shape || shape->primitiveCount() == 0) return;
    checkAttributes(*shape, attrs);
    unsigned id = shape->attach(impl_->device, impl_->scene);
    impl_->throwOnError([&] { return "adding " + shape->toString(); });
    impl_->hasAlpha |= attrs.alpha != nullptr;
    impl_->setTop(id, GeomRecord{std::move(shape), std::move(attrs)}, -1);
}

void SceneGeometry::addAnimatedShape(std::shared_ptr<Shape> shape, PrimitiveAttributes attrs,
                                     const AnimatedTransform& renderFromObject) {
    if (!shape || shape->primitiveCount() == 0) return;
    int object = createObject("");
    addShapeToObject(object, std::move(shape), std::move(attrs));
    addObjectInstance(object, renderFromObject);
}

int SceneGeometry::createObject(const std::string& name) {
    Object o;
    o.name = name;
    o.scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(o.scene, RTC_BUILD_QUALITY_HIGH);
    impl_->objects.push_back(std::move(o));
    return int(impl_->objects.size() - 1);
}

void SceneGeometry::addShapeToObject(int object, std::shared_ptr<Shape> shape, PrimitiveAttributes attrs) {
    Object& o = impl_->object(object);
    if (!shape || shape->primitiveCount() == 0) return;
    checkAttributes(*shape, attrs);
    unsigned id = shape->attach(impl_->device, o.scene);
    impl_->throwOnError([&] { return "adding " + shape->toString() + " to object \"" + o.name + "\""; });
    impl_->hasAlpha |= attrs.alpha != nullptr;
    if (id >= o.records.size()) o.records.resize(id + 1);
    o.bounds.expand(shape->bounds());
    o.primitives += shape->primitiveCount();
    o.records[id] = GeomRecord{std::move(shape), std::move(attrs)};
}

void SceneGeometry::addObjectInstance(int object, const AnimatedTransform& xf) {
    Object& o = impl_->object(object);
    Instance inst;
    inst.object = object;
    if (!xf.isAnimated()) {
        inst.steps = {xf.start.matrix()};
        inst.staticInverse = xf.start.inverseMatrix();
    } else {
        // Embree 3.13's rtcSetGeometryTimeRange makes geometry vanish outside its range, whereas pbrt holds the
        // end transforms; so every instance spans the scene's time range and ray times are clamped to it.
        Impl& im = *impl_;
        if (!im.haveTimeRange) {
            im.haveTimeRange = true;
            im.time0 = xf.time0;
            im.time1 = xf.time1;
        }
        if (xf.time0 == im.time0 && xf.time1 == im.time1) {
            inst.steps = {xf.start.matrix(), xf.end.matrix()};
        } else {
            warnOnce(FileLoc{}, "animated transforms with different time ranges: the motion of the later ones is "
                                "resampled at 17 steps over the first range");
            const int k = 17;
            for (int i = 0; i < k; ++i)
                inst.steps.push_back(interpolate(xf, lerpf(float(i) / (k - 1), im.time0, im.time1)));
        }
    }
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, o.scene);
    rtcSetGeometryTimeStepCount(g, unsigned(inst.steps.size()));
    for (size_t i = 0; i < inst.steps.size(); ++i) {
        float m[12];
        toEmbree(inst.steps[i], m);
        rtcSetGeometryTransform(g, unsigned(i), RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m);
    }
    rtcCommitGeometry(g);
    unsigned id = rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
    impl_->throwOnError([&] { return "adding an instance of object \"" + o.name + "\""; });
    impl_->instances.push_back(std::move(inst));
    impl_->setTop(id, GeomRecord{}, int(impl_->instances.size() - 1));
}

void SceneGeometry::commit() {
    // Instanced scenes must be built before the scene that instances them.
    for (Object& o : impl_->objects) rtcCommitScene(o.scene);
    rtcCommitScene(impl_->scene);
    impl_->throwOnError([] { return "building the BVH"; });
}

// Always inline: called from intersect() and pastHoles(), and GCC would otherwise inline it in neither (1% more
// instructions in the Cornell box's path tracing).
[[gnu::always_inline]] inline const GeomRecord& SceneGeometry::Impl::hitInteraction(const Ray& ray, float tau,
                                                                                    const RTCRayHit& rh,
                                                                                    SurfaceInteraction* si) const {
    const Impl& im = *this;
    const float tHit = rh.ray.tfar;
    const unsigned primID = rh.hit.primID;
    const GeomRecord* rec;
    *si = SurfaceInteraction();
    unsigned instID = rh.hit.instID[0];
    if (instID == RTC_INVALID_GEOMETRY_ID) {
        rec = &im.top[rh.hit.geomID];
        rec->shape->computeInteraction(primID, rh.hit.u, rh.hit.v, ray, tHit, si);
    } else {
        const Instance& inst = im.instances[size_t(im.topInstance[instID])];
        rec = &im.objects[size_t(inst.object)].records[rh.hit.geomID];
        Matrix4 m, mInv;
        im.instanceTransform(inst, tau, &m, &mInv);
        Transform renderFromInstance(m, mInv), instanceFromRender(mInv, m);
        Ray local = ray;
        local.o = instanceFromRender.applyPoint(ray.o);
        local.d = instanceFromRender.applyVector(ray.d);
        rec->shape->computeInteraction(primID, rh.hit.u, rh.hit.v, local, tHit, si);
        si->p = renderFromInstance.applyPoint(si->p);
        si->dpdu = renderFromInstance.applyVector(si->dpdu);
        si->dpdv = renderFromInstance.applyVector(si->dpdv);
        si->ng = normalize(renderFromInstance.applyNormal(si->ng));
        si->ns = normalize(renderFromInstance.applyNormal(si->ns));
    }
    // Shapes orient ng (toward ns when the shading normal is authoritative); keep ns on ng's side.
    si->ns = faceForward(si->ns, si->ng);
    si->wo = -normalize(ray.d);
    si->time = ray.time;
    si->tHit = tHit;
    const PrimitiveAttributes& a = rec->attrs;
    si->material = a.material;
    si->areaLight = primID < a.areaLights.size() ? a.areaLights[primID] : nullptr;
    si->mediumInterface = a.mediumInterface;
    si->hasMediumInterface = a.hasMediumInterface;
    si->rayMedium = ray.medium;
    return *rec;
}

// Fills rh with the closest hit of `ray` in [tMin, tMax) at Embree time tau; false on a miss.
inline bool SceneGeometry::Impl::trace(const Ray& ray, float tMin, float tMax, float tau, RTCRayHit* rh) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    setEmbreeRay(rh->ray, ray, tMax, tau, tMin);  // d is not normalized: t is in units of |d|, as tMax
    rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh->hit.primID = RTC_INVALID_GEOMETRY_ID;
    for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) rh->hit.instID[l] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, rh);
    return rh->hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool SceneGeometry::intersect(const Ray& ray, float tMax, SurfaceInteraction* si) const {
    if (!(tMax > 0)) return false;
    const Impl& im = *impl_;
    float tau = im.embreeTime(ray.time);
    RTCRayHit rh;
    if (!im.trace(ray, 0, tMax, tau, &rh)) return false;
    const GeomRecord& rec = im.hitInteraction(ray, tau, rh, si);
    if (!rec.attrs.alpha) return true;
    return im.pastHoles(ray, tMax, tau, &rh, rec, si);
}

// The first hit was on an alpha-masked shape: continue past its holes, each time just beyond the hole's t.
// The same primitive again within rounding of that t is the same hole found twice, not a new surface, and gets
// no second draw. Cold: scenes without alpha never come here.
[[gnu::cold]] bool SceneGeometry::Impl::pastHoles(const Ray& ray, float tMax, float tau, RTCRayHit* rh,
                                                  const GeomRecord& first, SurfaceInteraction* si) const {
    const GeomRecord* rec = &first;
    unsigned holes = 0;
    RTCHit lastHole{};
    float tMin = 0;
    for (unsigned step = 0; step < 4 * kMaxAlphaHoles; ++step) {
        if (step > 0) {
            if (!trace(ray, tMin, tMax, tau, rh)) return false;
            rec = &hitInteraction(ray, tau, *rh, si);
            if (!rec->attrs.alpha) return true;
        }
        const float tHit = rh->ray.tfar;
        bool sameHole = holes > 0 && rh->hit.geomID == lastHole.geomID && rh->hit.primID == lastHole.primID &&
                        rh->hit.instID[0] == lastHole.instID[0] && tHit <= tMin * (1 + 1e-4f);
        if (!sameHole) {
            float a = rec->attrs.alpha->evaluate(TextureEvalContext{si->p, si->ns, si->uv});
            if (!alphaMasked(a, alphaKey(ray, rh->hit, holes))) return true;
            if (++holes >= kMaxAlphaHoles) return false;
            lastHole = rh->hit;
        }
        tMin = std::nextafter(tHit * (1 + 1e-6f), kInfinity);
    }
    return false;
}

bool SceneGeometry::intersectPrimitive(const Ray& ray, float tMax, PrimitiveHit* hit) const {
    if (!(tMax > 0)) return false;
    const Impl& im = *impl_;
    RTCRayHit rh;
    if (!im.trace(ray, 0, tMax, im.embreeTime(ray.time), &rh)) return false;
    hit->geomID = rh.hit.geomID;
    hit->primID = rh.hit.primID;
    hit->u = rh.hit.u;
    hit->v = rh.hit.v;
    hit->tHit = rh.ray.tfar;
    return true;
}

std::vector<SceneGeometry::TopLevelShape> SceneGeometry::topLevelShapes() const {
    std::vector<TopLevelShape> out(impl_->top.size());
    for (size_t id = 0; id < impl_->top.size(); ++id)
        if (impl_->top[id].shape) out[id] = {impl_->top[id].shape.get(), &impl_->top[id].attrs};
    return out;
}

bool SceneGeometry::hasInstances() const { return !impl_->instances.empty(); }
bool SceneGeometry::hasMotion() const { return impl_->haveTimeRange; }
bool SceneGeometry::hasAlpha() const { return impl_->hasAlpha; }

bool SceneGeometry::occluded(const Ray& ray, float tMax) const {
    if (!(tMax > 0)) return false;
    if (impl_->hasAlpha) {
        SurfaceInteraction si;
        return intersect(ray, tMax, &si);
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r;
    setEmbreeRay(r, ray, tMax, impl_->embreeTime(ray.time));
    rtcOccluded1(impl_->scene, &context, &r);
    return r.tfar < 0;  // Embree sets tfar to -inf on a hit
}

namespace {

// An Embree packet of N rays from rays[0, n) (n <= N; the rest invalid).
template <int N, class TimeMap>
void occludedPacket(RTCScene scene, RTCIntersectContext* context, const Ray* rays, const float* tMax, size_t n,
                    const TimeMap& embreeTime, bool* hit) {
    alignas(64) RTCRayNt<N> r;
    alignas(64) int valid[N];
    for (size_t k = 0; k < size_t(N); ++k) {
        valid[k] = k < n && tMax[k] > 0 ? -1 : 0;
        if (!valid[k]) continue;
        const Ray& ray = rays[k];
        r.org_x[k] = ray.o.x, r.org_y[k] = ray.o.y, r.org_z[k] = ray.o.z, r.tnear[k] = 0;
        r.dir_x[k] = ray.d.x, r.dir_y[k] = ray.d.y, r.dir_z[k] = ray.d.z, r.time[k] = embreeTime(ray.time);
        r.tfar[k] = tMax[k], r.mask[k] = ~0u, r.id[k] = 0, r.flags[k] = 0;
    }
    if constexpr (N == 8)
        rtcOccluded8(valid, scene, context, reinterpret_cast<RTCRay8*>(&r));
    else
        rtcOccluded16(valid, scene, context, reinterpret_cast<RTCRay16*>(&r));
    for (size_t k = 0; k < n; ++k) hit[k] = valid[k] && r.tfar[k] < 0;
}

}  // namespace

void SceneGeometry::occludedMany(const Ray* rays, const float* tMax, size_t n, bool* hit, RayBatch how) const {
    const Impl& im = *impl_;
    if (how == RayBatch::Packet16 && !rtcGetDeviceProperty(im.device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED))
        how = RayBatch::Packet8;
    if (im.hasAlpha || how == RayBatch::Single) {
        for (size_t k = 0; k < n; ++k) hit[k] = occluded(rays[k], tMax[k]);
        return;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    auto time = [&im](float t) { return im.embreeTime(t); };
    if (how == RayBatch::Packet8 || how == RayBatch::Packet16) {
        const size_t width = how == RayBatch::Packet8 ? 8 : 16;
        for (size_t b = 0; b < n; b += width) {
            if (width == 8)
                occludedPacket<8>(im.scene, &context, rays + b, tMax + b, std::min(width, n - b), time, hit + b);
            else
                occludedPacket<16>(im.scene, &context, rays + b, tMax + b, std::min(width, n - b), time, hit + b);
        }
        return;
    }
    constexpr size_t kChunk = 64;
    alignas(16) RTCRay stream[kChunk];
    for (size_t b = 0; b < n; b += kChunk) {
        const size_t m = std::min(kChunk, n - b);
        for (size_t k = 0; k < m; ++k)
            setEmbreeRay(stream[k], rays[b + k], std::max(tMax[b + k], 0.f), im.embreeTime(rays[b + k].time));
        rtcOccluded1M(im.scene, &context, stream, unsigned(m), sizeof(RTCRay));
        for (size_t k = 0; k < m; ++k) hit[b + k] = tMax[b + k] > 0 && stream[k].tfar < 0;
    }
}

Bounds3 SceneGeometry::bounds() const {
    Bounds3 b;
    for (const GeomRecord& r : impl_->top)
        if (r.shape) b.expand(r.shape->bounds());
    for (const Instance& inst : impl_->instances) {
        const Bounds3& ob = impl_->objects[size_t(inst.object)].bounds;
        if (ob.empty()) continue;
        // An affine interpolation of transforms keeps each point on the segment between its step positions, so
        // the union over the steps bounds the whole motion.
        for (const Matrix4& m : inst.steps)
            for (int c = 0; c < 8; ++c) b.expand(xfPoint(m, ob.corner(c)));
    }
    return b;
}

size_t SceneGeometry::primitiveCount() const {
    size_t n = 0;
    for (const GeomRecord& r : impl_->top)
        if (r.shape) n += r.shape->primitiveCount();
    for (const Instance& inst : impl_->instances) n += impl_->objects[size_t(inst.object)].primitives;
    return n;
}

}  // namespace lc
