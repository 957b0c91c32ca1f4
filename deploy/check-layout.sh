#!/usr/bin/env bash
# Checks the whole tree against the layout's dependency rule and exits non-zero naming each
# file:line that breaks it. Usage: check-layout.sh [ROOT]
#
# What it reads, so that no edge can walk around it:
# - every #include of every C/C++ source, quoted ("common/sim/world.h") and angle
#   (<common/sim/world.h>); an angle include that names no folder of the tree (<vector>,
#   <zmq.hpp>) is a system header and not the rule's business;
# - every top-level folder of the tree that holds sources or CMake files, found by walking it
#   (hidden folders and CMake build trees, those with a CMakeCache.txt, are skipped): a folder
#   that the rule does not name is itself a violation;
# - every CMake link line: dronerl_folder_library(NAME DEPS...), target_link_libraries(T ...)
#   and dronerl_test_binary(FOLDER DEPS...) in every CMakeLists.txt, each project target mapped
#   to its library (dronerl_<lib> -> <lib>; proto, learner, worker, bench, tools; the programs
#   dronerl-learner, dronerl-worker, dronerl; dronerl_python* -> python; dronerl_<x>_tests ->
#   tests/<x>). Third-party targets (yaml-cpp, cppzmq, Foo::Bar) are not the rule's business.
#
# The rule, bottom up (each may use itself and those listed; see common/CMakeLists.txt):
#   base    -> (nothing)
#   config  -> base
#   sim, nn, plan -> base config                  (never each other)
#   rl      -> base config sim nn proto
#   agents  -> base config sim nn plan rl proto
#   wire    -> base config sim nn plan rl agents proto
#   net     -> base config proto                  (wire and net side by side)
#   app     -> every common library and proto
#   learner, worker -> app and everything below it, never each other
#   relay   -> base config net proto app          (the weights relay; learner, worker never use it)
#   bench   -> all of the above;  tools -> all of the above and bench
#   python  -> all of the above and bench, never tools (the Python module)
#   proto   -> (nothing but its generated headers)
#   tests/<library>/ -> what <library> may use, <library> itself and its own folder;
#   tests/system/, tests/fuzz/ -> everything tools may use, tools, and their own folder.
# Also: no source file sits directly in common/ or tests/.
set -uo pipefail
root=${1:-"$(cd "$(dirname "$0")/.." && pwd)"}
[ -d "$root" ] || { echo "check-layout: $root is not a folder" >&2; exit 2; }
exec python3 - "$root" <<'PY'
import os
import re
import sys

root = sys.argv[1]

# --- The rule --------------------------------------------------------------------------------
COMMON = ["base", "config", "sim", "nn", "plan", "rl", "agents", "wire", "net", "app"]
MAY = {
    "base": [],
    "config": ["base"],
    "sim": ["base", "config"],
    "nn": ["base", "config"],
    "plan": ["base", "config"],
    "rl": ["base", "config", "sim", "nn", "proto"],
    "agents": ["base", "config", "sim", "nn", "plan", "rl", "proto"],
    "wire": ["base", "config", "sim", "nn", "plan", "rl", "agents", "proto"],
    "net": ["base", "config", "proto"],
    "proto": [],
}
MAY["app"] = [lib for lib in COMMON if lib != "app"] + ["proto"]
MAY["learner"] = MAY["app"] + ["app"]
MAY["worker"] = MAY["app"] + ["app"]
MAY["relay"] = ["base", "config", "net", "proto", "app"]
MAY["bench"] = MAY["learner"] + ["learner", "worker"]
MAY["tools"] = MAY["bench"] + ["bench"]
MAY["python"] = MAY["bench"] + ["bench"]
TOP_LEVEL = ["common", "learner", "worker", "relay", "bench", "tools", "python", "proto", "tests"]
# Folders of tests/ that hold whole-system tests rather than one library's.
SYSTEM_TESTS = ["system", "fuzz"]
# Top-level folders that hold neither sources nor CMake files, by design.
NO_SOURCES = ["configs", "deploy", "docs"]

