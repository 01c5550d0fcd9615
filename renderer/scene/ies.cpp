#include "scene/ies.h"

#include "core/color.h"
#include "core/text_file.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace glanz {
namespace {

// ---------------------------------------------------------------- reading

// Text of the file in quotes for a message: at most 60 bytes, control
// characters and bytes past ASCII as \xNN, so that a binary file's bytes do
// not reach the terminal.
std::string shown_text(std::string_view s) {
    std::string q(1, '\'');
    for (const char c : s.substr(0, 60)) {
        const auto b = static_cast<unsigned char>(c);
        if (b >= 0x20 && b < 0x7f) {
            q += c;
        } else {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", b);
            q += hex;
        }
    }
    if (s.size() > 60) q += "...";
    q += '\'';
    return q;
}

std::string trim(std::string_view s) {
    size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return std::string(s.substr(b, e - b));
}

std::string upper_without_spaces(std::string_view s) {
    std::string out;
    for (char ch : s)
        if (!std::isspace(static_cast<unsigned char>(ch))) out += char(std::toupper(static_cast<unsigned char>(ch)));
    return out;
}

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

// Splits into lines at \n, \r\n or a lone \r; drops a UTF-8 byte order mark.
std::vector<std::string_view> split_lines(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    std::vector<std::string_view> lines;
    size_t start = 0;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '\n' && text[i] != '\r') continue;
        lines.push_back(text.substr(start, i - start));
        if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
        start = i + 1;
    }
    if (start < text.size()) lines.push_back(text.substr(start));
    return lines;
}

bool parse_double(std::string_view tok, double& out) {
    if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
    if (tok.empty()) return false;
    const char* end = tok.data() + tok.size();
    auto [ptr, ec] = std::from_chars(tok.data(), end, out);
    return ec == std::errc() && ptr == end && std::isfinite(out);
}

struct Token {
    std::string_view text;
    int line;  // 1-based
};

// Values may be spread over lines at will, separated by spaces or commas.
std::vector<Token> tokenize(std::string_view line, int line_no) {
    std::vector<Token> out;
    size_t i = 0;
    auto is_sep = [](char ch) { return ch == ',' || std::isspace(static_cast<unsigned char>(ch)); };
    while (i < line.size()) {
        while (i < line.size() && is_sep(line[i])) ++i;
        size_t b = i;
        while (i < line.size() && !is_sep(line[i])) ++i;
        if (i > b) out.push_back({line.substr(b, i - b), line_no});
    }
    return out;
}

bool all_numeric(std::string_view line) {
    auto toks = tokenize(line, 0);
    if (toks.empty()) return false;
    double v;
    for (const Token& t : toks)
        if (!parse_double(t.text, v)) return false;
    return true;
}

// The numeric block after the TILT line, read value by value.
class NumberStream {
public:
    NumberStream(const std::string& name, std::vector<Token> tokens, int last_line)
        : name_(name), tokens_(std::move(tokens)), last_line_(last_line) {}

    [[noreturn]] void fail(int line, const std::string& what) const {
        throw InputError(name_ + ":" + std::to_string(line) + ": " + what);
    }

    // The value and the line it is on.
    double number(const std::string& what, int& line) {
        if (pos_ >= tokens_.size())
            fail(last_line_, "file ends early: expected " + what);
        const Token& t = tokens_[pos_++];
        line = t.line;
        double v;
        if (!parse_double(t.text, v))
            fail(t.line, "expected a number for " + what + ", got " + shown_text(t.text));
        return v;
    }
    double number(const std::string& what) {
        int line;
        return number(what, line);
    }
    int whole(const std::string& what, int min_value, int& line) {
        double v = number(what, line);
        if (v != std::floor(v) || v < min_value || v > 1e6)
            fail(line, what + " must be a whole number in [" + std::to_string(min_value) + ", 1000000], got " + fmt(v));
        return int(v);
    }
    int whole(const std::string& what, int min_value) {
        int line;
        return whole(what, min_value, line);
    }
    // At least n values are still to come, or the file ends early: checked
    // before a count sizes anything.
    void need(std::size_t n, const std::string& what) const {
        const std::size_t left = tokens_.size() - pos_;
        if (n > left) fail(last_line_, "file ends early: " + what + ", but only " + std::to_string(left) + " values follow");
    }
    void expect_end(const std::string& counts) const {
        if (pos_ < tokens_.size())
            fail(tokens_[pos_].line, "unexpected value " + shown_text(tokens_[pos_].text) +
                                         " after the last candela value (the counts say " + counts + ")");
    }

private:
    const std::string& name_;
    std::vector<Token> tokens_;
    size_t pos_ = 0;
    int last_line_;
};

