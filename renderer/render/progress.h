#pragma once
// A progress bar on stderr for renders that take more than about a second.
// Silent when stderr is not a terminal or when asked to be quiet.
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>

namespace glanz {

// The time left from the rate of the recent work: an exponentially weighted
// average of the rate between updates, with a time constant of `tau`
// seconds. The rate of a render changes as it goes (the first tiles wait
// for the setup, tiles differ in cost), so the extrapolation from the
// start, elapsed · (1 − f) / f, can be off by several times.
class EtaEstimator {
public:
    explicit EtaEstimator(double tau = 5.0) : tau_(tau) {}
    // Elapsed seconds and the fraction done, both non-decreasing.
    void add(double t, double fraction);
    // Seconds left; none before two updates with progress between them.
    std::optional<double> remaining() const;

private:
    double tau_;
    double last_t_ = 0, last_fraction_ = 0;
    bool started_ = false;
    std::optional<double> rate_;  // fraction per second
};

// One line of the bar, exactly max(columns, 20) − 1 characters wide so that
// it never wraps (a terminal may wrap at its last column): the bar if there
// is room for 10 of its cells, the percentage, the elapsed time and the
// time left if known.
std::string format_progress(double fraction, double elapsed, std::optional<double> remaining, int columns);

// The width of the terminal on stderr (TIOCGWINSZ), else $COLUMNS, else 80.
int terminal_columns();

class ProgressBar {
public:
    explicit ProgressBar(bool enabled);
    ~ProgressBar();
    // Thread-safe; draws at most ten times a second (but always a fraction
    // of 1, the end), and only after the first second.
    void update(double fraction);
    // Ends the bar's line, if one was drawn.
    void finish();

private:
    using Clock = std::chrono::steady_clock;
    bool enabled_;
    Clock::time_point start_;
    std::mutex mutex_;
    double last_draw_ = -1;
    EtaEstimator eta_;
    std::atomic<bool> drawn_{false};
};

}  // namespace glanz
