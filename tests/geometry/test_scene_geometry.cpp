#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "host/shapes/quadric.h"
#include "host/shapes/triangle_mesh.h"
#include "test_util.h"

using namespace lc;
using namespace lc::test;

namespace {

// Opaque handles: SceneGeometry only stores and returns these pointers.
int tokens[8];
const Material* fakeMaterial(int i) { return reinterpret_cast<const Material*>(&tokens[i]); }
const Light* fakeLight(int i) { return reinterpret_cast<const Light*>(&tokens[i]); }
const Medium* fakeMedium(int i) { return reinterpret_cast<const Medium*>(&tokens[i]); }

std::shared_ptr<Sphere> unitSphere() {
    return std::make_shared<Sphere>(Transform(), false, 1.f, -1.f, 1.f, 360.f);
}

// Unit square [0,1]^2 in z = 0 as two triangles, normal +z.
std::shared_ptr<TriangleMesh> unitSquare(const Transform& t = Transform()) {
    MeshData d;
    d.P = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    d.indices = {0, 1, 2, 0, 2, 3};
    return TriangleMesh::create(d, t, false, MeshLocations::at({}));
}

AnimatedTransform still(const Transform& t) { return {t, t, 0, 1}; }

}  // namespace

TEST(SceneGeometry, EmptySceneHasNoHits) {
    SceneGeometry scene;
    scene.commit();
    SurfaceInteraction si;
    EXPECT_FALSE(scene.intersect(makeRay({0, 0, 0}, {0, 0, 1}), kInfinity, &si));
    EXPECT_FALSE(scene.occluded(makeRay({0, 0, 0}, {0, 0, 1}), kInfinity));
    EXPECT_TRUE(scene.bounds().empty());
    EXPECT_EQ(scene.primitiveCount(), 0u);
}

TEST(SceneGeometry, FillsAttributesAndClosestHit) {
    SceneGeometry scene;
    PrimitiveAttributes squareAttrs;
    squareAttrs.material = fakeMaterial(0);
    squareAttrs.areaLights = {fakeLight(1), fakeLight(2)};
    squareAttrs.mediumInterface = {fakeMedium(3), fakeMedium(4)};
    squareAttrs.hasMediumInterface = true;
    scene.addShape(unitSquare(), squareAttrs);
    PrimitiveAttributes ballAttrs;
    ballAttrs.material = fakeMaterial(5);
    scene.addShape(std::make_shared<Sphere>(translate({0.5f, 0.5f, 3}), false, 1.f, -1.f, 1.f, 360.f), ballAttrs);
    scene.commit();
    EXPECT_EQ(scene.primitiveCount(), 3u);
    Bounds3 b = scene.bounds();
    expectNear(b.pMin, {-0.5f, -0.5f, 0}, 1e-5f);
    expectNear(b.pMax, {1.5f, 1.5f, 4}, 1e-5f);

    SurfaceInteraction si;
    Ray up = makeRay({0.75f, 0.25f, -1}, {0, 0, 1}, 0.3f);
    up.medium = fakeMedium(6);
    ASSERT_TRUE(scene.intersect(up, kInfinity, &si));
    EXPECT_NEAR(si.tHit, 1.f, 1e-6f);
    EXPECT_EQ(si.material, fakeMaterial(0));
    EXPECT_EQ(si.areaLight, fakeLight(1));  // (0.75, 0.25) is in the first triangle
    EXPECT_TRUE(si.hasMediumInterface);
    EXPECT_EQ(si.mediumInterface.inside, fakeMedium(3));
    EXPECT_EQ(si.rayMedium, fakeMedium(6));
    EXPECT_EQ(si.mediumToward({0, 0, 1}), fakeMedium(4));
    EXPECT_EQ(si.mediumToward({0, 0, -1}), fakeMedium(3));
    EXPECT_FLOAT_EQ(si.time, 0.3f);
    expectNear(si.wo, {0, 0, -1}, 1e-6f);
    ASSERT_TRUE(scene.intersect(makeRay({0.25f, 0.75f, -1}, {0, 0, 1}), kInfinity, &si));
    EXPECT_EQ(si.areaLight, fakeLight(2));
    // From above, the sphere is nearer.
    ASSERT_TRUE(scene.intersect(makeRay({0.5f, 0.5f, 10}, {0, 0, -1}), kInfinity, &si));
    EXPECT_NEAR(si.tHit, 6.f, 1e-5f);
    EXPECT_EQ(si.material, fakeMaterial(5));
    EXPECT_EQ(si.areaLight, nullptr);
    EXPECT_FALSE(si.hasMediumInterface);
    EXPECT_EQ(si.mediumToward({0, 0, 1}), nullptr);
}

