#!/usr/bin/python3
"""fuzz_scene_files: mutated scene files and meshes never crash vbe.

Seeded mutations of parameters/default.prm (delete a line, swap two
values, truncate, binary noise, huge / NaN / inf / empty values, repeat a
subsection, a very long line, flip a character) and of a gmsh mesh
(truncate, delete lines, bad numbers, binary noise) are given to
`vbe validate` (and a short `vbe run` for a share of them). Each outcome
must be one of

  * exit 0 (the mutation left a valid scene), with nothing on stderr;
  * exit 2 (bad input) with exactly one stderr line "vbe: error: ...";
  * exit 1 (`vbe run` only: the simulation failed) with one such line;

never a signal (segfault, abort), exit 3 (internal error), another code,
or a hang (60 s). The same seed gives the same mutations, so a failure
prints its seed and case number and the mutated file is kept in the work
folder. --count sets the number of cases (ctest runs 60; the
longer run in bench/fuzz.py runs thousands).
"""

import os
import random
import subprocess
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
MESH = os.path.join(HERE, "tetrahedral_box.msh")
WILD = ["1e308", "-1e308", "1e400", "nan", "NaN", "inf", "-inf", "", "-0",
        "0", "-1", "2147483648", "99999999999999999999", "abc", "1,2,3",
        "; ; ;", "\\", "#", "=", "0x10", "1e-320"]


def mutate_scene(text, rng):
    lines = text.split("\n")
    kind = rng.randrange(9)
    sets = [i for i, l in enumerate(lines) if l.strip().startswith("set ")]
    if kind == 0 and lines:
        del lines[rng.randrange(len(lines))]
    elif kind == 1 and len(sets) > 1:
        a, b = rng.sample(sets, 2)
        va, vb = lines[a].split("=", 1), lines[b].split("=", 1)
        if len(va) == 2 and len(vb) == 2:
            lines[a], lines[b] = va[0] + "=" + vb[1], vb[0] + "=" + va[1]
    elif kind == 2:
        return text[:rng.randrange(len(text) + 1)]
    elif kind == 3:
        at = rng.randrange(len(text) + 1)
        noise = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
        return text[:at] + noise.decode("latin-1") + text[at:]
    elif kind == 4 and sets:
        i = rng.choice(sets)
        lines[i] = lines[i].split("=", 1)[0] + "= " + rng.choice(WILD)
    elif kind == 5:
        starts = [i for i, l in enumerate(lines) if l.startswith("subsection")]
        if starts:
            s = rng.choice(starts)
            e = next((j for j in range(s, len(lines)) if lines[j] == "end"), s)
            lines[e + 1:e + 1] = lines[s:e + 1]
    elif kind == 6:
        lines.insert(rng.randrange(len(lines) + 1),
                     "set Time step = " + "9" * rng.choice((1000, 100000)))
    elif kind == 7 and text:
        at = rng.randrange(len(text))
        return text[:at] + chr(rng.randrange(32, 127)) + text[at + 1:]
    elif kind == 8 and sets:
        i = rng.choice(sets)
        lines[i] = lines[i] + rng.choice((" extra", ",", ";", " = 3"))
    return "\n".join(lines)


def mutate_mesh(text, rng):
    lines = text.split("\n")
    kind = rng.randrange(5)
    if kind == 0:
        return text[:rng.randrange(len(text) + 1)]
    if kind == 1:
        for _ in range(rng.randrange(1, 5)):
            del lines[rng.randrange(len(lines))]
    elif kind == 2:
        i = rng.randrange(len(lines))
        words = lines[i].split()
        if words:
            words[rng.randrange(len(words))] = rng.choice(
                ["-1", "0", "999999999", "nan", "1e400", "x", "4", "15"])
            lines[i] = " ".join(words)
    elif kind == 3:
        at = rng.randrange(len(text))
        noise = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 32)))
        return text[:at] + noise.decode("latin-1") + text[at:]
    else:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
    return "\n".join(lines)


def verdict(result, command):
    code = result.returncode
    # Lines are '\n'-separated (str.splitlines would also split at bytes
    # such as 0x1c-0x1e that a quoted damaged line may carry).
    lines = [l for l in result.stderr.split("\n") if l.strip()]
    if code == 0:
        return None if not lines else "exit 0 but stderr %r" % result.stderr[:300]
    if code == 2 or (code == 1 and command == "run"):
        if len(lines) == 1 and lines[0].startswith("vbe: error: "):
            return None
        return "exit %d with stderr %r (want one 'vbe: error:' line)" % (
            code, result.stderr[:500])
    return "exit %d (%s): %r" % (code, "signal" if code < 0 else "crash",
                                 result.stderr[-500:])


def main():
    parser = sc.parser(__doc__, scene=True)
    parser.add_argument("--count", type=int, default=300)
    parser.add_argument("--seed", type=int, default=2026)
    args = sc.parse(parser)
    c, work = sc.begin("fuzz_scene_files", args)
    text = open(args.scene, encoding="latin-1").read()
    mesh_text = open(MESH, encoding="latin-1").read()
    rng = random.Random(args.seed)
    tally = {}
    for case in range(args.count):
        name = "case%05d" % case
        on_mesh = case % 4 == 3
        scene_text = text
        scene_text = sc.set_entry(scene_text, "Output", "Directory",
                                  os.path.join(work, name + "_out"))
        scene_text = sc.set_entry(scene_text, "Time", "End time", "0.02")
        if on_mesh:
            mesh = sc.write_text(os.path.join(work, name + ".msh"),
                                 mutate_mesh(mesh_text, rng), "latin-1")
            scene_text = sc.set_entry(scene_text, "Mesh", "Source", "file")
            scene_text = sc.set_entry(scene_text, "Mesh", "File", mesh)
            scene_text = sc.set_entry(scene_text, "Boundary conditions",
                                      "Clamped boundary ids", "1")
            scene_text = sc.set_entry(scene_text, "Discretization",
                                      "Finite element degree", "1")
        else:
            scene_text = mutate_scene(scene_text, rng)
        path = sc.write_text(os.path.join(work, name + ".prm"), scene_text,
                             "latin-1")
        command = "run" if case % 10 == 0 else "validate"
        try:
            # Not echoed (hundreds of cases); a damaged file may quote bytes
            # that are not UTF-8.
            result = sc.run([args.vbe, command, path], work, timeout=60,
                            echo=False, errors="replace")
        except subprocess.TimeoutExpired:
            c.check(False, "%s (seed %d): vbe %s hung (> 60 s)"
                    % (name, args.seed, command))
            continue
        problem = verdict(result, command)
        tally[result.returncode] = tally.get(result.returncode, 0) + 1
        if c.check(problem is None, "%s (seed %d, vbe %s %s): %s"
                   % (name, args.seed, command, path, problem)):
            os.remove(path)
            if on_mesh:
                os.remove(os.path.join(work, name + ".msh"))
    print("exit codes over %d cases: %s" % (args.count, dict(sorted(tally.items()))))
    c.finish()


if __name__ == "__main__":
    main()
