#!/usr/bin/python3
"""Checks docs/c-api-guide.md against the C headers (standard library only): intentnav.h and
intentnav_dds.h (the DDS adapters' library) and intentnav_sim_dds.h (the simulated DDS robots).

Usage: check_capi_doc.py <repository root>

1. Every function declared with INTENTNAV_API (INTENTNAV_SIM_DDS_API) in these headers is named
   in the guide.
2. Every status code of the header's `intentnav_status` enum (except the reserved range
   markers) has a row in the guide's status table (a table row whose first cell is the
   back-quoted name), with the value the header pins.
3. Every status row of the guide names a code the header declares.
"""
import os
import re
import sys


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    header = open(os.path.join(root, "capi/include/intentnav/intentnav.h"), encoding="utf-8").read()
    guide = open(os.path.join(root, "docs/c-api-guide.md"), encoding="utf-8").read()
    text = re.sub(r"/\*.*?\*/", "", header, flags=re.S)

    functions = re.findall(r"\bINTENTNAV_API\b[^;(]*?\b(intentnav_\w+)\s*\(", text)
    dds_header = open(os.path.join(root, "capi/include/intentnav/intentnav_dds.h"),
                      encoding="utf-8").read()
    dds_functions = re.findall(r"\bINTENTNAV_API\b[^;(]*?\b(intentnav_\w+)\s*\(",
                               re.sub(r"/\*.*?\*/", "", dds_header, flags=re.S))
    if len(dds_functions) < 20:
        sys.exit("the checker no longer understands intentnav_dds.h")
    functions += dds_functions
    sim_dds_header = open(os.path.join(root, "sim/capi/include/intentnav/intentnav_sim_dds.h"),
                          encoding="utf-8").read()
    sim_dds_functions = re.findall(r"\bINTENTNAV_SIM_DDS_API\b[^;(]*?\b(intentnav_\w+)\s*\(",
                                   re.sub(r"/\*.*?\*/", "", sim_dds_header, flags=re.S))
    if len(sim_dds_functions) < 10:
        sys.exit("the checker no longer understands intentnav_sim_dds.h")
    functions += sim_dds_functions
    enum = re.search(r"typedef\s+enum\s+intentnav_status\s*\{(.*?)\}\s*intentnav_status\s*;", text, re.S)
    if len(functions) < 40 or not enum:
        sys.exit("the checker no longer understands intentnav.h")
    codes = {}
    for name, value in re.findall(r"\b(INTENTNAV_\w+)\s*=\s*([^,]+)", enum.group(1)):
        if "RESERVED" in name:
            continue
        codes[name] = int(value.strip())

    errors = []
    for f in sorted(set(functions)):
        if not re.search(r"\b" + re.escape(f) + r"\b", guide):
            errors.append(f"function not in docs/c-api-guide.md: {f}")
    rows = {}
    for line in guide.splitlines():
        m = re.match(r"\s*\|\s*`(INTENTNAV_(?:OK|ERROR_\w+))`\s*\|\s*([^|]*)\|", line)
        if m:
            rows[m.group(1)] = m.group(2).strip()
    for name, value in sorted(codes.items(), key=lambda kv: kv[1]):
        if name not in rows:
            errors.append(f"status code not in the guide's status table: {name} = {value}")
        elif rows[name] != str(value):
            errors.append(f"{name}: the guide says {rows[name]!r}, the header pins {value}")
    for name in sorted(rows.keys() - codes.keys()):
        errors.append(f"status table row names a code the header does not declare: {name}")
    print(f"{len(set(functions))} INTENTNAV_API functions, {len(codes)} status codes, "
          f"{len(rows)} status rows")
    if errors:
        print("\n".join(errors))
        print(f"FAILED: {len(errors)} problem(s)")
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
