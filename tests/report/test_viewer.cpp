// The plan step by step (report/frames.hpp), the frame at a time step, the
// HTML viewer, and the geometry of the static pictures (legend entries,
// amount labels, degenerate shapes).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "catlas/execution.hpp"
#include "catlas/formula.hpp"
#include "catlas/io.hpp"
#include "catlas/loop.hpp"
#include "catlas/monitor.hpp"
#include "catlas/render.hpp"
#include "catlas/scenario.hpp"
#include "report/frames.hpp"
#include "report/map_geometry.hpp"
#include "svg_shapes.hpp"
#include "temp_dir.hpp"

using namespace catlas;
using namespace catlas::detail;
using catlas_test::svg_group;
using catlas_test::svg_shapes;
using catlas_test::SvgShape;

namespace {

std::string source(const std::string& path) {
  return std::string(CATLAS_SOURCE_DIR) + "/" + path;
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size()))
    ++n;
  return n;
}

struct TinyCarry {
  Scenario sc = load_scenario(source("examples/tiny-carry.json"));
  Plan plan = load_plan(source("tests/cli/data/plan-tiny-carry.json"));
  Eigen::MatrixXd initial = declared_stocks(sc, plan);
};

// The weight of the edge u -> v.
int weight(const Scenario& sc, const std::string& u, const std::string& v) {
  return sc.env
      .edge(sc.env.find_edge(sc.env.find_state(u), sc.env.find_state(v)))
      .weight;
}

// The page's embedded data.
nlohmann::json page_data(const std::string& html) {
  const std::string open =
      "<script type=\"application/json\" id=\"catlas-data\">";
  const size_t begin = html.find(open);
  REQUIRE(begin != std::string::npos);
  const size_t from = begin + open.size();
  const std::string text =
      html.substr(from, html.find("</script>", from) - from);
  return nlohmann::json::parse(text);  // "<\/" is a JSON escape of "</"
}

}  // namespace

