#!/usr/bin/env python3
"""canyon's layering rules (docs/architecture.md), checked on the tree as it is.

Two sources of truth are read: the #include lines of every source file under the product folders
(idl, solver, server, clients) and the CMake link graph written at configure time
(<build>/canyon_link_graph.txt, one target a line). Each file and each target belongs to the
deepest layer folder that holds it; a layer may include headers of, and link targets of, only the
layers listed for it below. Exit status 1 and one line per broken rule when any is broken.
"""
import argparse
import pathlib
import re
import sys

# Each folder belongs to one layer; a layer may use (include, link) itself and the layers listed
# for it. "dds" stands for Cyclone DDS (its headers and its CMake targets).
FOLDER_LAYER = {
    "idl": "contract",                   # canyon.idl and the C++ layer over Cyclone DDS
    "idl/conversions": "conversions",    # wire samples <-> solver types
    "solver": "gnss",                    # time, measurements, geodesy, refusals
    "solver/gnss": "gnss",               # the GNSS models
    "solver/ins": "ins",                 # SO(3), strapdown mechanisation, preintegration, alignment
    "solver/core": "vocabulary",         # factor, robust loss, state layout, smoother, options
    "solver/factors": "factors",
    "solver/sparse": "sparse",
    "solver/incremental": "incremental",
    "solver/estimation": "estimators",
    "solver/log": "log",
    "solver/evaluation": "evaluation",
    "solver/storage": "storage",         # SQLite, owned
    "server": "server",
    "clients/common": "client library",
    "clients/adapters": "client library",
}
# The client programs: each may use the client libraries, never another program's folder.
CLIENT_PROGRAMS = ["ctl", "eval", "offline", "record", "replay", "sim", "ubx2log", "rinex2log", "xcdr1-bridge"]
for program in CLIENT_PROGRAMS:
    FOLDER_LAYER["clients/" + program] = "client " + program

SOLVER = ["gnss", "ins", "vocabulary", "factors", "sparse", "incremental", "estimators", "log", "evaluation",
          "storage"]
ALLOWED = {
    "contract": ["dds"],
    "conversions": ["contract", "dds", "gnss", "log"],
    "gnss": [],
    "ins": ["gnss"],
    "vocabulary": ["ins", "gnss"],
    "factors": ["vocabulary", "ins", "gnss"],
    "sparse": ["vocabulary", "ins", "gnss"],
    "incremental": ["factors", "vocabulary", "ins", "gnss"],
    "estimators": ["incremental", "sparse", "factors", "vocabulary", "ins", "gnss"],
    "log": ["gnss"],
    "storage": [],
    "evaluation": ["log", "estimators", "incremental", "sparse", "factors", "vocabulary", "ins", "gnss"],
    "server": ["conversions", "contract", "dds"] + SOLVER,
    "client library": ["client library", "conversions", "contract", "dds"] + SOLVER,
}
for program in CLIENT_PROGRAMS:
    ALLOWED["client " + program] = ALLOWED["client library"]

# The solver's libraries are all defined in solver/CMakeLists.txt: each is the layer it builds
# (canyon_solver spans the vocabulary up to the estimators; its highest layer counts).
TARGET_LAYER = {
    "canyon_gnss": "gnss",
    "canyon_solver": "estimators",
    "canyon_log": "log",
    "canyon_evaluation": "evaluation",
    "canyon_storage": "storage",
}

PRODUCT_ROOTS = ("idl", "solver", "server", "clients")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
DDS_TARGETS = re.compile(r"^(CycloneDDS::|ddsc$)")


def layer_of(path, is_folder=False):
    """The layer of the deepest known folder holding a repository path (None outside the product
    folders; a new folder under clients/ is a layer of its own, allowed nothing until listed)."""
    parts = path.split("/")
    if parts[0] not in PRODUCT_ROOTS:
        return None
    best = None
    for n in range(1, len(parts) + (1 if is_folder else 0)):
        folder = "/".join(parts[:n])
        if folder in FOLDER_LAYER:
            best = FOLDER_LAYER[folder]
        elif n == 2 and parts[0] == "clients":
            best = "unknown folder " + folder  # a new client folder: add it to FOLDER_LAYER
    return best


def may_use(user, used):
    return used is None or used == user or used in ALLOWED.get(user, [])


def include_violations(root):
    found = []
    for source in sorted(root.rglob("*")):
        rel = source.relative_to(root).as_posix()
        if source.suffix not in (".h", ".hpp", ".cpp", ".c") or layer_of(rel) is None:
            continue
        user = layer_of(rel)
        for number, line in enumerate(source.read_text(errors="replace").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            header = match.group(2)
            used = "dds" if header.startswith(("dds/", "ddsc/")) else layer_of(header)
            if not may_use(user, used):
                found.append(f"{rel}:{number}: {user} includes {header} ({used}), "
                             f"but {user} may use only {sorted(ALLOWED.get(user, [])) or 'itself'}")
    return found


def read_link_graph(path):
    """name -> (source folder, [linked names]). canyon's aliases follow one rule: canyon::x is the
    target canyon_x (imported libraries such as canyon::cholmod are not in the graph)."""
    targets = {}
    for line in path.read_text().splitlines():
        fields = line.split("\t")
        if fields[0] == "target":
            links = [l for l in fields[3].split(";") if l] if len(fields) > 3 else []
            targets[fields[1]] = (fields[2], links)
    def clean(name):
        name = re.sub(r"^\$<LINK_ONLY:(.*)>$", r"\1", name)
        alias = "canyon_" + name[len("canyon::"):] if name.startswith("canyon::") else name
        return alias if alias in targets else name
    return {t: (folder, [clean(l) for l in links]) for t, (folder, links) in targets.items()}


def link_violations(graph):
    def layer_of_target(name):
        if DDS_TARGETS.match(name):
            return "dds"
        if name not in graph:
            return None  # an outside library (Eigen, fmt, ...)
        return TARGET_LAYER.get(name) or layer_of(graph[name][0], is_folder=True)

    found = []
    for target, (folder, _) in sorted(graph.items()):
        user = TARGET_LAYER.get(target) or layer_of(folder, is_folder=True)
        if user is None:
            continue  # tests and tools
        seen, stack = set(), [target]
        while stack:  # the whole link closure: what the target pulls in, however indirectly
            for linked in graph.get(stack.pop(), ("", []))[1]:
                if linked in seen:
                    continue
                seen.add(linked)
                stack.append(linked)
                used = layer_of_target(linked)
                if not may_use(user, used):
                    found.append(f"target {target} ({user}) links {linked} ({used}), "
                                 f"but {user} may use only {sorted(ALLOWED.get(user, [])) or 'itself'}")
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True, type=pathlib.Path, help="the repository root")
    parser.add_argument("--link-graph", required=True, type=pathlib.Path,
                        help="canyon_link_graph.txt from the build folder")
    args = parser.parse_args()
    if not args.link_graph.is_file():
        print(f"layering: no link graph at {args.link_graph} (configure the build first)")
        return 2
    graph = read_link_graph(args.link_graph)
    if "canyon_solver" not in graph:
        print(f"layering: {args.link_graph} names no canyon_solver target: not canyon's link graph?")
        return 2
    found = include_violations(args.source) + link_violations(graph)
    for line in found:
        print(line)
    print(f"layering: {len(graph)} targets and the includes under {', '.join(PRODUCT_ROOTS)} "
          f"checked, {len(found)} rule(s) broken")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
