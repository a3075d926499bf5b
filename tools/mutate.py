#!/usr/bin/env python3
"""The file work of tools/mutate.sh: reads tools/mutants.txt, keeps a scratch copy of the tree in
step with the repository, and plants or removes one mutant in that copy. The repository itself is
never written. See tools/mutants.txt for the format, tests/README.md for the workflow.

  mutate.py list MUTANTS [ID...]      ids in file order (all, or those given; unknown ids fail)
  mutate.py check MUTANTS TREE        every mutant's original occurs exactly once in TREE
  mutate.py sync ROOT TREE            copy ROOT's tracked and untracked-but-not-ignored files to
                                      TREE, rewriting only files whose bytes differ (so an
                                      incremental build rebuilds only what changed)
  mutate.py apply MUTANTS ID TREE SAVE   plant ID in TREE, the original file saved to SAVE
  mutate.py restore TREE SAVE         put SAVE's file back (no-op when there is none)
  mutate.py describe MUTANTS ID       "file: why"
"""
import json
import os
import shutil
import subprocess
import sys


def parse(path):
    mutants, current = [], None
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            where = f"{path}:{number}"
            if line.startswith("== "):
                current = {"id": line[3:].strip(), "where": where}
                mutants.append(current)
            elif not line.strip() or line.startswith("#"):
                continue
            elif current is None:
                sys.exit(f"{where}: text before the first '== id' line")
            elif line.startswith("file: "):
                current["file"] = line[6:].strip()
            elif line.startswith("why: "):
                current["why"] = line[5:].strip()
            elif line.startswith("- "):
                current["old"] = line[2:]
            elif line.startswith("+ ") or line == "+":
                current["new"] = line[2:]
            else:
                sys.exit(f"{where}: not a mutant line: {line!r}")
    ids = set()
    for m in mutants:
        for key in ("file", "why", "old", "new"):
            if key not in m:
                sys.exit(f"{m['where']}: mutant {m['id']} has no '{key}'")
        if m["id"] in ids:
            sys.exit(f"{m['where']}: duplicate id {m['id']}")
        if m["old"] == m["new"]:
            sys.exit(f"{m['where']}: mutant {m['id']} changes nothing")
        ids.add(m["id"])
    return mutants


def find(mutants, mutant_id):
    for m in mutants:
        if m["id"] == mutant_id:
            return m
    sys.exit(f"no mutant '{mutant_id}'")


def mutated_text(m, tree):
    path = os.path.join(tree, m["file"])
    try:
        text = open(path, encoding="utf-8").read()
    except OSError as e:
        sys.exit(f"{m['where']}: {m['id']}: {e}")
    count = text.count(m["old"])
    if count != 1:
        sys.exit(f"{m['where']}: {m['id']}: the original occurs {count} times in {m['file']}, not once")
    return path, text.replace(m["old"], m["new"])


def sync(root, tree):
    listed = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                            check=True, capture_output=True).stdout.decode().split("\0")
    keep = set()
    for rel in filter(None, listed):
        src = os.path.join(root, rel)
        if not os.path.isfile(src):
            continue  # deleted but not yet staged
        keep.add(rel)
        dst = os.path.join(tree, rel)
        with open(src, "rb") as f:
            data = f.read()
        try:
            with open(dst, "rb") as f:
                if f.read() == data:
                    continue
        except OSError:
            pass
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        # A fresh time stamp, not the source's: the copy is newer than anything built from the
        # old one, so the build sees the change.
        shutil.copyfile(src, dst)
        shutil.copymode(src, dst)
    for dirpath, _, files in os.walk(tree):
        for name in files:
            rel = os.path.relpath(os.path.join(dirpath, name), tree)
            if rel not in keep:
                os.remove(os.path.join(dirpath, name))


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    command, args = argv[1], argv[2:]
    if command == "list":
        mutants = parse(args[0])
        chosen = [find(mutants, i) for i in args[1:]] if args[1:] else mutants
        print("\n".join(m["id"] for m in chosen))
    elif command == "check":
        for m in parse(args[0]):
            mutated_text(m, args[1])
    elif command == "sync":
        sync(args[0], args[1])
    elif command == "describe":
        m = find(parse(args[0]), args[1])
        print(f"{m['file']}: {m['why']}")
    elif command == "apply":
        m = find(parse(args[0]), args[1])
        tree, save = args[2], args[3]
        path, text = mutated_text(m, tree)
        # The original is saved (and recorded) before the file changes: restore can always undo.
        shutil.copy2(path, save + ".file")
        with open(save, "w") as f:
            json.dump({"path": path}, f)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    elif command == "restore":
        tree, save = args
        if os.path.exists(save):
            with open(save) as f:
                path = json.load(f)["path"]
            # Copied, not renamed with its old time stamp: the build must see the file change back.
            shutil.copyfile(save + ".file", path)
            os.remove(save + ".file")
            os.remove(save)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
