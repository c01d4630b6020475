// The one JSON reader of catlas' input files (private to the library; the
// scenario, plan, stocks/uncertainty-map and sweep-record readers are built
// on it).
//
// Text: a file's size, its nesting depth and its numbers are checked before
// it is parsed (limits.hpp), syntax errors and numbers a double cannot hold
// are located at line:column, keys given twice in one object are reported.
// Values: a Reader collects every problem of a document as a Diagnostic at
// its JSON path: objects with unknown and missing keys, values of the wrong
// type, numbers outside their bounds (and beyond kMaxMagnitude), names that
// are not declared (with a did-you-mean whose work per document is bounded).
// Each file format keeps its own wording of these problems (Dialect).
//
// Users (besides json_reader.cpp, which defines it): io (io.cpp); loop
// (loop.cpp); plan (plan.cpp); sweep (sweep.cpp); world (scenario.cpp,
// stocks.cpp).
#pragma once

#include <climits>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "catlas/error.hpp"
#include "catlas/limits.hpp"

namespace catlas::detail::json_reader {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------
// Text.

/// How a file format reports problems of its JSON text.
struct TextFormat {
  std::string
      kind;  ///< id prefix: "<kind>.json_syntax", "<kind>.duplicate_key"
  std::string syntax_wording = "malformed JSON";  ///< "<wording>: <detail>"
  bool caret = false;  ///< syntax errors show the source line and a caret
  bool duplicate_keys = true;  ///< report keys given twice in one object
};

/// Throws InputError "limit.json_depth" where arrays and objects nest deeper
/// than input_limits().max_json_depth, or "limit.number" at a number no
/// double can hold (1e999), each at file:line:column. Strings are skipped;
/// the rest of the syntax is left to the parser.
void check_text(std::string_view text, const std::string& file);

/// check_text, then parses. A syntax error throws "<kind>.json_syntax" at
/// line:column (with the diagnostics collected so far); keys given twice
/// are appended to `diagnostics` ("<kind>.duplicate_key"; the last value
/// counts) and the caller decides when to throw them.
Json parse_text(const std::string& text, const std::string& file,
                const TextFormat& format, std::vector<Diagnostic>& diagnostics);

/// Line `line` (1-based) of `text` and a caret under `column` below it, cut
/// to a window of about 80 characters around the column.
std::string caret_context(std::string_view text, int line, int column);

/// Where byte `index` of the string value at JSON pointer `pointer` lies in
/// `text` (a document that parse_text read): its 1-based line and column,
/// the escapes counted as written (a backslash-n takes two columns, a
/// backslash-u escape six).
/// Of a key given twice, the last value (the one the parser keeps). nullopt
/// when `pointer` names no string of `text`.
std::optional<std::pair<int, int>> string_position(std::string_view text,
                                                   std::string_view pointer,
                                                   size_t index);

// ---------------------------------------------------------------------------
// Wording.

/// The wording of a file format's messages (kept from before the readers
/// were one): scenario 'x' and "expected E, got a string \"x\"", plan "x"
/// and "expected E, found string", stocks/Ω "x", sweep records "field 'x'
/// must be E" (first problem only).
enum class Dialect { kScenario, kPlan, kStocks, kRecord };

/// 'name' (scenario, records) or "name" (plans, stocks), as given.
std::string quote(Dialect dialect, std::string_view name);
/// 'name'.
std::string quote(std::string_view name);

/// JSON pointer of a member / an element.
std::string key_path(const std::string& path, std::string_view key);
std::string index_path(const std::string& path, size_t index);

/// "a number 2.5", "an object", "null", ... (scenario wording).
std::string describe(const Json& j);

// ---------------------------------------------------------------------------
// The reader.

/// Collects the diagnostics of one document.
class Reader {
 public:
  /// `kind` prefixes the ids ("scenario" -> "scenario.type").
  Reader(std::string file, std::string kind, Dialect dialect,
         std::vector<Diagnostic> earlier = {});

