// The Minkowski-sum geometry of multidimensional lightcuts' pair bounds (integrator/mdlc.h) against CGAL as the
// exact oracle: the fast box path (vectorsBetween, then minSquaredLength) is the exact distance from the origin
// to CGAL's Minkowski sum (Nef polyhedra) of the two boxes; and the sums of the clusters' convex hulls (exact
// polytope distance) and of their 14-DOPs (exact quadratic program over the summed slabs) are measured against
// it: how much larger d^2_min would be with the tighter sets (G = 1/d^2 shrinks by that factor). docs/mdlc.md.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Cartesian.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/minkowski_sum_3.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "base/rng.h"
#include "bounds/geometric_bounds.h"

using namespace lc;

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using Polyhedron = CGAL::Polyhedron_3<EK>;
using Nef = CGAL::Nef_polyhedron_3<EK>;
using DK = CGAL::Cartesian<double>;
using DistanceTraits = CGAL::Polytope_distance_d_traits_3<DK, CGAL::Gmpzf, double>;
using PolytopeDistance = CGAL::Polytope_distance_d<DistanceTraits>;

// Exact squared distance between the convex hulls of two point sets (CGAL's polytope distance, Gmpzf).
double hullDistance2(const std::vector<DK::Point_3>& a, const std::vector<DK::Point_3>& b) {
    PolytopeDistance pd(a.begin(), a.end(), b.begin(), b.end());
    return CGAL::to_double(pd.squared_distance_numerator()) / CGAL::to_double(pd.squared_distance_denominator());
}

// A box (sign -1: its reflection through the origin) as a Nef polyhedron, from the convex hull of its corners
// (full-dimensional boxes only: CGAL's hull of a flat box is no closed polyhedron).
Nef boxNef(const Bounds3& b, double sign) {
    std::vector<EK::Point_3> corners;
    for (int k = 0; k < 8; ++k) {
        Point3 c = b.corner(k);
        corners.emplace_back(sign * c.x, sign * c.y, sign * c.z);
    }
    Polyhedron p;
    CGAL::convex_hull_3(corners.begin(), corners.end(), p);
    return Nef(p);
}

// The exact squared distance from the origin to the Minkowski sum gather + (-light) of two boxes, from CGAL's
// Nef polyhedra: the vertices of the sum, then the polytope distance to the origin.
double nefMinkowskiDistance2(const Bounds3& gather, const Bounds3& light) {
    Nef g = boxNef(gather, 1), l = boxNef(light, -1);
    Nef sum = CGAL::minkowski_sum_3(g, l);
    std::vector<DK::Point_3> vertices, origin = {DK::Point_3(0, 0, 0)};
    for (auto v = sum.vertices_begin(); v != sum.vertices_end(); ++v) {
        const EK::Point_3& p = v->point();
        vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    return hullDistance2(origin, vertices);
}

// The 7 slab directions of a 14-DOP: the axes and the 4 cube diagonals.
const double kDop[7][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}};

// Exact squared distance from the origin to the Minkowski sum of two 14-DOPs (gather - light): the summed slabs
// [min_k(a) - max_k(b), max_k(a) - min_k(b)], then min |x|^2 over their intersection (CGAL's QP solver).
double dopDistance2(const std::vector<DK::Point_3>& a, const std::vector<DK::Point_3>& b) {
    using Program = CGAL::Quadratic_program<double>;
    Program qp(CGAL::SMALLER, false, 0, false, 0);
    for (int j = 0; j < 3; ++j) qp.set_d(j, j, 2);  // objective x^T D x with 2D = 2 I
    int row = 0;
    for (const auto& n : kDop) {
        auto extent = [&](const std::vector<DK::Point_3>& pts, double* lo, double* hi) {
            *lo = INFINITY, *hi = -INFINITY;
            for (const DK::Point_3& p : pts) {
                double d = n[0] * p.x() + n[1] * p.y() + n[2] * p.z();
                *lo = std::min(*lo, d), *hi = std::max(*hi, d);
            }
        };
        double aLo, aHi, bLo, bHi;
        extent(a, &aLo, &aHi);
        extent(b, &bLo, &bHi);
        // n.x <= aHi - bLo and -n.x <= bHi - aLo.
        for (int s : {1, -1}) {
            for (int j = 0; j < 3; ++j) qp.set_a(j, row, s * n[j]);
            qp.set_b(row, s > 0 ? aHi - bLo : bHi - aLo);
            ++row;
        }
    }
    CGAL::Quadratic_program_solution<CGAL::Gmpzf> sol = CGAL::solve_quadratic_program(qp, CGAL::Gmpzf());
    EXPECT_TRUE(sol.is_optimal());
    return CGAL::to_double(sol.objective_value());
}

