"""The viewer (catlas render -o view.html, docs/render.md "The viewer") in a
real browser, headless Chromium (browser.py): what the page shows at each
time step agrees with the plan files and with the monitor's replay
(catlas.check), it plays, it draws, it needs no network, and a 60x60 grid
with 180 robots loads and plays fast. Skipped only when Chromium is not
installed (scripts/setup.sh installs it)."""
import json
import math
import pathlib
import random
import re
import time

import numpy as np
import pytest

import browser as chromium
import catlas
from conftest import read_json, source

pytestmark = pytest.mark.skipif(
    not chromium.available(),
    reason=f"no Chromium at {chromium.CHROMIUM} (bash scripts/setup.sh)")


@pytest.fixture(scope="module")
def browser():
    b = chromium.Browser()
    yield b
    b.close()


# ---------------------------------------------------------------------------
# What the page should show, from the plan file and the monitor's replay


def weights(sc):
    return {(u, v): w for u, v, w in sc.edges}


def expected_position(entry):
    if isinstance(entry, str):
        return {"state": entry, "edge": None}
    u, v = entry["edge"]
    return {"state": None, "edge": f"{u}->{v}"}


def expected_load(sc, robot, k, w):
    """What the robot carries away from k: the carries departed at or
    before k that have not arrived by k (docs/render.md)."""
    load = {}
    for c in robot.get("carry", []):
        if c["t"] <= k < c["t"] + w[(c["from"], c["to"])]:
            for h, a in c["amounts"].items():
                load[h] = load.get(h, 0) + a
    return {h: a for h, a in load.items() if abs(a) > 1e-12}


def expected_stocks(sc, plan, replay, k, w):
    """The stocks after the events of step k < K: the monitor's stocks at
    k + 1 (arrivals included) less what arrives at k + 1."""
    after = np.array(replay.stocks[k + 1])
    for robot in plan["robots"]:
        for c in robot.get("carry", []):
            if c["t"] + w[(c["from"], c["to"])] == k + 1:
                for h, a in c["amounts"].items():
                    after[sc.resources.index(h),
                          sc.states.index(c["to"])] -= a
    return after


def assert_page_shows(browser, sc, plan, replay, times, ghosts=None):
    """At each time: every robot's data-state / data-edge and data-load as
    the plan file says, and every state's stocks as the replay says (a
    state without an element holds nothing). `ghosts`: the other plan,
    drawn as rings, checked for its positions."""
    assert replay.feasible, replay.violations
    w = weights(sc)
    for k in times:
        browser.set_time(k)
        page = browser.state()
        assert page["time"] == k
        assert set(page["robots"]) == {r["id"] for r in plan["robots"]}
        for robot in plan["robots"]:
            shown = page["robots"][robot["id"]]
            where = expected_position(robot["timeline"][k])
            assert (shown["state"], shown["edge"]) == (
                where["state"], where["edge"]), (robot["id"], k)
            load = expected_load(sc, robot, k, w)
            assert shown["load"].keys() == load.keys(), (robot["id"], k)
            for h, a in load.items():
                assert shown["load"][h] == pytest.approx(a, abs=1e-9)
        stocks = expected_stocks(sc, plan, replay, k, w)
        for q, state in enumerate(sc.states):
            if state not in page["stocks"]:
                assert np.allclose(stocks[:, q], 0, atol=1e-9), (state, k)
                continue
            shown = page["stocks"][state]
            assert list(shown) == sc.resources
            for h, name in enumerate(sc.resources):
                assert shown[name] == pytest.approx(stocks[h, q], abs=1e-9), (
                    state, name, k)
        if ghosts is not None:
            assert set(page["ghosts"]) == {r["id"] for r in ghosts["robots"]}
            for robot in ghosts["robots"]:
                shown = page["ghosts"][robot["id"]]
                where = expected_position(robot["timeline"][k])
                assert (shown["state"], shown["edge"]) == (
                    where["state"], where["edge"])
    assert browser.errors() == []