std::vector<double> read_increasing(NumberStream& in, int count, const std::string& what, double lo,
                                    double hi, std::vector<int>& lines) {
    std::vector<double> a(count);
    lines.assign(count, 0);
    for (int i = 0; i < count; ++i) {
        a[i] = in.number(what + " " + std::to_string(i + 1) + " of " + std::to_string(count), lines[i]);
        if (a[i] < lo || a[i] > hi)
            in.fail(lines[i], what + " " + fmt(a[i]) + " is out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
        if (i > 0 && !(a[i] > a[i - 1]))
            in.fail(lines[i], what + "s must increase: " + fmt(a[i]) + " follows " + fmt(a[i - 1]));
    }
    return a;
}

IesSymmetry horizontal_symmetry(NumberStream& in, const std::vector<double>& h, const std::vector<int>& lines) {
    const double first = h.front(), last = h.back();
    if (h.size() == 1) {
        if (first != 0) in.fail(lines[0], "a single horizontal angle must be 0, got " + fmt(first));
        return IesSymmetry::single_plane;
    }
    if (first == 90) {
        if (last != 270)
            in.fail(lines.back(), "horizontal angles starting at 90 must end at 270, got " + fmt(last));
        return IesSymmetry::half_90_270;
    }
    if (first != 0)
        in.fail(lines[0], "the first horizontal angle must be 0 (or 90 with the last 270), got " + fmt(first));
    if (last == 90) return IesSymmetry::quadrant;
    if (last == 180) return IesSymmetry::half;
    if (last > 180) return IesSymmetry::full;
    in.fail(lines.back(), "the last horizontal angle must be 0, 90, 180 or in (180, 360], got " + fmt(last));
}

}  // namespace

