// The shadow rays of mrcs's columns (one light against every pixel) traced one by one, as Embree packets of 8
// and 16, and as a coherent Embree ray stream, side by side in one process (docs/mrcs.md "Shadow rays"):
//   build/release/bench/lc_shadow_queries SCENE [resolution] [lights] [rounds]
// The points are the first hits of one camera ray per pixel centre, visited in 8x8 tiles as the column pass
// does; the lights are points just off the surfaces at the first hits of random pixels, as VPLs are. Each round
// times every way over the same rays, in turn, on every core; the answers must agree, ray for ray.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "base/rng.h"
#include "host/scene/scene_loader.h"

using namespace lc;

namespace {

struct Surface {
    Point3 p;
    Normal3 ng;
};

// First hits of one ray per pixel centre, in 8x8 tiles (scanline order within each).
std::vector<Surface> firstHits(const Scene& scene, int res) {
    std::vector<Surface> hits;
    for (int ty = 0; ty < res; ty += 8)
        for (int tx = 0; tx < res; tx += 8)
            for (int y = ty; y < std::min(res, ty + 8); ++y)
                for (int x = tx; x < std::min(res, tx + 8); ++x) {
                    CameraSample cs;
                    cs.pFilm = Point2(float(x) + 0.5f, float(y) + 0.5f);
                    cs.pLens = Point2(0.5f, 0.5f);
                    Ray ray = scene.camera->generateRay(cs);
                    SurfaceInteraction si;
                    if (scene.geometry.intersect(ray, kInfinity, &si)) hits.push_back({si.p, si.ng});
                }
    return hits;
}

using Batch = SceneGeometry::RayBatch;

// Seconds to trace every light's column, and the answers.
double traceColumns(const Scene& scene, const std::vector<Surface>& points, const std::vector<Point3>& lights,
                    Batch how, std::vector<char>* answers) {
    const size_t n = points.size();
    answers->assign(n * lights.size(), 0);
    auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<Ray> rays(r.size());
        std::vector<float> tMax(r.size(), 1 - 1e-4f);
        std::unique_ptr<bool[]> hit(new bool[r.size()]);
        for (size_t l = 0; l < lights.size(); ++l) {
            for (size_t j = r.begin(); j < r.end(); ++j) {
                Ray& ray = rays[j - r.begin()];
                ray.o = offsetRayOrigin(points[j].p, points[j].ng, lights[l] - points[j].p);
                ray.d = lights[l] - ray.o;
            }
            scene.geometry.occludedMany(rays.data(), tMax.data(), r.size(), hit.get(), how);
            for (size_t j = r.begin(); j < r.end(); ++j) (*answers)[l * n + j] = hit[j - r.begin()];
        }
    });
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s SCENE [resolution 256] [lights 64] [rounds 3]\n", argv[0]);
        return 2;
    }
    const int res = argc > 2 ? std::atoi(argv[2]) : 256;
    const int nLights = argc > 3 ? std::atoi(argv[3]) : 64;
    const int rounds = argc > 4 ? std::atoi(argv[4]) : 3;
    try {
        SceneOverrides resolution;
        resolution.xResolution = resolution.yResolution = res;
        auto scene = loadScene(argv[1], resolution);
        std::vector<Surface> points = firstHits(*scene, res);
        if (points.empty()) throw std::runtime_error("no camera ray hits the scene");
        std::vector<Point3> lights;
        RNG rng(7);
        for (int l = 0; l < nLights; ++l) {
            const Surface& s = points[std::min(points.size() - 1, size_t(rng.uniform() * float(points.size())))];
            lights.push_back(s.p + Vec3(s.ng) * (1e-3f * scene->rayOffsetFloor + 1e-3f));
        }
        const Batch ways[] = {Batch::Single, Batch::Packet8, Batch::Packet16, Batch::Stream};
        const char* names[] = {"single", "packet8", "packet16", "stream"};
        double best[4] = {1e30, 1e30, 1e30, 1e30};
        std::vector<char> reference, answers;
        for (int round = 0; round < rounds; ++round)
            for (int w = 0; w < 4; ++w) {
                best[w] = std::min(best[w], traceColumns(*scene, points, lights, ways[w], &answers));
                if (reference.empty()) reference = answers;
                if (answers != reference) {
                    std::fprintf(stderr, "%s: answers differ from single rays\n", names[w]);
                    return 1;
                }
            }
        size_t blocked = 0;
        for (char a : reference) blocked += size_t(a);
        const double rays = double(reference.size());
        std::printf("scene %s, %zu points x %d lights = %.0f rays, %.1f%% blocked, best of %d rounds\n", argv[1],
                    points.size(), nLights, rays, 100.0 * double(blocked) / rays, rounds);
        for (int w = 0; w < 4; ++w)
            std::printf("%-9s %7.2f Mrays/s  %.3f s  %.2fx single\n", names[w], rays / best[w] * 1e-6, best[w],
                        best[0] / best[w]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