def some_times(horizon):
    """Steps 0, 1, a few inside and K - 1 (the stocks after step K are what
    the plan leaves; the monitor's stocks end at K)."""
    return sorted({0, 1, horizon // 4, horizon // 3, horizon // 2,
                   (2 * horizon) // 3, horizon - 2, horizon - 1})


# ---------------------------------------------------------------------------
# A plan


def test_the_viewer_of_a_plan_shows_the_plan_and_the_replay(
        browser, tiny_carry, planetary, tmp_path):
    # tiny-carry: a weight-2 edge, two resources, a claim consuming them.
    plan = catlas.Plan.load(source("tests/cli/data/plan-tiny-carry.json"))
    page = tmp_path / "tiny.html"
    page.write_text(catlas.render(tiny_carry, plan=plan, stocks="plan",
                                  html=True), encoding="utf-8")
    browser.open(page)
    assert browser.js("return document.getElementById('iteration')") is None
    replay = catlas.check(tiny_carry, plan, stocks="plan")
    assert_page_shows(browser, tiny_carry, plan.to_dict(), replay,
                      range(tiny_carry.horizon))
    # The claim at 4 is highlighted with its credit then, and only then.
    browser.set_time(4)
    assert browser.js("return document.querySelectorAll("
                      "'polygon.claim[data-task=\"0\"]').length") == 1
    assert browser.js("return document.querySelector('text.credit')"
                      ".textContent") == "1"
    browser.set_time(5)
    assert browser.js("return document.querySelectorAll("
                      "'polygon.claim').length") == 0
    # Hovering a robot or a stock shows its numbers at the step.
    from selenium.webdriver.common.action_chains import ActionChains
    browser.set_time(2)
    robot = browser.driver.find_element("css selector",
                                        '[data-robot="carrier.1"] circle')
    ActionChains(browser.driver).move_to_element(robot).perform()
    tip = browser.js("return document.getElementById('tooltip').textContent")
    assert "carrier.1" in tip and "on q2->q3" in tip
    assert "carries 2 box, 1.5 fuel" in tip
    # q3's fuel (the second bar) waits for the scout, who leaves at 3.
    stock = browser.driver.find_element(
        "css selector", '[data-state-stock="q3"] rect:nth-of-type(2)')
    ActionChains(browser.driver).move_to_element(stock).perform()
    tip = browser.js("return document.getElementById('tooltip').textContent")
    assert tip.splitlines() == ["q3", "stocks: 0.5 fuel"]

    # The case study's oracle plan on the truth: edges of weight 2 to 5.
    oracle = catlas.plan(planetary, stocks="truth", threads=1).plan
    page = tmp_path / "oracle.html"
    page.write_text(catlas.render(planetary, plan=oracle, html=True),
                    encoding="utf-8")
    browser.open(page)
    replay = catlas.check(planetary, oracle)  # on the truth, as the page
    shown = [0]
    def edges_seen():
        return sum(1 for r in browser.state()["robots"].values()
                   if r["edge"])
    for k in range(planetary.horizon):
        browser.set_time(k)
        shown.append(edges_seen())
    assert max(shown) > 0  # robots travel along edges at some steps
    assert_page_shows(browser, planetary, oracle.to_dict(), replay,
                      range(planetary.horizon))


# ---------------------------------------------------------------------------
# A run: the case study, three iterations


@pytest.fixture(scope="module")
def case_study(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("case-study")
    done = cli("run", "examples/planetary.json", "--seed", "1",
               "--max-iterations", "3", "--threads", "1", "--quiet",
               "--save-plans", out / "plans", "--report", out / "report",
               "-o", out / "result.json")
    assert done.returncode == 0, done.stderr
    return out


def test_the_viewer_of_the_case_study_run_shows_every_iteration(
        browser, planetary, case_study, cli):
    index = (case_study / "report" / "index.html").read_text()
    assert '<a href="viewer.html">' in index
    browser.open(case_study / "report" / "viewer.html")
    result = read_json(case_study / "result.json")
    options = browser.js("return Array.from(document.querySelectorAll("
                         "'#iteration option')).map(o => o.value)")
    assert options == [str(i) for i in range(len(result["iterations"]))]
    # The last iteration is shown first.
    assert browser.js("return document.getElementById('iteration').value") \
        == options[-1]
    for i in (len(options) - 1, 1):
        browser.select("iteration", i)
        plans = {}
        for name, suffix in (("executed", "executed"), ("planned", "plan")):
            path = case_study / "plans" / f"iteration-{i}-{suffix}.json"
            plans[name] = read_json(path)
        for layer, other in (("executed", "planned"), ("planned", "executed")):
            browser.select("layer", layer)
            replay = catlas.check(planetary, catlas.Plan.from_dict(
                plans[layer]), stocks="plan")
            assert_page_shows(browser, planetary, plans[layer], replay,
                              some_times(planetary.horizon),
                              ghosts=plans[other])
        # The iteration's figures, its belief and Ω are there.
        figures = browser.js("return document.getElementById('figures')"
                             ".textContent")
        record = result["iterations"][i]
        assert f"{record['satisfaction_planned']:.3f}".rstrip("0") in figures
        data = browser.js("return JSON.parse(document.getElementById("
                          "'catlas-data').textContent).iterations[arguments[0]]",
                          i)
        omega = read_json(case_study / "plans" / f"iteration-{i}-omega.json")
        for q, state in enumerate(planetary.states):
            assert data["omega"][q] == pytest.approx(omega.get(state, 0),
                                                     abs=1e-12)
        assert data["belief"] is not None

    # catlas render RESULT --plans DIR writes the same page data.
    view = case_study / "render.html"
    done = cli("render", "examples/planetary.json", case_study / "result.json",
               "--plans", case_study / "plans", "-o", view)
    assert done.returncode == 0, done.stderr
    def data(path):
        text = pathlib.Path(path).read_text(encoding="utf-8")
        m = re.search(r'<script type="application/json" id="catlas-data">'
                      r"(.*?)</script>", text, re.S)
        return json.loads(m.group(1))
    from_files, from_run = data(view), data(case_study / "report" /
                                            "viewer.html")
    for a, b in zip(from_files["iterations"], from_run["iterations"]):
        assert a["layers"] == b["layers"]
        assert a["partings"] == b["partings"]


def test_the_viewer_plays_draws_and_needs_no_network(browser, case_study):
    page = case_study / "report" / "viewer.html"
    text = page.read_text(encoding="utf-8")
    # Nothing to fetch: the only URL is the SVG namespace.
    assert re.findall(r"https?://[^\s\"'<>]*", text) == [
        u for u in re.findall(r"https?://[^\s\"'<>]*", text)
        if u == "http://www.w3.org/2000/svg"]
    driver = browser.driver
    driver.execute_cdp_cmd("Network.enable", {})
    driver.execute_cdp_cmd("Network.emulateNetworkConditions", {
        "offline": True, "latency": 0, "downloadThroughput": 0,
        "uploadThroughput": 0})
    try:
        browser.open(page)
        assert browser.js("return performance.getEntriesByType('resource')"
                          ".length") == 0
        assert browser.js("return navigator.onLine") is False
        assert len(browser.state()["robots"]) == 9
        # Play for a second: the time advances (4 steps/s), then pause.
        browser.select("speed", 4)
        browser.set_time(0)
        browser.js("document.getElementById('play').click()")
        time.sleep(1.0)
        playing = browser.js("return window.catlasViewer.time")
        browser.js("document.getElementById('play').click()")
        assert browser.js("return window.catlasViewer.playing") is False
        assert 1.5 <= playing <= 8, playing
        paused = browser.js("return window.catlasViewer.time")
        time.sleep(0.3)
        assert browser.js("return window.catlasViewer.time") == paused
        assert int(browser.js("return document.getElementById('time').value")) \
            == math.floor(paused)
        # A screenshot that is not blank: the map's colours and the robots'.
        browser.select("iteration", 2)
        browser.set_time(20)
        png = driver.get_screenshot_as_png()
        counts = colour_counts(png)
        assert counts["non-white"] > 0.05, counts
        for name in ("class a", "class b", "class c", "crater"):
            assert counts[name] >= 20, counts
        assert browser.errors() == []
    finally:
        driver.execute_cdp_cmd("Network.emulateNetworkConditions", {
            "offline": False, "latency": 0, "downloadThroughput": -1,
            "uploadThroughput": -1})


def colour_counts(png):
    """The share of pixels that are not white, and the pixels near each
    class colour (the robots) and near the craters' brown."""
    import io
    from PIL import Image
    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"),
                       dtype=np.int32)
    pixels = image.reshape(-1, 3)
    def near(hex_colour):
        rgb = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
        return int((np.abs(pixels - rgb).sum(axis=1) < 30).sum())
    white = (pixels.min(axis=1) > 245).mean()
    return {"non-white": 1 - white, "class a": near("#1f77b4"),
            "class b": near("#ff7f0e"), "class c": near("#2ca02c"),
            "crater": near("#b5835a")}


# ---------------------------------------------------------------------------
# The static pictures, measured with the browser's own fonts


BOXES = """
  const box = (e) => { const b = e.getBBox(); return [b.x, b.y, b.x + b.width,
                                                      b.y + b.height]; };
  return Array.from(document.querySelectorAll(arguments[0])).map((e) => ({
    box: box(e), text: e.textContent,
    panel: e.closest('g.panel') ? Array.from(document.querySelectorAll(
        'g.panel')).indexOf(e.closest('g.panel')) : -1}));"""


def overlap(a, b, margin=0.0):
    return (a[0] < b[2] - margin and b[0] < a[2] - margin
            and a[1] < b[3] - margin and b[1] < a[3] - margin)


def test_static_pictures_keep_their_texts_apart_and_inside_the_map(
        browser, case_study, tmp_path):
    report = case_study / "report"
    # The run curves: legend entries of one row keep a gap.
    browser.load(report / "run.svg")
    entries = browser.js(BOXES, "g.legend-entry")
    assert len(entries) >= 4
    for i, a in enumerate(entries):
        for b in entries[i + 1:]:
            if a["panel"] != b["panel"]:
                continue
            grown = [a["box"][0] - 4, a["box"][1], a["box"][2] + 4,
                     a["box"][3]]
            assert not overlap(grown, b["box"]), (a, b)
    # The truth's map: the amounts of a state (h1 and h2 at q73) apart,
    # and off the bars.
    browser.load(report / "map-truth.svg")
    amounts = browser.js(BOXES, "text.amount")
    bars = browser.js(BOXES, "rect.stock")
    assert len(amounts) >= 10
    for i, a in enumerate(amounts):
        for b in amounts[i + 1:]:
            assert not overlap(a["box"], b["box"]), (a, b)
        for bar in bars:
            assert not overlap(a["box"], bar["box"], margin=0.5), (a, bar)
    # Degenerate shapes: everything drawn lies within the cells' extent.
    sc = catlas.Scenario.from_json({
        "name": "degenerate",
        "environment": {"states": [
            {"id": "a", "shape": [[0, 0], [1, 0], [1, 1], [0, 1]],
             "labels": ["site"]},
            {"id": "b", "shape": [[1, 0], [2, 0], [2, 1], [1, 1]]},
            {"id": "point", "shape": [[2.6, 1.2]]},
            {"id": "line", "shape": [[0, -0.4], [2, -0.4]]},
            {"id": "bowtie", "shape": [[-0.8, 0], [-0.2, 1], [-0.2, 0],
                                       [-0.8, 1.05]]}],
            "edges": [{"from": "a", "to": "b", "weight": 2},
                      {"from": "b", "to": "point", "weight": 1},
                      {"from": "a", "to": "line", "weight": 1},
                      {"from": "a", "to": "bowtie", "weight": 1}]},
        "resources": [{"name": "h1", "divisible": True},
                      {"name": "h2", "divisible": True}],
        "classes": [{"name": "A", "capabilities": ["x"], "capacity": 10}],
        "robots": [{"class": "A", "start": "a"}],
        "truth": {"h1": {"point": 3, "line": 4, "bowtie": 2},
                  "h2": {"point": 1, "line": 2.5, "bowtie": 1}},
        "specification": "F[0,3] T(0, site, {(x,1)}, {})"})
    page = tmp_path / "degenerate.svg"
    page.write_text(catlas.render(sc), encoding="utf-8")
    browser.load(page)
    cells = [c["box"] for c in browser.js(BOXES, "g.map polygon.state")]
    assert len(cells) == 5 and all(c[2] - c[0] > 1 for c in cells)
    area = [min(c[0] for c in cells), min(c[1] for c in cells),
            max(c[2] for c in cells), max(c[3] for c in cells)]
    for e in browser.js(BOXES, "g.map > *:not(defs)"):
        x0, y0, x1, y1 = e["box"]
        assert (x0 >= area[0] - 0.5 and y0 >= area[1] - 0.5
                and x1 <= area[2] + 0.5 and y1 <= area[3] + 0.5), (e, area)


# ---------------------------------------------------------------------------
# A 60x60 grid with 180 robots


def grid_scenario(n=60, m=60, horizon=70, seed=3):
    """The scalability study's scenario (docs/sweep.md), n x n, m robots per
    class, with a mission of `horizon` steps."""
    rng = random.Random(seed)
    cells = [(r, c) for r in range(n) for c in range(n)]
    truth = {"h1": {}, "h2": {}}
    for h in truth:
        for r, c in rng.sample(cells, 40):
            truth[h][f"r{r}c{c}"] = rng.randint(1, 20)
    return catlas.Scenario.from_json({
        "name": f"grid-{n}x{n}-m{m}",
        "environment": {"grid": {"rows": n, "cols": n, "weight": 1,
                                 "wait": True, "labels": {
                                     "BottomRight": [[0, n - 1]],
                                     "TopRight": [[n - 1, n - 1]]}}},
        "resources": [{"name": "h1", "divisible": True},
                      {"name": "h2", "divisible": True}],
        "classes": [{"name": g, "capabilities": [g], "capacity": 50}
                    for g in ("a", "b", "c")],
        "robots": [{"class": "a", "start": "r0c0", "count": m},
                   {"class": "b", "start": f"r{n - 1}c0", "count": m},
                   {"class": "c", "start": f"r{(n - 1) // 2}c0", "count": m}],
        "truth": truth,
        "specification": f"F[0,{horizon}] T(1, BottomRight, {{(a,{m})}}, "
                         f"{{(h1,10)}}) && F[0,{horizon}] T(1, TopRight, "
                         f"{{(b,{m})}}, {{(h2,10)}})",
    })


def walking_plan(sc, seed=5):
    """Every robot walks at random, every step to a neighbour, and takes
    along up to 5 of each resource lying where it leaves (replayed as the
    monitor does: arrivals, then pickups in robot order)."""
    rng = random.Random(seed)
    out = {}
    for u, v, _ in sc.edges:
        if u != v:
            out.setdefault(u, []).append(v)
    truth = sc.truth
    stock = {(h, q): truth[i, j] for i, h in enumerate(sc.resources)
             for j, q in enumerate(sc.states) if truth[i, j] > 0}
    info = sc.robot_info
    at = [r["start"] for r in info]
    robots = [{"id": r["id"], "class": r["class"], "start": r["start"],
               "timeline": [r["start"]], "carry": []} for r in info]
    arriving = {}
    for k in range(sc.horizon):
        for (h, q), a in arriving.pop(k, {}).items():
            stock[(h, q)] = stock.get((h, q), 0) + a
        for j, robot in enumerate(robots):
            nxt = rng.choice(out[at[j]])
            amounts = {}
            for h in sc.resources:
                a = min(5, stock.get((h, at[j]), 0))
                if a > 0:
                    stock[(h, at[j])] -= a
                    amounts[h] = a
                    arrival = arriving.setdefault(k + 1, {})
                    arrival[(h, nxt)] = arrival.get((h, nxt), 0) + a
            if amounts:
                robot["carry"].append({"t": k, "from": at[j], "to": nxt,
                                       "amounts": amounts})
            robot["timeline"].append(nxt)
            at[j] = nxt
    return catlas.Plan.from_dict({"horizon": sc.horizon, "robots": robots})


def test_a_60x60_grid_with_180_robots_loads_fast_and_plays_smoothly(
        browser, tmp_path):
    sc = grid_scenario()
    plan = walking_plan(sc)
    replay = catlas.check(sc, plan)
    assert replay.feasible, replay.violations[:3]
    assert len(plan.robots) == 180
    page = tmp_path / "grid.html"
    page.write_text(catlas.render(sc, plan=plan, html=True), encoding="utf-8")
    # A small page first, so that the browser itself is warm.
    tiny = catlas.Scenario.load(source("examples/tiny-carry.json"))
    warm = tmp_path / "warm.html"
    warm.write_text(catlas.render(tiny, plan=catlas.Plan.load(source(
        "tests/cli/data/plan-tiny-carry.json")), html=True), encoding="utf-8")
    browser.open(warm)
    started = time.monotonic()
    browser.open(page)
    wall = time.monotonic() - started
    ready = browser.js("return window.catlasViewer.readyAt")
    assert ready < 2000, f"ready {ready:.0f} ms after navigation start"
    assert len(browser.state()["robots"]) == 180
    # Play at 8 steps/s for two seconds; record the animation frames.
    browser.select("speed", 8)
    browser.js("""window.__frames = [];
      (function frame(ts) { window.__frames.push(ts);
        if (window.__frames.length < 100000) requestAnimationFrame(frame);
      })(performance.now());
      window.catlasViewer.stats.frames = 0;
      window.catlasViewer.stats.drawMs = 0;
      window.catlasViewer.play();""")
    time.sleep(2.0)
    stats = browser.js("""window.catlasViewer.pause();
      const f = window.__frames, gaps = [];
      for (let i = 1; i < f.length; ++i) gaps.push(f[i] - f[i - 1]);
      gaps.sort((a, b) => a - b);
      const s = window.catlasViewer.stats;
      return {frames: s.frames, draw_ms: s.drawMs / Math.max(1, s.frames),
              median_gap_ms: gaps[gaps.length >> 1],
              p95_gap_ms: gaps[Math.floor(gaps.length * 0.95)],
              span_ms: f[f.length - 1] - f[0],
              time: window.catlasViewer.time};""")
    fps = 1000 * stats["frames"] / max(stats["span_ms"], 1)
    print(f"\n60x60 grid, 180 robots, K={sc.horizon}: page "
          f"{page.stat().st_size / 1e6:.1f} MB, ready {ready:.0f} ms "
          f"(load {wall:.2f} s wall), {fps:.0f} frames/s, median frame "
          f"{stats['median_gap_ms']:.1f} ms, p95 {stats['p95_gap_ms']:.1f} ms,"
          f" draw {stats['draw_ms']:.2f} ms a frame")
    assert stats["time"] > 8  # it played: 2 s at 8 steps/s
    assert stats["median_gap_ms"] < 34, stats  # at least 30 frames/s
    assert stats["draw_ms"] < 8, stats
    assert browser.errors() == []
