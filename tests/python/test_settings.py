"""The table of user settings (docs/settings.md): the defaults the CLI shows,
the scenario reader's, the table's and Python's catlas._settings() agree;
result files, plan files, sweep records and the run report say which
settings made them and where each came from."""
import json
import re

import pytest

import catlas
from conftest import SOURCE_DIR, read_json, source

TABLE = catlas._settings()
BY_NAME = {s["name"]: s for s in TABLE}

# A scenario without loop or solver settings: everything at its default.
BARE = {
    "environment": {
        "states": [{"id": "q1"}, {"id": "q2", "labels": ["goal"]}],
        "edges": [{"from": "q1", "to": "q1", "weight": 1},
                  {"from": "q1", "to": "q2", "weight": 1},
                  {"from": "q2", "to": "q2", "weight": 1}]},
    "resources": [],
    "classes": [{"name": "a", "capabilities": ["a"], "capacity": 1}],
    "robots": [{"class": "a", "start": "q1"}],
    "specification": "F[0,2] T(1, goal, {(a,1)})",
}


def value_text(setting, value):
    """A value as the command line writes it (SettingRecord::value_text)."""
    if isinstance(value, bool):
        return "on" if value else "off"
    if value is None:
        return setting["default_text"]
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return repr(value)


def shown_default(setting, command):
    """The default `catlas COMMAND --help` must show for a setting."""
    own = setting["command_defaults"].get(command)
    if own:
        return own["text"]
    if setting["scenario"]:
        return (f"the scenario's {setting['scenario']}, else "
                f"{value_text(setting, setting['default'])}")
    return value_text(setting, setting["default"])


@pytest.fixture(scope="module")
def bare_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("settings") / "bare.json"
    path.write_text(json.dumps(BARE))
    return path


def test_the_cli_prints_the_table_python_has(cli):
    printed = cli("settings", "--json")
    assert printed.returncode == 0, printed.stderr
    assert json.loads(printed.stdout) == TABLE
    names = [s["name"] for s in TABLE]
    assert len(names) == len(set(names))
    for s in TABLE:
        assert s["help"] and s["commands"]
    # The defaults that differ on purpose are the table's, with the reason.
    assert BY_NAME["repair"]["default"] is True
    assert BY_NAME["repair"]["command_defaults"]["sweep"]["value"] is False
    assert BY_NAME["isolate"]["command_defaults"]["sweep"]["value"] is False
    assert BY_NAME["alpha"]["command_defaults"]["plan"]["value"] == 0


def test_docs_hold_the_table(cli):
    printed = cli("settings")
    assert printed.returncode == 0, printed.stderr
    docs = (SOURCE_DIR / "docs" / "settings.md").read_text(encoding="utf-8")
    assert printed.stdout in docs, (
        "docs/settings.md does not hold the output of `catlas settings` "
        "(paste it between the markers)")


@pytest.mark.parametrize("command", ["plan", "run", "sweep"])
def test_help_shows_the_defaults_of_the_table(cli, command):
    """Every setting the command takes is an option whose help states the
    default of the table (or the command's own, with its reason)."""
    printed = cli(command, "--help")
    assert printed.returncode == 0, printed.stderr
    lines = printed.stdout.splitlines()
    taken = [s for s in TABLE if command in s["commands"] and s["flag"]]
    assert taken
    for s in taken:
        line = next((x for x in lines
                     if re.match(r"\s+" + re.escape(s["flag"]) + r"\b", x)),
                    None)
        assert line is not None, f"{command} --help lacks {s['flag']}"
        if s["type"] == "flag":
            continue
        assert line.endswith(f"(default: {shown_default(s, command)})"), line
    # No setting option of another command's own.
    for s in TABLE:
        if s["flag"] and command not in s["commands"]:
            assert not any(re.match(r"\s+" + re.escape(s["flag"]) + r"\b", x)
                           for x in lines), s["flag"]


def test_the_scenario_reader_defaults_are_the_table(bare_file):
    sc = catlas.Scenario.load(str(bare_file))
    for section, values in sc.settings.items():
        for key, value in values.items():
            setting = next((s for s in TABLE
                            if s["scenario"] == f"{section}.{key}"), None)
            if setting is None:
                assert section == "belief"  # not a setting of the table
                continue
            assert value == setting["default"], (section, key)


