// Test-only shape: parallelograms p0 + s e1 + t e2 (s, t in [0,1]) with analytic area sampling, so the light
// tests do not depend on lc_shapes' shapes.
#pragma once

#include <vector>

#include "host/shapes/shape.h"

namespace lc::test {

class QuadShape : public Shape {
  public:
    struct Quad {
        Point3 p0;
        Vec3 e1, e2;
        bool flip = false;  // normal is cross(e1, e2), or its opposite when flipped
    };
    explicit QuadShape(std::vector<Quad> quads) : quads_(std::move(quads)) {}

    size_t primitiveCount() const override { return quads_.size(); }
    Bounds3 bounds() const override {
        Bounds3 b;
        for (const Quad& q : quads_) {
            b.expand(q.p0);
            b.expand(q.p0 + q.e1);
            b.expand(q.p0 + q.e2);
            b.expand(q.p0 + q.e1 + q.e2);
        }
        return b;
    }
    float area(size_t prim) const override { return length(cross(quads_[prim].e1, quads_[prim].e2)); }
    Normal3 normal(size_t prim) const {
        Vec3 n = normalize(cross(quads_[prim].e1, quads_[prim].e2));
        return quads_[prim].flip ? -n : n;
    }
    ShapeSample sampleArea(size_t prim, Point2 u) const override {
        const Quad& q = quads_[prim];
        ShapeSample s;
        s.p = q.p0 + u.x * q.e1 + u.y * q.e2;
        s.n = normal(prim);
        s.uv = u;
        s.pdf = 1 / area(prim);
        return s;
    }
    // Area sampling converted to solid angle: pdf_omega = d^2 / (|cos theta_light| A).
    std::optional<ShapeSample> sampleFrom(size_t prim, const Point3& ref, Point2 u) const override {
        ShapeSample s = sampleArea(prim, u);
        Vec3 d = s.p - ref;
        float d2 = lengthSquared(d);
        float c = std::abs(dot(s.n, d)) / std::sqrt(d2);
        if (!(c > 0) || !(d2 > 0)) return std::nullopt;
        s.pdf = d2 / (c * area(prim));
        return s;
    }
    float pdfFrom(size_t prim, const Point3& ref, const Point3& pHit, const Normal3& nHit) const override {
        Vec3 d = pHit - ref;
        float d2 = lengthSquared(d);
        float c = std::abs(dot(nHit, d)) / std::sqrt(d2);
        if (!(c > 0)) return 0;
        return d2 / (c * area(prim));
    }
    // Ray-parallelogram intersection for the tests (true and the hit when the ray meets primitive `prim`).
    bool intersect(size_t prim, const Ray& ray, SurfaceInteraction* si) const {
        const Quad& q = quads_[prim];
        Vec3 n = cross(q.e1, q.e2);
        float denom = dot(n, ray.d);
        if (denom == 0) return false;
        float t = dot(n, q.p0 - ray.o) / denom;
        if (!(t > 0)) return false;
        Point3 p = ray.at(t);
        Vec3 rel = p - q.p0;
        // Solve rel = s e1 + t e2 with the dual basis.
        float e11 = dot(q.e1, q.e1), e12 = dot(q.e1, q.e2), e22 = dot(q.e2, q.e2);
        float r1 = dot(rel, q.e1), r2 = dot(rel, q.e2);
        float det = e11 * e22 - e12 * e12;
        float s = (r1 * e22 - r2 * e12) / det, tt = (r2 * e11 - r1 * e12) / det;
        if (s < 0 || s > 1 || tt < 0 || tt > 1) return false;
        si->p = p;
        si->ng = si->ns = normal(prim);
        si->uv = Point2(s, tt);
        si->tHit = t;
        si->wo = -normalize(ray.d);
        return true;
    }

    unsigned attach(RTCDevice, RTCScene) const override { return 0; }
    void computeInteraction(unsigned, float, float, const Ray&, float, SurfaceInteraction*) const override {}
    std::string toString() const override { return "[ QuadShape quads: " + std::to_string(quads_.size()) + " ]"; }

  private:
    std::vector<Quad> quads_;
};

}  // namespace lc::test
