#include "host/shapes/triangle_mesh.h"

#include <cmath>

#include "base/sampling.h"

namespace lc {

namespace {

bool finite2(Point2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

std::shared_ptr<TriangleMesh> TriangleMesh::create(MeshData data, const Transform& renderFromObject,
                                                   bool reverseOrientation, const MeshLocations& locs,
                                                   const std::string& what) {
    const size_t nP = data.P.size();
    if (nP == 0) errorAt(locs.P, what + ": \"point3 P\" is required");
    for (const Point3& p : data.P)
        if (!isFinite(p)) errorAt(locs.P, what + ": non-finite value in P");
    if (data.indices.size() % 3 != 0)
        errorAt(locs.indices, what + ": number of indices (" + std::to_string(data.indices.size()) +
                                  ") is not a multiple of 3");
    for (int i : data.indices)
        if (i < 0 || size_t(i) >= nP)
            errorAt(locs.indices, what + ": vertex index " + std::to_string(i) + " out of range [0, " +
                                      std::to_string(nP) + ")");
    if (!data.N.empty()) {
        if (data.N.size() != nP)
            errorAt(locs.N, what + ": " + std::to_string(data.N.size()) + " normals \"N\" for " +
                                std::to_string(nP) + " vertices \"P\"");
        for (const Normal3& n : data.N)
            if (!isFinite(n)) errorAt(locs.N, what + ": non-finite value in N");
    }
    if (!data.uv.empty()) {
        if (data.uv.size() != nP)
            errorAt(locs.uv, what + ": " + std::to_string(data.uv.size()) + " \"uv\" for " + std::to_string(nP) +
                                 " vertices \"P\"");
        for (Point2 uv : data.uv)
            if (!finite2(uv)) errorAt(locs.uv, what + ": non-finite value in uv");
    }

    std::shared_ptr<TriangleMesh> mesh(new TriangleMesh());
    mesh->what_ = what;
    mesh->flipNormals_ = reverseOrientation != renderFromObject.swapsHandedness();
    mesh->nVertices_ = nP;
    mesh->p_.resize(nP + 1);
    for (size_t i = 0; i < nP; ++i) {
        Point3 p = renderFromObject.applyPoint(data.P[i]);
        if (!isFinite(p)) errorAt(locs.P, what + ": non-finite value in P after the transformation");
        mesh->p_[i] = p;
    }
    mesh->p_[nP] = mesh->p_[nP - 1];
    if (!data.N.empty()) {
        mesh->n_.resize(nP);
        for (size_t i = 0; i < nP; ++i) mesh->n_[i] = normalize(renderFromObject.applyNormal(data.N[i]));
    }
    mesh->uv_ = std::move(data.uv);

    size_t dropped = 0;
    mesh->indices_.reserve(data.indices.size());
    for (size_t t = 0; t + 2 < data.indices.size(); t += 3) {
        const Point3& p0 = mesh->p_[data.indices[t]];
        const Point3& p1 = mesh->p_[data.indices[t + 1]];
        const Point3& p2 = mesh->p_[data.indices[t + 2]];
        float twiceArea = length(cross(p1 - p0, p2 - p0));
        if (!(twiceArea > 0) || !std::isfinite(twiceArea)) {
            ++dropped;
            continue;
        }
        for (int k = 0; k < 3; ++k) mesh->indices_.push_back(uint32_t(data.indices[t + k]));
        mesh->bounds_.expand(p0);
        mesh->bounds_.expand(p1);
        mesh->bounds_.expand(p2);
    }
    size_t total = data.indices.size() / 3;
    mesh->tri_.resize(mesh->indices_.size() / 3);
    for (size_t t = 0; t < mesh->tri_.size(); ++t) {
        const Point3& p0 = mesh->p_[mesh->indices_[3 * t]];
        const Point3& p1 = mesh->p_[mesh->indices_[3 * t + 1]];
        const Point3& p2 = mesh->p_[mesh->indices_[3 * t + 2]];
        mesh->tri_[t].ng = normalize(cross(p0 - p2, p1 - p2));
        mesh->tri_[t].area = 0.5f * length(cross(p1 - p0, p2 - p0));
        mesh->tri_[t].invArea = 1 / mesh->tri_[t].area;
        unsigned v[3];
        mesh->triangle(t, v);
        Vec3 dpdu, dpdv;
        Point2 uv0, uv1, uv2;
        mesh->vertexUVs(v, uv0, uv1, uv2);
        mesh->tri_[t].uvDerivativesOk = mesh->uvDerivatives(v, uv0, uv1, uv2, &dpdu, &dpdv) &&
                                        lengthSquared(cross(dpdu, dpdv)) > 0 && isFinite(dpdu) && isFinite(dpdv);
    }
    if (mesh->indices_.empty()) {
        warn(locs.directive, what + ": all " + std::to_string(total) +
                                 " triangles are degenerate (zero area); the shape is ignored");
        return nullptr;
    }
    if (dropped > 0)
        warn(locs.directive, what + ": dropped " + std::to_string(dropped) + " of " + std::to_string(total) +
                                 " triangles with zero area");
    return mesh;
}

float TriangleMesh::area(size_t prim) const { return tri_[prim].area; }

inline Normal3 TriangleMesh::orientedNormal(size_t prim, const unsigned v[3], float b0, float b1, float b2,
                                            Normal3* ns) const {
    Normal3 ng = tri_[prim].ng;
    if (!n_.empty()) {
        Normal3 n = normalize(b0 * n_[v[0]] + b1 * n_[v[1]] + b2 * n_[v[2]]);
        if (lengthSquared(n) > 0) {
            ng = faceForward(ng, n);
            *ns = n;
            return ng;
        }
        // Normals cancel out (or are zero): keep the winding's orientation, as without N.
    } else if (flipNormals_) {
        ng = -ng;
    }
    *ns = ng;
    return ng;
}

inline void TriangleMesh::vertexUVs(const unsigned v[3], Point2& uv0, Point2& uv1, Point2& uv2) const {
    if (uv_.empty()) {
        uv0 = {0, 0};
        uv1 = {1, 0};
        uv2 = {1, 1};
    } else {
        uv0 = uv_[v[0]];
        uv1 = uv_[v[1]];
        uv2 = uv_[v[2]];
    }
}

inline void TriangleMesh::sampleAreaInto(size_t prim, Point2 u, ShapeSample* ss) const {
    unsigned v[3];
    triangle(prim, v);
    float b0, b1;
    sampleUniformTriangle(u, &b0, &b1);
    float b2 = 1 - b0 - b1;
    ss->p = b0 * p_[v[0]] + b1 * p_[v[1]] + b2 * p_[v[2]];
    Normal3 ns;
    ss->n = orientedNormal(prim, v, b0, b1, b2, &ns);
    Point2 uv0, uv1, uv2;
    vertexUVs(v, uv0, uv1, uv2);
    ss->uv = b0 * uv0 + b1 * uv1 + b2 * uv2;
    ss->pdf = tri_[prim].invArea;
}

ShapeSample TriangleMesh::sampleArea(size_t prim, Point2 u) const {
    ShapeSample ss;
    sampleAreaInto(prim, u, &ss);
    return ss;
}

// Built in the returned object (see DiffuseAreaLight::sampleLi on store forwarding).
std::optional<ShapeSample> TriangleMesh::sampleFrom(size_t prim, const Point3& ref, Point2 u) const {
    std::optional<ShapeSample> ss(std::in_place);
    sampleAreaInto(prim, u, &*ss);
    if (!toSolidAngle(ref, &*ss)) ss.reset();
    return ss;
}

float TriangleMesh::pdfArea(size_t prim, const Point3& /*p*/) const {
    const TriangleConstants& t = tri_[prim];
    return t.area > 0 ? t.invArea : 0.f;
}

float TriangleMesh::pdfFrom(size_t prim, const Point3& ref, const Point3& pHit, const Normal3& nHit) const {
    return solidAnglePdf(TriangleMesh::pdfArea(prim, pHit), ref, pHit, nHit);
}

unsigned TriangleMesh::attach(RTCDevice device, RTCScene scene) const {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Shared buffers: the mesh outlives the scene (SceneGeometry holds it), and instancing attaches it again.
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, p_.data(), 0, sizeof(Point3),
                               nVertices_);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices_.data(), 0,
                               3 * sizeof(uint32_t), primitiveCount());
    rtcCommitGeometry(geom);
    unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    return id;
}

// The hit point and normals at Embree's barycentrics.
inline void TriangleMesh::hitPoint(unsigned prim, float u, float v, const unsigned vi[3], float b[3], Point3* p,
                                   Normal3* ng, Normal3* ns) const {
    hitBarycentrics(u, v, b);
    *p = b[0] * p_[vi[0]] + b[1] * p_[vi[1]] + b[2] * p_[vi[2]];
    *ng = orientedNormal(prim, vi, b[0], b[1], b[2], ns);
}

void TriangleMesh::computeInteraction(unsigned primID, float u, float v, const Ray& /*ray*/, float /*tHit*/,
                                      SurfaceInteraction* si) const {
    unsigned vi[3];
    triangle(primID, vi);
    float b[3];
    hitPoint(primID, u, v, vi, b, &si->p, &si->ng, &si->ns);

    Point2 uv0, uv1, uv2;
    vertexUVs(vi, uv0, uv1, uv2);
    si->uv = b[0] * uv0 + b[1] * uv1 + b[2] * uv2;
    if (tri_[primID].uvDerivativesOk)
        uvDerivatives(vi, uv0, uv1, uv2, &si->dpdu, &si->dpdv);
    else
        coordinateSystem(si->ng, &si->dpdu, &si->dpdv);
}

void TriangleMesh::hitGeometry(unsigned prim, float u, float v, Point3* p, Normal3* ng, Normal3* ns) const {
    unsigned vi[3];
    triangle(prim, vi);
    float b[3];
    hitPoint(prim, u, v, vi, b, p, ng, ns);
}

bool TriangleMesh::flatNormals(unsigned prim, Normal3* ng, Normal3* ns) const {
    unsigned vi[3];
    triangle(prim, vi);
    if (!n_.empty() && (n_[vi[0]] != n_[vi[1]] || n_[vi[0]] != n_[vi[2]])) return false;
    *ng = orientedNormal(prim, vi, 1.f / 3, 1.f / 3, 1.f / 3, ns);
    *ns = faceForward(*ns, *ng);
    return true;
}

Vec3 TriangleMesh::shadingTangent(unsigned prim, const Normal3& ng) const {
    Vec3 dpdu, dpdv;
    unsigned vi[3];
    triangle(prim, vi);
    Point2 uv0, uv1, uv2;
    vertexUVs(vi, uv0, uv1, uv2);
    if (!tri_[prim].uvDerivativesOk || !uvDerivatives(vi, uv0, uv1, uv2, &dpdu, &dpdv))
        coordinateSystem(ng, &dpdu, &dpdv);
    return dpdu;
}

inline bool TriangleMesh::uvDerivatives(const unsigned v[3], Point2 uv0, Point2 uv1, Point2 uv2, Vec3* dpdu,
                                        Vec3* dpdv) const {
    Point2 duv02 = uv0 - uv2, duv12 = uv1 - uv2;
    const Point3 &p0 = p_[v[0]], &p1 = p_[v[1]], &p2 = p_[v[2]];
    Vec3 dp02 = p0 - p2, dp12 = p1 - p2;
    float det = duv02.x * duv12.y - duv02.y * duv12.x;
    if (std::abs(det) < 1e-9f) return false;
    float inv = 1 / det;
    *dpdu = (duv12.y * dp02 - duv02.y * dp12) * inv;
    *dpdv = (duv02.x * dp12 - duv12.x * dp02) * inv;
    return true;
}

std::string TriangleMesh::toString() const {
    return "TriangleMesh[" + what_ + ", " + std::to_string(primitiveCount()) + " triangles, " +
           std::to_string(nVertices_) + " vertices" + (n_.empty() ? "" : ", N") + (uv_.empty() ? "" : ", uv") +
           "]";
}

}  // namespace lc