def test_run_states_every_setting_and_its_source(cli, bare_file, tmp_path):
    """A run of a scenario without settings: each setting of run at the
    table's default, from the default; an option and a scenario value say
    so."""
    out = tmp_path / "result.json"
    printed = cli("run", bare_file, "--max-iterations", "1", "--quiet",
                  "-o", out)
    assert printed.returncode == 0, printed.stderr
    provenance = read_json(out)["provenance"]
    assert provenance["catlas"] == catlas.__version__
    assert provenance["command"] == "run"
    assert provenance["scenario"]["file"] == str(bare_file)
    assert provenance["scenario"]["hash"].startswith("fnv1a64:")
    settings = provenance["settings"]
    assert set(settings) == {s["name"] for s in TABLE
                             if "run" in s["commands"]}
    for name, v in settings.items():
        if name == "max_iterations":
            assert v == {"value": 1, "source": "option"}
        else:
            assert v == {"value": BY_NAME[name]["default"],
                         "source": "default"}, name
    # A value the scenario gives comes from the scenario.
    out = tmp_path / "carry.json"
    printed = cli("run", "examples/tiny-carry.json", "--max-iterations", "1",
                  "--quiet", "-o", out)
    assert printed.returncode == 0, printed.stderr
    assert read_json(out)["provenance"]["settings"]["seed"] == {
        "value": 7, "source": "scenario"}


def test_two_runs_that_differ_in_one_setting_say_which(cli, tmp_path):
    files = []
    for repair in ("on", "off"):
        out = tmp_path / f"repair-{repair}.json"
        report = tmp_path / f"report-{repair}"
        printed = cli("run", "examples/tiny-carry.json", "--max-iterations",
                      "2", "--repair", repair, "--quiet", "-o", out,
                      "--report", report)
        assert printed.returncode == 0, printed.stderr
        files.append((read_json(out), report))
    (a, report_a), (b, report_b) = files
    sa, sb = a["provenance"]["settings"], b["provenance"]["settings"]
    differ = {name for name in sa if sa[name] != sb[name]}
    assert differ == {"repair"}
    assert sa["repair"] == {"value": True, "source": "option"}
    assert sb["repair"] == {"value": False, "source": "option"}
    assert a["stop_reason"] and b["stop_reason"]
    # The reports show the settings, each with its value and source.
    for settings, report in ((sa, report_a), (sb, report_b)):
        page = (report / "index.html").read_text(encoding="utf-8")
        assert "<h2>Settings</h2>" in page
        assert f"catlas {catlas.__version__}" in page
        repair = "on" if settings["repair"]["value"] else "off"
        assert re.search(r"<td[^>]*>repair</td><td>" + repair +
                         r"</td><td[^>]*>option</td>", page)
        assert re.search(r"<td[^>]*>time_limit_s</td><td>60</td>"
                         r"<td[^>]*>default</td>", page)


def test_plan_file_states_its_settings(cli, tmp_path):
    out = tmp_path / "plan.json"
    printed = cli("plan", "examples/tiny-line.json", "--gap", "0.01",
                  "-o", out)
    assert printed.returncode == 0, printed.stderr
    statistics = read_json(out)["statistics"]
    provenance = statistics["provenance"]
    assert provenance["command"] == "plan"
    settings = provenance["settings"]
    assert set(settings) == {s["name"] for s in TABLE
                             if "plan" in s["commands"]}
    assert settings["mip_gap"] == {"value": 0.01, "source": "option"}
    # plan's own default, not the scenario's loop.alpha.
    assert settings["alpha"] == {"value": 0.0, "source": "default"}
    assert "stopped_by" not in statistics  # proven, not cut by time


def test_sweep_records_state_the_settings(cli, tmp_path):
    out = tmp_path / "sweep"
    printed = cli("sweep", "examples/tiny-line.json", "-j", "1", "--quiet",
                  "--max-iterations", "1", "--no-timings", "-o", out)
    assert printed.returncode == 0, printed.stderr
    (line,) = (out / "results.jsonl").read_text().splitlines()
    record = json.loads(line)
    assert record["catlas"] == catlas.__version__
    assert record["scenario_hash"].startswith("fnv1a64:")
    assert record["stop_reason"] == "max_iterations"
    settings = record["settings"]
    assert settings["max_iterations"] == {"value": 1, "source": "option"}
    # What the sweep passed on its own is its default, not the user's option.
    assert settings["repair"] == {"value": False, "source": "default"}
    # Only the settings that can change a result: threads, isolation and the
    # share of the machine's memory differ between machines.
    for name in ("isolate", "threads", "max_memory", "max_states"):
        assert name not in settings
    table = {s["name"]: s for s in catlas._settings()}
    assert all(table[name]["changes_results"] for name in settings)
    assert {"seed", "time_limit_s", "mip_gap", "alpha", "exploration_weight",
            "risk", "repair"} <= set(settings)
    assert "settings given: max_iterations 1" in printed.stdout
    assert "cut by time" in printed.stdout