TEST(SceneGeometry, ShadowRaysBetweenPoints) {
    SceneGeometry scene;
    scene.addShape(unitSquare(translate({-0.5f, -0.5f, 1})), {});
    scene.commit();
    SurfaceInteraction below;
    below.p = {0, 0, 0};
    below.ng = {0, 0, 1};
    Ray blocked = below.spawnRayTo({0, 0, 2});
    EXPECT_TRUE(scene.occluded(blocked, 1 - 1e-4f));
    Ray clear = below.spawnRayTo({0, 0, 0.9f});
    EXPECT_FALSE(scene.occluded(clear, 1 - 1e-4f));
    Ray beside = below.spawnRayTo({3, 0, 2});
    EXPECT_FALSE(scene.occluded(beside, 1 - 1e-4f));
}

TEST(SceneGeometry, RejectsWrongAreaLightCount) {
    SceneGeometry scene;
    PrimitiveAttributes attrs;
    attrs.areaLights = {fakeLight(0)};
    EXPECT_THROW(scene.addShape(unitSquare(), attrs), std::invalid_argument);
    EXPECT_THROW(scene.addShapeToObject(3, unitSquare(), {}), std::out_of_range);
}

TEST(SceneGeometry, ObjectInstancesAtTheirTransforms) {
    SceneGeometry scene;
    int ball = scene.createObject("ball");
    PrimitiveAttributes attrs;
    attrs.material = fakeMaterial(1);
    scene.addShapeToObject(ball, unitSphere(), attrs);
    scene.addObjectInstance(ball, still(translate({-5, 0, 0})));
    scene.addObjectInstance(ball, still(translate({5, 0, 0}) * scale(2, 2, 2)));
    scene.commit();
    EXPECT_EQ(scene.primitiveCount(), 2u);
    Bounds3 b = scene.bounds();
    expectNear(b.pMin, {-6, -2, -2}, 1e-5f);
    expectNear(b.pMax, {7, 2, 2}, 1e-5f);

    SurfaceInteraction si;
    ASSERT_TRUE(scene.intersect(makeRay({-5, 0, 10}, {0, 0, -1}), kInfinity, &si));
    EXPECT_NEAR(si.tHit, 9.f, 1e-5f);
    expectNear(si.p, {-5, 0, 1}, 1e-5f);
    expectNear(si.ng, {0, 0, 1}, 1e-5f);
    EXPECT_EQ(si.material, fakeMaterial(1));
    ASSERT_TRUE(scene.intersect(makeRay({5, 0, 10}, {0, 0, -1}), kInfinity, &si));
    EXPECT_NEAR(si.tHit, 8.f, 1e-5f);
    expectNear(si.p, {5, 0, 2}, 1e-5f);
    // Off-center on the scaled instance: the normal is radial in render space, and unit length.
    ASSERT_TRUE(scene.intersect(makeRay({6, 0, 10}, {0, 0, -1}), kInfinity, &si));
    expectNear(si.p, {6, 0, std::sqrt(3.f)}, 1e-4f);
    expectNear(si.ng, normalize(si.p - Point3(5, 0, 0)), 1e-5f);
    EXPECT_FALSE(scene.intersect(makeRay({0, 0, 10}, {0, 0, -1}), kInfinity, &si));
    EXPECT_TRUE(scene.occluded(makeRay({-5, 0, 10}, {0, 0, -1}), kInfinity));
    EXPECT_FALSE(scene.occluded(makeRay({0, 0, 10}, {0, 0, -1}), kInfinity));
}

TEST(SceneGeometry, InstancedMeshNormalsUseInverseTranspose) {
    SceneGeometry scene;
    int obj = scene.createObject("square");
    scene.addShapeToObject(obj, unitSquare(), {});
    // Rotate the +z square to face +x, then stretch along y: the normal stays +x.
    scene.addObjectInstance(obj, still(scale(1, 3, 1) * rotate(90, {0, 1, 0})));
    scene.commit();
    SurfaceInteraction si;
    ASSERT_TRUE(scene.intersect(makeRay({5, 1.5f, -0.5f}, {-1, 0, 0}), kInfinity, &si));
    EXPECT_NEAR(si.tHit, 5.f, 1e-5f);
    expectNear(si.p, {0, 1.5f, -0.5f}, 1e-5f);
    expectNear(si.ng, {1, 0, 0}, 1e-5f);
    EXPECT_NEAR(length(si.ns), 1.f, 1e-6f);
    // dp/du is transformed as a vector: still tangent.
    EXPECT_NEAR(dot(si.dpdu, si.ng), 0.f, 1e-5f);
}

