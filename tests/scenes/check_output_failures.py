#!/usr/bin/python3
"""output_disk_full[_np2]: a file that cannot be written stops the run
cleanly, on every rank.

The output folder holds statistics.csv (or probes.csv) as a link to
/dev/full, where every write fails with ENOSPC, as on a full disk. `vbe
run` must exit 1 with exactly one stderr line naming the file, within 60 s
(no rank left waiting in a collective call: the verdict of the writing
rank is shared), and leave no temporary file behind. With --mpiexec the
same runs on 2 ranks.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

SCENE = """subsection Mesh
  set Generator arguments = 4, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true
end
subsection Time
  set End time = 0.03
end
subsection Output
  set Quiet = true
end
"""


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--mpiexec")
    args = sc.parse(parser)
    c, work = sc.begin("output_disk_full", args)
    scene = sc.write_text(os.path.join(work, "scene.prm"), SCENE)
    for name in ("statistics.csv", "probes.csv"):
        out = os.path.join(work, name.split(".")[0])
        os.makedirs(out)
        os.symlink("/dev/full", os.path.join(out, name))
        command = sc.on_ranks(sc.vbe_command(args.vbe, "run", scene, [
            "Output/Directory=" + out]), 2 if args.mpiexec else 1, args.mpiexec)
        try:
            result = sc.run(command, cwd=work, timeout=60)
        except Exception as e:  # a hang: subprocess.TimeoutExpired
            c.check(False, "%s on /dev/full: %s" % (name, e))
            continue
        lines = result.stderr.splitlines()
        if args.mpiexec:
            lines = sc.before_banner(lines)
        c.check(result.returncode == 1, "%s on /dev/full: exit %d, expected 1"
                % (name, result.returncode))
        c.check(len(lines) == 1 and lines[0].startswith("vbe: error: cannot write")
                and name in lines[0],
                "%s on /dev/full: stderr %r" % (name, result.stderr))
        stray = [f for f in os.listdir(out) if f.endswith(".tmp")]
        c.check(not stray, "temporary files left: %r" % stray)
    c.finish()


if __name__ == "__main__":
    main()
