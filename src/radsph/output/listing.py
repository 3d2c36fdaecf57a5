"""Listings: starter ``ROOT_0000.out`` and engine ``ROOT_0001.out`` (walls spec sec. 6.4, 6.5).

The engine cycle line is Radioss' ``FORMAT(I8,2(1X,G11.4),1X,A5,1X,I10,1X,F5.1,'%',
7(1X,G11.4))``; :func:`fortran_g` reproduces Fortran ``Gw.d`` editing.  At every print the
listing also gives the mass balance of each ``/SPH/INOUT`` condition and the accounting
identity of shared/spec/decisions.md item 4, with both sides.
"""

from __future__ import annotations

import math
import time

import numpy as np

CYCLE_HEADER = ("   CYCLE    TIME      TIME-STEP  ELEMENT          ERROR  I-ENERGY    K-ENERGY T"
                "  K-ENERGY R  EXT-WORK     MAS.ERR     TOTAL MASS  MASS ADDED")

#: relative tolerance of the accounting identity on masses ("to rounding")
MASS_TOL = 1e-9


def fortran_g(x: float, w: int = 11, d: int = 4) -> str:
    """Fortran ``Gw.d`` output of ``x`` (default 2-digit exponent)."""
    x = float(x)
    if math.isnan(x):
        return "NaN".rjust(w)
    if math.isinf(x):
        s = "Infinity" if x > 0 else "-Infinity"
        return s.rjust(w) if len(s) <= w else ("+Inf" if x > 0 else "-Inf").rjust(w)
    if x == 0.0:
        s = f"{0.0:.{d - 1}f}".rjust(w - 4) + "    "
        return s
    mant, exp10 = f"{abs(x):.{d - 1}e}".split("e")
    exp10 = int(exp10)
    k = exp10 + 1  # 10**(k-1) <= |x| < 10**k after rounding to d digits
    sign = "-" if x < 0 else ""
    if 0 <= k <= d:
        s = sign + f"{abs(x):.{d - k}f}"
        if d - k == 0:
            s += "."
        s = s.rjust(w - 4) + "    "
        return s if len(s) <= w else "*" * w
    digits = mant.replace(".", "")
    e = k
    es = f"E{'+' if e >= 0 else '-'}{abs(e):02d}" if abs(e) <= 99 else \
        f"{'+' if e >= 0 else '-'}{abs(e):03d}"
    s = f"{sign}0.{digits}{es}"
    return s.rjust(w) if len(s) <= w else "*" * w


def cycle_line(cycle: int, t: float, dt: float, kind: str, elem_id: int, err_ratio: float,
               e_int: float, e_kin: float, e_rot: float, w_ext: float, mass_err: float,
               mass: float, mass_added: float) -> str:
    """One Radioss cycle line (ERROR in %, clipped to +-99.9)."""
    err = 100.0 * float(err_ratio)
    if not math.isfinite(err):
        err = 99.9
    err = max(-99.9, min(99.9, err))
    s = f"{int(cycle):8d} {fortran_g(t)} {fortran_g(dt)} {str(kind or '')[:5]:<5s} "
    s += f"{int(elem_id or 0):10d} {err:5.1f}%"
    for v in (e_int, e_kin, e_rot, w_ext, mass_err, mass, mass_added):
        s += " " + fortran_g(v)
    return s.rstrip()


def _e(x: float) -> str:
    return f"{float(x):.7E}"


def accounting_lines(acc) -> list[str]:
    """The identity ``active + reserve = total`` and the mass balance, both sides."""
    n_sum = int(acc.n_active) + int(acc.n_reserve)
    ok_n = n_sum == int(acc.n_total)
    rhs = float(acc.m_initial) + float(acc.m_injected) - float(acc.m_exited)
    lhs = float(acc.m_active)
    scale = max(abs(float(acc.m_initial)) + abs(float(acc.m_injected)), 1e-300)
    rel = abs(lhs - rhs) / scale
    ok_m = rel <= MASS_TOL
    return [
        f"     ACCOUNTING: active + reserve = total : {int(acc.n_active)} + {int(acc.n_reserve)}"
        f" = {n_sum}  (N_total = {int(acc.n_total)})  {'OK' if ok_n else 'MISMATCH'}",
        f"     ACCOUNTING: M_active = M_initial + M_injected - M_exited : {_e(lhs)} = "
        f"{_e(acc.m_initial)} + {_e(acc.m_injected)} - {_e(acc.m_exited)} = {_e(rhs)}"
        f"  (rel. diff {rel:.2E})  {'OK' if ok_m else 'MISMATCH'}",
    ]