def test_rounds_cut_by_time_say_so(cli, tmp_path):
    """At 0.05 s a round of the case study after the first (0.4 s to prove
    optimal) stops at its limit: its record and the report say so."""
    out, report = tmp_path / "cut.json", tmp_path / "report"
    printed = cli("run", "examples/planetary.json", "--max-iterations", "2",
                  "--time-limit", "0.05", "--quiet", "-o", out,
                  "--report", report)
    assert printed.returncode == 0, printed.stderr
    iterations = read_json(out)["iterations"]
    for it in iterations:
        if it["status"] in ("feasible", "no_solution"):
            assert it["stopped_by"] == "time_limit"
        elif "stopped_by" in it:
            assert it["stopped_by"] == "time_limit"  # margin improvers cut
    cut = sum("stopped_by" in it for it in iterations)
    assert cut >= 1
    page = (report / "index.html").read_text(encoding="utf-8")
    assert f"rounds cut by time: {cut}" in page
    assert "(cut by time)" in page
    # A proven round says nothing.
    assert "stopped_by" not in iterations[0]
    assert iterations[0]["status"] == "optimal"


UNTIL = "tests/data/until/until-yellow-green.json"


def search_of(statistics):
    """What a round's plan file says of its search: (a start, until cases)."""
    return statistics.get("start") is not None, "until_cases" in statistics


@pytest.mark.parametrize("how", ["option", "scenario"])
def test_run_takes_the_search_switches(cli, tmp_path, how):
    """--heuristic off and --until-cases off (or the scenario's
    solver.heuristic and solver.until_cases) reach every round of catlas run:
    its plan has no start and no until cases; at the defaults it has both."""
    scenario = source(UNTIL)
    args = []
    if how == "option":
        args = ["--heuristic", "off", "--until-cases", "off"]
    else:
        doc = read_json(scenario)
        doc["environment"]["lomap"] = source("examples/planetary-10x15.yaml")
        doc["solver"].update({"heuristic": False, "until_cases": False})
        scenario = tmp_path / "scenario-off.json"
        scenario.write_text(json.dumps(doc))
    found = {}
    for name, extra in (("default", []), ("off", args)):
        plans, out = tmp_path / f"plans-{name}", tmp_path / f"{name}.json"
        target = source(UNTIL) if name == "default" else scenario
        printed = cli("run", target, "--max-iterations", "1", "--quiet",
                      "--threads", "1", "--save-plans", plans, "-o", out,
                      *extra)
        assert printed.returncode == 0, printed.stderr
        statistics = read_json(plans / "iteration-0-plan.json")["statistics"]
        settings = read_json(out)["provenance"]["settings"]
        found[name] = (search_of(statistics),
                       settings["heuristic"], settings["until_cases"])
    assert found["default"] == ((True, True),
                                {"value": True, "source": "default"},
                                {"value": True, "source": "default"})
    assert found["off"] == ((False, False),
                            {"value": False, "source": how},
                            {"value": False, "source": how})


def test_python_takes_the_search_switches(tmp_path):
    """catlas.plan and catlas.run take heuristic, until_cases and
    until_search (the scenario's by default) and refuse what is no switch."""
    sc = catlas.Scenario.load(source(UNTIL))
    planned = catlas.plan(sc, threads=1)
    assert planned.options["heuristic"] and planned.options["until_cases"]
    assert search_of(planned.plan.statistics) == (True, True)
    off = catlas.plan(sc, threads=1, heuristic=False, until_cases=False,
                      until_search=False)
    assert not off.options["heuristic"] and not off.options["until_search"]
    assert search_of(off.plan.statistics) == (False, False)
    res = catlas.run(sc, max_iterations=1, threads=1, until_cases=False)
    assert search_of(res.plans[0].statistics) == (True, False)
    for call in (lambda: catlas.plan(sc, until_cases=1),
                 lambda: catlas.run(sc, max_iterations=1, heuristic="no")):
        with pytest.raises(catlas.InputError) as e:
            call()
        assert "expected True or False" in str(e.value)
