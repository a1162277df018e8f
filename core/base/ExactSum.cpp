#include "core/base/ExactSum.hpp"

#include <cmath>
#include <limits>

namespace cubefsi {

namespace {

constexpr std::int64_t kDigitMask = (std::int64_t{1} << ExactSum::kDigitBits) - 1;

} // namespace

void ExactSum::add(double value) {
    if (!std::isfinite(value)) {
        ++m_limbs[kLimbs];
        return;
    }
    if (value == 0.0) {
        return;
    }
    // |value| = mantissa * 2^(pos - 1074) with an integer mantissa < 2^53.
    int exponent = 0;
    const double fraction = std::frexp(std::abs(value), &exponent);
    auto mantissa = static_cast<std::uint64_t>(std::ldexp(fraction, 53));
    int pos = exponent - 53 + 1074;
    if (pos < 0) {
        mantissa >>= -pos; // subnormal: the bits shifted out are zero
        pos = 0;
    }
    // mantissa * 2^off (off < 32) as three 32-bit digits.
    const int off = pos % kDigitBits;
    const std::uint64_t low = (mantissa & kDigitMask) << off;                           // < 2^63
    const std::uint64_t high = ((mantissa >> kDigitBits) << off) + (low >> kDigitBits); // < 2^53
    const auto limb = static_cast<std::size_t>(pos / kDigitBits);
    const std::int64_t sign = value < 0.0 ? -1 : 1;
    m_limbs[limb] += sign * static_cast<std::int64_t>(low & kDigitMask);
    m_limbs[limb + 1] += sign * static_cast<std::int64_t>(high & kDigitMask);
    m_limbs[limb + 2] += sign * static_cast<std::int64_t>(high >> kDigitBits);
}

void ExactSum::normalise() {
    for (int i = 0; i + 1 < kLimbs; ++i) {
        const std::int64_t carry =
            m_limbs[static_cast<std::size_t>(i)] >> kDigitBits; // floor division
        m_limbs[static_cast<std::size_t>(i)] &= kDigitMask;
        m_limbs[static_cast<std::size_t>(i + 1)] += carry;
    }
}

double ExactSum::toDouble() const {
    if (m_limbs[kLimbs] != 0) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    ExactSum v = *this;
    v.normalise();
    double sign = 1.0;
    if (v.m_limbs[kLimbs - 1] < 0) {
        for (int i = 0; i < kLimbs; ++i) {
            v.m_limbs[static_cast<std::size_t>(i)] = -v.m_limbs[static_cast<std::size_t>(i)];
        }
        v.normalise();
        sign = -1.0;
    }
    // Every term is exact (a 32-bit integer times a power of two); adding them
    // from the most significant down rounds the same way for the same limbs.
    double result = 0.0;
    for (int i = kLimbs - 1; i >= 0; --i) {
        const std::int64_t digit = v.m_limbs[static_cast<std::size_t>(i)];
        if (digit != 0) {
            result += std::ldexp(static_cast<double>(digit), kDigitBits * i - 1074);
        }
    }
    return sign * result;
}

} // namespace cubefsi
