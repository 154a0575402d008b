// The path tracer's fast path for scenes that need nothing more than it handles: static triangle meshes with
// "diffuse" materials of constant reflectance, no alpha masks, normal maps, object instances, motion blur or media
// (the Cornell box, and most lighting benchmarks). It is PathTracer::liWith's estimator, sample for sample: the
// same sampler dimensions in the same order and the same formulas (pbrt-v4's), or algebraically equal ones
// with fewer divisions, so its images agree with the general path's to float rounding. What it leaves out is
// the generality: a hit computes its position only and
// takes the normals and shading frame of a flat-shaded triangle from a table built once (smooth triangles
// compute theirs), a material is a reflectance looked up by geometry ID (no texture, resolve or BSDF object), and
// triangle area lights are sampled from a table without virtual calls (docs/design.md has the measurements).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/rgb.h"
#include "base/vecmath.h"

namespace lc {

class DiffuseAreaLight;
class Light;
class Scene;
class TriangleMesh;

struct DiffuseSceneTables {
    // What a hit on a flat-shaded triangle needs: the oriented geometric normal and the shading frame, as
    // TriangleMesh::computeInteraction and Frame::fromNormalTangent give them.
    struct FlatTriangle {
        Normal3 ng;
        Frame frame;
    };
    struct Surface {  // by Embree geometry ID
        const TriangleMesh* mesh = nullptr;
        RGB reflectance;
        bool black = true;                                      // reflectance 0: no lobe (DiffuseBxDF's flags)
        std::vector<FlatTriangle> flat;                         // one per triangle, or empty: not all flat
        const std::vector<const Light*>* areaLights = nullptr;  // one per triangle, or null: emits nothing
    };
    struct LightEntry {  // by index in Scene::lights
        const Light* light = nullptr;
        // A diffuse area light on a flat triangle: its vertices, oriented normal, 1 / area and radiance.
        bool flatTriangle = false;
        Point3 p0, p1, p2;
        Normal3 n;
        float invArea = 0;
        RGB Le;
        bool twoSided = false;
    };
    std::vector<Surface> surfaces;
    std::vector<LightEntry> lights;

    // The tables of `scene`, or null with *whyNot saying what the fast path does not handle. With media
    // enabled (volpath on a scene with media) the answer is always no.
    static std::unique_ptr<DiffuseSceneTables> build(const Scene& scene, bool withMedia, std::string* whyNot);
};

}  // namespace lc
