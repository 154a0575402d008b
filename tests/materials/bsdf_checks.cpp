#include "tests/materials/bsdf_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "base/rng.h"
#include "base/sampling.h"

namespace lc::test {

namespace {

// 5-point Gauss-Legendre rule on [-1, 1].
constexpr int kGL = 5;
const double kGLx[kGL] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                          0.9061798459386640};
const double kGLw[kGL] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                          0.2369268850561891};

double pdfAt(const BxDF& bxdf, const Vec3& wo, TransportMode mode, double cosT, double phi) {
    double sinT = std::sqrt(std::max(0.0, 1 - cosT * cosT));
    Vec3 wi(float(sinT * std::cos(phi)), float(sinT * std::sin(phi)), float(cosT));
    return bxdf.pdf(wo, wi, mode, BxDFReflTransFlags::All);
}

// Tensor Gauss-Legendre over [c0,c1] x [p0,p1] (measure dcos dphi = solid angle).
double quad(const BxDF& bxdf, const Vec3& wo, TransportMode mode, double c0, double c1, double p0, double p1) {
    double sum = 0;
    for (int i = 0; i < kGL; ++i) {
        double c = 0.5 * (c0 + c1) + 0.5 * (c1 - c0) * kGLx[i];
        for (int j = 0; j < kGL; ++j) {
            double p = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * kGLx[j];
            sum += kGLw[i] * kGLw[j] * pdfAt(bxdf, wo, mode, c, p);
        }
    }
    return sum * 0.25 * (c1 - c0) * (p1 - p0);
}

double adaptive(const BxDF& bxdf, const Vec3& wo, TransportMode mode, double c0, double c1, double p0, double p1,
                double whole, int depth) {
    double cm = 0.5 * (c0 + c1), pm = 0.5 * (p0 + p1);
    double q[4] = {quad(bxdf, wo, mode, c0, cm, p0, pm), quad(bxdf, wo, mode, cm, c1, p0, pm),
                   quad(bxdf, wo, mode, c0, cm, pm, p1), quad(bxdf, wo, mode, cm, c1, pm, p1)};
    double refined = q[0] + q[1] + q[2] + q[3];
    // Counts of N ~ 1e5 samples have relative noise >= 1/sqrt(N) ~ 3e-3 per cell: 1e-4 is ample.
    if (depth >= 7 || std::abs(refined - whole) <= std::max(1e-9, 1e-4 * std::abs(refined))) return refined;
    return adaptive(bxdf, wo, mode, c0, cm, p0, pm, q[0], depth + 1) +
           adaptive(bxdf, wo, mode, cm, c1, p0, pm, q[1], depth + 1) +
           adaptive(bxdf, wo, mode, c0, cm, pm, p1, q[2], depth + 1) +
           adaptive(bxdf, wo, mode, cm, c1, pm, p1, q[3], depth + 1);
}

