#!/usr/bin/env python3
"""Checks every command README.md and docs/*.md show against the programs' own option tables.

Usage: check_doc_commands.py ROOT BIN_DIR [FILE.md ...]
  (default: ROOT/README.md, ROOT/docs/**/*.md and the READMEs under ROOT/deploy/)

Data flow: each program (dronerl, dronerl-learner, dronerl-worker, dronerl-relay in BIN_DIR)
prints its table with the hidden flag --print-cli-table (common/base/cli_table.h): every
subcommand path with its options, whether each takes a value, its positionals and its
subcommands. Commands are taken from
fenced code blocks (untagged or sh/bash/shell/console) and from inline `code` that starts with a
program name, then walked like CLI11 parses them: a word that names a subcommand descends into it,
a flag must be one of the current command's options, a value follows an option that takes one.
Also checked: every `bash deploy/X.sh` and `configs/X.yaml` the docs name exists, and every
relative link [text](path#anchor) leads to a file (and a heading of it) that exists, and (with
no FILE given) that README.md links every page of docs/.

Notation the docs use and this reads: `\\` line continuations; `[--opt V]`, `(a | b)`, `...` for
optional, alternative and repeated parts; `--agent policy|astar` (alternatives of a value) and
`bench env|learner` (alternatives of a subcommand, each checked); placeholders in capitals or
<angle brackets> (FILE, N, RUN_DIR, <name>); env-var prefixes (VAR=x dronerl ...); program paths
(build/bin/dronerl, "$B/dronerl"); `# comments`; shell pipes, `&&`, `;` and redirections.
Exit status: 0 when every command fits, 1 with one line per problem (file:line: what), 2 on usage.
"""
import glob
import json
import os
import re
import shlex
import subprocess
import sys

PROGRAMS = ("dronerl", "dronerl-learner", "dronerl-worker", "dronerl-relay")
SHELL_LANGS = {"", "sh", "bash", "shell", "console"}
# A placeholder the reader fills in: FILE, N, RUN_DIR/x.json, <name>, $RUN/...
PLACEHOLDER = re.compile(r"^(<[^>]+>|[A-Z][A-Z0-9_]*\b.*|\$.*)$")
ENV_PREFIX = re.compile(r"^[A-Z_][A-Z0-9_]*=\S*$")
SEPARATORS = {"&&", "||", ";", "&"}


def load_tables(bin_dir):
    tables = {}
    for program in PROGRAMS:
        path = os.path.join(bin_dir, program)
        out = subprocess.run([path, "--print-cli-table"], check=True, capture_output=True,
                             text=True, timeout=60).stdout
        tables[program] = json.loads(out)["commands"]
    return tables


def extract(path):
    """Yields (line number, command text) for every shell line of a fenced block and every
    inline code span of the prose, continuations joined, in the file's order."""
    lines = open(path, encoding="utf-8").read().split("\n")
    fence = None  # (marker, language) while inside a fenced block
    pending, pending_line = "", 0
    prose = []  # (line number, text) of the current paragraph, for inline spans across lines
    for number, line in enumerate(lines, 1):
        stripped = line.strip()
        match = re.match(r"^(```+|~~~+)\s*([\w+-]*)", stripped)
        if fence is None and match:
            yield from inline_spans(prose)
            prose = []
            fence = (match.group(1), match.group(2).lower())
            continue
        if fence is not None:
            if stripped.startswith(fence[0]):
                fence = None
                continue
            if fence[1] not in SHELL_LANGS:
                continue
            text = re.sub(r"^\$\s+", "", stripped)
            if not pending:
                pending_line = number
            if text.endswith("\\"):
                pending += text[:-1] + " "
                continue
            yield pending_line, pending + text
            pending = ""
            continue
        if stripped:
            prose.append((number, line))
        else:
            yield from inline_spans(prose)
            prose = []
    yield from inline_spans(prose)


def inline_spans(prose):
    """Inline `code` of one paragraph (a span may run over a line break) that starts with a
    program name."""
    if not prose:
        return
    text = "\n".join(line for _, line in prose)
    for match in re.finditer(r"(?<!`)`([^`]+)`(?!`)", text):
        code = match.group(1).replace("\n", " ").strip()
        line = prose[0][0] + text.count("\n", 0, match.start())
        words = code.split()
        while words and ENV_PREFIX.match(words[0]):
            words = words[1:]
        if words and program_of(words[0]) is not None or code.startswith("bash deploy/"):
            yield line, code


def program_of(word):
    base = word.strip("\"'").rsplit("/", 1)[-1]
    return base if base in PROGRAMS else None


def split_words(command):
    """Shell words of one command line, its comment removed; unbalanced quotes fall back to
    whitespace splitting."""
    command = re.sub(r"(^|\s)#.*$", "", command)
    try:
        lexer = shlex.shlex(command, posix=True, punctuation_chars=False)
        lexer.whitespace_split = True
        lexer.commenters = ""
        return list(lexer)
    except ValueError:
        return command.split()


def segments(words):
    """Splits a line into simple commands at &&, ||, ;, & and at pipes outside the docs'
    [ ] and ( ) groupings (inside them `|` separates alternatives)."""
    depth, current = 0, []
    for word in words:
        if word in SEPARATORS or (word == "|" and depth == 0):
            yield current
            current = []
            continue
        depth += word.count("[") + word.count("(") - word.count("]") - word.count(")")
        depth = max(depth, 0)
        current.append(word)
    yield current


