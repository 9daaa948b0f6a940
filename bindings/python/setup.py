"""Build hook of the pip install (the metadata is in pyproject.toml).

Records where the installed libasphaltdem is, as `meson install` does: it writes
asphaltdem/_install_config.py with LIBDIR taken from the environment variable
ASPHALTDEM_LIBDIR, or else from `pkg-config --variable=libdir asphaltdem` (PKG_CONFIG_PATH
names a prefix of one's own). With neither, it writes none and the package looks for the
library on the system's search path at import (asphaltdem/_lib.py lists the order).
"""
import os
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py


def _libdir():
    libdir = os.environ.get("ASPHALTDEM_LIBDIR", "")
    if libdir:
        return libdir
    try:
        out = subprocess.run(["pkg-config", "--variable=libdir", "asphaltdem"],
                             capture_output=True, text=True, check=False)
    except OSError:
        return ""
    return out.stdout.strip() if out.returncode == 0 else ""


class BuildPyWithLibdir(build_py):
    def run(self):
        super().run()
        libdir = _libdir()
        if libdir:
            path = os.path.join(self.build_lib, "asphaltdem", "_install_config.py")
            with open(path, "w") as f:
                f.write("# Written by bindings/python/setup.py at build time: where "
                        "libasphaltdem was installed.\nLIBDIR = %r\n" % libdir)
            print("asphaltdem: the library is looked for in %s" % libdir)


setup(cmdclass={"build_py": BuildPyWithLibdir})
