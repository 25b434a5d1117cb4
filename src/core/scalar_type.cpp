// The voxel scalar types SIV reads and writes.
#include "core/scalar_type.h"

#include <algorithm>
#include <cctype>

namespace siv {

std::size_t scalar_size(ScalarType type) {
  switch (type) {
    case ScalarType::U8:
    case ScalarType::I8: return 1;
    case ScalarType::U16:
    case ScalarType::I16: return 2;
    case ScalarType::U32:
    case ScalarType::I32:
    case ScalarType::F32: return 4;
    case ScalarType::F64: return 8;
  }
  return 0;
}

std::string_view to_string(ScalarType type) {
  switch (type) {
    case ScalarType::U8: return "u8";
    case ScalarType::I8: return "i8";
    case ScalarType::U16: return "u16";
    case ScalarType::I16: return "i16";
    case ScalarType::U32: return "u32";
    case ScalarType::I32: return "i32";
    case ScalarType::F32: return "f32";
    case ScalarType::F64: return "f64";
  }
  return "?";
}

std::string_view long_name(ScalarType type) {
  switch (type) {
    case ScalarType::U8: return "uint8";
    case ScalarType::I8: return "int8";
    case ScalarType::U16: return "uint16";
    case ScalarType::I16: return "int16";
    case ScalarType::U32: return "uint32";
    case ScalarType::I32: return "int32";
    case ScalarType::F32: return "float32";
    case ScalarType::F64: return "float64";
  }
  return "?";
}

std::optional<ScalarType> parse_scalar_type(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  for (ScalarType t : kAllScalarTypes)
    if (n == to_string(t) || n == long_name(t)) return t;
  if (n == "float") return ScalarType::F32;
  if (n == "double") return ScalarType::F64;
  return std::nullopt;
}

bool is_floating(ScalarType type) { return type == ScalarType::F32 || type == ScalarType::F64; }

bool is_signed(ScalarType type) {
  return type == ScalarType::I8 || type == ScalarType::I16 || type == ScalarType::I32 || is_floating(type);
}

}  // namespace siv
