// libFuzzer target: the whole scene loader without rendering (see fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_entry.h"
#include "fuzz/scene_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // A SceneError is the expected end of bad input; anything else escapes and is reported as a crash.
    lc::HarnessResult r = lc::exerciseSceneLoader(std::string(reinterpret_cast<const char*>(data), size));
    lc::fuzz::report(r);
    return r.skipped ? -1 : 0;  // -1: libFuzzer does not add the input to the corpus
}
