// One JSON reader for every loader: a file's text to a JSON value, and field access that
// says which key of which file is wrong. Every error is a std::runtime_error with a single
// line that starts with the file's path.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace curious::common {

// The JSON value in the file at `path`. `what` names the file's kind in messages ("model",
// "run summary"; may be empty). Errors:
//   "<path>: cannot open <what> (no such file)" (or "(not a regular file)", or no reason),
//   "<path>: cannot read <what>",
//   "<path>: <what> is not valid JSON: <parser's message>" (a syntax error, or a number out
//   of range such as 1e999),
//   "<path>: <what> is nested deeper than 100 levels".
nlohmann::json read_json_file(const std::string& path, std::string_view what);

// `text` with its line breaks replaced by single spaces, so a message is one line.
std::string one_line(std::string_view text);

// The field `key` of `object`. `source` starts every message (usually the file's path)
// and `where` (may be empty) follows it, ending in ": " or " " as it should read:
//   "<source>: <where>not an object", "<source>: <where>missing field '<key>'".
const nlohmann::json& require(const nlohmann::json& object, std::string_view key,
                              const std::string& source, std::string_view where = {});

// The same, also checking the field's type:
//   "<source>: <where>'<key>' must be <kind>", where kind is, by `type`:
//   object "an object", array "an array", string "a string", boolean "a boolean",
//   number_float "a number" (any number), number_integer "an integer" (signed or not),
//   number_unsigned "a whole number >= 0".
const nlohmann::json& require(const nlohmann::json& object, std::string_view key,
                              nlohmann::json::value_t type, const std::string& source,
                              std::string_view where = {});

}  // namespace curious::common
