#pragma once
// The few JSON pieces canyon-ctl prints: a quoted, escaped string and a number (null when not
// finite, since JSON has no NaN or infinity).
#include <string>
#include <string_view>

namespace canyon {

std::string jsonString(std::string_view text);
std::string jsonNumber(double value);

}  // namespace canyon
