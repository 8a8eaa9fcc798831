#!/usr/bin/python3
"""mumps_clean_exit: a MUMPS run ends without touching freed memory.

Amesos_Mumps' destructor reads the matrix it factorized (Comm() through its
linear problem). When the Newton minimizer destroyed its Hessian before its
linear solver, that read hit freed memory: harmless while the allocator kept
the pages, a SIGSEGV at exit once the matrix was large enough to live in
its own mmap'ed pages (a 70k-dof, 3-step run). The crash depends on the
allocator, the use after free does not, so this test asks valgrind's
memcheck, on the coarse default cantilever (8 x 1 x 1 Q2, 459 dofs, 2 steps
of dt = 0.01 s), with the MUMPS direct solver:

  * valgrind reports no invalid read or write (memcheck's error count is 0,
    enforced with --error-exitcode) and vbe exits 0;
  * without valgrind, a 3-step run exits 0 as well.
"""

import os
import shutil
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

COARSE = ["Mesh/Generator arguments=8, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true",
          "Linear solver/Solver=mumps"]
VALGRIND_ERROR = 42


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("mumps_clean_exit", args)
    common.run_vbe(c, args.vbe, args.scene, work, "native",
                   COARSE + ["Time/End time=0.03"])
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        c.fatal("valgrind is not installed (scripts/setup installs it)")
    command = [valgrind, "--error-exitcode=%d" % VALGRIND_ERROR,
               "--errors-for-leak-kinds=none"] + sc.vbe_command(
        args.vbe, "run", args.scene, COARSE + ["Time/End time=0.02"] +
        sc.output_sets(os.path.join(work, "valgrind"), interval=None))
    result = sc.run(command, cwd=work, timeout=600)
    invalid = [line for line in result.stderr.splitlines()
               if "Invalid read" in line or "Invalid write" in line]
    c.check(result.returncode == 0,
            "under valgrind vbe exited with %d (%d means memcheck found "
            "errors)\n%s" % (result.returncode, VALGRIND_ERROR,
                             result.stderr[-4000:]))
    c.check(not invalid, "memcheck: %d invalid accesses, first: %s"
            % (len(invalid), invalid[:1]))
    c.finish()


if __name__ == "__main__":
    main()
