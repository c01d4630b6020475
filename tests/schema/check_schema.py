"""The JSON Schema of scenario files (`catlas schema`) against the reader.

Run by ctest (`schema`) as: check_schema.py CATLAS SOURCE_DIR WORK_DIR, with
the jsonschema module (Debian python3-jsonschema, scripts/setup.sh). Checks:

- the schema is a valid draft 2020-12 schema, and docs/scenario.schema.json
  is the output of `catlas schema`;
- every scenario the reader accepts is accepted by the schema: the examples
  (examples/*.json, examples/python/*.json) and every file of the tests'
  data that `catlas validate` accepts;
- mutations of the scenarios in tests/schema/data (and the examples), made
  from the schema itself, are refused by the reader and by the schema, the
  reader naming the place: a value of the wrong type, an unknown key, a
  number or an integer outside its range, a fraction where an integer is
  expected, a missing required key, an empty name, a name given twice, a
  point of three coordinates; every member the schema declares is mutated
  at least once.
"""
import copy
import json
import pathlib
import re
import subprocess
import sys

try:
    import jsonschema
except ImportError:
    sys.exit("check_schema: the Python module jsonschema is missing (Debian "
             "python3-jsonschema: bash scripts/setup.sh)")

CATLAS, SOURCE, WORK = (pathlib.Path(a) for a in sys.argv[1:4])
WORK.mkdir(parents=True, exist_ok=True)
LOCATED = re.compile(r"^catlas: error: [^ :]+(?::\d+:\d+)?(?: (/\S*))?: ")

failures = []


def fail(message):
    failures.append(message)


def catlas(*args):
    return subprocess.run([str(CATLAS), *map(str, args)], cwd=SOURCE,
                          capture_output=True, text=True, check=False)


# --- the schema itself ------------------------------------------------------

printed = catlas("schema")
if printed.returncode != 0:
    sys.exit(f"check_schema: catlas schema exited {printed.returncode}: "
             f"{printed.stderr}")
SCHEMA = json.loads(printed.stdout)
jsonschema.Draft202012Validator.check_schema(SCHEMA)
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
committed = SOURCE / "docs" / "scenario.schema.json"
if committed.read_text() != printed.stdout:
    fail("docs/scenario.schema.json is not the output of `catlas schema` "
         "(regenerate it: build/catlas schema > docs/scenario.schema.json)")


def schema_errors(document):
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message}"
            for e in VALIDATOR.iter_errors(document)]


# --- what the reader accepts, the schema accepts -----------------------------

def scenario_like(path):
    try:
        document = json.loads(path.read_text())
    except (ValueError, UnicodeDecodeError):
        return None
    if isinstance(document, dict) and "environment" in document:
        return document
    return None


examples = sorted((SOURCE / "examples").glob("*.json")) + sorted(
    (SOURCE / "examples" / "python").glob("*.json"))
if not examples:
    fail("no example scenario found")
accepted = 0
for path in examples:
    document = scenario_like(path)
    if document is None:
        fail(f"{path.relative_to(SOURCE)}: not a scenario")
        continue
    result = catlas("validate", path)
    if result.returncode != 0:
        fail(f"{path.relative_to(SOURCE)}: catlas validate refuses it: "
             f"{result.stderr}")
    for error in schema_errors(document):
        fail(f"{path.relative_to(SOURCE)}: the schema refuses an example: "
             f"{error}")
    accepted += 1
for folder in ("tests/cli/data", "tests/data", "tests/schema/data"):
    for path in sorted((SOURCE / folder).rglob("*.json")):
        document = scenario_like(path)
        if document is None:
            continue
        if catlas("validate", path).returncode != 0:
            continue  # refused by the reader: the mutations below cover those
        for error in schema_errors(document):
            fail(f"{path.relative_to(SOURCE)}: valid for catlas, refused by "
                 f"the schema: {error}")
        accepted += 1


# --- mutations: refused by the reader and by the schema ---------------------

def pointer(path):
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1")
                   for p in path)


def alternative(schema, value):
    """The alternative of an anyOf that a value of this JSON type takes."""
    kinds = {bool: "boolean", int: "integer", float: "number", str: "string",
             list: "array", dict: "object"}
    kind = kinds[type(value)]
    for option in schema.get("anyOf", []):
        declared = option.get("type")
        if declared == kind or (declared == "number" and kind == "integer"):
            return option
    return None


