// Integers read from JSON numbers without undefined behaviour: nlohmann's
// get<int>() of a floating-point value converts it with a plain cast, which
// is undefined when the value does not fit (1e30 into an int64: found by the
// take and Leap JSON fuzzers, docs/reliability.md 5). These read an integer
// only when the number holds one that fits the type.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace rosemotion {

/// A finite double as a T (truncated), std::nullopt when it does not fit.
template <class T>
std::optional<T> integer_of(double d) {
    static_assert(std::numeric_limits<T>::is_integer);
    constexpr T lo = std::numeric_limits<T>::min(), hi = std::numeric_limits<T>::max();
    d = std::trunc(d);
    // hi + 1 is a power of two, exact as a double; hi itself may not be.
    const double above = (static_cast<double>(hi / 2) + 1) * 2;
    if (!std::isfinite(d) || d < static_cast<double>(lo) || d >= above) return std::nullopt;
    return static_cast<T>(d);
}

/// The value of a JSON number as a T: an integer within T's range, or a
/// finite floating-point number whose value (truncated) is within it;
/// std::nullopt for anything else (not a number, too large, NaN).
template <class T>
std::optional<T> json_integer(const nlohmann::json& v) {
    static_assert(std::numeric_limits<T>::is_integer);
    constexpr T lo = std::numeric_limits<T>::min(), hi = std::numeric_limits<T>::max();
    if (v.is_number_unsigned()) {
        const std::uint64_t u = v.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(hi)) return std::nullopt;
        return static_cast<T>(u);
    }
    if (v.is_number_integer()) {  // signed (a parsed non-negative number is unsigned, above)
        const std::int64_t i = v.get<std::int64_t>();
        if (i < 0 && (lo == 0 || i < static_cast<std::int64_t>(lo))) return std::nullopt;
        if (i > 0 && static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(hi)) return std::nullopt;
        return static_cast<T>(i);
    }
    if (v.is_number_float()) return integer_of<T>(v.get<double>());
    return std::nullopt;
}

/// json_integer, or a json::type_error (what the JSON readers catch for any
/// malformed value) naming `what`.
template <class T>
T json_integer_at(const nlohmann::json& v, const char* what) {
    const std::optional<T> r = json_integer<T>(v);
    if (!r) throw nlohmann::json::type_error::create(302, std::string(what) + " is not an integer that fits", nullptr);
    return *r;
}

}  // namespace rosemotion
