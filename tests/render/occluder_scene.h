// The grid-occluder test scene, shared by the render tests and the cut checks: a floor, a back wall, a small area
// light at height 2 and a blocker between them, seen from above.
#pragma once

#include <string>

namespace lc::test {

// The scene with `blockerParams` as the blocker's trianglemesh parameters.
inline std::string occluderSceneText(const std::string& blockerParams) {
    return "Film \"rgb\" \"integer xresolution\" [32] \"integer yresolution\" [32]\n"
           "LookAt 0 3 3  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" [50]\nWorldBegin\n"
           "Material \"diffuse\" \"rgb reflectance\" [0.5 0.5 0.5]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2 2 0 -2 2 0 2 -2 0 2] \"integer indices\" [0 1 2 0 2 3]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-2 0 -2 2 0 -2 2 3 -2 -2 3 -2] \"integer indices\" [0 1 2 0 2 3]\n"
           "Shape \"trianglemesh\" " +
           blockerParams +
           "\nAttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [40 40 40]\n"
           "Shape \"trianglemesh\" \"point3 P\" [-0.2 2 -0.2 -0.2 2 0.2 0.2 2 0.2 0.2 2 -0.2] "
           "\"integer indices\" [0 1 2 0 2 3]\nAttributeEnd\n";
}

// An n x n grid of quads over [-0.7, 0.7]^2 at height 1: `welded` shares the grid's vertices between its
// triangles (mesh neighbours, so occluder patches); otherwise every triangle has its own three.
inline std::string gridBlockerParams(int n, bool welded) {
    std::string points, indices;
    auto corner = [&](int i, int j) {
        return std::to_string(-0.7 + 1.4 * i / n) + " 1 " + std::to_string(-0.7 + 1.4 * j / n) + " ";
    };
    int next = 0;
    if (welded)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) points += corner(i, j);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            if (welded) {
                for (int v : {a, b, c, a, c, d}) indices += std::to_string(v) + " ";
            } else {
                points += corner(i, j) + corner(i + 1, j) + corner(i + 1, j + 1) + corner(i, j) +
                          corner(i + 1, j + 1) + corner(i, j + 1);
                for (int k = 0; k < 6; ++k) indices += std::to_string(next++) + " ";
            }
        }
    return "\"point3 P\" [" + points + "] \"integer indices\" [" + indices + "]";
}

}  // namespace lc::test
