"""meson test `example-cli` (suite python): the command lines of the example and benchmark
programs. For each program: --help prints the usage on stdout and exits 0 at once (within
10 s: before, adem-settle --help started a 6-minute run); a bad number (given per program)
exits 2 with a message naming the option; an unknown option and an option missing its value
exit 2 with the usage on stderr. adem-settle --n 1e3 --time 0 makes 1000 bodies (before, 1).

    example_cli.py EXE=--OPTION=BADVALUE ...
"""
import os
import subprocess
import sys


def run(args):
    return subprocess.run(args, capture_output=True, text=True, timeout=10,
                          env=dict(os.environ, OMP_WAIT_POLICY="PASSIVE"))


def main():
    bad = []
    for spec in sys.argv[1:]:
        exe, opt, value = spec.split("=", 2)
        name = os.path.basename(exe)
        p = run([exe, "--help"])
        if p.returncode != 0 or "usage" not in p.stdout.lower():
            bad.append("%s --help: exit %d, stdout %r" % (name, p.returncode, p.stdout[:200]))
        p = run([exe, opt, value])
        if p.returncode != 2 or opt not in p.stderr:
            bad.append("%s %s %s: exit %d, stderr %r" % (name, opt, value, p.returncode,
                                                         p.stderr[:300]))
        for args in (["--no-such-option"], [opt]):
            p = run([exe] + args)
            if p.returncode != 2 or "usage" not in p.stderr.lower():
                bad.append("%s %s: exit %d, stderr %r" % (name, " ".join(args), p.returncode,
                                                          p.stderr[:300]))
        print("%s: checked --help, %s %s, an unknown option, %s without its value"
              % (name, opt, value, opt))
        if name == "adem-settle":
            p = run([exe, "--n", "1e3", "--time", "0", "--threads", "1"])
            if p.returncode != 0 or "settle: 1000 bodies" not in p.stdout:
                bad.append("adem-settle --n 1e3: exit %d, %r" % (p.returncode, p.stdout[:300]))
    for b in bad:
        print("FAIL: " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
