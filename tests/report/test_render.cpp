#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "catlas/belief.hpp"
#include "catlas/io.hpp"
#include "catlas/loop.hpp"
#include "catlas/render.hpp"
#include "catlas/scenario.hpp"
#include "plan/schedule.hpp"
#include "planner/candidates.hpp"
#include "temp_dir.hpp"

using namespace catlas;
using namespace catlas::detail;

namespace {

// A small XML well-formedness check: one root element, balanced tags, quoted
// attributes without duplicates, and `&` / `<` only as markup or entities.
// Returns "" when well-formed, else what is wrong.
class XmlChecker {
 public:
  explicit XmlChecker(const std::string& text) : s_(text) {}

  std::string check() {
    std::vector<std::string> open;
    int roots = 0;
    while (i_ < s_.size()) {
      if (s_[i_] != '<') {
        if (open.empty() && !std::isspace(static_cast<unsigned char>(s_[i_])))
          return fail("text outside the root element");
        if (std::string e = character_data('<'); !e.empty()) return e;
        continue;
      }
      if (starts("<?")) {
        if (!skip_past("?>")) return fail("unterminated <?");
      } else if (starts("<!--")) {
        if (!skip_past("-->")) return fail("unterminated comment");
      } else if (starts("</")) {
        i_ += 2;
        const std::string name = read_name();
        skip_space();
        if (i_ >= s_.size() || s_[i_] != '>') return fail("bad end tag");
        ++i_;
        if (open.empty() || open.back() != name)
          return fail("end tag </" + name + "> does not match");
        open.pop_back();
      } else {
        ++i_;
        const std::string name = read_name();
        if (name.empty()) return fail("bad tag name");
        if (open.empty() && ++roots > 1) return fail("second root element");
        std::set<std::string> attributes;
        while (true) {
          skip_space();
          if (starts("/>") || starts(">")) break;
          const std::string attr = read_name();
          if (attr.empty()) return fail("bad attribute in <" + name + ">");
          if (!attributes.insert(attr).second)
            return fail("duplicate attribute " + attr);
          skip_space();
          if (i_ >= s_.size() || s_[i_] != '=')
            return fail("attribute " + attr + " without =");
          ++i_;
          skip_space();
          if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\''))
            return fail("unquoted attribute " + attr);
          const char quote = s_[i_++];
          if (std::string e = character_data(quote); !e.empty()) return e;
          if (i_ >= s_.size()) return fail("unterminated attribute " + attr);
          ++i_;
        }
        if (starts("/>")) {
          i_ += 2;
        } else {
          ++i_;
          open.push_back(name);
        }
      }
    }
    if (!open.empty()) return fail("unclosed <" + open.back() + ">");
    return roots == 1 ? "" : fail("no root element");
  }

 private:
  bool starts(const char* p) const {
    return s_.compare(i_, std::strlen(p), p) == 0;
  }
  bool skip_past(const char* p) {
    const size_t at = s_.find(p, i_);
    if (at == std::string::npos) return false;
    i_ = at + std::strlen(p);
    return true;
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
      ++i_;
  }
  std::string read_name() {
    const size_t begin = i_;
    while (i_ < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[i_])) ||
            std::strchr("-_:.", s_[i_])))
      ++i_;
    return s_.substr(begin, i_ - begin);
  }
  // Text or an attribute value up to `end` (not consumed).
  std::string character_data(char end) {
    while (i_ < s_.size() && s_[i_] != end) {
      if (s_[i_] == '<') return fail("raw < in text or attribute");
      if (s_[i_] == '&') {
        const size_t semi = s_.find(';', i_);
        if (semi == std::string::npos) return fail("unterminated entity");
        const std::string entity = s_.substr(i_ + 1, semi - i_ - 1);
        static const std::set<std::string> kNamed = {"amp", "lt", "gt", "quot",
                                                     "apos"};
        const bool numeric =
            entity.size() > 1 && entity[0] == '#' &&
            entity.find_first_not_of("0123456789", 1) == std::string::npos;
        if (!kNamed.count(entity) && !numeric)
          return fail("bad entity &" + entity + ";");
        i_ = semi;
      }
      ++i_;
    }
    return "";
  }
  std::string fail(const std::string& what) const {
    return what + " at offset " + std::to_string(i_);
  }

  const std::string& s_;
  size_t i_ = 0;
};

