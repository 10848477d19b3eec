"""The benchmark problems behind `ry.get_NLP_Problem_names()` and `ry.make_NLP_Problem(name)`.

Each is a Python problem (`dimension`, `bounds`, `types`, `evaluate(x) -> (phi, J)`,
and `getFHessian(x)` where its f term is not linear; Ackley gives none) that `make_NLP_Problem` hands to the native `NLP`,
so the solvers and the `NLP` inspection calls treat it as any other problem.

Rosenbrock, Rastrigin, Himmelblau, Ackley, Box, Wedge and HalfCircle have closed forms;
their values agree with robotic's (tests/python/test_nlp_tools.py): exactly, except
Rastrigin's and Ackley's within 2e-4, whose cosines robotic evaluates at a frequency
1e-5 above 2π.
Where robotic's problem gives no Jacobian (Ackley, Himmelblau), these give the
analytic one. `square` (a rotated quadratic with condition 100) and `LinearProgram` (a
linear cost over random half-planes) have robotic's structure with data of their own,
fixed here. The others (Rugged, Modes and the KOMO scenes IK ... MinimalConvexCore)
raise `NotImplementedError` naming the problem.
"""

from __future__ import annotations

import math

import numpy as np

from ._enums import OT

NAMES = [
    "square",
    "Rugged",
    "Rastrigin",
    "Rosenbrock",
    "Ackley",
    "Himmelblau",
    "Box",
    "Modes",
    "Wedge",
    "HalfCircle",
    "LinearProgram",
    "IK",
    "IKobstacle",
    "IKtorus",
    "PushToReach",
    "StableSphere",
    "SpherePacking",
    "MinimalConvexCore",
]


class _Problem:
    """A 2-D problem within the box [-r, r]²."""

    name = ""
    radius = 2.0
    types: list[OT] = []

    def __init__(self) -> None:
        self.dimension = 2
        self.bounds = np.array([[-self.radius] * 2, [self.radius] * 2])

    def getInitializationSample(self) -> np.ndarray:
        return np.random.uniform(-self.radius, self.radius, self.dimension)

    def evaluate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError


class NLP_Rosenbrock(_Problem):
    """f = 0.01 (1 − x)² + (y − x²)²."""

    types = [OT.f]

    def evaluate(self, x):
        a, b = x
        f = 0.01 * (1 - a) ** 2 + (b - a * a) ** 2
        J = [[-0.02 * (1 - a) - 4 * a * (b - a * a), 2 * (b - a * a)]]
        return np.array([f]), np.array(J)

    def getFHessian(self, x):
        a, b = x
        return np.array([[0.02 - 4 * (b - a * a) + 8 * a * a, -4 * a], [-4 * a, 2.0]])


class NLP_Rastrigin(_Problem):
    """f = Σ xᵢ² + 10 (1 − cos 2πxᵢ)."""

    radius = 5.12
    types = [OT.f]

    def evaluate(self, x):
        x = np.asarray(x, dtype=float)
        w = 2 * math.pi
        f = np.sum(x * x + 10 * (1 - np.cos(w * x)))
        return np.array([f]), (2 * x + 10 * w * np.sin(w * x))[None, :]

    def getFHessian(self, x):
        w = 2 * math.pi
        return np.diag(2 + 10 * w * w * np.cos(w * np.asarray(x, dtype=float)))


class NLP_Himmelblau(_Problem):
    """f = (x² + y − 11)² + (x + y² − 7)²."""

    radius = 5.0
    types = [OT.f]

    def evaluate(self, x):
        a, b = x
        u, v = a * a + b - 11, a + b * b - 7
        return np.array([u * u + v * v]), np.array([[4 * a * u + 2 * v, 2 * u + 4 * b * v]])

    def getFHessian(self, x):
        a, b = x
        u, v = a * a + b - 11, a + b * b - 7
        return np.array([[8 * a * a + 4 * u + 2, 4 * a + 4 * b], [4 * a + 4 * b, 2 + 8 * b * b + 4 * v]])


