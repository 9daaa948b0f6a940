"""Shared set-up of the Python tests.

Run through meson (`meson test --suite python`), which sets ASPHALTDEM_LIBRARY to the built
shared library and PYTHONPATH to bindings/python. Run by hand:
    ASPHALTDEM_LIBRARY=<build>/lib/libasphaltdem.so PYTHONPATH=bindings/python \
        /usr/bin/python3 -m pytest -q tests/python
"""
import os

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_ROOT = os.path.dirname(os.path.dirname(HERE))
INCLUDE_DIR = os.path.join(SOURCE_ROOT, "include")


def pytest_sessionfinish(session, exitstatus):
    # pytest exits with 5 when it collects no test (e.g. a broken path or a -k that matches
    # nothing); meson would then report an unclear failure. Make it an explicit one: this
    # directory always holds tests, so collecting none is an error of the set-up.
    if exitstatus == pytest.ExitCode.NO_TESTS_COLLECTED:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
        print("\nasphaltdem: no Python tests were collected from %s; this is an error" % HERE)
