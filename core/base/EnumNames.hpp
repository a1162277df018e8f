// EnumNames: the spellings of an enum's values in one table, declared beside
// the enum as {value, "name"} pairs in the order users see the names listed:
//   inline constexpr EnumName<StressTransfer> kStressTransferNames[] = {
//       {StressTransfer::Cells, "cells"}, {StressTransfer::Faces, "faces"}};
// The case reader and writer, the checkpoint attributes and the case
// reference take the names from these tables, and tests/io/test_enum_names
// checks that every table names each enumerator once.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cubefsi {

template <class E> struct EnumName {
    E value;
    const char* name;
};

// The name of `value`, or "?" when the table has none.
template <class E, std::size_t N>
constexpr const char* enumName(const EnumName<E> (&names)[N], E value) {
    for (const EnumName<E>& n : names) {
        if (n.value == value) {
            return n.name;
        }
    }
    return "?";
}

// The value named `name`, or nothing when no entry has that name.
template <class E, std::size_t N>
constexpr std::optional<E> enumValue(const EnumName<E> (&names)[N], std::string_view name) {
    for (const EnumName<E>& n : names) {
        if (name == n.name) {
            return n.value;
        }
    }
    return std::nullopt;
}

// The names, in table order.
template <class E, std::size_t N>
std::vector<std::string> enumNameList(const EnumName<E> (&names)[N]) {
    std::vector<std::string> out;
    out.reserve(N);
    for (const EnumName<E>& n : names) {
        out.emplace_back(n.name);
    }
    return out;
}

// The names joined as "a, b, c", for messages.
template <class E, std::size_t N> std::string joinedEnumNames(const EnumName<E> (&names)[N]) {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) {
        out += (i == 0 ? "" : ", ") + std::string(names[i].name);
    }
    return out;
}

} // namespace cubefsi
