"""Robustness of the funnel guarantee (docs/robustness.md): step x coupling x plant variant for both
controller profiles, and a Monte-Carlo over plant parameters. Every verdict is on the plant's TRUE
object pose against the funnel (9) as the paper defines it (without the saturation relaxation).

Runs go through a process pool (`--jobs`); each worker runs the real FMUs through `master.run`.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from . import analysis
from .master import run
from .overrides import NO_OVERRIDES, Overrides
from .recording import Result
from .scenarios import Scenario
from .variables import model_variables

PROFILES = {0: "sampled-data (default)", 1: "paper"}
SIDES = ("left", "right")
SCALED = (*(f"friction.{kind}[{k}]" for kind in ("coulomb", "viscous") for k in (1, 2, 3)), "grasp.k_lin", "grasp.k_rot",
          "object.mass", "object.inertia",
          *(f"{side}.link{n}.{p}" for side in SIDES for n in (1, 2, 3) for p in ("mass", "inertia")))
"""Plant parameters the variants scale."""


@cache
def nominal_plant() -> dict[str, float]:
    """The plant FMU's start values of the scaled parameters."""
    start = model_variables("plant").start_values()
    return {name: float(start[name]) for name in SCALED}


def plant_overrides(coulomb: float = 1.0, viscous: float = 1.0, grasp: float = 1.0, mass: float = 0.1,
                    links: tuple[float, float] = (1.0, 1.0)) -> dict[str, float]:
    """Plant parameters for friction factors, a grasp-stiffness factor (translational and rotational),
    an object mass (kg; its inertia scales with it) and a factor on every link mass and inertia per arm."""
    nominal = nominal_plant()
    factor = {"friction.coulomb": coulomb, "friction.viscous": viscous, "grasp": grasp,
              "object": mass / nominal["object.mass"], **dict(zip(SIDES, links))}
    return {name: value * next(f for prefix, f in factor.items() if name.startswith(prefix))
            for name, value in nominal.items()}


VARIANTS = {
    "nominal": {},
    "Coulomb x3": {"coulomb": 3.0},
    "grasp x0.5": {"grasp": 0.5},
    "Coulomb x3, grasp x0.5": {"coulomb": 3.0, "grasp": 0.5},
    "links x0.7": {"links": (0.7, 0.7)},
    "links x1.3": {"links": (1.3, 1.3)},
    "object 0.5 kg": {"mass": 0.5},
}
"""Plant variants of the table, as arguments of `plant_overrides`."""


@dataclass(frozen=True)
class Case:
    profile: int
    step: float
    coupling: str
    plant: str
    plant_params: dict[str, float]
    pose_source: int = 0
    duration: float = 20.0
    base: Overrides = NO_OVERRIDES
    """The `--set` values the case's own settings are applied on top of."""

    def scenario(self) -> Scenario:
        return self.base.apply(Scenario(name=f"robust_{self.plant}", step=self.step, duration=self.duration, coupling=self.coupling,
                        controller_params={"profile": self.profile, "pose.source": self.pose_source},
                        plant_params=self.plant_params))


@dataclass(frozen=True)
class Verdict:
    case: Case
    max_ratio: np.ndarray  # true pose against (9), per axis
    max_ratio_controller: np.ndarray  # the controller's own xi (relaxed bounds)
    saturated_after_2s: float  # fraction of steps after 2 s with some torque saturated
    relaxed: float  # largest funnel relaxation over the nominal half-width
    roughness: float = np.inf  # analysis.torque_roughness, N.m/s^2
    force_rms_y: float = np.inf  # RMS of f_1 - f_d1 on y over the last 5 s, N
    error: str = ""

    @property
    def held(self) -> bool:
        return not self.error and bool(self.max_ratio.max() < 1.0)


def torque_smoothness(r: Result) -> tuple[float, float]:
    """(fraction of steps after analysis.ROUGHNESS_AFTER with some saturated torque, analysis.torque_roughness)."""
    late = r.time >= analysis.ROUGHNESS_AFTER
    sat = np.logical_or(r["controller.left.saturated"], r["controller.right.saturated"])[late].mean()
    return float(sat), analysis.torque_roughness(r)


def evaluate(case: Case) -> Verdict:
    """Run one case on the FMUs; a run the FMUs refuse or that diverges counts as not held."""
    try:
        r = run(case.scenario())
    except Exception as err:  # noqa: BLE001 - a failed run is a result of the table
        return Verdict(case, np.full(3, np.inf), np.full(3, np.inf), 1.0, np.inf, error=str(err).splitlines()[0][:120])
    s = analysis.summarize(r)
    sat, rough = torque_smoothness(r)
    _, upper = analysis.funnel(r)
    relax = (r.stack("controller.funnel.relaxation[{}]") / upper).max()
    return Verdict(case, s.max_ratio, s.max_ratio_controller, sat, float(relax), rough, float(s.force_rms[1]))