def condition_lines(inout) -> list[str]:
    conds = getattr(inout, "conditions", None) or []
    lines = []
    for c in conds:
        tname = {1: "INLET", 2: "OUTLET", 3: "SILENT", 4: "SECTION"}.get(int(c.Ityp), "?")
        lines.append(
            f"     SPH INOUT {int(c.inout_id):8d} {tname:<7s} IN: N={int(c.n_in):9d} "
            f"M={_e(c.mass_in)}  OUT: N={int(c.n_out):9d} M={_e(c.mass_out)}  "
            f"FLOW={_e(c.flow)} (raw {_e(c.flow_raw)})")
    return lines


# --------------------------------------------------------------------------- starter listing


def _title(lines: list[str], text: str) -> None:
    lines += ["", f"     {text}", "     " + "-" * len(text), ""]


def _kv(label: str, value) -> str:
    if isinstance(value, (bool, np.bool_)):
        value = int(value)
    if isinstance(value, (int, np.integer)):
        v = f"{int(value):10d}"
    elif isinstance(value, (float, np.floating)):
        v = f"{float(value):20.13E}"
    else:
        v = f"{value!s:>10s}"
    return f"          {label:<40s}{v}"


def starter_listing(model, sim=None, extra_warnings: list[str] | None = None) -> str:
    """Text of ``ROOT_0000.out``: what the starter read."""
    lines: list[str] = []
    lines.append(" radsph starter listing")
    lines.append(f" DECK: {model.path}")
    lines.append(f" TITLE: {model.title}")
    lines.append(f" RUN NAME: {model.runname}    INPUT VERSION: {model.Invers}")
    lines.append(f" DATE: {time.ctime()}")
    u = model.units
    _title(lines, "UNITS")
    lines.append(f"      WORK UNIT SYSTEM  ( {u.work_mass}, {u.work_length}, {u.work_time} )"
                 f"{u.si_work[0]:20.13E}{u.si_work[1]:20.13E}{u.si_work[2]:20.13E}")
    lines.append(f"      INPUT UNIT SYSTEM ( {u.input_mass}, {u.input_length}, {u.input_time} )"
                 f"{u.si_input[0]:20.13E}{u.si_input[1]:20.13E}{u.si_input[2]:20.13E}")
    lines.append("      (time-history file ROOTT01 is written with ICODE 3040: values in work"
                 " units, multiply by the SI factors above)")

    n_sph = 0
    if sim is not None and getattr(sim, "state", None) is not None:
        n_sph = int(sim.state.n)
    elif model.sph is not None:
        n_sph = int(getattr(model.sph, "n", 0) or len(getattr(model.sph, "node_ids", []) or []))
    _title(lines, "COUNTERS")
    lines.append(f"      NUMNOD : NUMBER OF NODES                          {model.n_nodes:10d}")
    lines.append(f"      NUMSPH : NUMBER OF SMOOTH PARTICLES (SPH CELLS)   {n_sph:10d}")
    lines.append(f"      NSPHBCS: NUMBER OF SPH SYMMETRY CONDITIONS        {len(model.sphbcs):10d}")
    lines.append(f"      NSPHIO : NUMBER OF SPH INLET/OUTLET CONDITIONS    {len(model.inouts):10d}")
    lines.append(f"      NRWALL : NUMBER OF RIGID WALLS                    {len(model.rwalls):10d}")
    lines.append(f"      NPART  : NUMBER OF PARTS                          {len(model.parts):10d}")
    lines.append(f"      NTHGRP : NUMBER OF TIME HISTORY GROUPS            "
                 f"{len(model.th_groups):10d}")

    _title(lines, "PARTS")
    lines.append("          PART ID   PROP ID    MAT ID  TITLE")
    for p in model.parts.values():
        lines.append(f"       {p.part_id:10d}{p.prop_id:10d}{p.mat_id:10d}  {p.title}")

    _title(lines, "PROPERTIES")
    for p in model.props_sph.values():
        lines.append(f"       PROPERTY SET ID {p.prop_id:10d}  SPH  {p.title}")
        for label, val in (("PARTICLE MASS MP", float(p.mp)), ("QUADRATIC VISCOSITY QA",
                           float(p.qa)), ("LINEAR VISCOSITY QB", float(p.qb)),
                           ("CONSERVATIVE SMOOTHING ALPHA_CS", float(p.alpha_cs)),
                           ("SKEW ID", int(p.skew_ID)), ("H_1D FLAG", int(p.h_1D)),
                           ("CORRECTION ORDER", int(p.Order)),
                           ("SMOOTHING LENGTH H (0: FROM MASS)", float(p.h)),
                           ("XI_STAB", float(p.Xi_Stab)), ("HMIN", float(p.hmin)),
                           ("HMAX", float(p.hmax)), ("HCST", float(p.hcst))):
            lines.append(_kv(label, val))
    for p in model.props_shell.values():
        lines.append(f"       PROPERTY SET ID {p.prop_id:10d}  SHELL  {p.title}")
        lines.append(_kv("THICKNESS", float(p.Thick)))

    _title(lines, "MATERIALS")
    for m in model.materials.values():
        lines.append(f"       MATERIAL ID {m.mat_id:10d}  LAW {m.law}  /MAT/{m.keyword}  {m.title}")
        lines.append(_kv("INITIAL DENSITY RHO_I", float(m.RHO_I)))
        lines.append(_kv("REFERENCE DENSITY RHO_0", float(m.RHO_0)))
        if m.law == 6:
            lines.append(_kv("KINEMATIC VISCOSITY NU", float(m.Nu)))
        else:
            lines.append(_kv("YOUNG MODULUS E", float(m.E)))
            lines.append(_kv("POISSON RATIO NU", float(m.nu)))
        lines.append(_kv("PRESSURE CUT-OFF PMIN", float(m.Pmin)))
        if m.eos is not None:
            e = m.eos
            lines.append("          EOS POLYNOMIAL")
            for name in ("C0", "C1", "C2", "C3", "C4", "C5", "C6", "E0", "Psh"):
                lines.append(_kv(name, float(getattr(e, name))))

    if model.sph_shift is not None:
        _title(lines, "PARTICLE SHIFTING /SPH/SHIFT (RADSPH EXTENSION, NOT A RADIOSS KEYWORD)")
        lines.append(_kv("SHIFTING COEFFICIENT A", float(model.sph_shift.A)))
        lines.append("          dr = -A (2h)^2 grad C after each step, |dr| <= 0.05 h, "
                     "velocity carried by its gradient; not in /SPH/INOUT zones")

    _title(lines, "SPH INLET/OUTLET CONDITIONS")
    inout = getattr(sim, "inout", None) if sim is not None else None
    from_inout = None
    if inout is not None and hasattr(inout, "listing_lines"):
        try:
            from_inout = list(inout.listing_lines())
        except Exception as exc:  # the listing must not stop the run
            lines.append(f"      (inout listing unavailable: {exc})")
    if from_inout is not None:
        lines += [str(s) for s in from_inout]
    else:
        for c in model.inouts.values():
            lines += _inout_block(c)

    if model.th_groups:
        _title(lines, "TIME HISTORY GROUPS")
        for g in model.th_groups:
            lines.append(f"       /TH/{g.keyword}/{g.thgroup_id}  {g.title}")
            lines.append(f"          VARIABLES: {' '.join(g.variables)}")
            lines.append(f"          OBJECTS  : {' '.join(str(o) for o in g.objects)}")

    e = model.engine
    _title(lines, "ENGINE")
    lines.append(_kv("RUN NUMBER", int(e.run_number)))
    lines.append(_kv("TSTOP", float(e.Tstop)))
    lines.append(_kv("TIME HISTORY INTERVAL DT_TH", float(e.dt_TH)))
    lines.append(_kv("ANIMATION TSTART", float(e.anim_Tstart)))
    lines.append(_kv("ANIMATION INTERVAL", float(e.anim_Tfreq)))
    lines.append(f"          {'ANIMATION ELEMENT FIELDS':<40s}{' '.join(e.anim_elem)}")
    lines.append(f"          {'ANIMATION VECTORS':<40s}{' '.join(e.anim_vect)}")
    lines.append(_kv("PRINT EVERY N CYCLES", int(e.print_n)))

    warns = list(model.warnings) + list(extra_warnings or [])
    _title(lines, "WARNINGS")
    for w in warns:
        lines.append(f" ** WARNING ** {w}")
    for u_ in model.unsupported:
        lines.append(f" ** WARNING ** UNSUPPORTED KEYWORD IGNORED: {u_}")
    lines.append(f"      {len(warns) + len(model.unsupported)} WARNING(S)")
    lines.append("")
    lines.append(" TERMINATION OF THE STARTER (radsph)")
    return "\n".join(lines) + "\n"


