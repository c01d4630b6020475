// The one JSON reader of catlas' input files (json_reader.hpp).
#include "io/json_reader.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_set>

#include "catlas/io.hpp"

namespace catlas::detail::json_reader {
namespace {

// Work (dynamic-programming cells) that did-you-mean may spend on one
// document: about 20 ms. Suggestions stop when it is spent.
constexpr long long kSuggestionBudget = 20000000;
// Names longer than this get no suggestion.
constexpr size_t kMaxSuggestedLength = 256;
// A name and a candidate that starts with it (or that it starts with) are
// close when the shorter has at least this many characters.
constexpr size_t kMinPrefixLength = 3;

// Characters shown left and right of the caret in a source line.
constexpr int kContextHalfWidth = 40;

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Optimal string alignment distance: insertions, deletions, substitutions
// and adjacent transpositions each cost 1.
int edit_distance(std::string_view a, std::string_view b) {
  const size_t n = b.size();
  std::vector<int> before(n + 1), previous(n + 1), current(n + 1);
  for (size_t j = 0; j <= n; ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= n; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min(
          {previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

// The largest edit distance at which a candidate still counts as close to
// `name`: a third of its length, at least 1 ('strat' -> 'start', 'q13' ->
// 'q1'; not '_comment' -> 'name').
int close_distance(std::string_view name) {
  return std::max(1, static_cast<int>(name.size() / 3));
}

// "string", "number", ... as the plan reader always named them; numbers
// with their value.
std::string plan_describe(const Json& j) {
  if (j.is_number()) return "the number " + j.dump();
  return j.type_name();
}

// The key of the last reference token of a JSON pointer, unescaped.
std::string last_key(const std::string& path) {
  const size_t slash = path.rfind('/');
  std::string token =
      slash == std::string::npos ? path : path.substr(slash + 1);
  std::string out;
  for (size_t i = 0; i < token.size(); ++i) {
    if (token[i] == '~' && i + 1 < token.size()) {
      out += token[i + 1] == '1' ? '/' : '~';
      ++i;
    } else {
      out += token[i];
    }
  }
  return out;
}

// 1-based line and column of byte `offset` of `text`.
std::pair<int, int> line_column(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return {line,
          static_cast<int>(std::min<size_t>(offset - line_start + 1, INT_MAX))};
}

// Whether a JSON number token (digits, sign, '.', exponent) overflows a
// double: only tokens with an exponent or more than 308 digits can.
bool number_overflows(std::string_view token) {
  const bool exponent = token.find_first_of("eE") != std::string_view::npos;
  if (!exponent && token.size() <= 308) return false;
  const std::string copy(token);
  return std::isinf(std::strtod(copy.c_str(), nullptr));
}

}  // namespace

// ---------------------------------------------------------------------------
// Text.

void check_text(std::string_view text, const std::string& file) {
  const int max_depth = input_limits().max_json_depth;
  int depth = 0;
  int line = 1;
  size_t line_start = 0;
  const size_t n = text.size();
  auto where = [&](size_t i) {
    return SourceLocation{
        file,
        line,
        static_cast<int>(std::min<size_t>(i - line_start + 1, INT_MAX)),
        {}};
  };
  for (size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    } else if (c == '"') {
      for (++i; i < n && text[i] != '"'; ++i) {
        if (text[i] == '\\') {
          ++i;
        } else if (text[i] == '\n') {  // invalid; the parser says so
          ++line;
          line_start = i + 1;
        }
      }
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw InputError("limit.json_depth", where(i),
                         "arrays and objects nest deeper than the limit of " +
                             std::to_string(max_depth) +
                             " levels (raise it with --max-json-depth)");
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      size_t end = i + 1;
      while (end < n &&
             ((text[end] >= '0' && text[end] <= '9') || text[end] == '.' ||
              text[end] == 'e' || text[end] == 'E' || text[end] == '+' ||
              text[end] == '-'))
        ++end;
      const std::string_view token = text.substr(i, end - i);
      if (number_overflows(token)) {
        constexpr size_t kShown = 32;
        const std::string shown =
            token.size() <= kShown
                ? std::string(token)
                : std::string(token.substr(0, kShown)) + "...";
        throw InputError("limit.number", where(i),
                         "the number " + shown +
                             " does not fit a double (catlas takes numbers "
                             "up to " +
                             number_text(kMaxMagnitude) + " in magnitude)");
      }
      i = end - 1;
    }
  }
}

std::string caret_context(std::string_view text, int line, int column) {
  size_t start = 0;
  for (int i = 1; i < line && start != std::string_view::npos; ++i) {
    start = text.find('\n', start);
    if (start != std::string_view::npos) ++start;
  }
  std::string_view content;
  if (start != std::string_view::npos && start <= text.size()) {
    const size_t end = text.find('\n', start);
    content =
        text.substr(start, end == std::string_view::npos ? end : end - start);
  }
  if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
  // A window around the column in a long line.
  int caret = column;
  std::string prefix, suffix;
  const int size = static_cast<int>(content.size());
  if (size > 2 * kContextHalfWidth + 20) {
    const int from = std::clamp(column - 1 - kContextHalfWidth, 0, size);
    const int to = std::min(size, column - 1 + kContextHalfWidth);
    if (from > 0) prefix = "...";
    if (to < size) suffix = "...";
    content = content.substr(from, to - from);
    caret = column - from + static_cast<int>(prefix.size());
  }
  std::string shown = prefix;
  for (char ch : content)
    shown += (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') ? '?' : ch;
  shown += suffix;
  std::string pad;
  for (int i = 0; i + 1 < caret && i < static_cast<int>(shown.size()); ++i)
    pad += shown[i] == '\t' ? '\t' : ' ';
  return shown + "\n" + pad + "^";
}

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// The end of the JSON string whose opening quote is at `i`: just past its
// closing quote.
size_t string_end(std::string_view text, size_t i) {
  for (++i; i < text.size() && text[i] != '"'; ++i)
    if (text[i] == '\\') ++i;
  return std::min(text.size(), i + 1);
}

// The end of the JSON value that starts at `i` (valid text).
size_t value_end(std::string_view text, size_t i) {
  if (i >= text.size()) return i;
  if (text[i] == '"') return string_end(text, i);
  if (text[i] == '{' || text[i] == '[') {
    int depth = 0;
    for (; i < text.size(); ++i) {
      const char c = text[i];
      if (c == '"') {
        i = string_end(text, i) - 1;
      } else if (c == '{' || c == '[') {
        ++depth;
      } else if (c == '}' || c == ']') {
        if (--depth == 0) return i + 1;
      }
    }
    return i;
  }
  while (i < text.size() && !is_space(text[i]) && text[i] != ',' &&
         text[i] != '}' && text[i] != ']')
    ++i;
  return i;
}

size_t skip_space(std::string_view text, size_t i) {
  while (i < text.size() && is_space(text[i])) ++i;
  return i;
}

// The offset of the value at `pointer` in `text`, if it is there.
std::optional<size_t> value_offset(std::string_view text,
                                   std::string_view pointer) {
  size_t at = skip_space(text, 0);
  while (!pointer.empty()) {
    if (pointer.front() != '/') return std::nullopt;
    pointer.remove_prefix(1);
    const size_t slash = pointer.find('/');
    const std::string token = last_key(std::string(pointer.substr(0, slash)));
    pointer = slash == std::string_view::npos ? std::string_view()
                                              : pointer.substr(slash);
    if (at >= text.size()) return std::nullopt;
    std::optional<size_t> found;
    if (text[at] == '{') {
      size_t i = skip_space(text, at + 1);
      while (i < text.size() && text[i] == '"') {
        const size_t key_end = string_end(text, i);
        const std::string key =
            Json::parse(text.substr(i, key_end - i)).get<std::string>();
        i = skip_space(text, key_end);  // at ':'
        i = skip_space(text, i + 1);
        if (key == token) found = i;  // the last of equal keys counts
        i = skip_space(text, value_end(text, i));
        if (i < text.size() && text[i] == ',') i = skip_space(text, i + 1);
      }
    } else if (text[at] == '[') {
      char* end = nullptr;
      const unsigned long long wanted = std::strtoull(token.c_str(), &end, 10);
      if (token.empty() || *end != '\0') return std::nullopt;
      size_t i = skip_space(text, at + 1);
      for (unsigned long long k = 0; i < text.size() && text[i] != ']'; ++k) {
        if (k == wanted) {
          found = i;
          break;
        }
        i = skip_space(text, value_end(text, i));
        if (i < text.size() && text[i] == ',') i = skip_space(text, i + 1);
      }
    }
    if (!found) return std::nullopt;
    at = *found;
  }
  return at;
}

}  // namespace

std::optional<std::pair<int, int>> string_position(std::string_view text,
                                                   std::string_view pointer,
                                                   size_t index) {
  const std::optional<size_t> at = value_offset(text, pointer);
  if (!at || *at >= text.size() || text[*at] != '"') return std::nullopt;
  // Walk the string as written, counting the bytes it decodes to.
  size_t i = *at + 1;
  size_t decoded = 0;
  auto hex = [&](size_t from) {
    return std::strtoul(std::string(text.substr(from, 4)).c_str(), nullptr, 16);
  };
  while (i < text.size() && text[i] != '"' && decoded < index) {
    if (text[i] != '\\') {
      ++i;
      ++decoded;
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == 'u' && i + 6 <= text.size()) {
      unsigned long code = hex(i + 2);
      size_t written = 6;
      if (code >= 0xD800 && code < 0xDC00 && i + 12 <= text.size() &&
          text[i + 6] == '\\' && text[i + 7] == 'u') {
        code = 0x10000;  // a surrogate pair: four bytes of UTF-8
        written = 12;
      }
      const size_t bytes = code < 0x80      ? 1
                           : code < 0x800   ? 2
                           : code < 0x10000 ? 3
                                            : 4;
      if (decoded + bytes > index) break;  // inside this character
      i += written;
      decoded += bytes;
    } else {
      i += 2;
      ++decoded;
    }
  }
  return line_column(text, i);
}

namespace {

// Builds the document from nlohmann's SAX events, in linear time (its
// callback parser rescans a parent array at the end of every object, and an
// ordered object looks every key up in a list), and reports keys given twice
// in one object (the last value counts, as for the parser).
class DocumentBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  DocumentBuilder(const std::string& file, const TextFormat& format,
                  std::vector<Diagnostic>& diagnostics)
      : file_(file), format_(format), diagnostics_(diagnostics) {}

  Json& root() { return root_; }
  // The parser's error, if any: the byte it was found at and its message.
  bool failed = false;
  bool syntax = false;
  size_t byte = 0;
  std::string message;

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool v) { return add(Json(v)); }
  bool number_integer(number_integer_t v) { return add(Json(v)); }
  bool number_unsigned(number_unsigned_t v) { return add(Json(v)); }
  bool number_float(number_float_t v, const string_t&) { return add(Json(v)); }
  bool string(string_t& v) { return add(Json(std::move(v))); }
  bool binary(binary_t& v) { return add(Json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool key(string_t& k) {
    Frame& top = stack_.back();
    top.key = k;
    top.duplicate = !top.keys.insert(k).second;
    if (top.duplicate && format_.duplicate_keys)
      diagnostics_.push_back(
          Diagnostic{format_.kind + ".duplicate_key",
                     SourceLocation{file_, 0, 0, path()},
                     "key " + quote(k) + " is given twice in this object",
                     {}});
    return true;
  }
  bool end_object() {
    stack_.pop_back();
    return true;
  }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_array() {
    stack_.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string&,
                   const nlohmann::detail::exception& e) {
    failed = true;
    message = e.what();
    if (const auto* p = dynamic_cast<const Json::parse_error*>(&e)) {
      syntax = true;
      byte = p->byte;
    }
    return false;
  }

 private:
  struct Frame {
    Json* value = nullptr;
    std::string key;  // objects: the member being read
    bool duplicate = false;
    std::unordered_set<std::string> keys;
  };

  // Where the next value goes: the root, the end of an array, or the
  // current key of an object (appended unless the key is given again).
  Json* place(Json value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Frame& top = stack_.back();
    if (top.value->is_array()) {
      auto& array = top.value->get_ref<Json::array_t&>();
      array.push_back(std::move(value));
      return &array.back();
    }
    auto& object = top.value->get_ref<Json::object_t&>();
    if (top.duplicate) {
      Json& slot = (*top.value)[top.key];  // linear, but only for an error
      slot = std::move(value);
      return &slot;
    }
    object.Json::object_t::Container::emplace_back(top.key, std::move(value));
    return &object.back().second;
  }
  bool add(Json value) {
    place(std::move(value));
    return true;
  }
  bool open(Json container) {
    Json* at = place(std::move(container));
    stack_.push_back(Frame{at, {}, false, {}});
    return true;
  }
  // The JSON pointer of the current key.
  std::string path() const {
    std::string out;
    for (const Frame& f : stack_)
      out =
          f.value->is_object()
              ? key_path(out, f.key)
              : index_path(out, f.value->size() > 0 ? f.value->size() - 1 : 0);
    return out;
  }

  const std::string& file_;
  const TextFormat& format_;
  std::vector<Diagnostic>& diagnostics_;
  Json root_;
  std::vector<Frame> stack_;
};

}  // namespace

Json parse_text(const std::string& text, const std::string& file,
                const TextFormat& format,
                std::vector<Diagnostic>& diagnostics) {
  check_text(text, file);
  DocumentBuilder builder(file, format, diagnostics);
  Json::sax_parse(text, &builder);
  if (!builder.failed) return std::move(builder.root());
  std::string message = builder.message;
  if (builder.syntax) {
    const auto [line, column] =
        line_column(text, builder.byte > 0 ? builder.byte - 1 : 0);
    // nlohmann's message: "[json.exception.parse_error.101] parse error at
    // line 1, column 2: syntax error while parsing value - ..."; the tail.
    const size_t colon = message.find(": ");
    if (colon != std::string::npos) message = message.substr(colon + 2);
    diagnostics.push_back(Diagnostic{
        format.kind + ".json_syntax", SourceLocation{file, line, column, {}},
        format.syntax_wording + ": " + message,
        format.caret ? caret_context(text, line, column) : std::string()});
  } else {
    const size_t bracket = message.find("] ");
    if (bracket != std::string::npos) message = message.substr(bracket + 2);
    diagnostics.push_back(Diagnostic{format.kind + ".json_syntax",
                                     SourceLocation{file, 0, 0, {}},
                                     format.syntax_wording + ": " + message,
                                     {}});
  }
  throw InputError(std::move(diagnostics));
}

// ---------------------------------------------------------------------------
// Wording.

std::string quote(Dialect dialect, std::string_view name) {
  const char q =
      dialect == Dialect::kPlan || dialect == Dialect::kStocks ? '"' : '\'';
  return q + std::string(name) + q;
}

std::string quote(std::string_view name) {
  return quote(Dialect::kScenario, name);
}

std::string key_path(const std::string& path, std::string_view key) {
  return path + json_pointer_key(key);
}

std::string index_path(const std::string& path, size_t index) {
  return path + "/" + std::to_string(index);
}

std::string describe(const Json& j) {
  if (j.is_null()) return "null";
  const std::string type = j.type_name();
  const std::string article =
      (type == "object" || type == "array") ? "an " : "a ";
  if (j.is_structured()) return article + type;
  return article + type + " " + j.dump();
}

// ---------------------------------------------------------------------------
// The reader.

Reader::Reader(std::string file, std::string kind, Dialect dialect,
               std::vector<Diagnostic> earlier)
    : file_(std::move(file)),
      kind_(std::move(kind)),
      dialect_(dialect),
      diagnostics_(std::move(earlier)),
      suggestion_budget_(kSuggestionBudget) {}

void Reader::error(std::string id, std::string path, std::string message) {
  error_at(std::move(id), line_, 0, std::move(path), std::move(message));
}

void Reader::error_at(std::string id, int line, int column, std::string path,
                      std::string message, std::string context) {
  diagnostics_.push_back(Diagnostic{
      std::move(id), SourceLocation{file_, line, column, std::move(path)},
      std::move(message), std::move(context)});
  if (first_only_) throw InputError(std::move(diagnostics_));
}

void Reader::type_error(const std::string& path, const std::string& expected,
                        const Json& value) {
  const std::string id = kind_ + ".type";
  switch (dialect_) {
    case Dialect::kScenario:
      return error(id, path,
                   "expected " + expected + ", got " + describe(value));
    case Dialect::kPlan:
      return error(id, path,
                   "expected " + expected + ", found " + plan_describe(value));
    case Dialect::kStocks:
      return error(id, path, "expected " + expected);
    case Dialect::kRecord:
      return error(kind_ + ".results_record", "",
                   "field '" + last_key(path) + "' must be " +
                       (expected == "a boolean" ? "true or false" : expected));
  }
}

void Reader::throw_if_any() {
  if (!diagnostics_.empty()) throw InputError(std::move(diagnostics_));
}

std::string Reader::did_you_mean(std::string_view name,
                                 const std::vector<std::string>& candidates) {
  if (name.size() > kMaxSuggestedLength) return "";
  const int most = close_distance(name);
  const std::string* best = nullptr;
  int best_distance = 0;
  for (const auto& c : candidates) {
    const int gap =
        std::abs(static_cast<int>(c.size()) - static_cast<int>(name.size()));
    if (best && gap >= best_distance) continue;  // cannot be closer
    // One is the start of the other ("spec", "specification"): as far
    // apart as their lengths, and close whatever that is.
    const bool prefix = std::min(name.size(), c.size()) >= kMinPrefixLength &&
                        (c.compare(0, name.size(), name) == 0 ||
                         name.compare(0, c.size(), c) == 0);
    int d = gap;
    if (!prefix) {
      if (gap > most) continue;  // cannot be close
      const long long cost =
          static_cast<long long>(name.size() + 1) * (c.size() + 1);
      if (cost > suggestion_budget_) {
        suggestion_budget_ = 0;  // spent: no more (possibly worse) guesses
        return "";
      }
      suggestion_budget_ -= cost;
      d = edit_distance(name, c);
      if (d > most) continue;
    }
    if (!best || d < best_distance) {
      best = &c;
      best_distance = d;
      if (d == 0) break;
    }
  }
  return best ? "; did you mean " + quote(dialect_, *best) + "?" : "";
}

// ---------------------------------------------------------------------------
// Typed values.

std::optional<std::string> read_string(Reader& r, const Json& j,
                                       const std::string& path) {
  if (!j.is_string()) {
    r.type_error(path, "a string", j);
    return std::nullopt;
  }
  return j.get<std::string>();
}

std::optional<std::string> read_name(Reader& r, const Json& j,
                                     const std::string& path) {
  auto s = read_string(r, j, path);
  if (s && s->empty()) {
    r.error(r.kind() + ".empty_name", path, "expected a non-empty name");
    return std::nullopt;
  }
  return s;
}

std::optional<bool> read_bool(Reader& r, const Json& j,
                              const std::string& path) {
  if (!j.is_boolean()) {
    r.type_error(path, "a boolean", j);
    return std::nullopt;
  }
  return j.get<bool>();
}

std::string Bound::text() const {
  if (hi < kMaxMagnitude)
    return "between " + number_text(lo) + " and " + number_text(hi);
  return (lo_open ? "> " : ">= ") + number_text(lo);
}

bool Bound::contains(double v) const {
  return (lo_open ? v > lo : v >= lo) && v <= hi;
}

std::optional<double> read_number(Reader& r, const Json& j,
                                  const std::string& path, Bound bound,
                                  const std::string& id) {
  if (!j.is_number()) {
    r.type_error(path, "a number", j);
    return std::nullopt;
  }
  if (bound.magnitude && !check_magnitude(r, j, path)) return std::nullopt;
  const double v = j.get<double>();
  if (!bound.contains(v)) {
    const std::string range_id = id.empty() ? r.kind() + ".range" : id;
    r.error(range_id, path,
            "expected a number " + bound.text() + ", got " + j.dump());
    return std::nullopt;
  }
  return v;
}

bool check_magnitude(Reader& r, const Json& j, const std::string& path) {
  const double v = j.get<double>();
  if (std::isfinite(v) && std::fabs(v) <= kMaxMagnitude) return true;
  r.error("limit.number", path,
          "expected a number between " + number_text(-kMaxMagnitude) + " and " +
              number_text(kMaxMagnitude) +
              " (the range the solver takes), got " + j.dump());
  return false;
}

std::optional<long long> integral(const Json& j) {
  if (!j.is_number()) return std::nullopt;
  const double v = j.get<double>();
  if (v != std::floor(v) || std::fabs(v) > 9e15) return std::nullopt;
  return static_cast<long long>(v);
}

std::optional<int> read_integer(Reader& r, const Json& j,
                                const std::string& path, long long lo,
                                long long hi, const std::string& id,
                                const std::string& noun) {
  if (r.dialect() != Dialect::kScenario) {
    // Plans and records: integer JSON numbers only, within [lo, hi].
    bool fits = false;
    if (j.is_number_unsigned())
      fits = j.get<unsigned long long>() <= static_cast<unsigned long long>(hi);
    else if (j.is_number_integer())
      fits = j.get<long long>() >= lo && j.get<long long>() <= hi;
    if (fits) return static_cast<int>(j.get<long long>());
    if (r.dialect() == Dialect::kPlan && j.is_number_integer())
      r.error(
          r.kind() + ".type", path,
          "expected an integer, found the out-of-range integer " + j.dump());
    else
      r.type_error(path, "an integer", j);
    return std::nullopt;
  }
  if (!j.is_number()) {
    r.type_error(path, "an integer", j);
    return std::nullopt;
  }
  auto v = integral(j);
  if (!v || *v < lo || *v > hi) {
    const std::string range = hi == INT_MAX ? ">= " + std::to_string(lo)
                                            : "between " + std::to_string(lo) +
                                                  " and " + std::to_string(hi);
    r.error(id.empty() ? r.kind() + ".range" : id, path,
            "expected " + noun + " " + range + ", got " + j.dump());
    return std::nullopt;
  }
  return static_cast<int>(*v);
}

std::optional<std::pair<double, double>> read_point(Reader& r, const Json& j,
                                                    const std::string& path) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() ||
      !j[1].is_number()) {
    r.type_error(path, "a point [x, y]", j);
    return std::nullopt;
  }
  auto x = read_number(r, j[0], index_path(path, 0));
  auto y = read_number(r, j[1], index_path(path, 1));
  if (!x || !y) return std::nullopt;
  return std::make_pair(*x, *y);
}

bool read_array(
    Reader& r, const Json& j, const std::string& path,
    const std::function<void(const Json&, const std::string&)>& each,
    const std::string& what) {
  if (!j.is_array()) {
    r.type_error(path, what.empty() ? "an array" : what + " (a JSON array)", j);
    return false;
  }
  for (size_t i = 0; i < j.size(); ++i) each(j[i], index_path(path, i));
  return true;
}

bool read_object(Reader& r, const Json& j, const std::string& path,
                 const std::vector<Field>& fields, const std::string& what) {
  const Dialect dialect = r.dialect();
  if (!j.is_object()) {
    r.type_error(path, what.empty() ? "an object" : what + " (a JSON object)",
                 j);
    return false;
  }
  auto present = [&](const Field& f) {
    auto it = j.find(f.key);
    if (it == j.end() || (dialect == Dialect::kRecord && it->is_null()))
      return j.end();
    return it;
  };
  if (dialect == Dialect::kRecord) {  // no unknown keys; first problem only
    for (const Field& f : fields) {
      auto it = present(f);
      if (it != j.end())
        f.read(*it, "/" + f.key);
      else if (f.required)
        r.error(r.kind() + ".results_record", "",
                "missing field '" + f.key + "'");
    }
    return true;
  }
  std::vector<std::string> keys;
  for (const auto& f : fields) keys.push_back(f.key);
  auto unknown_keys = [&] {
    for (const auto& item : j.items()) {
      if (std::find(keys.begin(), keys.end(), item.key()) != keys.end())
        continue;
      if (dialect == Dialect::kPlan) {
        std::string list;
        for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
        r.error(r.kind() + ".unknown_key", key_path(path, item.key()),
                "unknown key " + quote(dialect, item.key()) + " in " + what +
                    " (expected one of " + list + ")");
      } else {
        r.error(r.kind() + ".unknown_key", key_path(path, item.key()),
                "unknown key " + quote(dialect, item.key()) +
                    r.did_you_mean(item.key(), keys));
      }
    }
  };
  if (dialect == Dialect::kPlan) {
    // Plans: the missing keys, the unknown ones, then the members.
    for (const auto& f : fields)
      if (f.required && present(f) == j.end())
        r.error(r.kind() + ".missing_key", path,
                what + " lacks the required key " + quote(dialect, f.key));
    unknown_keys();
    for (const auto& f : fields)
      if (auto it = present(f); it != j.end())
        f.read(*it, key_path(path, f.key));
    return true;
  }
  unknown_keys();
  for (const auto& f : fields) {
    auto it = present(f);
    if (it == j.end()) {
      if (f.required)
        r.error(r.kind() + ".missing_key", path,
                "missing required key " + quote(dialect, f.key));
      continue;
    }
    f.read(*it, key_path(path, f.key));
  }
  return true;
}

// ---------------------------------------------------------------------------
// JSON Schema.

namespace {

Json described(Json schema, const std::string& description) {
  if (!description.empty()) schema["description"] = description;
  return schema;
}

}  // namespace

Json number_schema(const Bound& bound, const std::string& description) {
  Json s = {{"type", "number"}};
  const double lo =
      bound.magnitude ? std::max(bound.lo, -kMaxMagnitude) : bound.lo;
  const double hi =
      bound.magnitude ? std::min(bound.hi, kMaxMagnitude) : bound.hi;
  if (std::isfinite(lo)) s[bound.lo_open ? "exclusiveMinimum" : "minimum"] = lo;
  if (std::isfinite(hi)) s["maximum"] = hi;
  return described(std::move(s), description);
}

Json integer_schema(long long lo, long long hi,
                    const std::string& description) {
  return described({{"type", "integer"}, {"minimum", lo}, {"maximum", hi}},
                   description);
}

Json string_schema(const std::string& description) {
  return described({{"type", "string"}}, description);
}

Json name_schema(const std::string& description) {
  return described({{"type", "string"}, {"minLength", 1}}, description);
}

Json boolean_schema(const std::string& description) {
  return described({{"type", "boolean"}}, description);
}

Json point_schema(const std::string& description) {
  const Json coordinate = number_schema(Bound{});
  return described({{"type", "array"},
                    {"prefixItems", Json::array({coordinate, coordinate})},
                    {"minItems", 2},
                    {"maxItems", 2}},
                   description);
}

Json array_schema(Json items, const std::string& description) {
  return described({{"type", "array"}, {"items", std::move(items)}},
                   description);
}

Json name_list_schema(const std::string& description) {
  Json s = array_schema(name_schema());
  s["uniqueItems"] = true;
  return described(std::move(s), description);
}

Json map_schema(Json values, const std::string& description) {
  return described({{"type", "object"},
                    {"propertyNames", {{"minLength", 1}}},
                    {"additionalProperties", std::move(values)}},
                   description);
}

Json any_of_schema(std::vector<Json> alternatives,
                   const std::string& description) {
  return described({{"anyOf", std::move(alternatives)}}, description);
}

Json object_schema(const std::vector<Field>& fields,
                   const std::string& description) {
  Json properties = Json::object();
  Json required = Json::array();
  for (const Field& f : fields) {
    CATLAS_CHECK(f.schema != nullptr, "field '" + f.key + "' has no schema");
    properties[f.key] = f.schema();
    if (f.required) required.push_back(f.key);
  }
  Json s = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!required.empty()) s["required"] = std::move(required);
  s["additionalProperties"] = false;
  return described(std::move(s), description);
}

// ---------------------------------------------------------------------------
// Names.

void NameSet::add(const std::string& name) {
  index_.emplace(name, static_cast<int>(names_.size()));
  names_.push_back(name);
}

int NameSet::find(std::string_view name) const {
  auto it = index_.find(std::string(name));
  return it == index_.end() ? -1 : it->second;
}

bool UniqueNames::add(Reader& r, const std::string& name,
                      const std::string& path) {
  auto [it, fresh] = first_.emplace(name, path);
  if (!fresh)
    r.error(r.kind() + ".duplicate_" + noun_, path,
            "duplicate " + noun_ + " " + quote(r.dialect(), name) +
                " (first at " + it->second + ")");
  return fresh;
}

std::vector<std::string> read_name_list(Reader& r, const Json& j,
                                        const std::string& path,
                                        const std::string& noun) {
  std::vector<std::string> out;
  UniqueNames unique(noun);
  read_array(r, j, path, [&](const Json& item, const std::string& p) {
    if (auto name = read_name(r, item, p))
      if (unique.add(r, *name, p)) out.push_back(*name);
  });
  return out;
}

int resolve(Reader& r, const std::string& name, const std::string& path,
            const NameSet& names, const std::string& noun) {
  const int index = names.find(name);
  if (index >= 0) return index;
  r.error(r.kind() + ".unknown_" + noun, path,
          "unknown " + noun + " " + quote(r.dialect(), name) +
              r.did_you_mean(name, names.names()));
  return -1;
}

int resolve_json(Reader& r, const Json& j, const std::string& path,
                 const NameSet& set, const std::string& noun) {
  auto name = read_name(r, j, path);
  if (!name || !set.known) return -1;
  return resolve(r, *name, path, set, noun);
}

}  // namespace catlas::detail::json_reader
