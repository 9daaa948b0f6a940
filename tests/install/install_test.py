"""meson test --suite install: libasphaltdem as a user gets it (not in the default test run:
each mode builds the library again, a minute or two on two cores).

    install_test.py install SOURCE_ROOT [CC...]
        configures the source tree with --prefix in a temporary folder (tests and benchmarks
        off), installs, deletes the build folder, and from the prefix alone, without
        LD_LIBRARY_PATH, ASPHALTDEM_LIBRARY or PYTHONPATH pointing into the source tree:
        - builds README.md's C program with README's pkg-config command, runs it (the ball
          rests on the floor: z = its radius, 1 mm, to the 1e-6 m the program prints), and
          links it statically (pkg-config --static, libasphaltdem.a): no .so of ours needed;
        - checks that the .pc file names no absolute .so paths and that no installed file
          holds the source or build folder's path;
        - runs README.md's Python snippet with /usr/bin/python3 and the installed package
          (it must load the installed library);
        - runs every installed example's --help and a tiny adem-creep-calibration (6 x 9 mm,
          lambda 40000), which must find the installed creep data and plot script, and
          fail clearly with ASPHALTDEM_DATA_DIR naming an empty folder;
        - pip-installs bindings/python (a copy) into a venv made with
          --system-site-packages, offline (--no-build-isolation --no-index), and runs the
          snippet again from the venv.
    install_test.py subproject SOURCE_ROOT
        builds tests/install/subproject, a project of one's own, with the source tree as its
        subproject (tests=false, examples=false) and runs its program.

MESON and NINJA in the environment name the tools (tests/install/meson.build sets them).
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

PY = "/usr/bin/python3"


def clean_env(**extra):
    env = dict(os.environ)
    for k in ("LD_LIBRARY_PATH", "ASPHALTDEM_LIBRARY", "ASPHALTDEM_DATA_DIR", "PYTHONPATH",
              "PKG_CONFIG_PATH", "ASPHALTDEM_LIBDIR", "VIRTUAL_ENV"):
        env.pop(k, None)
    env["OMP_WAIT_POLICY"] = "PASSIVE"
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env.update(extra)
    return env


def run(cmd, env=None, cwd=None, timeout=900, check=True, shell=False):
    print("$ " + (cmd if shell else " ".join(cmd)), flush=True)
    p = subprocess.run(cmd, env=env or clean_env(), cwd=cwd, timeout=timeout, shell=shell,
                       capture_output=True, text=True)
    out = p.stdout + p.stderr
    print(out[-4000:], flush=True)
    if check and p.returncode != 0:
        raise SystemExit("FAILED (exit %d): %s" % (p.returncode, cmd))
    return p


class Failures:
    def __init__(self):
        self.msgs = []

    def check(self, ok, msg):
        print(("ok: " if ok else "FAIL: ") + msg, flush=True)
        if not ok:
            self.msgs.append(msg)


def readme_blocks(src):
    with open(os.path.join(src, "README.md")) as f:
        readme = f.read()
    c = re.search(r"## A minimal C program\s+```c\n(.*?)```", readme, re.S)
    py = re.search(r"## Python\s+```python\n(.*?)```", readme, re.S)
    # README's build command for an installed library: the line of a ```sh block that
    # compiles prog.c with pkg-config and an rpath
    cmd = re.search(r"^\s*(cc prog\.c [^\n]*pkg-config[^\n]*rpath[^\n]*)$", readme, re.M)
    if not (c and py and cmd):
        raise SystemExit("README.md: the C program, the Python snippet or the cc prog.c "
                         "command with pkg-config and an rpath was not found")
    return c.group(1), py.group(1), cmd.group(1)


def check_snippet(f, out):
    """README's snippet prints the kinetic energy and the floor's force after 0.3 s: the 200
    balls (radius 1 mm, 2650 kg/m^3) are at rest on it by then, so the floor carries their
    weight, 0.0218 N (2 %: what the settling pack still moves; a pack that fell through or
    still bounces is far off)."""
    m = re.search(r"^(\S+) \[\s*(\S+)\s+(\S+)\s+(\S+)\s*\]", out, re.M)
    weight = 200 * 2650.0 * 4.0 / 3.0 * 3.141592653589793 * 1e-9 * 9.81
    fz = abs(float(m.group(4))) if m else float("nan")
    f.check(m is not None and abs(fz - weight) < 0.02 * weight,
            "README's Python snippet: floor load %.5f N, weight %.5f N" % (fz, weight))


def tools():
    return os.environ.get("MESON", "meson"), os.environ.get("NINJA", "ninja")


def mode_install(src, cc):
    meson, ninja = tools()
    f = Failures()
    c_prog, py_snippet, cc_cmd = readme_blocks(src)
    tmp = tempfile.mkdtemp(prefix="adem-install-")
    try:
        prefix, build = os.path.join(tmp, "prefix"), os.path.join(tmp, "build")
        run([meson, "setup", build, src, "--prefix", prefix, "-Dtests=false",
             "-Dwerror=true"])
        run([ninja, "-C", build, "-j2"])
        run([meson, "install", "-C", build, "--quiet"])
        shutil.rmtree(build)  # nothing may need the build folder from here on

        libs = glob.glob(os.path.join(prefix, "lib*", "**", "libasphaltdem.so.0"),
                         recursive=True) + glob.glob(os.path.join(prefix, "lib*",
                                                                   "libasphaltdem.so.0"))
        f.check(len(libs) == 1, "one libasphaltdem.so.0 installed: %s" % libs)
        libdir = os.path.dirname(libs[0])
        pc_path = os.path.join(libdir, "pkgconfig")
        env = clean_env(PKG_CONFIG_PATH=pc_path)

        # the .pc file: static linking with -l flags only
        static = run(["pkg-config", "--static", "--libs", "asphaltdem"], env=env).stdout.split()
        abs_so = [t for t in static if re.search(r"\.so(\.\d+)*$", t) or t.startswith("/")]
        f.check(not abs_so, "pkg-config --static --libs has no absolute paths: %s" % abs_so)
        f.check("-lsundials_cvodes" in static, "Libs.private names -lsundials_cvodes")

        # no installed file refers to the source tree or the build folder
        bad = []
        for root, _, names in os.walk(prefix):
            for n in names:
                p = os.path.join(root, n)
                if os.path.islink(p):
                    continue
                with open(p, "rb") as fh:
                    data = fh.read()
                for needle in (os.path.abspath(src), build):
                    if needle.encode() in data:
                        bad.append("%s holds %s" % (os.path.relpath(p, prefix), needle))
        f.check(not bad, "no installed file holds the source or build path: %s" % bad)

        # README's C program with README's command, run without LD_LIBRARY_PATH
        with open(os.path.join(tmp, "prog.c"), "w") as fh:
            fh.write(c_prog)
        if cc and cc[0] != "cc":
            cc_cmd = " ".join(cc) + cc_cmd[2:]
        run(cc_cmd, env=env, cwd=tmp, shell=True)
        out = run([os.path.join(tmp, "a.out")], cwd=tmp).stdout
        m = re.search(r"ball rests at z = ([0-9.eE+-]+) m", out)
        # at rest the overlap is m g / kn = 1.1e-9 m: the printed %.6f must read 0.001000
        f.check(m is not None and abs(float(m.group(1)) - 1e-3) <= 1e-6,
                "README's C program: the ball rests at z = 1 mm (%s)" % (m and m.group(1)))
        # statically: libasphaltdem.a and Libs.private/Requires.private
        flags = [t if t != "-lasphaltdem" else "-l:libasphaltdem.a" for t in
                 run(["pkg-config", "--static", "--cflags", "--libs", "asphaltdem"],
                     env=env).stdout.split()]
        run(list(cc) + ["prog.c", "-o", "prog-static"] + flags, env=env, cwd=tmp)
        needed = run(["readelf", "-d", os.path.join(tmp, "prog-static")]).stdout
        f.check("libasphaltdem" not in needed, "the static link needs no libasphaltdem.so")
        out = run([os.path.join(tmp, "prog-static")], cwd=tmp).stdout
        f.check("ball rests at z = 0.001000 m" in out, "the static program runs the same")

        # README's Python snippet with the installed package and /usr/bin/python3
        inits = glob.glob(os.path.join(prefix, "**", "asphaltdem", "__init__.py"),
                          recursive=True)
        f.check(len(inits) == 1, "one installed Python package: %s" % inits)
        site = os.path.dirname(os.path.dirname(inits[0]))
        snippet = os.path.join(tmp, "snippet.py")
        with open(snippet, "w") as fh:
            fh.write(py_snippet + "\nprint('library', ad.library_path)\n"
                     "print('package', ad.__file__)\n")
        out = run([PY, snippet], env=clean_env(PYTHONPATH=site), cwd=tmp).stdout
        f.check(("library " + libdir) in out and ("package " + site) in out,
                "the installed package loads the installed library")
        check_snippet(f, out)

        # the installed examples: --help at once, a tiny creep calibration from the prefix
        exes = sorted(glob.glob(os.path.join(prefix, "bin", "adem-*")))
        f.check(len(exes) == 4, "4 installed examples: %s" % exes)
        for e in exes:
            ldd = run(["ldd", e]).stdout
            m = re.search(r"libasphaltdem\.so\.0 => (\S+)", ldd)
            f.check(m is not None and os.path.dirname(os.path.realpath(m.group(1))) ==
                    os.path.realpath(libdir),
                    "%s loads %s" % (os.path.basename(e), m and m.group(1)))
            p = run([e, "--help"], cwd=tmp, timeout=20, check=False)
            f.check(p.returncode == 0 and "Usage" in p.stdout,
                    "%s --help exits 0 with the usage" % os.path.basename(e))
        creep = os.path.join(prefix, "bin", "adem-creep-calibration")
        args = [creep, "--diameter", "0.006", "--height", "0.009", "--lambda", "40000",
                "--out", os.path.join(tmp, "cc")]
        p = run(args, cwd=tmp, timeout=300, check=False)
        data = os.path.join(prefix, "share", "asphaltdem", "mastic_creep_60C.csv")
        f.check(p.returncode == 0 and ("creep data: %s," % os.path.realpath(data)) in p.stdout,
                "the installed adem-creep-calibration reads the installed creep data")
        have_mpl = subprocess.run([PY, "-c", "import matplotlib"]).returncode == 0
        if have_mpl:
            f.check(os.path.exists(os.path.join(tmp, "cc.png")),
                    "it plots with the installed plot_creep.py")
        empty = os.path.join(tmp, "empty")
        os.mkdir(empty)
        p = run(args, env=clean_env(ASPHALTDEM_DATA_DIR=empty), cwd=tmp, check=False)
        f.check(p.returncode == 1 and "ASPHALTDEM_DATA_DIR=" + empty in p.stderr,
                "ASPHALTDEM_DATA_DIR overrides the lookup (an empty folder: a clear error)")

        # pip, offline, into a venv that sees Debian's numpy and setuptools
        venv = os.path.join(tmp, "venv")
        run([PY, "-m", "venv", "--system-site-packages", venv])
        pysrc = os.path.join(tmp, "pysrc")
        shutil.copytree(os.path.join(src, "bindings", "python"), pysrc,
                        ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
        vpy = os.path.join(venv, "bin", "python")
        run([vpy, "-m", "pip", "install", "--no-build-isolation", "--no-index", pysrc],
            env=env, cwd=tmp)
        out = run([vpy, snippet], cwd=tmp).stdout
        f.check(("library " + libdir) in out and ("package " + venv) in out,
                "the pip-installed package loads the installed library")
        check_snippet(f, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if f.msgs:
        print("\n%d failed:\n  %s" % (len(f.msgs), "\n  ".join(f.msgs)))
        return 1
    print("\ninstall: all checks passed")
    return 0


def mode_subproject(src):
    meson, ninja = tools()
    tmp = tempfile.mkdtemp(prefix="adem-subproject-")
    try:
        proj = os.path.join(tmp, "proj")
        shutil.copytree(os.path.join(src, "tests", "install", "subproject"), proj)
        os.mkdir(os.path.join(proj, "subprojects"))
        os.symlink(os.path.abspath(src), os.path.join(proj, "subprojects", "asphaltdem"))
        build = os.path.join(proj, "build")
        # forcefallback: the subproject even where an installed asphaltdem.pc exists
        run([meson, "setup", build, proj, "--wrap-mode=forcefallback"])
        run([ninja, "-C", build, "-j2"])
        out = run([os.path.join(build, "free-fall")]).stdout
        sub = os.path.join(build, "subprojects", "asphaltdem")
        built = [p for p in ("examples/adem-settle", "tests/adem-tests")
                 if os.path.exists(os.path.join(sub, p))]
        ok = "expected" in out and not built
        print("subproject: free fall %s; built in the subproject: %s"
              % ("ok" if "expected" in out else "FAILED", built or "no examples or tests"))
        return 0 if ok else 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    mode, src = sys.argv[1], sys.argv[2]
    if mode == "install":
        return mode_install(src, sys.argv[3:] or ["cc"])
    if mode == "subproject":
        return mode_subproject(src)
    raise SystemExit("usage: install_test.py install|subproject SOURCE_ROOT [CC...]")


if __name__ == "__main__":
    sys.exit(main())
