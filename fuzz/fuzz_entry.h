// What both libFuzzer targets share: their initialization (the file guard, LC_FUZZ_VERBOSE) and the report of
// how an input ended. Defines LLVMFuzzerInitialize, so include it from exactly one source file per target.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "fuzz/parse_harness.h"

namespace lc::fuzz {
inline bool verbose = false;  // LC_FUZZ_VERBOSE=1: print how each input ended (for replaying single files)

inline void report(const HarnessResult& r) {
    if (!verbose) return;
    if (r.skipped)
        std::fprintf(stderr, "harness: skipped\n");
    else if (r.sceneError)
        std::fprintf(stderr, "harness: SceneError: %s\n", r.message.c_str());
    else
        std::fprintf(stderr, "harness: fine (%d directives)\n", r.directives);
}
}  // namespace lc::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    lc::installFuzzFileGuard();
    lc::fuzz::verbose = std::getenv("LC_FUZZ_VERBOSE") != nullptr;
    return 0;
}
