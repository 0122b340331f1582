"""The project's systems run through fmpy's own FMU objects, as ``aerostat run --algorithm jacobi``
runs them.

fmpy's :func:`fmpy.ssp.simulation.simulate_ssp` applies none of an SSD's parameter bindings (only
its ``parameter_set`` argument), initialises every FMU alone (each connected input at its start
value) and steps once with every connected input at 0 before its first propagation, so the
project's coupled systems start from another operating point there (see README, "fmpy").
:func:`simulate_ssp` here reads the SSD's components, connections, parameter bindings and default
experiment, instantiates each component as an ``fmpy.fmi2.FMU2Slave``, and makes the master's FMI
calls with the master's values in the master's order:

* ``fmi2SetupExperiment(start, stop)`` on every component, then the bindings in file order, then
  ``parameters`` (``{"Component.variable": value}``);
* initialisation as ``aerostat run --init iterate``: sweeps in the connection graph's order (each
  component's producers' outputs read, its connected inputs set) until no input moved by more than
  :data:`INIT_TOLERANCE` relative (absolute below 1), at most :data:`INIT_SWEEPS` sweeps;
* Jacobi steps: at macro step ``k`` (time ``start + k h``, no accumulated sum) every component whose
  period divides ``k`` takes the outputs gathered at the end of the previous macro step, then all
  of them step by their own span (``period * h``; a last step that is not whole ends at the stop
  time), then their outputs are read. A component stepping every ``p`` base steps holds its inputs
  over its step and its outputs for the others until its next step (``component_steps``).

The result is fmpy's kind of structured array: ``time`` and ``Component.variable`` for every
output of every component (the master's CSV columns, in its order), one row after initialisation
and one per ``output_interval`` (default every macro step). Unlike fmpy's own loop, row ``k`` holds
the values *at* its time.

fmpy is imported when the function runs (it is not a dependency of the package).
"""
from __future__ import annotations

import math
import os
import pathlib
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile

__all__ = ["simulate_ssp", "read_system", "SimulationError", "INIT_SWEEPS", "INIT_TOLERANCE", "DEFAULT_STEP"]

#: Most initialisation sweeps (``INIT_SWEEPS`` of master/src/execution.rs).
INIT_SWEEPS = 20
#: Initialisation has settled when no connected input moved by more than this, relative to its
#: size (absolute below 1), in the last sweep (``INIT_TOLERANCE`` of master/src/execution.rs).
INIT_TOLERANCE = 1e-12
#: The master's default communication step (``aerostat run --step``), s.
DEFAULT_STEP = 0.01
#: Most macro steps of a run (the master's bound without ``--force``).
MAX_STEPS = 1e8
#: Largest total uncompressed size of an .ssp or .fmu this unpacks, bytes (the master's default).
MAX_UNPACKED_BYTES = 4 << 30

_TYPES = ("Real", "Integer", "Boolean")


class SimulationError(Exception):
    """A system that cannot be read or run; the message names the file, component, variable or
    value, and the time for a failed FMI call."""


# ---------------------------------------------------------------------------- reading the SSD

def _local(tag):
    return tag.rsplit("}", 1)[-1]


def _children(e, name):
    return [c for c in e if _local(c.tag) == name]


def _parameter_set(root, prefix):
    """(name, value text) of the ``Parameter`` elements under ``root`` (an .ssv or inline set)."""
    out = []
    for p in root.iter():
        if _local(p.tag) != "Parameter":
            continue
        for v in p:
            if _local(v.tag) in ("Real", "Integer", "Boolean", "String", "Enumeration") and "value" in v.attrib:
                out.append((prefix + p.attrib.get("name", ""), v.attrib["value"]))
    return out


def _parse_xml(text, file):
    try:
        return ET.fromstring(text)
    except ET.ParseError as e:
        raise SimulationError(f"{file}: not XML: {e}") from None


