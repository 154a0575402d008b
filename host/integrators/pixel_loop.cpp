// The pixel loop of the image integrators and the camera-sample loop of every PixelIntegrator. Each pixel's
// samples depend only on (pixel, sample index, seed), so the image is the same for any thread count.
#include <algorithm>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "host/core/progress.h"
#include "host/integrators/integrator.h"

namespace lc {

FilmSample generateFilmSample(const Camera& camera, const Filter& filter, Sampler& sampler, int x, int y, int s,
                              const CameraTimeMap& timeMap) {
    sampler.startPixelSample({x, y}, s);
    FilterSample fsample = filter.sample(sampler.getPixel2D());
    CameraSample cs;
    cs.pFilm = Point2(float(x) + 0.5f + fsample.p.x, float(y) + 0.5f + fsample.p.y);
    cs.time = sampler.get1D();
    if (timeMap) cs.time = timeMap(cs.time);
    if (camera.hasLens())
        cs.pLens = sampler.get2D();
    else
        sampler.skip(2);  // a pinhole ignores pLens; its dimensions stay reserved
    return {camera.generateRay(cs), fsample.weight};
}

void forEachPixel(RenderContext& ctx, const std::function<void(int x, int y, Sampler&, ThreadState&)>& fn) {
    const PixelBounds& b = ctx.film.bounds();
    const int tileSize = 16;
    const int tilesX = (b.width() + tileSize - 1) / tileSize, tilesY = (b.height() + tileSize - 1) / tileSize;
    const int nTiles = tilesX * tilesY;
    std::atomic<int> nextTile{0};
    // An exception in a worker (a std::thread) would call std::terminate: the first one is kept, the other
    // workers stop at their next pixel, and it is rethrown here once all have been joined.
    std::exception_ptr failure;
    std::mutex failureMutex;
    std::atomic<bool> failed{false};

    auto work = [&](int threadIndex) {
        std::unique_ptr<Sampler> sampler = ctx.sampler.clone();
        ThreadState ts;
        ts.threadIndex = threadIndex;
        auto cancelled = [&] {
            return failed.load(std::memory_order_relaxed) ||
                   (ctx.cancel && ctx.cancel->load(std::memory_order_relaxed));
        };
        for (int tile = nextTile++; tile < nTiles; tile = nextTile++) {
            int x0 = b.x0 + (tile % tilesX) * tileSize, y0 = b.y0 + (tile / tilesX) * tileSize;
            int x1 = std::min(x0 + tileSize, b.x1), y1 = std::min(y0 + tileSize, b.y1);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    if (cancelled()) return;  // checked per pixel so SIGINT stops within milliseconds
                    fn(x, y, *sampler, ts);
                }
            if (ctx.progress) ctx.progress->update((long long)(x1 - x0) * (y1 - y0));
        }
    };
    auto worker = [&](int threadIndex) {
        try {
            work(threadIndex);
        } catch (...) {
            std::lock_guard<std::mutex> lock(failureMutex);
            if (!failure) failure = std::current_exception();
            failed = true;
        }
    };
    std::vector<std::thread> threads;
    try {
        for (int i = 1; i < ctx.nThreads; ++i) threads.emplace_back(worker, i);
    } catch (const std::system_error& e) {  // the system refused a thread: stop and join those that started
        failed = true;
        for (auto& t : threads) t.join();
        throw std::runtime_error("cannot start " + std::to_string(ctx.nThreads) + " render threads: " + e.what());
    }
    worker(0);
    for (auto& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
}

void PixelIntegrator::render(RenderContext& ctx) {
    preprocess(ctx);
    const int spp = ctx.sampler.samplesPerPixel();
    const CameraTimeMap times = timeMap();
    forEachPixel(ctx, [&](int x, int y, Sampler& sampler, ThreadState& ts) {
        for (int s = 0; s < spp; ++s) {
            FilmSample fs = generateFilmSample(*ctx.scene.camera, ctx.film.filter(), sampler, x, y, s, times);
            ctx.film.addSample(x, y, li(fs.ray, sampler, ts, x, y), fs.weight);
            ts.scratch.reset();
        }
    });
}

}  // namespace lc
