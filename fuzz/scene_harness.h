// The scene-loader fuzz harness: the whole scene builder (graphics state, material/texture/shape/light/camera
// factories, Embree commit) on one input, without rendering. Shared with tests/parser/test_fuzz_regressions.cpp.
#pragma once

#include <cstddef>
#include <string>

#include "fuzz/parse_harness.h"

namespace lc {

// Inputs larger than this are skipped: the loader's cost grows with the geometry an input describes.
constexpr size_t kMaxSceneFuzzInput = 8192;

// Loads `text` with loadSceneFromString, film resolution forced to 8x8 and 1 sample per pixel. Skips inputs
// larger than kMaxSceneFuzzInput and inputs with a "filename" parameter on any directive but Film: image
// textures, PLY meshes and environment maps are opened by OpenImageIO and the PLY reader, which the parser's
// file hook does not see. Include/Import and .spd reads fail through installFuzzFileGuard(). Also skips inputs
// that would subdivide to between 2^18 and 2^24 faces (valid but slow; see scene_harness.cpp).
// Any exception other than SceneError escapes and is a finding.
HarnessResult exerciseSceneLoader(const std::string& text);

}  // namespace lc
