#include <gtest/gtest.h>

#include <cmath>

#include "host/shapes/triangle_mesh.h"
#include "test_util.h"

using namespace lc;
using namespace lc::test;

namespace {

// One triangle in z = 0, counterclockwise seen from +z.
MeshData oneTriangle() {
    MeshData d;
    d.P = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    d.indices = {0, 1, 2};
    return d;
}

std::shared_ptr<TriangleMesh> make(MeshData d, const Transform& t = Transform(), bool ro = false) {
    return TriangleMesh::create(std::move(d), t, ro, MeshLocations::at(FileLoc{"mesh.pbrt", 3, 1}));
}

// Hits the triangle (or whatever the scene holds) straight down from z = 1 at (x, y).
bool hitDown(const SceneGeometry& scene, float x, float y, SurfaceInteraction* si) {
    return scene.intersect(makeRay({x, y, 1}, {0, 0, -1}), kInfinity, si);
}

}  // namespace

TEST(TriangleMesh, HitDistancePointAndDefaultUV) {
    auto scene = sceneWith(make(oneTriangle()));
    SurfaceInteraction si;
    ASSERT_TRUE(hitDown(*scene, 0.2f, 0.3f, &si));
    EXPECT_NEAR(si.tHit, 1.f, 1e-6f);
    expectNear(si.p, {0.2f, 0.3f, 0}, 1e-6f);
    expectNear(si.ng, {0, 0, 1}, 1e-6f);
    expectNear(si.ns, {0, 0, 1}, 1e-6f);
    expectNear(si.wo, {0, 0, 1}, 1e-6f);
    // Default uv (0,0), (1,0), (1,1) at the vertices: uv = b1 (1,0) + b2 (1,1) with b1 = x, b2 = y here.
    EXPECT_NEAR(si.uv.x, 0.5f, 1e-6f);
    EXPECT_NEAR(si.uv.y, 0.3f, 1e-6f);
    // dp/du and dp/dv reproduce the edges from their uv differences.
    expectNear(si.dpdu * 1.f + si.dpdv * 0.f, Vec3(1, 0, 0) - Vec3(0, 0, 0), 1e-5f);  // v1 - v0: duv (1, 0)
    expectNear(si.dpdu * 0.f + si.dpdv * 1.f, Vec3(0, 1, 0) - Vec3(1, 0, 0), 1e-5f);  // v2 - v1: duv (0, 1)
    EXPECT_FALSE(hitDown(*scene, 0.6f, 0.6f, &si));  // outside the hypotenuse
    EXPECT_FALSE(scene->intersect(makeRay({0.2f, 0.3f, 1}, {0, 0, -1}), 0.99f, &si));  // tMax before the hit
}

TEST(TriangleMesh, UnnormalizedDirectionKeepsParameterization) {
    auto scene = sceneWith(make(oneTriangle()));
    SurfaceInteraction si;
    ASSERT_TRUE(scene->intersect(makeRay({0.2f, 0.2f, 2}, {0, 0, -4}), kInfinity, &si));
    EXPECT_NEAR(si.tHit, 0.5f, 1e-6f);
    expectNear(si.wo, {0, 0, 1}, 1e-6f);
    EXPECT_TRUE(scene->occluded(makeRay({0.2f, 0.2f, 2}, {0, 0, -4}), 0.6f));
    EXPECT_FALSE(scene->occluded(makeRay({0.2f, 0.2f, 2}, {0, 0, -4}), 0.4f));
}

TEST(TriangleMesh, OrientationRules) {
    SurfaceInteraction si;
    // ReverseOrientation flips.
    ASSERT_TRUE(hitDown(*sceneWith(make(oneTriangle(), Transform(), true)), 0.2f, 0.2f, &si));
    expectNear(si.ng, {0, 0, -1}, 1e-6f);
    // A mirror swaps handedness: the render-space winding flips, and pbrt's rule flips the normal back.
    Transform mirror = scale(-1, 1, 1);
    ASSERT_TRUE(mirror.swapsHandedness());
    ASSERT_TRUE(hitDown(*sceneWith(make(oneTriangle(), mirror)), -0.2f, 0.2f, &si));
    expectNear(si.ng, {0, 0, 1}, 1e-6f);
    ASSERT_TRUE(hitDown(*sceneWith(make(oneTriangle(), mirror, true)), -0.2f, 0.2f, &si));
    expectNear(si.ng, {0, 0, -1}, 1e-6f);
    // With N, the geometric normal follows the shading normal (and ReverseOrientation is not applied).
    MeshData d = oneTriangle();
    d.N = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
    ASSERT_TRUE(hitDown(*sceneWith(make(d, Transform(), true)), 0.2f, 0.2f, &si));
    expectNear(si.ng, {0, 0, -1}, 1e-6f);
    expectNear(si.ns, {0, 0, -1}, 1e-6f);
    ASSERT_TRUE(hitDown(*sceneWith(make(d)), 0.2f, 0.2f, &si));
    expectNear(si.ng, {0, 0, -1}, 1e-6f);
}