  const std::string& file() const { return file_; }
  const std::string& kind() const { return kind_; }
  Dialect dialect() const { return dialect_; }
  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }
  size_t count() const { return diagnostics_.size(); }
  /// Sweep records stop at the first problem: error() throws it.
  void set_first_problem_only(bool on) { first_only_ = on; }
  /// Problems without a line of their own are located at `line` (the line
  /// of a JSON Lines record).
  void set_line(int line) { line_ = line; }

  /// Records a problem (`id` in full, e.g. "scenario.unknown_key").
  void error(std::string id, std::string path, std::string message);
  /// Records a problem at a position in the file.
  void error_at(std::string id, int line, int column, std::string path,
                std::string message, std::string context = {});
  /// "<kind>.type": `value` is not `expected` ("a string", "an object", ...).
  void type_error(const std::string& path, const std::string& expected,
                  const Json& value);
  /// Throws every diagnostic collected, if there is one.
  void throw_if_any();

  /// "; did you mean 'x'?" naming the candidate closest to `name` in edit
  /// distance (the first on ties) among the close ones: within a third of
  /// the name's length (at least 1), or starting with the name or the name
  /// with it (3 characters at least: 'spec' -> 'specification'). "" when
  /// none is close, or when the document's budget for suggestions is spent
  /// (so that thousands of unknown names against thousands of candidates
  /// stay fast).
  std::string did_you_mean(std::string_view name,
                           const std::vector<std::string>& candidates);

 private:
  std::string file_;
  std::string kind_;
  Dialect dialect_;
  std::vector<Diagnostic> diagnostics_;
  bool first_only_ = false;
  int line_ = 0;
  long long suggestion_budget_;
};

// ---------------------------------------------------------------------------
// Typed values: each reports what it expected and returns nullopt on
// failure.

std::optional<std::string> read_string(Reader& r, const Json& j,
                                       const std::string& path);
/// A non-empty string ("<kind>.empty_name" otherwise).
std::optional<std::string> read_name(Reader& r, const Json& j,
                                     const std::string& path);
std::optional<bool> read_bool(Reader& r, const Json& j,
                              const std::string& path);

/// Allowed range of a number (always within ±kMaxMagnitude).
struct Bound {
  double lo = -kMaxMagnitude;
  double hi = kMaxMagnitude;
  bool lo_open = false;
  bool magnitude = true;  ///< also within ±kMaxMagnitude
  /// Any finite number (files that do not feed the solver).
  static Bound any() {
    return {-std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity(), false, false};
  }
  /// "between lo and hi", ">= lo" or "> lo".
  std::string text() const;
  bool contains(double v) const;
};

/// A number within `bound` ("<id>" if outside, default "<kind>.range";
/// "limit.number" beyond ±kMaxMagnitude).
std::optional<double> read_number(Reader& r, const Json& j,
                                  const std::string& path, Bound bound = {},
                                  const std::string& id = {});

/// Whether a number lies within ±kMaxMagnitude ("limit.number" if not).
bool check_magnitude(Reader& r, const Json& j, const std::string& path);

/// The value of an integral JSON number (2 and 2.0 alike), else nullopt.
std::optional<long long> integral(const Json& j);

/// An integer in [lo, hi]; scenarios accept 2.0, plans only 2.
std::optional<int> read_integer(Reader& r, const Json& j,
                                const std::string& path, long long lo,
                                long long hi = INT_MAX,
                                const std::string& id = {},
                                const std::string& noun = "an integer");

/// A point [x, y] (coordinates within ±kMaxMagnitude).
std::optional<std::pair<double, double>> read_point(Reader& r, const Json& j,
                                                    const std::string& path);

/// Each element of an array with its path; false (after the problem) if `j`
/// is not an array. `what` names the array in plan wording ("a timeline").
bool read_array(
    Reader& r, const Json& j, const std::string& path,
    const std::function<void(const Json&, const std::string&)>& each,
    const std::string& what = {});

