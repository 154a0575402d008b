// Progress on stderr: a bar with elapsed time and ETA on a terminal, plain lines every ~10% or 15 s otherwise,
// nothing when quiet. Thread-safe update(); a background thread redraws.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace lc {

class ProgressReporter {
  public:
    ProgressReporter(long long totalWork, std::string title, bool quiet);
    ~ProgressReporter();
    void update(long long work = 1) { done_.fetch_add(work, std::memory_order_relaxed); }
    void finish();
    double elapsedSeconds() const;

  private:
    void run();
    void print(bool final);
    long long total_;
    std::string title_;
    bool quiet_, terminal_;
    std::atomic<long long> done_{0};
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    std::condition_variable cv_;
    bool exit_ = false, finished_ = false;
    int lastDecile_ = -1;
    double lastPlainPrint_ = 0;
    std::thread thread_;
};

}  // namespace lc