std::string xml_error(const std::string& text) {
  return XmlChecker(text).check();
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size()))
    ++n;
  return n;
}

// The value of attribute `name` in the first element containing `marker`.
std::string attribute_after(const std::string& text, const std::string& marker,
                            const std::string& name) {
  const size_t at = text.find(marker);
  if (at == std::string::npos) return "<no " + marker + ">";
  const size_t begin = text.find(name + "=\"", at);
  if (begin == std::string::npos) return "<no " + name + ">";
  const size_t value = begin + name.size() + 2;
  return text.substr(value, text.find('"', value) - value);
}

std::string example(const std::string& name) {
  return std::string(CATLAS_SOURCE_DIR) + "/examples/" + name;
}

// A line a - b - c (no geometry) with resource h1 at c, and a state whose
// id and label need escaping.
Scenario line_scenario(const std::string& middle) {
  return parse_scenario(R"json({
    "name": "render <test> & co",
    "environment": {
      "states": [{"id": "a"}, {"id": ")json" +
                            middle + R"json(", "labels": ["x\"y"]},
                 {"id": "c", "labels": ["site"]}],
      "edges": [{"from": "a", "to": "a", "weight": 1},
                {"from": "a", "to": ")json" +
                            middle + R"json(", "weight": 1},
                {"from": ")json" +
                            middle + R"json(", "to": "c", "weight": 2}]
    },
    "resources": [{"name": "h1", "divisible": true}],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 10}],
    "robots": [{"class": "A", "start": "a", "count": 2}],
    "truth": {"h1": {"c": 6}},
    "specification": "F[0,3] T(1, site, {(x,1)}, {(h1,1)})"
  })json",
                        "<render-test>");
}

nlohmann::json hand_result() {
  return nlohmann::json::parse(R"json({
    "scenario": "tiny", "seed": 7, "converged": true, "interrupted": false,
    "iterations": [
      {"iteration": 0, "alpha": 1, "status": "optimal",
       "satisfaction_planned": 0, "satisfaction_executed": 0,
       "exploration": 0.5, "estimation_error": {"h1": 4, "h2": 3},
       "solve_seconds": 0.25},
      {"iteration": 1, "alpha": 0.8, "status": "optimal",
       "satisfaction_planned": 0.5, "satisfaction_executed": 0.4,
       "exploration": 0.25, "estimation_error": {"h1": 2, "h2": 1},
       "solve_seconds": 0.5},
      {"iteration": 2, "alpha": 0.64, "status": "optimal",
       "satisfaction_planned": 1, "satisfaction_executed": 1,
       "exploration": 0.125, "estimation_error": {"h1": 1, "h2": 0.5},
       "solve_seconds": 0.75}
    ],
    "oracle": {"satisfaction": 1}
  })json");
}

}  // namespace

TEST_CASE("the test's XML checker rejects malformed documents", "[render]") {
  CHECK(xml_error("<a x=\"1\"><b/>t &amp; &#38;</a>").empty());
  CHECK_FALSE(xml_error("<a><b></a>").empty());
  CHECK_FALSE(xml_error("<a x=1/>").empty());
  CHECK_FALSE(xml_error("<a x=\"1\" x=\"2\"/>").empty());
  CHECK_FALSE(xml_error("<a>x & y</a>").empty());
  CHECK_FALSE(xml_error("<a t=\"<\"/>").empty());
  CHECK_FALSE(xml_error("<a/><b/>").empty());
}