SOURCE_EXT = (".h", ".hh", ".hpp", ".hxx", ".c", ".cc", ".cpp", ".cxx")


def may_use(lib):
    """The libraries `lib` (a library or tests/<folder>) may use, itself included."""
    if lib.startswith("tests/"):
        folder = lib[len("tests/"):]
        if folder in SYSTEM_TESTS:
            return set(MAY["tools"]) | {"tools", lib}
        return set(MAY[folder]) | {folder, lib}
    return set(MAY[lib]) | {lib}


def known(lib):
    if lib.startswith("tests/"):
        folder = lib[len("tests/"):]
        return folder in MAY or folder in SYSTEM_TESTS
    return lib in MAY


def describe(lib):
    uses = [u for u in sorted(may_use(lib)) if u != lib]
    return " ".join(uses) if uses else "nothing"


# --- Which library a path, an include and a CMake target belong to ---------------------------
def file_lib(rel):
    """(library, problem) of a file: common/<lib>/..., tests/<folder>/... or <top>/...."""
    parts = rel.split("/")
    if len(parts) == 1:
        return None, "a source file at the top of the tree (each belongs to one library folder)"
    if parts[0] in ("common", "tests"):
        if len(parts) == 2:
            return None, ("a source file directly in %s/ (each belongs to one library folder)"
                          % parts[0])
        lib = parts[1] if parts[0] == "common" else "tests/" + parts[1]
        if parts[0] == "common" and parts[1] not in COMMON:
            return None, 'folder "common/%s" is not in the rule' % parts[1]
        if not known(lib):
            return None, 'folder "%s" is not in the rule' % lib
        return lib, None
    if parts[0] not in TOP_LEVEL:
        return None, 'top-level folder "%s" holds sources but is not in the rule' % parts[0]
    return parts[0], None


def include_lib(inc, top_folders):
    """The library an include names, or None when it names no folder of the tree."""
    if inc.endswith(".pb.h"):
        return "proto"
    parts = inc.split("/")
    if parts[0] == "common" and len(parts) >= 3:
        return parts[1]
    if parts[0] == "tests" and len(parts) >= 3:
        return "tests/" + parts[1]
    if len(parts) >= 2 and parts[0] in top_folders:
        return parts[0]
    return None


PROGRAMS = {"dronerl-learner": "learner", "dronerl-worker": "worker", "dronerl-relay": "relay",
            "dronerl": "tools"}
THIRD_PARTY_WRAPPERS = {"dronerl_bullet"}  # the top-level CMakeLists.txt's Bullet target


def target_lib(name):
    """(library or None, is_project_target) of a CMake target name."""
    m = re.fullmatch(r"dronerl_(\w+)_tests", name)
    if m:
        return "tests/" + m.group(1), True
    if name in PROGRAMS:
        return PROGRAMS[name], True
    if name in ("proto", "learner", "worker", "relay", "bench", "tools"):
        return name, True
    if name.startswith("dronerl_python"):
        return "python", True
    if name in THIRD_PARTY_WRAPPERS:
        return None, False
    m = re.fullmatch(r"dronerl_(\w+)", name)
    if m:
        return (m.group(1), True) if m.group(1) in COMMON else (None, True)
    return None, False


# --- Walking the tree ------------------------------------------------------------------------
violations = []


def report(rel, line, message):
    violations.append("%s:%s: %s" % (rel, line, message) if line else "%s: %s" % (rel, message))


sources, cmake_files = [], []
for dirpath, dirnames, filenames in os.walk(root):
    dirnames[:] = sorted(d for d in dirnames if not d.startswith(".") and
                         not os.path.exists(os.path.join(dirpath, d, "CMakeCache.txt")))
    for f in sorted(filenames):
        rel = os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")
        if f.endswith(SOURCE_EXT):
            sources.append(rel)
        elif f == "CMakeLists.txt" or f.endswith(".cmake"):
            cmake_files.append(rel)

