#include "host/cameras/camera.h"

#include "base/sampling.h"
#include "host/lights/sphere_mapping.h"

namespace lc {

static Transform lerpTransform(float t, const Transform& a, const Transform& b) {
    // Linear interpolation of the matrices: exact for translations, a small-angle approximation for rotations.
    Matrix4 m;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m.m[i][j] = lerpf(t, a.matrix().m[i][j], b.matrix().m[i][j]);
    return Transform(m);
}

Camera::Camera(const AnimatedTransform& renderFromCamera, const CameraSettings& s, float lensRadius,
               float focalDistance, const Medium* medium)
    : renderFromCamera_(renderFromCamera),
      shutterOpen_(s.shutterOpen),
      shutterClose_(s.shutterClose),
      lensRadius_(lensRadius),
      focalDistance_(focalDistance),
      medium_(medium),
      interpolates_(renderFromCamera.isAnimated() && renderFromCamera.time1 > renderFromCamera.time0) {}

Ray Camera::toRender(const Ray& r) const {
    Ray out = r;
    out.medium = medium_;
    const AnimatedTransform& at = renderFromCamera_;
    if (!interpolates_) {
        // Static camera (the common case): no copy of the transform, no matrix comparison per ray.
        out.o = at.start.applyPoint(r.o);
        out.d = normalize(at.start.applyVector(r.d));
        return out;
    }
    Transform t = lerpTransform(clampf((r.time - at.time0) / (at.time1 - at.time0), 0, 1), at.start, at.end);
    out.o = t.applyPoint(r.o);
    out.d = normalize(t.applyVector(r.d));
    return out;
}

namespace {

struct ScreenWindow {
    float x0, x1, y0, y1;
};

// The screen window of pbrt-v4's CameraBase: the shorter image axis spans [-1, 1].
ScreenWindow screenWindowFor(const ParameterDictionary& params, const CameraSettings& s) {
    float frame = params.getOneFloat("frameaspectratio", float(s.xResolution) / float(s.yResolution));
    ScreenWindow w = frame > 1 ? ScreenWindow{-frame, frame, -1, 1} : ScreenWindow{-1, 1, -1 / frame, 1 / frame};
    std::vector<float> sw = params.getFloatArray("screenwindow");
    if (!sw.empty()) {
        if (sw.size() != 4) errorAt(params.locationOf("screenwindow"), "\"screenwindow\" needs four values");
        w = {sw[0], sw[1], sw[2], sw[3]};
    }
    return w;
}

Transform rasterFromScreen(const ScreenWindow& w, const CameraSettings& s) {
    Transform ndcFromScreen = scale(1 / (w.x1 - w.x0), 1 / (w.y1 - w.y0), 1) * translate(Vec3(-w.x0, -w.y1, 0));
    return scale(float(s.xResolution), -float(s.yResolution), 1) * ndcFromScreen;
}

class PerspectiveCamera : public Camera {
  public:
    PerspectiveCamera(const AnimatedTransform& rfc, const CameraSettings& s, float fov, const ScreenWindow& w,
                      float lensRadius, float focalDistance, const Medium* medium)
        : Camera(rfc, s, lensRadius, focalDistance, medium), fov_(fov) {
        Transform screenFromCamera = perspective(fov, 1e-2f, 1000.f);
        cameraFromRaster_ = inverse(screenFromCamera) * inverse(rasterFromScreen(w, s));
        // A static pinhole (the common case) maps the film point (x, y) to the render-space direction
        // normalize(x dirX + y dirY + dir0): on the film plane (z = 0) cameraFromRaster is affine with a constant
        // w, whose sign is all that survives normalization. The same rays as toRender's, to rounding.
        const auto& a = cameraFromRaster_.matrix().m;
        pinhole_ = lensRadius_ == 0 && !interpolates_ && a[3][0] == 0 && a[3][1] == 0 && a[3][3] != 0;
        if (pinhole_) {
            const Transform& renderFromCamera = renderFromCamera_.start;
            float sign = a[3][3] > 0 ? 1.f : -1.f;
            dirX_ = sign * renderFromCamera.applyVector(Vec3(a[0][0], a[1][0], a[2][0]));
            dirY_ = sign * renderFromCamera.applyVector(Vec3(a[0][1], a[1][1], a[2][1]));
            dir0_ = sign * renderFromCamera.applyVector(Vec3(a[0][3], a[1][3], a[2][3]));
            origin_ = renderFromCamera.applyPoint(Point3(0, 0, 0));
        }
    }
    Ray generateRay(const CameraSample& cs) const override {
        Ray r;
        if (pinhole_) {
            r.o = origin_;
            r.d = normalize(dirX_ * cs.pFilm.x + dirY_ * cs.pFilm.y + dir0_);
            r.time = lerpf(cs.time, shutterOpen_, shutterClose_);
            r.medium = medium_;
            return r;
        }
        Point3 pCamera = cameraFromRaster_.applyPoint(Point3(cs.pFilm.x, cs.pFilm.y, 0));
        r.o = Point3(0, 0, 0);
        r.d = normalize(pCamera);
        if (lensRadius_ > 0) {
            // Thin lens (pbrt-v4 5.2.3): focus where the pinhole ray meets the plane of focus.
            Point2 d = sampleUniformDiskConcentric(cs.pLens);
            Point3 pLens(lensRadius_ * d.x, lensRadius_ * d.y, 0);
            float ft = focalDistance_ / r.d.z;
            Point3 pFocus = r.at(ft);
            r.o = pLens;
            r.d = normalize(pFocus - pLens);
        }
        r.time = lerpf(cs.time, shutterOpen_, shutterClose_);
        return toRender(r);
    }
    std::string toString() const override {
        return "perspective fov " + std::to_string(fov_) + " lensradius " + std::to_string(lensRadius_);
    }

