#!/usr/bin/python3
"""Shallow-arch theory of the snap-through scene (parameters/shallow_arch.prm),
independent of vbe: an Euler-Bernoulli beam on the parabola
w0(x) = 4 e x (L - x) / L^2, clamped at both ends, whose axial force is
that of its mid-surface's shortening (Marguerre's shallow-shell
kinematics):

    Pi(w) = E'I/2 int (w'' - w0'')^2 + E'A/(2L) s(w)^2 + q int (w - w0),
    s(w)  = int (w0'^2 - w'^2) / 2     (shortening; P = E'A s / L > 0 in
                                        compression),

with E' = E / (1 - nu^2) (plane strain) and q a downward load per length.
w - w0 is expanded in x^2 (L - x)^2 P_j(2x/L - 1), j < 16 (clamped at both
ends by construction; even j symmetric, odd j antisymmetric about L/2),
integrated by 200-point Gauss-Legendre. The equilibrium path is traced
under crown-deflection control (the load q a multiplier), which passes the
limit point; the limit point is the maximum of q along it (a parabola
through the three highest samples). Along the path the Hessian's smallest
eigenvalue on the antisymmetric coefficients is reported, so that one
sees whether an asymmetric bifurcation comes first (it does not for
e = 6 r: doc/stability.md).

Run as a script it prints the limit load for the scene and its
convergence in the number of basis functions.
"""

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial import legendre


def _basis(L, terms, x):
    """Values, first and second derivatives of the basis at x."""
    bubble = Polynomial([0, 0, 1]) * Polynomial([L, -1]) ** 2
    xi = Polynomial([-1, 2 / L])
    rows = ([], [], [])
    for j in range(terms):
        c = np.zeros(j + 1)
        c[j] = 1
        b = bubble * Polynomial(legendre.leg2poly(c))(xi)
        for k, row in enumerate(rows):
            row.append(b.deriv(k)(x) if k else b(x))
    return [np.array(r) for r in rows]


class ShallowArch:
    def __init__(self, L, rise, thickness, E, nu, terms=16, points=200):
        self.E_A = E / (1 - nu ** 2) * thickness
        self.E_I = E / (1 - nu ** 2) * thickness ** 3 / 12
        self.L, self.rise, self.terms = L, rise, terms
        xg, wg = legendre.leggauss(points)
        x, w = (xg + 1) * L / 2, wg * L / 2
        N, N1, N2 = _basis(L, terms, x)
        w0_slope = 4 * rise * (L - 2 * x) / L ** 2
        self.load = N @ w
        self.bending = self.E_I * (N2 * w) @ N2.T
        self.slopes = (N1 * w) @ N1.T
        self.coupling = (N1 * w) @ w0_slope
        self.crown = _basis(L, terms, np.array([L / 2]))[0][:, 0]

    def axial_force(self, a):
        """P = E'A s / L, compressive positive."""
        return self.E_A / self.L * -(self.coupling @ a
                                     + 0.5 * a @ self.slopes @ a)

    def gradient_hessian(self, a):
        s = -(self.coupling @ a + 0.5 * a @ self.slopes @ a)
        ds = -(self.coupling + self.slopes @ a)
        k = self.E_A / self.L
        return (self.bending @ a + k * s * ds,
                self.bending + k * (np.outer(ds, ds) - s * self.slopes))

    def trace(self, max_deflection, samples):
        """[(crown deflection, q, P, smallest symmetric and antisymmetric
        Hessian eigenvalues)] at crown deflections 0 < d <= max."""
        n = self.terms
        a, q, path = np.zeros(n), 0.0, []
        for d in np.linspace(0, max_deflection, samples + 1)[1:]:
            for _ in range(50):
                g, H = self.gradient_hessian(a)
                residual = np.concatenate([g + q * self.load,
                                           [self.crown @ a + d]])
                jacobian = np.block([[H, self.load[:, None]],
                                     [self.crown[None, :], np.zeros((1, 1))]])
                step = np.linalg.solve(jacobian, -residual)
                a += step[:n]
                q += step[n]
                if np.abs(step).max() <= 1e-15 * (1 + abs(q)):
                    break
            _, H = self.gradient_hessian(a)
            path.append((d, q, self.axial_force(a),
                         np.linalg.eigvalsh(H[0::2, 0::2])[0],
                         np.linalg.eigvalsh(H[1::2, 1::2])[0]))
        return path

    def limit_point(self, samples=2000):
        """(q*, crown deflection at q*, P at q*, the smallest antisymmetric
        eigenvalue up to q* relative to its unloaded value)."""
        path = self.trace(self.rise, samples)
        q = [p[1] for p in path]
        i = int(np.argmax(q))
        if i == 0 or i == len(q) - 1:
            raise RuntimeError("no limit point within one rise")
        d = [p[0] for p in path[i - 1:i + 2]]
        c = np.polyfit(d, q[i - 1:i + 2], 2)
        d_star = -c[1] / (2 * c[0])
        return (np.polyval(c, d_star), d_star, path[i][2],
                min(p[4] for p in path[:i + 1]) / path[0][4])


def scene_arch(terms=16):
    """The arch of parameters/shallow_arch.prm."""
    t = 0.01
    return ShallowArch(1.0, 6 * t / np.sqrt(12), t, 1e7, 0.3, terms)


if __name__ == "__main__":
    for terms in (8, 12, 16, 20):
        q, d, P, asym = scene_arch(terms).limit_point()
        arch = scene_arch(terms)
        print("terms %2d: q* = %.6f N/m at crown deflection %.6f m "
              "(%.4f e); P = %.4f P_s (clamped symmetric buckling load "
              "4 pi^2 E'I / L^2); antisymmetric eigenvalue >= %.3f of "
              "its unloaded value"
              % (terms, q, d, d / arch.rise,
                 P / (4 * np.pi ** 2 * arch.E_I), asym))
