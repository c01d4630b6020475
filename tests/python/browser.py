"""Headless Chromium driven by Selenium, for the viewer's browser tests
(test_viewer.py) and its screenshots (scripts/viewer-screenshot.py).

Debian's chromium, chromium-driver and python3-selenium (scripts/setup.sh
installs them). Chromium runs headless with a fresh, temporary profile, and
with the flags it needs as root and without a network of its own."""
import os
import pathlib
import shutil
import tempfile

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


def available():
    """Whether Chromium is installed (the only reason to skip)."""
    return os.path.exists(CHROMIUM)


class Browser:
    """One headless Chromium: .driver is the Selenium WebDriver."""

    def __init__(self, width=1400, height=1000):
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        self.profile = tempfile.mkdtemp(prefix="catlas-chromium-")
        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for flag in FLAGS + [f"--user-data-dir={self.profile}",
                             f"--window-size={width},{height}"]:
            options.add_argument(flag)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        # The sanitizer build preloads its runtime into the interpreter:
        # Chromium must not inherit it.
        env = {k: v for k, v in os.environ.items()
               if k not in ("LD_PRELOAD", "PYTHONMALLOC")
               and not k.endswith("SAN_OPTIONS")}
        self.driver = webdriver.Chrome(
            service=Service(CHROMEDRIVER, env=env), options=options)
        self.driver.set_page_load_timeout(60)

    def close(self):
        try:
            self.driver.quit()
        finally:
            shutil.rmtree(self.profile, ignore_errors=True)

    def open(self, path, timeout=30):
        """Loads a file and waits for the viewer to be ready."""
        from selenium.webdriver.support.ui import WebDriverWait
        self.driver.get(pathlib.Path(path).resolve().as_uri())
        WebDriverWait(self.driver, timeout).until(
            lambda d: d.execute_script(
                "return document.documentElement.getAttribute('data-ready')")
            == "true")

    def load(self, path):
        """Loads a file (an SVG picture, say) without waiting for a viewer."""
        self.driver.get(pathlib.Path(path).resolve().as_uri())

    def errors(self):
        """The console's errors since the last call."""
        return [e for e in self.driver.get_log("browser")
                if e.get("level") == "SEVERE"]

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def set_time(self, k):
        """Moves the slider to step k as a user would: value, then `input`."""
        self.js("const s = document.getElementById('time');"
                "s.value = arguments[0];"
                "s.dispatchEvent(new Event('input', {bubbles: true}));", k)

    def select(self, element_id, value):
        """Chooses an option of a <select> and fires `change`."""
        self.js("const s = document.getElementById(arguments[0]);"
                "s.value = arguments[1];"
                "s.dispatchEvent(new Event('change', {bubbles: true}));",
                element_id, str(value))

    def state(self):
        """What the page shows: {'time', 'robots': {id: {'state', 'edge',
        'load'}}, 'ghosts': (the same for the other plan), 'stocks':
        {state: {resource: amount}}}."""
        return self.js("""
          const robots = (attr) => {
            const out = {};
            document.querySelectorAll('[' + attr + ']').forEach((e) => {
              out[e.getAttribute(attr)] = {
                state: e.getAttribute('data-state'),
                edge: e.getAttribute('data-edge'),
                load: JSON.parse(e.getAttribute('data-load'))};
            });
            return out;
          };
          const stocks = {};
          document.querySelectorAll('[data-state-stock]').forEach((e) => {
            stocks[e.getAttribute('data-state-stock')] =
                JSON.parse(e.getAttribute('data-stocks'));
          });
          return {time: +document.getElementById('time').value,
                  robots: robots('data-robot'),
                  ghosts: robots('data-ghost-robot'), stocks: stocks};""")
