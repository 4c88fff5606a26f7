#!/usr/bin/python3
"""Checks docs/configuration.md against the configuration loaders (standard library only).

Usage: check_config_doc.py <repository root>

1. Extracts every key the loaders read: sdk/src/config/yaml_config.cpp (navigator),
   platform_adapters/can/src/base_config.cpp (`base:`), platform_adapters/dds/src/dds_config.cpp
   (`dds:`, `ros2_waypoints:`, `ros2_odometry:`, `unitree:`) and the VLM selector module's
   modules/vlm/src/vlm_options.cpp (`vlm:`), by following the Section variables
   (`Section top(root, "")`, `X.Sub("name")`), the Get / GetStrings / GetMap calls and the
   helper functions that take a `Section&` and a key (GetMount, ParseAgilex, GetSigns, ...).
2. Extracts the documented keys: every markdown table row of docs/configuration.md whose
   first cell is one back-quoted dotted key (`map.resolution`).
3. Fails listing keys read but not documented, and keys documented but not read.
4. For the navigator, every range rule of ValidateNavigatorOptions (the `Require(..., "key",
   "rule")` calls) must appear verbatim in the documented row of that key (or of every key
   under it when the rule names a section such as planner.footprint).
5. Every key used in configs/*.yaml and configs/platform/*.yaml must be read by the code and
   documented (the values under a GetMap key, e.g. target.aliases.sofa, are data, not keys).
"""
import glob
import os
import re
import sys

STR = r'"([^"\\]*)"'


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def functions(text):
    """name -> (params, body) for every top-level function definition returning Status."""
    out = {}
    for m in re.finditer(r"\bStatus\s+(\w+)\s*\(([^)]*)\)\s*(?:const\s*)?\{", text):
        depth, i = 1, m.end()
        while depth and i < len(text):
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        params = [p.strip().split()[-1].lstrip("*&") for p in m.group(2).split(",") if p.strip()]
        out[m.group(1)] = (params, text[m.end():i - 1])
    return out


def extract_keys(path):
    """{dotted key: kind} with kind in Get, GetStrings, GetMap, Sub."""
    text = strip_comments(open(path, encoding="utf-8").read())
    funcs = functions(text)
    keys = {}

    def arg_value(token, env):
        token = token.strip()
        if token.startswith('"'):
            return token.strip('"')
        return env.get(token)

    stmt_re = re.compile(
        r'Section\s+(\w+)\s*\(\s*\w+\s*,\s*""\s*\)'                       # root section
        r'|Section\s+(\w+)\s*=\s*(\w+)\.Sub\(\s*("[^"]*"|\w+)\s*\)'        # sub section
        r'|\b(\w+)\.(Get|GetStrings|GetMap)\s*\(\s*("[^"]*"|\w+)'           # key read
        r'|\b(\w+)\s*\(\s*(\w+)\s*,')                                        # helper call

    def run(name, sections, strings, stack):
        if name in stack:
            return
        _, body = funcs[name]
        for m in stmt_re.finditer(body):
            if m.group(1):
                sections[m.group(1)] = []
            elif m.group(2):
                parent = sections.get(m.group(3))
                key = arg_value(m.group(4), strings)
                if parent is None or key is None:
                    continue
                sections[m.group(2)] = parent + [key]
                keys.setdefault(".".join(parent + [key]), "Sub")
            elif m.group(5):
                parent = sections.get(m.group(5))
                key = arg_value(m.group(7), strings)
                if parent is None or key is None:
                    continue
                keys[".".join(parent + [key])] = m.group(6)
            elif m.group(8) in funcs and m.group(8) != name:
                callee = m.group(8)
                parent = sections.get(m.group(9))
                if parent is None:
                    continue
                params, _ = funcs[callee]
                # Bind the callee's Section parameter and its key parameter (if any).
                call = body[m.start():]
                depth, i = 0, call.index("(")
                j = i
                while j < len(call):
                    depth += {"(": 1, ")": -1}.get(call[j], 0)
                    if depth == 0:
                        break
                    j += 1
                args = [a.strip() for a in call[i + 1:j].split(",")]
                sec_env, str_env = {}, {}
                for p, a in zip(params, args):
                    if a in sections:
                        sec_env[p] = sections[a]
                    elif a.startswith('"'):
                        str_env[p] = a.strip('"')
                run(callee, sec_env, str_env, stack + [name])

    entry = [n for n, (_, b) in funcs.items() if re.search(r'Section\s+\w+\s*\(\s*\w+\s*,\s*""\s*\)', b)]
    if not entry:
        sys.exit(f"{path}: no root Section found (the checker no longer understands the loader)")
    for name in entry:
        run(name, {}, {}, [])
    return keys


def extract_module_keys(path, section):
    """{section.key: "Get"} of a selector module's options loader, whose Section `s` is read
    with s.Get("key", ...) and helpers taking &s first (GetInt(&s, "key", ...))."""
    text = strip_comments(open(path, encoding="utf-8").read())
    found = re.findall(r'(?:\bs\.Get\s*\(\s*|\bGet\w+\s*\(\s*&s\s*,\s*)"([A-Za-z0-9_]+)"', text)
    return {f"{section}.{k}": "Get" for k in found}