def read_system(ssd_text, file, read_resource):
    """The parts of an SSD the master reads: ``{"name", "components": [(name, source,
    [(connector, kind)])], "connections": [(from comp, from var, to comp, to var)], "parameters":
    [(Component.variable, value text)], "start_time", "stop_time"}``. ``read_resource(source)``
    returns the text of a referenced .ssv."""
    root = _parse_xml(ssd_text, file)
    if _local(root.tag) != "SystemStructureDescription":
        raise SimulationError(f"{file}: not an SSP system structure description: the root element is <{_local(root.tag)}>")
    systems = _children(root, "System")
    if len(systems) != 1:
        raise SimulationError(f"{file}: expected one System element, found {len(systems)}")
    system = systems[0]
    components, parameters, connections = [], [], []

    def bindings(element, prefix0):
        for holder in _children(element, "ParameterBindings"):
            for b in _children(holder, "ParameterBinding"):
                prefix = prefix0 + b.attrib.get("prefix", "")
                src = b.attrib.get("source")
                if src:
                    try:
                        text = read_resource(src)
                    except OSError as e:
                        raise SimulationError(f"{file}: parameter source {src}: {e}") from None
                    parameters.extend(_parameter_set(_parse_xml(text, src), prefix))
                for values in _children(b, "ParameterValues"):
                    parameters.extend(_parameter_set(values, prefix))

    for elements in _children(system, "Elements"):
        for c in elements:
            if _local(c.tag) == "System":
                raise SimulationError(f"{file}: nested systems are not supported")
            if _local(c.tag) != "Component":
                continue
            name, source = c.attrib.get("name"), c.attrib.get("source")
            if not name or not source:
                raise SimulationError(f"{file}: a Component without name or source ({c.attrib})")
            conns = [(k.attrib.get("name", ""), k.attrib.get("kind", ""))
                     for h in _children(c, "Connectors") for k in _children(h, "Connector")]
            components.append((name, source, conns))
            bindings(c, name + ".")
    bindings(system, "")
    for holder in _children(system, "Connections"):
        for c in _children(holder, "Connection"):
            a = c.attrib
            connections.append((a.get("startElement", ""), a.get("startConnector", ""),
                                a.get("endElement", ""), a.get("endConnector", "")))
    start = stop = None
    for de in _children(root, "DefaultExperiment"):
        start = _float_or_none(de.attrib.get("startTime"))
        stop = _float_or_none(de.attrib.get("stopTime"))
    if not components:
        raise SimulationError(f"{file}: the system has no components")
    return {"name": root.attrib.get("name", ""), "components": components, "connections": connections,
            "parameters": parameters, "start_time": start, "stop_time": stop}


