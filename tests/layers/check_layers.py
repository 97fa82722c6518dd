#!/usr/bin/env python3
"""Fails on an #include that points up the layers.

Every `#include "..."` in the project's own headers and sources (the folders of LAYERS below;
tests/ is not read) is resolved the way the compiler finds it, and the folder of the file it
names is given its layer. A file may include from its own layer and from any layer below, never
from one above. Each offence is printed as

    runtime/script/csv_log.hpp:18: includes daemon/daemon.hpp (layer dds/daemon) from layer loop/controller

and the script exits 1. An include that names no file of the tree and no generated header is
an offence too (a typo, or a header the table does not know), so nothing slips past unread.

Resolution, as the build's include paths give it: a bare "x.hpp" first beside the including
file; then "helix/<lib>/x.hpp" under <lib>/include (helix/input_error.hpp is kinematics'),
"controller/x.hpp" and the like under runtime/, "common/x.hpp" under tools/. The headers
fastddsgen generates from idl/ ("helix/msg/...", "sensor_msgs/msg/..." and the other ROS 2
packages) are not in the source tree: they are the dds layer.

Usage: check_layers.py [--repo DIR]
"""
import argparse
import os
import re
import sys

# Bottom to top: (layer name, folders). The first folder prefix that matches a path decides.
LAYERS = [
    ("kinematics", ["kinematics"]),
    ("planners", ["planners"]),
    # Files and models: reading, writing, the YAML reader. model/ builds ArmModels from YAML
    # and URDF, with io's reader; the two do not include each other upwards either way.
    ("io/model", ["io", "model"]),
    # Calibration and DDS Security set-up: offline work on files, below every runtime folder.
    ("calibration/security", ["calibration", "security"]),
    # What the runtime's parts exchange and how they are configured: plain data types, helixd's
    # configuration (it names the types of its settings) and the clocks the loop runs on.
    ("types", ["runtime/types", "runtime/config", "runtime/clock"]),
    # The loop and what it runs: the fixed-rate loop, the arm backends, the controller, and
    # the --sim-time script runner with its CSV log (it drives the controller through the loop).
    ("loop/controller", ["runtime/loop", "runtime/backend", "runtime/controller", "runtime/script"]),
    # The daemon and its DDS bridge: they assemble everything below into helixd.
    ("dds/daemon", ["runtime/dds", "runtime/daemon"]),
    # Executables: helix, helixd, helixctl, helix-sim-driver, the benchmarks, and tools/common
    # (the exit-status table, which only the tools include).
    ("tools", ["tools"]),
]

# Generated from idl/ at build time (runtime/dds/CMakeLists.txt): the dds layer.
GENERATED_PREFIXES = [
    "helix/msg/", "builtin_interfaces/", "std_msgs/", "sensor_msgs/", "trajectory_msgs/",
    "geometry_msgs/", "control_msgs/",
]
GENERATED_LAYER = "dds/daemon"

# Include roots after the including file's own folder, in the build's order.
INCLUDE_ROOTS = [
    "kinematics/include", "planners/include", "io/include", "model/include",
    "calibration/include", "security/include", "runtime", "tools", "tools/helix",
]

SOURCE_SUFFIXES = (".hpp", ".cpp", ".h", ".cc", ".cxx")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def layer_index(path):
    """Index in LAYERS of a repository-relative path, or None."""
    for index, (_, folders) in enumerate(LAYERS):
        for folder in folders:
            if path == folder or path.startswith(folder + "/"):
                return index
    return None


def resolve(repo, including, name):
    """Repository-relative path of the file `#include "name"` in `including` finds, or None."""
    candidates = [os.path.join(os.path.dirname(including), name)]
    candidates += [os.path.join(root, name) for root in INCLUDE_ROOTS]
    for candidate in candidates:
        candidate = os.path.normpath(candidate)
        if os.path.isfile(os.path.join(repo, candidate)):
            return candidate
    return None


def project_files(repo):
    """Every source and header under the folders of LAYERS, sorted."""
    files = []
    for _, folders in LAYERS:
        for folder in folders:
            top = os.path.join(repo, folder)
            for dirpath, dirnames, filenames in os.walk(top):
                dirnames.sort()
                for filename in filenames:
                    if filename.endswith(SOURCE_SUFFIXES):
                        files.append(os.path.relpath(os.path.join(dirpath, filename), repo))
    return sorted(set(files))


def offences(repo):
    """The upward (or unresolvable) includes, one message each."""
    found = []
    for path in project_files(repo):
        own = layer_index(path)
        with open(os.path.join(repo, path), encoding="utf-8") as source:
            for number, line in enumerate(source, start=1):
                match = INCLUDE_RE.match(line)
                if not match:
                    continue
                name = match.group(1)
                target = resolve(repo, path, name)
                if target is not None:
                    theirs = layer_index(target)
                    if theirs is None:
                        found.append(f"{path}:{number}: includes {name} ({target}, in no layer) "
                                     f"from layer {LAYERS[own][0]}")
                        continue
                elif any(name.startswith(prefix) for prefix in GENERATED_PREFIXES):
                    theirs = [n for n, _ in LAYERS].index(GENERATED_LAYER)
                else:
                    found.append(f"{path}:{number}: includes {name}, which names no project file, "
                                 f"from layer {LAYERS[own][0]}")
                    continue
                if theirs > own:
                    found.append(f"{path}:{number}: includes {name} (layer {LAYERS[theirs][0]}) "
                                 f"from layer {LAYERS[own][0]}")
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repo", default=os.path.join(os.path.dirname(__file__), "..", ".."))
    args = parser.parse_args()
    repo = os.path.abspath(args.repo)
    files = project_files(repo)
    if not files:
        print(f"check_layers: no sources found under {repo}", file=sys.stderr)
        return 1
    found = offences(repo)
    for message in found:
        print(message)
    if found:
        print(f"check_layers: {len(found)} include(s) against the layers", file=sys.stderr)
        return 1
    print(f"check_layers: {len(files)} files, every include looks down or sideways")
    return 0


if __name__ == "__main__":
    sys.exit(main())
