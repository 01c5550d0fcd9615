#pragma once
// Strict reading of JSON scene values.
//
// Every value is read through a Field, which knows its file and its path
// ("lights[2].cutoff"), so every error names both. An Object remembers
// which keys were read; finish() rejects the rest, so a typo never passes.
#include "core/color.h"
#include "core/error.h"
#include "core/math.h"
#include "scene/value_origin.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <initializer_list>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glanz {

using Json = nlohmann::json;

// Largest coordinate accepted anywhere: Embree rejects rays at |x| ≥ 1.844e18,
// and a scene needs headroom for transforms and light distances.
constexpr double max_coordinate = 1e15;

// An error that Field::fail raised: it names its place already.
struct FieldError : InputError {
    using InputError::InputError;
};

// The origins of the values read on this thread while it lives (the loader
// holds one per scene). Kept beside the Fields rather than in them, so that
// every Field made anywhere in the loader reports its origin.
class ValueOrigins {
public:
    explicit ValueOrigins(std::vector<ValueOrigin> origins);
    ~ValueOrigins();
    ValueOrigins(const ValueOrigins&) = delete;
    ValueOrigins& operator=(const ValueOrigins&) = delete;
    // The option that set `path` or a value that contains it (the most
    // specific, then the last given); null when the file did.
    static const ValueOrigin* of(const std::string& path);
    static const std::vector<ValueOrigin>& current();  // empty outside a loader

private:
    std::vector<ValueOrigin> origins_;
    const ValueOrigins* outer_;
};

struct Field {
    const Json& value;
    std::string path;
    const std::string& file;

    // "scene.json: lights[1].cutoff", or for a value an option set
    // "--set lights.1.cutoff=200 on scene.json: lights[1].cutoff".
    std::string where() const;
    [[noreturn]] void fail(const std::string& what) const;  // throws FieldError
    // fail(what) for an error that this value shares with the values at
    // `others` (eye and target): the options that set any of them are named.
    [[noreturn]] void fail_with(const std::vector<std::string>& others, const std::string& what) const;
    std::string shown() const;  // the value, shortened, for messages

    double number() const;  // finite
    double number(double lo, double hi, bool lo_open = false) const;
    // number(lo, hi, lo_open) as the float the scene holds, the range
    // checked on the float too: 1e-300 in (0, hi] is 0 there.
    float single(double lo, double hi, bool lo_open = false) const;
    // shown() and, where the float `held` is not that value, what it is.
    std::string shown_as(float held) const;
    int integer(long lo, long hi) const;
    // Any integer in [0, 2^53]: every one a JSON number holds exactly (seeds).
    std::uint64_t whole_number() const;
    bool boolean() const;
    std::string string() const;
    vec3 vector() const;            // three finite numbers of sane magnitude
    vec3 direction() const;         // a vector that can be normalised; returned unit
    Color color() const;            // a number or three, each finite and ≥ 0
    // One of `names`; returns its index.
    int choice(std::initializer_list<std::string_view> names) const;
    int choice(std::span<const std::string_view> names) const;
};

class Object {
public:
    Object(const Field& f);
    bool has(const std::string& key) { asked_.insert(key); return j_.contains(key); }
    Field operator[](const std::string& key);  // required
    const std::string& path() const { return path_; }
    const std::string& file() const { return file_; }
    Field self() const { return Field{j_, path_, file_}; }
    // An error of the members `keys` together, at this object: the options
    // that set any of them are named.
    [[noreturn]] void fail_on(std::initializer_list<std::string_view> keys, const std::string& what) const;
    // Rejects every key that no one asked for, naming the keys that would fit.
    void finish() const;

private:
    const Json& j_;
    std::string path_;
    const std::string& file_;
    std::set<std::string> used_;
    std::set<std::string> asked_;  // every key looked for, for the hint
};

std::string join_path(const std::string& parent, const std::string& key);
std::string index_path(const std::string& parent, std::size_t i);

}  // namespace glanz
