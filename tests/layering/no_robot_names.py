#!/usr/bin/env python3
"""Fails if a string literal in the generic layers names something of one robot.

The generic layers (src/) know no robot: every joint, body, geom, site and actuator name
of a robot, its joint groups, body aliases and rule names live in robots/NAME/. This
collects those names from a robot's description and model, with the name fragments they
are built from ("r_" + "shoulder_pitch"), and looks for them in every string literal of
every .h/.cc file under the source folder.

    no_robot_names.py ROBOT_FOLDER SOURCE_FOLDER    (exit 1 and one line per finding)
"""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

LITERAL = re.compile(r'"((?:[^"\\\n]|\\.)*)"')
TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
NAMED = ("joint", "body", "geom", "site", "motor", "position", "velocity", "general")


def yaml_names(text):
    """Names a robot.yaml defines: its joint groups, body aliases and rules. A line-based
    reading of the few keys we need, so the test needs nothing beyond Python itself."""
    names, section = set(), None
    for line in text.splitlines():
        bare = line.split("#", 1)[0].rstrip()
        if not bare:
            continue
        if not bare.startswith(" "):
            section = bare.split(":", 1)[0]
            continue
        if section in ("joint_groups", "bodies"):
            match = re.match(r"\s+([A-Za-z_][A-Za-z0-9_]*):", bare)
            if match and len(line) - len(line.lstrip()) == 2:
                names.add(match.group(1))
        for rule in re.findall(r"name:\s*([A-Za-z_][A-Za-z0-9_]*)", bare):
            names.add(rule)
    return names


def robot_names(folder):
    folder = pathlib.Path(folder)
    description = (folder / "robot.yaml").read_text()
    mjcf = re.search(r"^mjcf:\s*(\S+)", description, re.M).group(1)
    names = set(yaml_names(description))
    root = ET.parse(folder / mjcf).getroot()
    for element in root.iter():
        if element.tag in NAMED and element.get("name"):
            names.add(element.get("name"))
    fragments = set()
    for name in names:
        match = re.match(r"^([a-z])_(.+)$", name)
        if match:  # "r_shoulder_pitch": the side prefix and the rest are fragments too
            fragments.add(match.group(1) + "_")
            fragments.add(match.group(2))
    return names, fragments


def code_of(line):
    """The line without its // comment (a // inside a string literal stays)."""
    in_string, escaped = False, False
    for i, c in enumerate(line):
        if in_string:
            escaped, in_string = (not escaped and c == "\\"), in_string and (escaped or c != '"')
        elif c == '"':
            in_string = True
        elif line.startswith("//", i):
            return line[:i]
    return line


def findings(names, fragments, source):
    for path in sorted(pathlib.Path(source).rglob("*")):
        if path.suffix not in (".h", ".cc"):
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            for literal in LITERAL.findall(code_of(line)):
                if literal in fragments and literal.endswith("_"):
                    yield f"{path}:{number}: name fragment \"{literal}\""
                for token in TOKEN.findall(literal):
                    if token in names or token in fragments:
                        yield f"{path}:{number}: \"{token}\" in \"{literal}\""


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    names, fragments = robot_names(sys.argv[1])
    found = list(findings(names, fragments - {""}, sys.argv[2]))
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} robot names in the generic layers (they belong in {sys.argv[1]})")
        return 1
    print(f"no robot names in {sys.argv[2]} ({len(names)} names, {len(fragments)} fragments)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
