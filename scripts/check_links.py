#!/usr/bin/python3
"""Checks the relative links of the repository's Markdown files.

    scripts/check_links.py [REPOSITORY_ROOT]

Every link [text](target) and reference definition [label]: target outside code
blocks and code spans must be a web address (http, https, mailto) or a relative
path that stays inside the repository and names an existing file or directory;
a #fragment on a Markdown target must name one of its headings (GitHub's
anchors). Absolute paths, paths that leave the repository and any mention of
the reference material kept outside it fail too. Exit code 1 lists every
defect, file:line first; 0 when there is none.
"""
import os
import re
import subprocess
import sys

LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
DEFINITION = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
FENCE = re.compile(r"^\s{0,3}(```|~~~)")
CODE_SPAN = re.compile(r"(`+)(?:.+?)\1")
HEADING = re.compile(r"^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$")
# The physics notes and the paper this project follows are kept beside the repository, not in it.
FORBIDDEN = re.compile(r"\.\./shared|/work/shared")


def markdown_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-co", "--exclude-standard", "*.md"],
                             check=True, capture_output=True, text=True).stdout
        files = [f for f in out.splitlines() if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for directory, subdirectories, names in os.walk(root):
            subdirectories[:] = [d for d in subdirectories
                                 if not d.startswith(".") and not d.startswith("build")]
            files += [os.path.relpath(os.path.join(directory, n), root)
                      for n in names if n.endswith(".md")]
    return sorted(f for f in files if os.path.isfile(os.path.join(root, f)))


def slug(heading):
    """GitHub's anchor of a heading: links and code marks dropped, lower case, punctuation
    removed, spaces to hyphens."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = text.replace("`", "").lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        seen = {}
        found = set()
        in_fence = False
        with open(path, encoding="utf-8") as handle:
            for line in handle:
                if FENCE.match(line):
                    in_fence = not in_fence
                    continue
                match = None if in_fence else HEADING.match(line)
                if match:
                    base = slug(match.group(1))
                    count = seen.get(base, 0)
                    seen[base] = count + 1
                    found.add(base if count == 0 else f"{base}-{count}")
        cache[path] = found
    return cache[path]


def targets(path):
    """(line number, target) of every link outside code."""
    in_fence = False
    with open(path, encoding="utf-8") as handle:
        for number, line in enumerate(handle, 1):
            if FENCE.match(line):
                in_fence = not in_fence
                continue
            if in_fence:
                continue
            text = CODE_SPAN.sub("", line)
            for match in LINK.finditer(text):
                yield number, match.group(1)
            match = DEFINITION.match(text)
            if match:
                yield number, match.group(1)


def check(root):
    root = os.path.realpath(root)
    defects, notes = [], []
    for name in markdown_files(root):
        path = os.path.join(root, name)
        with open(path, encoding="utf-8") as handle:
            for number, line in enumerate(handle, 1):
                if FORBIDDEN.search(line):
                    defects.append(f"{name}:{number}: mentions a path outside the repository")
        for number, target in targets(path):
            where = f"{name}:{number}: {target}"
            if re.match(r"^(https?|mailto):", target):
                continue
            if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target):
                defects.append(f"{where}: not a web address nor a relative path")
                continue
            file_part, _, fragment = target.partition("#")
            if file_part.startswith("/"):
                defects.append(f"{where}: absolute path")
                continue
            resolved = (os.path.realpath(path) if not file_part else
                        os.path.realpath(os.path.join(os.path.dirname(path), file_part)))
            if os.path.commonpath([resolved, root]) != root:
                defects.append(f"{where}: leaves the repository")
                continue
            if not os.path.exists(resolved):
                defects.append(f"{where}: no such file")
                continue
            if fragment and resolved.endswith(".md") and fragment not in anchors(resolved):
                defects.append(f"{where}: no heading with anchor #{fragment}")
    return defects, notes


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    defects, notes = check(root)
    for note in notes:
        print(f"note: {note}")
    for defect in defects:
        print(defect)
    if defects:
        print(f"{len(defects)} dead or outside link(s)")
        return 1
    print("all links resolve")
    return 0


if __name__ == "__main__":
    sys.exit(main())