/// One member of a JSON object: its key, whether it is required, what to do
/// with its value (called with the value and its path) and, for the formats
/// that publish one (scenarios: `catlas schema`), the JSON Schema of the
/// value (called only to write the schema).
struct Field {
  using Reading = std::function<void(const Json&, const std::string&)>;
  using Schema = std::function<Json()>;
  Field(std::string k, bool is_required, Reading reading, Schema of = {})
      : key(std::move(k)),
        required(is_required),
        read(std::move(reading)),
        schema(std::move(of)) {}

  std::string key;
  bool required = false;
  Reading read;
  Schema schema;
};

/// Checks that `j` is an object without unknown and missing keys, then reads
/// the present members in the order of `fields`. `what` names the object in
/// plan wording ("a robot"). Records: null members count as absent.
bool read_object(Reader& r, const Json& j, const std::string& path,
                 const std::vector<Field>& fields,
                 const std::string& what = {});

// ---------------------------------------------------------------------------
// JSON Schema (draft 2020-12) of what the readers above accept, for the
// tables of a format that publishes one. Each takes an optional description.

/// A number within `bound` (and ±kMaxMagnitude when the bound says so).
Json number_schema(const Bound& bound, const std::string& description = {});
/// An integer in [lo, hi] (2.0 counts, as in read_integer of scenarios).
Json integer_schema(long long lo, long long hi = INT_MAX,
                    const std::string& description = {});
Json string_schema(const std::string& description = {});
/// A non-empty string (read_name).
Json name_schema(const std::string& description = {});
Json boolean_schema(const std::string& description = {});
/// [x, y] (read_point).
Json point_schema(const std::string& description = {});
Json array_schema(Json items, const std::string& description = {});
/// Distinct non-empty names (read_name_list).
Json name_list_schema(const std::string& description = {});
/// An object {name: value} whose keys are names.
Json map_schema(Json values, const std::string& description = {});
/// One of the alternatives (`anyOf`).
Json any_of_schema(std::vector<Json> alternatives,
                   const std::string& description = {});
/// The object read_object reads with `fields`: their schemas, the required
/// ones, no other key. Every field must have a schema.
Json object_schema(const std::vector<Field>& fields,
                   const std::string& description = {});

// ---------------------------------------------------------------------------
// Names.

/// The names a section declares, in order, with an index for lookups;
/// `known` is false when the section failed (references are then not
/// checked, to avoid cascades of errors).
class NameSet {
 public:
  NameSet() = default;
  explicit NameSet(bool is_known) : known(is_known) {}
  /// Adds a name (the first of equal names keeps the lookup).
  void add(const std::string& name);
  /// Index of `name`, or -1.
  int find(std::string_view name) const;
  const std::vector<std::string>& names() const { return names_; }
  size_t size() const { return names_.size(); }
  const std::string& operator[](size_t i) const { return names_[i]; }

  bool known = false;

 private:
  std::vector<std::string> names_;
  std::unordered_map<std::string, int> index_;
};

/// Remembers where each name was first declared; reports duplicates as
/// "<kind>.duplicate_<noun>".
class UniqueNames {
 public:
  explicit UniqueNames(std::string noun) : noun_(std::move(noun)) {}
  bool add(Reader& r, const std::string& name, const std::string& path);

 private:
  std::string noun_;
  std::unordered_map<std::string, std::string> first_;
};

/// A list of distinct non-empty names ("labels", "capabilities").
std::vector<std::string> read_name_list(Reader& r, const Json& j,
                                        const std::string& path,
                                        const std::string& noun);

/// Index of `name` in `names`, or -1 after reporting "<kind>.unknown_<noun>"
/// ("unknown <noun> 'x'; did you mean 'y'?").
int resolve(Reader& r, const std::string& name, const std::string& path,
            const NameSet& names, const std::string& noun);

/// A name read from `j` and resolved in `set` (-1 if it is not a name, or if
/// the set is not known).
int resolve_json(Reader& r, const Json& j, const std::string& path,
                 const NameSet& set, const std::string& noun);

}  // namespace catlas::detail::json_reader