def _float_or_none(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


def _extract(archive, into):
    """Unpacks a zip archive into the folder ``into``, refusing entries that leave it and
    archives larger than :data:`MAX_UNPACKED_BYTES` unpacked."""
    try:
        with zipfile.ZipFile(archive) as z:
            infos = z.infolist()
            total = sum(i.file_size for i in infos)
            if total > MAX_UNPACKED_BYTES:
                raise SimulationError(f"{archive}: declares {total} bytes unpacked, more than {MAX_UNPACKED_BYTES}")
            base = os.path.realpath(into)
            for i in infos:
                target = os.path.realpath(os.path.join(base, i.filename))
                if os.path.isabs(i.filename) or not (target == base or target.startswith(base + os.sep)):
                    raise SimulationError(f"{archive}: entry {i.filename!r} leaves the folder it is unpacked into")
            z.extractall(into)
    except (zipfile.BadZipFile, OSError) as e:
        raise SimulationError(f"{archive}: cannot unpack: {e}") from None


# ---------------------------------------------------------------------------- values

def _parse_value(ty, text, key):
    t = str(text).strip()
    try:
        if ty == "Real":
            return float(t)
        if ty == "Integer":
            if isinstance(text, bool) or (isinstance(text, float) and not text.is_integer()):
                raise ValueError
            return int(t) if isinstance(text, str) else int(text)
        if ty == "Boolean":
            if isinstance(text, bool):
                return text
            if t in ("true", "1"):
                return True
            if t in ("false", "0"):
                return False
            raise ValueError
        if ty == "String":
            return str(text)
    except ValueError:
        pass
    raise SimulationError(f"`{key}={text}`: not a valid {ty} value")


def _set(fmu, ty, vrs, values):
    if ty == "Real":
        fmu.setReal(vrs, values)
    elif ty == "Integer":
        fmu.setInteger(vrs, values)
    elif ty == "Boolean":
        fmu.setBoolean(vrs, values)
    else:
        fmu.setString(vrs, values)


def _get(fmu, ty, vrs):
    if ty == "Real":
        return fmu.getReal(vrs)
    if ty == "Integer":
        return fmu.getInteger(vrs)
    return [v != 0 for v in fmu.getBoolean(vrs)]


class _Ports:
    """Value references and values of one group of variables of a component, by type (the
    master's ``Ports``: a value reference once per type, in first-use order)."""

    def __init__(self):
        self.vr = {t: [] for t in _TYPES}
        self.value = {t: [] for t in _TYPES}

    def slot(self, ty, vr):
        vrs = self.vr[ty]
        if vr in vrs:
            return vrs.index(vr)
        vrs.append(vr)
        self.value[ty].append({"Real": 0.0, "Integer": 0, "Boolean": False}[ty])
        return len(vrs) - 1

    def set(self, fmu):
        for t in _TYPES:
            if self.vr[t]:
                _set(fmu, t, self.vr[t], self.value[t])

    def get(self, fmu):
        for t in _TYPES:
            if self.vr[t]:
                self.value[t] = list(_get(fmu, t, self.vr[t]))

    def as_floats(self):
        return [float(v) for t in _TYPES for v in self.value[t]]


class _Slot:
    def __init__(self, name, fmu, md):
        self.name = name
        self.fmu = fmu
        self.period = 1
        self.inputs = _Ports()
        self.outputs = _Ports()
        self.links_in = []     # (producer index, its output position, input position, type)
        self.producers = []
        variables = {}
        for v in md.modelVariables:
            variables.setdefault(v.name, v)
        self.variables = variables
        # Recorded: every output, reals then integers then booleans (the master's CSV columns).
        self.recorded = [(t, [v for v in md.modelVariables if v.causality == "output" and _type(v) == t])
                         for t in _TYPES]

    def variable(self, name, what):
        v = self.variables.get(name)
        if v is None:
            raise SimulationError(f"{what}: {self.name} has no variable `{name}`")
        return v


def _type(v):
    return "Integer" if v.type == "Enumeration" else v.type


def _feedthrough(md):
    """Value references of the outputs with direct feedthrough (no ``dependencies`` = all inputs;
    ``dependencies=""`` = none)."""
    out = set()
    for o in md.outputs:
        if o.dependencies is None or len(o.dependencies) > 0:
            out.add((o.variable.valueReference, _type(o.variable)))
    return out


def _graph_order(n, links, feedthrough):
    """The master's Gauss-Seidel order: producers first (edges carrying outputs without direct
    feedthrough ignored), cycles broken in declaration order."""
    edges = [[] for _ in range(n)]
    indeg = [0] * n
    for frm, to, vr, ty in links:
        if frm == to:
            continue
        if (vr, ty) in feedthrough[frm] and to not in edges[frm]:
            edges[frm].append(to)
            indeg[to] += 1
    done = [False] * n
    order = []
    while len(order) < n:
        nxt = next((i for i in range(n) if not done[i] and indeg[i] == 0), None)
        if nxt is None:
            nxt = next(i for i in range(n) if not done[i])
        done[nxt] = True
        order.append(nxt)
        for j in edges[nxt]:
            indeg[j] = max(indeg[j] - 1, 0)
    return order


# ---------------------------------------------------------------------------- the run

def _positive(name, x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        raise SimulationError(f"{name} = {x!r}: not a number") from None
    if not (x > 0 and math.isfinite(x)):
        raise SimulationError(f"{name} = {x}: must be positive and finite")
    return x


def simulate_ssp(path, stop_time=None, step_size=None, start_time=None, component_steps=None, parameters=None,
                 output_interval=None, init_sweeps=INIT_SWEEPS, init_tolerance=INIT_TOLERANCE):
    """Runs the system ``path`` (an ``.ssp``, an ``.ssd`` with its FMUs beside it or under the
    paths its components name, or a packaged system's name as :func:`aerostat.ssp` takes) through fmpy's ``FMU2Slave`` objects with the master's Jacobi
    scheme, and returns fmpy's kind of structured array (``time`` and ``Component.variable`` for
    every output).

    * ``start_time`` / ``stop_time``: s, default the SSD's DefaultExperiment (else 0 / start + 1);
    * ``step_size``: base communication step, s (default :data:`DEFAULT_STEP`, the master's);
    * ``component_steps``: ``{component: seconds}``, each a whole multiple of ``step_size``
      (multirate, the master's ``--component-step``);
    * ``parameters``: ``{"Component.variable": value}`` applied after the SSD's bindings (``--set``);
    * ``output_interval``: s between rows (rounded to whole steps; default every step).

    Raises :class:`SimulationError` naming the file, component, variable or value at fault.
    """
    import numpy as np
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = _system_path(path)
    work = pathlib.Path(tempfile.mkdtemp(prefix="aerostat-fmpy-"))
    slots = []
    try:
        if path.suffix == ".ssp":
            _extract(path, work / "ssp")
            ssd_file = work / "ssp" / "SystemStructure.ssd"
            if not ssd_file.is_file():
                raise SimulationError(f"{path}: no SystemStructure.ssd in the archive")
            base = ssd_file.parent
        else:
            ssd_file, base = path, path.parent

        def read_resource(src):
            p = base / src
            if not p.is_file():
                p = base / pathlib.PurePosixPath(src).name
            return p.read_text(encoding="utf-8")

        system = read_system(ssd_file.read_text(encoding="utf-8"), str(path), read_resource)

        start = float(start_time) if start_time is not None else (system["start_time"] or 0.0)
        stop = float(stop_time) if stop_time is not None else (
            system["stop_time"] if system["stop_time"] is not None else start + 1.0)
        h = _positive("step_size", DEFAULT_STEP if step_size is None else step_size)
        if not (math.isfinite(start) and math.isfinite(stop)):
            raise SimulationError(f"start {start} and stop {stop} must be finite")
        if not stop > start:
            raise SimulationError(f"stop time {stop} must be after start time {start}")
        steps = (stop - start) / h
        if steps > MAX_STEPS:
            raise SimulationError(f"step_size {h} from {start} to {stop} s takes {steps:.3e} macro steps, more than {MAX_STEPS:.0e}")

        # Instantiate every component (each from its own unpacked copy, as fmpy does).
        names = [c[0] for c in system["components"]]
        if len(set(names)) != len(names):
            raise SimulationError(f"{path}: two components share a name ({names})")
        feedthrough = []
        for i, (name, source, _) in enumerate(system["components"]):
            fmu_file = base / source
            if not fmu_file.is_file():
                fmu_file = base / pathlib.PurePosixPath(source).name
            if not fmu_file.is_file():
                raise SimulationError(f"{path}: component {name}: no FMU at {source}")
            unzip = work / f"fmu{i}"
            _extract(fmu_file, unzip)
            md = read_model_description(str(fmu_file), validate=False)
            if md.fmiVersion != "2.0" or md.coSimulation is None:
                raise SimulationError(f"{path}: component {name}: {source} is not an FMI 2.0 co-simulation FMU")
            fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzip),
                            modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
            fmu.instantiate()
            slots.append(_Slot(name, fmu, md))
            feedthrough.append(_feedthrough(md))
        index = {s.name: i for i, s in enumerate(slots)}

        # Multirate periods.
        for name, hc in (component_steps or {}).items():
            hc = _positive(f"component step {name}", hc)
            ratio = hc / h
            period = round(ratio)
            if not (period >= 1 and abs(ratio - period) <= 1e-9 * max(ratio, 1.0)):
                raise SimulationError(f"component step {name}={hc}: must be a positive integer multiple of the base step {h}")
            if name not in index:
                raise SimulationError(f"component step {name}={hc}: no component `{name}` (components: {', '.join(names)})")
            if hc > (stop - start) * (1.0 + 1e-9):
                raise SimulationError(f"component step {name}={hc} is longer than the run ({start} to {stop} s)")
            slots[index[name]].period = period

        # Connections, resolved to value references.
        links, fed = [], set()
        for fc, fv, tc, tv in system["connections"]:
            what = f"{path}: connection {fc}.{fv} -> {tc}.{tv}"
            if fc not in index or tc not in index:
                raise SimulationError(f"{what}: unknown element `{fc if fc not in index else tc}`")
            a, b = slots[index[fc]], slots[index[tc]]
            va, vb = a.variable(fv, what), b.variable(tv, what)
            if va.causality != "output" or vb.causality != "input":
                raise SimulationError(f"{what}: needs an output ({va.causality}) and an input ({vb.causality})")
            ty = _type(va)
            if ty != _type(vb) or ty not in _TYPES:
                raise SimulationError(f"{what}: joins a {va.type} output to a {vb.type} input")
            if (tc, vb.valueReference) in fed:
                raise SimulationError(f"{what}: the input has more than one incoming connection")
            fed.add((tc, vb.valueReference))
            from_pos = a.outputs.slot(ty, va.valueReference)
            to_pos = b.inputs.slot(ty, vb.valueReference)
            b.links_in.append((index[fc], from_pos, to_pos, ty))
            if index[fc] not in b.producers:
                b.producers.append(index[fc])
            links.append((index[fc], index[tc], va.valueReference, ty))

        def fill_and_set(ci):
            s = slots[ci]
            for frm, fp, tp, ty in s.links_in:
                s.inputs.value[ty][tp] = slots[frm].outputs.value[ty][fp]
            s.inputs.set(s.fmu)

        # Set-up and parameters: the SSD's bindings in file order, then `parameters`.
        for s in slots:
            s.fmu.setupExperiment(startTime=start, stopTime=stop)
        bound = list(system["parameters"]) + list((parameters or {}).items())
        for key, text in bound:
            comp, _, var = key.partition(".")
            if comp not in index or not var:
                raise SimulationError(f"{path}: parameter `{key}`: no component `{comp}` (components: {', '.join(names)})")
            s = slots[index[comp]]
            v = s.variable(var, f"{path}: parameter `{key}`")
            value = _parse_value(v.type if v.type != "Enumeration" else "Integer", text, key)
            _call(s, f"setting {key} = {value!r}", start, _set, s.fmu, _type(v), [v.valueReference], [value])

        # Initialisation (`aerostat run --init iterate`, graph order).
        order = _graph_order(len(slots), links, feedthrough)
        for s in slots:
            _call(s, "fmi2EnterInitializationMode", start, s.fmu.enterInitializationMode)
        previous = [math.nan] * sum(len(s.inputs.as_floats()) for s in slots)
        for _ in range(init_sweeps):
            for ci in order:
                for p in slots[ci].producers:
                    _call(slots[p], "fmi2Get*", start, slots[p].outputs.get, slots[p].fmu)
                _call(slots[ci], "fmi2Set*", start, fill_and_set, ci)
            now = [x for s in slots for x in s.inputs.as_floats()]
            settled = all(a == b or abs(a - b) <= init_tolerance * max(abs(a), 1.0) for a, b in zip(now, previous))
            previous = now
            if settled:
                break
        for s in slots:
            _call(s, "fmi2ExitInitializationMode", start, s.fmu.exitInitializationMode)
        for s in slots:
            s.outputs.get(s.fmu)

        # Rows and columns.
        columns = [(s, t, [v.valueReference for v in vs]) for s in slots for t, vs in s.recorded if vs]
        dtype = [("time", np.float64)]
        for s in slots:
            for t, vs in s.recorded:
                for v in vs:
                    dtype.append((f"{s.name}.{v.name}", {"Real": np.float64, "Integer": np.int32, "Boolean": np.bool_}[t]))
        every = max(round(_positive("output_interval", output_interval) / h), 1) if output_interval is not None else 1
        rows = []

        def record(t):
            row = [t]
            for s, ty, vrs in columns:
                row.extend(_get(s.fmu, ty, vrs))
            rows.append(tuple(row))

        record(start)
        total = max(math.ceil(steps - 1e-9), 1)
        full = min(math.floor(steps + 1e-9), total)

        def time_at(k):
            return min(start + k * h, stop)

        for k in range(total):
            t = time_at(k)
            active = [ci for ci, s in enumerate(slots) if k % s.period == 0]
            for ci in active:
                fill_and_set(ci)
            for ci in active:
                p = slots[ci].period
                span = p * h if k + p <= full else stop - t
                _call(slots[ci], f"fmi2DoStep({t}, {span})", t, slots[ci].fmu.doStep, t, span, True)
            for ci in active:
                slots[ci].outputs.get(slots[ci].fmu)
            n = k + 1
            if n % every == 0 or n == total:
                record(time_at(n))
        for s in slots:
            _call(s, "fmi2Terminate", stop, s.fmu.terminate)
        return np.array(rows, dtype=np.dtype(dtype))
    finally:
        for s in slots:
            try:
                s.fmu.freeInstance()
            except Exception:  # noqa: BLE001 - freeing what is left after a failure must not mask it
                pass
        shutil.rmtree(work, ignore_errors=True)


def _system_path(path):
    """A file, or the name of a packaged system (``aerostat.ssp(name)``)."""
    p = pathlib.Path(path)
    if p.is_file():
        return p
    if isinstance(path, str) and p.suffix not in (".ssp", ".ssd") and os.sep not in path and "/" not in path:
        from . import ssp

        try:
            return pathlib.Path(ssp(path))
        except KeyError as e:
            raise SimulationError(f"{path}: no such file, and {e.args[0]}") from None
    raise SimulationError(f"{p}: no such file")


def _call(slot, what, t, f, *args):
    """``f(*args)``; an fmpy exception becomes a :class:`SimulationError` naming the component,
    the call and the time."""
    try:
        return f(*args)
    except SimulationError:
        raise
    except Exception as e:  # noqa: BLE001 - fmpy raises plain Exceptions for failed FMI calls
        raise SimulationError(f"{slot.name}: {what} failed at t = {t} s: {e}") from None
