#include "scene/json_fields.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace glanz {

std::string join_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
}

std::string index_path(const std::string& parent, std::size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

namespace {
thread_local const ValueOrigins* current_origins = nullptr;
}

ValueOrigins::ValueOrigins(std::vector<ValueOrigin> origins) : origins_(std::move(origins)), outer_(current_origins) {
    current_origins = this;
}

ValueOrigins::~ValueOrigins() { current_origins = outer_; }

const std::vector<ValueOrigin>& ValueOrigins::current() {
    static const std::vector<ValueOrigin> none;
    return current_origins ? current_origins->origins_ : none;
}

const ValueOrigin* ValueOrigins::of(const std::string& path) { return origin_of(current(), path); }

std::string Field::where() const { return value_place(ValueOrigins::current(), file, path); }

void Field::fail(const std::string& what) const { throw FieldError(where() + ": " + what, file, path); }

void Field::fail_with(const std::vector<std::string>& others, const std::string& what) const {
    throw FieldError(value_place(ValueOrigins::current(), file, path, others) + ": " + what, file, path);
}

std::string Field::shown() const {
    std::string s = value.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
}

double Field::number() const {
    if (!value.is_number()) fail("must be a number, got " + shown());
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail("must be finite, got " + shown());
    return x;
}

namespace {

// "must be in [lo, hi], got X" (or "(lo, hi]").
std::string range_message(double lo, double hi, bool lo_open, const std::string& got) {
    std::ostringstream os;
    os << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "], got " << got;
    return os.str();
}

}  // namespace

double Field::number(double lo, double hi, bool lo_open) const {
    const double x = number();
    if (x < lo || x > hi || (lo_open && x == lo)) fail(range_message(lo, hi, lo_open, shown()));
    return x;
}

float Field::single(double lo, double hi, bool lo_open) const {
    const float f = float(number(lo, hi, lo_open));
    if (lo_open && !(double(f) > lo)) fail(range_message(lo, hi, lo_open, shown_as(f)));
    return f;
}

std::string Field::shown_as(float held) const {
    if (!value.is_number() || double(held) == value.get<double>()) return shown();
    std::ostringstream os;
    os << shown() << ", which is " << std::setprecision(9) << held << " in single precision, as the scene holds it";
    return os.str();
}

int Field::integer(long lo, long hi) const {
    if (!value.is_number_integer() && !(value.is_number_float() && std::isfinite(value.get<double>()) &&
                                        std::floor(value.get<double>()) == value.get<double>()))
        fail("must be an integer, got " + shown());
    const double x = value.get<double>();
    if (x < double(lo) || x > double(hi))
        fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + shown());
    return static_cast<int>(x);
}

std::uint64_t Field::whole_number() const {
    // An integer literal is read as one: as a double, 2^53 + 1 would round to 2^53.
    constexpr std::uint64_t max = std::uint64_t(1) << 53;
    if (value.is_number_unsigned() && value.get<std::uint64_t>() <= max) return value.get<std::uint64_t>();
    const double x = value.is_number_float() ? value.get<double>() : -1.0;
    if (!(x >= 0 && x <= double(max) && std::floor(x) == x))
        fail("must be an integer in [0, 9007199254740992], got " + shown());
    return std::uint64_t(x);
}

bool Field::boolean() const {
    if (!value.is_boolean()) fail("must be true or false, got " + shown());
    return value.get<bool>();
}

std::string Field::string() const {
    if (!value.is_string()) fail("must be a string, got " + shown());
    return value.get<std::string>();
}

vec3 Field::vector() const {
    if (!value.is_array() || value.size() != 3) fail("must be an array of 3 numbers, got " + shown());
    vec3 v;
    for (int i = 0; i < 3; ++i) {
        const double x = Field{value[i], index_path(path, i), file}.number();
        if (std::abs(x) > max_coordinate) fail("magnitude must not exceed 1e15, got " + shown());
        v[i] = static_cast<float>(x);
    }
    return v;
}

vec3 Field::direction() const {
    const vec3 n = normalize_or(vector(), vec3(0.f));
    if (n != vec3(0.f)) return n;
    // Where the float's squared length underflows ([1e-30, -1e-30, 0]): the
    // JSON's doubles scaled by their largest component, then normalised.
    glm::dvec3 v(value[0].get<double>(), value[1].get<double>(), value[2].get<double>());
    const double most = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(most > 0.0)) fail("must be a non-zero direction, got " + shown());
    v /= most;
    return vec3(v / glm::length(v));
}

Color Field::color() const {
    if (value.is_number()) {
        const double x = number();
        if (x < 0 || x > max_color_channel) fail("must be a colour in [0, 3e38], got " + shown());
        return Color(static_cast<float>(x));
    }
    if (!value.is_array() || value.size() != 3) fail("must be a number or an array of 3 numbers, got " + shown());
    float c[3];
    for (int i = 0; i < 3; ++i) {
        const double x = Field{value[i], index_path(path, i), file}.number();
        if (x < 0 || x > max_color_channel) fail("must be a colour with channels in [0, 3e38], got " + shown());
        c[i] = static_cast<float>(x);
    }
    return {c[0], c[1], c[2]};
}

int Field::choice(std::initializer_list<std::string_view> names) const {
    return choice(std::span<const std::string_view>(names.begin(), names.size()));
}

int Field::choice(std::span<const std::string_view> names) const {
    std::string options;
    int i = 0;
    if (value.is_string())
        for (std::string_view n : names) {
            if (value.get<std::string>() == n) return i;
            ++i;
        }
    for (std::string_view n : names) options += (options.empty() ? "" : ", ") + std::string(n);
    fail("must be one of " + options + ", got " + shown());
}

Object::Object(const Field& f) : j_(f.value), path_(f.path), file_(f.file) {
    if (!j_.is_object()) f.fail("must be an object, got " + f.shown());
}

Field Object::operator[](const std::string& key) {
    if (!j_.contains(key)) Field{j_, path_, file_}.fail("missing required key \"" + key + "\"");
    used_.insert(key);
    asked_.insert(key);
    return Field{j_.at(key), join_path(path_, key), file_};
}

void Object::fail_on(std::initializer_list<std::string_view> keys, const std::string& what) const {
    std::vector<std::string> paths;
    for (std::string_view k : keys) paths.push_back(join_path(path_, std::string(k)));
    self().fail_with(paths, what);
}

void Object::finish() const {
    for (const auto& [key, v] : j_.items()) {
        if (used_.count(key)) continue;
        std::string known;
        for (const std::string& k : asked_) known += (known.empty() ? "" : ", ") + k;
        Field{v, join_path(path_, key), file_}.fail("unknown key (expected one of: " + known + ")");
    }
}

}  // namespace glanz