def evaluate_all(cases: Sequence[Case], jobs: int) -> list[Verdict]:
    if jobs <= 1:
        return [evaluate(c) for c in cases]
    with ProcessPoolExecutor(jobs) as pool:
        return list(pool.map(evaluate, cases, chunksize=1))


def table_cases(steps_ms: Sequence[float], duration: float, base: Overrides = NO_OVERRIDES) -> list[Case]:
    return [Case(profile, step * 1e-3, coupling, name, plant_overrides(**variant), duration=duration, base=base)
            for profile in PROFILES for coupling in ("gauss-seidel", "jacobi") for step in steps_ms
            for name, variant in VARIANTS.items()]


def table(verdicts: Sequence[Verdict]) -> str:
    headers = ["profile", "coupling", "step (ms)", "plant", "max abs(e)/bound x / y / theta (true pose)", "held",
               "torque roughness (N.m/s^2)", "f_1 - f_d1 RMS on y (N)", "saturated after 2 s", "relaxation / bound"]
    rows = []
    for v in verdicts:
        c = v.case
        ratio = v.error or " / ".join(f"{x:.3f}" for x in v.max_ratio)
        rows.append([c.profile, c.coupling, f"{c.step * 1e3:g}", c.plant, ratio, "yes" if v.held else "**no**",
                     f"{v.roughness:.3g}", f"{v.force_rms_y:.3f}", f"{v.saturated_after_2s:.1%}", f"{v.relaxed:.3f}"])
    return analysis.markdown(headers, rows)


@dataclass(frozen=True)
class Draw:
    coulomb: float
    viscous: float
    grasp: float
    mass: float
    links: tuple[float, float]

    def label(self) -> str:
        return (f"links x{self.links[0]:.2f} / x{self.links[1]:.2f}, object {self.mass:.3f} kg, "
                f"Coulomb x{self.coulomb:.2f}, viscous x{self.viscous:.2f}, grasp x{self.grasp:.2f}")


def draws(n: int, seed: int) -> list[Draw]:
    """Uniform draws over the ranges of docs/robustness.md: link masses and inertias x0.7-1.3 per arm,
    object 0.05-0.5 kg, Coulomb and viscous friction x0-3, grasp stiffness x0.5-2 (log-uniform)."""
    rng = np.random.default_rng(seed)
    return [Draw(float(rng.uniform(0, 3)), float(rng.uniform(0, 3)), float(np.exp(rng.uniform(np.log(0.5), np.log(2)))),
                 float(rng.uniform(0.05, 0.5)), (float(rng.uniform(0.7, 1.3)), float(rng.uniform(0.7, 1.3))))
            for _ in range(n)]


def monte_carlo(n: int, seed: int, settings: Sequence[tuple[int, float, str]], duration: float, jobs: int,
                base: Overrides = NO_OVERRIDES) -> str:
    """Fraction held, worst ratio and worst draw per (profile, step, coupling) setting."""
    ds = draws(n, seed)
    cases = [Case(profile, step, coupling, d.label(), plant_overrides(d.coulomb, d.viscous, d.grasp, d.mass, d.links),
                  duration=duration, base=base) for profile, step, coupling in settings for d in ds]
    verdicts = evaluate_all(cases, jobs)
    rows = []
    for i, (profile, step, coupling) in enumerate(settings):
        vs = verdicts[i * n:(i + 1) * n]
        worst = max(vs, key=lambda v: v.max_ratio.max())
        rows.append([profile, coupling, f"{step * 1e3:g}", f"{sum(v.held for v in vs)}/{n}",
                     f"{worst.max_ratio.max():.3f}", worst.case.plant])
    return analysis.markdown(["profile", "coupling", "step (ms)", "held", "worst max abs(e)/bound", "worst draw"], rows)


MC_SETTINGS = ("0,1,gauss-seidel", "0,2,gauss-seidel", "0,1,jacobi", "1,1,gauss-seidel")
"""Monte-Carlo settings "profile,step in ms,coupling"."""


def parse_setting(text: str) -> tuple[int, float, str]:
    profile, step_ms, coupling = text.split(",")
    return int(profile), float(step_ms) * 1e-3, coupling


def main(steps_ms: Sequence[float], duration: float, draws_n: int, seed: int, jobs: int, out: Path,
         mc_settings: Sequence[str] = MC_SETTINGS, table_too: bool = True, base: Overrides = NO_OVERRIDES) -> str:
    out.mkdir(parents=True, exist_ok=True)
    text = f"# Robustness of the funnel ({duration:g} s circle, true object pose against eq. (9))\n\n"
    if table_too:
        text += table(evaluate_all(table_cases(steps_ms, duration, base), jobs)) + "\n"
        (out / "robustness.md").write_text(text)
    if draws_n:
        settings = [parse_setting(s) for s in mc_settings]
        text += f"\n## Monte-Carlo, {draws_n} draws (seed {seed})\n\n" + monte_carlo(draws_n, seed, settings, duration, jobs, base) + "\n"
        (out / ("robustness.md" if table_too else "monte_carlo.md")).write_text(text)
    return text
