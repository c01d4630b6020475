#include "catlas/io.hpp"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"
#include "io/json_reader.hpp"

namespace catlas {

namespace {
namespace json_reader = detail::json_reader;
}  // namespace

std::string json_pointer_key(std::string_view key) {
  std::string out = "/";
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("io.read", SourceLocation{path, 0, 0, {}},
                     "cannot read the file");
  // At most the limit: a device such as /dev/zero never ends.
  const std::int64_t limit = input_limits().max_file_bytes;
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<size_t>(in.gcount()));
    if (static_cast<std::int64_t>(text.size()) > limit) {
      char mib[32];
      std::snprintf(mib, sizeof mib, "%.6g",
                    static_cast<double>(limit) / (1 << 20));
      throw InputError("limit.file_size", SourceLocation{path, 0, 0, {}},
                       std::string("the file is larger than the limit of ") +
                           mib + " MiB (raise it with --max-file-size)");
    }
  }
  if (in.bad())
    throw InputError("io.read", SourceLocation{path, 0, 0, {}},
                     "cannot read the file");
  return text;
}

nlohmann::json parse_json_text(const std::string& text, const std::string& file,
                               const std::string& kind) {
  json_reader::check_text(text, file);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    size_t offset = e.byte > 0 ? std::min(e.byte - 1, text.size()) : 0;
    int line = 1, column = 1;
    for (size_t i = 0; i < offset; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    // nlohmann's message: "[json.exception.parse_error.101] parse error at
    // line 1, column 2: syntax error while parsing value - ..."; keep the tail.
    auto pos = what.find(": ");
    std::string detail = pos == std::string::npos ? what : what.substr(pos + 2);
    throw InputError(kind + ".json_syntax",
                     SourceLocation{file, line, column, {}},
                     "malformed JSON: " + detail);
  }
}

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  // The OS's reason ("No such file or directory") after what failed.
  auto fail = [&](int error) {
    std::remove(tmp.c_str());
    throw InputError(
        "io.write", SourceLocation{path, 0, 0, {}},
        "cannot write the file" +
            (error != 0 ? ": " + std::string(std::strerror(error)) : ""));
  };
  errno = 0;
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!out) fail(errno);
  const bool written =
      std::fwrite(text.data(), 1, text.size(), out) == text.size();
  const int write_error = errno;
  if (std::fclose(out) != 0 || !written) fail(written ? errno : write_error);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(errno);
}

std::string content_hash_of(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx",
                static_cast<unsigned long long>(h));
  return buf;
}

std::string content_hash(const std::string& path) {
  return content_hash_of(read_text_file(path));
}

}  // namespace catlas
