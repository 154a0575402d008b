// The true maximum of a function over a whole cluster, by search: the "truth" the bound tests hold every bound
// against. A sample of the cluster's lights (the harness's old truth) rarely lands on a narrow glossy peak, so a
// bound blind near the peak passed; here a multi-start Hooke-Jeeves pattern search (projected onto the set) runs
// from the best of many seeds: the lights, the box's centre and corners, and where the lobes peak (the mirror
// and refraction directions, the normal, the point nearest the shading point). The search only ever raises
// the truth above its seeds, so it never makes a violation disappear. TrueMaximum.* checks it against dense
// zooming grids and against analytic peaks.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "base/vecmath.h"
#include "tests/bounds/bound_test_util.h"

namespace lc {
namespace bt {

struct SearchBudget {
    int starts = 3;           // local searches, from the best distinct seeds
    double firstStep = 0.1;   // in the set's unit coordinates
    double lastStep = 1e-7;   // stop when the step falls below this
    double shrink = 0.25;     // the step's factor after an exploration that found nothing better
    int maxEvaluations = 600;  // per local search
};

// The i-th point of the Halton sequence in base `base`, in (0, 1).
inline double halton(int i, int base) {
    double f = 1, r = 0;
    for (; i > 0; i /= base) {
        f /= base;
        r += f * (i % base);
    }
    return r;
}

// Hooke-Jeeves in K dimensions, maximizing g(t) over the points `project` keeps (project maps any t into the
// set). Besides the K axes, the exploration tries the direction radial(t, &dir) gives, if any: for terms of the
// direction from the shading point (M), moving radially keeps to a narrow lobe's ridge, which axis moves can
// only cross. Returns the best value; *t holds its point.
template <int K, class G, class P, class R>
double hookeJeeves(const G& g, const P& project, const R& radial, std::array<double, K>* t, double value,
                   const SearchBudget& b, int* evaluations) {
    using T = std::array<double, K>;
    T base = *t;
    double best = value;
    int evals = 0;
    auto explore = [&](T from, double fromValue, double step, double* outValue) {
        T dir;
        bool hasRadial = radial(from, &dir);
        for (int k = 0; k < K + (hasRadial ? 1 : 0); ++k) {
            for (double s : {step, -step}) {
                T q = from;
                if (k < K) {
                    q[size_t(k)] += s;
                } else {
                    for (int j = 0; j < K; ++j) q[size_t(j)] += s * dir[size_t(j)];
                }
                project(&q);
                double v = g(q);
                ++evals;
                if (v > fromValue) {
                    from = q;
                    fromValue = v;
                    break;
                }
            }
        }
        *outValue = fromValue;
        return from;
    };
    for (double step = b.firstStep; step >= b.lastStep && evals < b.maxEvaluations;) {
        double ev;
        T e = explore(base, best, step, &ev);
        if (!(ev > best)) {
            step *= b.shrink;
            continue;
        }
        // Pattern moves: keep going the way the exploration went while it pays.
        while (evals < b.maxEvaluations) {
            T pattern;
            for (int k = 0; k < K; ++k) pattern[size_t(k)] = 2 * e[size_t(k)] - base[size_t(k)];
            project(&pattern);
            base = e;
            best = ev;
            double pv = g(pattern);
            ++evals;
            double pe;
            T pe2 = explore(pattern, pv, step, &pe);
            if (!(pe > best)) break;
            e = pe2;
            ev = pe;
        }
    }
    *t = base;
    *evaluations += evals;
    return best;
}

// Multi-start search from the `starts` best distinct seeds (unit coordinates), each already evaluated.
template <int K, class G, class P, class R>
double searchFromSeeds(const G& g, const P& project, const R& radial,
                       std::vector<std::pair<double, std::array<double, K>>> seeds, const SearchBudget& b,
                       int* evaluations, std::array<double, K>* argmax) {
    std::sort(seeds.begin(), seeds.end(), [](const auto& a, const auto& c) { return a.first > c.first; });
    double best = seeds.empty() ? 0 : seeds[0].first;
    if (!seeds.empty()) *argmax = seeds[0].second;
    std::vector<std::array<double, K>> started;
    for (const auto& [v, t0] : seeds) {
        if (int(started.size()) >= b.starts) break;
        bool near = false;
        for (const auto& s : started) {
            double d2 = 0;
            for (int k = 0; k < K; ++k) d2 += (s[size_t(k)] - t0[size_t(k)]) * (s[size_t(k)] - t0[size_t(k)]);
            near = near || d2 < 1e-6;
        }
        if (near) continue;
        started.push_back(t0);
        std::array<double, K> t = t0;
        double found = hookeJeeves<K>(g, project, radial, &t, v, b, evaluations);
        // A restart with a fresh step gets off the diagonal ridges where coordinate moves stalled.
        SearchBudget again = b;
        again.firstStep = b.firstStep * 0.1;
        found = hookeJeeves<K>(g, project, radial, &t, found, again, evaluations);
        if (found > best) {
            best = found;
            *argmax = t;
        }
    }
    return best;
}

// Maximum of f(y) over the points y of a box (f takes a double point), and where it is (*at, if given).
// Zero-extent axes stay fixed. `centre` (the shading point) gives the radial moves; 24 Halton points of the box
// are seeds besides `seeds`.
template <class F>
double maximizeOverBox(const F& f, const Bounds3& box, D3 centre, const std::vector<D3>& seeds,
                       const SearchBudget& b, int* evaluations, D3* at = nullptr) {
    D3 lo(box.pMin), hi(box.pMax);
    std::array<double, 3> ext = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
    auto point = [&](const std::array<double, 3>& t) {
        return D3(lo.x + t[0] * ext[0], lo.y + t[1] * ext[1], lo.z + t[2] * ext[2]);
    };
    auto g = [&](const std::array<double, 3>& t) { return f(point(t)); };
    auto project = [&](std::array<double, 3>* t) {
        for (int k = 0; k < 3; ++k) (*t)[size_t(k)] = ext[size_t(k)] > 0 ? std::clamp((*t)[size_t(k)], 0.0, 1.0) : 0;
    };
    auto radial = [&](const std::array<double, 3>& t, std::array<double, 3>* dir) {
        D3 v = point(t) - centre;
        double d[3] = {v.x, v.y, v.z}, l2 = 0;
        for (int k = 0; k < 3; ++k) {
            (*dir)[size_t(k)] = ext[size_t(k)] > 0 ? d[k] / ext[size_t(k)] : 0;
            l2 += (*dir)[size_t(k)] * (*dir)[size_t(k)];
        }
        if (!(l2 > 0) || !std::isfinite(l2)) return false;
        for (double& x : *dir) x /= std::sqrt(l2);
        return true;
    };
    std::vector<std::pair<double, std::array<double, 3>>> evaluated;
    auto add = [&](std::array<double, 3> t) {
        project(&t);
        evaluated.push_back({g(t), t});
        ++*evaluations;
    };
    for (int i = 1; i <= 24; ++i) add({halton(i, 2), halton(i, 3), halton(i, 5)});
    for (const D3& y : seeds) {
        std::array<double, 3> t = {ext[0] > 0 ? (y.x - lo.x) / ext[0] : 0, ext[1] > 0 ? (y.y - lo.y) / ext[1] : 0,
                                   ext[2] > 0 ? (y.z - lo.z) / ext[2] : 0};
        add(t);
    }
    // Every seed on a zero plateau (a lobe that reaches only a corner of the box): grids of 5, then of about 729
    // points over the box's non-flat axes (27^2 on a flat box).
    int active = int(ext[0] > 0) + int(ext[1] > 0) + int(ext[2] > 0);
    for (int n : {5, int(std::pow(729.0, 1.0 / std::max(1, active)))}) {
        if (std::any_of(evaluated.begin(), evaluated.end(), [](const auto& e) { return e.first > 0; })) break;
        int nx = ext[0] > 0 ? n : 1, ny = ext[1] > 0 ? n : 1, nz = ext[2] > 0 ? n : 1;
        auto at = [](int i, int m) { return m > 1 ? i / (m - 1.0) : 0.0; };
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j)
                for (int k = 0; k < nz; ++k) add({at(i, nx), at(j, ny), at(k, nz)});
    }
    std::array<double, 3> best = {0, 0, 0};
    double value = searchFromSeeds<3>(g, project, radial, std::move(evaluated), b, evaluations, &best);
    if (at) *at = point(best);
    return value;
}

// Maximum of f(w) over the unit directions w with dot(w, axis) >= cosHalf: searched in the azimuthal
// equidistant chart around the axis (a disc of radius = the half-angle, the whole sphere for pi).
template <class F>
double maximizeOverCone(const F& f, D3 axis, double cosHalf, const std::vector<D3>& seeds, const SearchBudget& b,
                        int* evaluations, D3* at = nullptr) {
    axis = normd(axis);
    D3 t1, t2;
    basisD(axis, &t1, &t2);
    double half = std::acos(std::clamp(cosHalf, -1.0, 1.0));
    double scale = half;  // chart coordinates are in units of the half-angle (a zero-width cone is its axis)
    auto direction = [&](const std::array<double, 2>& q) {
        double x = q[0] * scale, y = q[1] * scale, r = std::sqrt(x * x + y * y);
        if (r == 0) return axis;
        D3 w = std::cos(r) * axis + (std::sin(r) / r) * (x * t1 + y * t2);
        return normd(w);
    };
    // Points past the rim go back onto it; tiny cones keep their (rounded) directions inside by construction.
    auto project = [&](std::array<double, 2>* q) {
        double r = std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1]);
        if (r > 1) {
            (*q)[0] /= r;
            (*q)[1] /= r;
        }
    };
    auto g = [&](const std::array<double, 2>& q) {
        D3 w = direction(q);
        return dotd(w, axis) >= cosHalf ? f(w) : 0.0;  // the rim can round outside the cone
    };
    std::vector<std::pair<double, std::array<double, 2>>> evaluated;
    for (const D3& s : seeds) {
        D3 w = normd(s);
        double c = std::clamp(dotd(w, axis), -1.0, 1.0), r = std::acos(c);
        double px = dotd(w, t1), py = dotd(w, t2), pl = std::sqrt(px * px + py * py);
        std::array<double, 2> q = {0, 0};
        if (pl > 0 && scale > 0) q = {r / scale * px / pl, r / scale * py / pl};
        project(&q);
        evaluated.push_back({g(q), q});
        ++*evaluations;
        // The direction as it is, too (a sampled light's own direction, exactly inside the cone).
        if (c >= cosHalf) evaluated.back().first = std::max(evaluated.back().first, f(w));
    }
    // Every seed on a zero plateau: 8 rings of 16 directions over the chart's disc.
    if (std::none_of(evaluated.begin(), evaluated.end(), [](const auto& e) { return e.first > 0; })) {
        for (int ring = 1; ring <= 8; ++ring)
            for (int k = 0; k < 16; ++k) {
                double a = 2 * kPiD * (k + 0.5 * (ring % 2)) / 16;
                std::array<double, 2> q = {ring / 8.0 * std::cos(a), ring / 8.0 * std::sin(a)};
                evaluated.push_back({g(q), q});
                ++*evaluations;
            }
    }
    std::array<double, 2> best = {0, 0};
    auto noRadial = [](const std::array<double, 2>&, std::array<double, 2>*) { return false; };
    double value = searchFromSeeds<2>(g, project, noRadial, std::move(evaluated), b, evaluations, &best);
    if (at) *at = direction(best);
    return value;
}

// Where the lobes of `ref` peak for wo (shading frame): the normal (both sides), the mirror direction, and for
// transmission lobes the refracted direction and -wo.
inline std::vector<D3> lobePeaks(const RefLobes& ref, D3 wo) {
    std::vector<D3> d = {D3(0, 0, 1), D3(0, 0, -1), D3(-wo.x, -wo.y, wo.z), -1.0 * wo};
    for (const RefLobes::Mf& l : ref.mf) {
        if (!l.transmission) continue;
        // wi = -wo / eta' + (cos_o / eta' - cos_t) n on the far side (eta' = IOR(wi side) / IOR(wo side)).
        double co = std::abs(wo.z), s2 = (1 - co * co) / (l.eta * l.eta);
        if (s2 >= 1) continue;
        double ct = std::sqrt(1 - s2), sign = wo.z >= 0 ? 1 : -1;
        D3 wi = (-1 / l.eta) * wo + ((co / l.eta - ct) * sign) * D3(0, 0, 1);
        d.push_back(normd(wi));
    }
    return d;
}

}  // namespace bt
}  // namespace lc
