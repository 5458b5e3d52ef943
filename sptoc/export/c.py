"""The C99 text of a traced controller step: ``<prefix>.h`` and ``<prefix>.c``.

The header declares, for the prefix ``sptoc_<controller>`` (e.g. ``sptoc_mc_adrc``):

- ``<prefix>_state``: the controller's state between samples (its ``state_names``) and
  ``delta``, the last rudder command (rad; written by the step, never read by it);
- ``<prefix>_params``: every number the step reads, its designed value in a comment;
- an enum of the signal indices (``<PREFIX>_SIGNAL_R_HAT``, ..., ``<PREFIX>_N_SIGNALS``);
- ``<prefix>_params_default(p)`` (the designed values), ``<prefix>_init(s, p, psi0)`` (the state
  at heading psi0) and ``<prefix>_step(s, p, t, psi, u, psi_d, psi_s0, r, signals)``, which
  returns the rudder command (rad); ``signals`` is NULL or receives ``<PREFIX>_N_SIGNALS``
  values (SI units).

The source holds CasADi's code of the traced init and step (``CodeGenerator``, the printer of
the compiled closed loop) and the wrappers: they pack the structs into the CasADi functions'
arguments and call them with work arrays on the stack, sized at generation time (``sz_arg``,
``sz_res``, ``sz_iw``, ``sz_w``). No malloc, no global state; CasADi's sparsity descriptors are
the only (const) tables. CasADi's entry points take work arrays and a memory index that SX code
does not read, so -Wunused-parameter is turned off for that block alone (GCC/Clang pragma).
Nothing in the text depends on the time or the machine: one design gives the same files.
"""

from __future__ import annotations

import math
import re
import textwrap
from string import Template

from sptoc.export.step import INPUTS, TracedStep

#: What the lifted numbers are, by attribute path without private marks (else: the path only).
DESCRIPTIONS = {
    "scale": "controller units per radian (Readings.controller_units)",
    "delta_max_c": "rudder limit delta_max, controller units",
    "psi_tol": "heading tolerance of the relaxed stop (39), controller units",
    "r_tol": "yaw-rate tolerance of the relaxed stop (39), controller units/s",
    "fixed.K": "the controller's Nomoto K~ at u0 (1/s), (38)",
    "fixed.T": "the controller's Nomoto T~ at u0 (s), (38), (29)",
    "fixed.b": "b~ at u0, (19), (29)",
    "fixed.kp": "kp at u0, (29)",
    "fixed.kd": "kd at u0, (29)",
    "observer.ts": "sample time Ts of the forward-Euler MC-RESO (s)",
    "observer.scale": "controller units per radian, MC-RESO",
    "observer.sign_e": "sign of the MC-RESO error e (Readings.reso_error_sign), (22)",
    "gamma": "slab parameter gamma of (30), (33)",
    "r_max_fixed": "r_max at u0, controller units/s, (36)",
    "r_max0": "r_max0 of (36), controller units/s",
    "design.K0": "Nomoto K0 at u0 (1/s), (38)",
    "design.T0": "Nomoto T0 at u0 (s), (38)",
    "design.u0": "design speed u0 (m/s)",
}
#: What the state entries are, by name.
STATE = {
    "psi_prev": "the previous sample's measured heading (rad)",
    "r_hat": "MC-RESO estimate of the yaw rate, controller units/s (22)",
    "f_hat": "MC-RESO estimate of the total disturbance, controller units/s^2 (22)",
}

HEADER = Template("""\
$head
#ifndef ${PRE}_H
#define ${PRE}_H

#ifdef __cplusplus
extern "C" {
#endif

/* The state the step carries from one sample to the next. */
typedef struct {
$state_fields
    double delta; /* the last rudder command (rad); the step does not read it */
} ${pre}_state;

/* Every number the step reads; ${pre}_params_default() sets the designed values. */
typedef struct {
$param_fields
} ${pre}_params;

/* Indices of the signals the step reports (SI units). */
enum {
$signal_enum    ${PRE}_N_SIGNALS
};

/*
 * The designed parameter values.
 * $cite
 */
void ${pre}_params_default(${pre}_params *p);

/*
 * The state before the first sample, at heading psi0 (rad).
 * $cite
 */
void ${pre}_init(${pre}_state *s, const ${pre}_params *p, double psi0);

/*
 * One sample: the new state in *s, the rudder command (rad) returned (hold it over the
 * sample). Inputs:
$input_doc
 * signals: NULL, or ${PRE}_N_SIGNALS doubles that receive the signals.
 * $cite
 */
$step_signature;

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ${PRE}_H */
""")

SOURCE = Template("""\
$head
#include "${pre}.h"

/*
 * The traced init and step, printed by CasADi's CodeGenerator. Its entry points take work
 * arrays and a memory index that SX code does not read: the unused-parameter warning is off
 * for this block only.
 * $cite
 */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif

$law
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

/*
 * The designed parameter values.
 * $cite
 */
void ${pre}_params_default(${pre}_params *p)
{
$defaults
}

/*
 * The state before the first sample, at heading psi0 (rad).
 * $cite
 */
void ${pre}_init(${pre}_state *s, const ${pre}_params *p, double psi0)
{
$init_work
    const casadi_real pv[$np] = {$pv};
${x0_decl}    arg[0] = &psi0;
    arg[1] = pv;
    res[0] = $x0;
    ${pre}_law_init(arg, res, iw, w, 0);
${x0_copy}    s->delta = 0.0;
}

/*
 * One sample: the new state in *s, the rudder command (rad) returned.
 * $cite
 */
$step_signature
{
$step_work
${x_decl}    const casadi_real m[$nm] = {$inputs};
    const casadi_real pv[$np] = {$pv};
${x1_decl}    casadi_real delta;
    arg[0] = $x;
    arg[1] = m;
    arg[2] = pv;
    res[0] = $x1;
    res[1] = &delta;
    res[2] = signals;
    ${pre}_law_step(arg, res, iw, w, 0);
${x1_copy}    s->delta = delta;
    return delta;
}
""")


