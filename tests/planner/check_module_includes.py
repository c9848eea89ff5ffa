#!/usr/bin/env python3
"""Checks the include direction between the planner's sub-modules.

Usage: check_module_includes.py PLANNER_DIR MODULE=DEP,DEP ... [MODULE=]

Every MODULE=DEPS argument is one row of the table declared in planner/CMakeLists.txt
(freeway_planner_module): the sub-modules that MODULE may include. A module's files are
PLANNER_DIR/MODULE/** for the folder modules; "base" is PLANNER_DIR/include/** and
PLANNER_DIR/src/** except registry.cpp, which is the module "registry". A header
"freeway/planner/X/..." belongs to module X when X is a folder module, and
"freeway/planner/NAME.hpp" to base.

Fails (exit 1) when a file includes a header of a module that its row does not allow, when
the table names an unknown module, or when the table itself has a cycle.
"""

import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*"freeway/planner/([^"]+)"', re.MULTILINE)
SOURCES = (".hpp", ".cpp", ".h")


def module_of_header(path, folder_modules):
    head, sep, _ = path.partition("/")
    if sep and head in folder_modules:
        return head
    if not sep:
        return "base"
    return None  # a folder that is no module


def files_of(planner, module, folder_modules):
    if module in folder_modules:
        roots = [planner / module]
    elif module == "base":
        roots = [planner / "include", planner / "src"]
    elif module == "registry":
        return [planner / "src" / "registry.cpp"]
    else:
        return []
    out = []
    for root in roots:
        for f in sorted(root.rglob("*")):
            if f.suffix in SOURCES and f.is_file() and not (module == "base" and f.name == "registry.cpp"):
                out.append(f)
    return out


def find_cycle(table):
    state = {}

    def visit(m, stack):
        state[m] = "open"
        stack.append(m)
        for d in sorted(table.get(m, ())):
            if state.get(d) == "open":
                return stack[stack.index(d):] + [d]
            if d not in state:
                c = visit(d, stack)
                if c:
                    return c
        stack.pop()
        state[m] = "done"
        return None

    for m in sorted(table):
        if m not in state:
            c = visit(m, [])
            if c:
                return c
    return None


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    planner = pathlib.Path(argv[1])
    table = {}
    for row in argv[2:]:
        name, _, deps = row.partition("=")
        table[name] = set(d for d in deps.split(",") if d)
    errors = []
    known = set(table)
    for m, deps in sorted(table.items()):
        for d in sorted(deps - known):
            errors.append(f"table: module '{m}' may include '{d}', which is not a module")
    cycle = find_cycle(table)
    if cycle:
        errors.append("table: include cycle " + " -> ".join(cycle))
    folder_modules = {m for m in table if (planner / m).is_dir() and m not in ("include", "src")}
    for m in sorted(table):
        for f in files_of(planner, m, folder_modules):
            text = f.read_text(encoding="utf-8")
            for match in INCLUDE.finditer(text):
                header = match.group(1)
                target = module_of_header(header, folder_modules)
                line = text.count("\n", 0, match.start()) + 1
                where = f"{f.relative_to(planner.parent)}:{line}"
                if target is None:
                    errors.append(f"{where}: freeway/planner/{header} belongs to no planner module")
                elif target != m and target not in table[m]:
                    allowed = ", ".join(sorted(table[m])) or "nothing"
                    errors.append(
                        f"{where}: module '{m}' includes freeway/planner/{header} of module '{target}' "
                        f"(it may include: {allowed})")
    for e in errors:
        print(e, file=sys.stderr)
    if errors:
        return 1
    print(f"planner modules: {len(table)} modules, includes follow the table")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
