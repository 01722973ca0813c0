"""scripts/plot_rooms.py draws app/'s rooms: on this tree no two rooms include each other,
and a tree where two do is drawn with its circle (the picture says so in its title)."""
import os
import shutil
import subprocess
import sys
import tempfile

SRC = sys.argv[1]
SCRIPT = os.path.join(SRC, "scripts", "plot_rooms.py")


def plot(tree, out):
    r = subprocess.run(["/usr/bin/python3", SCRIPT, tree, "--out", out], capture_output=True, text=True, check=True)
    assert os.path.getsize(out) > 10_000, out
    return r.stdout


with tempfile.TemporaryDirectory() as tmp:
    line = plot(SRC, os.path.join(tmp, "rooms.png"))
    assert " 0 circles" in line, line
    rooms = int(line.split(": ")[1].split(" rooms")[0])
    assert rooms >= 10, line
    # Two rooms that include each other: a copy of app/ with one include added upward.
    tree = os.path.join(tmp, "tree")
    for top in ("app", "core", "include"):
        shutil.copytree(os.path.join(SRC, top), os.path.join(tree, top))
    with open(os.path.join(tree, "app", "outputs", "summary.h"), "a", encoding="utf-8") as f:
        f.write('\n#include "app/config/run_config.h"\n')
    line = plot(tree, os.path.join(tmp, "circle.png"))
    assert " 1 circles" in line, line
print("ok")
