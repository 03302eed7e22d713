#!/usr/bin/env python3
"""Fails if a string literal in the generic layers names something of one robot.

The generic layers (src/) know no robot: every joint, body, geom, site and actuator name
of a robot, its joint groups, body aliases and rule names live in robots/NAME/. This
collects those names from a robot's description and model, with the name fragments they
are built from ("r_" + "shoulder_pitch"), and looks for them in every string literal of
every .h/.cc file under the source folder.

    no_robot_names.py ROBOT_FOLDER SOURCE_FOLDER...  (exit 1 and one line per finding)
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
    names.add(re.search(r"^name:\s*(\S+)", description, re.M).group(1))  # the robot's own
    fragments = set()
    # Fragments of the model's names only: a group's "right_arm" leaves "arm", a word.
    model_names = {e.get("name") for e in root.iter() if e.tag in NAMED and e.get("name")}
    for name in model_names:
        match = re.match(r"^(r|l|right|left)_(.+)$", name)
        if match and len(match.group(2)) >= 4:  # "r_shoulder_pitch": prefix and rest too
            fragments.add(match.group(1) + "_")
            fragments.add(match.group(2))
            fragments.add("_" + match.group(2))
    return {n.lower() for n in names}, {f.lower() for f in fragments}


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


CODE = (".h", ".cc", ".hpp", ".cpp", ".py", ".sh")


def findings(names, fragments, sources):
    for source in sources:
        for path in sorted(pathlib.Path(source).rglob("*")):
            if path.suffix not in CODE:
                continue
            for number, line in enumerate(path.read_text().splitlines(), 1):
                if path.suffix in (".py", ".sh"):  # comments start with #, strings also '...'
                    code = line.split("#", 1)[0] if not line.lstrip().startswith("#!") else ""
                    literals = LITERAL.findall(code) + re.findall(r"'([^'\n]*)'", code)
                else:
                    literals = LITERAL.findall(code_of(line))
                for literal in literals:
                    lower = literal.lower()
                    if lower in fragments and (lower.endswith("_") or lower.startswith("_")):
                        yield f"{path}:{number}: name fragment \"{literal}\""
                    # Tokens match case-insensitively: "R_SHOULDER_PITCH" is the same name.
                    for token in TOKEN.findall(lower):
                        if token in names or token in fragments:
                            yield f"{path}:{number}: \"{token}\" in \"{literal}\""


# Words of the generic interface that a robot's model also uses as a fragment: "hand" is
# what `plan --target-hand` and a spec's `hierarchy.hand` reach with, whatever body the
# spec names (the iCub's "r_hand", the humanoid's "right_hand"); those bodies' full names
# are still caught.
INTERFACE_WORDS = {"hand"}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    names, fragments = robot_names(sys.argv[1])
    found = list(findings(names - INTERFACE_WORDS, fragments - {""} - INTERFACE_WORDS,
                          sys.argv[2:]))
    for line in found:
        print(line)
    if found:
        print(f"{len(found)} robot names in the generic layers (they belong in {sys.argv[1]})")
        return 1
    print(f"no robot names in {' '.join(sys.argv[2:])} ({len(names)} names, "
          f"{len(fragments)} fragments)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