def extract_rules(path):
    """[(key, rule)] from the Require(..., "key", "rule") calls of ValidateNavigatorOptions."""
    text = strip_comments(open(path, encoding="utf-8").read())
    rules = []
    for m in re.finditer(r"\bRequire\(", text):
        if text[max(0, m.start() - 7):m.start()] == "Status ":
            continue  # the helper's own definition
        depth, i = 1, m.end()
        while depth and i < len(text):
            depth += {"(": 1, ")": -1}.get(text[i], 0)
            i += 1
        call = text[m.end():i - 1]
        lits = re.findall(STR, call)
        if not lits:
            continue
        rule = lits[-1]
        if len(lits) >= 2:
            names = [lits[-2]]
        else:  # key passed in a variable: const char* key = cond ? "a" : "b";
            var = re.search(r",\s*(\w+)\s*,\s*" + STR + r"\s*$", call.strip())
            names = []
            if var:
                decl = list(re.finditer(r"const char\*\s+" + var.group(1) + r"\s*=([^;]*);", text[:m.start()]))
                if decl:
                    names = re.findall(STR, decl[-1].group(1))
        for n in names:
            rules.append((n, rule))
    return rules


def documented(path):
    """{key: row text} of every table row whose first cell is one back-quoted dotted key."""
    rows = {}
    for line in open(path, encoding="utf-8"):
        m = re.match(r"\s*\|\s*`([A-Za-z0-9_]+(?:\.[A-Za-z0-9_]+)+)`\s*\|(.*)$", line)
        if m:
            rows[m.group(1)] = m.group(2)
    return rows


def yaml_keys(path, code):
    """Dotted keys used in a YAML file (block and flow mappings; the subset configs/ uses)."""
    out = []
    stack = []  # (indent, key path)

    def flow(s, prefix):
        # A flow mapping "{a: 1, b: {c: 2}, d: [x, y]}" -> keys relative to prefix.
        s = s.strip()
        if not s.startswith("{"):
            return
        inner, depth, parts, cur = s[1:-1], 0, [], ""
        for ch in inner:
            if ch in "{[":
                depth += 1
            elif ch in "}]":
                depth -= 1
            if ch == "," and depth == 0:
                parts.append(cur)
                cur = ""
            else:
                cur += ch
        if cur.strip():
            parts.append(cur)
        for p in parts:
            k, _, v = p.partition(":")
            key = prefix + [k.strip()]
            out.append(".".join(key))
            if code.get(".".join(key)) != "GetMap":
                flow(v, key)

    for raw in open(path, encoding="utf-8"):
        line = re.sub(r"(^|\s)#.*$", "", raw.rstrip("\n"))
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        m = re.match(r"\s*([A-Za-z0-9_]+)\s*:(.*)$", line)
        if not m:
            continue
        while stack and stack[-1][0] >= indent:
            stack.pop()
        parent = stack[-1][1] if stack else []
        if parent and code.get(".".join(parent)) == "GetMap":
            continue  # data of a map-valued key
        key = parent + [m.group(1)]
        out.append(".".join(key))
        value = m.group(2).strip()
        if value.startswith("{") and code.get(".".join(key)) != "GetMap":
            flow(value, key)
        elif not value:
            stack.append((indent, key))
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    nav_src = os.path.join(root, "sdk/src/config/yaml_config.cpp")
    base_src = os.path.join(root, "platform_adapters/can/src/base_config.cpp")
    dds_src = os.path.join(root, "platform_adapters/dds/src/dds_config.cpp")
    doc = os.path.join(root, "docs/configuration.md")
    code = {}
    code.update(extract_keys(nav_src))
    code.update(extract_keys(base_src))
    code.update(extract_keys(dds_src))
    vlm = extract_module_keys(os.path.join(root, "modules/vlm/src/vlm_options.cpp"), "vlm")
    if len(vlm) < 10:
        sys.exit(f"only {len(vlm)} vlm keys extracted: the checker no longer understands "
                 "modules/vlm/src/vlm_options.cpp")
    code.update(vlm)
    leaves = {k for k, kind in code.items() if kind != "Sub"}
    if len(leaves) < 50 or not any(k.startswith("base.") for k in leaves) or \
            not any(k.startswith("unitree.") for k in leaves):
        sys.exit(f"only {len(leaves)} keys extracted: the checker no longer understands the loaders")
    rows = documented(doc)
    errors = []
    for k in sorted(leaves - rows.keys()):
        errors.append(f"read by the code but not documented in docs/configuration.md: {k}")
    for k in sorted(rows.keys() - leaves):
        errors.append(f"documented in docs/configuration.md but not read by the code: {k}")
    rules = extract_rules(nav_src)
    unread = set()
    for key, rule in rules:
        own = {k for k, _ in rules}
        # A rule naming a section (planner.footprint, camera.mount) covers the keys under it
        # that have no rule of their own and are not strings (footprint.shape).
        targets = [key] if key in leaves else sorted(
            k for k in leaves if k.startswith(key + ".") and k not in own and
            not (k in rows and rows[k].split("|")[0].strip() == "string"))
        if not targets:
            unread.add(key)
            continue
        for t in targets:
            if t in rows and rule not in rows[t]:
                errors.append(f"{t}: the row does not quote the validator's rule '{rule}'")
    configs = sorted(glob.glob(os.path.join(root, "configs/*.yaml")) +
                     glob.glob(os.path.join(root, "configs/platform/*.yaml")))
    if not configs:
        errors.append("no configs/*.yaml found")
    for cfg in configs:
        rel = os.path.relpath(cfg, root)
        for k in yaml_keys(cfg, code):
            if k not in code:
                errors.append(f"{rel}: key '{k}' is not read by the code")
            elif code[k] != "Sub" and k not in rows:
                errors.append(f"{rel}: key '{k}' is not documented in docs/configuration.md")
    print(f"{len(leaves)} keys read by the loaders, {len(rows)} documented, "
          f"{len(rules)} range rules, {len(configs)} config files")
    if unread:
        print("validated but not read from YAML (not configuration keys): " + ", ".join(sorted(unread)))
    if errors:
        print("\n".join(errors))
        print(f"FAILED: {len(errors)} problem(s)")
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
