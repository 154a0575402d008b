// Wall-clock seconds for the timings integrators report in --stats.
#pragma once

#include <chrono>

namespace lc {

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace lc
