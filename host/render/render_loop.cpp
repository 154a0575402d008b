// The camera-sample loop of every PixelIntegrator: 16x16 tiles handed to threads from an atomic counter.
// Each pixel's samples depend only on (pixel, sample index, seed), so the image is the same for any
// thread count.
#include <algorithm>
#include <thread>

#include "host/integrators/integrator.h"
#include "host/render/progress.h"

namespace lc {

void PixelIntegrator::render(RenderContext& ctx) {
    preprocess(ctx);
    const PixelBounds& b = ctx.film.bounds();
    const int tileSize = 16;
    const int tilesX = (b.width() + tileSize - 1) / tileSize, tilesY = (b.height() + tileSize - 1) / tileSize;
    const int nTiles = tilesX * tilesY;
    const int spp = ctx.sampler.samplesPerPixel();
    const Camera& camera = *ctx.scene.camera;
    const Filter& filter = ctx.film.filter();
    std::atomic<int> nextTile{0};

    auto worker = [&](int threadIndex) {
        std::unique_ptr<Sampler> sampler = ctx.sampler.clone();
        ThreadState ts;
        ts.threadIndex = threadIndex;
        auto cancelled = [&] { return ctx.cancel && ctx.cancel->load(std::memory_order_relaxed); };
        for (int tile = nextTile++; tile < nTiles; tile = nextTile++) {
            int x0 = b.x0 + (tile % tilesX) * tileSize, y0 = b.y0 + (tile / tilesX) * tileSize;
            int x1 = std::min(x0 + tileSize, b.x1), y1 = std::min(y0 + tileSize, b.y1);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    if (cancelled()) return;  // checked per pixel so SIGINT stops within milliseconds
                    for (int s = 0; s < spp; ++s) {
                        sampler->startPixelSample({x, y}, s);
                        // Filter importance sampling (pbrt-v4 8.8.1): the offset follows the filter and the
                        // sample carries weight f/pdf, so each sample touches one pixel only.
                        FilterSample fsample = filter.sample(sampler->getPixel2D());
                        CameraSample cs;
                        cs.pFilm = Point2(float(x) + 0.5f + fsample.p.x, float(y) + 0.5f + fsample.p.y);
                        cs.time = sampler->get1D();
                        if (camera.hasLens())
                            cs.pLens = sampler->get2D();
                        else
                            sampler->skip(2);  // a pinhole ignores pLens; its dimensions stay reserved
                        Ray ray = camera.generateRay(cs);
                        RGB L = li(ray, *sampler, ts, x, y);
                        ctx.film.addSample(x, y, L, fsample.weight);
                        ts.scratch.reset();
                    }
                }
            if (ctx.progress) ctx.progress->update((long long)(x1 - x0) * (y1 - y0));
        }
    };
    std::vector<std::thread> threads;
    for (int i = 1; i < ctx.nThreads; ++i) threads.emplace_back(worker, i);
    worker(0);
    for (auto& t : threads) t.join();
}

}  // namespace lc