TEST_CASE("a plan step by step: positions, loads and stocks from the replay",
          "[render][viewer]") {
  const TinyCarry t;
  const report::PlanFrames f = report::plan_frames(t.sc, t.plan, t.initial);
  const MonitorReport mon = monitor_plan(t.sc, t.plan, t.initial);
  REQUIRE(mon.feasible);
  REQUIRE(f.report.feasible);
  CHECK(f.report.satisfaction == mon.satisfaction);
  const int K = t.sc.horizon, H = t.sc.num_resources();
  REQUIRE(f.robots.size() == t.plan.robots.size());
  REQUIRE(f.stocks.size() == static_cast<size_t>(K + 1));

  for (const report::RobotFrames& r : f.robots) {
    const RobotPlan& rp = t.plan.robots[r.plan_robot];
    CHECK(t.sc.robots[r.robot].id == rp.id);
    for (int k = 0; k <= K; ++k) {
      INFO(rp.id << " at k=" << k);
      const PlanStep& step = rp.timeline[k];
      if (step.on_edge()) {
        CHECK(r.at[k].state == -1);
        CHECK(t.sc.env.state(r.at[k].from).id == step.from);
        CHECK(t.sc.env.state(r.at[k].to).id == step.to);
        // Entered at the last step at `from`.
        int entered = k;
        while (rp.timeline[entered].on_edge()) --entered;
        CHECK(r.at[k].fraction ==
              Approx(double(k - entered) / weight(t.sc, step.from, step.to)));
      } else {
        CHECK(t.sc.env.state(r.at[k].state).id == step.state);
      }
      // What it carries away from k: the carries departed at or before k
      // that have not arrived by k (all taken: the plan is feasible).
      Eigen::VectorXd load = Eigen::VectorXd::Zero(H);
      for (const Carry& c : rp.carry)
        if (c.t <= k && k < c.t + weight(t.sc, c.from, c.to))
          for (const auto& [name, a] : c.amounts)
            load[t.sc.find_resource(name)] += a;
      CHECK((r.load[k] - load).norm() < 1e-12);
    }
  }
  // The carrier travels q2 -> q3 (weight 2) at k = 2, halfway.
  CHECK(f.robots[0].at[2].on_edge());
  CHECK(f.robots[0].at[2].fraction == 0.5);

  // The stocks after step k are the monitor's stocks at k + 1 (arrivals
  // included) less what arrives at k + 1; what lies on the states, on board
  // and was consumed adds up to the initial stocks at every step.
  for (int k = 0; k < K; ++k) {
    Eigen::MatrixXd arriving = Eigen::MatrixXd::Zero(H, t.sc.env.num_states());
    for (const RobotPlan& rp : t.plan.robots)
      for (const Carry& c : rp.carry)
        if (c.t + weight(t.sc, c.from, c.to) == k + 1)
          for (const auto& [name, a] : c.amounts)
            arriving(t.sc.find_resource(name), t.sc.env.find_state(c.to)) += a;
    INFO("k=" << k);
    CHECK((f.stocks[k] - (mon.stocks[k + 1] - arriving)).norm() < 1e-12);
  }
  const Task* task = nullptr;
  for_each_task(t.sc.formula, [&](const Task& x) { task = &x; });
  REQUIRE(f.claims.size() == 1);
  CHECK(f.claims[0].valid);
  CHECK(f.claims[0].counted == 1);
  CHECK(f.claims[0].region.size() == 1);
  for (int k = 0; k <= K; ++k) {
    Eigen::VectorXd held = Eigen::VectorXd::Zero(H);
    for (const report::RobotFrames& r : f.robots) held += r.load[k];
    Eigen::VectorXd consumed = Eigen::VectorXd::Zero(H);
    for (const report::ClaimFrames& c : f.claims)
      if (c.t <= k)
        for (const auto& [name, amount] : task->resources)
          consumed[t.sc.find_resource(name)] +=
              c.counted * amount * static_cast<double>(c.region.size());
    INFO("k=" << k);
    CHECK((f.stocks[k].rowwise().sum() + held + consumed -
           t.initial.rowwise().sum())
              .norm() < 1e-9);
  }
  CHECK(report::amounts_text(t.sc, f.robots[0].load[1]) == "2 box, 1.5 fuel");
}

TEST_CASE("partings: where the executed plan leaves the planned one",
          "[render][viewer]") {
  TinyCarry t;
  // Only one box at q1: the carrier takes 1 where the plan takes 2.
  Scenario short_world = t.sc;
  short_world.truth(0, short_world.env.find_state("q1")) = 1;
  const Execution run = execute_plan(short_world, t.plan);
  const report::PlanFrames planned =
      report::plan_frames(t.sc, t.plan, t.initial);
  const report::PlanFrames executed = report::plan_frames(
      t.sc, run.executed, declared_stocks(t.sc, run.executed));
  const std::vector<report::Parting> parts =
      report::partings(t.sc, planned, executed);
  REQUIRE(parts.size() == 1);
  CHECK(t.sc.robots[parts[0].robot].id == "carrier.1");
  CHECK(parts[0].t == 0);
  CHECK(parts[0].what == "carries 1 box, planned 2 box");

  // A robot that goes elsewhere parts where it is first elsewhere.
  Plan moved = t.plan;
  for (int k = 1; k <= t.sc.horizon; ++k)
    moved.robots[1].timeline[k] = PlanStep::at("q4");
  moved.robots[1].carry.clear();
  const std::vector<report::Parting> moves = report::partings(
      t.sc, planned, report::plan_frames(t.sc, moved, t.initial));
  REQUIRE(moves.size() >= 1);
  CHECK(t.sc.robots[moves.back().robot].id == "scout.1");
  CHECK(moves.back().t == 1);
  CHECK(moves.back().what == "at q4, planned at q3");
  CHECK(report::partings(t.sc, planned, planned).empty());
}

