// Small JSON helpers of core/catalogue (internal), on Qt's QJsonDocument.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace lithoscan::cat {

// A JSON string literal with its quotes ("a\"b").
std::string jsonQuoted(const std::string& text);
// {"k1": "v1", ...} of string values.
std::string jsonObjectOfStrings(const std::vector<std::pair<std::string, std::string>>& fields);

}  // namespace lithoscan::cat
