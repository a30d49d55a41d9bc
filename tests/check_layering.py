#!/usr/bin/env python3
"""Checks the layering of the source tree: no dependency arrow runs back up.

usage: check_layering.py SOURCE_DIR LINK_GRAPH     check the tree
       check_layering.py --self-test               the checker on made-up trees

Layers: idl/ (the messages, the DDS layer and the mission dictionary) at the
bottom; flight/, simulator/ and ground/ above it, none of them using another.
  - includes: a header included from a layer's file must resolve to that layer
    or to idl/ (idl/ only for idl/'s own files). Headers are looked up as the
    compiler would: the file's folder, its layer's root, then idl/ and
    idl/dictionary/;
  - links: LINK_GRAPH (written by CMake, cmake/McqLayering.cmake) lists each
    target's folder and direct link libraries; the libraries a target reaches
    must lie in its layer or in idl/. The ground must reach the dictionary.
Inside a layer, a bottom component (BOTTOM) uses nothing of the project but
itself: flight/map_core, the keys, hash map and block index that mapping,
explorer and planner share, so none of them can pull it upwards.
"""
import os
import re
import sys
import tempfile

LAYERS = ("idl", "flight", "simulator", "ground")
BOTTOM = ("flight/map_core",)
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCES = (".hpp", ".h", ".cpp", ".cc")


def layer_of(rel):
    top = rel.split("/", 1)[0]
    return top if top in LAYERS else None


def allowed(src_layer, dst_layer):
    return dst_layer == src_layer or dst_layer == "idl"


def bottom_of(rel):
    """The bottom component holding a repository path, or None."""
    return next((b for b in BOTTOM if rel == b or rel.startswith(b + "/")), None)


def bottom_allows(src_rel, dst_rel):
    src = bottom_of(src_rel)
    return src is None or bottom_of(dst_rel) == src


def resolve(root, rel_file, name):
    """The repository path an include resolves to, or None (generated or third-party)."""
    layer = layer_of(rel_file)
    candidates = [os.path.dirname(rel_file), layer, "idl", "idl/dictionary"]
    candidates += [l for l in LAYERS if l not in candidates]
    for base in candidates:
        path = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(os.path.join(root, path)):
            return path
    return None


def include_errors(root):
    errors = []
    for layer in LAYERS:
        for dirpath, _, files in os.walk(os.path.join(root, layer)):
            for f in sorted(files):
                if not f.endswith(SOURCES):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, f), root)
                with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as fh:
                    text = fh.read()
                for name in INCLUDE.findall(text):
                    target = resolve(root, rel, name)
                    if target is None:
                        continue
                    dst = layer_of(target)
                    if dst is not None and not allowed(layer, dst):
                        errors.append(f"{rel}: includes \"{name}\" ({target}): {layer}/ must not use {dst}/")
                    elif dst is not None and not bottom_allows(rel, target):
                        errors.append(f"{rel}: includes \"{name}\" ({target}): {bottom_of(rel)} is a bottom component")
    return errors


def read_graph(path):
    graph = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            parts = line.rstrip("\n").split("\t")
            if len(parts) < 2:
                continue
            deps = []
            for d in parts[2].split(";") if len(parts) > 2 and parts[2] else []:
                m = re.fullmatch(r"\$<LINK_ONLY:(.+)>", d)
                deps.append(m.group(1) if m else d)
            graph[parts[0]] = (parts[1], deps)
    return graph


def link_errors(graph):
    errors = []
    ground_reaches_dictionary = False
    for target, (folder, _) in sorted(graph.items()):
        layer = layer_of(folder)
        if layer is None:
            continue
        seen, todo = set(), [target]
        while todo:
            t = todo.pop()
            for d in graph.get(t, ("", []))[1]:
                if d in graph and d not in seen:
                    seen.add(d)
                    todo.append(d)
        for d in sorted(seen):
            dst = layer_of(graph[d][0])
            if dst is not None and not allowed(layer, dst):
                errors.append(f"target {target} ({folder}) links {d} ({graph[d][0]}): {layer}/ must not use {dst}/")
            elif dst is not None and not bottom_allows(folder, graph[d][0]):
                errors.append(f"target {target} ({folder}) links {d} ({graph[d][0]}): {bottom_of(folder)} is a bottom component")
        if layer == "ground" and "mcq_dictionary" in seen:
            ground_reaches_dictionary = True
    if any(layer_of(f) == "ground" for f, _ in graph.values()) and not ground_reaches_dictionary:
        errors.append("no ground target links mcq_dictionary (the graph is not the one expected)")
    return errors


