#!/usr/bin/env python3
"""Checks that every folder includes only the layers docs/architecture.md allows it.

    check_layers.py SOURCE_DIR

Reads the "Layers" table of SOURCE_DIR/docs/architecture.md (folder, library, what it holds, may
use) and scans each listed folder's .cpp and .hpp files for `#include "vehsim/<lib>/..."` (or
<...>) and for Bullet headers. Prints one line per include that breaks the table and exits 1;
exits 0 when there is none.
"""
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
BULLET = re.compile(r"^(btBulletDynamicsCommon|btBulletCollisionCommon|BulletDynamics/|BulletCollision/|LinearMath/|"
                    r"BulletSoftBody/|bullet/)")


def read_table(doc):
    """{folder name: set of layers it may use, the folder itself included}."""
    rows = {}
    in_layers = False
    for line in doc.read_text(encoding="utf-8").splitlines():
        if line.startswith("## "):
            in_layers = line.strip() == "## Layers"
            continue
        if not in_layers or not line.startswith("| `"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        folder = cells[0].strip("`").rstrip("/")
        uses = {u.strip() for u in cells[3].split(",")} if not cells[3].startswith("(") else set()
        rows[folder] = uses | {folder}
    if not rows:
        sys.exit(f"{doc}: no Layers table found")
    return rows


def violations(root, table):
    out = []
    for folder, allowed in sorted(table.items()):
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".hpp", ".h") or not path.is_file():
                continue
            for inc in INCLUDE.findall(path.read_text(encoding="utf-8", errors="replace")):
                m = re.match(r"vehsim/([a-z_]+)/", inc)
                if m and m.group(1) not in allowed:
                    out.append(f"{path.relative_to(root)}: includes {inc}, but {folder}/ may use only "
                               f"{', '.join(sorted(allowed - {folder})) or 'nothing'} (docs/architecture.md)")
                elif BULLET.match(inc) and "Bullet" not in allowed:
                    out.append(f"{path.relative_to(root)}: includes {inc}, but {folder}/ may not use Bullet "
                               "(docs/architecture.md)")
    return out


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    table = read_table(root / "docs" / "architecture.md")
    missing = [f for f in table if not (root / f).is_dir()]
    if missing:
        sys.exit(f"docs/architecture.md lists folders that do not exist: {', '.join(missing)}")
    bad = violations(root, table)
    for line in bad:
        print(line)
    print(f"{len(table)} layers checked, {len(bad)} includes that break them")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
