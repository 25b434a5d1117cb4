#include "gbuffer/gradient.h"

namespace siv {

std::string_view gradient_method_name(GradientMethod m) {
  return m == GradientMethod::Regression ? "regression" : "central_difference";
}
std::optional<GradientMethod> gradient_method_from_name(std::string_view name) {
  if (name == "regression") return GradientMethod::Regression;
  if (name == "central_difference") return GradientMethod::CentralDifference;
  return std::nullopt;
}

}  // namespace siv
