#include "host/core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace lc {

ProgressReporter::ProgressReporter(long long totalWork, std::string title, bool quiet)
    : total_(std::max(1LL, totalWork)),
      title_(std::move(title)),
      quiet_(quiet),
      terminal_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {
    if (!quiet_) thread_ = std::thread([this] { run(); });
}

ProgressReporter::~ProgressReporter() { finish(); }

double ProgressReporter::elapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

static std::string formatSeconds(double s) {
    char buf[32];
    int t = int(s + 0.5);
    if (t >= 3600)
        std::snprintf(buf, sizeof(buf), "%dh%02dm%02ds", t / 3600, (t / 60) % 60, t % 60);
    else if (t >= 60)
        std::snprintf(buf, sizeof(buf), "%dm%02ds", t / 60, t % 60);
    else
        std::snprintf(buf, sizeof(buf), "%.1fs", s);
    return buf;
}

void ProgressReporter::print(bool final) {
    long long done = std::min(done_.load(), total_);
    double frac = double(done) / double(total_);
    double elapsed = elapsedSeconds();
    std::string eta = (frac > 0 && !final) ? formatSeconds(elapsed / frac - elapsed) : "-";
    if (terminal_) {
        const int width = 40;
        int filled = int(frac * width);
        std::string bar(size_t(filled), '+');
        bar.resize(width, ' ');
        std::fprintf(stderr, "\r%s [%s] %5.1f%% (%s elapsed, ETA %s)%s", title_.c_str(), bar.c_str(), 100 * frac,
                     formatSeconds(elapsed).c_str(), final ? "0s" : eta.c_str(), final ? "\n" : "   ");
    } else {
        int decile = int(frac * 10);
        if (!final && decile == lastDecile_ && elapsed - lastPlainPrint_ < 15) return;
        lastDecile_ = decile;
        lastPlainPrint_ = elapsed;
        std::fprintf(stderr, "%s: %.0f%% done, %s elapsed, ETA %s\n", title_.c_str(), 100 * frac,
                     formatSeconds(elapsed).c_str(), final ? "0s" : eta.c_str());
    }
    std::fflush(stderr);
}

void ProgressReporter::run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!exit_) {
        cv_.wait_for(lock, std::chrono::milliseconds(terminal_ ? 250 : 1000));
        if (!exit_) print(false);
    }
}

void ProgressReporter::finish() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (finished_) return;
        finished_ = true;
        exit_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (!quiet_) print(true);
}

}  // namespace lc
