#include "core/checks.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace siv {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

void require_finite(double value, const std::filesystem::path& file, const std::string& field) {
  if (!std::isfinite(value)) throw InputError(file, field, "must be a finite number, not " + number(value));
}

}  // namespace

void require_in(double value, double lo, double hi, const std::filesystem::path& file, const std::string& field) {
  require_finite(value, file, field);
  if (value < lo || value > hi)
    throw InputError(file, field, number(value) + " is outside " + number(lo) + " .. " + number(hi));
}

void require_above(double value, double lo, double hi, const std::filesystem::path& file, const std::string& field) {
  require_finite(value, file, field);
  if (value <= lo || value > hi)
    throw InputError(file, field, number(value) + " must be greater than " + number(lo) + " and at most " + number(hi));
}

void require_below(double value, double lo, double hi, const std::filesystem::path& file, const std::string& field) {
  require_finite(value, file, field);
  if (value < lo || value >= hi)
    throw InputError(file, field, number(value) + " must be at least " + number(lo) + " and less than " + number(hi));
}

void require_int_in(long long value, long long lo, long long hi, const std::filesystem::path& file,
                    const std::string& field) {
  if (value < lo || value > hi)
    throw InputError(file, field,
                     std::to_string(value) + " is outside " + std::to_string(lo) + " .. " + std::to_string(hi));
}

}  // namespace siv
