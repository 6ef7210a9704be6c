#pragma once
// Reading request bodies field by field: a missing field, a wrong type or a non-finite number is
// an ApiError 400/422 naming the field's path and saying what to send instead.
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api_error.hpp"

namespace handeye::server {

using Json = nlohmann::json;

// The body must be an object whose keys are all in `known`.
void require_object(const Json& body, const std::set<std::string>& known,
                    const std::string& path = "");
std::optional<std::string> optional_string(const Json& body, const std::string& key,
                                           const std::string& path = "");
std::string required_string(const Json& body, const std::string& key, const std::string& path = "");
std::optional<int> optional_int(const Json& body, const std::string& key,
                                const std::string& path = "");
// A finite number greater than 0 (a standard error, a length).
std::optional<double> optional_positive(const Json& body, const std::string& key,
                                        const std::string& path = "");
std::optional<bool> optional_bool(const Json& body, const std::string& key,
                                  const std::string& path = "");
// An array of finite numbers, of `size` when size > 0.
std::optional<std::vector<double>> optional_numbers(const Json& body, const std::string& key,
                                                    std::size_t size, const std::string& path = "");
std::vector<double> numbers_at(const Json& value, std::size_t size, const std::string& field);

// The JSON type in words ("a string", "an array").
std::string describe(const Json& value);

}  // namespace handeye::server
