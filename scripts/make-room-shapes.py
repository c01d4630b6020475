#!/usr/bin/env python3
"""The shape suite's missions on maps with rooms (tests/data/shapes/r9-*.json, rc-*.json).

Writes, for each mission, the scenario NAME.json and a witness plan
NAME.witness.json next to it, and prints the mission's cases.tsv line. The
optimum of each mission is obtained without catlas: the upper bound by the
argument in its line (distances on the map, the stock, who can carry), the
lower bound by the witness plan, built here from breadth-first shortest paths
and scored by the monitor in the ctest (tests/planner/test_shape_suite.cpp).

Two maps, both grids with walls (`blocked` cells) and doors, every move of
weight 1 and a self-loop at every cell:
  rooms9    15 x 18 cells, 3 x 3 rooms, 217 states;
  corridor  11 x 16 cells, four rooms off a corridor and one below it, 134 states.
Classes: a carries (capacity 20), b and c carry nothing (capacity 0), so that
resources move only with robots of class a.

    python3 scripts/make-room-shapes.py [DIR]   # DIR: tests/data/shapes
"""
import json
import sys
from collections import deque
from fractions import Fraction as Fr
from pathlib import Path


class Map:
    def __init__(self, name, rows, cols, walls, doors, places):
        self.name = name
        self.rows, self.cols = rows, cols
        self.blocked = sorted(set(walls) - set(doors))
        self.cells = {(r, c) for r in range(rows) for c in range(cols)} - set(self.blocked)
        self.places = places  # name -> (row, col)

    def environment(self, labels):
        return {"grid": {"rows": self.rows, "cols": self.cols, "weight": 1, "wait": True,
                         "blocked": [list(b) for b in self.blocked],
                         "labels": {l: [list(self.places[l])] for l in labels}}}

    def path(self, src, dst):
        """A shortest path src..dst (cells), neighbours tried in a fixed order."""
        parent = {src: None}
        queue = deque([src])
        while queue:
            u = queue.popleft()
            if u == dst:
                break
            for dr, dc in ((-1, 0), (0, -1), (0, 1), (1, 0)):
                v = (u[0] + dr, u[1] + dc)
                if v in self.cells and v not in parent:
                    parent[v] = u
                    queue.append(v)
        out = [dst]
        while out[-1] != src:
            out.append(parent[out[-1]])
        return out[::-1]

    def dist(self, a, b):
        return len(self.path(self.places[a], self.places[b])) - 1


def rooms9():
    rows, cols = 15, 18
    walls = ([(5, c) for c in range(cols)] + [(10, c) for c in range(cols)] +
             [(r, 6) for r in range(rows)] + [(r, 12) for r in range(rows)])
    doors = [(2, 6), (12, 6), (7, 6), (2, 12), (8, 12), (5, 1), (5, 15), (10, 9), (10, 16)]
    places = {"home": (0, 0), "lab": (14, 17), "dock": (14, 0), "site": (0, 17),
              "p1": (7, 3), "p2": (8, 9), "p3": (2, 15)}
    return Map("rooms9", rows, cols, walls, doors, places)


def corridor():
    rows, cols = 11, 16
    walls = ([(4, c) for c in range(cols)] + [(6, c) for c in range(cols)] +
             [(r, c) for r in list(range(0, 4)) + list(range(7, 11)) for c in (5, 10)])
    doors = [(4, 2), (4, 7), (4, 13), (6, 7), (6, 14), (6, 2)]
    places = {"home": (0, 0), "north": (10, 0), "east": (10, 15), "south": (0, 15),
              "mid": (1, 7), "top": (9, 7), "end": (5, 15), "west": (5, 0)}
    return Map("corridor", rows, cols, walls, doors, places)


def cell_id(cell):
    return "r%dc%d" % cell


