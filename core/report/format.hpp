// Text of numbers in tables, metrics and axis labels.
//
// Written with std::to_chars, so the text is the same whatever the locale or the standard library
// (printf follows LC_NUMERIC and may write "1,5").
#pragma once

#include <string>

namespace sb::report {

enum class NumberFormat {
  kFixed,       // precision digits after the decimal point: 1.500 (precision 3)
  kScientific,  // one digit before the point, precision after it: 1.500e+03
  kGeneral,     // precision significant digits, fixed or scientific as printf's %g: 1500
};

// Text of value. precision is digits after the point (kFixed, kScientific) or significant digits
// (kGeneral), 0 to 17; throws std::invalid_argument naming the value otherwise. Non-finite values
// give "nan", "inf" and "-inf"; a value that rounds to zero is written without a minus sign.
std::string format_number(double value, NumberFormat format, int precision);

}  // namespace sb::report
