#include "tests/bounds/tightness_harness.h"

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "bounds/fast_bounds.h"
#include "tests/bounds/tightness_thresholds.h"
#include "tests/bounds/true_maximum.h"

namespace lc {
namespace bt {

long tightnessConfigsPerCase() {
    const char* e = std::getenv("LC_TIGHTNESS_CONFIGS");
    return e ? std::max(100L, std::atol(e)) : 100000L;
}

namespace {

D3 fromLocalD(const Frame& f, D3 l) { return l.x * D3(f.x) + l.y * D3(f.y) + l.z * D3(f.z); }

D3 clampToBox(D3 q, const Bounds3& b) {
    return D3(std::clamp(q.x, double(b.pMin.x), double(b.pMax.x)), std::clamp(q.y, double(b.pMin.y), double(b.pMax.y)),
              std::clamp(q.z, double(b.pMin.z), double(b.pMax.z)));
}

// Seeds of the box searches: the lights, the box's centre and corners, the point nearest the shading point,
// points of the box along the lobes' peak directions from p, and (oriented) along the normal cone's axis.
std::vector<D3> boxSeeds(const BoxTerms& t) {
    const Bounds3& b = t.c.box;
    std::vector<D3> s;
    for (const Vec3& y : t.c.y) s.push_back(D3(y));
    D3 centre = 0.5 * (D3(b.pMin) + D3(b.pMax));
    s.push_back(centre);
    for (int k = 0; k < 8; ++k) s.push_back(D3(b.corner(k)));
    s.push_back(clampToBox(t.p, b));
    double dist = lend(centre - t.p);
    std::vector<D3> dirs;
    for (const D3& l : lobePeaks(t.mat.ref, t.wo)) dirs.push_back(normd(fromLocalD(t.c.frame, l)));
    if (t.type == LightType::Oriented) dirs.push_back(-1.0 * t.axis);
    for (const D3& d : dirs) {
        double tc = dotd(centre - t.p, d);
        if (tc > 0) s.push_back(clampToBox(t.p + tc * d, b));
        // Where the ray along d crosses the box (slab test): its entry and midpoint.
        double t0 = 0, t1 = 1e300;
        for (int k = 0; k < 3; ++k) {
            double o = k == 0 ? t.p.x : (k == 1 ? t.p.y : t.p.z), dk = k == 0 ? d.x : (k == 1 ? d.y : d.z);
            double lo = b.pMin[k], hi = b.pMax[k];
            if (dk == 0) {
                if (o < lo || o > hi) t1 = -1;
                continue;
            }
            double a = (lo - o) / dk, c = (hi - o) / dk;
            t0 = std::max(t0, std::min(a, c));
            t1 = std::min(t1, std::max(a, c));
        }
        if (t0 <= t1) {  // along the ray inside the box: 6 points, geometrically spaced from its entry
            double first = std::max(t0, 1e-6 * dist);
            for (int k = 0; k < 6; ++k) s.push_back(clampToBox(t.p + (first * std::pow(t1 / first, k / 5.0)) * d, b));
        }
        s.push_back(clampToBox(t.p + dist * d, b));
        // Where G saturates (d^2 = minDist2), the product M G peaks along the lobe's direction.
        if (t.c.minDist2 > 0) s.push_back(clampToBox(t.p + std::sqrt(double(t.c.minDist2)) * d, b));
    }
    return s;
}

struct Metric {
    Ratios regular, degenerate;
    long violations = 0, evaluated = 0, infinite = 0;
    double worst = 1e300;  // smallest bound / truth seen
    std::vector<std::string> messages;
    void check(double bound, double truth, bool isRegular, const char* what, uint64_t chunk, long index) {
        ++evaluated;
        if (std::isinf(bound)) ++infinite;
        if (violates(bound, truth)) {
            ++violations;
            if (messages.size() < 3) {
                char text[160];
                std::snprintf(text, sizeof text, "%s: bound %.9g below the true maximum %.9g (chunk %llu, config %ld)",
                              what, bound, truth, static_cast<unsigned long long>(chunk), index);
                messages.push_back(text);
            }
        }
        if (truth > 0 && std::isfinite(truth) && bound / truth < worst) worst = bound / truth;
        (isRegular ? regular : degenerate).add(bound, truth);
    }
    void merge(const Metric& o) {
        regular.r.insert(regular.r.end(), o.regular.r.begin(), o.regular.r.end());
        degenerate.r.insert(degenerate.r.end(), o.degenerate.r.begin(), o.degenerate.r.end());
        violations += o.violations;
        evaluated += o.evaluated;
        infinite += o.infinite;
        worst = std::min(worst, o.worst);
        for (const std::string& m : o.messages)
            if (messages.size() < 3) messages.push_back(m);
    }
};

const std::vector<const char*>& metricNames(bool boxed) {
    static const std::vector<const char*> box = {"G", "Gfast", "M", "Mlocal", "Mfast", "MG", "MGfast"},
                                          cone = {"M"};
    return boxed ? box : cone;
}

struct ChunkResult {
    std::vector<Metric> metrics;
    long worldAboveLocal = 0, evaluations = 0;
};

// The fast path of the cut's inner loop for this cluster: G and M from one CosineBox of the vectors p - y.
void fastBounds(LightType type, const Config& c, const Material& mat, double* g, double* m, double* mg) {
    Bounds3 fromLights = vectorsToPointFast(c.box, c.p);
    CosineBox cosines(fromLights);
    float cosG = type == LightType::Omni ? 1.f : cosineBoundConeFast(cosines, c.normals);
    float d2 = std::max(minSquaredLengthFast(fromLights), c.minDist2);
    *g = cosG == 0 ? 0.0 : (d2 > 0 ? double(cosG / d2) : kInfinity);
    const MaterialLobes& l = mat.lobes;
    *m = l.isDiffuseOnly()
             ? diffuseBoundFast(l.diffuseReflectance, l.diffuseTransmittance, c.wo.z, c.frame.z, cosines)
             : materialBoundFast(l, c.wo, cosines, c.frame);
    // As the cut multiplies them (integrator/lightcut.cpp: 1e-5 relative for the float products).
    *mg = (*g == 0 || *m == 0) ? 0.0 : double(float(*m) * float(*g) * (1 + 1e-5f));
}

void runBoxConfig(LightType type, const Material& mat, const Config& c, uint64_t seed, long i, ChunkResult* res) {
    Bounds3 from = vectorsToPoint(c.box, c.p), to(-from.pMax, -from.pMin);
    double g = type == LightType::Omni ? omniBound(from, c.minDist2) : orientedBound(from, c.normals, c.minDist2);
    double mW = materialBoundBox(mat.lobes, c.wo, to, c.frame);
    double mL = materialBoundBox(mat.lobes, c.wo, boxToFrame(to, c.frame));
    double mg = (g == 0 || mW == 0) ? 0 : mW * g;
    double gF, mF, mgF;
    fastBounds(type, c, mat, &gF, &mF, &mgF);

    int evals = 0;
    BoxTruth truth = boxTruth(type, c, mat, &evals);
    double tg = truth.g, tm = truth.m, tmg = truth.mg;
    res->evaluations += evals;
    std::vector<Metric>& m = res->metrics;
    m[0].check(g, tg, c.regular, "G", seed, i);
    m[1].check(gF, tg, c.regular, "G (fast)", seed, i);
    m[2].check(mW, tm, c.regular, "M (world box)", seed, i);
    m[3].check(mL, tm, c.regular, "M (local box)", seed, i);
    m[4].check(mF, tm, c.regular, "M (fast)", seed, i);
    m[5].check(mg, tmg, c.regular, "M*G", seed, i);
    m[6].check(mgF, tmg, c.regular, "M*G (fast)", seed, i);
    if (c.regular && mW > mL * (1 + 1e-3)) ++res->worldAboveLocal;
}

// One chunk of configurations of one case, with its own seed (results do not depend on the thread count).
ChunkResult runChunk(LightType type, const MaterialFamily& family, int ci, uint64_t seed, long count) {
    bool boxed = type != LightType::Directional;
    ChunkResult res;
    res.metrics.resize(metricNames(boxed).size());
    TestRng r(seed);
    for (long i = 0; i < count; ++i) {
        bool degenerate = i % 5 == 4;
        Material mat = family.make(r, ci);
        if (boxed) {
            runBoxConfig(type, mat, makeBoxConfig(r, type, degenerate), seed, i, &res);
        } else {
            Config c = makeDirectionalConfig(r, degenerate);
            int evals = 0;
            res.metrics[0].check(materialBound(mat.lobes, c.wo, c.dirCone), directionalTruth(c, mat, &evals),
                                 c.regular, "M (cone)", seed, i);
            res.evaluations += evals;
        }
    }
    return res;
}

}  // namespace

BoxTruth boxTruth(LightType type, const Config& c, const Material& mat, int* evaluations) {
    BoxTerms t(c, type, mat);
    std::vector<D3> seeds = boxSeeds(t);
    SearchBudget budget;
    BoxTruth truth;
    D3 atG, atM;
    truth.g = maximizeOverBox([&](D3 y) { return t.g(y); }, c.box, t.p, seeds, budget, evaluations, &atG);
    truth.m = maximizeOverBox([&](D3 y) { return t.m(y); }, c.box, t.p, seeds, budget, evaluations, &atM);
    // A shading point inside the box (or on it) sees every direction into the box from arbitrarily close, where
    // the box search's steps are coarse: M's maximum over those directions, searched on the sphere.
    if (c.box.inside(c.p)) {
        Bounds3 b = c.box;
        bool flat = false;
        for (int k = 0; k < 3; ++k) flat = flat || b.pMin[k] == b.pMax[k];
        if (!flat) {
            auto into = [&](D3 w) {
                const double d[3] = {w.x, w.y, w.z};
                for (int k = 0; k < 3; ++k)
                    if ((c.p[k] == b.pMin[k] && d[k] < 0) || (c.p[k] == b.pMax[k] && d[k] > 0)) return 0.0;
                return t.m(t.p + 1e-3 * lend(D3(b.pMax) - D3(b.pMin)) * w);
            };
            std::vector<D3> dirs;
            for (const D3& l : lobePeaks(mat.ref, t.wo)) dirs.push_back(normd(fromLocalD(c.frame, l)));
            D3 toM = atM - t.p;
            if (dotd(toM, toM) > 0) dirs.push_back(normd(toM));
            D3 best;
            double m = maximizeOverCone(into, D3(0, 0, 1), -1, dirs, budget, evaluations, &best);
            if (m > truth.m) {
                truth.m = m;
                atM = t.p + 1e-3 * lend(D3(b.pMax) - D3(b.pMin)) * best;
            }
        }
    }
    // The product peaks near one of its factors' peaks, or between them: those are seeds too.
    seeds.push_back(atG);
    seeds.push_back(atM);
    seeds.push_back(0.5 * (atG + atM));
    D3 toM = atM - t.p;
    if (c.minDist2 > 0 && dotd(toM, toM) > 0) {  // M's best direction where G saturates (at d <= minDist)
        for (double f : {1.0, 0.3, 0.1, 0.01})
            seeds.push_back(clampToBox(t.p + f * std::sqrt(double(c.minDist2)) * normd(toM), c.box));
    }
    truth.mg = maximizeOverBox([&](D3 y) { return t.mg(y); }, c.box, t.p, seeds, budget, evaluations);
    return truth;
}

// Asserts (or, in a reference run, records) the tightness of one class of ratios against its threshold.
void checkTightness(const std::string& key, Ratios& ratios, long minimum) {
    const char* refPath = std::getenv("LC_TIGHTNESS_REFERENCE");
    std::ofstream file;
    if (refPath) {
        file.open(refPath, std::ios::app);
        ASSERT_TRUE(file) << "cannot write " << refPath;
    }
    std::ofstream* reference = refPath ? &file : nullptr;
    long n = long(ratios.r.size());
    EXPECT_GE(n, minimum) << key << ": too few configurations with a nonzero, finite truth";
    if (n == 0) return;
    double q[kLevelCount];
    for (int i = 0; i < kLevelCount; ++i) q[i] = ratios.quantile(kLevels[i]);
    std::printf("TIGHTNESS %s n=%ld median %.6g p90 %.6g\n", key.c_str(), n, q[0], q[kP90Index]);
    if (reference) {
        char line[64];
        *reference << "{\"" << key << "\", " << n << ", {";
        for (int i = 0; i < kLevelCount; ++i) {
            if (std::isinf(q[i])) {
                std::snprintf(line, sizeof line, "%sINFINITY", i ? ", " : "");
            } else {
                std::snprintf(line, sizeof line, "%s%.9g", i ? ", " : "", q[i]);
            }
            *reference << line;
        }
        *reference << "}},\n";
        return;
    }
    const Threshold* t = findThreshold(key);
    if (!t) {
        ADD_FAILURE() << "no tightness threshold for " << key << " (measured median " << q[0] << ", p90 " << q[kP90Index]
                      << ")";
        return;
    }
    for (int k : {0, kP90Index}) {
        double limit = thresholdFor(*t, kLevels[k], n);
        if (std::isnan(limit)) {
            ADD_FAILURE() << key << ": " << n << " ratios are too few for a threshold at level " << kLevels[k];
            continue;
        }
        EXPECT_LE(q[k], limit) << key << ": the bound got looser at level " << kLevels[k] << " (n " << n
                               << ", reference n " << t->n << ")";
    }
}

double directionalTruth(const Config& c, const Material& mat, int* evaluations) {
    D3 wo = normd(D3(c.wo));
    std::vector<D3> seeds = c.dirs;
    seeds.push_back(D3(c.dirCone.axis));
    for (const D3& d : lobePeaks(mat.ref, wo)) seeds.push_back(d);
    return maximizeOverCone([&](D3 w) { return refFCos(mat.ref, wo, w); }, D3(c.dirCone.axis),
                            c.dirCone.cosHalfAngle, seeds, SearchBudget(), evaluations);
}

void runFamily(LightType type, const MaterialFamily& family, long perCase, uint64_t seed) {
    if (std::getenv("LC_TIGHTNESS_REFERENCE"))
        seed = hashValues(seed, 0x7265666572656e63ULL);  // other configurations than the test's
    const char* tname = lightTypeName(type);
    bool boxed = type != LightType::Directional;
    const std::vector<const char*>& names = metricNames(boxed);
    const int cases = int(family.cases.size()), kChunks = 8;
    long perChunk = (perCase + kChunks - 1) / kChunks;
    perCase = perChunk * kChunks;
    // Chunks run on up to two threads (the machine is shared); assertions happen here, on the main thread.
    std::vector<ChunkResult> results(size_t(cases * kChunks));
    std::atomic<int> next{0};
    auto worker = [&] {
        for (int j; (j = next++) < cases * kChunks;)
            results[size_t(j)] = runChunk(type, family, j / kChunks, hashValues(seed, j / kChunks, j % kChunks),
                                          perChunk);
    };
    unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();

    std::printf("%-11s %-9s %-10s %-7s %8s %9s %9s %8s %8s %9s %9s %6s %5s %6s\n", "light", "material", "case",
                "metric", "regular", "median", "p90", "degen", "d-median", "d-p90", "worst", "inf%", "viol",
                "evals");
    for (int ci = 0; ci < cases; ++ci) {
        std::vector<Metric> metrics(names.size());
        long worldAboveLocal = 0, evaluations = 0;
        for (int k = 0; k < kChunks; ++k) {
            const ChunkResult& cr = results[size_t(ci * kChunks + k)];
            for (size_t mi = 0; mi < metrics.size(); ++mi) metrics[mi].merge(cr.metrics[mi]);
            worldAboveLocal += cr.worldAboveLocal;
            evaluations += cr.evaluations;
        }
        // The world-box bound works on a subset of the local box's directions (the exact parallelepiped inside
        // its bounding box), so it is never looser up to rounding, which can matter where a bound is steep.
        EXPECT_LE(worldAboveLocal, perCase / 1000) << family.cases[size_t(ci)];
        for (size_t mi = 0; mi < metrics.size(); ++mi) {
            Metric& m = metrics[mi];
            std::string key = std::string(tname) + "/" + family.name + "/" + family.cases[size_t(ci)] + "/" + names[mi];
            std::printf("%-11s %-9s %-10s %-7s %8zu %9.4g %9.4g %8zu %8.4g %9.4g %9.4g %6.2f %5ld %6.0f\n", tname,
                        family.name, family.cases[size_t(ci)].c_str(), names[mi], m.regular.r.size(),
                        m.regular.quantile(0.5), m.regular.quantile(0.9), m.degenerate.r.size(),
                        m.degenerate.quantile(0.5), m.degenerate.quantile(0.9), m.worst,
                        100.0 * double(m.infinite) / double(std::max(1L, m.evaluated)), m.violations,
                        double(evaluations) / double(perCase));
            EXPECT_EQ(m.violations, 0) << key;
            for (const std::string& msg : m.messages) ADD_FAILURE() << key << ": " << msg;
            // Enough configurations with a nonzero, finite truth for the quantiles to mean something: 2.5% of the
            // regular ones and of the degenerate ones (nearly index-matched transmission reaches only a narrow cone
            // around -wo: 3.8% of its regular configurations).
            checkTightness(key, m.regular, perCase / 50);
            checkTightness(key + "/degenerate", m.degenerate, perCase / 200);
        }
    }
}

}  // namespace bt
}  // namespace lc
