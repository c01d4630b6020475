"""catlas run's progress lines: the iterations numbered as in the result
file, the saved plans and the report (from 0); the repair part shows the
figures the decision used; no empty error field without resources."""
import json
import re

ITER = re.compile(r"^iter (\d+)  alpha ")
REPAIR = re.compile(r"  (repair t=\d+ [^ ]+(?: [^ ]+)*?)(?=  |$)")


def progress_lines(stdout):
    return [line for line in stdout.splitlines() if ITER.match(line)]


def test_one_numbering_in_the_progress_files_and_report(cli, tmp_path):
    out, plans, report = (tmp_path / "result.json", tmp_path / "plans",
                          tmp_path / "report")
    printed = cli("run", "examples/tiny-carry.json", "--max-iterations", "3",
                  "-o", out, "--save-plans", plans, "--report", report)
    assert printed.returncode == 0, printed.stderr
    lines = printed.stdout.splitlines()
    assert lines[0] == ("iterations: at most 3, numbered 0 to 2 (as in the "
                        "result file, the saved plans and the report)")
    numbers = [int(ITER.match(line).group(1))
               for line in progress_lines(printed.stdout)]
    iterations = json.loads(out.read_text())["iterations"]
    assert numbers == [it["iteration"] for it in iterations]
    assert numbers[0] == 0
    for n in numbers:
        assert (plans / f"iteration-{n}-stocks.json").is_file()
        assert (report / f"plan-{n}.svg").is_file()
    rows = re.findall(r"<tr><td>(\d+)</td>",
                      (report / "index.html").read_text())
    assert [int(n) for n in rows] == numbers


def test_the_repair_part_shows_what_the_decision_compared(cli, tmp_path):
    # Seed 2 of the case study repairs in its fourth iteration.
    out = tmp_path / "result.json"
    printed = cli("run", "examples/planetary.json", "--seed", "2",
                  "--max-iterations", "4", "--threads", "1", "-o", out)
    assert printed.returncode == 0, printed.stderr
    iterations = json.loads(out.read_text())["iterations"]
    lines = progress_lines(printed.stdout)
    assert len(lines) == len(iterations)
    made = 0
    for line, it in zip(lines, iterations):
        expected = []
        for r in it["repairs"]:
            if r["status"] in ("optimal", "feasible"):
                expected.append(
                    f"repair t={r['time']} expected "
                    f"{r['expected_before']:.3f}->{r['expected_after']:.3f}"
                    + ("" if r["accepted"] else " declined"))
            else:
                expected.append(f"repair t={r['time']} no plan "
                                f"({r['status']})")
        assert REPAIR.findall(line) == expected, line
        made += len(expected)
    assert made > 0, "no repair made: the test shows nothing"


def test_no_error_field_without_resources(cli):
    printed = cli("run", "examples/tiny-line.json", "--max-iterations", "1")
    assert printed.returncode == 0, printed.stderr
    lines = progress_lines(printed.stdout)
    assert len(lines) == 1
    assert "error" not in lines[0]
    assert re.fullmatch(r"iter 0  alpha 1\.000  planned [0-9.]+  executed "
                        r"[0-9.]+  explored [0-9.]+  solve [0-9.]+s",
                        lines[0]), lines[0]
    # With resources the field is there, one figure per resource.
    printed = cli("run", "examples/tiny-carry.json", "--max-iterations", "1")
    assert re.search(r"  error( \w+ [0-9.]+)+  solve ",
                     progress_lines(printed.stdout)[0])
