// libFuzzer target: the PLY reader (host/shapes/ply_reader.h) on arbitrary bytes, read from memory (see
// fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/ply_harness.h"

namespace {
bool verbose = false;  // LC_FUZZ_VERBOSE=1: print how each input ended
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    verbose = std::getenv("LC_FUZZ_VERBOSE") != nullptr;
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // A SceneError is the expected end of bad input; anything else escapes and is reported as a crash.
    lc::HarnessResult r = lc::exercisePlyReader(std::string(reinterpret_cast<const char*>(data), size));
    if (verbose)
        std::fprintf(stderr, "harness: %s%s\n", r.sceneError ? "SceneError: " : "fine, triangles: ",
                     r.sceneError ? r.message.c_str() : std::to_string(r.triangles).c_str());
    return 0;
}
