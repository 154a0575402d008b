// Alpha cutouts in SceneGeometry: holes are passed through by intersect() and occluded() alike, fractional alpha
// lets 1 - alpha of the rays through (independently per surface), and every answer is a function of the ray.
#include <gtest/gtest.h>

#include <cmath>

#include "host/shapes/triangle_mesh.h"
#include "test_util.h"

using namespace lc;
using namespace lc::test;

namespace {

int tokens[4];
const Material* fakeMaterial(int i) { return reinterpret_cast<const Material*>(&tokens[i]); }

class ConstantAlpha final : public FloatTexture {
  public:
    explicit ConstantAlpha(float a) : a_(a) {}
    float evaluate(const TextureEvalContext&) const override { return a_; }

  private:
    float a_;
};

// Solid where u >= 0.5, a hole where u < 0.5.
class HalfAlpha final : public FloatTexture {
  public:
    float evaluate(const TextureEvalContext& ctx) const override { return ctx.uv.x >= 0.5f ? 1.f : 0.f; }
};

// The square [0,1]^2 at height z, normal +z, with uv = (x, y).
std::shared_ptr<TriangleMesh> squareAt(float z) {
    MeshData d;
    d.P = {{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}};
    d.uv = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    d.indices = {0, 1, 2, 0, 2, 3};
    return TriangleMesh::create(d, Transform(), false, MeshLocations::at({}));
}

PrimitiveAttributes withAlpha(std::shared_ptr<const FloatTexture> alpha, int material = 0) {
    PrimitiveAttributes a;
    a.material = fakeMaterial(material);
    a.alpha = std::move(alpha);
    return a;
}

// Upward ray from below the squares through (x, y).
Ray upAt(float x, float y) { return makeRay({x, y, -1}, {0, 0, 1}); }

// Share of rays on a jittered grid over the squares' interior that reach the top (z = 10) square.
double shareReachingTop(const SceneGeometry& scene, int n) {
    int reached = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            Ray r = upAt((i + 0.5f) / float(n), (j + 0.37f) / float(n));
            SurfaceInteraction si;
            bool hit = scene.intersect(r, kInfinity, &si);
            EXPECT_TRUE(hit);
            if (hit && si.material == fakeMaterial(1)) ++reached;
            // A shadow ray to just below the top square is blocked exactly when the camera ray stops earlier.
            EXPECT_EQ(scene.occluded(r, 10.5f), !(hit && si.material == fakeMaterial(1)));
        }
    return double(reached) / (double(n) * n);
}

}  // namespace

TEST(AlphaCutouts, BatchedShadowRaysSeeTheHoles) {
    // A hole where x < 0.5: a batch of shadow rays gives occluded()'s answers.
    SceneGeometry scene;
    scene.addShape(squareAt(0), withAlpha(std::make_shared<HalfAlpha>()));
    scene.commit();
    std::vector<Ray> rays;
    std::vector<float> tMax;
    for (int i = 0; i < 37; ++i) {
        rays.push_back(upAt((float(i) + 0.5f) / 37.f, 0.4f));
        tMax.push_back(kInfinity);
    }
    bool hit[37];
    scene.occludedMany(rays.data(), tMax.data(), rays.size(), hit);
    for (size_t k = 0; k < rays.size(); ++k) EXPECT_EQ(hit[k], scene.occluded(rays[k], kInfinity)) << k;
    EXPECT_FALSE(hit[0]);
    EXPECT_TRUE(hit[36]);
}

TEST(AlphaCutouts, ZeroAlphaIsInvisibleToBothQueries) {
    SceneGeometry scene;
    scene.addShape(squareAt(0), withAlpha(std::make_shared<ConstantAlpha>(0.f)));
    scene.addShape(squareAt(1), withAlpha(nullptr, 1));
    scene.commit();
    SurfaceInteraction si;
    ASSERT_TRUE(scene.intersect(upAt(0.3f, 0.6f), kInfinity, &si));
    EXPECT_EQ(si.material, fakeMaterial(1));
    EXPECT_NEAR(si.tHit, 2.f, 1e-5f);
    EXPECT_NEAR(si.p.z, 1.f, 1e-5f);
    EXPECT_FALSE(scene.occluded(upAt(0.3f, 0.6f), 1.5f));  // ends between the two squares
    EXPECT_TRUE(scene.occluded(upAt(0.3f, 0.6f), 2.5f));
}

TEST(AlphaCutouts, TextureCutsHolesWhereItIsZero) {
    SceneGeometry scene;
    scene.addShape(squareAt(0), withAlpha(std::make_shared<HalfAlpha>()));
    scene.commit();
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j) {
            float x = (i + 0.5f) / 40, y = (j + 0.5f) / 40;
            SurfaceInteraction si;
            bool hit = scene.intersect(upAt(x, y), kInfinity, &si);
            EXPECT_EQ(hit, x >= 0.5f) << x << " " << y;
            EXPECT_EQ(scene.occluded(upAt(x, y), kInfinity), x >= 0.5f) << x << " " << y;
            if (hit) {
                EXPECT_NEAR(si.uv.x, x, 1e-5f);
            }
        }
}

