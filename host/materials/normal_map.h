// Normal mapping (pbrt-v4 book section 10.5.3, material parameter "string normalmap"): an RGB image read
// without any decoding curve whose texel c holds the tangent-space normal 2 c - 1, with z along the shading
// normal and x along dpdu. Looked up bilinearly at (u, 1 - v) with texel centres at half-integers and wrapping
// (repeat), as pbrt-v4 does.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/rgb.h"
#include "base/vecmath.h"
#include "host/parser/params.h"

namespace lc {

class NormalMap {
  public:
    // Reads the image at `path` (shared between the materials that name it). A missing or unreadable file, or
    // one without three channels, is a SceneError at loc naming the file.
    static std::shared_ptr<const NormalMap> load(const std::string& path, const FileLoc& loc);
    NormalMap(int width, int height, std::vector<RGB> texels);

    // The mapped shading normal at uv for a hit with shading normal ns (unit) and tangent dpdu: the map's
    // direction in the frame (dpdu made orthogonal to ns, ns x dpdu, ns). Returns ns when the texel is zero or
    // dpdu is parallel to ns.
    Normal3 perturb(const Normal3& ns, const Vec3& dpdu, Point2 uv) const;

  private:
    RGB texel(int x, int y) const;
    int width_, height_;
    std::vector<RGB> texels_;  // row 0 at the top of the image
};

}  // namespace lc