TEST(SceneGeometry, MotionBlurredShapeMoves) {
    SceneGeometry scene;
    AnimatedTransform motion{Transform(), translate({10, 0, 0}), 0, 1};
    scene.addAnimatedShape(unitSphere(), {}, motion);
    scene.commit();
    SurfaceInteraction si;
    Vec3 down(0, 0, -1);
    EXPECT_TRUE(scene.intersect(makeRay({0, 0, 10}, down, 0), kInfinity, &si));
    EXPECT_FALSE(scene.intersect(makeRay({0, 0, 10}, down, 1), kInfinity, &si));
    EXPECT_FALSE(scene.intersect(makeRay({10, 0, 10}, down, 0), kInfinity, &si));
    EXPECT_TRUE(scene.intersect(makeRay({10, 0, 10}, down, 1), kInfinity, &si));
    EXPECT_TRUE(scene.occluded(makeRay({0, 0, 10}, down, 0), kInfinity));
    EXPECT_FALSE(scene.occluded(makeRay({0, 0, 10}, down, 1), kInfinity));
    // Halfway: the sphere is centered at x = 5, and the hit is mapped to render space at that time.
    ASSERT_TRUE(scene.intersect(makeRay({5.3f, 0, 10}, down, 0.5f), kInfinity, &si));
    expectNear(si.p, {5.3f, 0, std::sqrt(1 - 0.09f)}, 1e-4f);
    expectNear(si.ng, normalize(si.p - Point3(5, 0, 0)), 1e-4f);
    EXPECT_NEAR(si.tHit, 10 - std::sqrt(1 - 0.09f), 1e-4f);
    Bounds3 b = scene.bounds();
    expectNear(b.pMin, {-1, -1, -1}, 1e-5f);
    expectNear(b.pMax, {11, 1, 1}, 1e-5f);
}

TEST(SceneGeometry, MotionBlurTimeRangeIsClamped) {
    SceneGeometry scene;
    // Moves from y = 0 to y = 4 between times 2 and 4; before and after it rests at the ends.
    AnimatedTransform motion{Transform(), translate({0, 4, 0}), 2, 4};
    scene.addAnimatedShape(unitSquare(translate({-0.5f, -0.5f, 0})), {}, motion);
    scene.commit();
    SurfaceInteraction si;
    auto hitAt = [&](float y, float time) {
        return scene.intersect(makeRay({0, y, 1}, {0, 0, -1}, time), 10, &si);
    };
    EXPECT_TRUE(hitAt(0, 0));
    EXPECT_TRUE(hitAt(0, 2));
    EXPECT_FALSE(hitAt(0, 3));
    EXPECT_TRUE(hitAt(2, 3));
    EXPECT_NEAR(si.p.y, 2.f, 1e-5f);
    EXPECT_TRUE(hitAt(4, 4));
    EXPECT_TRUE(hitAt(4, 7));
    EXPECT_FALSE(hitAt(0, 7));
}

TEST(SceneGeometry, AnimatedInstancesOfOneObject) {
    SceneGeometry scene;
    int obj = scene.createObject("square");
    scene.addShapeToObject(obj, unitSquare(translate({-0.5f, -0.5f, 0})), {});
    scene.addObjectInstance(obj, {translate({-3, 0, 0}), translate({-3, 2, 0}), 0, 1});
    scene.addObjectInstance(obj, still(translate({3, 0, 0})));
    scene.commit();
    SurfaceInteraction si;
    Vec3 down(0, 0, -1);
    EXPECT_TRUE(scene.intersect(makeRay({-3, 0, 1}, down, 0), kInfinity, &si));
    EXPECT_FALSE(scene.intersect(makeRay({-3, 0, 1}, down, 1), kInfinity, &si));
    EXPECT_TRUE(scene.intersect(makeRay({-3, 2, 1}, down, 1), kInfinity, &si));
    EXPECT_TRUE(scene.intersect(makeRay({3, 0, 1}, down, 0), kInfinity, &si));
    EXPECT_TRUE(scene.intersect(makeRay({3, 0, 1}, down, 1), kInfinity, &si));
    expectNear(si.p, {3, 0, 0}, 1e-6f);
}

TEST(SceneGeometry, RotatingInstanceHitsAreConsistent) {
    // The hit is mapped with the same interpolated transform Embree intersected with: p lies on the ray.
    SceneGeometry scene;
    AnimatedTransform spin{Transform(), rotate(40, {0, 0, 1}), 0, 1};
    scene.addAnimatedShape(unitSquare(translate({1, -0.5f, 0})), {}, spin);
    scene.addAnimatedShape(std::make_shared<Sphere>(translate({0, 3, 0}), false, 0.5f, -0.5f, 0.5f, 360.f), {},
                           spin);
    scene.commit();
    RNG rng(17);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
        Point3 o(-1 + 3.5f * rng.uniform(), -0.5f + 5 * rng.uniform(), 4);
        Ray ray = makeRay(o, {0.1f, -0.2f, -1}, rng.uniform());
        SurfaceInteraction si;
        if (!scene.intersect(ray, kInfinity, &si)) continue;
        ++hits;
        expectNear(si.p, ray.at(si.tHit), 2e-5f * 5);
        EXPECT_NEAR(length(si.ng), 1.f, 1e-5f);
        EXPECT_GE(dot(si.ns, si.ng), 0.f);
    }
    EXPECT_GT(hits, 100);
}

