#!/usr/bin/env python3
"""Runs every command of README.md's ```sh blocks, so the README cannot drift from the tools.

Each block becomes one bash script (set -euo pipefail), run in order in a scratch copy of the
repository's layout: config/ copied (helixd.yaml on the test's own DDS domain), build/, docs
and tests/ (with the calibration fixtures) linked, HOME and /tmp/ moved into the scratch folder, so nothing is
written into the tree or outside the scratch folder. What a user would type is run as typed,
with these rewrites only:
  - `tools/run.sh` (set-up, then helixd) starts helixd directly;
  - every helixctl gets `--domain D --timeout 30` (the test's domain; a loaded machine);
  - a helixd on the steady clock that a block runs in the foreground is stopped after a few
    seconds and counts as started if it was still running then;
  - a line whose comment says `rejected` must fail (exit 1 or 2), every other line succeed.
Background jobs (`... &`) are stopped at the end of their block. `tools/test.sh` and
`tools/soak.sh` are not run (they are what runs this check), nor `tools/fuzz.sh` (minutes a target).

Before the blocks run, every `--option` the README names anywhere (prose, tables, code) must be
one that a tool's --help lists (helix, helixd, helixctl, helix-sim-driver and their
subcommands, walked through CLI11's "Subcommands:" lists; the shell scripts' usage lines), so a
renamed or removed option cannot stay documented.

Usage: readme_commands.py --repo DIR --build DIR --domain D
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile


def sh_blocks(readme):
    """(first line number, [logical lines]) of every ```sh block; continuations joined."""
    blocks = []
    lines = open(readme, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].strip() == "```sh":
            start = i + 2
            body = []
            i += 1
            while i < len(lines) and lines[i].strip() != "```":
                body.append((i + 1, lines[i]))
                i += 1
            logical = []
            pending = None
            for number, text in body:
                if pending is not None:
                    pending = (pending[0], pending[1] + " " + text.strip())
                else:
                    pending = (number, text)
                if pending[1].endswith("\\"):
                    pending = (pending[0], pending[1][:-1].rstrip())
                    continue
                logical.append(pending)
                pending = None
            if pending is not None:
                logical.append(pending)
            blocks.append((start, logical))
        i += 1
    return blocks


def split_comment(line):
    """The command and its trailing comment (a # outside quotes preceded by a space)."""
    quote = None
    for k, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (k == 0 or line[k - 1] == " "):
            return line[:k].rstrip(), line[k + 1:].strip()
    return line.rstrip(), ""


def rewrite(command, comment, scratch, domain):
    command = command.replace("~/", "$HOME/").replace("/tmp/", scratch + "/tmp/")
    command = re.sub(r"(^|\s)tools/run\.sh", r"\1build/bin/helixd --config config/helixd.yaml", command)
    command = re.sub(r"build/bin/helixctl(?!\S)", "build/bin/helixctl --domain %d --timeout 30" % domain, command)
    background = command.endswith("&")
    if "build/bin/helixd" in command and "--sim-time" not in command and not background:
        # A daemon in the foreground runs until stopped: it must still be running after 4 s.
        command = "timeout -s TERM 4 %s || test $? -eq 124" % command
    if "rejected" in comment:
        return 'if %s; then echo "README: expected a refusal"; exit 1; fi' % command
    return command


# Options of programs that are not helix's own, as the README shows them.
OTHER_PROGRAMS_OPTIONS = {"--install", "--prefix", "--sanitize", "--tsan"}
TOOLS = ("helix", "helixd", "helixctl", "helix-sim-driver")


