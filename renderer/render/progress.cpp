#include "render/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sys/ioctl.h>
#include <unistd.h>

namespace glanz {

void EtaEstimator::add(double t, double fraction) {
    if (!started_) {
        started_ = true;
    } else if (t > last_t_ && fraction > last_fraction_) {
        const double dt = t - last_t_, rate = (fraction - last_fraction_) / dt;
        // A longer interval weighs more: the weight of an old rate decays as exp(−age/tau).
        const double w = 1 - std::exp(-dt / tau_);
        rate_ = rate_ ? *rate_ + w * (rate - *rate_) : rate;
    } else {
        return;  // no time or no work between the two: wait for both
    }
    last_t_ = t;
    last_fraction_ = fraction;
}

std::optional<double> EtaEstimator::remaining() const {
    if (!rate_ || !(*rate_ > 0)) return std::nullopt;
    return std::max(0.0, 1 - last_fraction_) / *rate_;
}

namespace {

std::string format_seconds(double s) {
    char buf[32];
    if (s < 60) std::snprintf(buf, sizeof buf, "%.1fs", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(std::min(s, 3.6e8) / 3600), int(s / 60) % 60);
    return buf;
}

}  // namespace

std::string format_progress(double fraction, double elapsed, std::optional<double> remaining, int columns) {
    const int width = std::max(columns, 20) - 1;
    fraction = std::clamp(fraction, 0.0, 1.0);
    char buf[96];
    std::snprintf(buf, sizeof buf, " %3d%%  %s%s%s%s", int(fraction * 100 + 0.5), format_seconds(elapsed).c_str(),
                  remaining ? ", " : "", remaining ? format_seconds(*remaining).c_str() : "", remaining ? " left" : "");
    const std::string text = buf;
    std::string line;
    const int cells = width - int(text.size()) - 2;  // the brackets
    if (cells >= 10) {
        const int filled = int(fraction * cells + 0.5);
        line.assign(std::size_t(cells) + 2, '-');
        line.front() = '[';
        line.back() = ']';
        std::fill_n(line.begin() + 1, filled, '#');
    }
    line += text;
    line.resize(width, ' ');  // cut, or padded to overwrite a longer line before it
    return line;
}

int terminal_columns() {
    winsize ws{};
    if (::ioctl(2, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
    if (const char* c = std::getenv("COLUMNS")) {
        const int n = std::atoi(c);
        if (n > 0) return n;
    }
    return 80;
}

ProgressBar::ProgressBar(bool enabled) : enabled_(enabled && ::isatty(2)), start_(Clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction) {
    if (!enabled_) return;
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    if (t < 1.0) return;
    // The end is drawn whatever the rate, and waits for a thread that is
    // drawing: the bar's last line says 100 %. Other updates skip a busy bar.
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    if (fraction >= 1) lock.lock();
    else if (!lock.try_lock() || t - last_draw_ < 0.1) return;
    last_draw_ = t;
    eta_.add(t, fraction);
    std::fprintf(stderr, "\r%s", format_progress(fraction, t, eta_.remaining(), terminal_columns()).c_str());
    std::fflush(stderr);
    drawn_ = true;
}

void ProgressBar::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_.exchange(false)) std::fputc('\n', stderr);
    enabled_ = false;
}

}  // namespace glanz