  private:
    float fov_;
    bool pinhole_ = false;
    Vec3 dirX_, dirY_, dir0_;
    Point3 origin_;
};

class OrthographicCamera : public Camera {
  public:
    OrthographicCamera(const AnimatedTransform& rfc, const CameraSettings& s, const ScreenWindow& w,
                       float lensRadius, float focalDistance, const Medium* medium)
        : Camera(rfc, s, lensRadius, focalDistance, medium) {
        cameraFromRaster_ = inverse(orthographic(0, 1)) * inverse(rasterFromScreen(w, s));
    }
    Ray generateRay(const CameraSample& cs) const override {
        Point3 pCamera = cameraFromRaster_.applyPoint(Point3(cs.pFilm.x, cs.pFilm.y, 0));
        Ray r;
        r.o = pCamera;
        r.d = Vec3(0, 0, 1);
        if (lensRadius_ > 0) {
            Point2 d = sampleUniformDiskConcentric(cs.pLens);
            Point3 pLens(lensRadius_ * d.x, lensRadius_ * d.y, 0);
            Point3 pFocus = r.at(focalDistance_);
            r.o = Point3(pCamera.x + pLens.x, pCamera.y + pLens.y, 0);
            r.d = normalize(pFocus - r.o);
        }
        r.time = lerpf(cs.time, shutterOpen_, shutterClose_);
        return toRender(r);
    }
    std::string toString() const override { return "orthographic lensradius " + std::to_string(lensRadius_); }
};

// pbrt-v4's spherical camera (book section 5.4 of the online edition's camera models): every film point (u, v) =
// pFilm / resolution is a direction from the camera's origin, by the equal-area octahedral map (default) or
// latitude-longitude (theta = pi v, phi = 2 pi u); then camera y and z swap. So an equirectangular image's top
// row looks along camera +y and its centre along -x, and an equal-area image's centre looks along +y.
class SphericalCamera : public Camera {
  public:
    SphericalCamera(const AnimatedTransform& rfc, const CameraSettings& s, bool equalArea, const Medium* medium)
        : Camera(rfc, s, 0, 1, medium),
          equalArea_(equalArea),
          invRes_(1 / float(s.xResolution), 1 / float(s.yResolution)) {}
    Ray generateRay(const CameraSample& cs) const override {
        Point2 uv(cs.pFilm.x * invRes_.x, cs.pFilm.y * invRes_.y);
        Vec3 d;
        if (equalArea_) {
            d = equalAreaSquareToSphere(Point2(clampf(uv.x, 0, 1), clampf(uv.y, 0, 1)));
        } else {
            float theta = kPi * uv.y, phi = 2 * kPi * uv.x;
            d = Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        }
        std::swap(d.y, d.z);
        Ray r;
        r.o = Point3(0, 0, 0);
        r.d = normalize(d);
        r.time = lerpf(cs.time, shutterOpen_, shutterClose_);
        return toRender(r);
    }
    std::string toString() const override {
        return std::string("spherical mapping ") + (equalArea_ ? "equalarea" : "equirectangular");
    }

  private:
    bool equalArea_;
    Point2 invRes_;
};

}  // namespace

std::unique_ptr<Camera> createCamera(const std::string& name, const ParameterDictionary& params,
                                     const AnimatedTransform& renderFromCamera, const CameraSettings& settings,
                                     const Medium* medium, const FileLoc& loc) {
    if (name == "spherical") {
        std::string mapping = params.getOneString("mapping", "equalarea");
        if (mapping != "equalarea" && mapping != "equirectangular")
            errorAt(params.locationOf("mapping"),
                    "unknown spherical camera \"mapping\" \"" + mapping + "\" (equalarea, equirectangular)");
        if (mapping == "equalarea" && settings.xResolution != settings.yResolution)
            warnOnce(loc, "spherical camera \"equalarea\" with a non-square film: the square map is stretched");
        return std::make_unique<SphericalCamera>(renderFromCamera, settings, mapping == "equalarea", medium);
    }
    float lensRadius = params.getOneFloat("lensradius", 0.f);
    float focalDistance = params.getOneFloat("focaldistance", 1e6f);
    if (lensRadius < 0) errorAt(params.locationOf("lensradius"), "\"lensradius\" must be >= 0");
    if (!(focalDistance > 0)) errorAt(params.locationOf("focaldistance"), "\"focaldistance\" must be > 0");
    ScreenWindow w = screenWindowFor(params, settings);
    if (name == "perspective") {
        float fov = params.getOneFloat("fov", 90.f);
        if (!(fov > 0 && fov < 180)) errorAt(params.locationOf("fov"), "\"fov\" must lie in (0, 180) degrees");
        return std::make_unique<PerspectiveCamera>(renderFromCamera, settings, fov, w, lensRadius, focalDistance,
                                                   medium);
    }
    if (name == "orthographic")
        return std::make_unique<OrthographicCamera>(renderFromCamera, settings, w, lensRadius, focalDistance,
                                                    medium);
    errorAt(loc, "unknown camera \"" + name + "\" (supported: perspective, orthographic, spherical)");
}

}  // namespace lc
