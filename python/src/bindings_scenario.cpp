// catlas.Scenario and catlas.Belief.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "catlas/io.hpp"
#include "catlas/render.hpp"

namespace catlas::python {

namespace {

// Python's warnings for what `catlas validate` prints as "warning:".
void warn_scenario(const Scenario& sc) {
  static const py::handle category =
      py::object(py::module_::import("catlas._errors").attr("ScenarioWarning"))
          .release();
  const std::string where = sc.file.empty() ? sc.name : sc.file;
  for (const std::string& w : scenario_warnings(sc))
    if (PyErr_WarnEx(category.ptr(), (where + ": " + w).c_str(), 1) != 0)
      throw py::error_already_set();
}

Scenario scenario_from_json(py::handle value, const std::string& given) {
  // Text or a dict given without a file name is located at "<string>" (a
  // relative LOMAP file is read from the working folder either way).
  const std::string file = given.empty() ? "<string>" : given;
  Scenario sc;
  if (py::isinstance<py::str>(value))
    sc = parse_scenario(value.cast<std::string>(), file);
  else if (py::isinstance<py::dict>(value))
    sc = parse_scenario(to_json_value(value, file).dump(2), file);
  else
    bad_argument("scenario", "expected the scenario as JSON text or a dict");
  warn_scenario(sc);
  return sc;
}

std::string scenario_text(const Scenario& sc) {
  return scenario_to_json(sc).dump(2) + "\n";
}

// {state: (x, y)}: the state's xy, else the centre of its polygon.
py::dict positions(const Scenario& sc) {
  py::dict out;
  for (const State& s : sc.env.states()) {
    if (s.xy) {
      out[py::str(s.id)] = py::make_tuple(s.xy->x, s.xy->y);
    } else if (!s.shape.empty()) {
      double x = 0, y = 0;
      for (const Point& p : s.shape) {
        x += p.x;
        y += p.y;
      }
      const double n = static_cast<double>(s.shape.size());
      out[py::str(s.id)] = py::make_tuple(x / n, y / n);
    }
  }
  return out;
}

py::dict class_dict(const Scenario& sc, const RobotClass& c) {
  py::dict out;
  out["name"] = c.name;
  out["capabilities"] = c.capabilities;
  if (c.capacity.uniform) {
    out["capacity"] = c.capacity.total;
  } else {
    py::dict per;
    for (int h = 0; h < sc.num_resources(); ++h)
      per[py::str(sc.resources[h].name)] = c.capacity.of(h);
    out["capacity"] = per;
  }
  py::dict sigma;
  for (int h = 0; h < sc.num_resources(); ++h)
    sigma[py::str(sc.resources[h].name)] =
        h < static_cast<int>(c.sensor.sigma.size()) ? c.sensor.sigma[h] : 0.0;
  py::dict sensor;
  sensor["sigma"] = sigma;
  sensor["radius"] = c.sensor.radius;
  out["sensor"] = sensor;
  return out;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<Scenario> scenario(
      m, "Scenario",
      "A validated planning problem: the environment (also from a LOMAP "
      "file), resources, robot classes, robots, the ground truth, the CaTL "
      "specification and the loop and solver settings. Arrays index "
      "resources and states in the order of .resources and .states.");
  public_module(scenario);
  scenario.attr("__hash__") = py::none();
  scenario
      .def_static(
          "load",
          [](py::handle path) {
            Scenario sc = load_scenario(path_text(path, "path"));
            warn_scenario(sc);
            return sc;
          },
          py::arg("path"),
          "load(path)\n--\n\n"
          "Reads and validates a scenario JSON file (`path`: str or "
          "os.PathLike; an environment given as {\"lomap\": FILE} is read "
          "relative to it), as `catlas validate` does. Raises InputError "
          "(InputFileNotFoundError, also a FileNotFoundError, when the file "
          "does not exist); what validate prints as warnings comes as "
          "catlas.ScenarioWarning (Scenario.warnings lists them).")
      .def_static("from_json", &scenario_from_json, py::arg("scenario"),
                  py::arg("file") = "<string>",
                  "from_json(scenario, file='<string>')\n--\n\n"
                  "A scenario from JSON text or a dict (the scenario file "
                  "format, docs/scenario-format.md); `file` names it in "
                  "errors and anchors a relative LOMAP file name. Raises "
                  "InputError; warns like load.")
      .def_static("from_dict", &scenario_from_json, py::arg("scenario"),
                  py::arg("file") = "<dict>",
                  "from_dict(scenario, file='<dict>')\n--\n\n"
                  "A scenario from a dict in the scenario file format (the "
                  "inverse of to_dict); as from_json.")
      .def(
          "to_dict",
          [](const Scenario& sc) {
            return from_json_value(scenario_to_json(sc));
          },
          "to_dict(self)\n--\n\n"
          "The scenario as a dict in the scenario file format, which "
          "from_dict reads back to an equal scenario: the environment as its "
          "states (labels, xy, shape) and edges whatever it was read from, "
          "every setting given. Edit it and make a new scenario with "
          "from_dict.")
      .def("to_json", &scenario_text,
           "to_json(self)\n--\n\n"
           "The text of that scenario file (JSON, keys in the format's "
           "order)")
      .def(
          "save",
          [](const Scenario& sc, py::handle path) {
            write_text_file(path_text(path, "path"), scenario_text(sc));
          },
          py::arg("path"),
          "save(self, path)\n--\n\n"
          "Writes the scenario file (to_json) through a temporary file and a "
          "rename; Scenario.load reads it back to an equal scenario")
      .def("__eq__",
           [](const Scenario& a, py::handle b) {
             return py::isinstance<Scenario>(b) &&
                    scenario_to_json(a) ==
                        scenario_to_json(b.cast<const Scenario&>());
           })
      .def(py::pickle(&scenario_state, &scenario_from_state))
      .def(
          "_repr_svg_",
          [](const Scenario& sc) {
            MapLayers layers;
            layers.title = sc.name;
            layers.stocks = sc.truth;
            layers.stocks_caption = "truth";
            return render_map_svg(sc, layers);
          },
          "_repr_svg_(self)\n--\n\n"
          "The map with the truth (catlas.render(scenario)), for notebooks")
      .def_property_readonly(
          "name", [](const Scenario& sc) { return sc.name; },
          "The scenario's name (its \"name\", else the file name without "
          "folder and extension)")
      .def_property_readonly(
          "description", [](const Scenario& sc) { return sc.description; },
          "The scenario's \"description\" ('' if none)")
      .def_property_readonly(
          "file", [](const Scenario& sc) { return sc.file; },
          "The file it was read from ('' if none)")
      .def_property_readonly(
          "states",
          [](const Scenario& sc) {
            std::vector<std::string> out;
            for (const State& s : sc.env.states()) out.push_back(s.id);
            return out;
          },
          "State ids, in index order (the columns of truth and stocks)")
      .def_property_readonly(
          "edges",
          [](const Scenario& sc) {
            std::vector<std::tuple<std::string, std::string, int>> out;
            for (const Edge& e : sc.env.edges())
              out.emplace_back(sc.env.state(e.from).id, sc.env.state(e.to).id,
                               e.weight);
            return out;
          },
          "Edges as (from, to, travel time); self-loops let robots wait")
      .def_property_readonly(
          "labels",
          [](const Scenario& sc) {
            py::dict out;
            for (const State& s : sc.env.states())
              if (!s.labels.empty()) out[py::str(s.id)] = s.labels;
            return out;
          },
          "{state: [labels]} for the labelled states")
      .def_property_readonly(
          "resources",
          [](const Scenario& sc) {
            std::vector<std::string> out;
            for (const Resource& r : sc.resources) out.push_back(r.name);
            return out;
          },
          "Resource names, in index order (the rows of truth and stocks)")
      .def_property_readonly(
          "divisible",
          [](const Scenario& sc) {
            py::dict out;
            for (const Resource& r : sc.resources)
              out[py::str(r.name)] = r.divisible;
            return out;
          },
          "{resource: whether it comes in real (True) or whole amounts}")
      .def_property_readonly(
          "classes",
          [](const Scenario& sc) {
            std::vector<std::string> out;
            for (const RobotClass& c : sc.classes) out.push_back(c.name);
            return out;
          },
          "Robot class names")
      .def_property_readonly(
          "class_info",
          [](const Scenario& sc) {
            py::list out;
            for (const RobotClass& c : sc.classes)
              out.append(class_dict(sc, c));
            return out;
          },
          "Per class: {'name', 'capabilities', 'capacity' (a number, or "
          "{resource: amount}), 'sensor': {'sigma': {resource: noise}, "
          "'radius'}}")
      .def_property_readonly(
          "robots",
          [](const Scenario& sc) {
            std::vector<std::string> out;
            for (const Robot& r : sc.robots) out.push_back(r.id);
            return out;
          },
          "Robot ids ('<class>.<n>')")
      .def_property_readonly(
          "robot_info",
          [](const Scenario& sc) {
            py::list out;
            for (const Robot& r : sc.robots) {
              py::dict d;
              d["id"] = r.id;
              d["class"] = sc.classes[r.cls].name;
              d["start"] = sc.env.state(r.start).id;
              out.append(d);
            }
            return out;
          },
          "Per robot: {'id', 'class', 'start'}")
      .def_property_readonly(
          "specification", [](const Scenario& sc) { return sc.specification; },
          "The CaTL formula text")
      .def_property_readonly(
          "horizon", [](const Scenario& sc) { return sc.horizon; },
          "K = bound(formula), the last time step of a plan")
      .def_property_readonly(
          "truth", [](const Scenario& sc) { return Eigen::MatrixXd(sc.truth); },
          "The ground truth R: a float64 array (resources, states), a copy")
      .def_property_readonly(
          "settings",
          [](const Scenario& sc) {
            py::dict loop, solver, belief;
            loop["alpha"] = sc.loop.alpha;
            loop["decay"] = sc.loop.decay;
            loop["max_iterations"] = sc.loop.max_iterations;
            loop["patience"] = sc.loop.patience;
            loop["tolerance"] = sc.loop.tolerance;
            loop["seed"] = sc.loop.seed;
            loop["exploration_weight"] = sc.loop.exploration_weight;
            loop["risk"] = sc.loop.risk;
            solver["time_limit_s"] = sc.solver.time_limit_s;
            solver["mip_gap"] = sc.solver.mip_gap;
            solver["threads"] = sc.solver.threads;
            solver["isolate"] = sc.solver.isolate;
            belief["prior_mean"] = sc.belief.prior_mean;
            belief["prior_variance"] = sc.belief.prior_variance;
            belief["weights"] = sc.belief.weights;
            py::dict out;
            out["loop"] = loop;
            out["solver"] = solver;
            out["belief"] = belief;
            return out;
          },
          "The scenario's 'loop', 'solver' and 'belief' settings (dicts)")
      // --- dynamics ---
      .def_property_readonly(
          "dynamics",
          [](const Scenario& sc) {
            const DynamicsSettings& d = sc.dynamics;
            py::dict out;
            out["reset"] = d.reset;
            out["production"] =
                d.production.size() > 0
                    ? Eigen::MatrixXd(d.production)
                    : Eigen::MatrixXd(Eigen::MatrixXd::Zero(
                          sc.num_resources(), sc.env.num_states()));
            std::vector<double> q = d.process_variance;
            q.resize(sc.resources.size(), 0.0);
            out["process_variance"] = q;
            return out;
          },
          "The scenario's 'dynamics': {'reset': bool, 'production': a "
          "float64 array (resources, states) added to the truth after every "
          "iteration without reset, 'process_variance': per resource, added "
          "to the belief's variance after every iteration}; the truth "
          "property stays the truth of the first iteration")
      // --- end dynamics ---
      .def_property_readonly(
          "positions", &positions,
          "{state: (x, y)}: where the map puts the states that have a "
          "position (a state's xy, e.g. a grid's (column, row) or a LOMAP "
          "coordinate; else the centre of its shape); states without either "
          "are left out")
      .def_property_readonly(
          "shapes",
          [](const Scenario& sc) {
            py::dict out;
            for (const State& s : sc.env.states()) {
              if (s.shape.empty()) continue;
              py::list points;
              for (const Point& p : s.shape)
                points.append(py::make_tuple(p.x, p.y));
              out[py::str(s.id)] = points;
            }
            return out;
          },
          "{state: [(x, y), ...]}: the polygon of every state that has one "
          "(a LOMAP region's shape, a state's \"shape\")")
      .def_property_readonly(
          "warnings", &scenario_warnings,
          "What `catlas validate` prints as warnings: the scenario is valid "
          "but cannot work as it stands (e.g. a robot from whose start no "
          "walk is at a state at step K, so that no round has a plan). Also "
          "issued as catlas.ScenarioWarning when the scenario is read.")
      .def(
          "with_truth",
          [](const Scenario& sc, py::handle truth) {
            Scenario out = sc;
            out.truth = stocks_argument(sc, truth, nullptr);
            return out;
          },
          py::arg("truth"),
          "with_truth(self, truth)\n--\n\n"
          "A copy with another ground truth (an array (resources, states), "
          "a dict {resource: {state: amount}}, a stocks file, 'zero'), "
          "checked like the scenario's own")
      .def("__repr__", [](const Scenario& sc) {
        return "<catlas.Scenario '" + sc.name +
               "': " + std::to_string(sc.env.num_states()) + " states, " +
               std::to_string(sc.num_resources()) + " resources, " +
               std::to_string(sc.num_classes()) + " classes, " +
               std::to_string(sc.robots.size()) + " robots, horizon " +
               std::to_string(sc.horizon) + ">";
      });

  py::class_<BeliefView> belief(
      m, "Belief",
      "The planner's belief about the resources: one Kalman filter per "
      "(resource, state). Arrays are float64 copies.");
  public_module(belief);
  belief
      .def_property_readonly(
          "mean",
          [](const BeliefView& b) { return Eigen::MatrixXd(b.belief.mean); },
          "Means, shape (resources, states)")
      .def_property_readonly(
          "variance",
          [](const BeliefView& b) {
            return Eigen::MatrixXd(b.belief.variance);
          },
          "Variances, shape (resources, states)")
      .def_property_readonly(
          "omega", [](const BeliefView& b) { return Eigen::VectorXd(b.omega); },
          "The uncertainty map it gives, shape (states,), sums to 1")
      .def(py::pickle(
          [](const BeliefView& b) {
            return py::make_tuple(Eigen::MatrixXd(b.belief.mean),
                                  Eigen::MatrixXd(b.belief.variance),
                                  Eigen::VectorXd(b.omega));
          },
          [](const py::tuple& t) {
            if (t.size() != 3)
              throw std::runtime_error("bad catlas.Belief state");
            return BeliefView{Belief{t[0].cast<Eigen::MatrixXd>(),
                                     t[1].cast<Eigen::MatrixXd>()},
                              t[2].cast<Eigen::VectorXd>()};
          }))
      .def("__repr__", [](const BeliefView& b) {
        return "<catlas.Belief " + std::to_string(b.belief.mean.rows()) +
               " x " + std::to_string(b.belief.mean.cols()) +
               ", total variance " +
               std::to_string(uncertainty_total(b.belief)) + ">";
      });
}

}  // namespace catlas::python