TEST_CASE("the frame at a time step draws the robots, stocks and claims then",
          "[render][viewer]") {
  const TinyCarry t;
  const report::MapGeometry geo = report::map_geometry(t.sc.env);
  MapLayers layers;
  layers.plan = t.plan;
  layers.stocks = t.initial;
  layers.time = 2;
  const std::string svg = render_map_svg(t.sc, layers);
  INFO(svg);
  CHECK(count(svg, "tiny-carry at t = 2") == 1);
  std::vector<SvgShape> robots;
  for (const SvgShape& s : svg_shapes(svg))
    if (s.tag == "circle" && s.has("data-robot")) robots.push_back(s);
  REQUIRE(robots.size() == 2);
  // The carrier halfway along q2 -> q3, the scout at q3.
  const Point q2 = geo.center(t.sc.env.find_state("q2"));
  const Point q3 = geo.center(t.sc.env.find_state("q3"));
  CHECK(robots[0].get("data-robot") == "carrier.1");
  CHECK(robots[0].number("cx") == Approx((q2.x + q3.x) / 2).margin(0.01));
  CHECK(robots[0].number("cy") == Approx((q2.y + q3.y) / 2).margin(0.01));
  const report::Box b3 = geo.box(t.sc.env.find_state("q3"));
  CHECK(b3.contains({robots[1].number("cx"), robots[1].number("cy")}));
  CHECK(count(svg, "carries 2 box, 1.5 fuel") == 1);  // the carrier's title
  CHECK(count(svg, "class=\"claim\"") == 0);

  layers.time = 4;  // the claim at 4 runs, at the depot q4
  const std::string at4 = render_map_svg(t.sc, layers);
  CHECK(count(at4, "<polygon class=\"claim\" data-task=\"0\"") == 1);
  CHECK(count(at4, "task 0 depot (t=4): 1") == 1);

  layers.time = t.sc.horizon + 1;
  CHECK_THROWS_WITH(render_map_svg(t.sc, layers),
                    Catch::Contains("outside the plan's horizon"));
  MapLayers no_plan;
  no_plan.time = 0;
  CHECK_THROWS_AS(render_map_svg(t.sc, no_plan), InputError);
}

