// lcrender: renders a pbrt-v4 scene file. Errors print "file:line:col: error: ..." and exit with status 1.
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "host/core/error.h"
#include "host/integrators/integrator.h"
#include "host/render/render_job.h"

namespace {

std::atomic<bool> gCancel{false};

void onInterrupt(int) {
    if (gCancel.exchange(true)) std::_Exit(130);  // a second Ctrl-C ends at once
}

const char* kUsage = R"(usage: lcrender [options] [scene.pbrt]

Renders a pbrt-v4 scene. Without a scene file, renders the bundled Cornell box (scenes/cornell-box).

options:
  --outfile FILE          output image: .exr (scene-linear, with AOVs) or .png/.jpg/.tif (display-referred)
  --spp N                 samples per pixel (replaces the sampler's pixelsamples)
  --resolution WxH        film resolution (replaces xresolution/yresolution)
  --cropwindow x0 x1 y0 y1  render only this part of the image (fractions of the film, 0..1)
  --nthreads N            worker threads (default: all hardware threads)
  --seed N                random seed (replaces Option "seed")
  --integrator SPEC       integrator name, or a directive body such as 'path "integer maxdepth" [5]'
  --stats FILE.json       write run statistics (times, spp, resolution, integrator counters) as JSON
  --ocio-config FILE      OpenColorIO config for PNG/JPEG output (default: $OCIO, else the shipped one)
  --ocio-display NAME     OCIO display (default: the config's default)
  --ocio-view NAME        OCIO view (default: the display's default)
  --quiet                 no progress or summary output
  --help                  this text
)";

[[noreturn]] void usageError(const std::string& msg) {
    std::fprintf(stderr, "lcrender: error: %s\n(see lcrender --help)\n", msg.c_str());
    std::exit(1);
}

long parseInt(const std::string& flag, const char* v, long lo, long hi) {
    char* end = nullptr;
    errno = 0;
    long x = std::strtol(v, &end, 10);
    if (errno || end == v || *end || x < lo || x > hi)
        usageError(flag + " expects a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                   ", got \"" + v + "\"");
    return x;
}

float parseFloat(const std::string& flag, const char* v) {
    char* end = nullptr;
    float x = std::strtof(v, &end);
    if (end == v || *end || !std::isfinite(x)) usageError(flag + " expects a number, got \"" + v + "\"");
    return x;
}

}  // namespace

int main(int argc, char** argv) {
    lc::RenderOptions opt;
    std::string integratorSpec;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&](int count = 1) {
            if (i + count >= argc) usageError(a + " needs " + std::to_string(count) + " value(s)");
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--outfile") {
            opt.overrides.outfile = next();
        } else if (a == "--spp") {
            opt.overrides.spp = int(parseInt(a, next(), 1, 1 << 24));
        } else if (a == "--resolution") {
            std::string v = next();
            size_t x = v.find('x');
            if (x == std::string::npos) usageError("--resolution expects WxH, e.g. 512x512");
            opt.overrides.xResolution = int(parseInt(a, v.substr(0, x).c_str(), 1, 65536));
            opt.overrides.yResolution = int(parseInt(a, v.substr(x + 1).c_str(), 1, 65536));
        } else if (a == "--cropwindow") {
            std::array<float, 4> c;
            for (float& f : c) f = parseFloat(a, next());
            if (!(c[0] >= 0 && c[0] < c[1] && c[1] <= 1 && c[2] >= 0 && c[2] < c[3] && c[3] <= 1))
                usageError("--cropwindow expects 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1");
            opt.overrides.cropWindow = c;
        } else if (a == "--nthreads") {
            opt.nThreads = int(parseInt(a, next(), 1, 4096));
        } else if (a == "--seed") {
            opt.overrides.seed = uint64_t(parseInt(a, next(), 0, 2147483647L));
        } else if (a == "--integrator") {
            integratorSpec = next();
        } else if (a == "--stats") {
            opt.statsFile = next();
        } else if (a == "--ocio-config") {
            opt.output.ocioConfig = next();
        } else if (a == "--ocio-display") {
            opt.output.display = next();
        } else if (a == "--ocio-view") {
            opt.output.view = next();
        } else if (a == "--quiet") {
            opt.quiet = true;
        } else if (!a.empty() && a[0] == '-') {
            usageError("unknown option \"" + a + "\"");
        } else if (opt.sceneFile.empty()) {
            opt.sceneFile = a;
        } else {
            usageError("more than one scene file given");
        }
    }
    if (opt.sceneFile.empty()) opt.sceneFile = lc::defaultScenePath();
    lc::setWarningsQuiet(opt.quiet);
    std::signal(SIGINT, onInterrupt);
    try {
        if (!integratorSpec.empty()) opt.overrides.integrator = lc::parseIntegratorSpec(integratorSpec);
        lc::RenderResult r = lc::runRender(opt, &gCancel);
        if (r.cancelled) {
            std::fprintf(stderr, "lcrender: interrupted; partial image written to %s\n", r.outputFile.c_str());
            return 130;
        }
        if (!opt.quiet) {
            std::fprintf(stderr, "wrote %s (%.0f spp, %.2f s render)\n", r.outputFile.c_str(),
                         r.stats.number("spp"), r.stats.number("render_seconds"));
        }
        return 0;
    } catch (const lc::SceneError& e) {
        std::string loc = e.location().toString();
        std::fprintf(stderr, "%s%serror: %s\n", loc.c_str(), loc.empty() ? "" : ": ", e.message().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lcrender: error: %s\n", e.what());
    } catch (...) {  // a library's exception of another type: still an error message, not std::terminate
        std::fprintf(stderr, "lcrender: error: an exception that is not a std::exception\n");
    }
    return 1;
}