TEST(AlphaCutouts, FractionalAlphaStopsThatShareOfRays) {
    const int n = 150;  // 22,500 rays; binomial sd of a share p: sqrt(p (1 - p) / n^2)
    for (float a : {0.3f, 0.8f}) {
        SceneGeometry scene;
        scene.addShape(squareAt(0), withAlpha(std::make_shared<ConstantAlpha>(a)));
        scene.addShape(squareAt(10), withAlpha(nullptr, 1));
        scene.commit();
        double pass = shareReachingTop(scene, n), p = 1 - a;
        EXPECT_NEAR(pass, p, 5 * std::sqrt(p * (1 - p)) / n) << "alpha " << a;
    }
}

TEST(AlphaCutouts, StackedSurfacesDecideIndependently) {
    // Two squares of alpha 1/2: a quarter of the rays pass both, not a half (as one shared draw would give).
    const int n = 150;
    SceneGeometry scene;
    scene.addShape(squareAt(0), withAlpha(std::make_shared<ConstantAlpha>(0.5f)));
    scene.addShape(squareAt(0.5f), withAlpha(std::make_shared<ConstantAlpha>(0.5f)));
    scene.addShape(squareAt(10), withAlpha(nullptr, 1));
    scene.commit();
    EXPECT_NEAR(shareReachingTop(scene, n), 0.25, 5 * std::sqrt(0.25 * 0.75) / n);
}

TEST(AlphaCutouts, AnswersAreAFunctionOfTheRay) {
    SceneGeometry scene;
    scene.addShape(squareAt(0), withAlpha(std::make_shared<ConstantAlpha>(0.5f)));
    scene.commit();
    int hits = 0;
    for (int i = 0; i < 200; ++i) {
        Ray r = upAt(0.1f + 0.004f * i, 0.5f);
        SurfaceInteraction si;
        bool first = scene.intersect(r, kInfinity, &si);
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(scene.intersect(r, kInfinity, &si), first);
            EXPECT_EQ(scene.occluded(r, kInfinity), first);
        }
        hits += first;
    }
    EXPECT_GT(hits, 60);  // both answers occur (about 100 each)
    EXPECT_LT(hits, 140);
}

TEST(AlphaCutouts, InstancedShapesKeepTheirMask) {
    SceneGeometry scene;
    int object = scene.createObject("leaf");
    scene.addShapeToObject(object, squareAt(0), withAlpha(std::make_shared<HalfAlpha>()));
    scene.addObjectInstance(object, AnimatedTransform{Transform(), Transform(), 0, 1});
    scene.addObjectInstance(object, AnimatedTransform{translate({0, 0, 2}), translate({0, 0, 2}), 0, 1});
    scene.commit();
    SurfaceInteraction si;
    EXPECT_FALSE(scene.intersect(upAt(0.25f, 0.5f), kInfinity, &si));  // through both instances' holes
    EXPECT_FALSE(scene.occluded(upAt(0.25f, 0.5f), kInfinity));
    ASSERT_TRUE(scene.intersect(upAt(0.75f, 0.5f), kInfinity, &si));
    EXPECT_NEAR(si.p.z, 0.f, 1e-5f);
}

namespace {
// `count` squares of alpha 0, `spacing` apart from z = 0 up, then a solid one (material 1) at z = 5.
void addHolesThenASolidSquare(SceneGeometry& scene, int count, float spacing) {
    for (int i = 0; i < count; ++i)
        scene.addShape(squareAt(spacing * float(i)), withAlpha(std::make_shared<ConstantAlpha>(0.f)));
    scene.addShape(squareAt(5), withAlpha(nullptr, 1));
    scene.commit();
}
}  // namespace

TEST(AlphaCutouts, ManyHolesThenASolidSurface) {
    SceneGeometry scene;
    addHolesThenASolidSquare(scene, 20, 0.1f);
    SurfaceInteraction si;
    ASSERT_TRUE(scene.intersect(upAt(0.4f, 0.4f), kInfinity, &si));
    EXPECT_EQ(si.material, fakeMaterial(1));
    EXPECT_TRUE(scene.occluded(upAt(0.4f, 0.4f), kInfinity));
}

TEST(AlphaCutouts, ARayEndsAfterTheHoleLimit) {
    // 300 holes in a row exceed the documented limit of 256: the ray ends there instead of looping.
    SceneGeometry scene;
    addHolesThenASolidSquare(scene, 300, 0.01f);
    SurfaceInteraction si;
    EXPECT_FALSE(scene.intersect(upAt(0.4f, 0.4f), kInfinity, &si));
}

TEST(AlphaCutouts, ShapesWithoutAlphaAreUnchanged) {
    SceneGeometry scene;
    scene.addShape(squareAt(0), withAlpha(nullptr, 0));
    scene.addShape(squareAt(1), withAlpha(std::make_shared<ConstantAlpha>(0.f), 1));
    scene.commit();
    SurfaceInteraction si;
    ASSERT_TRUE(scene.intersect(upAt(0.5f, 0.5f), kInfinity, &si));
    EXPECT_EQ(si.material, fakeMaterial(0));
    EXPECT_TRUE(scene.occluded(upAt(0.5f, 0.5f), 0.5f + 1.f));
    EXPECT_FALSE(scene.occluded(upAt(0.5f, 0.5f), 0.9f));
}
