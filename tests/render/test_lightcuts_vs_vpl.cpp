// Lightcuts approximates the brute-force sum over the same VPLs. At low resolution and one sample per pixel (one
// shading point each, the same in both integrators): every pixel's difference from the vpl integrator is within
// the cut's error bound (the lightcuts.errorbound AOV), the mean relative error is below maxerror, and far fewer
// shadow rays are cast. On the Cornell box (diffuse) and on the coated-gold killeroos (coatedconductor, whose
// material bound was once unbounded: its cuts stopped at maxcutsize in arbitrary order, 22% mean error here).
#include <functional>

#include "occluder_scene.h"
#include "render_test_util.h"

using namespace lc;

static SceneOverrides withIntegrator(const std::string& integrator, int spp = 1) {
    SceneOverrides ov;
    ov.spp = spp;
    ov.integrator = parseIntegratorSpec(integrator);
    return ov;
}

static RenderResult renderQuietly(Scene& scene) {
    RenderOptions opt;
    opt.quiet = true;
    opt.nThreads = 2;
    return renderScene(scene, opt);
}

static RenderResult renderAt(const std::string& file, int resolution, const std::string& integrator) {
    SceneOverrides ov = withIntegrator(integrator);
    ov.xResolution = ov.yResolution = resolution;
    return renderQuietly(*loadScene(file, ov));
}

struct PixelAccuracy {
    double meanRelativeError;
    double shareWithin2Percent;
};

// Every pixel of lc differs from ref by at most its lightcuts.errorbound AOV (up to float rounding); returns the
// mean relative error and the share of pixels within 2%, and records them. Only at 1 sample per pixel: a pixel's
// colour is its samples' filter-weighted mean and an AOV their plain mean, so beyond one sample the AOV is not
// what bounds the pixel's error (the filter-weighted mean of the samples' bounds is).
static PixelAccuracy expectPixelsWithinTheirBounds(const RenderResult& lc, const RenderResult& ref,
                                                   const std::string& what) {
    EXPECT_EQ(lc.stats.number("spp"), 1) << what << ": the per-pixel bound check holds at 1 spp only";
    int within = 0, total = 0, boundViolations = 0;
    double worst = 0, relSum = 0;
    for (int y = 0; y < lc.image.height; ++y)
        for (int x = 0; x < lc.image.width; ++x) {
            RGB a(lc.image.at(x, y, 0), lc.image.at(x, y, 1), lc.image.at(x, y, 2));
            RGB b(ref.image.at(x, y, 0), ref.image.at(x, y, 1), ref.image.at(x, y, 2));
            float diff = std::abs(a.luminance() - b.luminance());
            float bound = lc.image.at(x, y, 5);  // lightcuts.errorbound
            boundViolations += diff > bound * 1.001f + 1e-6f * b.luminance() + 1e-7f;
            float rel = diff / std::max(b.luminance(), 1e-3f);
            worst = std::max(worst, double(rel));
            relSum += rel;
            within += rel <= 0.02f;
            ++total;
        }
    ::testing::Test::RecordProperty("share_within_2_percent", std::to_string(double(within) / total));
    ::testing::Test::RecordProperty("mean_relative_error", std::to_string(relSum / total));
    ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
    EXPECT_EQ(boundViolations, 0) << what;
    EXPECT_LT(relSum / total, 0.02) << what << ": share within 2%: " << double(within) / total << ", worst "
                                    << worst;
    return {relSum / total, double(within) / total};
}

static void expectWithinBoundsOfBruteForce(const std::string& file, int resolution) {
    const std::string vpls = " \"integer vpls\" [4000] \"integer vplseed\" [3]";
    RenderResult lc = renderAt(file, resolution, "lightcuts" + vpls);
    RenderResult ref = renderAt(file, resolution, "vpl" + vpls);
    ASSERT_TRUE(test::allFinite(lc.image));
    EXPECT_EQ(lc.stats.number("vpl_count"), ref.stats.number("vpl_count"));
    expectPixelsWithinTheirBounds(lc, ref, file);
    // Sublinear: far fewer shadow rays than brute force.
    EXPECT_LT(lc.stats.number("shadow_rays") * 5, ref.stats.number("shadow_rays")) << file;
    EXPECT_LE(lc.stats.number("mean_cut_size"), 1000) << file;
    // The AOV channels are there.
    EXPECT_EQ(lc.image.channels(), 6) << file;
}

