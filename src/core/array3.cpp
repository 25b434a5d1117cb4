// A dense 3D array, x fastest.
#include "core/array3.h"

namespace siv {

std::string to_string(const Size3& s) {
  return std::to_string(s.x) + " x " + std::to_string(s.y) + " x " + std::to_string(s.z);
}

}  // namespace siv