TEST_CASE("xml_escape and svg_number", "[render]") {
  CHECK(xml_escape("a<b>&\"c'") == "a&lt;b&gt;&amp;&quot;c&apos;");
  CHECK(svg_number(1.0) == "1");
  CHECK(svg_number(2.345) == "2.35");
  CHECK(svg_number(-0.001) == "0");
  CHECK(svg_number(0.5) == "0.5");
  CHECK(svg_number(NAN) == "0");
}

TEST_CASE("a chart has round ticks, one line and a marker per point",
          "[render]") {
  ChartPanel p;
  p.title = "t";
  p.x_label = "iteration";
  p.y_label = "value";
  ChartSeries s;
  s.name = "s";
  s.x = {0, 1, 2, 3};
  s.y = {0, 0.5, 0.25, 1};
  p.series = {s};
  const std::string svg = render_charts_svg({p});
  INFO(svg);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<g class=\"panel\"") == 1);
  CHECK(count(svg, "<path class=\"series-line\"") == 1);
  CHECK(count(svg, "<circle") == 4);
  // y 0..1 in steps of 0.2; x 0..3 in whole steps (all x are integers).
  for (const char* label :
       {">0<", ">0.2<", ">0.4<", ">0.6<", ">0.8<", ">1<", ">2<", ">3<"})
    CHECK(count(svg, label) >= 1);
  CHECK(count(svg, ">0.5<") == 0);
  // Plot area x 64..422, y 34..274: (0, 0) is the lower left corner and
  // (3, 1) the upper right one.
  const std::string d = attribute_after(svg, "class=\"series-line\"", "d");
  CHECK(d.rfind("M64 274 L", 0) == 0);
  CHECK(d.size() > 9);
  CHECK(d.substr(d.size() - 6) == "422 34");
}

TEST_CASE("charts with empty, single-point, constant and NaN series",
          "[render]") {
  ChartPanel empty;
  empty.title = "empty";
  ChartPanel odd;
  odd.title = "odd <series> & more";
  ChartSeries none;
  none.name = "none";
  ChartSeries single;
  single.name = "single";
  single.x = {2};
  single.y = {5};
  ChartSeries constant;
  constant.name = "a<b&c";
  constant.x = {0, 1, 2};
  constant.y = {3, 3, 3};
  odd.series = {none, single, constant};
  ChartPanel gaps;
  ChartSeries gap;
  gap.name = "gap";
  gap.x = {0, 1, 2, 3, 4};
  gap.y = {1, 2, NAN, 4, INFINITY};
  gap.dashed = true;
  gaps.series = {gap};
  const std::string svg = render_charts_svg({empty, odd, gaps});
  INFO(svg);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<g class=\"panel\"") == 3);
  CHECK(count(svg, "nan") == 0);
  CHECK(count(svg, "inf") == 0);
  CHECK(count(svg, "a&lt;b&amp;c") == 2);  // series group and legend
  CHECK(count(svg, "odd &lt;series&gt; &amp; more") == 1);
  // The NaN breaks the line: two sub-paths; the infinite point is dropped.
  const std::string d = attribute_after(svg, "data-name=\"gap\"", "d");
  CHECK(count(d, "M") == 2);
  CHECK(count(d, "L") == 1);
  CHECK(count(svg, "stroke-dasharray") == 2);  // the line and its legend
  CHECK(render_charts_svg({}).find("<svg") != std::string::npos);
}