class Mission:
    """A scenario and its witness plan, robots moved along shortest paths."""

    def __init__(self, name, m, robots, truth, spec, horizon, labels):
        self.name, self.map, self.spec, self.horizon = name, m, spec, horizon
        self.labels = labels
        self.robots = robots  # [(class, place, count)]
        self.truth = truth  # {resource: {place: amount}}
        self.ids, self.at = [], {}
        counts = {}
        for cls, place, count in robots:
            for _ in range(count):
                counts[cls] = counts.get(cls, 0) + 1
                rid = "%s.%d" % (cls, counts[cls])
                self.ids.append((rid, cls, place))
                self.at[rid] = [m.places[place]]
        self.carry = {rid: [] for rid, _, _ in self.ids}
        self.claims = []

    def wait(self, rid, until):
        """Stay where the robot is until time `until`."""
        tl = self.at[rid]
        assert len(tl) - 1 <= until, (self.name, rid, until)
        tl.extend([tl[-1]] * (until - (len(tl) - 1)))

    def go(self, rid, place, load=None, leave=None):
        """From where the robot is to `place` (leaving at `leave`), carrying `load`."""
        if leave is not None:
            self.wait(rid, leave)
        tl = self.at[rid]
        steps = self.map.path(tl[-1], self.map.places[place])
        for u, v in zip(steps, steps[1:]):
            if load:
                self.carry[rid].append({"t": len(tl) - 1, "from": cell_id(u), "to": cell_id(v),
                                        "amounts": dict(load)})
            tl.append(v)
        return len(tl) - 1

    def claim(self, task, t, credit):
        self.claims.append({"task": task, "t": t, "credit": float(credit)})

    def scenario(self):
        return {
            "name": self.name,
            "environment": self.map.environment(self.labels),
            "resources": [{"name": "h1", "divisible": True}, {"name": "h2", "divisible": False}],
            "classes": [
                {"name": "a", "capabilities": ["a"], "capacity": 20,
                 "sensor": {"sigma": {"h1": 1.5, "h2": 1.5}, "radius": 0}},
                {"name": "b", "capabilities": ["b"], "capacity": 0,
                 "sensor": {"sigma": {"h1": 2.4, "h2": 2.4}, "radius": 1}},
                {"name": "c", "capabilities": ["c"], "capacity": 0,
                 "sensor": {"sigma": {"h1": 1.5, "h2": 1.5}, "radius": 0}}],
            "robots": [{"class": c, "start": cell_id(self.map.places[p]), "count": n}
                       for c, p, n in self.robots],
            "truth": {h: {cell_id(self.map.places[p]): a for p, a in piles.items()}
                      for h, piles in self.truth.items()},
            "specification": self.spec,
            "belief": {"prior_mean": 0, "prior_variance": 3.0},
            "loop": {"alpha": 1.0, "decay": 0.8, "max_iterations": 20, "patience": 2,
                     "seed": 1, "exploration_weight": 0.001},
            "solver": {"time_limit_s": 60, "mip_gap": 0.001, "threads": 2},
        }

    def witness(self):
        robots = []
        for rid, cls, place in self.ids:
            self.wait(rid, self.horizon)
            entry = {"id": rid, "class": cls, "start": cell_id(self.map.places[place]),
                     "timeline": [cell_id(c) for c in self.at[rid]]}
            if self.carry[rid]:
                entry["carry"] = self.carry[rid]
            robots.append(entry)
        return {"horizon": self.horizon, "robots": robots, "claims": self.claims}


def frac(x):
    x = Fr(x)
    return str(x.numerator) if x.denominator == 1 else "%d/%d" % (x.numerator, x.denominator)


