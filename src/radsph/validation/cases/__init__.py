"""Validation case generators, one module per case of shared/cases/README.md.

Every module exposes ``NAME``, ``TITLE``, ``RESOLUTIONS`` (``{"default": (...), "long": (...)}``,
coarse for the default tests, finer for ``--long``), ``VARIANTS`` (same keys), ``EXACT`` (an
exact reference: the report gives the observed order of convergence, on the quantity named
by ``CONVERGENCE``), ``TOLERANCE``, and:

* ``build(resolution, variant) -> CaseBuilder`` (no file written; ``.meta`` is the set-up);
* ``write_deck(folder, resolution, variant) -> Path`` of ``ROOT_0000.rad`` (``ROOT_0001.rad``
  and ``case.json``, the set-up, beside it);
* ``reference(setup) -> dict`` (from shared/cases/data and the exact formulas);
* ``measure(result, setup) -> dict`` (see radsph.validation.metrics for the result attributes);
* ``compare(measured, reference) -> list[Row]``.
"""

from __future__ import annotations

from importlib import import_module

MODULES = ("ob1_plug_flow", "ob2_filling", "ob3_waves", "ob4_nrf", "ob5_poiseuille", "ob8_jet",
           "c1_hydrostatic", "c2_dam_break", "c3_sod")


def all_cases():
    """The case modules in report order."""
    return [import_module(f"radsph.validation.cases.{m}") for m in MODULES]


def find(name: str):
    """A case module by its NAME (``OB-1``, ``ob1``, ``C-3``) or module name."""
    key = name.lower().replace("-", "").replace("_", "")
    for mod in all_cases():
        short = mod.__name__.rsplit(".", 1)[1]
        if key in (mod.NAME.lower().replace("-", ""), short.replace("_", ""),
                   short.split("_")[0]):
            return mod
    raise KeyError(f"unknown validation case {name!r}")