top_folders = sorted({rel.split("/")[0] for rel in sources + cmake_files if "/" in rel})
for folder in top_folders:
    if folder not in TOP_LEVEL:
        report(folder + "/", None, 'top-level folder "%s" holds sources but is not in the rule'
               % folder)
include_folders = set(top_folders) | set(TOP_LEVEL)

# --- Includes --------------------------------------------------------------------------------
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
for rel in sources:
    lib, problem = file_lib(rel)
    if problem:
        if not problem.startswith("top-level folder"):  # reported once per folder above
            report(rel, None, problem)
        continue
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        for number, text in enumerate(f, 1):
            m = INCLUDE.match(text)
            if not m:
                continue
            quoted, inc = m.group(1) == '"', m.group(2)
            target = include_lib(inc, include_folders)
            if target is None:
                if quoted:
                    report(rel, number, 'includes "%s", which names no library' % inc)
                continue  # a system header
            if target.startswith("tests/") and target != lib:
                report(rel, number, 'includes "%s", a helper of another test folder' % inc)
            elif not target.startswith("tests/") and target not in may_use(lib):
                report(rel, number, '%s may not include %s (%s%s%s); %s may use: %s' %
                       (lib, target, m.group(1), inc, '"' if quoted else ">", lib,
                        describe(lib)))


def cmake_folder_lib(rel):
    """The library of a CMake file's folder, or None (the top, common/, tests/ declare none)."""
    parts = rel.split("/")[:-1]
    if not parts or parts[0] not in TOP_LEVEL:
        return None  # the top-level CMakeLists.txt; an unknown folder is reported above
    if parts[0] in ("common", "tests") and len(parts) == 1:
        return None
    if parts[0] == "common":
        return parts[1]
    return "tests/" + parts[1] if parts[0] == "tests" else parts[0]


# --- CMake link lines ------------------------------------------------------------------------
CALL = re.compile(r"\b(dronerl_folder_library|target_link_libraries|dronerl_test_binary)\s*\(")
KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "LINK_PUBLIC", "LINK_PRIVATE",
            "LINK_INTERFACE_LIBRARIES"}
for rel in cmake_files:
    folder_lib = cmake_folder_lib(rel)
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        text = "".join(re.sub(r"#.*", "", line) for line in f)  # CMake comments run to the end
    for m in CALL.finditer(text):
        end = text.find(")", m.end())
        if end < 0:
            continue
        line = text.count("\n", 0, m.start()) + 1
        args = text[m.end():end].split()
        if not args or "${" in args[0]:
            continue  # a function's own body (its target is a variable)
        kind, name, deps = m.group(1), args[0], args[1:]
        if kind == "dronerl_test_binary":
            owner = "tests/" + name
        elif kind == "dronerl_folder_library":
            owner = folder_lib
            declared, _ = target_lib(name)
            if folder_lib and declared != folder_lib:
                report(rel, line, 'declares %s, which is not the library of this folder (%s)'
                       % (name, folder_lib))
        else:
            owner, project = target_lib(name)
            if owner is None:
                owner = folder_lib  # a local target of the folder
        if owner is None:
            continue
        if not known(owner):
            report(rel, line, '%s "%s" is not in the rule' % (kind, owner))
            continue
        for dep in deps:
            if dep in KEYWORDS or "${" in dep or "::" in dep:
                continue
            dep_lib, project = target_lib(dep)
            if dep_lib is None:
                if project:
                    report(rel, line, 'links %s, which names no library' % dep)
                continue
            if dep_lib.startswith("tests/") or dep_lib not in may_use(owner):
                report(rel, line, '%s may not link %s (%s); %s may use: %s' %
                       (owner, dep, dep_lib, owner, describe(owner)))

if violations:
    for v in violations:
        print("check-layout: " + v, file=sys.stderr)
    print("check-layout: %d violation(s) of the dependency rule" % len(violations), file=sys.stderr)
    sys.exit(1)
print("check-layout: every #include and every CMake link line follows the rule (%d sources, "
      "%d CMake files)" % (len(sources), len(cmake_files)))
PY