def clean(word):
    """A word without the docs' grouping marks: `[--set` -> `--set`, `600])` -> `600`."""
    word = re.sub(r"\.\.\.$", "", word.lstrip("[("))
    return word.rstrip("])").rstrip(",")


def check_command(words, tables, where, problems):
    while words and ENV_PREFIX.match(words[0]):
        words = words[1:]
    if not words:
        return
    if words[0] == "bash" and len(words) > 1 and words[1].startswith("deploy/"):
        return  # the script's existence is checked with the other paths
    program = program_of(words[0])
    if program is None:
        return
    table = tables[program]
    path = ""
    expect_value = False
    for index, raw in enumerate(words[1:], 1):
        if raw.startswith((">", "2>", "<", "1>")):
            break  # a redirection: the command's words have ended
        word = clean(raw)
        if not word or word == "|":
            expect_value = False
            continue
        node = table[path]
        if expect_value:
            expect_value = False
            if not word.startswith("-") or word == "-":
                continue
        if word.startswith("-") and not re.match(r"^-\d", word):
            for flag in word.split("|"):
                name, equals, _ = flag.partition("=")  # --set=a.b=1: the value is inline
                if name not in node["options"]:
                    problems.append(f"{where}: `{program}{' ' + path if path else ''}` has no "
                                    f"option {name}")
                    continue
                expect_value = node["options"][name] and not equals
            continue
        if node["subcommands"]:
            choices = word.split("|")
            if PLACEHOLDER.match(word):
                return  # `dronerl bench <name>`: any subcommand; nothing more to check
            unknown = [c for c in choices if c not in node["subcommands"]]
            if unknown:
                problems.append(f"{where}: `{program}{' ' + path if path else ''}` has no "
                                f"subcommand {', '.join(unknown)} (it has: "
                                f"{', '.join(node['subcommands'])})")
                return
            if len(choices) > 1:
                # Alternatives of a subcommand: check the rest of the words against each.
                rest = words[index + 1:]
                for choice in choices:
                    prefix = [words[0]] + (path.split(" ") if path else []) + [choice]
                    check_command(prefix + rest, tables, where, problems)
                return
            path = f"{path} {word}".strip()
            continue
        if not node["positionals"] and not PLACEHOLDER.match(word):
            problems.append(f"{where}: `{program}{' ' + path if path else ''}` takes no "
                            f"argument {word!r} (a misspelt or missing option?)")


def check_paths(text, root, where, problems):
    for match in re.finditer(r"(?<![\w/.$-])((?:deploy/[\w./-]+\.sh)|(?:configs/[\w.-]+\.yaml))",
                             text):
        stem = os.path.splitext(os.path.basename(match.group(1)))[0]
        if PLACEHOLDER.match(stem):
            continue  # `bash deploy/X.sh`, `configs/NAME.yaml`: a placeholder, not a file
        if not os.path.isfile(os.path.join(root, match.group(1))):
            problems.append(f"{where}: {match.group(1)} does not exist")


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_\\]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path):
    text = re.sub(r"```.*?```", "", open(path, encoding="utf-8").read(), flags=re.S)
    return {slug(m.group(1)) for m in re.finditer(r"^#+\s+(.+)$", text, re.M)}


def check_links(path, text, where, problems):
    for match in re.finditer(r"\]\(([^)\s]+)\)", text):
        target = match.group(1)
        if re.match(r"^[a-z]+:", target):
            continue  # http:, https:, mailto:
        file, _, anchor = target.partition("#")
        full = os.path.normpath(os.path.join(os.path.dirname(path), file)) if file else path
        if not os.path.exists(full):
            problems.append(f"{where}: the link {target} leads to no file")
        elif anchor and full.endswith(".md") and anchor not in anchors(full):
            problems.append(f"{where}: the link {target} names no heading of {file or 'this page'}")


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    root, bin_dir = argv[1], argv[2]
    files = argv[3:] or [os.path.join(root, "README.md")] + sorted(
        glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True)) + sorted(
            glob.glob(os.path.join(root, "deploy", "**", "README.md"), recursive=True))
    tables = load_tables(bin_dir)
    problems = []
    commands = 0
    for path in files:
        shown = os.path.relpath(path, root) if path.startswith(root) else path
        for number, line in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
            check_paths(line, root, f"{shown}:{number}", problems)
            check_links(path, line, f"{shown}:{number}", problems)
        for number, command in extract(path):
            for words in segments(split_words(command)):
                check_command(words, tables, f"{shown}:{number}", problems)
                first = next((w for w in words if not ENV_PREFIX.match(w)), "")
                commands += program_of(first) is not None
    if not argv[3:]:
        # The README is the way in: every page of docs/ is linked from it.
        readme = open(os.path.join(root, "README.md"), encoding="utf-8").read()
        for page in files:
            relative = os.path.relpath(page, root)
            if relative.startswith("docs" + os.sep) and f"]({relative}" not in readme:
                problems.append(f"README.md: no link to {relative}")
    for problem in problems:
        print(problem)
    print(f"check_doc_commands: {commands} commands in {len(files)} files, "
          f"{len(problems)} problems", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