IesProfile parse_ies(std::string_view text, const std::string& name) {
    IesProfile p;
    p.source = name;
    const std::vector<std::string_view> lines = split_lines(text);
    auto fail = [&](int line, const std::string& what) {
        throw InputError(name + ":" + std::to_string(line) + ": " + what);
    };

    // 1. Header line: which revision. Anything else is a 1986 label line.
    size_t li = 0;
    p.version = IesVersion::lm63_1986;
    if (!lines.empty()) {
        const std::string head = upper_without_spaces(lines[0]);
        if (head == "IESNA91") p.version = IesVersion::lm63_1991;
        else if (head == "IESNA:LM-63-1995") p.version = IesVersion::lm63_1995;
        else if (head == "IESNA:LM-63-2002") p.version = IesVersion::lm63_2002;
        if (p.version != IesVersion::lm63_1986) li = 1;
    }

    // 2. Keyword and label lines, up to TILT=.
    std::string tilt;
    int tilt_line = 0;
    for (; li < lines.size(); ++li) {
        const std::string line = trim(lines[li]);
        const int line_no = int(li) + 1;
        if (upper_without_spaces(line).rfind("TILT=", 0) == 0) {
            tilt = trim(line.substr(line.find('=') + 1));
            tilt_line = line_no;
            ++li;
            break;
        }
        if (!line.empty() && line[0] == '[') {
            const size_t close = line.find(']');
            if (close == std::string::npos) fail(line_no, "keyword line without a closing ']': " + shown_text(line));
            p.keywords.emplace_back(line.substr(1, close - 1), trim(line.substr(close + 1)));
        } else if (all_numeric(line)) {
            // A line of numbers is the numeric block: the TILT line was left out.
            fail(line_no, "missing TILT= line (TILT=NONE or TILT=INCLUDE) before the numeric data");
        }
    }
    if (tilt_line == 0)
        fail(int(lines.size()), "missing TILT= line (TILT=NONE or TILT=INCLUDE): the file ends without one");
    const std::string tilt_upper = upper_without_spaces(tilt);
    if (tilt_upper != "NONE" && tilt_upper != "INCLUDE")
        fail(tilt_line, "TILT=" + shown_text(tilt) + " names an external tilt file, which is not supported; use TILT=NONE, "
                        "or TILT=INCLUDE with the tilt data in this file");

    std::vector<Token> tokens;
    int last_line = tilt_line;
    for (; li < lines.size(); ++li) {
        auto t = tokenize(lines[li], int(li) + 1);
        if (!t.empty()) last_line = int(li) + 1;
        tokens.insert(tokens.end(), t.begin(), t.end());
    }
    NumberStream in(name, std::move(tokens), last_line);

    // 3. Tilt block: read and checked, not applied (see the header).
    if (tilt_upper == "INCLUDE") {
        p.tilt_included = true;
        int line;
        p.tilt_lamp_geometry = in.whole("the TILT lamp-to-luminaire geometry", 1, line);
        if (p.tilt_lamp_geometry > 3)
            in.fail(line, "the TILT lamp-to-luminaire geometry must be 1, 2 or 3, got " +
                              std::to_string(p.tilt_lamp_geometry));
        const int n = in.whole("the number of TILT angles", 0, line);
        // An angle and a factor each, there before anything is sized by the count.
        in.need(2 * std::size_t(n), "the number of TILT angles is " + std::to_string(n) + ", an angle and a factor each");
        std::vector<int> angle_lines;
        p.tilt_angles = read_increasing(in, n, "TILT angle", 0, 180, angle_lines);
        for (int i = 0; i < n; ++i) {
            double f = in.number("TILT multiplying factor " + std::to_string(i + 1) + " of " + std::to_string(n), line);
            if (f < 0) in.fail(line, "TILT multiplying factor " + fmt(f) + " is negative");
            p.tilt_factors.push_back(f);
        }
    }

    // 4. Lamp, unit and luminaire fields.
    int line;
    p.lamp_count = in.whole("the number of lamps", 1);
    p.lumens_per_lamp = in.number("the lumens per lamp", line);
    if (!(p.lumens_per_lamp > 0) && p.lumens_per_lamp != -1)
        in.fail(line, "lumens per lamp must be positive, or -1 for absolute photometry, got " + fmt(p.lumens_per_lamp));
    p.candela_multiplier = in.number("the candela multiplier", line);
    if (!(p.candela_multiplier > 0))
        in.fail(line, "the candela multiplier must be positive, got " + fmt(p.candela_multiplier));
    int counts_line;
    const int nv = in.whole("the number of vertical angles", 2, counts_line);
    const int nh = in.whole("the number of horizontal angles", 1);
    // The counts size the table: the product is checked against the limit
    // here, and against the values the file holds before the table is made.
    const std::size_t values = std::size_t(nv) * std::size_t(nh);
    if (values > max_ies_values)
        in.fail(counts_line, "the counts say " + std::to_string(nv) + " vertical x " + std::to_string(nh) +
                                 " horizontal angles = " + std::to_string(values) +
                                 " candela values, more than the limit of " + std::to_string(max_ies_values));
    in.need(8 + std::size_t(nv) + std::size_t(nh), "the counts (line " + std::to_string(counts_line) + ") say " +
                                                       std::to_string(nv) + " vertical and " + std::to_string(nh) +
                                                       " horizontal angles after 8 more fields");
    p.photometric_type = in.whole("the photometric type", 1, line);
    if (p.photometric_type == 2 || p.photometric_type == 3)
        in.fail(line, std::string("photometric type ") + (p.photometric_type == 2 ? "B (2)" : "A (3)") +
                          " is not supported: only type C (1) files are read");
    if (p.photometric_type != 1)
        in.fail(line, "the photometric type must be 1 (C), 2 (B) or 3 (A), got " + std::to_string(p.photometric_type));
    p.units_type = in.whole("the units type", 1, line);
    if (p.units_type > 2) in.fail(line, "the units type must be 1 (feet) or 2 (metres), got " + std::to_string(p.units_type));
    p.width = in.number("the luminous width");
    p.length = in.number("the luminous length");
    p.height = in.number("the luminous height");
    p.ballast_factor = in.number("the ballast factor", line);
    if (!(p.ballast_factor > 0)) in.fail(line, "the ballast factor must be positive, got " + fmt(p.ballast_factor));
    p.ballast_lamp_factor = in.number("the ballast-lamp photometric factor", line);
    if (!(p.ballast_lamp_factor > 0))
        in.fail(line, "the ballast-lamp photometric factor must be positive, got " + fmt(p.ballast_lamp_factor));
    p.input_watts = in.number("the input watts");

    // 5. Angles, then candela, horizontal-major.
    std::vector<int> v_lines, h_lines;
    p.vertical_deg = read_increasing(in, nv, "vertical angle", 0, 180, v_lines);
    p.horizontal_deg = read_increasing(in, nh, "horizontal angle", 0, 360, h_lines);
    p.symmetry = horizontal_symmetry(in, p.horizontal_deg, h_lines);

    const double factor = p.candela_multiplier * p.ballast_factor * p.ballast_lamp_factor;
    in.need(values, "the counts (line " + std::to_string(counts_line) + ") say " + std::to_string(nv) + " vertical x " +
                        std::to_string(nh) + " horizontal angles, " + std::to_string(values) + " candela values");
    p.candela.resize(values);
    for (int h = 0; h < nh; ++h) {
        for (int v = 0; v < nv; ++v) {
            const std::string where = "horizontal angle " + fmt(p.horizontal_deg[h]) + ", vertical angle " +
                                      fmt(p.vertical_deg[v]);
            const double cd = in.number("the candela value at " + where, line);
            if (cd < 0) in.fail(line, "candela value " + fmt(cd) + " at " + where + " is negative");
            if (!(cd * factor <= max_color_channel))
                in.fail(line, "candela value " + fmt(cd) + " at " + where +
                                  (cd > max_color_channel ? "" : " times the factors " + fmt(factor)) + " exceeds 3e38");
            p.candela[size_t(h) * nv + v] = cd * factor;
        }
    }
    in.expect_end(std::to_string(nv) + " vertical x " + std::to_string(nh) + " horizontal angles");
    return p;
}