TEST_CASE("the map of tiny-line draws a hand-checked trajectory", "[render]") {
  const Scenario sc = load_scenario(example("tiny-line.json"));
  Plan plan;
  plan.horizon = sc.horizon;
  RobotPlan rp;
  rp.id = "a.1";
  rp.cls = "a";
  rp.start = "q1";
  for (const char* q : {"q1", "q2", "q3", "q3", "q3"})
    rp.timeline.push_back(PlanStep::at(q));
  plan.robots = {rp};
  MapLayers layers;
  layers.plan = plan;
  const std::string svg = render_map_svg(sc, layers);
  INFO(svg);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<polygon class=\"state\"") == 3);
  CHECK(count(svg, "<path class=\"robot\"") == 1);
  CHECK(count(svg, "data-robot=\"a.1\"") == 1);
  // Cells of side 1 around x = 0, 1, 2 at 70 px per unit, from (16, 34):
  // centres (51, 69), (121, 69), (191, 69).
  CHECK(attribute_after(svg, "class=\"robot\"", "d") ==
        "M51 69 L121 69 L191 69");
  CHECK(count(svg, "class=\"robot-start\"") == 1);
  CHECK(count(svg, "class=\"robot-end\"") == 1);
  CHECK(count(svg, ">goal<") == 1);  // the label in the legend
}

TEST_CASE("the planetary map has one robot path per robot", "[render]") {
  const Scenario sc = load_scenario(example("planetary.json"));
  const Plan plan = to_plan(sc, waiting_plan(sc));
  REQUIRE(plan.robots.size() == 9);
  MapLayers layers;
  layers.plan = plan;
  layers.stocks = sc.truth;
  const std::string svg = render_map_svg(sc, layers);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<path class=\"robot\"") == 9);
  for (const auto& r : sc.robots)
    CHECK(count(svg, "data-robot=\"" + r.id + "\"") == 1);
  CHECK(count(svg, "<polygon class=\"state\"") == sc.env.num_states());
  // One bar per non-zero truth entry.
  CHECK(count(svg, "class=\"stock\"") == (sc.truth.array() > 0).count());
  // Craters (no edges) are drawn as impassable.
  CHECK(count(svg, "no edges (impassable)") == 1);

  // A uniform Ω shades every state with edges, and no crater.
  int passable = 0;
  for (int q = 0; q < sc.env.num_states(); ++q)
    if (!sc.env.out_edges(q).empty() || !sc.env.in_edges(q).empty()) ++passable;
  REQUIRE(passable < sc.env.num_states());
  MapLayers shaded;
  shaded.omega =
      Eigen::VectorXd::Constant(sc.env.num_states(), 1.0 / sc.env.num_states());
  CHECK(count(render_map_svg(sc, shaded), "class=\"omega\"") == passable);
}

TEST_CASE("map text is escaped and states without geometry get a layout",
          "[render]") {
  const Scenario sc = line_scenario("b<&>");
  MapLayers layers;
  layers.title = "t <&>";
  Plan plan = to_plan(sc, waiting_plan(sc));
  REQUIRE(plan.robots.size() == 2);
  plan.robots[1].id = "A.<2>";
  layers.plan = plan;
  layers.stocks = sc.truth;
  Eigen::VectorXd omega(3);
  omega << 0.5, 0.25, 0;
  layers.omega = omega;
  const std::string svg = render_map_svg(sc, layers);
  INFO(svg);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "b<&>") == 0);
  CHECK(count(svg, "data-state=\"b&lt;&amp;&gt;\"") == 1);
  CHECK(count(svg, "x&quot;y") >= 1);
  CHECK(count(svg, "data-robot=\"A.&lt;2&gt;\"") == 1);
  CHECK(count(svg, "t &lt;&amp;&gt;") == 1);
  // Three distinct cells in breadth-first layers.
  std::set<std::string> cells;
  for (size_t at = svg.find("class=\"state\""); at != std::string::npos;
       at = svg.find("class=\"state\"", at + 1))
    cells.insert(attribute_after(svg.substr(at), "class", "points"));
  CHECK(cells.size() == 3);
  // Ω shading on the two states with Ω > 0, the largest at 0.7 opacity.
  CHECK(count(svg, "class=\"omega\"") == 2);
  CHECK(attribute_after(svg, "class=\"omega\"", "fill-opacity") == "0.7");
  CHECK(count(svg, "class=\"stock\"") == 1);
  CHECK(count(svg, ">2<") == 1);  // the weight of the edge b -> c
}