def missions():
    A, B = rooms9(), corridor()
    d = A.dist
    out = []

    # --- rooms9 -------------------------------------------------------------
    m = Mission("r9-F-res", A, [("a", "home", 2), ("b", "home", 1), ("c", "home", 1)],
                {"h1": {"p1": 15}}, "F[0,40] T(2, lab, {(b,1)}, {(h1,10)})", 42, ["lab"])
    t = m.go("a.1", "p1")
    t = m.go("a.1", "lab", {"h1": 10})
    m.go("b.1", "lab")
    m.claim(0, t, 1)
    out.append((m, "F, resources, a task far from its stock", Fr(1),
                "J_sat <= 1; a.1 fetches 10 h1 at p1 (%d steps) and brings them to lab (%d): "
                "at lab at %d with b.1 (%d steps), claimed in full" %
                (d("home", "p1"), d("p1", "lab"), t, d("home", "lab"))))

    D = d("home", "lab")
    m = Mission("r9-U-coupled", A, [("a", "home", 2), ("b", "lab", 1), ("c", "home", 1)],
                {}, "T(0, home, {(c,1)}) U[10,40] T(0, lab, {(c,1)})", 40, ["home", "lab"])
    m.go("c.1", "lab", leave=40 - D)
    opt = Fr(1, 2) * (1 + Fr(41 - D, 40))
    out.append((m, "U, capabilities, one robot for both sides", opt,
                "c.1 is the only robot with c and home-lab is %d steps: with it at lab at s it "
                "was at home at r <= s-%d only, so the mean of the left over [0,s) is at most "
                "(s-%d)/s, largest at s=40; the value is 1/2(1+%d/40) (leaving home at %d); "
                "with the right side 0 it is at most 1/2" % (D, D, D - 1, 41 - D, 40 - D)))

    arr = d("home", "p2") + d("p2", "dock")
    m = Mission("r9-U-res-res", A, [("a", "home", 2), ("b", "dock", 1), ("c", "home", 1)],
                {"h1": {"p1": 15}, "h2": {"dock": 12, "p2": 20}},
                "T(0, dock, {(b,1)}, {(h2,1)}) U[15,45] T(1, lab, {(a,1)}, {(h1,10)})", 46,
                ["dock", "lab"])
    m.go("a.1", "p2")
    assert m.go("a.1", "dock", {"h2": 20}) == arr
    m.go("a.2", "p1")
    m.go("a.2", "lab", {"h1": 10})
    paid = list(range(0, 12)) + list(range(arr, 45))
    for r in paid:
        m.claim(0, r, 1)
    m.claim(1, 45, 1)
    opt = Fr(1, 2) * (1 + Fr(len(paid), 45))
    out.append((m, "U of two resource tasks, indivisible stock spent at every step", opt,
                "each paid left instance spends 1 h2 at dock (whole units: no half claim); "
                "dock holds 12, the rest is at p2, which class a (from home) brings to dock at "
                "%d at the earliest: at most 12+(s-%d) paid in [0,s); the right side needs "
                "a at lab (%d steps), so it is 0 for s<%d; the best is s=45: "
                "1/2(1+%d/45); s<%d gives at most 1/2(0+12/15)" %
                (arr, arr, D, D, len(paid), D)))

    e = d("p2", "lab")
    m = Mission("r9-GF-res", A, [("a", "p2", 2), ("b", "lab", 1), ("c", "home", 1)],
                {"h1": {"p2": 40}}, "G[0,20] F[0,5] T(0, lab, {(b,1)}, {(h1,4)})", 25, ["lab"])
    m.go("a.1", "p2")
    assert m.go("a.1", "lab", {"h1": 8}) == e
    m.claim(0, e, 1)
    m.claim(0, 20, 1)
    opt = Fr(21 - (e - 5), 21)
    out.append((m, "G F of a resource task far from its stock", opt,
                "h1 lies at p2 only, %d steps from lab: no claim is paid before %d, so the "
                "windows [s,s+5] with s<%d hold nothing; claims at %d and 20 (4 h1 each) cover "
                "s=%d..20: %d of the 21" % (e, e, e - 5, e, e - 5, 21 - (e - 5))))

    m = Mission("r9-GF-scarce", A, [("a", "p2", 2), ("b", "lab", 1), ("c", "home", 1)],
                {"h1": {"p2": 10}}, "G[0,20] F[0,2] T(0, lab, {(b,1)}, {(h1,5)})", 22, ["lab"])
    assert m.go("a.1", "lab", {"h1": 10}) == e
    m.claim(0, e, 1)
    m.claim(0, e + 3, 1)
    out.append((m, "G F of a resource task, scarce stock", Fr(6, 21),
                "10 h1 pay claims of total credit 2 (5 each), and a claim at t counts in the "
                "windows s=t-2..t only: the sum over s of the window's best claim is at most "
                "3*2, so J_sat <= 6/21; claims at %d and %d (h1 from p2 at lab at %d) reach it" %
                (e, e + 3, e)))

    S = d("home", "site")
    arr = d("home", "p3") + d("p3", "site")
    m = Mission("r9-U-G-half", A, [("a", "home", 2), ("b", "site", 1), ("c", "home", 1)],
                {"h2": {"p3": 6}},
                "T(0, home, {(c,1)}) U[5,30] G[0,4] T(0, site, {(c,1)}, {(h2,2)})", 34,
                ["home", "site"])
    m.go("a.1", "p3")
    assert m.go("a.1", "site", {"h2": 6}) == arr
    for tau in range(arr, arr + 5):
        m.claim(1, tau, Fr(1, 2))
    out.append((m, "U of G of a resource task, the right side's robot needed on the left", Fr(3, 4),
                "c.1 is the only c; h2 (6, indivisible, at p3) reaches site at %d at the "
                "earliest; a full claim needs c.1 at site and 2 h2, a half claim (1 h2) needs "
                "neither c.1 nor more: with c.1 at home throughout, 5 half claims give "
                "1/2(1/2+1); with c.1 at site at some tau<=s+4 it left home by s-%d, so the left "
                "mean is at most (s-%d)/s<=%d/30 and G at most 3/5 (6 h2): 1/2(3/5+%d/30)<3/4; "
                "s<%d gives at most 1/2" %
                (arr, S - 4, S - 5, 30 - S + 5, 30 - S + 5, arr)))

    # And of three parts: the until of r9-U-coupled, a G F with scarce h1, an F at site.
    k2 = d("home", "p1") + d("p1", "lab")
    m = Mission("r9-and3", A, [("a", "home", 2), ("b", "lab", 1), ("c", "home", 1)],
                {"h1": {"p1": 10}, "h2": {"p3": 8}},
                "(T(0, home, {(c,1)}) U[10,40] T(0, lab, {(c,1)})) && "
                "(G[0,40] F[0,3] T(0, lab, {(b,1)}, {(h1,5)})) && "
                "(F[0,40] T(1, site, {(a,1)}, {(h2,8)}))", 43, ["home", "lab", "site"])
    m.go("c.1", "lab", leave=40 - D)
    m.go("a.1", "p1")
    assert m.go("a.1", "lab", {"h1": 10}) == k2
    m.claim(2, k2, 1)
    m.claim(2, k2 + 4, 1)
    m.go("a.2", "p3")
    t3 = m.go("a.2", "site", {"h2": 8})
    m.claim(3, t3, 1)
    p1 = Fr(1, 2) * (1 + Fr(41 - D, 40))
    p2 = Fr(8, 41)
    opt = (p1 + p2 + 1) / 3
    out.append((m, "and of three parts: U with one robot, G F of scarce h1, F of h2", opt,
                "the mean of three parts, each at most: the until %s (as r9-U-coupled: only c.1 "
                "has c); the G F %s (10 h1 at p1 reach lab at %d at the earliest, credit 2 in "
                "all, a claim counts in 4 windows); the F 1; a plan reaches all three" %
                (frac(p1), frac(p2), k2)))

    # And of four parts, two of them sharing h1.
    m = Mission("r9-and4", A, [("a", "home", 2), ("b", "lab", 1), ("c", "home", 1)],
                {"h1": {"p1": 10, "p3": 5}, "h2": {"p3": 6}},
                "(T(0, home, {(c,1)}) U[5,30] G[0,4] T(0, site, {(c,1)}, {(h2,2)})) && "
                "(G[0,40] F[0,3] T(0, lab, {(b,1)}, {(h1,5)})) && "
                "(G[0,20] T(0, home, {(c,1)})) && "
                "(F[0,40] T(1, site, {(a,1)}, {(h1,5)}))", 43, ["home", "lab", "site"])
    m.go("a.1", "p3")
    assert m.go("a.1", "site", {"h2": 6, "h1": 5}) == arr
    for tau in range(arr, arr + 5):
        m.claim(1, tau, Fr(1, 2))
    m.claim(4, arr, 1)
    m.go("a.2", "p1")
    m.go("a.2", "lab", {"h1": 10})
    m.claim(2, k2, 1)
    m.claim(2, k2 + 4, 1)
    opt = (Fr(3, 4) + Fr(8, 41) + 1 + 1) / 4
    out.append((m, "and of four parts: U of G, G F and F sharing h1, G", opt,
                "the first part at most 3/4 (as r9-U-G-half), the third 1; the second and the "
                "fourth share 15 h1 (5 a unit of credit): with credit C2 to the G F (at most "
                "4*C2/41, h1 at lab from %d) and C4<=1 to the F, C2+C4<=3, so their sum is at "
                "most 1+8/41; a plan reaches all four" % k2))

    # --- corridor -----------------------------------------------------------
    b = B.dist
    m = Mission("rc-F-or", B, [("a", "home", 2), ("b", "south", 1), ("c", "home", 1)],
                {"h1": {"mid": 20}, "h2": {"west": 4}},
                "F[0,30] T(1, east, {(b,1)}, {(h1,20)}) || F[0,30] T(1, south, {(a,1)}, {(h2,6)})",
                31, ["east", "south"])
    m.go("a.1", "west")
    t = m.go("a.1", "south", {"h2": 4})
    m.claim(1, t, Fr(1, 2))
    out.append((m, "or of two F, resources, neither payable in full", Fr(1, 2),
                "h1 lies at mid only, %d steps from home and %d from east: none reaches east "
                "by 30, so the first operand is 0; 4 h2 exist where 6 are asked: the "
                "resource predicate is 0, the second operand at most 1/2, met by a claim 1/2 "
                "(3 h2) at %d" % (b("home", "mid"), b("mid", "east"), t)))

    W = b("home", "west")
    WE = b("west", "east")
    arr = b("home", "mid") + b("mid", "east")
    m = Mission("rc-U-shared", B, [("a", "home", 2), ("b", "west", 1), ("c", "home", 1)],
                {"h1": {"mid": 15}},
                "T(0, west, {(a,1)}) U[20,40] T(2, east, {(a,2)}, {(h1,15)})", 42,
                ["west", "east"])
    m.go("a.1", "west")
    m.go("a.1", "east", leave=40 - WE)
    m.go("a.2", "mid")
    assert m.go("a.2", "east", {"h1": 15}) == arr
    m.claim(1, 40, 1)
    held = 40 - WE - W + 1
    opt = Fr(1, 2) * (1 + Fr(held, 40))
    out.append((m, "U, both robots of a class needed on the right, one on the left", opt,
                "west is %d from home and %d from east; the right side needs both a at east "
                "for j of the 3 steps from s (value (1+j/3)/2 with the 15 h1 from mid, at east "
                "from %d): the left then holds at most at r=%d..s+3-j-%d, so with j=3 and s=40 "
                "1/2(1+%d/40); j=2: 1/2(5/6+%d/40), j=1: 1/2(2/3+%d/40), j=0: 1/2(1/2+%d/40), "
                "all lower" % (W, WE, arr, W, WE, held, held + 1, held + 2, 40 - W)))

    arr = b("home", "end") + b("end", "south")
    m = Mission("rc-GF-res", B, [("a", "home", 2), ("b", "north", 1), ("c", "south", 1)],
                {"h2": {"end": 9}}, "G[0,30] F[0,4] T(1, south, {(c,1)}, {(h2,3)})", 35,
                ["south"])
    m.go("a.1", "end")
    assert m.go("a.1", "south", {"h2": 9}) == arr
    m.claim(0, arr, 1)
    m.claim(0, arr + 1, 1)
    gf = Fr(30 - (arr - 4) + 1, 31)
    out.append((m, "G F of a resource task far from its stock", gf,
                "h2 lies at end only; class a reaches south with it at %d at the earliest "
                "(%d+%d): windows [s,s+4] with s<%d hold nothing; claims at %d and %d cover "
                "s=%d..30" % (arr, b("home", "end"), b("end", "south"), arr - 4, arr, arr + 1,
                              arr - 4)))

    NT = b("north", "top")
    m = Mission("rc-and4", B, [("a", "home", 2), ("b", "north", 1), ("c", "south", 1)],
                {"h2": {"end": 9}, "h1": {"west": 10}},
                "(T(0, north, {(b,1)}) U[10,30] T(0, top, {(b,1)})) && "
                "(G[0,30] F[0,4] T(1, south, {(c,1)}, {(h2,3)})) && "
                "(F[0,34] T(0, mid, {}, {(h1,10)})) && "
                "(G[0,10] T(0, home, {(a,1)}))", 35, ["north", "top", "south", "mid", "home"])
    m.go("b.1", "top", leave=30 - NT)
    m.go("a.1", "end")
    m.go("a.1", "south", {"h2": 9})
    m.claim(2, arr, 1)
    m.claim(2, arr + 1, 1)
    m.go("a.2", "west", leave=11)
    t = m.go("a.2", "mid", {"h1": 10})
    m.claim(3, t, 1)
    p1 = Fr(1, 2) * (1 + Fr(31 - NT, 30))
    opt = (p1 + gf + 1 + 1) / 4
    out.append((m, "and of four parts: U with one robot, G F of h2, F of h1, G", opt,
                "the mean of four parts, each at most: the until %s (b.1, the only b, is %d "
                "steps from north to top: the left mean at most (s-%d)/s, s=30); the G F %s (as "
                "rc-GF-res); the F and the G 1; a plan reaches all four" %
                (frac(p1), NT, NT - 1, frac(gf))))
    return out


def main():
    out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "tests/data/shapes")
    for m, shape, opt, how in missions():
        with open(out_dir / (m.name + ".json"), "w") as f:
            json.dump(m.scenario(), f, indent=1)
            f.write("\n")
        with open(out_dir / (m.name + ".witness.json"), "w") as f:
            json.dump(m.witness(), f, indent=1)
            f.write("\n")
        print("\t".join([m.name, shape, "witness", "--stocks truth --alpha 0", frac(opt),
                         how + " (witness: %s.witness.json)" % m.name]))


if __name__ == "__main__":
    main()
