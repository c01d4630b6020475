#!/usr/bin/env python3
"""A screenshot of the viewer (catlas render -o view.html, catlas run
--report) at one iteration and time step, taken by headless Chromium with
the browser tests' tooling (tests/python/browser.py); the README's
docs/img/viewer.png (scripts/render-docs.sh).

    /usr/bin/python3 scripts/viewer-screenshot.py VIEWER.html OUT.png \\
        [--iteration I] [--layer executed|planned] [--time K] [--size WxH]
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] /
                       "tests" / "python"))
import browser as chromium  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("viewer")
    parser.add_argument("output")
    parser.add_argument("--iteration", type=int)
    parser.add_argument("--layer", choices=["executed", "planned"])
    parser.add_argument("--time", type=int, default=0)
    parser.add_argument("--size", default="1400x860")
    args = parser.parse_args()
    if not chromium.available():
        sys.exit(f"viewer-screenshot: no Chromium at {chromium.CHROMIUM} "
                 "(bash scripts/setup.sh)")
    width, height = (int(x) for x in args.size.split("x"))
    b = chromium.Browser(width, height)
    try:
        b.open(args.viewer)
        if args.iteration is not None:
            b.select("iteration", args.iteration)
        if args.layer:
            b.select("layer", args.layer)
        b.set_time(args.time)
        b.driver.save_screenshot(args.output)
        errors = b.errors()
        if errors:
            sys.exit(f"viewer-screenshot: the page reported errors: {errors}")
    finally:
        b.close()
    print(f"viewer-screenshot: {args.output}")


if __name__ == "__main__":
    main()
