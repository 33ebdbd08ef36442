"""``railfw-gallery``: the page in a real headless browser, the stated values against the docs, failures.

The browser is Debian's ``chromium`` (``.ci/run`` installs it), driven through its DevTools protocol
over ``--remote-debugging-pipe`` (file descriptors 3 and 4, no network); the test skips, saying so,
only where no chromium is installed. The gallery runs ``--quick`` on three presets (one a multirun
of three) into a temporary runs directory: about 30 s on the 2-core machine.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import select
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import pytest

import railfw
from railfw.app import gallery, tables4
from railfw.app.gallery_page import (
    difference,
    feature_frequency,
    metric_value,
    stated_values,
    tables4_comparison,
    write_page,
)

REPO = Path(railfw.__file__).resolve().parent.parent
SUBSET = ("ch5_uniform", "fig6_8", "fig4_11")
#: the quick grid's largest |α_w/α| (160 frequencies, 31 Hz steps) against the stated 1.380 at 933 Hz
RATIO_TOLERANCE = 0.03
#: the quick grid's largest |P/F| against the stated 0.599 at 868 Hz
FORCE_TOLERANCE = 0.05


def _browser() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            direct = Path("/usr/lib/chromium/chromium")  # Debian's launcher script wraps this binary
            return str(direct) if name == "chromium" and direct.exists() else found
    return None


class DevTools:
    """Chromium headless, spoken to by the DevTools protocol over its debugging pipe."""

    def __init__(self, binary: str, profile: Path) -> None:
        to_child, self._write = os.pipe()
        self._read, from_child = os.pipe()

        def pipes_at_3_and_4() -> None:  # in the child: the protocol's fixed descriptors
            a, b = os.dup(to_child), os.dup(from_child)
            os.dup2(a, 3)
            os.dup2(b, 4)
            os.set_inheritable(3, True)
            os.set_inheritable(4, True)

        self.process = subprocess.Popen(
            [binary, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe", "--no-first-run",
             f"--user-data-dir={profile}", "about:blank"],
            close_fds=False, preexec_fn=pipes_at_3_and_4,  # noqa: PLW1509 - the test starts no threads before stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(to_child)
        os.close(from_child)
        self._buffer, self._id, self.events = b"", 0, []

    def call(self, method: str, params: dict | None = None, session: str | None = None, timeout: float = 20.0):
        self._id += 1
        message = {"id": self._id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._write, json.dumps(message).encode() + b"\0")
        while True:
            reply = self.receive(timeout)
            if reply.get("id") == self._id:
                assert "error" not in reply, reply
                return reply["result"]

    def receive(self, timeout: float) -> dict:
        end = time.monotonic() + timeout
        while b"\0" not in self._buffer:
            ready, _, _ = select.select([self._read], [], [], max(0.0, end - time.monotonic()))
            if not ready:
                raise TimeoutError("chromium did not answer")
            chunk = os.read(self._read, 1 << 16)
            if not chunk:
                raise EOFError("chromium closed its debugging pipe")
            self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        message = json.loads(raw)
        if "method" in message:
            self.events.append(message)
        return message

    def wait_for(self, method: str, timeout: float = 30.0) -> dict:
        end = time.monotonic() + timeout
        while True:
            seen = next((e for e in self.events if e["method"] == method), None)
            if seen is not None:
                return seen
            self.receive(max(0.1, end - time.monotonic()))

    def close(self) -> None:
        for fd in (self._write, self._read):
            with contextlib.suppress(OSError):
                os.close(fd)
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


@pytest.fixture(scope="module")
def gallery_run(tmp_path_factory):
    runs = tmp_path_factory.mktemp("runs")
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs),
           "PYTHONPATH": os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))}
    env.pop("MLFLOW_TRACKING_URI", None)
    done = subprocess.run([sys.executable, "-m", "railfw.app.gallery", "--quick", "--only", ",".join(SUBSET)],
                          capture_output=True, text=True, env=env, timeout=180, cwd=runs, check=False)
    return done, runs


def test_gallery_runs_and_reports_progress(gallery_run):
    done, runs = gallery_run
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    assert sum("started" in line for line in lines) == 3
    assert any(re.search(r"\[\d/3\] fig4_11 ok in [\d.]+ s", line) for line in lines), lines
    assert (runs / "gallery" / "index.html").exists()
    assert len(list((runs / "gallery" / "fig4_11" / "sweep").glob("[0-9]/result.nc"))) == 3


def test_page_in_headless_browser(gallery_run, tmp_path):
    binary = _browser()
    if binary is None:
        pytest.skip("no chromium installed (.ci/run installs Debian's chromium: apt-get install chromium)")
    done, runs = gallery_run
    assert done.returncode == 0, done.stdout + done.stderr
    page = (runs / "gallery" / "index.html").resolve()
    browser = DevTools(binary, tmp_path / "profile")
    try:
        target = browser.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            browser.call(f"{domain}.enable", session=session)
        browser.call("Page.navigate", {"url": page.as_uri()}, session=session)
        browser.wait_for("Page.loadEventFired")
        script = """JSON.stringify({
          images: Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, i.naturalWidth]),
          sections: Array.from(document.querySelectorAll('section.preset')).map(s => [s.id, s.className]),
          links: Array.from(document.querySelectorAll('a.mlflow')).map(a => a.getAttribute('href')),
          rows: Array.from(document.querySelectorAll('#fig6_8 tr'))
                  .map(r => Array.from(r.cells).map(c => c.textContent)),
          cases: document.querySelectorAll('#fig4_11 .thumbs img').length })"""
        result = browser.call("Runtime.evaluate", {"expression": script, "returnByValue": True}, session=session)
        seen = json.loads(result["result"]["value"])
        time.sleep(0.3)  # late console messages
        while True:
            try:
                browser.receive(0.2)
            except TimeoutError:
                break
    finally:
        browser.close()
    errors = [e for e in browser.events
              if (e["method"] == "Runtime.consoleAPICalled" and e["params"]["type"] == "error")
              or e["method"] == "Runtime.exceptionThrown"
              or (e["method"] == "Log.entryAdded" and e["params"]["entry"]["level"] == "error")]
    assert errors == [], errors
    assert [s[0] for s in seen["sections"]] == sorted(SUBSET) and all("ok" in s[1] for s in seen["sections"])
    # one figure per preset, each multirun's cases beside it (fig4_11: 3 foundations; fig6_8: 2 wheel positions)
    assert len(seen["images"]) == 3 + 3 + 2, seen["images"]
    assert all(complete and width > 0 for _, complete, width in seen["images"]), seen["images"]
    assert len(seen["links"]) == 1 + 3 + 2 and all(re.fullmatch(r"http://127\.0\.0\.1:5000/#/experiments/\d+/runs/[0-9a-f]{32}",
                                                        h) for h in seen["links"]), seen["links"]
    assert seen["cases"] == 3
    rows = {r[0]: r for r in seen["rows"] if r and r[0] != "quantity"}
    ratio = rows["max |α_w/α|, wheel at 1.8 m"]
    assert ratio[2:4] == ["1.38", "1.38"]  # thesis, railfw (stated)
    # each stated row shows the metric of its own case of the sweep, one number
    assert float(ratio[5]) == pytest.approx(1.380, abs=RATIO_TOLERANCE)
    far = rows["max |α_w/α|, wheel at 3.6 m"]
    assert far[2:4] == ["1.25", "1.234"] and float(far[5]) == pytest.approx(1.234, abs=RATIO_TOLERANCE)
    force = rows["max |P/F|, wheel at 1.8 m"]
    assert float(force[5]) == pytest.approx(0.599, abs=FORCE_TOLERANCE)  # 3.6 m: 0.442, outside it
    frequencies = [float(r[5]) for r in seen["rows"] if r and r[0] == "its frequency"]
    assert frequencies == [pytest.approx(933, abs=40), pytest.approx(868, abs=40)]  # 31 Hz steps


def test_failed_preset_is_shown_failed(tmp_path, monkeypatch):
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")])))
    bad = gallery.Preset("no_such_preset", "not a preset", "receptance", 50, None)
    lines = []

    class Out:
        def write(self, text):
            lines.append(text)

        def flush(self):
            pass

    outcomes = gallery.run_gallery([bad], tmp_path, quick=True, jobs=1, out=Out())
    assert [o.ok for o in outcomes] == [False] and "exit status 2" in outcomes[0].error
    assert any("no_such_preset FAILED" in line for line in lines)
    text = write_page(outcomes, tmp_path / "gallery", quick=True, mlflow_ui="http://127.0.0.1:5000").read_text()
    assert 'class="preset failed"' in text and "1 failed: no_such_preset" in text
    assert gallery.exit_status(outcomes) == 1
    assert gallery.main(["--only", "fig2_12,nope"]) == 2


def test_quick_overrides_coarsen_grids():
    fig2_4, fig5_8 = gallery.discover(["fig2_4", "fig5_8"])
    assert gallery.quick_overrides(fig5_8) == [f"frequency.num={gallery.QUICK_NUM}",
                                               f"study.samples={gallery.QUICK_SAMPLES}"]
    assert gallery.quick_overrides(fig2_4) == [f"frequency.num={gallery.QUICK_NUM}"]
    (fig4_11,) = gallery.discover(["fig4_11"])
    assert fig4_11.sweep == {"track.preload.foundation": "varying,uniform_soft,uniform_stiff"}


def test_difference_and_metric_names():
    assert difference(1045.0, 1048.0) == "+3 (+0.3 %)"
    assert difference(None, 3.0) == ""
    assert metric_value({"first_peak_frequency_hz": 132.0}, "first_peak_frequency") == 132.0
    both = {"first_peak_frequency": 131.0, "first_peak_frequency_hz": 132.0}
    assert metric_value(both, "first_peak_frequency") == 131.0
    assert metric_value({"first_peak_frequency_count": 1.0}, "first_peak_frequency") is None


def _tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """The markdown tables of ``text``: (header cells, rows of cells); an unescaped ``|`` inside a row's
    first column (``|α|²``) stays in that cell."""
    found, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        if lines[i].startswith("|") and i + 1 < len(lines) and re.fullmatch(r"\|[-| :]+\|", lines[i + 1].strip()):
            head = [c.strip() for c in re.split(r"(?<!\\)\|", lines[i].strip()[1:-1])]
            rows, i = [], i + 2
            while i < len(lines) and lines[i].startswith("|"):
                raw = re.split(r"(?<!\\)\|", lines[i].strip()[1:-1])
                while len(raw) > len(head):
                    raw = [raw[0] + "|" + raw[1], *raw[2:]]
                rows.append([c.strip().replace("\\|", "|") for c in raw])
                i += 1
            found.append((head, rows))
        else:
            i += 1
    return found


def _numbers(text: str) -> list[float]:
    return [float(n) for n in re.findall(r"[-+]?\d+(?:\.\d+)?", text.replace("−", "-").replace("×", " "))]


def test_stated_values_agree_with_the_docs():
    """Every entry of gallery_values.json is a row of its document, with the same cells, and every number
    it states is one the row's cells print."""
    docs = {}
    entries = [(name, e) for name, values in stated_values().items() for e in values]
    assert len(entries) >= 40 and set(stated_values()) <= set(gallery.preset_names())
    for name, entry in entries:
        if entry["source"] not in docs:
            docs[entry["source"]] = _tables((REPO / entry["source"]).read_text(encoding="utf-8"))
        key = entry["row"]
        rows = [(head, row) for head, rows in docs[entry["source"]] for row in rows if row[:len(key)] == key]
        assert len(rows) == 1, (name, key, len(rows))
        head, row = rows[0]
        cells = dict(zip(head, row, strict=True))
        assert {k: cells.get(k) for k in entry["cells"]} == entry["cells"], (name, key)
        printed = [n for text in entry["cells"].values() for n in _numbers(text)]
        for value in entry["values"]:
            for side in ("thesis", "railfw"):
                if value[side] is not None:
                    assert any(abs(value[side] - n) <= 1e-9 * max(1.0, abs(n)) for n in printed), \
                        (name, value["quantity"], side, value[side], printed)