TEST(TriangleMesh, ShadingNormalsInterpolatedAndTransformed) {
    MeshData d = oneTriangle();
    d.N = {normalize(Vec3(-1, 0, 1)), normalize(Vec3(1, 0, 1)), normalize(Vec3(0, 1, 1))};
    auto scene = sceneWith(make(d));
    SurfaceInteraction si;
    ASSERT_TRUE(hitDown(*scene, 0.25f, 0.25f, &si));
    Vec3 expected = normalize(0.5f * d.N[0] + 0.25f * d.N[1] + 0.25f * d.N[2]);
    expectNear(si.ns, expected, 1e-5f);
    EXPECT_GT(dot(si.ns, si.ng), 0.f);
    // Normals transform by the inverse transpose: a shear keeps them perpendicular to the surface.
    MeshData flat = oneTriangle();
    flat.N = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    float shear[16] = {1, 0, 0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1};  // z' = z + x: plane z' = x
    auto sheared = sceneWith(make(flat, Transform(Matrix4(shear))));
    ASSERT_TRUE(sheared->intersect(makeRay({0.5f, 0.2f, 3}, {0, 0, -1}), kInfinity, &si));
    EXPECT_NEAR(si.p.z, 0.5f, 1e-5f);
    expectNear(si.ns, normalize(Vec3(-1, 0, 1)), 1e-5f);
    expectNear(si.ng, normalize(Vec3(-1, 0, 1)), 1e-5f);
}

TEST(TriangleMesh, UVAtVertices) {
    MeshData d = oneTriangle();
    d.uv = {{0.1f, 0.2f}, {0.7f, 0.3f}, {0.4f, 0.9f}};
    auto mesh = make(d);
    const float bary[3][2] = {{0, 0}, {1, 0}, {0, 1}};  // Embree (u, v) at vertices 0, 1, 2
    for (int k = 0; k < 3; ++k) {
        SurfaceInteraction si;
        mesh->computeInteraction(0, bary[k][0], bary[k][1], Ray(), 0, &si);
        EXPECT_NEAR(si.uv.x, d.uv[k].x, 1e-6f);
        EXPECT_NEAR(si.uv.y, d.uv[k].y, 1e-6f);
        expectNear(si.p, d.P[k], 1e-6f);
    }
    // And through Embree, close to vertex 1.
    SurfaceInteraction si;
    ASSERT_TRUE(hitDown(*sceneWith(mesh), 0.999f, 0.0005f, &si));
    EXPECT_NEAR(si.uv.x, 0.7f, 2e-3f);
    EXPECT_NEAR(si.uv.y, 0.3f, 2e-3f);
}

TEST(TriangleMesh, AreaAndSampling) {
    // Two triangles of a 2 x 3 rectangle after scaling.
    MeshData d;
    d.P = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    d.indices = {0, 1, 2, 0, 2, 3};
    auto mesh = make(d, scale(2, 3, 1));
    ASSERT_EQ(mesh->primitiveCount(), 2u);
    EXPECT_NEAR(mesh->area(0), 3.f, 1e-6f);
    EXPECT_NEAR(mesh->area(1), 3.f, 1e-6f);
    RNG rng(11);
    for (int i = 0; i < 1000; ++i) {
        ShapeSample ss = mesh->sampleArea(i % 2, {rng.uniform(), rng.uniform()});
        EXPECT_NEAR(ss.pdf, 1 / 3.f, 1e-6f);
        EXPECT_EQ(ss.p.z, 0.f);
        EXPECT_GE(ss.p.x, -1e-6f);
        EXPECT_LE(ss.p.x, 2 + 1e-6f);
        EXPECT_GE(ss.p.y, -1e-6f);
        EXPECT_LE(ss.p.y, 3 + 1e-6f);
        // Triangle 0 is below the diagonal y / 3 = x / 2, triangle 1 above it.
        if (i % 2 == 0)
            EXPECT_LE(ss.p.y / 3 - ss.p.x / 2, 1e-5f);
        else
            EXPECT_GE(ss.p.y / 3 - ss.p.x / 2, -1e-5f);
        expectNear(ss.n, {0, 0, 1}, 1e-6f);
    }
}