IesProfile load_ies(const std::string& path) {
    return parse_ies(read_text_file(path, "IES file"), path);
}

// ---------------------------------------------------------------- evaluation

namespace {

// Places x in the increasing nodes a[0..n-1] (a[0] <= x <= a[n-1], n >= 2):
// interval j in [0, n-2] and weight t in [0, 1]. At a node t is exactly 0, or
// exactly 1 at the last one, so the interpolation returns the entry itself.
void locate(const double* a, int n, double x, int& j, double& t) {
    j = int(std::upper_bound(a, a + n, x) - a) - 1;
    j = std::clamp(j, 0, n - 2);
    t = (x - a[j]) / (a[j + 1] - a[j]);
}

// Cubic Hermite on [x0, x1] of width h; m0, m1 are slopes. Written as p0 plus
// corrections (h00 = 1 - h01), so that equal values with zero slopes give p0
// bit for bit; t = 0 gives p0 and t = 1 gives p1 exactly.
double hermite(double p0, double p1, double m0, double m1, double h, double t) {
    if (t == 1) return p1;
    const double t2 = t * t, t3 = t2 * t;
    const double h01 = -2 * t3 + 3 * t2, h10 = t3 - 2 * t2 + t, h11 = t3 - t2;
    return p0 + h01 * (p1 - p0) + h * (h10 * m0 + h11 * m1);
}

struct CNode {
    double angle;
    int column;
};

// The horizontal axis after folding by symmetry: the C range the table covers
// (0..90, 0..180, 90..270 or 0..360), with nodes beyond both ends taken from
// the mirrored or wrapped entries.
struct FoldedC {
    const std::vector<double>& a;
    bool periodic;  // full: the last node is a[0] + 360
    int count;      // nodes inside the range