def _inout_block(c) -> list[str]:
    out = [f"     SPH INLET/OUTLET CONDITION ID {c.inout_id:10d}  {c.title}",
           f"          TYPE {c.type_name}",
           _kv("PART RELATED TO CONDITION", int(c.part_id))]
    surf = "INLET SURFACE" if c.Ityp == 1 else "OUTLET SURFACE"
    out.append(_kv(surf, int(c.surf_ID)))
    if c.Ityp == 1:
        out += [_kv("DENSITY FUNCTION", int(c.fct_IDr)),
                _kv("SCALE FACTOR ON DENSITY FUNCTION", float(c.Fscaler)),
                _kv("ENERGY FUNCTION", int(c.fct_IDE)),
                _kv("SCALE FACTOR ON ENERGY FUNCTION", float(c.FscaleE)),
                _kv("NORMAL VELOCITY FUNCTION", int(c.fct_IDVn)),
                _kv("WITHIN DISTANCE FOR PARTICLES SETTING", float(c.Dist))]
    elif c.Ityp in (2, 3):
        out += [_kv("PRESSURE FUNCTION", int(c.fct_IDP)),
                _kv("SCALE FACTOR ON PRESSURE FUNCTION", float(c.FscaleP)),
                _kv("WITHOUT DISTANCE FOR PARTICLES SETTING", float(c.Dist))]
        if c.Ityp == 3:
            out.append(_kv("CHARACTERISTIC LENGTH", float(c.lc)))
    if c.surface_mode == 1:
        out.append("          SURFACE DEFINED BY COORDINATES")
        for name in ("M", "M1", "M2"):
            p = np.asarray(getattr(c, name), float)
            out.append(f"          {name:<4s}{p[0]:20.13E}{p[1]:20.13E}{p[2]:20.13E}")
    elif c.surface_mode == 2:
        out.append("          SURFACE DEFINED BY NODES")
        out.append(f"          {c.node_ID1:10d}{c.node_ID2:10d}{c.node_ID3:10d}")
    if c.Fcut > 1e-20:
        out.append(_kv("4-POLE BUTTERWORTH CORNER FREQUENCY", float(c.Fcut)))
    out.append("")
    return out