TEST_CASE("the viewer page: its controls, its data, nothing from outside",
          "[render][viewer]") {
  TinyCarry t;
  t.sc.name = "tiny </script><b>&";
  ViewerInput input;
  ViewerIteration it;
  it.label = "plan";
  it.planned = ViewerPlan{t.plan, t.initial, "plan.json"};
  input.iterations.push_back(it);
  const std::string html = render_viewer_html(t.sc, input);
  CHECK(count(html, "<input type=\"range\" id=\"time\" min=\"0\" max=\"6\"") ==
        1);
  CHECK(count(html, "id=\"iteration\"") == 0);  // a plan: no selector
  CHECK(count(html, "id=\"layer\"") == 0);      // one plan only
  for (const char* id : {"id=\"play\"", "id=\"step-back\"",
                         "id=\"step-forward\"", "id=\"speed\""})
    CHECK(count(html, id) == 1);
  CHECK(count(html, "</script>") == 2);  // the data and the script
  CHECK(count(html, "tiny &lt;/script&gt;&lt;b&gt;&amp;") >= 1);
  // Nothing is loaded from elsewhere.
  for (const char* outside :
       {"src=", "href=", "@import", "url(http", "fetch(", "XMLHttpRequest"})
    CHECK(count(html, outside) == 0);
  const nlohmann::json data = page_data(html);
  CHECK(data["title"] == "tiny </script><b>&");
  CHECK(data["horizon"] == 6);
  const nlohmann::json& layer = data["iterations"][0]["layers"]["planned"];
  REQUIRE(layer["robots"].size() == 2);
  // The carrier: q1 q2 (q2,q3) q3 q4 q4 q4, as state indices.
  const nlohmann::json& pos = layer["robots"][0]["pos"];
  CHECK(pos[0] == t.sc.env.find_state("q1"));
  CHECK(pos[2] == nlohmann::json::array(
                      {t.sc.env.find_state("q2"), t.sc.env.find_state("q3")}));
  CHECK(layer["robots"][0]["xy"].size() == 2 * 7);
  CHECK(layer["robots"][0]["load"][0][1] == nlohmann::json::array({2, 0}));
  // Every state holding stock at some step has its element data (q4 holds
  // none after any step: what arrives at 4 is consumed by the claim at 4).
  std::set<std::string> stocked;
  for (const auto& cell : data["stock_cells"])
    stocked.insert(t.sc.env.state(cell["q"].get<int>()).id);
  CHECK(stocked == std::set<std::string>{"q1", "q2", "q3"});

  // A run: the selector, one option per iteration, both plans overlaid.
  std::mt19937_64 rng(7);
  LoopOptions lo = loop_options(t.sc);
  lo.settings.max_iterations = 2;
  const LoopResult res = run_loop(t.sc, lo, simulator_executor(t.sc, rng));
  const nlohmann::json result = to_json(t.sc, 7, res);
  const std::string run_html =
      render_viewer_html(t.sc, run_viewer_input(t.sc, result, res.iterations));
  CHECK(count(run_html, "<select id=\"iteration\">") == 1);
  CHECK(count(run_html, "<option value=\"1\" selected>iteration 1</option>") ==
        1);
  CHECK(count(run_html, "<select id=\"layer\">") == 1);
  const nlohmann::json run_data = page_data(run_html);
  REQUIRE(run_data["iterations"].size() == res.iterations.size());
  const nlohmann::json& last = run_data["iterations"][1];
  CHECK(last["figures"]["satisfaction_planned"] ==
        result["iterations"][1]["satisfaction_planned"]);
  CHECK(last["layers"]["planned"]["satisfaction"].get<double>() ==
        Approx(res.iterations[1].satisfaction_planned));
  CHECK(last["layers"]["executed"]["satisfaction"].get<double>() ==
        Approx(res.iterations[1].satisfaction_executed));
  CHECK(last["omega"].size() == static_cast<size_t>(t.sc.env.num_states()));
}

TEST_CASE("the run report links its viewer", "[render][viewer]") {
  const TinyCarry t;
  const catlas_test::TempDir tmp("catlas-viewer-report-test");
  std::mt19937_64 rng(1);
  LoopOptions lo = loop_options(t.sc);
  lo.settings.max_iterations = 1;
  const LoopResult res = run_loop(t.sc, lo, simulator_executor(t.sc, rng));
  const nlohmann::json result = to_json(t.sc, 1, res);
  std::vector<Plan> plans;
  for (const IterationRecord& r : res.iterations) plans.push_back(r.plan);
  const ViewerInput viewer = run_viewer_input(t.sc, result, res.iterations);
  write_run_report(tmp.path.string(), t.sc, result, plans, &res.belief,
                   &viewer);
  const std::string index = read_text_file(tmp.file("index.html"));
  CHECK(count(index, "<a href=\"viewer.html\">") == 1);
  CHECK(count(index, "<script") == 0);
  const std::string page = read_text_file(tmp.file("viewer.html"));
  CHECK(count(page, "<select id=\"iteration\">") == 1);
}