    explicit FoldedC(const IesProfile& p)
        : a(p.horizontal_deg), periodic(p.symmetry == IesSymmetry::full),
          count(int(a.size()) + (periodic && a.back() < 360 ? 1 : 0)) {}

    CNode node(int k) const {
        if (k >= 0 && k < count) {
            if (k < int(a.size())) return {a[k], k};
            return {a[0] + 360, 0};  // the 360 end of a table that stops short of it
        }
        if (periodic) {
            if (k < 0) { CNode m = node(count - 2); return {m.angle - 360, m.column}; }
            CNode m = node(1);
            return {m.angle + 360, m.column};
        }
        if (k < 0) { CNode m = node(1); return {2 * a[0] - m.angle, m.column}; }
        CNode m = node(count - 2);
        return {2 * node(count - 1).angle - m.angle, m.column};
    }

    // Brings c (already in [0, 360)) into the covered range by the symmetry.
    static double fold(IesSymmetry s, double c) {
        switch (s) {
        case IesSymmetry::quadrant:
            if (c > 270) return 360 - c;
            if (c > 180) return c - 180;
            if (c > 90) return 180 - c;
            return c;
        case IesSymmetry::half: return c > 180 ? 360 - c : c;
        case IesSymmetry::half_90_270:
            if (c < 90) return 180 - c;
            if (c > 270) return 540 - c;
            return c;
        default: return c;
        }
    }

    void locate_c(double c, int& i, double& t) const {
        if (count > int(a.size()) && c >= a.back()) {
            i = count - 2;
            t = (c - a.back()) / (a[0] + 360 - a.back());
            return;
        }
        locate(a.data(), int(a.size()), c, i, t);
    }
};

double wrap360(double c) {
    c = std::fmod(c, 360.0);
    if (c < 0) c += 360;
    if (c >= 360) c -= 360;  // -tiny + 360 rounds to 360
    return c;
}

// Interpolation along γ in one column of the table.
double eval_column(const IesProfile& p, int column, int j, double u, IesInterpolation interp) {
    const int nv = int(p.vertical_deg.size());
    const double* col = p.candela.data() + size_t(column) * nv;
    const double* g = p.vertical_deg.data();
    // std::lerp is exact at 0 and 1 and returns a for lerp(a, a, t): a constant
    // table stays constant between its entries.
    if (interp == IesInterpolation::bilinear) return std::lerp(col[j], col[j + 1], u);
    const double h = g[j + 1] - g[j];
    const double secant = (col[j + 1] - col[j]) / h;
    const double m0 = j > 0 ? (col[j + 1] - col[j - 1]) / (g[j + 1] - g[j - 1]) : secant;
    const double m1 = j + 2 < nv ? (col[j + 2] - col[j]) / (g[j + 2] - g[j]) : secant;
    return hermite(col[j], col[j + 1], m0, m1, h, u);
}

}  // namespace

