// The progress bar's line and its estimate of the time left, as pure
// functions: the width for a terminal, the bar's share, the ETA's rate; and
// the bar itself on a pseudo-terminal.
#include "render/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <pty.h>
#include <thread>
#include <unistd.h>

using namespace glanz;

namespace {

int count(const std::string& s, char c) { return int(std::count(s.begin(), s.end(), c)); }

}  // namespace

// One line, exactly one column short of the terminal (a terminal may wrap
// at its last column), the bar's cells filled in proportion.
TEST(Progress, LineFitsTheTerminalWidth) {
    for (const int columns : {40, 80, 200}) {
        for (const double f : {0.0, 0.28, 0.5, 1.0}) {
            const std::string line = format_progress(f, 12.3, 31.0, columns);
            EXPECT_EQ(int(line.size()), columns - 1) << columns << " " << f << ": \"" << line << "\"";
            EXPECT_EQ(count(line, '\n') + count(line, '\r'), 0);
            ASSERT_EQ(line.front(), '[') << line;
            const int cells = int(line.find(']')) - 1;
            EXPECT_EQ(cells, count(line, '#') + count(line, '-'));
            EXPECT_GE(cells, 10);
            EXPECT_EQ(count(line, '#'), int(std::lround(f * cells))) << line;
            EXPECT_NE(line.find(std::to_string(int(std::lround(f * 100))) + "%"), std::string::npos) << line;
            EXPECT_NE(line.find("12.3s, 31.0s left"), std::string::npos) << line;
        }
    }
    // Wider terminals get a longer bar and the same text.
    const std::string a = format_progress(0.5, 1, 2, 80), b = format_progress(0.5, 1, 2, 200);
    EXPECT_EQ(b.find(']') - a.find(']'), 120u);
    // Too narrow for 10 cells: the text alone, within the minimum width of 20.
    const std::string narrow = format_progress(0.5, 1234.5, 4000, 10);
    EXPECT_EQ(narrow.size(), 19u);
    EXPECT_EQ(narrow.find('['), std::string::npos);
    EXPECT_EQ(narrow.substr(0, 6), "  50% ");
    // Without an estimate, no "left".
    EXPECT_EQ(format_progress(0.1, 2, std::nullopt, 80).find("left"), std::string::npos);
    EXPECT_NE(format_progress(0.1, 125, 7300, 80).find("2m05s, 2h01m left"), std::string::npos);
}

// A render whose first 10 % came in 2 s (cheap tiles, or tiles done before
// the bar started) and the rest at 1 % a second: at 38 %, after 30 s, 62 s
// are left. The extrapolation from the start says 30·0.62/0.38 = 48.9 s;
// the measured rate gives 62 s to rounding.
TEST(Progress, EtaComesFromTheRecentRate) {
    EtaEstimator eta(5.0);
    EXPECT_FALSE(eta.remaining());
    eta.add(1.0, 0.05);
    EXPECT_FALSE(eta.remaining());  // one update: no rate yet
    eta.add(2.0, 0.10);
    for (int k = 1; k <= 280; ++k) eta.add(2.0 + 0.1 * k, 0.10 + 0.001 * k);
    ASSERT_TRUE(eta.remaining());
    // The early rate (5 %/s) decays as exp(−28/5) = 0.0037 of its excess:
    // the rate is 0.01 + 0.04·exp(−5.6) per second.
    const double rate = 0.01 + 0.04 * std::exp(-28.0 / 5.0);
    EXPECT_NEAR(*eta.remaining(), 0.62 / rate, 1e-9 * 62);
    EXPECT_NEAR(*eta.remaining(), 62, 62 * 0.02);
    const double linear = 30 * 0.62 / 0.38;
    EXPECT_GT(std::abs(linear - 62), 10.0);
}

// After a change of rate the estimate follows it with the time constant:
// the excess of the old rate decays as exp(−T/tau), whatever the intervals
// (the product of the weights exp(−dt/tau) is exp(−T/tau)).
TEST(Progress, EtaFollowsAChangeOfRateWithItsTimeConstant) {
    EtaEstimator eta(4.0);
    double t = 0, f = 0;
    eta.add(t, f);
    const double steps[] = {0.1, 0.25, 0.05, 0.4};  // uneven intervals
    for (int k = 0; k < 40; ++k) {
        const double dt = steps[k % 4];
        t += dt;
        f += 0.02 * dt;
        eta.add(t, f);
    }
    EXPECT_NEAR(*eta.remaining(), (1 - f) / 0.02, 1e-9 * (1 - f) / 0.02);
    const double t_switch = t;
    for (int k = 0; k < 60; ++k) {
        const double dt = steps[(k + 1) % 4];
        t += dt;
        f += 0.005 * dt;
        eta.add(t, f);
    }
    const double rate = 0.005 + 0.015 * std::exp(-(t - t_switch) / 4.0);
    EXPECT_NEAR(*eta.remaining(), (1 - f) / rate, 1e-9 * (1 - f) / rate);
    // Updates without time or progress change nothing.
    const double before = *eta.remaining();
    eta.add(t, f);
    eta.add(t + 1, f);
    EXPECT_EQ(*eta.remaining(), before);
}

// The end is drawn every time it is asked for, even while another thread is
// drawing (which once made it skip the call: a bar could stop at 99 %).
// stderr is a pseudo-terminal here, read by a thread of its own.
TEST(Progress, TheEndIsDrawnWhileAnotherThreadUpdates) {
    int master = -1, slave = -1;
    ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
    std::string out;
    std::thread reader([&] {
        char buf[4096];
        for (;;) {
            const ssize_t r = ::read(master, buf, sizeof buf);
            if (r <= 0) break;
            out.append(buf, std::size_t(r));
        }
    });
    const int saved = ::dup(2);
    ::dup2(slave, 2);
    constexpr int ends = 2000;
    {
        ProgressBar bar(true);
        std::this_thread::sleep_for(std::chrono::milliseconds(1050));  // it draws after the first second
        std::atomic<bool> stop{false};
        std::thread other([&] {
            while (!stop) bar.update(0.5);
        });
        for (int k = 0; k < ends; ++k) bar.update(1.0);
        stop = true;
        other.join();
    }
    ::dup2(saved, 2);
    ::close(saved);
    ::close(slave);
    reader.join();
    ::close(master);
    int drawn = 0;
    for (std::size_t at = out.find("100%"); at != std::string::npos; at = out.find("100%", at + 1)) ++drawn;
    EXPECT_EQ(drawn, ends);
}
