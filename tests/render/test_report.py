"""``omnidex report DIR --out report.html``: one self-contained page (metrics, distributions, success plots,
gallery); opened in headless Chromium (when installed; .ci/run installs it) it renders with no console errors and
every picture decodes."""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")
pytest.importorskip("matplotlib")

from omnidex_core.cli.main import app  # noqa: E402

runner = CliRunner()


@pytest.fixture(scope="module")
def report(grasp_dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "report.html"
    r = runner.invoke(app, ["report", str(grasp_dataset), "--out", str(out), "--gallery", "2", "--views", "2"])
    assert r.exit_code == 0, r.output
    return out


def test_page_is_self_contained_with_every_section(report):
    text = report.read_text()
    for heading in ("Job", "Metrics", "Distributions", "Success", "Gallery"):
        assert f"<h2>{heading}</h2>" in text
    assert len(re.findall(r"<img [^>]*src='data:image/png;base64,", text)) == 2  # the gallery, inline
    # three distributions and success by type, object and part, as inline SVG
    assert text.count("<svg") == 6
    for title in ("Grasp types (Feix)", "Functional affordances", "Success by object / intended part"):
        assert title in text
    assert "HandleGrasp" in text and "u0/0" in text and "mujoco fc: held" in text
    # nothing fetched: no external scripts, styles, pictures or fonts
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)|url\(\s*["']?https?:|<link\b""", text)


def test_out_must_be_html(grasp_dataset, tmp_path):
    r = runner.invoke(app, ["report", str(grasp_dataset), "--out", str(tmp_path / "r.pdf")])
    assert r.exit_code == 2 and "--out" in r.stderr and not (tmp_path / "r.pdf").exists()


def test_not_a_dataset_is_an_error(tmp_path):
    r = runner.invoke(app, ["report", str(tmp_path), "--out", str(tmp_path / "r.html")])
    assert r.exit_code == 2 and r.stderr.startswith("error:") and not (tmp_path / "r.html").exists()


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium not installed (.ci/run installs it)")
def test_renders_in_headless_chromium_without_console_errors(report):
    with tempfile.TemporaryDirectory() as profile:
        proc = subprocess.run(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run", f"--user-data-dir={profile}",
             "--enable-logging=stderr", "--v=0", "--dump-dom", report.as_uri()],
            capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    console = [ln for ln in proc.stderr.splitlines() if ":CONSOLE" in ln]
    assert not console, console
    assert 'data-pictures-decoded="2"' in proc.stdout  # the page's load handler ran and both pictures decoded
    assert proc.stdout.count("<svg") == 6


def test_a_dataset_without_validation_says_so(grasp_dataset, tmp_path):
    import shutil

    ds = tmp_path / "ds"
    shutil.copytree(grasp_dataset, ds)
    shutil.rmtree(ds / "validation.mujoco.fc")
    out = tmp_path / "r.html"
    r = runner.invoke(app, ["report", str(ds), "--out", str(out), "--gallery", "0"])
    assert r.exit_code == 0, r.output
    text = out.read_text()
    assert "omnidex validate DIR" in text and "Success by" not in text
    assert text.count("<svg") == 3 and "<img" not in text  # the distributions only; no gallery asked for
