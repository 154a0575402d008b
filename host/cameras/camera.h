// Cameras (pbrt-v4 5.1-5.2): perspective and orthographic projections with a thin lens and a shutter interval,
// and the spherical (environment) camera.
// Camera space looks down +z; raster y grows downward as in pbrt.
#pragma once

#include <memory>
#include <string>

#include "host/accel/scene_geometry.h"  // AnimatedTransform
#include "host/core/interaction.h"
#include "host/core/transform.h"
#include "host/parser/params.h"

namespace lc {

// The samples one camera ray needs: position on the film (raster space), on the lens, and in time.
struct CameraSample {
    Point2 pFilm;  // raster coordinates, pixel (x, y) covers [x, x+1) x [y, y+1)
    Point2 pLens;  // [0,1)^2
    float time = 0.5f;  // [0,1), mapped to the shutter interval
};

struct CameraSettings {
    int xResolution = 1280, yResolution = 720;
    float shutterOpen = 0, shutterClose = 1;
};

class Camera {
  public:
    virtual ~Camera() = default;
    // A ray in render space with unit direction; the medium is the camera's (CameraMedium).
    virtual Ray generateRay(const CameraSample& sample) const = 0;
    float shutterOpen() const { return shutterOpen_; }
    float shutterClose() const { return shutterClose_; }
    bool hasLens() const { return lensRadius_ > 0; }
    bool isAnimated() const { return renderFromCamera_.isAnimated(); }
    virtual std::string toString() const = 0;

  protected:
    Camera(const AnimatedTransform& renderFromCamera, const CameraSettings& s, float lensRadius,
           float focalDistance, const Medium* medium);
    // Maps a camera-space ray to render space at its time.
    Ray toRender(const Ray& cameraRay) const;
    AnimatedTransform renderFromCamera_;
    float shutterOpen_, shutterClose_;
    float lensRadius_, focalDistance_;
    const Medium* medium_;
    bool interpolates_;  // toRender interpolates the transform over the shutter (animated camera)
    Transform cameraFromRaster_;
};

// Camera "perspective" | "orthographic" with pbrt-v4's parameters (fov, lensradius, focaldistance,
// screenwindow, frameaspectratio), or "spherical" ("mapping" equalarea | equirectangular). `renderFromCamera` is
// the inverse of the CTM at the Camera directive.
std::unique_ptr<Camera> createCamera(const std::string& name, const ParameterDictionary& params,
                                     const AnimatedTransform& renderFromCamera, const CameraSettings& settings,
                                     const Medium* medium, const FileLoc& loc);

}  // namespace lc
