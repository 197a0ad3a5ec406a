#include "core/report/format.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace sb::report {

std::string format_number(double value, NumberFormat format, int precision) {
  if (precision < 0 || precision > 17) {
    throw std::invalid_argument("format_number: precision " + std::to_string(precision) +
                                "; expected 0 to 17");
  }
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  const std::chars_format f = format == NumberFormat::kFixed        ? std::chars_format::fixed
                              : format == NumberFormat::kScientific ? std::chars_format::scientific
                                                                    : std::chars_format::general;
  char buffer[400];  // fixed notation of -1.8e308 with 17 decimals fits
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, f, precision);
  std::string text(buffer, result.ptr);
  // "-0.000" tells a reader nothing; a value that rounds to zero shows as zero.
  if (text.front() == '-' && text.find_first_of("123456789") == std::string::npos) text.erase(0, 1);
  return text;
}

}  // namespace sb::report