TEST(LightcutsVsVPL, CornellBoxPixelsWithinTheirErrorBoundOfBruteForce) {
    expectWithinBoundsOfBruteForce("scenes/cornell-box/scene-v4.pbrt", 40);
}

TEST(LightcutsVsVPL, CoatedConductorPixelsWithinTheirErrorBoundOfBruteForce) {
    expectWithinBoundsOfBruteForce("scenes/killeroos/killeroo-coated-gold.pbrt", 48);
}

// The default lightcuts and a variant (`variantParams` added) on the Cornell box, 64x64, 4000 VPLs: both
// within their error bounds of vpl; their accuracy and nodes visited per point, printed.
struct VariantComparison {
    RenderResult base, variant;
    PixelAccuracy accBase{}, accVariant{};
    double nodesBase = 0, nodesVariant = 0;
};
static VariantComparison compareWithDefaultOnCornellBox(const std::string& variantParams,
                                                        const std::string& what) {
    const std::string file = "scenes/cornell-box/scene-v4.pbrt";
    const std::string vpls = " \"integer vpls\" [4000] \"integer vplseed\" [3]";
    RenderResult ref = renderAt(file, 64, "vpl" + vpls);
    VariantComparison c;
    c.base = renderAt(file, 64, "lightcuts" + vpls);
    c.variant = renderAt(file, 64, "lightcuts" + vpls + variantParams);
    c.accBase = expectPixelsWithinTheirBounds(c.base, ref, "defaults");
    c.accVariant = expectPixelsWithinTheirBounds(c.variant, ref, what);
    c.nodesBase = c.base.stats.number("nodes_visited_per_shading_point");
    c.nodesVariant = c.variant.stats.number("nodes_visited_per_shading_point");
    std::printf("defaults: %.2f%% within 2%%, %.0f nodes, %.0f rays; %s: %.2f%%, %.0f nodes, %.0f rays\n",
                100 * c.accBase.shareWithin2Percent, c.nodesBase,
                c.base.stats.number("shadow_rays_per_shading_point"), what.c_str(),
                100 * c.accVariant.shareWithin2Percent, c.nodesVariant,
                c.variant.stats.number("shadow_rays_per_shading_point"));
    return c;
}

// Penumbra refinement spends a cut better than a lower maxerror: on the Cornell box (whose boxes' shadows and
// unlit ceiling take most of the pixels over 2%), the default penumbrascale at maxerror 0.02 visits fewer nodes
// than penumbrascale 1 at 0.017 and puts at least as many pixels within 2% of vpl. Measured: 341 nodes per
// point and 99.71% against 352 and 99.44% (313693a, session 11's machine); 99.46% against 99.24% on another
// machine (2026-12-22), the same in the gcc and clang builds. Both stay within their error bounds.
TEST(LightcutsVsVPL, PenumbraRefinementBuysMoreAccuracyPerNodeThanALowerMaxError) {
    VariantComparison c = compareWithDefaultOnCornellBox(" \"float maxerror\" [0.017] \"float penumbrascale\" [1]",
                                                         "maxerror 0.017, penumbrascale 1");
    EXPECT_LT(c.nodesBase, c.nodesVariant);
    EXPECT_GE(c.accBase.shareWithin2Percent, c.accVariant.shareWithin2Percent);
}

// Four representatives per estimate (estimatelevels 2) buy accuracy with rays instead of nodes: on the Cornell
// box at maxerror 0.04 they put at least as many pixels within 2% of vpl as two representatives at 0.02, with
// fewer nodes visited (no more than 80%); on the coated-gold killeroos (glossy lobes, occlusion culling, occluder
// patches) they stay within their error bounds. Measured in the Release build: 99.98% within 2% with 236 nodes
// and 325 shadow rays per point, against 99.71% with 341 nodes and 269 rays.
TEST(LightcutsVsVPL, FourRepresentativesBuyAccuracyAtAHigherMaxError) {
    VariantComparison c = compareWithDefaultOnCornellBox(
        " \"float maxerror\" [0.04] \"integer estimatelevels\" [2]", "estimatelevels 2, maxerror 0.04");
    EXPECT_GE(c.accVariant.shareWithin2Percent, c.accBase.shareWithin2Percent);
    EXPECT_LT(c.nodesVariant, 0.8 * c.nodesBase);
    // The child's new ray is reused when the child enters the cut (without that reuse: 1.8x).
    EXPECT_LT(c.variant.stats.number("shadow_rays"), 1.3 * c.base.stats.number("shadow_rays"));

    const std::string vpls = " \"integer vpls\" [4000] \"integer vplseed\" [3]";
    const std::string gold = "scenes/killeroos/killeroo-coated-gold.pbrt";
    RenderResult goldRef = renderAt(gold, 48, "vpl" + vpls);
    RenderResult goldFour = renderAt(gold, 48, "lightcuts" + vpls + " \"integer estimatelevels\" [2]");
    expectPixelsWithinTheirBounds(goldFour, goldRef, "coated gold, estimatelevels 2");
    EXPECT_GT(goldFour.stats.number("clusters_culled_by_blockers"), 0);
}

