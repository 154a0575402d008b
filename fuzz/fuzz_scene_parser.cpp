// libFuzzer target: tokenizer, parser and ParameterDictionary on arbitrary scene text (see fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/parse_harness.h"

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
    report(lc::exerciseParser(std::string(reinterpret_cast<const char*>(data), size)));
    return 0;
}
