"""Re-verify a configuration table from the file alone (standard library only).

    python proofs/check_table.py tables/configurations.json

Checks what the file can show without the substitution rules or any geometry: ids, string form
and angle sums (exact pairs: quarter turns, C-units), child ids in range (the table is closed under
substitution), mirror symmetry (case swap, children mirrored index by index), and frequencies that
sum to 1 and are a positive left eigenvector for 5.  Prints a summary and exits 0, or prints the
first problem and exits 2.
"""

import json
import re
import sys
from fractions import Fraction

ANGLES = {"A": (1, 0), "B": (1, -1), "C": (0, 1), "D": (2, 0)}


class Problem(Exception):
    pass


def check_string(s):
    if not re.fullmatch(r"[ABCDabcd]+(-[ABCDabcd]+){3}", s):
        raise Problem(f"malformed string {s!r}")
    lists = s.split("-")
    if [x[0].upper() for x in lists] != list("ABCD") or len({x[0].isupper() for x in lists}) != 1:
        raise Problem(f"lists of {s!r} do not start with the tile's own A, B, C, D")
    for symbols in lists:
        total = tuple(sum(ANGLES[x.upper()][i] for x in symbols) for i in range(2))
        if total != (4, 0):
            raise Problem(f"a list of {s!r} is not a full turn")
    return "+" if lists[0][0].isupper() else "-"


def check(table):
    rows = table["configurations"]
    n = len(rows)
    if table["count"] != n:
        raise Problem(f"count {table['count']} but {n} rows")
    for i, row in enumerate(rows):
        if row["id"] != i:
            raise Problem(f"row {i} has id {row['id']}")
        if check_string(row["string"]) != row["chirality"]:
            raise Problem(f"row {i}: chirality does not match the string")
        if i % 2 == 0 and (row["chirality"] != "+" or row["mirror"] != i + 1):
            raise Problem(f"row {i}: even ids must be '+' with mirror id + 1")
        if len(row["children"]) != 5 or not all(0 <= c < n for c in row["children"]):
            raise Problem(f"row {i}: children {row['children']} not five ids in range")
        if not 0 <= row["mirror"] < n:
            raise Problem(f"row {i}: mirror out of range")
    if len({row["string"] for row in rows}) != n:
        raise Problem("strings are not distinct")
    for row in rows:
        m = rows[row["mirror"]]
        if m["mirror"] != row["id"] or m["string"] != row["string"].swapcase():
            raise Problem(f"row {row['id']}: mirror is not the case swap")
        if [rows[c]["mirror"] for c in row["children"]] != m["children"]:
            raise Problem(f"row {row['id']}: children of the mirror are not mirrored children")
    freq = [Fraction(row["frequency"]) for row in rows]
    if sum(freq) != 1 or min(freq) <= 0:
        raise Problem("frequencies are not positive with sum 1")
    image = [Fraction(0)] * n
    for row, f in zip(rows, freq):
        for c in row["children"]:
            image[c] += f
    if image != [5 * f for f in freq]:
        raise Problem("frequencies are not a left eigenvector for 5")
    return n


def main(argv):
    path = argv[1] if len(argv) > 1 else "tables/configurations.json"
    try:
        with open(path, encoding="utf-8") as f:
            table = json.load(f)
        n = check(table)
    except (OSError, ValueError, KeyError, TypeError, Problem) as error:
        print(f"{path}: FAILED: {type(error).__name__}: {error}")
        return 2
    print(f"{path}: OK: {n} configurations, closed, mirror-symmetric,"
          f" frequencies a left eigenvector for 5 summing to 1")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
