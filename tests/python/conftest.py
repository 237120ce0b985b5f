"""Every Python test runs in its own scratch directory, with the module's threads restored."""

import os

import pytest

import felt

SOURCE_DIR = os.environ.get("FELT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(autouse=True)
def scratch_dir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    yield tmp_path
    felt.set_threads(0)  # a test that changed the thread count restores the default


def source_path(*parts):
    return os.path.join(SOURCE_DIR, *parts)