double lowerGammaSeries(double a, double x) {  // P(a, x) by its power series, for x < a + 1
    double term = 1 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
        term *= x / (a + n);
        sum += term;
        if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double upperGammaFraction(double a, double x) {  // Q(a, x) by its continued fraction (modified Lentz), x >= a + 1
    const double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double upperIncompleteGammaQ(double a, double x) {
    if (x <= 0) return 1;
    return x < a + 1 ? 1 - lowerGammaSeries(a, x) : upperGammaFraction(a, x);
}

Chi2Result chi2Test(const BxDF& bxdf, const Vec3& wo, TransportMode mode, int nSamples, uint64_t seed,
                    double significance, int cosRes, int phiRes) {
    const double twoPi = 2 * M_PI;
    size_t nCells = size_t(cosRes) * phiRes;
    std::vector<double> observed(nCells + 1, 0), expected(nCells + 1, 0);

    RNG rng(seed);
    for (int i = 0; i < nSamples; ++i) {
        float uc = rng.uniform();
        Point2 u(rng.uniform(), rng.uniform());
        auto s = bxdf.sample(wo, uc, u, mode, BxDFReflTransFlags::All);
        if (!s || s->isSpecular() || s->pdf == 0 || s->f.isBlack()) {
            observed[nCells] += 1;
            continue;
        }
        double c = std::clamp(double(s->wi.z), -1.0, 1.0);
        double phi = std::atan2(double(s->wi.y), double(s->wi.x));
        if (phi < 0) phi += twoPi;
        int ci = std::min(cosRes - 1, int((c + 1) / 2 * cosRes));
        int pj = std::min(phiRes - 1, int(phi / twoPi * phiRes));
        observed[size_t(ci) * phiRes + pj] += 1;
    }

    double total = 0;
    for (int i = 0; i < cosRes; ++i) {
        double c0 = -1 + 2.0 * i / cosRes, c1 = -1 + 2.0 * (i + 1) / cosRes;
        for (int j = 0; j < phiRes; ++j) {
            double p0 = twoPi * j / phiRes, p1 = twoPi * (j + 1) / phiRes;
            double whole = quad(bxdf, wo, mode, c0, c1, p0, p1);
            double integral = adaptive(bxdf, wo, mode, c0, c1, p0, p1, whole, 0);
            expected[size_t(i) * phiRes + j] = integral * nSamples;
            total += integral;
        }
    }
    Chi2Result r;
    if (total > 1 + 1e-3) {
        r.message = "pdf integrates to " + std::to_string(total) + " > 1";
        return r;
    }
    expected[nCells] = std::max(0.0, 1 - total) * nSamples;

    // Pool the cells with small expected counts (smallest first) so the chi-square approximation holds.
    std::vector<size_t> order(nCells + 1);
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    double pooledObs = 0, pooledExp = 0, chi2 = 0;
    int cells = 0;
    for (size_t idx : order) {
        if (expected[idx] == 0) {
            if (observed[idx] > 0) {
                std::ostringstream m;
                m << "sample landed in cell " << idx << " whose expected count is 0";
                r.message = m.str();
                return r;
            }
            continue;
        }
        if (expected[idx] < 5) {
            pooledObs += observed[idx];
            pooledExp += expected[idx];
            if (pooledExp >= 5) {
                chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
                ++cells;
                pooledObs = pooledExp = 0;
            }
            continue;
        }
        chi2 += (observed[idx] - expected[idx]) * (observed[idx] - expected[idx]) / expected[idx];
        ++cells;
    }
    if (pooledExp > 0) {
        chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
        ++cells;
    }
    r.dof = cells - 1;
    r.statistic = chi2;
    r.pValue = r.dof > 0 ? upperIncompleteGammaQ(r.dof / 2.0, chi2 / 2) : 1.0;
    r.passed = r.pValue >= significance;
    std::ostringstream m;
    m << "chi2 = " << chi2 << ", dof = " << r.dof << ", p = " << r.pValue << ", pdf integral = " << total
      << ", other-cell observed " << observed[nCells] << " expected " << expected[nCells];
    r.message = m.str();
    return r;
}

AlbedoEstimate albedoBySampling(const BxDF& bxdf, const Vec3& wo, TransportMode mode, int n, uint64_t seed) {
    RNG rng(seed);
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
        float uc = rng.uniform();
        Point2 u(rng.uniform(), rng.uniform());
        auto s = bxdf.sample(wo, uc, u, mode, BxDFReflTransFlags::All);
        if (!s || s->pdf == 0) continue;
        for (int c = 0; c < 3; ++c) {
            double w = double(s->f[c]) * std::abs(s->wi.z) / s->pdf;
            sum[c] += w;
            sum2[c] += w * w;
        }
    }
    AlbedoEstimate e;
    for (int c = 0; c < 3; ++c) {
        double mean = sum[c] / n, var = std::max(0.0, sum2[c] / n - mean * mean);
        e.mean[c] = float(mean);
        e.stdError[c] = float(std::sqrt(var / n));
    }
    return e;
}

AlbedoEstimate albedoByUniformSampling(const BxDF& bxdf, const Vec3& wo, TransportMode mode, int n,
                                       uint64_t seed) {
    RNG rng(seed);
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
        // Stratified in cos theta for lower variance; each stratum has the same measure, so the mean is unbiased.
        Point2 u((i + rng.uniform()) / n, rng.uniform());
        Vec3 wi = sampleUniformSphere(u);
        RGB f = bxdf.f(wo, wi, mode);
        for (int c = 0; c < 3; ++c) {
            double w = double(f[c]) * std::abs(wi.z) / uniformSpherePdf();
            sum[c] += w;
            sum2[c] += w * w;
        }
    }
    AlbedoEstimate e;
    for (int c = 0; c < 3; ++c) {
        double mean = sum[c] / n, var = std::max(0.0, sum2[c] / n - mean * mean);
        e.mean[c] = float(mean);
        e.stdError[c] = float(std::sqrt(var / n));
    }
    return e;
}

Vec3 directionDeg(float thetaDeg, float phiDeg) {
    float t = radians(thetaDeg), p = radians(phiDeg);
    return Vec3(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
}

}  // namespace lc::test
