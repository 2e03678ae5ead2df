#pragma once
// "[#####.....]  45%  450/1000  ETA 3.2 s" on one terminal line (stderr), redrawn at most every 0.1 s.
#include <chrono>
#include <cstdio>
#include <string>

namespace soro::app {

class ProgressBar {
public:
    void update(long done, long total) {
        auto now = std::chrono::steady_clock::now();
        if (done < total && now - lastDraw_ < std::chrono::milliseconds(100)) return;
        lastDraw_ = now;
        double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
        double elapsed = std::chrono::duration<double>(now - start_).count();
        double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
        const int width = 30;
        int filled = static_cast<int>(fraction * width);
        std::fprintf(stderr, "\r[%s%s] %3d%%  %ld/%ld  ETA %.1f s ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), static_cast<int>(fraction * 100), done, total, eta);
        drawn_ = done < total;
        if (!drawn_) std::fprintf(stderr, "\n");
    }
    // Ends a line left unfinished (a run that failed or stopped), so that what follows starts a line.
    void close() {
        if (drawn_) std::fprintf(stderr, "\n");
        drawn_ = false;
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point lastDraw_{};
    bool drawn_ = false;  // a line drawn and not ended
};

}  // namespace soro::app
