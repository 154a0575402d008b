// libFuzzer target: tokenizer, parser and ParameterDictionary on arbitrary scene text (see fuzz/README.md).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // A SceneError is the expected end of bad input; anything else escapes and is reported as a crash.
    lc::fuzz::report(lc::exerciseParser(std::string(reinterpret_cast<const char*>(data), size)));
    return 0;
}