def self_test():
    failures = []
    with tempfile.TemporaryDirectory() as root:
        def write(rel, text=""):
            os.makedirs(os.path.join(root, os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w") as fh:
                fh.write(text)
        write("idl/dictionary/mission/plan.hpp")
        write("flight/mission/supervisor.hpp", '#include "mission/plan.hpp"\n')
        write("ground/app/convert.hpp", '#include "mission/plan.hpp"\n#include "mcq_mission.h"\n')
        write("flight/app/convert.hpp")
        write("ground/app/client.cpp", '#include "app/convert.hpp"\n')
        if include_errors(root):
            failures.append("a clean tree was refused: " + "; ".join(include_errors(root)))
        write("idl/dds/bad.hpp", '#include "mission/supervisor.hpp"\n')
        write("ground/app/bad.cpp", '#include "mission/supervisor.hpp"\n')
        errors = include_errors(root)
        if len(errors) != 2:
            failures.append(f"two upward includes, {len(errors)} found: {errors}")
        graph = os.path.join(root, "graph.txt")
        write("graph.txt", "mcq_dictionary\tidl/dictionary\t\nmcq_mission\tflight/mission\tmcq_dictionary\n"
                           "mcq_ground_plan\tground/plan\tmcq_dictionary;yaml-cpp\n")
        if link_errors(read_graph(graph)):
            failures.append("a clean graph was refused: " + "; ".join(link_errors(read_graph(graph))))
        write("graph.txt", "mcq_dictionary\tidl/dictionary\t\nmcq_mission\tflight/mission\tmcq_dictionary\n"
                           "mcq_ground_plan\tground/plan\tmcq_dictionary\n"
                           "mcq_ground_app\tground/app\t$<LINK_ONLY:mcq_ground_plan>;mcq_mission\n")
        errors = link_errors(read_graph(graph))
        if len(errors) != 1 or "mcq_ground_app" not in errors[0]:
            failures.append(f"ground linking flight/mission: {errors}")
        # The bottom component: used by the layer above, using nothing of it.
        write("flight/map_core/keys.hpp")
        write("flight/mapping/mapper.hpp", '#include "map_core/keys.hpp"\n')
        write("flight/map_core/block_index.hpp", '#include "map_core/keys.hpp"\n')
        write("graph.txt", "mcq_map_core\tflight/map_core\tmcq::octomap\n"
                           "mcq_mapping\tflight/mapping\tmcq_map_core\n")
        if link_errors(read_graph(graph)):
            failures.append("the map core used from above was refused: " + "; ".join(link_errors(read_graph(graph))))
        write("flight/map_core/bad.hpp", '#include "mapping/mapper.hpp"\n')
        write("graph.txt", "mcq_map_core\tflight/map_core\tmcq_mapping\n"
                           "mcq_mapping\tflight/mapping\t\n")
        errors = [e for e in include_errors(root) if "bottom component" in e]
        if len(errors) != 1 or not errors[0].startswith("flight/map_core/bad.hpp"):
            failures.append(f"the map core including mapping: {errors}")
        errors = link_errors(read_graph(graph))
        if len(errors) != 1 or "mcq_map_core" not in errors[0]:
            failures.append(f"the map core linking mapping: {errors}")
    for f in failures:
        print("self-test: " + f)
    print("self-test: " + ("FAILED" if failures else "passed"))
    return 1 if failures else 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 3:
        print(__doc__)
        return 2
    errors = include_errors(argv[1]) + link_errors(read_graph(argv[2]))
    for e in errors:
        print(e)
    print(f"layering: {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
