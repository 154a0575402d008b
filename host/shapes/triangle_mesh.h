// Triangle meshes (pbrt-v4 "trianglemesh"; also what plymesh, bilinearmesh and loopsubdiv turn into), stored in
// render space and intersected by Embree's triangle geometry.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/shapes/shape.h"

namespace lc {

// A mesh as given in a scene, in object space.
struct MeshData {
    std::vector<Point3> P;
    std::vector<int> indices;  // 3 per triangle
    std::vector<Normal3> N;    // empty, or one shading normal per vertex
    std::vector<Point2> uv;    // empty, or one per vertex
};

// Where each array stands in the scene, for error messages.
struct MeshLocations {
    FileLoc directive, P, indices, N, uv;
    static MeshLocations at(const FileLoc& loc) { return {loc, loc, loc, loc, loc}; }
};

class TriangleMesh final : public Shape {
  public:
    // Validates `data` (SceneError: indices out of range or not a multiple of 3, non-finite P, N or uv counts
    // that do not match P), transforms it to render space and drops zero-area triangles with one warning.
    // Returns nullptr (after a warning) when no triangle has area. `what` names the mesh in messages.
    static std::shared_ptr<TriangleMesh> create(MeshData data, const Transform& renderFromObject,
                                                bool reverseOrientation, const MeshLocations& locs,
                                                const std::string& what = "trianglemesh");

    size_t primitiveCount() const override { return indices_.size() / 3; }
    Bounds3 bounds() const override { return bounds_; }
    float area(size_t prim) const override;
    ShapeSample sampleArea(size_t prim, Point2 u) const override;
    // The defaults of Shape, without their virtual calls (light sampling calls these at every path vertex).
    std::optional<ShapeSample> sampleFrom(size_t prim, const Point3& ref, Point2 u) const override;
    float pdfFrom(size_t prim, const Point3& ref, const Point3& pHit, const Normal3& nHit) const override;
    float pdfArea(size_t prim, const Point3& p) const override;
    unsigned attach(RTCDevice device, RTCScene scene) const override;
    void computeInteraction(unsigned primID, float u, float v, const Ray& ray, float tHit,
                            SurfaceInteraction* si) const override;
    std::string toString() const override;

    size_t vertexCount() const { return nVertices_; }
    const Point3& position(size_t i) const { return p_[i]; }  // render space
    bool hasNormals() const { return !n_.empty(); }
    bool hasUV() const { return !uv_.empty(); }
    // The part of computeInteraction that a diffuse shading point needs, with the same values: the hit point
    // at Embree's barycentrics (u, v), the oriented geometric normal and the shading normal (not yet faced
    // toward ng), and the frame's tangent dp/du (given the oriented ng).
    void hitGeometry(unsigned prim, float u, float v, Point3* p, Normal3* ng, Normal3* ns) const;
    Vec3 shadingTangent(unsigned prim, const Normal3& ng) const;
    Point3 hitPosition(unsigned prim, float u, float v) const {  // inline: the fast path's every hit
        float b[3];
        hitBarycentrics(u, v, b);
        const uint32_t* vi = &indices_[3 * size_t(prim)];
        return b[0] * p_[vi[0]] + b[1] * p_[vi[1]] + b[2] * p_[vi[2]];
    }
    // True when the shading normal is the same all over triangle prim (the mesh has no N, or its three
    // vertex normals are equal), with the oriented geometric normal and that shading normal (faced toward ng):
    // what hitGeometry gives anywhere on it, to rounding.
    bool flatNormals(unsigned prim, Normal3* ng, Normal3* ns) const;
    // Vertex indices of triangle `prim`.
    void triangle(size_t prim, unsigned v[3]) const {
        for (int k = 0; k < 3; ++k) v[k] = indices_[3 * prim + k];
    }

  private:
    TriangleMesh() = default;
    // Embree's barycentrics (u, v) as pbrt's (b0, b1, b2), with p = (1 - u - v) p0 + u p1 + v p2, clamped onto
    // the triangle.
    static void hitBarycentrics(float u, float v, float b[3]) {
        b[1] = clampf(u, 0, 1);
        b[2] = clampf(v, 0, 1);
        b[0] = std::max(0.f, 1 - b[1] - b[2]);
    }
    // Geometric normal of triangle `prim` (vertices v) oriented by pbrt-v4's rule: toward the interpolated
    // shading normal when the mesh has N, else flipped when ReverseOrientation XOR the transform swaps handedness.
    Normal3 orientedNormal(size_t prim, const unsigned v[3], float b0, float b1, float b2, Normal3* ns) const;
    void vertexUVs(const unsigned v[3], Point2& uv0, Point2& uv1, Point2& uv2) const;
    void hitPoint(unsigned prim, float u, float v, const unsigned vi[3], float b[3], Point3* p, Normal3* ng,
                  Normal3* ns) const;
    // sampleArea, written into *ss.
    void sampleAreaInto(size_t prim, Point2 u, ShapeSample* ss) const;
    // dp/du and dp/dv of triangle v with vertex uvs uv0..uv2 (pbrt-v4 section 6.5.3); false (and *dpdu,
    // *dpdv unset) when the uv triangle has about zero area. Hits use them when uvDerivativesOk.
    bool uvDerivatives(const unsigned v[3], Point2 uv0, Point2 uv1, Point2 uv2, Vec3* dpdu, Vec3* dpdv) const;

    std::vector<Point3> p_;  // nVertices_ + 1 entries: Embree reads vertices with 16-byte loads
    size_t nVertices_ = 0;
    std::vector<uint32_t> indices_;
    // Per triangle, computed once at creation (every hit and light sample needs them): the unit normal of the
    // winding, normalize(cross(p0 - p2, p1 - p2)), the area and its inverse, and whether uvDerivatives
    // succeeds with derivatives that are finite and not parallel (else hits take a frame around ng).
    struct TriangleConstants {
        Normal3 ng;
        float area, invArea;  // invArea = 1 / area, the area-sampling density
        bool uvDerivativesOk;
    };
    std::vector<TriangleConstants> tri_;
    std::vector<Normal3> n_;
    std::vector<Point2> uv_;
    bool flipNormals_ = false;
    Bounds3 bounds_;
    std::string what_;
};

}  // namespace lc