double eval_ies(const IesProfile& p, double gamma_deg, double c_deg, IesInterpolation interp) {
    const int nv = int(p.vertical_deg.size());
    if (nv < 2 || p.candela.size() != size_t(nv) * p.horizontal_deg.size()) return 0;
    if (!(gamma_deg >= p.vertical_deg.front() && gamma_deg <= p.vertical_deg.back())) return 0;
    int j;
    double u;
    locate(p.vertical_deg.data(), nv, gamma_deg, j, u);

    double value;
    if (p.symmetry == IesSymmetry::single_plane) {
        value = eval_column(p, 0, j, u, interp);
    } else {
        const FoldedC axis(p);
        const double c = FoldedC::fold(p.symmetry, std::isfinite(c_deg) ? wrap360(c_deg) : 0.0);
        int i;
        double t;
        axis.locate_c(c, i, t);
        const CNode n0 = axis.node(i), n1 = axis.node(i + 1);
        const double v0 = eval_column(p, n0.column, j, u, interp);
        const double v1 = eval_column(p, n1.column, j, u, interp);
        if (interp == IesInterpolation::bilinear) {
            value = std::lerp(v0, v1, t);
        } else {
            const CNode nm = axis.node(i - 1), n2 = axis.node(i + 2);
            const double vm = eval_column(p, nm.column, j, u, interp);
            const double v2 = eval_column(p, n2.column, j, u, interp);
            const double m0 = (v1 - vm) / (n1.angle - nm.angle);
            const double m1 = (v2 - v0) / (n2.angle - n0.angle);
            value = hermite(v0, v1, m0, m1, n1.angle - n0.angle, t);
        }
    }
    return std::max(value, 0.0);
}

// ---------------------------------------------------------------- lamp frame

namespace {

// c0 without its nadir component, normalised; a fallback when it has none.
dvec3 c0_axis(const dvec3& n, const dvec3& c0) {
    dvec3 u = c0 - glm::dot(c0, n) * n;
    const double len = glm::length(u);
    if (len > 1e-9 * glm::length(c0) && std::isfinite(len)) return u / len;
    u = std::abs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    return glm::normalize(u - glm::dot(u, n) * n);
}

dvec3 nadir_axis(const dvec3& nadir) {
    const double len = glm::length(nadir);
    return len > 0 && std::isfinite(len) ? nadir / len : dvec3(0, -1, 0);
}

}  // namespace

IesAngles ies_angles(const dvec3& nadir, const dvec3& c0, const dvec3& dir) {
    const dvec3 n = nadir_axis(nadir);
    const dvec3 e0 = c0_axis(n, c0);
    const dvec3 e90 = glm::cross(e0, n);  // counter-clockwise of e0 seen from above
    const double x = glm::dot(dir, e0), y = glm::dot(dir, e90), z = glm::dot(dir, n);
    constexpr double deg = 180.0 / 3.14159265358979323846;
    IesAngles out;
    out.gamma_deg = std::atan2(std::sqrt(x * x + y * y), z) * deg;
    out.c_deg = wrap360(std::atan2(y, x) * deg);
    if (!std::isfinite(out.gamma_deg) || !std::isfinite(out.c_deg)) out = {};
    return out;
}

bool ies_frame_valid(const dvec3& nadir, const dvec3& c0) {
    const double ln = glm::length(nadir), lc = glm::length(c0);
    if (!(ln > 0 && lc > 0 && std::isfinite(ln) && std::isfinite(lc))) return false;
    const dvec3 n = nadir / ln;
    return glm::length(c0 - glm::dot(c0, n) * n) > 1e-6 * lc;
}

// ---------------------------------------------------------------- flux

namespace {

constexpr double pi_d = 3.14159265358979323846;

// 5-point Gauss-Legendre on [-1, 1].
constexpr double gl_x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                            0.9061798459386640};
constexpr double gl_w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                            0.2369268850561891};

}  // namespace

