// Matrix row-column sampling (Hasan, Pellacini, Bala 2007): the image as a matrix of pixels (rows) x lights
// (columns), whose sum over columns is the image. A few rows, one pixel per band of the image, are shaded by
// every VPL: the reduced matrix. Its columns are clustered so as to minimise
// sum over clusters C of sum over i, j in C of w_i w_j |x_i - x_j|^2 (w_i = |rho_i|, x_i = rho_i / w_i), and each
// cluster renders one representative column, drawn in proportion to w and scaled by (sum over C of w) / w_rep,
// over every pixel: an unbiased estimate of the cluster's columns. Lights no sampled row sees (zero reduced
// columns) carry no weight and are left out. Parameters: docs/mrcs.md.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "base/rgb.h"
#include "integrator/settings.h"

namespace lc {

struct MrcsSettings {
    int rows = 300;
    int columns = 4800;
    int nearLights = 64;
    template <class Self, class Visitor>
    static void describe(Self& s, Visitor& v) {
        v.integer("rows", s.rows, "pixels shaded by every VPL (one per block of the image): the reduced matrix");
        v.integer("columns", s.columns, "clusters of lights, each rendered over the image by one representative");
        v.integer("nearlights", s.nearLights,
                  "VPLs computed exactly at each point, on average: those within the radius that holds this many "
                  "around the rows' points (0: none)");
    }
    std::optional<SettingError> validate() const;
};

// The reduced matrix: `rows` sampled pixels x `lights` columns, RGB, column-major (a column is one light's
// contribution to every sampled pixel).
struct ReducedMatrix {
    size_t rows = 0, lights = 0;
    std::vector<RGB> values;  // values[light * rows + row]
    const RGB* column(size_t light) const { return values.data() + light * rows; }
};

// One cluster of columns and the column that renders it: its estimate is `scale` times that light's column.
struct ColumnCluster {
    std::vector<uint32_t> lights;
    uint32_t representative = 0;
    float scale = 1;
};

// The norm |rho_i| of column i over its 3 x rows entries.
double columnNorm(const ReducedMatrix& m, size_t light);
// A cluster's cost, sum over i, j in C of w_i w_j |x_i - x_j|^2 / 2, as (sum of w)^2 - |sum of rho|^2 (the paper's
// identity), clamped at 0 where rounding takes it below.
double clusterCost(const ReducedMatrix& m, const std::vector<uint32_t>& lights);
// The same by its definition, over every pair (for tests).
double pairwiseClusterCost(const ReducedMatrix& m, const std::vector<uint32_t>& lights);

// Clusters the nonzero columns into at most `clusters` clusters (section 4 of the paper): about two thirds by
// sampling (centres drawn in proportion to each column's total cost against all others, every column to the
// centre that costs it least), the rest by splitting the costliest cluster at the best cut of its columns
// projected on a random direction. Then draws each cluster's representative in proportion to norm. Zero columns
// belong to no cluster. Deterministic for a seed.
std::vector<ColumnCluster> clusterColumns(const ReducedMatrix& m, int clusters, uint64_t seed);

}  // namespace lc
