// The voxel scalar types SIV reads and writes, with their sizes and names.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace siv {

enum class ScalarType { U8, I8, U16, I16, U32, I32, F32, F64 };

inline constexpr ScalarType kAllScalarTypes[] = {ScalarType::U8,  ScalarType::I8,  ScalarType::U16,
                                                 ScalarType::I16, ScalarType::U32, ScalarType::I32,
                                                 ScalarType::F32, ScalarType::F64};

// Bytes per sample.
std::size_t scalar_size(ScalarType type);
// Short name: "u8", "i8", "u16", "i16", "u32", "i32", "f32", "f64".
std::string_view to_string(ScalarType type);
// Long name for people: "uint8", "int16", "float32", ...
std::string_view long_name(ScalarType type);
// Parses the short or long name ("i16", "int16", "float", "double", ...); nullopt if unknown.
std::optional<ScalarType> parse_scalar_type(std::string_view name);
bool is_floating(ScalarType type);
bool is_signed(ScalarType type);

// Maps a C++ sample type to its ScalarType.
template <class T> constexpr ScalarType scalar_type_of();
template <> constexpr ScalarType scalar_type_of<std::uint8_t>() { return ScalarType::U8; }
template <> constexpr ScalarType scalar_type_of<std::int8_t>() { return ScalarType::I8; }
template <> constexpr ScalarType scalar_type_of<std::uint16_t>() { return ScalarType::U16; }
template <> constexpr ScalarType scalar_type_of<std::int16_t>() { return ScalarType::I16; }
template <> constexpr ScalarType scalar_type_of<std::uint32_t>() { return ScalarType::U32; }
template <> constexpr ScalarType scalar_type_of<std::int32_t>() { return ScalarType::I32; }
template <> constexpr ScalarType scalar_type_of<float>() { return ScalarType::F32; }
template <> constexpr ScalarType scalar_type_of<double>() { return ScalarType::F64; }

}  // namespace siv
