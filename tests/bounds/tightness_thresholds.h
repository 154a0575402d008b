// Tightness thresholds with a reason. A reference run (scripts/tightness_reference.sh: other seeds, 3x the
// configurations) records, per key, the quantiles of bound / true maximum at the levels kLevels. A test run of n
// ratios passes when its median and 90th percentile stay at or below the reference's quantile at the level
//     p' = p + z sqrt(p (1 - p) (1 / n + 1 / nRef)),  z = 5,
// the sampling spread of both runs' empirical quantiles (the empirical p-quantile of n draws exceeds the true
// p + z sigma quantile with probability about Phi(-z) = 3e-7). The same rule holds for every count, so the
// thresholds apply under the sanitizer's smaller counts too, only less sharply. A bound that gets looser moves
// every quantile up and fails; 1e-4 relative covers the compilers' different float rounding of the ratios.
#pragma once

#include <cmath>
#include <string>

namespace lc {
namespace bt {

// The median's group (0.5-0.7), then the 90th percentile's (0.9-0.99).
constexpr int kLevelCount = 23;
constexpr int kP90Index = 12;
constexpr double kLevels[kLevelCount] = {0.5,  0.505, 0.51,  0.515, 0.52, 0.53, 0.54, 0.55, 0.57, 0.6,  0.65, 0.7,
                                         0.9,  0.903, 0.906, 0.91,  0.915, 0.92, 0.93, 0.94, 0.95, 0.97, 0.99};
constexpr double kThresholdSigmas = 5;
constexpr double kThresholdRounding = 1e-4;

struct Threshold {
    const char* key;
    long n;  // ratios of the reference run
    double q[kLevelCount];
};

inline const Threshold* findThreshold(const std::string& key) {
    static const Threshold table[] = {
#include "tests/bounds/tightness_thresholds.inc"
    };
    for (const Threshold& t : table)
        if (key == t.key) return &t;
    return nullptr;
}

// The largest quantile at level p a run of n ratios may show, or NaN when n is too small for the table's levels
// (p' beyond the last level of p's group: 0.7 for the median, 0.99 for the 90th percentile).
inline double thresholdFor(const Threshold& t, double p, long n) {
    double shifted = p + kThresholdSigmas * std::sqrt(p * (1 - p) * (1.0 / double(n) + 1.0 / double(t.n)));
    double groupEnd = p < 0.75 ? 0.7 : 0.99;
    for (int i = 0; i < kLevelCount; ++i)
        if (kLevels[i] >= p && kLevels[i] <= groupEnd && kLevels[i] >= shifted - 1e-12)
            return t.q[i] * (1 + kThresholdRounding);
    return std::nan("");
}

}  // namespace bt
}  // namespace lc