// A floor and a back wall under a small light, with a large square in between (`blockerParams` added to it),
// seen from `cameraDistance` times the usual distance with a field of view as many times narrower.
static RenderResult renderOccluderScene(const std::string& integrator, const std::string& blockerParams,
                                        double cameraDistance = 1) {
    std::string eye = std::to_string(3 * cameraDistance), fov = std::to_string(50 / cameraDistance);
    std::string scene =
        "Film \"rgb\" \"integer xresolution\" [32] \"integer yresolution\" [32]\n"
        "LookAt 0 " +
        eye + " " + eye + "  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" [" + fov +
        "]\nWorldBegin\n"
        "Material \"diffuse\" \"rgb reflectance\" [0.5 0.5 0.5]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2 2 0 -2 2 0 2 -2 0 2] \"integer indices\" [0 1 2 0 2 3]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2 2 0 -2 2 3 -2 -2 3 -2] \"integer indices\" [0 1 2 0 2 3]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-0.7 1 -0.7 0.7 1 -0.7 0.7 1 0.7 -0.7 1 0.7] "
        "\"integer indices\" [0 1 2 0 2 3] " +
        blockerParams +
        "\nAttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [40 40 40]\n"
        "Shape \"trianglemesh\" \"point3 P\" [-0.2 2 -0.2 -0.2 2 0.2 0.2 2 0.2 0.2 2 -0.2] "
        "\"integer indices\" [0 1 2 0 2 3]\nAttributeEnd\n";
    return renderQuietly(*loadSceneFromString(scene, withIntegrator(integrator)));
}

// Renders `render`'s scene with vpl and with lightcuts, culling on and off: the culling must cull clusters and
// save shadow rays, and both lightcuts images must stay within their error bounds of vpl.
static void expectCullingExactAndSaving(const std::function<RenderResult(const std::string&)>& render,
                                        const std::string& vpls, const std::string& what) {
    RenderResult ref = render("vpl" + vpls);
    RenderResult on = render("lightcuts" + vpls);
    RenderResult off = render("lightcuts" + vpls + " \"bool occlusionculling\" false");
    EXPECT_GT(on.stats.number("clusters_culled_by_blockers"), 1000) << what;
    EXPECT_EQ(off.stats.number("clusters_culled_by_blockers"), 0) << what;
    EXPECT_LT(on.stats.number("shadow_rays"), 0.9 * off.stats.number("shadow_rays")) << what;
    double relOn = expectPixelsWithinTheirBounds(on, ref, what + ", occlusionculling true").meanRelativeError;
    double relOff = expectPixelsWithinTheirBounds(off, ref, what + ", occlusionculling false").meanRelativeError;
    ::testing::Test::RecordProperty("mean_relative_error_off", std::to_string(relOff));
    ::testing::Test::RecordProperty("mean_relative_error_on", std::to_string(relOn));
    ::testing::Test::RecordProperty("clusters_culled",
                                    std::to_string(on.stats.number("clusters_culled_by_blockers")));
    ::testing::Test::RecordProperty("shadow_rays_on_over_off", std::to_string(on.stats.number("shadow_rays") /
                                                                              off.stats.number("shadow_rays")));
    std::printf("[%s] culled %.0f, shadow rays on/off %.0f/%.0f, mean cut on/off %.1f/%.1f\n", what.c_str(),
                on.stats.number("clusters_culled_by_blockers"), on.stats.number("shadow_rays"),
                off.stats.number("shadow_rays"), on.stats.number("mean_cut_size"),
                off.stats.number("mean_cut_size"));
}

// Occlusion culling: clusters of the light behind the square are proven occluded without further rays
// (clusters_culled_by_blockers > 0, fewer shadow rays than with "bool occlusionculling" false), and both renders
// stay within their error bounds of vpl.
TEST(LightcutsVsVPL, OcclusionCullingIsExactAndSavesRays) {
    expectCullingExactAndSaving([](const std::string& integrator) { return renderOccluderScene(integrator, ""); },
                                " \"integer vpls\" [4000]", "square");
}

// A room lit by a uniform sky through a 1x1 opening in its ceiling: floor, back wall and a ceiling of four
// quads around the opening, seen from inside.
static RenderResult renderSkylitRoom(const std::string& integrator) {
    auto quad = [](const std::string& p) {
        return "Shape \"trianglemesh\" \"point3 P\" [" + p + "] \"integer indices\" [0 1 2 0 2 3]\n";
    };
    std::string scene =
        "Film \"rgb\" \"integer xresolution\" [32] \"integer yresolution\" [32]\n"
        "LookAt 0 1.2 1.9  0 0 -0.5  0 1 0\nCamera \"perspective\" \"float fov\" [70]\nWorldBegin\n"
        "LightSource \"infinite\" \"rgb L\" [1 1 1]\n"
        "Material \"diffuse\" \"rgb reflectance\" [0.5 0.5 0.5]\n" +
        quad("-2 0 -2 2 0 -2 2 0 2 -2 0 2") + quad("-2 0 -2 2 0 -2 2 2 -2 -2 2 -2") +
        quad("-2 2 -2 2 2 -2 2 2 -0.5 -2 2 -0.5") + quad("-2 2 0.5 2 2 0.5 2 2 2 -2 2 2") +
        quad("-2 2 -0.5 -0.5 2 -0.5 -0.5 2 0.5 -2 2 0.5") + quad("0.5 2 -0.5 2 2 -0.5 2 2 0.5 0.5 2 0.5");
    return renderQuietly(*loadSceneFromString(scene, withIntegrator(integrator)));
}

// Occlusion culling of directional lights (an environment's VPLs): clusters of sky directions behind the
// ceiling or the wall are proven occluded as cones of directions, and the image stays within its bounds of
// vpl with culling on and off.
TEST(LightcutsVsVPL, OcclusionCullingOfDirectionalLightsIsExactAndSavesRays) {
    expectCullingExactAndSaving(renderSkylitRoom, " \"integer vpls\" [4000] \"integer maxdepth\" [1]", "sky");
}

// The host offsets a shadow ray's origin by 1e-4 of its largest coordinate (in camera space): with the camera
// 1000x farther away that is about 0.4 here, 40% of the distance to the square. The shadow volumes are taken
// from the rays' origins, so the culling stays exact (with volumes from the shading point, 6 pixels of this
// image fell outside their error bounds).
TEST(LightcutsVsVPL, OcclusionCullingHoldsForTheHostsOffsetRayOrigins) {
    const std::string vpls = " \"integer vpls\" [4000]";
    RenderResult ref = renderOccluderScene("vpl" + vpls, "", 1000);
    RenderResult on = renderOccluderScene("lightcuts" + vpls, "", 1000);
    EXPECT_GT(on.stats.number("clusters_culled_by_blockers"), 1000);
    expectPixelsWithinTheirBounds(on, ref, "camera 1000x farther");
}

// The occluder scene with its square made of a 12x12 grid of quads: `welded` shares the grid's vertices between
// its triangles, otherwise every triangle has its own three (no mesh neighbours, so no patches).
static RenderResult renderGridOccluderScene(const std::string& integrator, bool welded) {
    return renderQuietly(*loadSceneFromString(test::occluderSceneText(test::gridBlockerParams(12, welded)),
                                              withIntegrator(integrator)));
}

// Occluder patches: behind a blocker of small triangles, clusters that no single triangle hides are proven
// occluded by the disc of the triangle's mesh neighbours (bounds/visibility_bounds.h, PatchShadow). With the
// grid's vertices shared, patches prove clusters hidden and the cut casts fewer shadow rays than with every
// triangle on its own (no neighbours, no patches); both images stay within their error bounds of vpl.
TEST(LightcutsVsVPL, OccluderPatchesAreExactAndSaveRays) {
    const std::string vpls = " \"integer vpls\" [4000]";
    RenderResult ref = renderGridOccluderScene("vpl" + vpls, true);
    RenderResult welded = renderGridOccluderScene("lightcuts" + vpls, true);
    RenderResult separate = renderGridOccluderScene("lightcuts" + vpls, false);
    EXPECT_GT(welded.stats.number("occluder_patch_proofs"), 1000);
    EXPECT_EQ(separate.stats.number("occluder_patch_proofs"), 0);
    EXPECT_LT(welded.stats.number("shadow_rays"), 0.9 * separate.stats.number("shadow_rays"));
    expectPixelsWithinTheirBounds(welded, ref, "welded grid (patches)");
    expectPixelsWithinTheirBounds(separate, ref, "separate triangles (no patches)");
    std::printf("[patches] proofs %.0f, shadow rays welded/separate %.0f/%.0f, culled %.0f/%.0f\n",
                welded.stats.number("occluder_patch_proofs"), welded.stats.number("shadow_rays"),
                separate.stats.number("shadow_rays"), welded.stats.number("clusters_culled_by_blockers"),
                separate.stats.number("clusters_culled_by_blockers"));
}

// A blocker with an alpha mask is not opaque: the host reports no blockers in such a scene, nothing is culled,
// and the light through the fully transparent square reaches the floor as in vpl.
TEST(LightcutsVsVPL, OcclusionCullingIgnoresAlphaMaskedBlockers) {
    const std::string vpls = " \"integer vpls\" [4000]";
    RenderResult ref = renderOccluderScene("vpl" + vpls, "\"float alpha\" [0]");
    RenderResult lc = renderOccluderScene("lightcuts" + vpls, "\"float alpha\" [0]");
    RenderResult solid = renderOccluderScene("vpl" + vpls, "");
    EXPECT_EQ(lc.stats.number("clusters_culled_by_blockers"), 0);
    expectPixelsWithinTheirBounds(lc, ref, "alpha 0 blocker");
    // The transparent square lets more light through than the solid one (the test sees the difference).
    EXPECT_GT(test::meanRGB(lc.image).g, 1.2f * test::meanRGB(solid.image).g);
}

// An emitter made of many triangles must not blow the VPL budget (each VPL then picks its triangle by power),
// and the direct-only VPL image must carry the emitter's energy (against path tracing with maxdepth 1). The box
// filter keeps the two estimators comparable: with a weighted filter a pixel's sum(w L) / sum(w) over 256
// samples and a single sample's L differ in expectation where the image varies inside the filter (4% here).
TEST(VPLGeneration, ManyTriangleEmittersKeepTheBudgetAndTheEnergy) {
    std::string mesh = "Shape \"trianglemesh\" \"point3 P\" [";
    std::string idx = "\"integer indices\" [";
    const int n = 40;  // a 40x40 grid of quads: 3200 emitting triangles on the ceiling, facing down
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            mesh += std::to_string(-0.5 + double(i) / n) + " 1.99 " + std::to_string(-0.5 + double(j) / n) + " ";
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            idx += std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + " " + std::to_string(a) +
                   " " + std::to_string(d) + " " + std::to_string(c) + " ";
        }
    std::string scene = "Film \"rgb\" \"integer xresolution\" [24] \"integer yresolution\" [24]\nPixelFilter \"box\"\n"
                        "LookAt 0 1 3.5  0 1 0  0 1 0\nCamera \"perspective\" \"float fov\" [50]\nWorldBegin\n"
                        "Material \"diffuse\" \"rgb reflectance\" [0.5 0.5 0.5]\n"
                        "Shape \"trianglemesh\" \"point3 P\" [-1 0 -1 1 0 -1 1 0 1 -1 0 1] \"integer indices\" [0 1 2 0 2 3]\n"
                        "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [4 4 4]\n" +
                        mesh + "] " + idx + "]\nAttributeEnd\n";
    auto render = [&](const std::string& integrator, int spp) {
        return renderQuietly(*loadSceneFromString(scene, withIntegrator(integrator, spp)));
    };
    RenderResult v = render("vpl \"integer vpls\" [2000] \"integer maxdepth\" [1]", 1);
    RenderResult p = render("path \"integer maxdepth\" [1]", 256);
    EXPECT_LE(v.stats.number("vpl_direct_count"), 2000);
    double mv = 0, mp = 0;
    for (int y = 12; y < 24; ++y)  // the lit floor in the lower half of the image
        for (int x = 0; x < 24; ++x) {
            mv += v.image.at(x, y, 1);
            mp += p.image.at(x, y, 1);
        }
    RecordProperty("vpl_over_path_floor", std::to_string(mv / mp));
    EXPECT_NEAR(mv / mp, 1.0, 0.03);
}
