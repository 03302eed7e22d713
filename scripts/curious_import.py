"""The built Python package `curious`, and the built program, for the scripts beside this
file; write_outputs, the statistics scripts' one way to write their tables.

PYTHONPATH's `curious` if it has one (ctest sets it to the build's), else the source
tree's build/python (`make build`); the program is $CURIOUS_BIN, else build/curious. Not
built: one line `PROG: ...` on stderr, exit 2.
"""

import os
import sys


def import_curious(prog):
    """The package `curious` (its statistics: curious.stats)."""
    sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir,
                                 "build", "python"))
    try:
        import curious
        import curious.stats  # noqa: F401  (loaded for the caller)
    except ImportError as e:
        print(f"{prog}: the Python package curious is not built ({e}): run `make build`, or "
              "set PYTHONPATH=BUILD_DIR/python", file=sys.stderr)
        sys.exit(2)
    return curious


def curious_program(prog):
    """The path of the `curious` program the scripts run."""
    program = os.environ.get("CURIOUS_BIN") or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), os.pardir, "build", "curious")
    if not os.access(program, os.X_OK):
        print(f"{prog}: {program}: the curious program is not built (make build, or set "
              "CURIOUS_BIN)", file=sys.stderr)
        sys.exit(2)
    return program


def fail(prog, what):
    """The scripts' one error form: one line `PROG: what` on stderr, exit 2."""
    print(f"{prog}: {what}", file=sys.stderr)
    sys.exit(2)


def one_line_parser(prog, hint=" (see --help)", **kwargs):
    """An argparse parser whose errors (an unknown option, a missing argument) come out as
    fail's one line, the message followed by `hint`, instead of argparse's usage block."""
    import argparse

    class Parser(argparse.ArgumentParser):
        def error(self, message):
            fail(prog, message.replace("\n", " ") + hint)

    return Parser(prog=prog, **kwargs)


def run_curious(prog, args):
    """Runs `curious ARGS...` and returns its stdout; a failure becomes fail's one line,
    the program's own last line of stderr."""
    import subprocess

    done = subprocess.run([curious_program(prog), *map(str, args)], capture_output=True,
                          text=True)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        fail(prog, lines[-1] if lines else f"curious {args[0]} exited {done.returncode}")
    return done.stdout


def write_outputs(text, markdown=None, json_path=None, result=None):
    """A statistics script's outputs: its markdown on stdout, and into MARKDOWN and its
    numbers as JSON into JSON_PATH when they are given."""
    import json
    print(text, end="")
    if markdown:
        with open(markdown, "w", encoding="utf-8") as f:
            f.write(text)
    if json_path:
        with open(json_path, "w", encoding="utf-8") as f:
            json.dump(result, f, indent=1)
            f.write("\n")
