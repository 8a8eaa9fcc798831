#!/usr/bin/python3
"""Initial guess of each minimization, previous (x_n) against predictor
(x_n + dt v_n), on the default scene and on a stiff one. Writes
doc/initial_guess.md.

    /usr/bin/python3 bench/initial_guess.py      (after scripts/build)
"""
import os
import tempfile

from vbe_bench import ROOT, machine_note, run, totals

CASES = [
    ("default cantilever (E = 2e6 Pa, dt = 0.01 s, 1.5 s)", []),
    ("stiff cantilever (E = 1e8 Pa, dt = 0.01 s, 1.5 s)",
     ["Materials/Material 0/Young's modulus=1e8"]),
    ("default cantilever, large steps (dt = 0.05 s, 1.5 s)",
     ["Time/Time step=0.05"]),
]


def main():
    scene = os.path.join(ROOT, "parameters", "default.prm")
    lines = ["# Initial guess: previous state or inertial predictor", "",
             "Made by `/usr/bin/python3 bench/initial_guess.py` on "
             f"{machine_note()}, 1 MPI rank, Newton + KLU, relative gradient "
             "tolerance 1e-9. Newton iterations are summed over all steps.", "",
             "| scene | initial guess | steps | Newton its | its / step | "
             "dt halvings | wall s |", "|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        for title, case in CASES:
            for guess in ("previous", "predictor"):
                out = os.path.join(tmp, guess)
                rows, _, rc = run(scene, case + [
                    f"Nonlinear solver/Initial guess={guess}"], out)
                t = totals(rows)
                lines.append(
                    f"| {title} | {guess}{'' if rc == 0 else ' (failed)'} | "
                    f"{t['steps']} | {t['newton']} | "
                    f"{t['newton'] / max(t['steps'], 1):.2f} | {t['retries']} | "
                    f"{t['wall']:.2f} |")
    with open(os.path.join(ROOT, "doc", "initial_guess.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
