"""The explicit cycle: the one place that orders a step (radioss_sph_inout.md 2.3, 3.12,
radioss_walls_outputs.md sec. 0), and the ``radsph run`` entry point.

One cycle, from t^n to t^{n+1}:

 1. DT1 = DT2 of the previous cycle.
 2. Inlets: zone velocities, flux accumulation, injection (``InOutSet.begin_cycle``).
 3. Re-sort test and neighbour search (forced at t = 0 and after an injection),
    ghost particles of /SPHBCS planes, true-neighbour classification.
 4. Outlets, frontiers, control sections: zones, crossings, deactivation.
 5. Kernel correction.
 6. Density (continuity), then the outlet density copy.
 7. Material law and EOS, then the outlet / frontier pressure; ghost stresses mirrored.
 8. Internal forces (+ meshed-wall contact forces); with /SPH/SHIFT (a radsph
    extension) the shift of each particle from the same configuration.
 9. Smoothing-length update; new time step DT2, DT12 = (DT1 + DT2)/2.
10. Conservative smoothing (on forces), a = F/m.
11. Gravity, /BCS, /IMPVEL, /RWALL, rigid bodies.
12. Inlet/outlet velocity imposition, once, after the loads and walls, so that the
    imposed inlet velocity is the end-of-cycle velocity (decisions.md 2).
13. Flux filter, energies, accounting, outputs at t^n.
14. t += DT2, v += a DT12, x += v DT2.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from radsph.errors import EXIT_INTERNAL, EXIT_OK, EXIT_SOLVER_STOP, SolverStop
from radsph.model import Model
from radsph.physics.integration import (
    acceleration_from_force,
    first_non_finite,
    kinetic_energy_mid,
    leapfrog,
    nodal_acceleration,
    non_finite_rows,
    power_of,
    state_is_finite,
)
from radsph.physics.shifting import apply_shift
from radsph.state import NodeState, ParticleState


@dataclass
class EnergyBalance:
    """Energies as the Radioss listing prints them [work energy units]."""

    internal: float = 0.0
    kinetic: float = 0.0
    external_work: float = 0.0
    total: float = 0.0
    e0: float = 0.0
    error: float = 0.0  # E / (E0 + Wext) - 1
    total_mass: float = 0.0
    mass_error: float = 0.0


@dataclass
class RunResult:
    """What ``radsph.run`` returns: status, final state and time histories."""

    status: int
    reason: str
    model: Model
    state: ParticleState
    nodes: NodeState
    out_dir: Path
    th: dict[str, np.ndarray] = field(default_factory=dict)
    cycles: int = 0
    time: float = 0.0
    wall_time: float = 0.0
    n_particles: int = 0

    @property
    def particle_steps_per_second(self) -> float:
        return self.n_particles * self.cycles / max(self.wall_time, 1e-12)


def reserve_time_step(state: ParticleState, dtfac: float) -> tuple[float, int]:
    """Step of the particles an inlet would inject (no active particle yet).

    dt = DTFAC h_new / (q + sqrt(q^2 + c^2)), q = qb c + 2 nu / h_new (mu_max = 0),
    with the reference sound speed of the part's material (radioss_sph_inout.md 2.12).
    """
    parts, mats = state.parts, state.materials
    if state.n == 0 or parts is None:
        return np.inf, -1
    p = state.part
    h = parts.h_new[p]
    c = np.sqrt(np.abs(mats.eos[parts.mat[p], 1]) / mats.rho_ref[parts.mat[p]])
    q = parts.qb[p] * c + 2.0 * mats.nu_visc[parts.mat[p]] / h
    dt = dtfac * h / (q + np.sqrt(q * q + c * c))
    row = int(np.argmin(dt))
    return float(dt[row]), row


@dataclass
class Walls:
    """The walls of a run, for the outputs: /RWALL, /INTER/TYPE7 and /RBODY (reactions)."""

    rwalls: list
    contacts: list
    rbodies: list


class Simulation:
    """A model and its state, advanced cycle by cycle in Radioss order."""

    def __init__(self, model: Model, out_dir: str | Path | None = None,
                 write_outputs: bool = True, quiet: bool = True):
        from radsph.boundaries.inout import InOutSet
        from radsph.boundaries.walls.bcs import build_fixed_directions
        from radsph.boundaries.walls.contact7 import build_contacts
        from radsph.boundaries.walls.impvel import build_imposed_velocities
        from radsph.boundaries.walls.rbody import build_rigid_bodies, deactivated_shells
        from radsph.boundaries.walls.rwall import build_rigid_walls
        from radsph.boundaries.walls.shell_dt import shell_time_step
        from radsph.loads import build_gravities
        from radsph.physics.backend import CpuBackend
        from radsph.physics.ghosts import SymmetryPlanes
        from radsph.resources import give_back_freed_arrays
        from radsph.state_builder import build_state

        give_back_freed_arrays()    # resident memory = memory in use, at every re-sort
        self.model = model
        self.state, self.nodes = build_state(model)
        self.planes = SymmetryPlanes.from_sphbcs(model.sphbcs)
        self.backend = CpuBackend(self.state, model.sphglo, self.planes)
        self.inout = InOutSet(model, self.state, self.nodes)
        model.warnings.extend(self.inout.warnings)
        self.gravities = build_gravities(model)
        self.fixed = build_fixed_directions(model)
        self.impvels = build_imposed_velocities(model)
        self.rwalls = build_rigid_walls(model)
        self.rbodies = build_rigid_bodies(model, self.nodes, self.state)
        self.contacts = build_contacts(model, self.state, self.nodes)
        self.shell_dt = shell_time_step(
            model, self.nodes.x, exclude=deactivated_shells(model, self.rbodies))
        self.walls = Walls(self.rwalls, self.contacts, self.rbodies)
        # /ANIM/VECT/CONT: the wall force on each particle (SPHBCS normal part, TYPE7
        # contact, RWALL), computed only when a frame will show it
        self.backend.wall_contact = "CONT" in [k.strip().upper() for k in model.engine.anim_vect]
        # nodes that are not particles (walls, surfaces, rigid-body main nodes): the only
        # rows of the node arrays the cycle works on (a particle moves in self.state)
        self.other_nodes = np.flatnonzero(self.nodes.particle_row < 0)
        # nodes that are not particles move only when something drives them
        self.nodes_move = bool(self.impvels or self.rbodies or self.contacts
                               or np.any(self.nodes.v != 0.0))
        for item in self.contacts + self.rbodies:
            model.warnings.extend(getattr(item, "warnings", []))
        self.time = 0.0
        self.cycle = 0
        self.dt = 0.0
        self.dt1 = 0.0
        self.dt_kind = "SPCEL"
        self.dt_id = 0
        self.energy = EnergyBalance()
        self.accounting = self.inout.accounting(self.state)
        self.work_loads = 0.0  # gravity, /IMPVEL, /RWALL work
        # impulse of the fluid on each /SPHBCS plane, sum of F^n DT12 [M L T^-1], and the
        # time it covers (the time histories give its mean force over each interval)
        self.wall_impulse = np.zeros((self.planes.n, 3))
        self.wall_impulse_time = 0.0
        eng = model.engine
        self.dtfac = eng.sph_DTFAC if eng.sph_DTFAC > 0 else (eng.DTFAC or 0.9)
        self.dtmin = eng.sph_DTMIN if eng.sph_DTMIN > 0 else eng.DTMIN
        self.m_initial = float(np.sum(self.state.mass[self.state.active == 1]))
        self.n_total = self.state.n
        self.timers: dict[str, float] = {}
        # /SPH/SHIFT (radsph extension): the shift of each step is kept per row for the
        # crossing counts of the next cycle
        self.shift_coef = model.sph_shift.A if model.sph_shift is not None else 0.0
        if self.shift_coef > 0.0:
            self.state.shift = np.zeros((self.state.n, 3))
        self.outputs = None
        self._outputs_started = False
        if write_outputs:
            from radsph.output import Outputs

            deck = Path(model.path)
            root = deck.stem[:-5] if deck.stem.endswith("_0000") else deck.stem
            self.out_dir = Path(out_dir) if out_dir else deck.parent
            self.out_dir.mkdir(parents=True, exist_ok=True)
            self.outputs = Outputs(model, self.out_dir, root, quiet=quiet)
        else:
            self.out_dir = Path(out_dir) if out_dir else Path(model.path).parent

    # ------------------------------------------------------------------ one cycle

    def _timed(self, name: str, t0: float) -> float:
        t1 = wallclock.perf_counter()
        self.timers[name] = self.timers.get(name, 0.0) + (t1 - t0)
        return t1

    def step(self) -> None:
        """Advance one cycle from t^n to t^{n+1} (module docstring, steps 1-14)."""
        s, nodes, be, io = self.state, self.nodes, self.backend, self.inout
        t = self.time
        dt1 = self.dt1
        tic = wallclock.perf_counter()

        injected = io.begin_cycle(s, nodes, t, dt1)
        tic = self._timed("inout", tic)
        if self.cycle == 0 or injected or be.need_resort(s):
            be.resort(s)
            self._refresh_node_rows()
        else:
            be.update_ghosts(s)
        be.classify(s)
        tic = self._timed("neighbours", tic)
        io.after_neighbours(s, nodes, t, dt1)
        tic = self._timed("inout", tic)
        be.correction(s)
        tic = self._timed("correction", tic)
        be.density(s, dt1)
        io.after_density(s, dt1)
        tic = self._timed("density", tic)
        be.material(s, dt1)
        io.after_material(s, t, dt1)
        be.body_force = self._gravity_at(t)
        be.mirror_ghost_stress(s)
        tic = self._timed("material", tic)
        be.forces(s)
        if self.shift_coef > 0.0:
            be.shift(s, self.shift_coef)
        be.smoothing_length(s, dt1)
        tic = self._timed("forces", tic)
        nodes.a[self.other_nodes] = 0.0
        for contact in self.contacts:  # meshed walls: forces before a = F/m
            contact.compute_forces(s, nodes, t, dt1)
            if be.wall_contact:
                contact.add_contact_forces(be.contact_force)
        for body in self.rbodies:
            body.gather_forces(nodes, s)
        tic = self._timed("walls", tic)

        dt2, row = be.time_step(s, self.dtfac)
        if row < 0:  # no active particle yet (an inlet fills an empty domain)
            dt2, row = reserve_time_step(s, self.dtfac)
        self.dt_kind, self.dt_id = "SPCEL", int(s.node_id[row]) if row >= 0 else 0
        for contact in self.contacts:
            if contact.time_step() < dt2:
                dt2, self.dt_kind, self.dt_id = contact.time_step(), "INTER", contact.inter_id
        if self.shell_dt.dt < dt2:
            dt2, self.dt_kind, self.dt_id = self.shell_dt.dt, "SHELL", self.shell_dt.elem_id
            if self.cycle == 0 and self.shell_dt.warning:
                self.model.warnings.append(self.shell_dt.warning)
        if not np.isfinite(dt2) or dt2 <= 0:
            raise SolverStop("no valid time step (NaN or zero)", t, self.cycle,
                             [f"particle ID {self.dt_id}"])
        if dt2 <= self.dtmin:
            raise SolverStop(f"TIME STEP {dt2:.4g} LESS OR EQUAL DTMIN {self.dtmin:.4g}"
                             f" FOR SPH PARTICLE ID={self.dt_id}", t, self.cycle)
        dt12 = 0.5 * (dt1 + dt2)
        self.wall_impulse += be.wall_force * dt12
        self.wall_impulse_time += dt12
        be.conservative_smoothing(s, dt12)
        acceleration_from_force(s.a, s.mass, s.active)
        nodal_acceleration(nodes.a, nodes.mass, self.other_nodes)
        tic = self._timed("forces", tic)

        self._kinematics(t, dt1, dt2, dt12)
        tic = self._timed("kinematics", tic)
        io.impose_velocity(s, t, dt2, dt12)
        io.measure(s, dt2)
        tic = self._timed("inout", tic)

        self.dt = dt2
        self._balance(dt1)
        if self.outputs is not None:
            if self._outputs_started:
                self.outputs.after_cycle(self)
            else:  # the t^n record of the first cycle: listing, TH and frame at t = 0
                self.outputs.start(self)
                self._outputs_started = True
        tic = self._timed("output", tic)

        # integration
        leapfrog(s.x, s.v, s.a, s.active, dt12, dt2)
        if self.shift_coef > 0.0:
            apply_shift(s.x, s.v, s.shift, be.shift_dv, s.active)
        if self.nodes_move:
            moving = self.other_nodes
            nodes.v[moving] += nodes.a[moving] * dt12
            nodes.x[moving] += nodes.v[moving] * dt2
        if self.gravities:  # gravity work over the step, with v^{n+1/2}
            self.work_loads += power_of(s.v, s.mass, s.active, self._gravity_now) * dt2
        self.dt1 = dt2
        self.time = t + dt2
        self.cycle += 1
        self._timed("integration", tic)

    def _gravity_at(self, t: float) -> np.ndarray:
        """Sum of the /GRAV accelerations at time t [L T^-2] (for the wall ghosts)."""
        g = np.zeros(3)
        for grav in self.gravities:
            g += grav.value(t) * grav.direction
        return g

    def _kinematics(self, t, dt1, dt2, dt12) -> None:
        """Gravity, /BCS, /IMPVEL, /RWALL, in the Radioss order (walls spec 4.7)."""
        s, nodes = self.state, self.nodes
        g = np.zeros(3)
        for grav in self.gravities:
            g += grav.apply(s, nodes, t)
        self._gravity_now = g
        for fixed in self.fixed:
            fixed.apply(s, nodes)
        for iv in self.impvels:
            self.work_loads += iv.apply(s, nodes, t, dt2, dt12)
        for wall in self.rwalls:
            self.work_loads += wall.apply(s, nodes, dt2, dt12)
            if self.backend.wall_contact:
                wall.add_contact_forces(self.backend.contact_force, dt12)
        for body in self.rbodies:
            body.set_velocities(nodes, s, dt12)

    def _refresh_node_rows(self) -> None:
        from radsph.state_builder import refresh_particle_rows

        refresh_particle_rows(self.model, self.state, self.nodes)

    # ------------------------------------------------------------------ balances

    def _balance(self, dt1: float) -> None:
        s = self.state
        e = self.energy
        e.internal = self.backend.internal_energy(s)
        e.kinetic = kinetic_energy_mid(s.v, s.a, s.mass, s.active, dt1)
        e.external_work = self.work_loads + self.inout.external_work
        e.total = e.internal + e.kinetic
        if self.cycle == 0:
            e.e0 = e.total - e.external_work
        denom = e.e0 + e.external_work
        e.error = e.total / denom - 1.0 if abs(denom) > 1e-300 else 0.0
        e.total_mass = float(np.sum(s.mass)) + float(np.sum(self.nodes.mass))

        try:
            acc = self.inout.accounting(s)
        except AssertionError as exc:  # the identity of decisions.md 4 is violated
            raise SolverStop(f"INTERNAL ACCOUNTING ERROR (a bug in radsph): {exc}",
                             self.time, self.cycle) from None
        self.accounting = acc
        m_expected = acc.m_initial + acc.m_injected - acc.m_exited
        e.mass_error = acc.mass_error / max(abs(m_expected), 1e-300)
        self._check_finite()

    def _check_finite(self) -> None:
        """Stop on NaN or infinity in any state array of an active particle."""
        s = self.state
        if state_is_finite(s.active, s.x, s.v, s.a, s.rho, s.h, s.eint, s.sig):
            return
        for name in ("x", "v", "a", "rho", "h", "eint", "sig"):
            arr = getattr(s, name)
            arr2d = arr.reshape(arr.shape[0], -1)
            if first_non_finite(arr2d, s.active) < 0:
                continue
            rows = np.zeros(10, np.int64)
            k = non_finite_rows(arr2d, s.active, rows)
            ids = s.node_id[rows[:k]]
            raise SolverStop(f"NaN or infinity in '{name}'", self.time, self.cycle,
                             [f"particle IDs: {', '.join(str(int(i)) for i in ids)}"])

    # ------------------------------------------------------------------ run

    def run(self, tstop: float | None = None, checkpoint_every: int = 0,
            checkpoint_path: str | Path | None = None) -> tuple[int, str]:
        """Run to ``tstop`` (default ``/RUN`` Tstop); return (exit status, reason).

        Every ``checkpoint_every`` cycles (or ``/RFILE/n``) a checkpoint is written
        atomically to ``checkpoint_path``; Ctrl-C writes one before stopping.
        """
        from radsph.checkpoint import write_checkpoint

        tstop = self.model.engine.Tstop if tstop is None else tstop
        every = checkpoint_every or self.model.engine.rfile_n
        ckpt = Path(checkpoint_path) if checkpoint_path else self.out_dir / "checkpoint.rst"
        status, reason = EXIT_OK, "NORMAL TERMINATION"
        # Ctrl-C is taken at the end of a cycle, so that its checkpoint is a consistent
        # state; a second Ctrl-C interrupts at once (and then no checkpoint is written).
        interrupted: list[int] = []
        previous = _catch_sigint(interrupted)
        at_boundary = True
        try:
            if self.outputs is not None and self.cycle > 0:  # restarted run
                self.outputs.start(self)
                self._outputs_started = True
            while self.time < tstop * (1.0 - 1e-12):
                at_boundary = False
                self.step()
                at_boundary = True
                if every and self.cycle % every == 0:
                    write_checkpoint(self, ckpt)
                if interrupted:
                    raise KeyboardInterrupt
        except SolverStop as stop:
            # every stop is raised inside the cycle from t^n: the place is the simulation's
            stop.cycle, stop.time = self.cycle, self.time
            status, reason = EXIT_SOLVER_STOP, str(stop)
            if self.outputs is not None and not self._outputs_started:
                try:  # a stop in the first cycle: still write the t = 0 outputs
                    self.outputs.start(self)
                    self._outputs_started = True
                except Exception as exc:  # never hide the stop behind an output error
                    reason += f"\n  (outputs at t = 0 not written: {exc!r})"
        except KeyboardInterrupt:
            status = 130
            if at_boundary:
                write_checkpoint(self, ckpt)
                reason = f"INTERRUPTED at cycle {self.cycle}: checkpoint written to {ckpt}"
            else:
                reason = f"INTERRUPTED inside cycle {self.cycle}: no checkpoint written"
        except Exception as exc:  # a bug in radsph: keep the outputs readable, then raise
            status, reason = EXIT_INTERNAL, f"INTERNAL ERROR: {exc!r}"
            raise
        finally:
            _restore_sigint(previous)
            if self.outputs is not None:
                self.outputs.finish(self, status, reason)
        return status, reason


def _catch_sigint(flag: list):
    """Make Ctrl-C append to ``flag`` (main thread only); returns the previous handler."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None

    def on_sigint(signum, frame):
        flag.append(signum)
        signal.signal(signal.SIGINT, signal.default_int_handler)  # the next one: at once

    try:
        return signal.signal(signal.SIGINT, on_sigint) or signal.default_int_handler
    except (ValueError, OSError):
        return None