def test_cases_and_features_of_the_stated_values():
    """A row's ``case`` is a case of its preset's multirun; a ``feature``'s band holds railfw's stated value."""
    entries = [(name, e, v) for name, values in stated_values().items() for e in values for v in e["values"]]
    cased = {name for name, e, v in entries if "case" in e or "case" in v}
    presets = {p.name: p for p in gallery.discover(sorted(cased))}
    assert cased == {"fig6_8"} and gallery.sweep_cases(presets["fig6_8"]) == ["wheel_positions=[1.8]",
                                                                               "wheel_positions=[3.6]"]
    for name, entry, value in entries:
        case = value.get("case", entry.get("case"))
        assert case is None or case in gallery.sweep_cases(presets[name]), (name, case)
        feature = value.get("feature")
        if feature:
            assert feature["extremum"] in ("peak", "trough") and value["unit"] == "Hz", (name, value)
            assert feature["band"][0] <= value["railfw"] <= feature["band"][1], (name, value)
    assert sum(1 for name, e, v in entries if name == "fig2_12" and (v.get("metric") or v.get("feature"))) == 7


def test_feature_frequency_on_a_synthetic_curve():
    import numpy as np
    import xarray as xr

    f = np.arange(50.0, 2001.0, 5.0)

    def mode(f0, eta):
        return 1.0 / (1.0 - (f / f0) ** 2 + 1j * eta)

    curve = np.stack([mode(300.0, 0.05) + mode(1200.0, 0.02), mode(700.0, 0.05)])
    ds = xr.Dataset({"receptance": (("excitation", "frequency"), curve)},
                    coords={"excitation": ["midspan", "sleeper"], "frequency": f})
    peak = {"variable": "receptance", "excitation": "midspan", "extremum": "peak"}
    assert feature_frequency(ds, {**peak, "band": [200, 400]}) == 300.0
    assert feature_frequency(ds, {**peak, "band": [1000, 1400]}) == 1200.0
    assert feature_frequency(ds, {**peak, "band": [100, 1400]}) == 1200.0  # the higher of the two (eta 0.02)
    assert feature_frequency(ds, {**peak, "band": [500, 900]}) is None  # no peak there at mid-span
    assert feature_frequency(ds, {**peak, "excitation": "sleeper", "band": [500, 900]}) == 700.0
    antiresonance = feature_frequency(ds, {**peak, "extremum": "trough", "band": [400, 1100]})
    level = np.abs(curve[0])
    assert antiresonance == pytest.approx(f[np.argmin(np.where((f > 400) & (f < 1100), level, np.inf))])
    assert 300.0 < antiresonance < 1200.0
    assert feature_frequency(ds, {**peak, "variable": "foot_response", "band": [200, 400]}) is None
    assert feature_frequency(ds, {**peak, "excitation": "nowhere", "band": [200, 400]}) is None