TEST(SceneGeometry, BatchedShadowRaysAgreeWithSingleOnes) {
    // A static sphere and squares, a moving sphere and an instanced square: every way of tracing a batch gives
    // occluded()'s answer for every ray, including empty segments and batches of no packet's width.
    SceneGeometry scene;
    scene.addShape(unitSphere(), {});
    scene.addShape(unitSquare(translate({-2, -2, 2})), {});
    scene.addAnimatedShape(unitSphere(), {}, {translate({3, 0, 0}), translate({3, 3, 0}), 0, 1});
    int obj = scene.createObject("square");
    scene.addShapeToObject(obj, unitSquare(), {});
    scene.addObjectInstance(obj, still(translate({0, 3, -1})));
    scene.commit();
    RNG rng(5);
    const size_t n = 1000 + 3;
    std::vector<Ray> rays;
    std::vector<float> tMax;
    std::vector<bool> expected;
    for (size_t k = 0; k < n; ++k) {
        Point3 o(-4 + 10 * rng.uniform(), -4 + 10 * rng.uniform(), 6),
            q(-3 + 8 * rng.uniform(), -3 + 8 * rng.uniform(), -2);
        rays.push_back(makeRay(o, q - o, rng.uniform()));
        rays.back().d = q - o;  // segment o -> q at t in (0, 1)
        float t = k % 50 == 0 ? 0.f : k % 7 == 0 ? kInfinity : 0.2f + 0.8f * rng.uniform();
        tMax.push_back(t);
        expected.push_back(scene.occluded(rays.back(), t));
    }
    size_t blocked = size_t(std::count(expected.begin(), expected.end(), true));
    EXPECT_GT(blocked, n / 20);  // both answers are common
    EXPECT_LT(blocked, n - n / 20);
    using Batch = SceneGeometry::RayBatch;
    for (Batch how : {Batch::Single, Batch::Packet8, Batch::Packet16, Batch::Stream}) {
        std::unique_ptr<bool[]> hit(new bool[n]);
        scene.occludedMany(rays.data(), tMax.data(), n, hit.get(), how);
        int wrong = 0;
        for (size_t k = 0; k < n; ++k) wrong += hit[k] != expected[k];
        EXPECT_EQ(wrong, 0) << "batch kind " << int(how);
    }
}

TEST(SceneGeometry, ConcurrentQueriesAgree) {
    SceneGeometry scene;
    scene.addShape(unitSquare(), {});
    scene.addShape(std::make_shared<Sphere>(translate({0.5f, 0.5f, 1}), false, 0.4f, -0.4f, 0.4f, 360.f), {});
    scene.commit();
    auto trace = [&](uint64_t seed, std::vector<float>* out) {
        RNG rng(seed);
        for (int i = 0; i < 20000; ++i) {
            SurfaceInteraction si;
            Ray ray = makeRay({rng.uniform(), rng.uniform(), 3}, {0, 0, -1});
            out->push_back(scene.intersect(ray, kInfinity, &si) ? si.tHit : -1.f);
        }
    };
    std::vector<float> a, b, c;
    trace(1, &a);
    std::thread t1(trace, 1, &b), t2(trace, 1, &c);
    t1.join();
    t2.join();
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, c);
}

namespace {

// A shape whose Embree geometry is invalid (a vertex buffer with a stride that is not a multiple of 4).
class BrokenShape final : public Shape {
  public:
    size_t primitiveCount() const override { return 1; }
    Bounds3 bounds() const override { return Bounds3(Point3(0, 0, 0)); }
    float area(size_t) const override { return 1; }
    ShapeSample sampleArea(size_t, Point2) const override { return {}; }
    unsigned attach(RTCDevice device, RTCScene scene) const override {
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        static const float data[16] = {};
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, data, 0, 3, 3);
        rtcCommitGeometry(g);
        unsigned id = rtcAttachGeometry(scene, g);
        rtcReleaseGeometry(g);
        return id;
    }
    void computeInteraction(unsigned, float, float, const Ray&, float, SurfaceInteraction*) const override {}
    std::string toString() const override { return "BrokenShape"; }
};

}  // namespace

TEST(SceneGeometry, EmbreeErrorsBecomeExceptionsWithTheMessage) {
    SceneGeometry scene;
    try {
        scene.addShape(std::make_shared<BrokenShape>(), {});
        scene.commit();
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("Embree"), std::string::npos) << msg;
        EXPECT_NE(msg.find("aligned"), std::string::npos) << msg;  // Embree's own words
    }
}