def wrong_value(schema):
    declared = schema.get("type")
    if "anyOf" in schema:
        return "neither"
    return {"string": 3, "number": "1", "integer": "1", "boolean": 1,
            "object": [], "array": {}}[declared]


# Each mutation: (the path, what was done, the new value; None: removed).
mutations = []
# Values at a bound of the schema, which the reader must take too.
boundaries = []
covered = set()
# Members whose bounds the reader takes only with other values of the file:
# grid cells must lie inside the grid, a grid has at most 1 000 000 cells,
# and a distribution's probabilities sum to 1.
CROSS_FIELD = {"environment/grid/rows", "environment/grid/cols",
               "environment/grid/blocked/[]/0",
               "environment/grid/blocked/[]/1",
               "environment/grid/labels/{}/[]/0",
               "environment/grid/labels/{}/[]/1",
               # The probabilities of a duration distribution sum to 1, and
               # its true law takes steps of the distribution.
               "environment/edges/[]/durations/[]/p",
               "environment/edges/[]/true_durations/[]/p",
               "environment/edges/[]/true_durations/[]/steps"}


def member_key(schema_path):
    return "/".join(schema_path)


def walk(document, value, schema, path, schema_path):
    """Mutations of `value` (at `path` in `document`) that break `schema`."""
    if "anyOf" in schema and "type" not in schema:  # one of several types
        mutations.append((path, "wrong type", wrong_value(schema)))
        option = alternative(schema, value)
        if option is not None:
            walk(document, value, option, path, schema_path)
        return
    kind = schema.get("type")
    if kind in ("number", "integer"):
        mutations.append((path, "wrong type", "1"))
        # The bounds themselves are taken (a schema looser than the reader
        # would fail here).
        for bound in ("minimum", "maximum"):
            if bound in schema and member_key(schema_path) not in CROSS_FIELD:
                boundaries.append((path, "at the " + bound, schema[bound]))
        if "minimum" in schema:
            mutations.append((path, "below the minimum",
                              schema["minimum"] - 1))
        if "exclusiveMinimum" in schema:
            mutations.append((path, "at the exclusive minimum",
                              schema["exclusiveMinimum"]))
        if "maximum" in schema:
            mutations.append((path, "above the maximum",
                              schema["maximum"] + 1))
        if "exclusiveMaximum" in schema:
            mutations.append((path, "at the exclusive maximum",
                              schema["exclusiveMaximum"]))
        if kind == "integer":
            mutations.append((path, "a fraction", value + 0.5))
    elif kind == "string":
        mutations.append((path, "wrong type", 3))
        if schema.get("minLength") == 1:
            mutations.append((path, "empty", ""))
    elif kind == "boolean":
        mutations.append((path, "wrong type", 1))
    elif kind == "array":
        mutations.append((path, "wrong type", {}))
        if "prefixItems" in schema:
            mutations.append((path, "too long", list(value) + [0]))
            for i, item_schema in enumerate(schema["prefixItems"]):
                walk(document, value[i], item_schema, path + [i],
                     schema_path + [str(i)])
        elif value:
            if schema.get("uniqueItems"):
                mutations.append((path, "an item twice",
                                  list(value) + [value[0]]))
            walk(document, value[0], schema["items"], path + [0],
                 schema_path + ["[]"])
    elif kind == "object":
        if path:  # (not the document itself)
            mutations.append((path, "wrong type", []))
        properties = schema.get("properties")
        if properties is not None:  # a table of the reader
            mutations.append((path + ["zz_unknown"], "unknown key", 1))
            for key in schema.get("required", []):
                mutations.append((path + [key], "missing", None))
            for key, member in properties.items():
                if key in value:
                    covered.add(member_key(schema_path + [key]))
                    walk(document, value[key], member, path + [key],
                         schema_path + [key])
        elif value:  # a map {name: value}
            name, entry = next(iter(value.items()))
            mutations.append((path + [""], "an empty name",
                              copy.deepcopy(entry)))
            walk(document, entry, schema["additionalProperties"],
                 path + [name], schema_path + ["{}"])