# --------------------------------------------------------------------------- engine listing


class EngineListing:
    """``ROOT_0001.out``: cycle lines, mass balance at each print, energy table, closing."""

    def __init__(self, path, engine):
        self.path = str(path)
        self.print_n = abs(int(engine.print_n)) or 100
        self.print_line = max(int(engine.print_line), 1)
        self._f = open(self.path, "w", encoding="ascii", errors="replace", newline="\n")
        self.t_start = time.perf_counter()
        self.n_prints = 0
        self.first = None  # (energy snapshot) at the first print
        self.last_cycle_printed = None
        self._write(" radsph engine listing")
        self._write(f" RUN STARTED: {time.ctime()}")

    def _write(self, text: str) -> None:
        if self._f is None:
            return
        self._f.write(text + "\n")
        self._f.flush()

    def line(self, text: str) -> None:
        self._write(text)

    def print_cycle(self, sim) -> None:
        e = sim.energy
        if self.n_prints % self.print_line == 0:
            self._write("")
            self._write(CYCLE_HEADER)
        err_m = float(e.mass_error)
        added = float(e.total_mass) * err_m / (1.0 + err_m) if err_m != -1.0 else 0.0
        self._write(cycle_line(sim.cycle, sim.time, sim.dt, sim.dt_kind, sim.dt_id, e.error,
                               e.internal, e.kinetic, 0.0, e.external_work, e.mass_error,
                               e.total_mass, added))
        for s in condition_lines(getattr(sim, "inout", None)):
            self._write(s)
        acc = getattr(sim, "accounting", None)
        if acc is not None:
            for s in accounting_lines(acc):
                self._write(s)
        if self.first is None:
            self.first = _snapshot(sim)
        self.n_prints += 1
        self.last_cycle_printed = int(sim.cycle)

    def energy_table(self, sim) -> None:
        last = _snapshot(sim)
        first = self.first or last
        self._write("")
        self._write("     ENERGY BALANCE")
        self._write("     --------------")
        self._write(f"     {'':<28s}{'INITIAL':>16s}{'FINAL':>16s}{'CHANGE':>16s}")
        for label in ("INTERNAL ENERGY", "KINETIC ENERGY", "EXTERNAL WORK", "TOTAL ENERGY",
                      "TOTAL MASS", "ACTIVE MASS", "INJECTED MASS", "EXITED MASS"):
            a, b = first.get(label, 0.0), last.get(label, 0.0)
            self._write(f"     {label:<28s}{a:16.7E}{b:16.7E}{b - a:16.7E}")
        self._write(f"     {'ENERGY ERROR (%)':<28s}{100 * first['ERROR']:16.3f}"
                    f"{100 * last['ERROR']:16.3f}")
        self._write(f"     {'MASS ERROR':<28s}{first['MASS ERROR']:16.7E}"
                    f"{last['MASS ERROR']:16.7E}")
        conds = getattr(getattr(sim, "inout", None), "conditions", None) or []
        if conds:
            self._write("")
            self._write("     SPH INLET/OUTLET MASS BALANCE")
            self._write("            ID TYPE          N IN          M IN         N OUT"
                        "         M OUT     FLOW (filtered)")
            for c in conds:
                self._write(f"     {int(c.inout_id):9d} {int(c.Ityp):4d}{int(c.n_in):14d}"
                            f"{float(c.mass_in):14.6E}{int(c.n_out):14d}"
                            f"{float(c.mass_out):14.6E}{float(c.flow):20.6E}")

    def close(self, sim, status: int, reason: str) -> None:
        if self._f is None:
            return
        try:
            if sim is not None:
                try:
                    if self.last_cycle_printed != int(sim.cycle):
                        self.print_cycle(sim)
                except Exception as exc:
                    self._write(f" (last cycle line unavailable: {exc})")
                try:
                    self.energy_table(sim)
                except Exception as exc:
                    self._write(f" (energy balance unavailable: {exc})")
            elapsed = time.perf_counter() - self.t_start
            self._write("")
            cycles = int(getattr(sim, "cycle", 0) or 0) if sim is not None else 0
            self._write(f"     ELAPSED TIME     = {elapsed:12.3f} s")
            self._write(f"     NUMBER OF CYCLES = {cycles:12d}")
            if elapsed > 0:
                self._write(f"     CYCLES PER SECOND= {cycles / elapsed:12.1f}")
            self._write("")
            self._write(closing_line(status, reason))
        finally:
            self._f.close()
            self._f = None


def closing_line(status: int, reason: str) -> str:
    if int(status) == 0:
        return " NORMAL TERMINATION"
    return f" RUN STOPPED (exit status {int(status)}): {reason or 'unknown reason'}"


def _snapshot(sim) -> dict[str, float]:
    e = sim.energy
    d = {"INTERNAL ENERGY": float(e.internal), "KINETIC ENERGY": float(e.kinetic),
         "EXTERNAL WORK": float(e.external_work), "TOTAL ENERGY": float(e.total),
         "TOTAL MASS": float(e.total_mass), "ERROR": float(e.error),
         "MASS ERROR": float(e.mass_error)}
    acc = getattr(sim, "accounting", None)
    if acc is not None:
        d["ACTIVE MASS"] = float(acc.m_active)
        d["INJECTED MASS"] = float(acc.m_injected)
        d["EXITED MASS"] = float(acc.m_exited)
    return d
