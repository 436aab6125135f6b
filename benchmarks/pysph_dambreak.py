"""PySPH's side of the peer case (benchmarks/dambreak.py), set up as a PySPH user would.

The scheme is PySPH's weakly compressible ``WCSPHScheme`` with the settings of
its own 3D dam-break example: the Wendland quintic kernel with h = 1.3 r0,
artificial viscosity alpha = 0.25, the Hughes-Graham wall correction, the EPEC
integrator and the adaptive time step started at 0.25 h / (1.1 c0), with the
speed of sound c0 = 10 V_max, V_max = sqrt(2 g 2a) the free-fall speed from the
column's top (density errors about 1 %). To these it adds water's laminar
viscosity. The walls are three layers of dummy particles outside the tank, on
the fluid's lattice (the kernel's support is 2 h = 2.6 r0). The fluid starts
at the hydrostatic density of the Tait equation, so that the run starts from
rest as scc-sph's does. It runs on the OpenMP threads of OMP_NUM_THREADS.

PySPH is an optional benchmark dependency (``pip install -e '.[peer]'``);
nothing else imports this module.
"""
import tempfile
import time

import numpy as np
from compyle.config import get_config
from pysph.base.kernels import WendlandQuintic
from pysph.base.utils import get_particle_array_wcsph
from pysph.solver.application import Application
from pysph.sph.integrator import EPECIntegrator
from pysph.sph.scheme import WCSPHScheme

from benchmarks import dambreak as case
from solver.core.geometry import lattice

HDX = 1.3  # h / r0
ALPHA = 0.25  # artificial viscosity
GAMMA = 7.0  # Tait exponent
LAYERS = 3  # dummy layers


class DamBreak(Application):
    """The case as a PySPH application; ``times`` and ``fronts`` hold T and Z after each step."""

    def __init__(self, cells, t_end, output_dir):
        self.t_end = t_end
        self.dx = case.spacing(cells)
        self.c0 = 10.0 * np.sqrt(2.0 * case.GRAVITY * 2.0 * case.A)
        self.times, self.fronts = [], []
        self.started = self.finished = None
        super().__init__(output_dir=output_dir)

    def create_scheme(self):
        return WCSPHScheme(["fluid"], ["boundary"], dim=3, rho0=case.DENSITY, c0=self.c0, h0=HDX * self.dx, hdx=HDX,
                           gamma=GAMMA, gz=-case.GRAVITY, alpha=ALPHA, beta=0.0, nu=case.VISCOSITY / case.DENSITY,
                           hg_correction=True)

    def configure_scheme(self):
        h0 = HDX * self.dx
        self.scheme.configure_solver(kernel=WendlandQuintic(dim=3), integrator_cls=EPECIntegrator,
                                     tf=self.t_end * case.time_scale(), dt=0.25 * h0 / (1.1 * self.c0),
                                     adaptive_timestep=True, n_damp=50, pfreq=10**9)

    def create_particles(self):
        dx, rho0 = self.dx, case.DENSITY
        (flo, fhi), (tlo, thi) = case.fluid_box(), case.tank_box()
        fluid = lattice(flo, fhi, dx)
        depth = LAYERS * dx
        shell = lattice(np.subtract(tlo, depth), np.add(thi, [depth, depth, 0.0]), dx)
        inside = np.all(shell[:, :2] > tlo[:2], axis=1) & np.all(shell[:, :2] < thi[:2], axis=1) & (shell[:, 2] > tlo[2])
        wall = shell[~inside]
        # hydrostatic start: p = rho0 g (H - z), rho from the Tait equation p = B ((rho / rho0)^gamma - 1)
        b = self.c0**2 * rho0 / GAMMA
        rho = rho0 * (1.0 + rho0 * case.GRAVITY * (fhi[2] - fluid[:, 2]) / b) ** (1.0 / GAMMA)
        arrays = []
        for name, pts, density in (("fluid", fluid, rho), ("boundary", wall, np.full(len(wall), rho0))):
            arrays.append(get_particle_array_wcsph(name=name, x=pts[:, 0], y=pts[:, 1], z=pts[:, 2], rho=density,
                                                   m=rho0 * dx**3, h=HDX * dx))
        self.scheme.setup_properties(arrays)
        return arrays

    def _sample(self, solver):
        self.times.append(solver.t / case.time_scale())
        self.fronts.append(float(self.particles[0].x.max()) / case.A)

    def pre_step(self, solver):
        if self.started is None:
            self.started = time.perf_counter()
            self._sample(solver)

    def post_step(self, solver):
        self.finished = time.perf_counter()
        self._sample(solver)


def run_pysph(cells, t_end=case.T_END, max_steps=None, progress=False):
    """Run the case in PySPH; returns the record of dambreak.record (the wall time of the steps only, not the code generation).

    ``progress``: PySPH's own progress bar on stdout.
    """
    get_config().use_openmp = True  # PySPH's generated loops on the OpenMP threads
    with tempfile.TemporaryDirectory() as out:
        app = DamBreak(cells, t_end, out)
        argv = ["--disable-output"] + ([] if progress else ["-q"]) + (["--max-steps", str(max_steps)] if max_steps else [])
        app.run(argv)
    fluid, wall = (len(pa.x) for pa in app.particles)
    return case.record("PySPH", cells, app.times, app.fronts, app.finished - app.started, len(app.times) - 1, fluid, wall,
                       {"scheme": "WCSPHScheme", "c0_m_s": float(app.c0)})