@pytest.fixture(scope="module")
def quick_results(tmp_path_factory):
    """tab4_3 as the command line runs it (about 2 s) and fig2_12 on 160 frequencies, untracked."""
    folder = tmp_path_factory.mktemp("results")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))}
    runs = {"tab4_3": [], "fig2_12": ["frequency.num=160"]}
    for name, extra in runs.items():
        done = subprocess.run([sys.executable, "-m", "railfw", f"+experiment=thesis/{name}",
                               f"hydra.run.dir={folder / name}", "tracking.enabled=false", "progress=false",
                               "n_jobs=1", *extra],
                              capture_output=True, text=True, env=env, timeout=120, cwd=folder, check=False)
        assert done.returncode == 0, done.stdout + done.stderr
    return folder


def test_tables4_comparison_of_a_tab4_3_run(quick_results, tmp_path):
    from railfw.results.netcdf import open_result

    result = quick_results / "tab4_3" / "result.nc"
    text = tables4_comparison("tab4_3", result)
    rows = re.findall(r"<tr><td>(\w+)</td><td>(\w+)</td><td>([-+][\d.]+) \(support (\d)\)</td><td>([\d.]+)</td>"
                      r"<td>([-+][\d.]+) \(support (\d)\)</td><td>([\d.]+)</td></tr>", text)
    assert [(r[0], r[1]) for r in rows] == [(v, c) for v in ("pad", "ballast") for c in tables4.CLASSES]
    with open_result(result) as ds:  # the same numbers from the Dataset and the thesis's table directly
        for short, cls, largest, support, median, mid_largest, mid_support, mid_median in rows:
            variable = f"{short}_preload"
            for layout, shown, at, typical in (("sleeper", largest, support, median),
                                               ("midspan", mid_largest, mid_support, mid_median)):
                supports = tables4.LAYOUTS[layout][1]
                part = ds[variable].sel(ballast_class=cls, excitation=layout)
                ours = [float(part.sel(support=n)) / 1e3 for n in supports]
                thesis = tables4.THESIS_TABLES_4[(75e3, layout)][variable][cls]
                diff = [o - t for o, t in zip(ours, thesis, strict=True)]
                worst = max(range(6), key=lambda i: abs(diff[i]))
                assert float(shown) == pytest.approx(diff[worst], abs=0.006) and int(at) == supports[worst]
                assert float(typical) == pytest.approx(statistics.median(abs(d) for d in diff), abs=0.006)
                assert abs(float(shown)) < 1.0  # docs/theory/preload.md section 6: within 0.72 kN
    assert "(kN)" in text and "railfw-table tab4_3" in text
    wrong = tables4_comparison("tab4_4", result)  # a 75 kN run is no Table 4.4
    assert 'class="failed"' in wrong and "125 kN" in wrong
    (preset,) = gallery.discover(["tab4_5"])  # the page: a stiffness table in per cent, a missing result said
    outcome = gallery.Outcome(preset, ok=False, error="exit status 1")
    page = write_page([outcome], tmp_path / "gallery", quick=True, mlflow_ui="http://127.0.0.1:5000").read_text()
    assert "No result.nc: nothing to compare" in page and "No thesis value stated" not in page


