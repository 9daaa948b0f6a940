"""The install lists of the Python package: `meson install` installs every module of
bindings/python/asphaltdem (bindings/python/meson.build, py_modules) and the recorded library
directory (_install_config.py), into one folder; pyproject.toml carries the library's version.

Reads the build's meson-info (ADEM_BUILD_ROOT, set by tests/python/meson.build); run by hand
without it, the test skips.
"""
import json
import os
import re

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.join(os.path.dirname(os.path.dirname(HERE)), "bindings", "python")


def _info(name):
    root = os.environ.get("ADEM_BUILD_ROOT")
    if not root:
        pytest.skip("ADEM_BUILD_ROOT not set (meson test sets it)")
    with open(os.path.join(root, "meson-info", name)) as f:
        return json.load(f)


def test_every_module_is_installed():
    installed = _info("intro-installed.json")
    src = os.path.join(PKG, "asphaltdem")
    modules = sorted(f for f in os.listdir(src) if f.endswith(".py"))
    assert "__init__.py" in modules and len(modules) > 5, modules
    dests = {}
    for source, dest in installed.items():
        if os.path.dirname(os.path.abspath(source)) == src and source.endswith(".py"):
            dests[os.path.basename(source)] = dest
    missing = [m for m in modules if m not in dests]
    assert not missing, ("bindings/python/meson.build (py_modules) does not install %s"
                         % ", ".join(missing))
    folders = {os.path.dirname(d) for d in dests.values()}
    assert len(folders) == 1, folders
    folder = folders.pop()
    assert os.path.basename(folder) == "asphaltdem"
    assert all(os.path.basename(d) == m for m, d in dests.items())
    config = [d for s, d in installed.items() if os.path.basename(s) == "_install_config.py"]
    assert config == [os.path.join(folder, "_install_config.py")], config


def test_pyproject_version_is_the_library_version():
    project = _info("intro-projectinfo.json")
    with open(os.path.join(PKG, "pyproject.toml")) as f:
        m = re.search(r'^version\s*=\s*"([^"]+)"', f.read(), re.M)
    assert m, "pyproject.toml has no version"
    assert m.group(1) == project["version"]
