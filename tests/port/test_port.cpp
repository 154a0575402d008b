// The many-light module through a host that is not the bundled renderer (toy_host.h): the port renders `vpl`
// and `lightcuts` images through the driver, with its own camera loop, AOVs and statistics, and the images are
// right: vpl's direct light against an independent quadrature of the emitter, lightcuts against vpl.
#include <gtest/gtest.h>

#include <map>

#include "integrator/driver.h"
#include "toy_host.h"

using namespace lc;

namespace {

// What a port's film does with the AOVs: one sum per pixel and channel.
struct PixelAovs final : AovSink {
    std::vector<float> values;
    explicit PixelAovs(size_t channels) : values(channels, 0.f) {}
    void add(int channel, float value) override { values[size_t(channel)] += value; }
};

struct Counts final : StatsSink {
    std::map<std::string, double> numbers;
    void number(const std::string& name, double value) override { numbers[name] = value; }
    void array(const std::string&, const std::vector<double>&) override {}
};

struct Image {
    std::vector<RGB> rgb;
    std::vector<std::vector<float>> aovs;  // per pixel
};

// The port's render loop: one camera ray through each pixel's centre, on one thread.
Image render(const toy::ToyHost& host, ManyLightIntegrator& method) {
    method.preprocess(host, 1);
    Image img;
    for (int y = 0; y < host.height; ++y)
        for (int x = 0; x < host.width; ++x) {
            CameraRay ray = host.cameraRay(Point2((x + 0.5f) / host.width, (y + 0.5f) / host.height));
            PixelAovs aovs(method.aovs().size());
            img.rgb.push_back(method.li(host, ray, uint64_t(y * host.width + x), 0, &aovs));
            img.aovs.push_back(aovs.values);
        }
    return img;
}

// Direct light reflected at a gather point by midpoint quadrature over the emitter (n x n cells), with the
// host's own shadow rays: what the VPL image converges to, computed without any VPL.
RGB directByQuadrature(const toy::ToyHost& host, const ShadingPoint& sp, int n) {
    RGB sum(0.f);
    float cell = 4 * toy::ToyHost::kHalf * toy::ToyHost::kHalf / float(n * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float h = toy::ToyHost::kHalf;
            Point3 q((2 * (i + 0.5f) / n - 1) * h, (2 * (j + 0.5f) / n - 1) * h, toy::ToyHost::kLightZ);
            Vec3 w = q - sp.p;
            float d2 = lengthSquared(w);
            Vec3 wi = w / std::sqrt(d2);
            float cosLight = std::max(0.f, wi.z);  // the emitter faces down: cos = dot(-wi, -z)
            sum += sp.surface->fCos(wi) * host.Le * host.transmittance(sp, q) * (cosLight * cell / d2);
        }
    return sum;
}

}  // namespace

TEST(ToyHostPort, VplDirectLightMatchesQuadrature) {
    toy::ToyHost host;
    VPLSettings vs;
    vs.vplCount = 4096;
    vs.maxDepth = 1;
    auto vpl = makeVPLIntegrator(vs);
    vpl->preprocess(host, 1);
    double sumRel = 0;
    int points = 0, umbra = 0;
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
            CameraRay ray = host.cameraRay(Point2((i + 0.5f) / 8, (j + 0.5f) / 8));
            GatherBuffer buffer;
            host.findGatherPoints(ray.o, ray.d, Normal3(0, 0, 0), 0, 0, 8, &buffer);
            if (buffer.points.empty()) continue;
            RGB truth = directByQuadrature(host, buffer.points[0].sp, 400);
            RGB est = vpl->li(host, ray, 0, 0, nullptr);
            if (truth.luminance() <= 1e-3f) {  // in the sphere's umbra
                EXPECT_LE(est.luminance(), 0.02f * 1e-3f + 1e-6f) << i << " " << j;
                ++umbra;
                continue;
            }
            double rel = std::abs(est.luminance() - truth.luminance()) / truth.luminance();
            EXPECT_LT(rel, 0.03) << "point " << i << " " << j;
            sumRel += rel;
            ++points;
        }
    std::printf("[ figures  ] %d lit points, mean relative error %.4f%%, %d in umbra\n", points,
                100 * sumRel / points, umbra);
    EXPECT_GE(points, 40);
    // 4096 VPLs on a stratified lattice over the emitter against 160,000 quadrature cells: measured 0.0074%.
    EXPECT_LT(sumRel / points, 0.001);
}

TEST(ToyHostPort, LightcutsImageThroughTheDriverMatchesVpl) {
    toy::ToyHost host;
    VPLSettings vs;
    vs.vplCount = 20000;
    auto vpl = makeVPLIntegrator(vs);
    auto cuts = makeLightcutsIntegrator(vs, LightcutSettings{});
    Image ref = render(host, *vpl), img = render(host, *cuts);
    ASSERT_EQ(cuts->aovs().size(), 3u);
    ASSERT_EQ(cuts->aovs()[2].name, "lightcuts.errorbound");
    int lit = 0, within = 0;
    double sumRel = 0, sumCut = 0;
    for (size_t i = 0; i < ref.rgb.size(); ++i) {
        float truth = ref.rgb[i].luminance(), est = img.rgb[i].luminance();
        // The cut's error stays within the bound it reports in its AOV (1e-6 relative for float sums).
        EXPECT_LE(std::abs(est - truth), img.aovs[i][2] * 1.0001f + 1e-6f * truth) << "pixel " << i;
        sumCut += img.aovs[i][0];
        if (truth <= 0) continue;
        double rel = std::abs(est - truth) / truth;
        within += rel <= 0.02;
        sumRel += rel;
        ++lit;
    }
    std::printf("[ figures  ] %d of %d pixels lit, %.2f%% within 2%% of vpl, mean relative error %.3f%%, "
                "mean cut %.1f\n",
                lit, int(ref.rgb.size()), 100.0 * within / lit, 100 * sumRel / lit, sumCut / double(ref.rgb.size()));
    EXPECT_GT(lit, int(ref.rgb.size()) * 9 / 10);
    // The paper's 2% Weber threshold, as on the bundled scenes (measured: 99.95% within 2%, mean 0.28%).
    EXPECT_GE(double(within) / lit, 0.99);
    EXPECT_LT(sumRel / lit, 0.005);
    Counts counts;
    cuts->reportStats(counts);
    EXPECT_EQ(counts.numbers["vpl_count"], double(cuts->vpls().lights.size()));
    EXPECT_GT(counts.numbers["mean_cut_size"], 1);
    EXPECT_LT(counts.numbers["mean_cut_size"], 1000);
    EXPECT_NEAR(counts.numbers["mean_cut_size"], sumCut / double(counts.numbers["shading_points"]), 1e-3);
}

TEST(ToyHostPort, CameraRaysSeeTheEmitter) {
    toy::ToyHost host;
    auto vpl = makeVPLIntegrator(VPLSettings{});
    vpl->preprocess(host, 1);
    CameraRay up{Point3(0.1f, -0.1f, 0.5f), Vec3(0, 0, 1), 0};  // from below the light, past the sphere
    RGB L = vpl->li(host, up, 0, 0, nullptr);
    EXPECT_EQ(L, host.Le);
}