TEST_CASE("run curves: legend entries in a row keep apart", "[render]") {
  // Names of every width, so that a panel's legend needs several rows.
  ChartPanel p;
  p.title = "legend";
  for (const char* name :
       {"planned", "executed", "WWWW MMMM", "iii", "h1", "h2",
        "a rather long series name", "mmmmmmmm", "x"}) {
    ChartSeries s;
    s.name = name;
    s.x = {0, 1};
    s.y = {0, 1};
    p.series.push_back(s);
  }
  const std::string svg = render_charts_svg({p});
  std::vector<std::vector<SvgShape>> entries;
  for (size_t at = svg.find("<g class=\"legend-entry\">");
       at != std::string::npos;
       at = svg.find("<g class=\"legend-entry\">", at + 1))
    entries.push_back(svg_shapes(svg_group(svg.substr(at), "<g class")));
  REQUIRE(entries.size() == p.series.size());
  int rows = 1;
  for (size_t i = 0; i < entries.size(); ++i) {
    REQUIRE(entries[i].size() == 2);  // the line and the name
    const SvgShape& text = entries[i][1];
    CHECK(text.x1 <= 440 - 18 + 1e-9);  // inside the panel's plot width
    if (i == 0) continue;
    const SvgShape& before = entries[i - 1][1];
    const SvgShape& line = entries[i][0];
    if (line.y0 != entries[i - 1][0].y0) {
      ++rows;
      continue;
    }
    INFO(before.text << " | " << text.text);
    CHECK(line.x0 - before.x1 >= 12);  // a clear gap, no touching
  }
  CHECK(rows >= 2);
  // The curves of a run: planned and executed on one row, apart.
  const std::string run = render_run_svg(nlohmann::json::parse(R"({
    "iterations": [{"iteration": 0, "satisfaction_planned": 0.5,
                    "satisfaction_executed": 0.5,
                    "estimation_error": {"h1": 1, "h2": 2}}]})"));
  const std::vector<SvgShape> shapes = svg_shapes(
      svg_group(run.substr(run.find("<g class=\"legend-entry\">")), "<g"));
  CHECK(shapes.size() == 2);
}

TEST_CASE("map amounts: two or three resources at a state do not overlap",
          "[render]") {
  const Scenario sc = parse_scenario(R"json({
    "name": "amounts",
    "environment": {
      "states": [{"id": "a", "xy": [0, 0]}, {"id": "b", "xy": [1, 0]},
                 {"id": "c", "xy": [2, 0], "labels": ["site"]}],
      "edges": [{"from": "a", "to": "b", "weight": 1},
                {"from": "b", "to": "c", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "h2", "divisible": true},
                  {"name": "gypsum", "divisible": true}],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 10}],
    "robots": [{"class": "A", "start": "a"}],
    "truth": {"h1": {"a": 15, "b": 2.5}, "h2": {"a": 5, "b": 12},
              "gypsum": {"b": 7.25}},
    "specification": "F[0,3] T(0, site, {(x,1)}, {})"
  })json",
                                     "<amounts>");
  MapLayers layers;
  layers.stocks = sc.truth;
  const std::string svg = render_map_svg(sc, layers);
  INFO(svg);
  const report::MapGeometry geo = report::map_geometry(sc.env);
  const std::vector<SvgShape> shapes =
      svg_shapes(svg_group(svg, "<g class=\"map\">"));
  for (int q = 0; q < 2; ++q) {  // a has two amounts, b three
    const report::Box cell = geo.box(q);
    std::vector<SvgShape> labels, bars, ids;
    for (const SvgShape& s : shapes) {
      const bool inside = s.x0 >= cell.x0 - 1e-6 && s.x1 <= cell.x1 + 1e-6 &&
                          s.y0 >= cell.y0 - 1e-6 && s.y1 <= cell.y1 + 1e-6;
      if (s.get("class") == "amount" && s.x0 < cell.x1 && s.x1 > cell.x0) {
        CHECK(inside);
        labels.push_back(s);
      }
      if (s.get("class") == "stock" && inside) bars.push_back(s);
      if (s.tag == "text" && s.get("class").empty() && inside) ids.push_back(s);
    }
    CHECK(labels.size() == static_cast<size_t>(q == 0 ? 2 : 3));
    CHECK(bars.size() == labels.size());
    REQUIRE(ids.size() == 1);
    for (size_t i = 0; i < labels.size(); ++i) {
      CHECK_FALSE(labels[i].overlaps(ids[0]));
      for (size_t j = i + 1; j < labels.size(); ++j) {
        INFO(labels[i].text << " / " << labels[j].text);
        CHECK_FALSE(labels[i].overlaps(labels[j]));
      }
      for (const SvgShape& bar : bars) CHECK_FALSE(labels[i].overlaps(bar));
    }
  }
}

