#include "catlas/milp.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_set>

namespace catlas {

int MilpModel::add_row(std::string name, const LinExpr& expr, double lo,
                       double hi) {
  CATLAS_CHECK(lo <= hi, "row " + name + " has lo > hi (or a NaN bound)");
  std::vector<std::pair<int, double>> terms = expr.terms;
  for (const auto& [j, c] : terms) {
    CATLAS_CHECK(j >= 0 && j < num_variables(),
                 "row " + name + " uses unknown column " + std::to_string(j));
    CATLAS_CHECK(std::isfinite(c), "row " + name + " has a non-finite coef");
  }
  // Rows usually come sorted; stable: duplicates are summed in input order.
  auto by_column = [](const auto& a, const auto& b) {
    return a.first < b.first;
  };
  if (!std::is_sorted(terms.begin(), terms.end(), by_column))
    std::stable_sort(terms.begin(), terms.end(), by_column);
  Row row{std::move(name), lo, hi, {}, {}};
  row.index.reserve(terms.size());
  row.coef.reserve(terms.size());
  for (size_t i = 0; i < terms.size();) {
    int j = terms[i].first;
    double sum = 0;
    for (; i < terms.size() && terms[i].first == j; ++i) sum += terms[i].second;
    if (sum == 0) continue;
    row.index.push_back(j);
    row.coef.push_back(sum);
  }
  rows_.push_back(std::move(row));
  return num_rows() - 1;
}

int MilpModel::num_integer() const {
  return static_cast<int>(std::count_if(
      vars_.begin(), vars_.end(),
      [](const Variable& v) { return v.type != VarType::kContinuous; }));
}

bool MilpModel::has_priorities() const {
  return std::any_of(vars_.begin(), vars_.end(),
                     [](const Variable& v) { return v.priority > 0; });
}

double MilpModel::objective_value(const std::vector<double>& x) const {
  CATLAS_CHECK(x.size() == vars_.size(), "assignment has the wrong size");
  double value = offset_;
  for (size_t j = 0; j < vars_.size(); ++j) value += vars_[j].obj * x[j];
  return value;
}

double MilpModel::max_violation(const std::vector<double>& x) const {
  CATLAS_CHECK(x.size() == vars_.size(), "assignment has the wrong size");
  double worst = 0;
  for (size_t j = 0; j < vars_.size(); ++j) {
    const Variable& v = vars_[j];
    worst = std::max({worst, v.lb - x[j], x[j] - v.ub});
    if (v.type != VarType::kContinuous)
      worst = std::max(worst, std::abs(x[j] - std::round(x[j])));
  }
  for (const Row& r : rows_) {
    double activity = 0;
    for (size_t i = 0; i < r.index.size(); ++i)
      activity += r.coef[i] * x[r.index[i]];
    worst = std::max({worst, r.lo - activity, activity - r.hi});
  }
  return worst;
}

void MilpModel::validate_names() const {
  std::unordered_set<std::string> seen;
  for (const Variable& v : vars_)
    if (!seen.insert(v.name).second)
      throw InternalError("duplicate variable name '" + v.name + "'");
  seen.clear();
  for (const Row& r : rows_)
    if (!seen.insert(r.name).second)
      throw InternalError("duplicate row name '" + r.name + "'");
}

namespace {

// Shortest decimal text that reads back as the same double.
std::string number(double v) {
  char buf[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// Makes names acceptable to a file format and unique within `taken`: `fix`
// rewrites a name (it may return ""), empty results become
// `<fallback><index>`, clashes get a "~<n>" suffix.
template <class Fix>
std::vector<std::string> safe_names(const std::vector<std::string>& names,
                                    const std::string& fallback, Fix fix,
                                    std::unordered_set<std::string>& taken) {
  std::vector<std::string> out;
  out.reserve(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    std::string base = fix(names[i]);
    if (base.empty()) base = fallback + std::to_string(i);
    std::string name = base;
    for (int n = 2; !taken.insert(name).second; ++n)
      name = base + "~" + std::to_string(n);
    out.push_back(std::move(name));
  }
  return out;
}

// CPLEX LP names as CoinLpIO accepts them: letters, digits and
// "!#$%&(),.;?@_'`{}~, not starting with a digit or '.', at most 100
// characters, and no keyword of the format.
std::string lp_name(const std::string& name) {
  static const std::string kExtra = "\"!#$%&(),.;?@_'`{}~";
  static const std::unordered_set<std::string> kKeywords = {
      "st",       "s.t.",     "st.",      "subject",  "such",     "to",
      "that",     "bound",    "bounds",   "general",  "generals", "gen",
      "integer",  "integers", "int",      "binary",   "binaries", "bin",
      "end",      "free",     "inf",      "infinity", "min",      "max",
      "minimize", "maximize", "minimise", "maximise", "minimum",  "maximum",
      "semi",     "semis",    "sos"};
  std::string out;
  for (char c : name) {
    if (c == '[') c = '(';
    if (c == ']') c = ')';
    bool ok = std::isalnum(static_cast<unsigned char>(c)) ||
              kExtra.find(c) != std::string::npos;
    out += ok ? c : '_';
  }
  std::string lower = out;
  for (char& c : lower) c = static_cast<char>(std::tolower(c));
  if (!out.empty() && (std::isdigit(static_cast<unsigned char>(out[0])) ||
                       out[0] == '.' || kKeywords.count(lower)))
    out = "_" + out;
  if (out.size() > 90) out.resize(90);  // room for a "~<n>" suffix
  return out;
}

// Free MPS names: no white space.
std::string mps_name(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return out;
}

std::vector<std::string> variable_names(const MilpModel& model) {
  std::vector<std::string> names;
  for (const Variable& v : model.variables()) names.push_back(v.name);
  return names;
}

std::vector<std::string> row_names(const MilpModel& model) {
  std::vector<std::string> names;
  for (const Row& r : model.rows()) names.push_back(r.name);
  return names;
}

// Writes `text` to `path` through a temporary file renamed into place.
void write_file(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError("io.write", SourceLocation{path, 0, 0, {}},
                       "cannot write the file (is the directory writable?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError("io.write", SourceLocation{path, 0, 0, {}},
                     "cannot replace the file with the written temporary");
  }
}

bool is_binary01(const Variable& v) {
  return v.type == VarType::kBinary && v.lb == 0 && v.ub == 1;
}

// Appends " + c name" terms, breaking lines now and then.
void lp_terms(std::ostringstream& out, const std::vector<int>& index,
              const std::vector<double>& coef,
              const std::vector<std::string>& names) {
  for (size_t i = 0; i < index.size(); ++i) {
    if (i > 0 && i % 8 == 0) out << "\n  ";
    double c = coef[i];
    out << (c < 0 ? " - " : " + ") << number(std::abs(c)) << ' '
        << names[index[i]];
  }
}

}  // namespace

void write_lp(const MilpModel& model, const std::string& path) {
  std::unordered_set<std::string> taken;
  std::vector<std::string> col =
      safe_names(variable_names(model), "x", lp_name, taken);
  // The offset is written as the cost of a column fixed at 1: the cbc
  // program drops the constant term of a minimised objective. The column
  // also fills empty expressions in a model without columns.
  std::string one = safe_names({"_one"}, "one", lp_name, taken)[0];
  taken = {"obj"};
  std::vector<std::string> row =
      safe_names(row_names(model), "r", lp_name, taken);

  const auto& vars = model.variables();
  std::vector<char> used(vars.size(), 0);
  for (const Row& r : model.rows())
    for (int j : r.index) used[j] = 1;
  const double offset = model.objective_offset();
  bool need_one = vars.empty() || offset != 0;

  std::ostringstream out;
  out.precision(17);
  out << "\\ written by catlas\n"
      << (model.sense() == Sense::kMaximize ? "Maximize\n" : "Minimize\n")
      << " obj:";
  // Columns in no row appear in the objective (0 if need be) so that the
  // reader declares them.
  std::vector<int> index;
  std::vector<double> coef;
  for (size_t j = 0; j < vars.size(); ++j)
    if (vars[j].obj != 0 || !used[j]) {
      index.push_back(static_cast<int>(j));
      coef.push_back(vars[j].obj);
    }
  if (index.empty() && offset == 0) out << " 0 " << one;  // no column at all
  lp_terms(out, index, coef, col);
  if (offset != 0)
    out << (offset < 0 ? " - " : " + ") << number(std::abs(offset)) << ' '
        << one;
  out << "\nSubject To\n";
  for (size_t i = 0; i < model.rows().size(); ++i) {
    const Row& r = model.rows()[i];
    bool has_lo = r.lo != -kInf, has_hi = r.hi != kInf;
    if (!has_lo && !has_hi) {
      out << "\\ free row " << row[i] << " omitted\n";
      continue;
    }
    auto write_row = [&](const std::string& name, const char* op, double rhs) {
      out << ' ' << name << ':';
      if (r.index.empty()) out << " 0 " << (vars.empty() ? one : col[0]);
      lp_terms(out, r.index, r.coef, col);
      out << ' ' << op << ' ' << number(rhs) << '\n';
    };
    if (has_lo && has_hi && r.lo == r.hi) {
      write_row(row[i], "=", r.lo);
    } else if (has_lo && has_hi) {  // ranged: two rows
      std::vector<std::string> both =
          safe_names({row[i] + "_lo", row[i] + "_hi"}, "r", lp_name, taken);
      write_row(both[0], ">=", r.lo);
      write_row(both[1], "<=", r.hi);
    } else {
      write_row(row[i], has_lo ? ">=" : "<=", has_lo ? r.lo : r.hi);
    }
  }
  out << "Bounds\n";
  auto bound = [](double v) {
    return v == kInf    ? std::string("+inf")
           : v == -kInf ? std::string("-inf")
                        : number(v);
  };
  for (size_t j = 0; j < vars.size(); ++j) {
    const Variable& v = vars[j];
    if (is_binary01(v)) continue;
    if (v.type == VarType::kContinuous && v.lb == 0 && v.ub == kInf) continue;
    if (v.lb == -kInf && v.ub == kInf)
      out << ' ' << col[j] << " free\n";
    else if (v.lb == v.ub)
      out << ' ' << col[j] << " = " << number(v.lb) << '\n';
    else
      out << ' ' << bound(v.lb) << " <= " << col[j] << " <= " << bound(v.ub)
          << '\n';
  }
  if (need_one) out << ' ' << one << " = 1\n";
  // A binary column with other bounds than [0, 1] (fixed) is written as a
  // general integer: the Binary section would reset its bounds.
  for (bool binary : {false, true}) {
    bool header = false;
    for (size_t j = 0; j < vars.size(); ++j) {
      if (vars[j].type == VarType::kContinuous ||
          is_binary01(vars[j]) != binary)
        continue;
      if (!header) out << (binary ? "Binary\n" : "General\n");
      header = true;
      out << ' ' << col[j] << '\n';
    }
  }
  out << "End\n";
  write_file(path, out.str());
}

void write_mps(const MilpModel& model, const std::string& path) {
  std::unordered_set<std::string> taken;
  std::vector<std::string> col =
      safe_names(variable_names(model), "C", mps_name, taken);
  taken = {"obj"};
  std::vector<std::string> row =
      safe_names(row_names(model), "R", mps_name, taken);
  const auto& vars = model.variables();
  const auto& rows = model.rows();

  // Column-wise entries.
  std::vector<std::vector<std::pair<int, double>>> entries(vars.size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < rows[i].index.size(); ++k)
      entries[rows[i].index[k]].emplace_back(static_cast<int>(i),
                                             rows[i].coef[k]);

  std::ostringstream out;
  out << "NAME catlas FREE\n"
      << "OBJSENSE\n    " << (model.sense() == Sense::kMaximize ? "MAX" : "MIN")
      << "\nROWS\n"
      << " N obj\n";
  auto is_free = [](const Row& r) { return r.lo == -kInf && r.hi == kInf; };
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    if (is_free(r)) continue;  // a free row constrains nothing
    const char* type = r.lo == r.hi ? "E" : r.lo != -kInf ? "G" : "L";
    out << ' ' << type << ' ' << row[i] << '\n';
  }
  out << "COLUMNS\n";
  bool in_marker = false;
  for (size_t j = 0; j < vars.size(); ++j) {
    bool integer = vars[j].type != VarType::kContinuous;
    if (integer != in_marker) {
      out << "    MARKER 'MARKER' " << (integer ? "'INTORG'" : "'INTEND'")
          << '\n';
      in_marker = integer;
    }
    bool any = false;
    if (vars[j].obj != 0) {
      out << "    " << col[j] << " obj " << number(vars[j].obj) << '\n';
      any = true;
    }
    for (const auto& [i, c] : entries[j]) {
      if (is_free(rows[i])) continue;
      out << "    " << col[j] << ' ' << row[i] << ' ' << number(c) << '\n';
      any = true;
    }
    if (!any) out << "    " << col[j] << " obj 0\n";  // declares the column
  }
  if (in_marker) out << "    MARKER 'MARKER' 'INTEND'\n";
  out << "RHS\n";
  // The reader subtracts the objective row's RHS: write minus the offset.
  if (model.objective_offset() != 0)
    out << "    rhs obj " << number(-model.objective_offset()) << '\n';
  std::ostringstream ranges;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    if (is_free(r)) continue;
    double rhs = r.lo != -kInf ? r.lo : r.hi;
    if (rhs != 0) out << "    rhs " << row[i] << ' ' << number(rhs) << '\n';
    if (r.lo != -kInf && r.hi != kInf && r.lo != r.hi)  // G row: [lo, lo+R]
      ranges << "    rng " << row[i] << ' ' << number(r.hi - r.lo) << '\n';
  }
  if (!ranges.str().empty()) out << "RANGES\n" << ranges.str();
  out << "BOUNDS\n";
  for (size_t j = 0; j < vars.size(); ++j) {
    const Variable& v = vars[j];
    bool integer = v.type != VarType::kContinuous;
    const std::string& n = col[j];
    if (v.lb == v.ub) {
      out << " FX bnd " << n << ' ' << number(v.lb) << '\n';
    } else if (is_binary01(v)) {
      out << " BV bnd " << n << '\n';
    } else if (v.lb == -kInf && v.ub == kInf) {
      out << " FR bnd " << n << '\n';
    } else if (integer || v.lb != 0 || v.ub != kInf) {
      if (v.lb == -kInf)
        out << " MI bnd " << n << '\n';
      else
        out << " LO bnd " << n << ' ' << number(v.lb) << '\n';
      if (v.ub == kInf)
        out << " PL bnd " << n << '\n';
      else
        out << " UP bnd " << n << ' ' << number(v.ub) << '\n';
    }
  }
  out << "ENDATA\n";
  write_file(path, out.str());
}

}  // namespace catlas