TEST_CASE("a plan naming an unknown state is an input error", "[render]") {
  const Scenario sc = load_scenario(example("tiny-line.json"));
  Plan plan = to_plan(sc, waiting_plan(sc));
  REQUIRE(plan.robots.size() == 1);
  plan.robots[0].timeline[1] = PlanStep::at("q9");
  plan.robots[0].timeline[2] = PlanStep::edge("q1", "nowhere");
  MapLayers layers;
  layers.plan = plan;
  layers.plan_file = "p.json";
  try {
    render_map_svg(sc, layers);
    FAIL("no InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 2);
    CHECK(e.id() == "render.plan");
    CHECK(e.diagnostics()[0].location.to_string() ==
          "p.json /robots/0/timeline/1");
    CHECK(e.diagnostics()[1].location.json_path == "/robots/0/timeline/2");
  }
}

TEST_CASE("the run curves have two panels and the oracle dashed", "[render]") {
  const std::string svg = render_run_svg(hand_result());
  INFO(svg);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<g class=\"panel\"") == 2);
  for (const char* name : {"planned", "executed", "oracle", "h1", "h2"})
    CHECK(count(svg, std::string("<g class=\"series\" data-name=\"") + name +
                         "\"") == 1);
  const size_t oracle = svg.find("data-name=\"oracle\"");
  REQUIRE(oracle != std::string::npos);
  const std::string group =
      svg.substr(oracle, svg.find("</g>", oracle) - oracle);
  CHECK(count(group, "stroke-dasharray") == 1);
  // The oracle line is horizontal at satisfaction 1 (the top, y = 34),
  // from iteration 0 to 2.
  CHECK(attribute_after(group, "series-line", "d") == "M64 34 L422 34");
}

TEST_CASE("render_run_svg reads what the loop writes", "[render]") {
  const Scenario sc = load_scenario(example("tiny-line.json"));
  LoopResult r;
  IterationRecord it;
  it.satisfaction_planned = 1;
  it.satisfaction_executed = 1;
  r.iterations = {it};
  r.oracle_satisfaction = 1;
  const std::string svg = render_run_svg(to_json(sc, 1, r));
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<g class=\"panel\"") == 2);
}

// --- dynamics ---
TEST_CASE("the run curves show the truth only when it changes",
          "[render][dynamics]") {
  nlohmann::json j = hand_result();
  for (auto& it : j["iterations"]) it["truth_total"] = {{"h1", 6}, {"h2", 2}};
  CHECK(count(render_run_svg(j), "<g class=\"panel\"") == 2);  // constant
  j["iterations"][1]["truth_total"]["h1"] = 3;
  j["iterations"][2]["truth_total"]["h1"] = 4.5;
  const std::string svg = render_run_svg(j);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<g class=\"panel\"") == 3);
  CHECK(count(svg, "True amount before each iteration") == 1);
  CHECK(count(svg, "<g class=\"series\" data-name=\"h1\"") == 2);
  j["iterations"][2]["truth_total"]["h2"] = "lots";
  try {
    render_run_svg(j, "r.json");
    FAIL("no InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics()[0].location.json_path ==
          "/iterations/2/truth_total/h2");
  }
}
// --- end dynamics ---