double total_lumens(const IesProfile& p, IesInterpolation interp) {
    const auto& g = p.vertical_deg;
    if (g.size() < 2 || p.candela.size() != g.size() * p.horizontal_deg.size()) return 0;
    const double rad = pi_d / 180;

    // ∫ I(γ, c) sin γ dγ over the vertical range, γ in radians.
    auto gamma_integral = [&](double c) {
        double sum = 0;
        for (size_t j = 0; j + 1 < g.size(); ++j) {
            // Panels of at most 10 degrees: sin γ is then resolved to rounding.
            const int parts = std::max(1, int(std::ceil((g[j + 1] - g[j]) / 10)));
            const double width = (g[j + 1] - g[j]) / parts;
            for (int q = 0; q < parts; ++q) {
                const double lo = g[j] + q * width, hi = q + 1 == parts ? g[j + 1] : lo + width;
                const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
                for (int k = 0; k < 5; ++k) {
                    const double gamma = mid + half * gl_x[k];
                    sum += gl_w[k] * half * rad * eval_ies(p, gamma, c, interp) * std::sin(gamma * rad);
                }
            }
        }
        return sum;
    };
    if (p.symmetry == IesSymmetry::single_plane) return 2 * pi_d * gamma_integral(0);

    // Over the folded C range, times the number of copies the symmetry makes.
    const FoldedC axis(p);
    double sum = 0;
    for (int i = 0; i + 1 < axis.count; ++i) {
        const double c0 = axis.node(i).angle, c1 = axis.node(i + 1).angle;
        const double mid = 0.5 * (c0 + c1), half = 0.5 * (c1 - c0);
        for (int k = 0; k < 5; ++k) sum += gl_w[k] * half * rad * gamma_integral(mid + half * gl_x[k]);
    }
    const double copies = p.symmetry == IesSymmetry::quadrant ? 4 : p.symmetry == IesSymmetry::full ? 1 : 2;
    return copies * sum;
}

double stated_lumens(const IesProfile& p) {
    return p.lumens_per_lamp > 0 ? p.lamp_count * p.lumens_per_lamp : -1;
}

// ---------------------------------------------------------------- summary

const char* to_string(IesSymmetry s) {
    switch (s) {
    case IesSymmetry::single_plane: return "single plane (rotationally symmetric)";
    case IesSymmetry::quadrant: return "quadrant (0-90)";
    case IesSymmetry::half: return "half (mirrored about the 0-180 plane)";
    case IesSymmetry::half_90_270: return "half (mirrored about the 90-270 plane)";
    case IesSymmetry::full: return "none (full 0-360)";
    }
    return "?";
}

const char* to_string(IesVersion v) {
    switch (v) {
    case IesVersion::lm63_1986: return "LM-63-1986";
    case IesVersion::lm63_1991: return "LM-63-1991";
    case IesVersion::lm63_1995: return "LM-63-1995";
    case IesVersion::lm63_2002: return "LM-63-2002";
    }
    return "?";
}

std::string ies_summary(const IesProfile& p) {
    const size_t nv = p.vertical_deg.size(), nh = p.horizontal_deg.size();
    std::ostringstream s;
    s << p.source << ": IES " << to_string(p.version) << ", photometric type C\n";
    s << "  symmetry: " << to_string(p.symmetry) << "\n";
    if (nv == 0 || nh == 0 || p.candela.size() != nv * nh) return s.str() + "  (no table)\n";
    s << "  vertical angles: " << nv << ", " << fmt(p.vertical_deg.front()) << ".." << fmt(p.vertical_deg.back())
      << " deg; horizontal angles: " << nh << ", " << fmt(p.horizontal_deg.front()) << ".."
      << fmt(p.horizontal_deg.back()) << " deg\n";
    const size_t peak = size_t(std::max_element(p.candela.begin(), p.candela.end()) - p.candela.begin());
    s << "  peak: " << fmt(p.candela[peak]) << " cd at gamma " << fmt(p.vertical_deg[peak % nv]) << " deg, C "
      << fmt(p.horizontal_deg[peak / nv]) << " deg\n";
    s << "  factors applied: candela multiplier " << fmt(p.candela_multiplier) << ", ballast "
      << fmt(p.ballast_factor) << ", ballast-lamp " << fmt(p.ballast_lamp_factor)
      << (p.tilt_included ? "; TILT=INCLUDE read, not applied" : "") << "\n";
    const double flux = total_lumens(p);
    s << "  flux: " << fmt(flux) << " lm by integration; ";
    const double stated = stated_lumens(p);
    if (stated > 0) {
        char pct[32];
        std::snprintf(pct, sizeof pct, "%.1f", 100 * flux / stated);
        s << "file states " << p.lamp_count << " x " << fmt(p.lumens_per_lamp) << " = " << fmt(stated)
          << " lamp lm (" << pct << " %)\n";
    } else {
        s << "absolute photometry, no lamp lumens stated\n";
    }
    return s.str();
}

}  // namespace glanz