def declared_members(schema, schema_path):
    """Every member a table of the schema declares, as walk names them."""
    out = set()
    if "type" not in schema:
        for option in schema.get("anyOf", []):
            out |= declared_members(option, schema_path)
    if "properties" in schema:
        for key, member in schema["properties"].items():
            out.add(member_key(schema_path + [key]))
            out |= declared_members(member, schema_path + [key])
    if "items" in schema:
        out |= declared_members(schema["items"], schema_path + ["[]"])
    if isinstance(schema.get("additionalProperties"), dict):
        out |= declared_members(schema["additionalProperties"],
                                schema_path + ["{}"])
    return out


def set_at(document, path, value):
    target = document
    for p in path[:-1]:
        target = target[p]
    if value is None:
        del target[path[-1]]
    else:
        target[path[-1]] = value


def absolute_lomap(document, folder):
    environment = document.get("environment")
    if isinstance(environment, dict) and isinstance(
            environment.get("lomap"), str) and environment["lomap"]:
        environment["lomap"] = str((folder / environment["lomap"]).resolve())


sources = sorted((SOURCE / "tests" / "schema" / "data").glob("*.json")) + [
    SOURCE / "examples" / "planetary-dynamics.json",
    SOURCE / "examples" / "scalability-5x5-m1.json"]
count = 0
for source in sources:
    original = json.loads(source.read_text())
    absolute_lomap(original, source.parent)
    mutations.clear()
    boundaries.clear()
    walk(original, original, SCHEMA, [], [])
    for path, what, value in boundaries:
        document = copy.deepcopy(original)
        set_at(document, path, value)
        name = f"{source.stem}: {what} at {pointer(path)}"
        for error in schema_errors(document):
            fail(f"{name}: the schema refuses it: {error}")
        mutated = WORK / "mutated.json"
        mutated.write_text(json.dumps(document, indent=2))
        # (Limits raised: a count of 100 000 robots is within the format.)
        result = catlas("validate", mutated, "--max-robots", "10000000")
        if result.returncode != 0:
            fail(f"{name}: catlas validate refuses it: {result.stderr}")
        count += 1
    for path, what, value in mutations:
        document = copy.deepcopy(original)
        set_at(document, path, value)
        name = f"{source.stem}: {what} at {pointer(path)}"
        if not schema_errors(document):
            fail(f"{name}: the schema accepts it")
        mutated = WORK / "mutated.json"
        mutated.write_text(json.dumps(document, indent=2))
        result = catlas("validate", mutated)
        if result.returncode != 2:
            fail(f"{name}: catlas validate exits {result.returncode}, "
                 "expected 2")
            continue
        # The reader names the place, the object around it or a part of
        # it.
        reported = [m.group(1) or "" for m in map(LOCATED.match,
                                                  result.stderr.splitlines())
                    if m]
        place = pointer(path)
        if not any(place == r or place.startswith(r + "/")
                   or r.startswith(place + "/")
                   or (r == "" and len(path) == 1) for r in reported):
            fail(f"{name}: the reader reports elsewhere: {result.stderr}")
        count += 1

missing = declared_members(SCHEMA, []) - covered
for member in sorted(missing):
    fail(f"no scenario of tests/schema/data gives '{member}': the schema's "
         "member is not tested")

# The forms of the environment and the exchange key: one, not two or none.
base = json.loads((SOURCE / "tests/schema/data/every-key.json").read_text())
special = {
    "two environment forms": ("environment", {
        **base["environment"], "grid": {"rows": 1, "cols": 1}}),
    "states without edges": ("environment",
                             {"states": base["environment"]["states"]}),
    "no environment form": ("environment", {}),
    "an empty exchange": ("exchange", {}),
    "an exchange naming nothing": ("exchange", {"states": [], "labels": []}),
}
for what, (key, value) in special.items():
    document = copy.deepcopy(base)
    document[key] = value
    if not schema_errors(document):
        fail(f"every-key: {what}: the schema accepts it")
    mutated = WORK / "mutated.json"
    mutated.write_text(json.dumps(document, indent=2))
    if catlas("validate", mutated).returncode != 2:
        fail(f"every-key: {what}: catlas validate accepts it")
    count += 1

for line in failures:
    print("check_schema:", line)
print(f"check_schema: {accepted} scenarios accepted by both, {count} "
      f"mutations checked, {len(failures)} problems")
sys.exit(1 if failures else 0)
