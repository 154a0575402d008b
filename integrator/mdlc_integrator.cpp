// `mdlc` as a ManyLightIntegrator (driver.h): the light trees and the absolute floor as for lightcuts, then one
// product cut (mdlc.h) per pixel over the gather points the host gathered for it.
#include <algorithm>

#include "base/rng.h"
#include "integrator/driver.h"

namespace lc {

namespace {

class MdlcIntegrator final : public ManyLightIntegrator {
  public:
    MdlcIntegrator(const VPLSettings& vs, const MdlcSettings& ms) : ManyLightIntegrator(vs), settings_(ms) {
        vplSettings_.gatherScope = GatherScope::Pixel;
    }
    std::string name() const override { return "mdlc"; }
    std::string settingsText() const override {
        return lc::settingsText(vplSettings_) + " " + lc::settingsText(settings_);
    }
    GatherScope scope() const override { return GatherScope::Pixel; }
    const std::vector<AovDefinition>& aovs() const override {
        static const std::vector<AovDefinition> aovs = {
            {"mdlc.pairs", "(gather cluster, light cluster) pairs in the pixel's final cut"},
            {"mdlc.gatherpoints", "gather points in the pixel's gather tree"},
            {"mdlc.shadowrays", "shadow rays the pixel's cut cast"},
            {"mdlc.errorbound", "sum of the final cut's error bounds over the pixel's film weight (luminance): an "
                                "upper bound of the pixel's error against the brute-force sum at its gather points"}};
        return aovs;
    }
    enum Aov { kPairs, kGatherPoints, kShadowRays, kErrorBound };

    RGB shadePixel(const ManyLightHost&, const GatherBuffer& pixel, int thread, AovSink* aovs) const override {
        PairCutStats st;
        uint64_t seed = hashValues(uint64_t(vplSettings_.seed), pixel.points.empty() ? 0 : pixel.points[0].pixel,
                                   0x6d646c63);
        RGB L = evaluator_->evaluate(pixel.points, pixel.weightSum, seed, &st);
        count(st, counters_[size_t(thread)]);
        if (aovs) {
            // The film divides an AOV by the pixel's sample count: a per-pixel value is added that many times.
            float n = float(std::max(1, pixel.samples));
            aovs->add(kPairs, float(st.pairs) * n);
            aovs->add(kGatherPoints, float(st.gatherPoints) * n);
            aovs->add(kShadowRays, float(st.shadowRays) * n);
            aovs->add(kErrorBound, pixel.weightSum > 0 ? float(st.errorBound / pixel.weightSum) * n : 0.f);
        }
        return L;
    }

  private:
    void preprocessMethod(const ManyLightHost& host) override {
        // One forest over every time instant (with per-instant clusters when there are several).
        forest_ = LightForest::build(vpls_, settings_.builder, uint64_t(vplSettings_.seed), settings_.representatives);
        // The floor is lightcuts' (driver.cpp), per unit of film weight, from lightcuts' settings at a point, on a
        // forest of the first instant's lights.
        LightcutSettings ls;
        ls.builder = settings_.builder;
        ls.representatives = settings_.representatives;
        LightForest first = vpls_.instants > 1 ? LightForest::build(vpls_, ls.builder, uint64_t(vplSettings_.seed),
                                                                    ls.representatives, 0)
                                               : LightForest();
        LightcutEvaluator prepass(vpls_, vpls_.instants > 1 ? first : forest_, host, ls, 0.f);
        absoluteFloor_ = settings_.minError * meanRadianceEstimate(host, [&](const ShadingPoint& sp) {
                             CutStats st;
                             return prepass.evaluate(sp, &st);
                         });
        evaluator_ = std::make_unique<ProductCutEvaluator>(vpls_, forest_, host, settings_, absoluteFloor_);
    }

    // One gather point alone (a renderer driving mdlc per camera sample): the product cut of a one-point tree.
    RGB shade(const ManyLightHost&, const ShadingPoint& sp, Counters& c, AovSink*) const override {
        thread_local std::vector<GatherPoint> one(1);
        one[0].sp = sp;
        one[0].strength = RGB(1.f);
        PairCutStats st;
        RGB L = evaluator_->evaluate(one, 1.0, 0, &st);
        count(st, c);
        return L;
    }

    static void count(const PairCutStats& st, Counters& c) {
        c.pixels++;
        c.shadingPoints += st.gatherPoints;
        c.shadowRays += st.shadowRays;
        c.nodesVisited += st.nodesVisited;
        c.cutSizeSum += st.pairs;
        c.gatherSplits += st.gatherSplits;
        c.lightSplits += st.lightSplits;
        c.countCutSize(st.pairs);
    }

    void reportMethod(StatsSink& out, const Counters& t) const override {
        double pixels = double(std::max(1LL, t.pixels));
        out.number("pixels", double(t.pixels));
        out.number("mean_pairs_per_pixel", double(t.cutSizeSum) / pixels);
        out.number("gather_points_per_pixel", double(t.shadingPoints) / pixels);
        out.number("shadow_rays_per_pixel", double(t.shadowRays) / pixels);
        out.number("pairs_visited_per_pixel", double(t.nodesVisited) / pixels);
        double splits = double(std::max(1LL, t.gatherSplits + t.lightSplits));
        out.number("gather_split_share", double(t.gatherSplits) / splits);
        out.number("gather_splits", double(t.gatherSplits));
        out.number("light_splits", double(t.lightSplits));
        out.array("pairs_histogram_pow2", std::vector<double>(t.cutHistogram.begin(), t.cutHistogram.end()));
        out.number("tree_build_seconds", forest_.buildSeconds);
        out.number("tree_memory_bytes", double(forest_.memoryBytes()));
        out.number("absolute_error_floor", absoluteFloor_);
    }

    MdlcSettings settings_;
    LightForest forest_;
    std::unique_ptr<ProductCutEvaluator> evaluator_;
    float absoluteFloor_ = 0;
};

}  // namespace

std::unique_ptr<ManyLightIntegrator> makeMdlcIntegrator(const VPLSettings& vplSettings, const MdlcSettings& settings) {
    return std::make_unique<MdlcIntegrator>(vplSettings, settings);
}

}  // namespace lc