def _restore_sigint(previous) -> None:
    if previous is not None:
        import signal

        try:
            signal.signal(signal.SIGINT, previous)
        except (ValueError, OSError):
            pass


SMALL_MODEL = 20000  # particles below which one thread is faster than the thread pool


def set_threads(threads: int | None, model: Model) -> int:
    """Numba thread count: as asked, else 1 for small models, else all cores.

    Results do not depend on it (every kernel is a per-particle gather).
    """
    import numba

    if not threads:
        n = 0 if model.sph is None else int(model.sph.node.shape[0])
        threads = 1 if n < SMALL_MODEL else numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(int(min(threads, numba.config.NUMBA_NUM_THREADS)))
    return numba.get_num_threads()


def run(path, out=None, threads=None, engine=None, ignore_unsupported=False,
        quiet=True, write_outputs=True, tstop=None, restart=None,
        checkpoint_every=0, checkpoint_path=None) -> RunResult:
    """Read a deck, run it, return a :class:`RunResult` (see ``radsph.run``).

    ``restart``: a checkpoint file to continue from; ``checkpoint_every``: cycles
    between checkpoints (0 = only ``/RFILE``); ``tstop`` overrides ``/RUN`` Tstop.
    """
    from radsph.checkpoint import read_checkpoint, restore
    from radsph.deck import read_deck

    payload = read_checkpoint(restart) if restart else None
    if payload is not None and path is None:
        path = payload["deck"]
    model = read_deck(path, engine=engine, ignore_unsupported=ignore_unsupported)
    set_threads(threads, model)
    sim = Simulation(model, out, write_outputs=write_outputs, quiet=quiet)
    if payload is not None:
        restore(sim, payload)
    t0 = wallclock.perf_counter()
    status, reason = sim.run(tstop, checkpoint_every, checkpoint_path)
    wall = wallclock.perf_counter() - t0
    th = sim.outputs.time_histories() if sim.outputs is not None else {}
    return RunResult(status=status, reason=reason, model=model, state=sim.state,
                     nodes=sim.nodes, out_dir=sim.out_dir, th=th, cycles=sim.cycle,
                     time=sim.time, wall_time=wall, n_particles=sim.accounting.n_active)



def run_command(args) -> int:
    """``radsph run DECK [--engine F] [--out DIR] [--threads N]``."""
    import sys

    result = run(args.deck, out=args.out, threads=args.threads, engine=args.engine,
                 ignore_unsupported=args.ignore_unsupported,
                 quiet=args.quiet, restart=args.restart,
                 checkpoint_every=args.checkpoint_every)
    print(result.reason if result.status else
          f"NORMAL TERMINATION: {result.cycles} cycles, t = {result.time:.6g}, "
          f"{result.wall_time:.2f} s, outputs in {result.out_dir}",
          file=sys.stderr if result.status else sys.stdout)
    return result.status