class NLP_Ackley(_Problem):
    """f = −20 exp(−0.2 √(½ Σ xᵢ²)) − exp(½ Σ cos 2πxᵢ) + e + 20."""

    types = [OT.f]

    def evaluate(self, x):
        x = np.asarray(x, dtype=float)
        w = 2 * math.pi
        r = math.sqrt(0.5 * float(x @ x))
        e1 = math.exp(-0.2 * r)
        e2 = math.exp(0.5 * float(np.sum(np.cos(w * x))))
        f = -20 * e1 - e2 + math.e + 20
        g1 = 2 * e1 * x / r if r > 0 else np.zeros(2)
        return np.array([f]), (g1 + e2 * 0.5 * w * np.sin(w * x))[None, :]


class BoxNLP(_Problem):
    """No cost; |xᵢ| ≤ 1 as 4 inequalities."""

    types = [OT.ineq] * 4

    def evaluate(self, x):
        x = np.asarray(x, dtype=float)
        return np.concatenate([-x - 1, x - 1]), np.vstack([-np.eye(2), np.eye(2)])


class NLP_Wedge(_Problem):
    """f = x + y over the wedge ½x − y ≤ 0.2, −x + ½y ≤ 0.2."""

    types = [OT.f, OT.ineq, OT.ineq]

    def evaluate(self, x):
        a, b = x
        phi = [a + b, 0.5 * a - b - 0.2, -a + 0.5 * b - 0.2]
        return np.array(phi), np.array([[1.0, 1.0], [0.5, -1.0], [-1.0, 0.5]])


class NLP_HalfCircle(_Problem):
    """f = x + y inside the circle of radius ½ and right of x = −0.2."""

    types = [OT.f, OT.ineq, OT.ineq]

    def evaluate(self, x):
        a, b = x
        phi = [a + b, a * a + b * b - 0.25, -a - 0.2]
        return np.array(phi), np.array([[1.0, 1.0], [2 * a, 2 * b], [-1.0, 0.0]])


class NLP_Squared(_Problem):
    """sos: φ = D R (x − c), a quadratic rotated by 0.8 rad with conditioning 1:100
    (robotic's has a random rotation and centre; these are fixed)."""

    types = [OT.sos, OT.sos]
    _A = np.diag([1.0, 10.0]) @ np.array([[math.cos(0.8), -math.sin(0.8)], [math.sin(0.8), math.cos(0.8)]])
    _c = np.array([0.3, -0.4])

    def evaluate(self, x):
        return self._A @ (np.asarray(x, dtype=float) - self._c), self._A.copy()


class NLP_RandomLP(_Problem):
    """f = x + y over 15 half-planes aᵢ·x ≤ bᵢ (fixed data of its own; robotic draws its
    own at random)."""

    types = [OT.f] + [OT.ineq] * 15
    _rng = np.random.default_rng(15)
    _a = _rng.normal(size=(15, 2))
    _b = 0.5 + _rng.uniform(size=15)

    def evaluate(self, x):
        x = np.asarray(x, dtype=float)
        phi = np.concatenate([[x[0] + x[1]], self._a @ x - self._b])
        return phi, np.vstack([[1.0, 1.0], self._a])


# The classes carry robotic's C++ class names, which `report()` prints.
_CLASSES = {
    "square": NLP_Squared,
    "Rastrigin": NLP_Rastrigin,
    "Rosenbrock": NLP_Rosenbrock,
    "Ackley": NLP_Ackley,
    "Himmelblau": NLP_Himmelblau,
    "Box": BoxNLP,
    "Wedge": NLP_Wedge,
    "HalfCircle": NLP_HalfCircle,
    "LinearProgram": NLP_RandomLP,
}


def make(name: str) -> _Problem:
    """The problem object of this name."""
    cls = _CLASSES.get(name)
    if cls is not None:
        return cls()
    if name in NAMES:
        raise NotImplementedError(f"make_NLP_Problem('{name}') is not implemented in robotic_rs (README: not implemented)")
    raise ValueError(f"make_NLP_Problem: unknown problem '{name}' (get_NLP_Problem_names() lists them)")
