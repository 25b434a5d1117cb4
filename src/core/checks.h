// Range checks for parameters: each throws InputError(file, field, ...) naming the value and the range, and
// refuses NaN and infinities, so every params struct is validated the same way with the same messages.
#pragma once

#include <filesystem>
#include <string>

namespace siv {

// lo <= value <= hi.
void require_in(double value, double lo, double hi, const std::filesystem::path& file, const std::string& field);
// lo < value <= hi.
void require_above(double value, double lo, double hi, const std::filesystem::path& file, const std::string& field);
// lo <= value < hi.
void require_below(double value, double lo, double hi, const std::filesystem::path& file, const std::string& field);
// lo <= value <= hi for integers.
void require_int_in(long long value, long long lo, long long hi, const std::filesystem::path& file,
                    const std::string& field);

}  // namespace siv