TEST_CASE("degenerate LOMAP shapes draw inside the map", "[render]") {
  // A point, a line, a sliver whose centroid formula runs away, and a bow
  // tie whose halves cancel, around two real cells; stocks on all.
  const Scenario sc = parse_scenario(R"json({
    "name": "degenerate",
    "environment": {
      "states": [
        {"id": "a", "shape": [[0, 0], [1, 0], [1, 1], [0, 1]],
         "labels": ["site"]},
        {"id": "b", "shape": [[1, 0], [2, 0], [2, 1], [1, 1]]},
        {"id": "point", "shape": [[2.6, 1.2]]},
        {"id": "line", "shape": [[0, -0.4], [2, -0.4]]},
        {"id": "sliver", "shape": [[0, 1.5], [2, 1.5], [1, 1.5000000001]]},
        {"id": "bowtie", "shape": [[-0.8, 0], [-0.2, 1], [-0.2, 0], [-0.8, 1.05]]}
      ],
      "edges": [{"from": "a", "to": "b", "weight": 2},
                {"from": "b", "to": "point", "weight": 1},
                {"from": "a", "to": "line", "weight": 1},
                {"from": "a", "to": "sliver", "weight": 1},
                {"from": "a", "to": "bowtie", "weight": 1}]
    },
    "resources": [{"name": "h1", "divisible": true},
                  {"name": "h2", "divisible": true}],
    "classes": [{"name": "A", "capabilities": ["x"], "capacity": 10}],
    "robots": [{"class": "A", "start": "a"}],
    "truth": {"h1": {"point": 3, "line": 4, "sliver": 1, "bowtie": 2, "a": 1},
              "h2": {"point": 1, "line": 2.5, "sliver": 6, "bowtie": 1}},
    "specification": "F[0,3] T(0, site, {(x,1)}, {})"
  })json",
                                     "<degenerate>");
  MapLayers layers;
  layers.stocks = sc.truth;
  layers.omega = Eigen::VectorXd::Constant(sc.env.num_states(), 1.0);
  const std::string svg = render_map_svg(sc, layers);
  INFO(svg);
  const report::MapGeometry geo = report::map_geometry(sc.env);
  // The map: the states' cells.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const std::vector<SvgShape> shapes =
      svg_shapes(svg_group(svg, "<g class=\"map\">"));
  int cells = 0;
  for (const SvgShape& s : shapes)
    if (s.get("class") == "state") {
      ++cells;
      x0 = std::min(x0, s.x0);
      y0 = std::min(y0, s.y0);
      x1 = std::max(x1, s.x1);
      y1 = std::max(y1, s.y1);
      CHECK(s.x1 - s.x0 > 1);  // every state shows
      CHECK(s.y1 - s.y0 > 1);
    }
  CHECK(cells == sc.env.num_states());
  CHECK(x0 == Approx(geo.area.x0).margin(0.01));
  CHECK(y1 == Approx(geo.area.y1).margin(0.01));
  for (const SvgShape& s : shapes) {
    INFO(s.tag << " " << s.get("class") << " " << s.text << " [" << s.x0 << ", "
               << s.y0 << ", " << s.x1 << ", " << s.y1 << "]");
    CHECK(s.x0 >= x0 - 0.01);
    CHECK(s.x1 <= x1 + 0.01);
    CHECK(s.y0 >= y0 - 0.01);
    CHECK(s.y1 <= y1 + 0.01);
  }
  // Each centre (the dots the edges join) lies in its own cell.
  for (int q = 0; q < sc.env.num_states(); ++q) {
    INFO(sc.env.state(q).id);
    CHECK(geo.box(q).contains(geo.center(q)));
  }
}