TEST(TriangleMesh, SolidAnglePdfMatchesAndIntegrates) {
    MeshData d;
    d.P = {{-1, -0.5f, 2}, {1.5f, -1, 2.5f}, {0.2f, 1.2f, 1.8f}};
    d.indices = {0, 1, 2};
    auto mesh = make(d);
    const Point3 ref(0.1f, 0.2f, -0.3f);
    RNG rng(5);
    const int n = 200000;
    double sumInvPdf = 0;
    for (int i = 0; i < n; ++i) {
        auto ss = mesh->sampleFrom(0, ref, {rng.uniform(), rng.uniform()});
        ASSERT_TRUE(ss.has_value());
        float pdf = mesh->pdfFrom(0, ref, ss->p, ss->n);
        EXPECT_NEAR(pdf, ss->pdf, 1e-4f * ss->pdf);
        EXPECT_LT(length(ss->wi - normalize(ss->p - ref)), 1e-5f);  // sampleFrom sets wi
        sumInvPdf += 1.0 / ss->pdf;
    }
    double expected = triangleSolidAngle(d.P[0] - ref, d.P[1] - ref, d.P[2] - ref);
    // E[1/pdf] is the solid angle; the relative standard error here is below 0.1%.
    EXPECT_NEAR(sumInvPdf / n, expected, 5e-3 * expected);
    // Degenerate cases: a reference point on the surface, or in the triangle's plane.
    EXPECT_EQ(mesh->pdfFrom(0, d.P[0], d.P[0], {0, 0, 1}), 0.f);
}

TEST(TriangleMesh, DegenerateTrianglesDropped) {
    MeshData d;
    d.P = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
    d.indices = {0, 1, 2, 0, 1, 1, 0, 1, 3};  // the second repeats a vertex, the third is collinear
    auto mesh = make(d);
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->primitiveCount(), 1u);
    MeshData all;
    all.P = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    all.indices = {0, 1, 2};
    EXPECT_EQ(make(all), nullptr);
}

TEST(TriangleMesh, InvalidInputIsSceneError) {
    MeshLocations locs{{"s.pbrt", 1, 1}, {"s.pbrt", 2, 5}, {"s.pbrt", 3, 5}, {"s.pbrt", 4, 5}, {"s.pbrt", 5, 5}};
    auto expectError = [&](MeshData d, int line, const std::string& text) {
        try {
            TriangleMesh::create(std::move(d), Transform(), false, locs);
            ADD_FAILURE() << "no error for " << text;
        } catch (const SceneError& e) {
            EXPECT_EQ(e.location().line, line) << e.what();
            EXPECT_NE(e.message().find(text), std::string::npos) << e.what();
        }
    };
    MeshData nan = oneTriangle();
    nan.P[1].y = std::nanf("");
    expectError(nan, 2, "non-finite value in P");
    MeshData inf = oneTriangle();
    inf.P[2].z = kInfinity;
    expectError(inf, 2, "non-finite value in P");
    MeshData range = oneTriangle();
    range.indices = {0, 1, 3};
    expectError(range, 3, "out of range");
    MeshData negative = oneTriangle();
    negative.indices = {0, -1, 2};
    expectError(negative, 3, "out of range");
    MeshData count = oneTriangle();
    count.indices = {0, 1, 2, 0};
    expectError(count, 3, "multiple of 3");
    MeshData normals = oneTriangle();
    normals.N = {{0, 0, 1}};
    expectError(normals, 4, "normals");
    MeshData uvs = oneTriangle();
    uvs.uv = {{0, 0}, {1, 1}};
    expectError(uvs, 5, "uv");
    expectError(MeshData{}, 2, "P");
}