def test_fig2_12_rows_read_from_the_result(quick_results, tmp_path):
    (preset,) = gallery.discover(["fig2_12"])
    job = quick_results / "fig2_12"
    run = {"run_id": "0" * 32, "uri": "sqlite:///x.db", "experiment_id": "1", "folder": job, "name": "quick",
           "status": "FINISHED", "metrics": {"midspan_first_peak_frequency_hz": 90.57}}
    outcome = gallery.Outcome(preset, ok=True, jobs=[job], runs=[run], figure=job / "result.png")
    page = write_page([outcome], tmp_path / "gallery", quick=True, mlflow_ui="http://127.0.0.1:5000").read_text()
    cells = {m[0]: m[1] for m in re.findall(r"<tr><td>([^<]+)</td>(?:<td>[^<]*</td>){4}<td>([^<]*)</td>", page)}
    step = 6450.0 / 159  # the quick grid's spacing (Hz)
    stated = {"pinned-pinned peak, mid-span": 1066, "second resonance": 505, "trough, wavelength = span": 2841,
              "third pinned-pinned": 4564, "foot-flapping peak, mid-span": 5611, "foot trough, mid-span": 5824}
    for quantity, value in stated.items():
        assert float(cells[quantity]) == pytest.approx(value, abs=step), quantity
    assert float(cells["first resonance"]) == 90.57