def prefix_of(controller_name: str) -> str:
    """The C prefix of a controller's export: ``sptoc_`` and its name as an identifier."""
    return "sptoc_" + re.sub(r"\W", "_", controller_name)


def field_name(path: str) -> str:
    """A parameter's C field: its attribute path, dots as underscores, private marks dropped."""
    return "_".join(part.lstrip("_") for part in path.split("."))


def c_sources(tr: TracedStep, about: list[str]) -> dict[str, str]:
    """The header and source text of a traced step.

    Parameters
    ----------
    tr : TracedStep
        The traced init and step (:func:`sptoc.export.step.trace_step`).
    about : list of str
        Lines for the files' head comment (what was designed, for which vehicle).

    Returns
    -------
    dict of str to str
        ``{"<prefix>.h": text, "<prefix>.c": text}``.

    Raises
    ------
    ValueError
        When the parameters' C fields are empty or not unique (a bug of the naming).
    """
    import casadi as ca

    pre = prefix_of(tr.controller.name)
    fields = [field_name(n) for n in tr.param_names]
    if not fields or len(set(fields)) != len(fields):
        raise ValueError(f"{tr.controller.name}: parameter fields {fields} empty or not unique")
    # the CasADi functions, named after the prefix (their C symbols are then unique per export)
    init = ca.Function(f"{pre}_law_init", tr.init.sx_in(), tr.init.call(tr.init.sx_in()))
    step = ca.Function(f"{pre}_law_step", tr.step.sx_in(), tr.step.call(tr.step.sx_in()))
    cg = ca.CodeGenerator(f"{pre}_law", {"with_header": False, "with_export": False})
    cg.add(init)
    cg.add(step)
    cite = f"Equations {tr.equations} of the paper (the {tr.controller.name} docstrings)."
    head = [f"{pre}: the {tr.controller.name} heading controller's sample step, C99.", *about]
    head += ["", cite, "Generated by `sptoc export`; do not edit (export again after a change)."]
    nx = len(tr.state_names)
    params = []
    for f, path, v in zip(fields, tr.param_names, tr.param_values, strict=True):
        what = _describe(path)
        params.append(f"    double {f}; /* {v!r}: {path}" + (f", {what}" if what else "") + " */")
    common = {
        "head": _comment(head),
        "pre": pre,
        "PRE": pre.upper(),
        "cite": cite,
        "step_signature": _step_signature(pre),
    }
    header = HEADER.substitute(
        common,
        state_fields="\n".join(f"    double {n}; /* {STATE.get(n, n)} */" for n in tr.state_names),
        param_fields="\n".join(params),
        signal_enum="".join(f"    {pre.upper()}_SIGNAL_{s.upper()},\n" for s in tr.signal_names),
        input_doc="\n".join(f" *   {n}: {what}" for n, what in INPUTS),
    )
    source = SOURCE.substitute(
        common,
        law=cg.dump(),
        defaults="\n".join(
            f"    p->{f} = {_literal(v)};" for f, v in zip(fields, tr.param_values, strict=True)
        ),
        np=len(fields),
        pv="\n        ".join(textwrap.wrap(", ".join(f"p->{f}" for f in fields), 80)),
        nm=len(INPUTS),
        inputs=", ".join(n for n, _ in INPUTS),
        init_work=_work(init),
        step_work=_work(step),
        x0_decl=f"    casadi_real x0[{nx}];\n" if nx else "",
        x0="x0" if nx else "0",
        x0_copy="".join(f"    s->{n} = x0[{i}];\n" for i, n in enumerate(tr.state_names)),
        x_decl=(
            f"    const casadi_real x[{nx}] = {{{', '.join(f's->{n}' for n in tr.state_names)}}};\n"
            if nx
            else ""
        ),
        x="x" if nx else "0",
        x1_decl=f"    casadi_real x1[{nx}];\n" if nx else "",
        x1="x1" if nx else "0",
        x1_copy="".join(f"    s->{n} = x1[{i}];\n" for i, n in enumerate(tr.state_names)),
    )
    return {f"{pre}.h": header, f"{pre}.c": source}


def _comment(lines: list[str]) -> str:
    return "/*\n" + "".join(f" * {line}".rstrip() + "\n" for line in lines) + " */"


def _describe(path: str) -> str:
    key = ".".join(part.lstrip("_") for part in path.split("."))
    if key.startswith("observer.gains."):
        return f"MC-RESO (22) gain {key.rsplit('.', 1)[1]}"
    return DESCRIPTIONS.get(key, "")


def _literal(x: float) -> str:
    """A C double literal that reads back as ``x`` exactly (Python's shortest round-trip repr)."""
    if not math.isfinite(x):
        raise ValueError(f"a parameter is not finite ({x!r}): nothing to export")
    return repr(float(x))


def _step_signature(pre: str) -> str:
    args = ", ".join(f"double {n}" for n, _ in INPUTS)
    return f"double {pre}_step({pre}_state *s, const {pre}_params *p,\n    {args}, double *signals)"


def _work(fn) -> str:
    """Work arrays on the stack for a CasADi function (at least one element: C has no empty
    arrays)."""
    return (
        f"    const casadi_real *arg[{max(1, fn.sz_arg())}];\n"
        f"    casadi_real *res[{max(1, fn.sz_res())}];\n"
        f"    casadi_int iw[{max(1, fn.sz_iw())}];\n"
        f"    casadi_real w[{max(1, fn.sz_w())}];"
    )
