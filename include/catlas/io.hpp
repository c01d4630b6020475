// Reading and writing the files catlas uses (errors as InputError).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace catlas {

/// "/" + key with RFC 6901 escaping ("~" -> "~0", "/" -> "~1"): one
/// reference token of a JSON pointer, for error locations.
std::string json_pointer_key(std::string_view key);

/// Reads a whole file; InputError "io.read" naming the path if it cannot.
std::string read_text_file(const std::string& path);

/// Parses JSON text; on a syntax error throws InputError `<kind>.json_syntax`
/// at file:line:column with the parser's explanation.
nlohmann::json parse_json_text(const std::string& text, const std::string& file,
                               const std::string& kind);

/// Writes a file through a temporary in the same folder and a rename, so a
/// reader never sees half a file; InputError "io.write" if it cannot.
void write_text_file(const std::string& path, const std::string& text);

/// The hash of a text's bytes, "fnv1a64:" and 16 hex digits (FNV-1a, 64
/// bit): what result files and journals name a scenario's content by.
std::string content_hash_of(std::string_view text);
/// content_hash_of the bytes of a file (read_text_file).
std::string content_hash(const std::string& path);

}  // namespace catlas
