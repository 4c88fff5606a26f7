#!/usr/bin/python3
"""Checks the repository's Markdown the way a newcomer reads it (standard library only).

Usage: check_links.py <repository root> [--max-readme-lines N]
       check_links.py --self-test

Fails when
1. README.md is longer than N lines (default 300): the README is the front page, reference
   material lives in docs/;
2. a relative link or image in any Markdown file of the checkout points at a file that does
   not exist, or at an anchor (#heading) that the target file does not define (GitHub's
   heading slugs, explicit <a name>/id anchors);
3. a Markdown file links to, or a tracked text file names, a path outside the checkout
   (`../shared/...`, a link that resolves above the root): a user of a clone or of the
   installed SDK does not have those files;
4. a source comment or document cites a design document that is not in the repository
   (`DESIGN.md`: the architecture is docs/architecture.md).

Code spans and fenced code blocks are not parsed for links (they show commands, not links).
"""
import os
import re
import sys
import unicodedata

SKIP_DIRS = {".git", "out", "pipeline", "__pycache__", "node_modules"}
TEXT_EXTENSIONS = {".md", ".h", ".hpp", ".c", ".cpp", ".py", ".txt", ".cmake", ".yaml", ".yml", ".sh", ".in"}
LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+\"[^\"]*\")?\s*$")
HTML_ANCHOR = re.compile(r"<a\s+(?:name|id)=\"([^\"]+)\"|\bid=\"([^\"]+)\"", re.I)
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
OUTSIDE = re.compile(r"\.\./shared/|\.\./\.library|\.\./\.\./shared")
DESIGN_DOC = re.compile(r"\bDESIGN\.md\b")


def walk(root):
    for base, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("build"))
        for name in sorted(files):
            yield os.path.join(base, name)


def strip_code(lines):
    """The lines with fenced blocks blanked and code spans removed (line numbers kept)."""
    out, fence = [], None
    for line in lines:
        m = re.match(r"^\s*(```+|~~~+)", line)
        if fence:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            out.append("")
            continue
        if m:
            fence = m.group(1)
            out.append("")
            continue
        out.append(re.sub(r"(`+)(?:(?!\1).)+?\1", "", line))
    return out


def slug(text):
    """GitHub's heading anchor: markup dropped, lower case, punctuation removed, spaces -> '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links keep their text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "")
    text = text.strip().lower()
    kept = []
    for ch in text:
        cat = unicodedata.category(ch)
        if ch in " -_" or cat[0] in "LN":
            kept.append(ch)
    return "".join(kept).replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        found, counts, fence = set(), {}, None
        for line in lines:
            m = re.match(r"^\s*(```+|~~~+)", line)
            if fence:
                if m and m.group(1)[0] == fence[0]:
                    fence = None
                continue
            if m:
                fence = m.group(1)
                continue
            for a, b in HTML_ANCHOR.findall(line):
                found.add(a or b)
            h = HEADING.match(line)
            if h:
                s = slug(h.group(2))
                n = counts.get(s, 0)
                counts[s] = n + 1
                found.add(s if n == 0 else f"{s}-{n}")
        cache[path] = found
    return cache[path]


def check_markdown(root, path, errors):
    rel = os.path.relpath(path, root)
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for number, line in enumerate(strip_code(lines), 1):
        targets = [m.group(1) for m in LINK.finditer(line)]
        d = REFERENCE_DEF.match(line)
        if d:
            targets.append(d.group(1))
        for target in targets:
            if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
                continue
            file_part, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            where = f"{rel}:{number}: '{target}'"
            if os.path.relpath(resolved, root).startswith(".."):
                errors.append(f"{where} points outside the checkout")
                continue
            if not os.path.exists(resolved):
                errors.append(f"{where}: no such file")
                continue
            if anchor and resolved.endswith(".md") and anchor not in anchors(resolved):
                errors.append(f"{where}: no heading or anchor '#{anchor}' in {os.path.relpath(resolved, root)}")


def check_references(root, path, errors):
    """Every tracked-looking text file: no path outside the checkout, no missing DESIGN.md."""
    if os.path.splitext(path)[1] not in TEXT_EXTENSIONS and os.path.basename(path) != "CMakeLists.txt":
        return
    if os.path.abspath(path) == os.path.abspath(__file__):
        return
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except (UnicodeDecodeError, OSError):
        return
    rel = os.path.relpath(path, root)
    for number, line in enumerate(lines, 1):
        if OUTSIDE.search(line):
            errors.append(f"{rel}:{number}: names a file outside the checkout: {line.strip()[:100]}")
        if DESIGN_DOC.search(line) and not os.path.exists(os.path.join(root, "DESIGN.md")):
            errors.append(f"{rel}:{number}: cites DESIGN.md, which is not in the repository "
                          "(the architecture is docs/architecture.md)")


def self_test():
    """The checker must find each kind of problem in a tree built to have it (so it can fail)."""
    import tempfile
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "docs"))
        files = {
            "README.md": "# Title\n\n[ok](docs/a.md#some-heading) [file](docs/missing.md)\n"
                         "[anchor](docs/a.md#nowhere) [up](../outside.md)\n`[code](not/a/link.md)`\n"
                         "```\n[fenced](nor/this.md)\n```\n" + "line\n" * 300,
            "docs/a.md": "## Some heading\n\n## Some heading\n\n[dup](#some-heading-1) "
                         "[self](#missing-here)\nSee ../shared/reference/paper.tex\n",
            "src.h": "// Budget from DESIGN.md\n",
        }
        for name, text in files.items():
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        errors = []
        for path in walk(root):
            if path.endswith(".md"):
                check_markdown(root, path, errors)
            check_references(root, path, errors)
        expected = ["docs/missing.md': no such file", "no heading or anchor '#nowhere'",
                    "'../outside.md' points outside", "no heading or anchor '#missing-here'",
                    "docs/a.md:6: names a file outside", "src.h:1: cites DESIGN.md"]
        missed = [e for e in expected if not any(e in x for x in errors)]
        spurious = [x for x in errors if not any(e in x for e in expected)]
        for m in missed:
            print(f"self-test: not detected: {m}")
        for x in spurious:
            print(f"self-test: reported although fine: {x}")
        print(f"check_links self-test: {len(expected) - len(missed)} of {len(expected)} problems found, "
              f"{len(spurious)} false alarm(s)")
        return 1 if missed or spurious else 0


def main(argv):
    if "--self-test" in argv:
        return self_test()
    if len(argv) < 2:
        print(__doc__)
        return 2
    root = os.path.abspath(argv[1])
    max_lines = int(argv[argv.index("--max-readme-lines") + 1]) if "--max-readme-lines" in argv else 300
    errors = []
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        readme_lines = len(f.read().splitlines())
    if readme_lines > max_lines:
        errors.append(f"README.md has {readme_lines} lines, more than {max_lines}: move reference "
                      "material to docs/")
    markdown = 0
    for path in walk(root):
        if path.endswith(".md"):
            markdown += 1
            check_markdown(root, path, errors)
        check_references(root, path, errors)
    for e in errors:
        print(e)
    print(f"check_links: {markdown} Markdown files, README.md {readme_lines} lines, "
          f"{len(errors)} problem(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
