// The result of growing one region.
#include "segment/region.h"

namespace siv {

std::string to_string(const Index3& i) {
  return "(" + std::to_string(i.x) + ", " + std::to_string(i.y) + ", " + std::to_string(i.z) + ")";
}

}  // namespace siv