TEST_CASE("a malformed result is an input error with the JSON path",
          "[render]") {
  nlohmann::json j = hand_result();
  j["iterations"][1]["satisfaction_planned"] = "high";
  j["iterations"][0].erase("estimation_error");
  j["iterations"][2]["estimation_error"]["h/1"] = nullptr;
  try {
    render_run_svg(j, "r.json");
    FAIL("no InputError");
  } catch (const InputError& e) {
    REQUIRE(e.diagnostics().size() == 3);
    CHECK(e.id() == "render.result");
    CHECK(e.diagnostics()[0].location.to_string() == "r.json /iterations/0");
    CHECK(e.diagnostics()[0].message.find("estimation_error") !=
          std::string::npos);
    CHECK(e.diagnostics()[1].location.json_path ==
          "/iterations/1/satisfaction_planned");
    CHECK(e.diagnostics()[1].message == "expected a number, found a string");
    CHECK(e.diagnostics()[2].location.json_path ==
          "/iterations/2/estimation_error/h~11");
  }
  CHECK_THROWS_AS(render_run_svg(nlohmann::json::array()), InputError);
  CHECK_THROWS_AS(render_run_svg(nlohmann::json::object()), InputError);
  nlohmann::json bad_oracle = hand_result();
  bad_oracle["oracle"] = 1;
  CHECK_THROWS_AS(render_run_svg(bad_oracle), InputError);
}

TEST_CASE("the run report writes its pictures and only its files", "[render]") {
  namespace fs = std::filesystem;
  const catlas_test::TempDir tmp("catlas-render-report-test");
  const fs::path& dir = tmp.path;
  { std::ofstream(dir / "mine.txt") << "keep"; }
  const Scenario sc = line_scenario("b");
  nlohmann::json result = hand_result();
  const Plan plan = to_plan(sc, waiting_plan(sc));
  Belief belief = make_prior(sc);
  write_run_report(dir.string(), sc, result, {Plan{}, plan}, &belief);
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files.insert(e.path().filename().string());
  CHECK(files == std::set<std::string>{"index.html", "map-belief.svg",
                                       "map-truth.svg", "mine.txt",
                                       "plan-1.svg", "run.svg"});
  CHECK(read_text_file((dir / "mine.txt").string()) == "keep");
  const std::string html = read_text_file((dir / "index.html").string());
  CHECK(xml_error(html.substr(html.find("<html"))).empty());
  CHECK(count(html, "<img src=\"run.svg\"") == 1);
  CHECK(count(html, "<img src=\"plan-1.svg\"") == 1);
  CHECK(count(html, "<tr>") == 4);            // header and three iterations
  CHECK(count(html, "<td>0.400</td>") == 1);  // executed in iteration 1
  CHECK(count(html, "<script") == 0);
  CHECK(count(html, "http") == 0);
  for (const auto& f :
       {"run.svg", "map-truth.svg", "map-belief.svg", "plan-1.svg"})
    CHECK(xml_error(read_text_file((dir / f).string())).empty());
  CHECK(count(read_text_file((dir / "plan-1.svg").string()),
              "<path class=\"robot\"") == 2);
  // is_run_report_file names exactly these (for a run of two iterations).
  for (const std::string& f : files)
    CHECK(is_run_report_file(f, 2) == (f != "mine.txt"));
  CHECK(!is_run_report_file("plan-2.svg", 2));
  CHECK(is_run_report_file("plan-2.svg", 3));
  for (const char* other : {"plan-.svg", "plan-01.svg", "plan-x.svg",
                            "plan-1.svg.tmp", "index.htm", "plan-1"})
    CHECK(!is_run_report_file(other, 100));
  fs::remove_all(dir);
}

TEST_CASE("the map outlines the exchange states only with the rule in force",
          "[render][exchange]") {
  const Scenario plain = load_scenario(example("tiny-carry.json"));
  const Scenario sc = load_scenario(std::string(CATLAS_SOURCE_DIR) +
                                    "/tests/cli/data/tiny-carry-exchange.json");
  const std::string without = render_map_svg(plain, MapLayers{});
  CHECK(count(without, "class=\"exchange\"") == 0);
  CHECK(count(without, "exchange state") == 0);
  const std::string svg = render_map_svg(sc, MapLayers{});
  INFO(svg);
  CHECK(xml_error(svg).empty());
  CHECK(count(svg, "<polygon class=\"exchange\"") == 2);  // q1 and q4
  CHECK(count(svg, ">exchange state<") == 1);             // the legend
  CHECK(count(svg, "q4 depot (exchange state)") == 1);
}
