"""Shared fixtures of the Python bindings' tests: the repository's files, the CLI, a fresh folder per test.

ctest sets HOLOPLAN_SOURCE_DIR, HOLOPLAN_SHARED_DIR, HOLOPLAN_CLI and PYTHONPATH (the build tree's package).
"""
import os
import shutil
import subprocess
import tempfile

import pytest

import holoplan

SOURCE = os.environ.get("HOLOPLAN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SHARED = os.environ.get("HOLOPLAN_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
CLI = os.environ.get("HOLOPLAN_CLI", "")
VEHICLE = os.path.join(SOURCE, "vehicles", "factory-agv.yaml")
FACTORY = os.path.join(SOURCE, "data", "factory", "factory.yaml")
STATIONS = os.path.join(SOURCE, "data", "factory", "stations.yaml")


@pytest.fixture(scope="session")
def vehicle():
    return holoplan.load_vehicle(VEHICLE)


@pytest.fixture(scope="session")
def factory():
    return holoplan.load_map(FACTORY)


@pytest.fixture(scope="session")
def stations():
    return holoplan.load_stations(STATIONS)


@pytest.fixture
def fresh_dir():
    """A new folder of this test's own (mkdtemp: no two tests or ctest -j runs share one), removed after."""
    path = tempfile.mkdtemp(prefix="holoplan-pytest-")
    yield path
    shutil.rmtree(path, ignore_errors=True)


def run_cli(*args):
    """Runs the holoplan CLI: (exit code, its error line: stderr's last line without the "holoplan: " prefix)."""
    if not CLI:
        pytest.fail("HOLOPLAN_CLI is not set (ctest sets it to the built holoplan binary)")
    done = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120)
    lines = done.stderr.strip().splitlines()
    message = lines[-1] if lines else ""
    if message.startswith("holoplan: "):
        message = message[len("holoplan: "):]
    return done.returncode, message


def write(folder, name, text):
    path = os.path.join(folder, name)
    with open(path, "w") as f:
        f.write(text)
    return path
