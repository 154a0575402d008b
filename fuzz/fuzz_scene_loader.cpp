// libFuzzer target: the whole scene loader without rendering (see fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/scene_harness.h"

static bool verbose = false;  // LC_FUZZ_VERBOSE=1: print how each input ended (for replaying single files)

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    lc::installFuzzFileGuard();
    verbose = std::getenv("LC_FUZZ_VERBOSE") != nullptr;
    return 0;
}

static void report(const lc::HarnessResult& r) {
    if (!verbose) return;
    if (r.skipped)
        std::fprintf(stderr, "harness: skipped\n");
    else if (r.sceneError)
        std::fprintf(stderr, "harness: SceneError: %s\n", r.message.c_str());
    else
        std::fprintf(stderr, "harness: fine (%d directives)\n", r.directives);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // A SceneError is the expected end of bad input; anything else escapes and is reported as a crash.
    lc::HarnessResult r = lc::exerciseSceneLoader(std::string(reinterpret_cast<const char*>(data), size));
    report(r);
    return r.skipped ? -1 : 0;  // -1: libFuzzer does not add the input to the corpus
}