Bounds3 boundsOf(const std::vector<DK::Point_3>& pts) {
    Bounds3 b;
    for (const DK::Point_3& p : pts) b.expand(Point3(float(p.x()), float(p.y()), float(p.z())));
    return b;
}

double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[size_t(q * double(v.size() - 1))];
}

}  // namespace

// The box path is the exact Minkowski sum of the boxes: CGAL's Nef sum, by exact distance from the origin,
// agrees with minSquaredLength(vectorsBetween) to float rounding, for boxes apart, overlapping, nearly flat and
// nearly points (1e-4 thick: CGAL's hull of a flat box is no closed polyhedron; flat boxes are exact in the box
// path by construction).
TEST(MinkowskiCgal, BoxPathIsTheExactSumOfTheBoxes) {
    RNG rng(17);
    int checked = 0;
    for (int n = 0; n < 24; ++n) {
        auto box = [&](float spread, Vec3 at) {
            Vec3 h(rng.uniform() * spread, rng.uniform() * spread, n % 6 == 1 ? 1e-4f : rng.uniform() * spread);
            h = h + Vec3(1e-4f);
            if (n % 6 == 2) h = Vec3(1e-4f);
            return Bounds3(Point3(at - h), Point3(at + h));
        };
        Vec3 centre(4 * rng.uniform() - 2, 4 * rng.uniform() - 2, 4 * rng.uniform() - 2);
        Bounds3 gather = box(0.5f, centre);
        Bounds3 light = box(1.f, n % 6 == 3 ? centre + Vec3(0.3f, 0, 0) : Vec3(4 * rng.uniform() - 2, 3.f, 1.f));
        double exact = nefMinkowskiDistance2(gather, light);
        double fast = minSquaredLength(vectorsBetween(gather, light));
        EXPECT_LE(fast, exact * (1 + 1e-6) + 1e-12) << "config " << n;  // conservative
        EXPECT_GE(fast, exact * (1 - 1e-5) - 1e-9) << "config " << n;   // and exact
        ++checked;
    }
    EXPECT_EQ(checked, 24);
}

// Clusters as the product cut meets them: gather clusters of 4-64 points within a pixel-sized patch of a surface
// (normals along +z, a small relief), light clusters of 2-64 VPLs in a box of their own, at distances from
// touching to 20 cluster sizes. The box path never exceeds the hull's or the 14-DOP's exact d^2 (hull <= DOP <=
// box as sets), and the factor by which they would raise d^2 (lower G) is measured (printed; docs/mdlc.md).
TEST(MinkowskiCgal, HullsAndDopsAgainstBoxes) {
    RNG rng(29);
    std::vector<double> hullGain, dopGain;
    int nearPairs = 0;
    for (int n = 0; n < 400; ++n) {
        int gatherPoints = 4 << (n % 5), lights = 2 << (n % 6);
        float patch = 0.02f + 0.2f * rng.uniform(), lightSize = 0.05f + rng.uniform();
        std::vector<DK::Point_3> g, l;
        for (int i = 0; i < gatherPoints; ++i)
            g.emplace_back(patch * rng.uniform(), patch * rng.uniform(), 0.05 * patch * rng.uniform());
        float distance = (0.05f + 20 * rng.uniform() * rng.uniform()) * std::max(patch, lightSize);
        Vec3 dir = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, 0.2f + rng.uniform()));
        Vec3 at = dir * distance;
        for (int i = 0; i < lights; ++i) {
            // Lights on a tilted square (area-light samples, indirect VPLs on a wall).
            float u = rng.uniform() * lightSize, v = rng.uniform() * lightSize;
            l.emplace_back(at.x + u, at.y + 0.3 * v, at.z + v);
        }
        double box = minSquaredLength(vectorsBetween(boundsOf(g), boundsOf(l)));
        double hull = hullDistance2(g, l), dop = dopDistance2(g, l);
        EXPECT_LE(box, hull * (1 + 1e-5) + 1e-12) << n;
        EXPECT_LE(box, dop * (1 + 1e-5) + 1e-12) << n;
        EXPECT_LE(dop, hull * (1 + 1e-5) + 1e-12) << n;
        if (box <= 0) {
            ++nearPairs;  // the boxes meet: G is clamped (minDist2) either way unless the hulls part
            continue;
        }
        hullGain.push_back(hull / box);
        dopGain.push_back(dop / box);
    }
    printf("CGAL d2 gain over boxes (%zu pairs apart, %d meeting): hull median %.3f p90 %.3f max %.3f; "
           "14-DOP median %.3f p90 %.3f max %.3f\n",
           hullGain.size(), nearPairs, quantile(hullGain, 0.5), quantile(hullGain, 0.9), quantile(hullGain, 1),
           quantile(dopGain, 0.5), quantile(dopGain, 0.9), quantile(dopGain, 1));
    EXPECT_GT(hullGain.size(), 300u);
}