def help_texts(build):
    """Every --help text of the tools and their subcommands, depth first."""
    texts = []
    pending = [[os.path.join(build, "bin", tool)] for tool in TOOLS]
    while pending:
        argv = pending.pop()
        result = subprocess.run(argv + ["--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                timeout=60)
        if result.returncode != 0:
            raise SystemExit("readme_commands: %s --help exited %d:\n%s" % (" ".join(argv), result.returncode,
                                                                          result.stdout))
        texts.append(result.stdout)
        in_subcommands = False
        for line in result.stdout.split("\n"):
            if line.strip() in ("Subcommands:", "SUBCOMMANDS:"):
                in_subcommands = True
            elif in_subcommands and re.match(r"^  [a-z][a-z0-9-]*( |$)", line):
                pending.append(argv + [line.split()[0]])
            elif in_subcommands and line and not line.startswith(" "):
                in_subcommands = False
    return texts


def documented_options(readme):
    """(line number, --option) for every long option the README names."""
    found = []
    for number, line in enumerate(open(readme, encoding="utf-8").read().split("\n"), start=1):
        for option in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", line):
            found.append((number, option))
    return found


def undocumented_in_help(readme, build, repo):
    """README options no tool's --help lists: 'README.md:LINE: --option' lines."""
    known = set(OTHER_PROGRAMS_OPTIONS)
    for text in help_texts(build):
        known.update(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text))
    for script in ("tools/test.sh", "tools/soak.sh", "tools/fuzz.sh", "tools/run.sh"):
        path = os.path.join(repo, script)
        if os.path.exists(path):
            known.update(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", open(path, encoding="utf-8").read()))
    return ["README.md:%d: %s is in no tool's --help" % (n, o) for n, o in documented_options(readme) if o not in known]


def scratch_tree(repo, build, domain):
    scratch = tempfile.mkdtemp(prefix="helix-readme-")
    root = os.path.join(scratch, "repo")
    os.makedirs(root)
    os.makedirs(os.path.join(scratch, "home"))
    os.makedirs(os.path.join(scratch, "tmp"))
    shutil.copytree(os.path.join(repo, "config"), os.path.join(root, "config"))
    os.symlink(os.path.abspath(build), os.path.join(root, "build"))
    for name in ("docs", "tools", "idl", "tests"):
        os.symlink(os.path.join(repo, name), os.path.join(root, name))
    daemon_config = os.path.join(root, "config", "helixd.yaml")
    text = open(daemon_config, encoding="utf-8").read()
    text, count = re.subn(r"domain_id: *0\b", "domain_id: %d" % domain, text)
    if count != 1:
        raise SystemExit("readme_commands: config/helixd.yaml has no 'domain_id: 0' to move to the test's domain")
    open(daemon_config, "w", encoding="utf-8").write(text)
    return scratch, root


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--build", required=True)
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--readme", help="the README to check (default: REPO/README.md)")
    parser.add_argument("--keep", action="store_true", help="keep the scratch folder")
    args = parser.parse_args()
    readme = args.readme or os.path.join(args.repo, "README.md")
    stale = undocumented_in_help(readme, args.build, args.repo)
    for problem in stale:
        print(problem)
    scratch, root = scratch_tree(args.repo, args.build, args.domain)
    env = dict(os.environ, HOME=os.path.join(scratch, "home"))
    failures = 0
    commands = 0
    try:
        for start, lines in sh_blocks(readme):
            script = ["set -euo pipefail", "trap 'kill $(jobs -p) 2>/dev/null || true; wait' EXIT"]
            for number, line in lines:
                command, comment = split_comment(line)
                if not command or re.match(r"tools/(test|soak|fuzz)\.sh\b", command):
                    continue
                commands += 1
                script.append("echo '+ README.md:%d: %s'" % (number, command.replace("'", "'\\''")))
                script.append(rewrite(command, comment, scratch, args.domain))
            if len(script) == 2:
                continue
            result = subprocess.run(["bash", "-c", "\n".join(script)], cwd=root, env=env,
                                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
            if result.returncode != 0:
                failures += 1
                print("README.md:%d: the block failed (exit %d):\n%s" % (start, result.returncode, result.stdout))
    finally:
        if not args.keep:
            shutil.rmtree(scratch, ignore_errors=True)
    print("readme_commands: %d options named, %d in no --help; %d commands in README.md's sh blocks, %d failing blocks"
          % (len(documented_options(readme)), len(stale), commands, failures))
    return 1 if failures or stale or commands == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
