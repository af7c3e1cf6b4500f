"""setae from Python: viscoelastic adhesive contact of fibrillar surfaces.

A thin binding over the installed shared library libsetae.so (cffi in ABI mode, see _lib.py):

    import setae, numpy as np
    scene = setae.Scene.load("models/winkler_slp.ini")
    scene["protocol.V"] = 0.05             # the keys of 'setae sweep' and 'setae fit'
    result = scene.run()
    result.summary["Q_pulloff"]            # the keys of 'setae run --format json'
    result.rows["Q"]                       # the columns of 'setae run's CSV
    table = setae.sweep(scene, {"protocol.V": np.logspace(-3, -1, 9)}, threads=2)

Errors: setae.SceneError (a key, value or scene the reader or the engine refuses: the
library's one-line message, with .file, .line and .key where it names them), setae.SolverError
(the integrator failed: the message names the solver's flag, e.g. IDA_CONV_FAIL), ValueError /
TypeError for arrays of the wrong shape, dtype or values.

Threads: cffi releases the GIL during every call into the library, and the library holds no
global mutable state (each run has its own SUNDIALS context; FFTW's planner is under a mutex),
so independent scenes may run on Python threads at the same time (setae.sweep does). One Scene
object may be run from several threads at once (each run copies it) but must not be changed
(scene[key] = v) while another thread runs it.
"""

import json
import math
import numbers
import os
import re
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ._lib import ABI_MAJOR, LIBRARY, LIBRARY_VERSION, ffi, lib, libc

__version__ = LIBRARY_VERSION
__all__ = ["Scene", "Result", "SceneError", "SolverError", "SetaeError", "sweep", "formulas",
           "fit", "material_fit",
           "ABI_MAJOR", "LIBRARY", "LIBRARY_VERSION"]

_ERRLEN = 2048
_SETAE_ERR_NOMEM = -1
_SETAE_ERR_SOLVER = -6
_FOUNDATION_DISCRETE = 2


class SetaeError(Exception):
    """Base class of the errors of setae; .status is the library's status name."""

    def __init__(self, message, status=None, detail=None):
        super().__init__(message)
        self.message = message
        self.status = status
        self.detail = message if detail is None else detail  # the library's own line


# "FILE:LINE: [section] key: what was expected" (the scene reader's one-line message)
_READER_MSG = re.compile(r"^(?P<file>.*?):(?P<line>\d+): (?:\[(?P<section>[^\]]*)\]"
                         r"(?: (?P<key>[^:]+))?:)?")


class SceneError(SetaeError, ValueError):
    """A scene, key or value refused: the reader's (or the key editor's) one-line message, and
    .file, .line (int) and .key ("section.key") where the message names them (else None)."""

    def __init__(self, message, status=None, file=None, line=None, key=None):
        super().__init__(message, status)
        m = _READER_MSG.match(message)
        if m:
            file = file or m.group("file")
            line = line if line is not None else int(m.group("line"))
            if key is None and m.group("section") is not None:
                key = m.group("section") + ("." + m.group("key") if m.group("key") else "")
        self.file, self.line, self.key = file, line, key


class SolverError(SetaeError, RuntimeError):
    """The integrator failed (or gave a value that is not finite): the library's message, which
    names the solver's flag (e.g. "IDASolve returned IDA_CONV_FAIL at t = ...")."""


def _str(p):
    return ffi.string(p).decode("utf-8", "replace") if p != ffi.NULL else ""


def _status_name(st):
    return _str(lib.setae_sweep_status_name(st))


def _take_string(pp):
    """The malloc'ed C string *pp as str, freed."""
    try:
        return _str(pp[0])
    finally:
        if pp[0] != ffi.NULL:
            libc.free(pp[0])


def _visit_json(visit, scene, engine):
    """The summary keys of a finished run as a dict, through the library's JSON visitor (the
    one 'setae run --format json' and the sweep's rows are built from)."""
    pj = ffi.new("setae_json **")
    if lib.setae_json_create(pj) != 0:
        raise MemoryError("setae: out of memory (summary)")
    try:
        v = ffi.new("setae_summary_visitor *", lib.setae_json_visitor(pj[0]))
        visit(scene, engine, v)
        out = ffi.new("char **")
        st = lib.setae_json_print(pj[0], out)
        text = _take_string(out)
        if st != 0:
            raise MemoryError("setae: out of memory (summary)")
        return json.loads(text)
    finally:
        lib.setae_json_free(pj)


def _scene_ptr(p):
    return ffi.gc(p, lambda q: lib.setae_scene_free(ffi.new("setae_scene **", q)))


def _times(name, t, allow_none=True):
    """t as a C array of doubles: a 1-D sequence of real numbers, finite, >= 0, non-decreasing
    (the library's rules for output, pressure and pillar times)."""
    if t is None:
        return None
    a = np.asarray(t)
    if a.dtype == object or not (np.issubdtype(a.dtype, np.floating) or
                                 np.issubdtype(a.dtype, np.integer)) or a.dtype == np.bool_:
        raise TypeError("%s: expected real numbers, got an array of dtype %s" % (name, a.dtype))
    if a.ndim != 1:
        raise ValueError("%s: expected a 1-D array of times, got shape %s" % (name, a.shape))
    if a.size == 0:
        raise ValueError("%s: expected at least one time, got none" % name)
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError("%s: every time must be finite, got %r" % (name, a[~np.isfinite(a)][0]))
    if np.any(a < 0):
        raise ValueError("%s: every time must be >= 0, got %r" % (name, a[a < 0][0]))
    if np.any(np.diff(a) < 0):
        raise ValueError("%s: the times must be non-decreasing" % name)
    return a


def _cstr(what, text):
    """text as bytes for the library: a NUL or a character UTF-8 cannot encode is refused here
    (C would see the text cut at the NUL)."""
    try:
        b = text.encode("utf-8")
    except UnicodeEncodeError:
        b = None
    if b is None or b"\0" in b:
        raise SceneError("%s %r: expected text without NUL bytes or unpaired surrogates"
                         % (what, text), "invalid", key=text if what == "key" else None)
    return b


def _real(key, value):
    """value as a float for the key editor (bool, str and non-finite values refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError("%s: expected a real number, got %s" % (key, type(value).__name__))
    v = float(value)
    if not math.isfinite(v):
        raise SceneError("%s: expected a finite number, got %r" % (key, v), "invalid", key=key)
    return v


class Scene:
    """A scene (material, foundation, punch, protocol, adhesion law, output) in the library."""

    def __init__(self, _ptr, name, text=None):
        self._p = _ptr
        self.path = name  # the scene file's name (messages name it)
        self._text = text

    # ---- reading ----
    @classmethod
    def load(cls, path):
        """Reads the scene file PATH; SceneError with the reader's message (file, line, key)."""
        path = os.fspath(path)
        out = ffi.new("setae_scene **")
        err = ffi.new("char[]", _ERRLEN)
        st = lib.setae_scene_load(_cstr("file name", path), out, err, _ERRLEN)
        if st != 0:
            raise SceneError(_str(err) or _str(lib.setae_strerror(st)), _status_name(st),
                             file=path)
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read()
        except OSError:
            text = None
        return cls(_scene_ptr(out[0]), path, text)

    @classmethod
    def from_text(cls, text, name="<text>"):
        """A scene from the text of a scene file; NAME (default "<text>") stands for the file in
        messages, and relative file names in the text are taken from its directory."""
        if not isinstance(text, str):
            raise TypeError("Scene.from_text: expected str, got %s" % type(text).__name__)
        data = text.encode("utf-8", "surrogateescape")
        out = ffi.new("setae_scene **")
        err = ffi.new("char[]", _ERRLEN)
        st = lib.setae_scene_load_mem(_cstr("name", os.fspath(name)), data, len(data), out, err,
                                      _ERRLEN)
        if st != 0:
            raise SceneError(_str(err) or _str(lib.setae_strerror(st)), _status_name(st),
                             file=name)
        return cls(_scene_ptr(out[0]), name, text)

    def copy(self):
        p = lib.setae_scene_clone(self._p)
        if p == ffi.NULL:
            raise MemoryError("setae: out of memory (scene copy)")
        return Scene(_scene_ptr(p), self.path, self._text)

    @property
    def discrete(self):
        """True for a discrete pillar array ([foundation] type = discrete)."""
        return lib.setae_scene_foundation(self._p) == _FOUNDATION_DISCRETE

    def _key_line(self, key):
        """The line of KEY ("section.key") in the scene's text, or None."""
        if not self._text or "." not in key:
            return None
        sec, name = key.split(".", 1)
        cur = None
        for i, line in enumerate(self._text.splitlines(), 1):
            s = line.strip()
            if s.startswith("["):
                cur = s[1:s.find("]")].strip() if "]" in s else None
            elif cur == sec and "=" in s and s.split("=", 1)[0].strip() == name:
                return i
        return None

    def _fail(self, key, msg, st):
        line = self._key_line(key)
        where = "%s:%d: " % (self.path, line) if line else "%s: " % self.path
        return SceneError(where + msg, _status_name(st), file=self.path, line=line, key=key)

    # ---- keys (setae_scene_set_param / _get_param: the keys of setae sweep and setae fit) ----
    def __getitem__(self, key):
        if not isinstance(key, str):
            raise TypeError("scene keys are str ('section.key'), got %s" % type(key).__name__)
        v = ffi.new("double *")
        err = ffi.new("char[]", _ERRLEN)
        st = lib.setae_scene_get_param(self._p, _cstr("key", key), v, err, _ERRLEN)
        if st != 0:
            raise self._fail(key, _str(err), st)
        return v[0]

    def __setitem__(self, key, value):
        if not isinstance(key, str):
            raise TypeError("scene keys are str ('section.key'), got %s" % type(key).__name__)
        v = _real(key, value)
        err = ffi.new("char[]", _ERRLEN)
        st = lib.setae_scene_set_param(self._p, _cstr("key", key), v, err, _ERRLEN)
        if st != 0:
            raise self._fail(key, _str(err), st)

    def check(self):
        """SceneError unless the scene's parts can be run together (setae_scene_check)."""
        msg = ffi.new("char[]", _ERRLEN)
        st = lib.setae_scene_check(self._p, msg, _ERRLEN)
        if st != 0:
            raise SceneError("%s: %s" % (self.path, _str(msg) or _str(lib.setae_strerror(st))),
                             _status_name(st), file=self.path)

    # ---- running ----
    def _with_rtol(self, rtol):
        sc = self.copy()
        if rtol is not None:
            r = _real("rtol", rtol)
            if lib.setae_scene_set_rtol(sc._p, r) != 0:
                raise ValueError("rtol: expected one number in [1e-14, 1e-2], got %r" % r)
        return sc

    def run(self, rtol=None, output_times=None, pressure_times=None, pressure_points=101,
            pillar_times=None):
        """Runs the scene as 'setae run' does (the engine its foundation picks) and returns a
        Result. rtol overrides [solver] rtol; output_times (sorted, >= 0) replace the scene's
        equally spaced times; pressure_times (homogenized) and pillar_times (discrete) ask for the
        profiles p(r, t) and the pillar snapshots of Result.pressure / Result.pillars."""
        sc = self._with_rtol(rtol)
        ot = _times("output_times", output_times)
        pt = _times("pressure_times", pressure_times)
        lt = _times("pillar_times", pillar_times)
        if sc.discrete:
            if pt is not None:
                raise ValueError("pressure_times: the discrete engine has pillar snapshots "
                                 "(pillar_times), not pressure profiles")
            return _run_discrete(sc, ot, lt)
        if lt is not None:
            raise ValueError("pillar_times: a homogenized scene has pressure profiles "
                             "(pressure_times), not pillars")
        if isinstance(pressure_points, bool) or not isinstance(pressure_points, numbers.Integral) \
                or not 2 <= pressure_points <= 1000000:
            raise ValueError("pressure_points: expected an integer from 2 to 1000000, got %r"
                             % (pressure_points,))
        return _run_homogenized(sc, ot, pt, int(pressure_points))

    def __repr__(self):
        return "setae.Scene(%r)" % self.path


def _check_scene(sc):
    msg = ffi.new("char[]", _ERRLEN)
    st = lib.setae_scene_check(sc._p, msg, _ERRLEN)
    if st != 0:
        m = _str(msg) or _str(lib.setae_strerror(st))
        e = SceneError("%s: %s" % (sc.path, m), _status_name(st), file=sc.path)
        e.detail = m
        raise e


def _run_failed(sc, st, message):
    text = "%s: %s: %s" % (sc.path, _str(lib.setae_strerror(st)), message)
    if st == _SETAE_ERR_SOLVER:
        return SolverError(text, "solver", detail=message)
    if st == _SETAE_ERR_NOMEM:
        return MemoryError(text)
    e = SceneError(text, _status_name(st), file=sc.path)
    e.detail = message
    return e


def _struct_dtype(ctype, fields):
    """A numpy dtype with the C layout of the struct ctype (fields: name -> numpy format)."""
    names = list(fields)
    return np.dtype({"names": names, "formats": [fields[n] for n in names],
                     "offsets": [ffi.offsetof(ctype, n) for n in names],
                     "itemsize": ffi.sizeof(ctype)})


_ROW = _struct_dtype("setae_row", {"t": "f8", "delta": "f8", "a": "f8", "Q": "f8",
                                   "phase": "i4", "is_event": "i4"})
_DROW = _struct_dtype("setae_discrete_row", {"t": "f8", "delta": "f8", "a": "f8", "Q": "f8",
                                             "n_attached": np.uintp, "is_event": "i4"})
_PROW = _struct_dtype("setae_pressure_row", {"t": "f8", "r": "f8", "p": "f8"})
_LROW = _struct_dtype("setae_pillar_row", {"t": "f8", "x": "f8", "y": "f8", "P": "f8",
                                           "delta": "f8", "state": "i4", "strength": "f8"})
_PHASES = [_str(lib.setae_phase_name(i)) for i in range(5)]
_STATES = [_str(lib.setae_pillar_state_name(i)) for i in range(3)]


def _copy_rows(ptr, n, dtype):
    if n == 0:
        return np.zeros(0, dtype=dtype)
    return np.frombuffer(ffi.buffer(ptr, n * dtype.itemsize), dtype=dtype).copy()


def _same(x, y, cols):
    for c in cols:
        a, b = x[c], y[c]
        if not (a == b or (c == "delta" and math.isnan(a) and math.isnan(b))):
            return False
    return True


def _homogenized_rows(raw):
    """The rows the CLI's CSV writes (src/lib/io/output.c, write_rows): at one t with an event
    row among them, the event row alone; an exact duplicate of the row written before dropped."""
    keep = []
    last = None
    n = len(raw)
    cols = ("t", "delta", "a", "Q", "phase")
    k = 0
    while k < n:
        j, ev = k, n
        while j < n and raw["t"][j] == raw["t"][k]:
            if raw["is_event"][j]:
                ev = j
            j += 1
        for i in ([ev] if ev < n else range(k, j)):
            if last is not None and _same(raw[last], raw[i], cols):
                continue
            keep.append(i)
            last = i
        k = j
    r = raw[keep]
    out = np.zeros(len(r), dtype=[("t", "f8"), ("delta", "f8"), ("a", "f8"), ("Q", "f8"),
                                  ("phase", "U8")])
    for c in ("t", "delta", "a", "Q"):
        out[c] = r[c]
    out["phase"] = [_PHASES[p] for p in r["phase"]]
    return out


def _discrete_rows(raw, d):
    """The rows of the CLI's CSV (src/lib/io/output_discrete.c): an exact duplicate of the row
    before dropped; the phase of each row from the library (setae_discrete_row_phase)."""
    cols = ("t", "delta", "a", "Q", "n_attached")
    keep = [k for k in range(len(raw)) if k == 0 or not _same(raw[k - 1], raw[k], cols)]
    r = raw[keep]
    out = np.zeros(len(r), dtype=[("t", "f8"), ("delta", "f8"), ("a", "f8"), ("Q", "f8"),
                                  ("n_attached", "i8"), ("phase", "U9")])
    for c in cols:
        out[c] = r[c]
    out["phase"] = [_str(lib.setae_discrete_row_phase(d, k)) for k in keep]
    return out


def _run_homogenized(sc, ot, pt, npts, summary_only=False):
    _check_scene(sc)
    pp = ffi.new("setae_solver **")
    st = lib.setae_solver_create(sc._p, pp)
    if st != 0:
        raise _run_failed(sc, st, _str(lib.setae_strerror(st)))
    sv = pp[0]
    err = ffi.new("char[]", _ERRLEN)
    try:
        if summary_only:
            st = lib.setae_solver_set_summary_only(sv, 1)
        if st == 0 and ot is not None:
            st = lib.setae_solver_set_output_times(sv, len(ot), ffi.from_buffer("double[]", ot))
        if st == 0 and pt is not None:
            st = lib.setae_solver_set_pressure_times(sv, len(pt), ffi.from_buffer("double[]", pt),
                                                     npts)
        if st != 0:
            raise _run_failed(sc, st, _str(lib.setae_strerror(st)))
        st = lib.setae_solver_run(sv)
        if st != 0:
            raise _run_failed(sc, st, _str(lib.setae_solver_message(sv)))
        st = (lib.setae_summary_check_finite(lib.setae_solver_summary(sv), err, _ERRLEN)
              if summary_only else lib.setae_output_check_finite(sv, err, _ERRLEN))
        if st != 0:
            raise SolverError("%s: %s" % (sc.path, _str(err)), "invalid", detail=_str(err))
        if summary_only:
            return _visit_json(lib.setae_summary_visit, sc._p, sv)
        js = ffi.new("char **")
        st = lib.setae_summary_json(sc._p, sv, js)
        text = _take_string(js)
        if st != 0:
            raise _run_failed(sc, st, _str(lib.setae_strerror(st)))
        summary = json.loads(text)
        rows = _homogenized_rows(_copy_rows(lib.setae_solver_rows(sv), lib.setae_solver_nrows(sv),
                                            _ROW))
        prs = None
        if pt is not None:
            prs = _copy_rows(lib.setae_solver_pressure(sv), lib.setae_solver_npressure(sv), _PROW)
        return Result(sc, summary, rows, pressure=prs, pressure_points=npts,
                      output_times=ot)
    finally:
        lib.setae_solver_free(pp)


def _run_discrete(sc, ot, lt, summary_only=False):
    pd = ffi.new("setae_discrete **")
    msg = ffi.new("char[]", _ERRLEN)
    st = lib.setae_discrete_create(sc._p, pd, msg, _ERRLEN)
    if st != 0:
        raise _run_failed(sc, st, _str(msg) or _str(lib.setae_strerror(st)))
    d = pd[0]
    try:
        if summary_only:
            st = lib.setae_discrete_set_output_times(d, 1, ffi.new("double[1]", [0.0]))
            if st == 0:
                st = lib.setae_discrete_set_event_rows(d, 0)
        elif ot is not None:
            st = lib.setae_discrete_set_output_times(d, len(ot), ffi.from_buffer("double[]", ot))
        if st == 0 and lt is not None:
            st = lib.setae_discrete_set_pillar_times(d, len(lt), ffi.from_buffer("double[]", lt))
        if st != 0:
            raise _run_failed(sc, st, _str(lib.setae_strerror(st)))
        st = lib.setae_discrete_run(d)
        if st != 0:
            raise _run_failed(sc, st, _str(lib.setae_discrete_message(d)))
        st = (lib.setae_discrete_summary_check_finite(lib.setae_discrete_get_summary(d), sc._p,
                                                      msg, _ERRLEN)
              if summary_only else lib.setae_discrete_check_finite(d, sc._p, msg, _ERRLEN))
        if st != 0:
            raise SolverError("%s: %s" % (sc.path, _str(msg)), "invalid", detail=_str(msg))
        if summary_only:
            return _visit_json(lib.setae_discrete_summary_visit, sc._p, d)
        js = ffi.new("char **")
        st = lib.setae_discrete_summary_json(sc._p, d, js)
        text = _take_string(js)
        if st != 0:
            raise _run_failed(sc, st, _str(lib.setae_strerror(st)))
        summary = json.loads(text)
        rows = _discrete_rows(_copy_rows(lib.setae_discrete_rows(d), lib.setae_discrete_nrows(d),
                                         _DROW), d)
        pil = None
        if lt is not None:
            raw = _copy_rows(lib.setae_discrete_pillar_rows(d), lib.setae_discrete_npillar_rows(d),
                             _LROW)
            pil = np.zeros(len(raw), dtype=[("t", "f8"), ("x", "f8"), ("y", "f8"), ("P", "f8"),
                                            ("delta", "f8"), ("state", "U8"),
                                            ("strength", "f8")])
            for c in ("t", "x", "y", "P", "delta", "strength"):
                pil[c] = raw[c]
            pil["state"] = [_STATES[s] for s in raw["state"]]
        return Result(sc, summary, rows, pillars=pil, output_times=ot)
    finally:
        lib.setae_discrete_free(pd)


class Result:
    """One run: .summary (dict, the keys of 'setae run --format json' after scene and csv; a
    value that does not apply is None, as JSON's null), .rows (structured array, the columns of
    the CLI's CSV: t, delta, a, Q, phase; or t, delta, a, Q, n_attached, phase for a discrete scene;
    delta may be NaN on a detached row under force control, as the CSV's "nan")."""

    def __init__(self, scene, summary, rows, pressure=None, pressure_points=101, pillars=None,
                 output_times=None):
        self._scene = scene
        self.summary = summary
        self.rows = rows
        self._pressure = pressure
        self._npts = pressure_points
        self._pillars = pillars
        self._ot = output_times

    @property
    def discrete(self):
        return self._scene.discrete

    def _at(self, table, t, name):
        if t is None:
            return table
        tt = _times(name, np.atleast_1d(np.asarray(t)))
        return table[np.isin(table["t"], tt)]

    def pressure(self, t=None, points=None):
        """The pressure profiles p(r, t) (structured t, r, p; r from 0 to a(t)) at the time(s) t:
        from the run's pressure_times, or from a run of the same scene with these times (the
        homogenized engine only). Times past the end of the run have no profile."""
        if self.discrete:
            raise ValueError("pressure: a discrete scene has pillar snapshots (Result.pillars)")
        npts = self._npts if points is None else points
        if self._pressure is not None and npts == self._npts and (
                t is None or np.all(np.isin(np.atleast_1d(t), self._pressure["t"]))):
            return self._at(self._pressure, t, "pressure(t)")
        if t is None:
            raise ValueError("pressure: give the times t (the run asked for no profiles)")
        tt = _times("pressure(t)", np.atleast_1d(np.asarray(t)))
        r = self._scene.run(output_times=self._ot, pressure_times=tt, pressure_points=npts)
        return r._pressure

    def pillars(self, t=None):
        """Every pillar (structured t, x, y, P, delta, state, strength) at the time(s) t: from
        the run's pillar_times, or from a run of the same scene with these times (discrete scenes
        only)."""
        if not self.discrete:
            raise ValueError("pillars: a homogenized scene has pressure profiles "
                             "(Result.pressure)")
        if self._pillars is not None and (
                t is None or np.all(np.isin(np.atleast_1d(t), self._pillars["t"]))):
            return self._at(self._pillars, t, "pillars(t)")
        if t is None:
            raise ValueError("pillars: give the times t (the run asked for no snapshots)")
        tt = _times("pillars(t)", np.atleast_1d(np.asarray(t)))
        return self._scene.run(output_times=self._ot, pillar_times=tt)._pillars

    def __repr__(self):
        return "setae.Result(%r, %d rows)" % (self._scene.path, len(self.rows))


# ---- sweeps ----------------------------------------------------------------------------------

def _sweep_values(key, values):
    a = np.asarray(values)
    if a.dtype == object or a.dtype == np.bool_ or not (np.issubdtype(a.dtype, np.floating) or
                                                        np.issubdtype(a.dtype, np.integer)):
        raise TypeError("sweep: %s: expected real numbers, got an array of dtype %s"
                        % (key, a.dtype))
    if a.ndim != 1:
        raise ValueError("sweep: %s: expected a 1-D array of values, got shape %s"
                         % (key, a.shape))
    if a.size == 0:
        raise ValueError("sweep: %s: no values (an empty sweep)" % key)
    a = a.astype(np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError("sweep: %s: every value must be finite, got %r"
                         % (key, a[~np.isfinite(a)][0]))
    return a


def _sweep_point(scene, keys, x, rtol):
    """One point as 'setae sweep' runs it (src/lib/sweep/run.c): a fresh copy with the keys set
    in the order given, the summary only. (status, message, summary dict)."""
    try:
        sc = scene._with_rtol(rtol)
        err = ffi.new("char[]", _ERRLEN)
        for k, v in zip(keys, x):
            st = lib.setae_scene_set_param(sc._p, _cstr("key", k), float(v), err, _ERRLEN)
            if st != 0:
                return _status_name(st), _str(err), None
        if sc.discrete:
            s = _run_discrete(sc, None, None, summary_only=True)
        else:
            s = _run_homogenized(sc, None, None, 101, summary_only=True)
        return "ok", "", s
    except SetaeError as e:
        # the library's line without the "FILE: status: " prefix of a run's error, as the
        # sweep's row has it
        return e.status or "invalid", e.detail, None


def sweep(scene, vary, threads=None, rtol=None):
    """Runs SCENE at every point of the grid of VARY ({key: 1-D values}, the keys of
    'setae sweep'; several keys make a row-major grid, the first key varying slowest) on
    THREADS Python threads (default: the CPU count; the library runs with the GIL released),
    and returns a structured array with one row per point, in grid order: the varied keys,
    status ("ok" or the error's name), message, and every key of the points' summaries (the
    ordered union). Numbers and integers are float64, text is str; a failed point's cells, and
    a value that does not apply (the CLI's "nan" or empty cell), are NaN (or "" for text)."""
    if not isinstance(scene, Scene):
        raise TypeError("sweep: expected a setae.Scene, got %s" % type(scene).__name__)
    if not isinstance(vary, dict):
        raise TypeError("sweep: expected a dict {key: values}, got %s" % type(vary).__name__)
    if not vary:
        raise ValueError("sweep: no keys to vary (an empty sweep)")
    keys = list(vary)
    for k in keys:
        if not isinstance(k, str):
            raise TypeError("sweep: keys are str ('section.key'), got %s" % type(k).__name__)
        scene[k]  # an unknown key, or one that does not apply: SceneError now
    vals = [_sweep_values(k, vary[k]) for k in keys]
    if threads is None:
        threads = os.cpu_count() or 1
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1:
        raise ValueError("sweep: threads: expected an integer >= 1, got %r" % (threads,))
    if rtol is not None:
        scene._with_rtol(rtol)
    grids = np.meshgrid(*vals, indexing="ij")
    points = np.stack([g.ravel() for g in grids], axis=1)
    if threads == 1:
        res = [_sweep_point(scene, keys, x, rtol) for x in points]
    else:
        with ThreadPoolExecutor(max_workers=int(threads)) as pool:
            res = list(pool.map(lambda x: _sweep_point(scene, keys, x, rtol), points))
    cols, kind = [], {}
    for _, _, s in res:
        for k, v in (s or {}).items():
            if k not in kind:
                cols.append(k)
                kind[k] = None
            if v is not None and kind[k] is None:
                kind[k] = "text" if isinstance(v, str) else "num"
    reserved = set(keys) | {"status", "message"}
    names = keys + ["status", "message"] + [c for c in cols if c not in reserved]
    w_status = max(len(r[0]) for r in res)
    w_msg = max([len(r[1]) for r in res] + [1])
    w_text = {c: max([len(s[c]) for _, _, s in res if s and isinstance(s.get(c), str)] + [1])
              for c in cols if kind[c] == "text"}
    dt = [(k, "f8") for k in keys] + [("status", "U%d" % w_status), ("message", "U%d" % w_msg)]
    dt += [(c, "U%d" % w_text[c] if kind[c] == "text" else "f8") for c in names[len(keys) + 2:]]
    out = np.zeros(len(res), dtype=dt)
    for i, (status, message, s) in enumerate(res):
        for j, k in enumerate(keys):
            out[k][i] = points[i, j]
        out["status"][i] = status
        out["message"][i] = message
        for c in names[len(keys) + 2:]:
            v = (s or {}).get(c)
            if kind[c] == "text":
                out[c][i] = v if isinstance(v, str) else ""
            else:
                out[c][i] = float(v) if v is not None and not isinstance(v, (str, list)) \
                    else math.nan
    return out


# ---- formulas --------------------------------------------------------------------------------

def formulas(scene, rtol=None, rtol_check=None):
    """The closed-form results of the paper against the converged solver, as 'setae formulas'
    (a structured array: label, quantity, unit, value, converged, check, rel_diff, convergence,
    predicted, verdict, reason). SceneError when no formula applies to the scene (the library's
    reason) or the scene is refused; SolverError when the converged run failed."""
    if not isinstance(scene, Scene):
        raise TypeError("formulas: expected a setae.Scene, got %s" % type(scene).__name__)
    _check_scene(scene)
    pf = ffi.new("setae_formulas **")
    st = lib.setae_formulas_create(scene._p, pf)
    if st != 0:
        raise _run_failed(scene, st, _str(lib.setae_strerror(st)))
    try:
        f = pf[0]
        if rtol is not None or rtol_check is not None:
            r = 1e-10 if rtol is None else _real("rtol", rtol)
            rc = 1e-12 if rtol_check is None else _real("rtol_check", rtol_check)
            if lib.setae_formulas_set_rtol(f, r, rc) != 0:
                raise ValueError("formulas: rtol and rtol_check must be in [1e-14, 1e-2] "
                                 "(rtol_check also 0), got %r, %r" % (r, rc))
        st = lib.setae_formulas_run(f)
        if st != 0:
            raise _run_failed(scene, st, _str(lib.setae_formulas_message(f)))
        why = lib.setae_formulas_why_none(f)
        if why != ffi.NULL:
            raise SceneError("%s: %s" % (scene.path, _str(why)), "unsupported", file=scene.path)
        n = lib.setae_formulas_nrows(f)
        rows = lib.setae_formulas_rows(f)
        recs = []
        for i in range(n):
            r = rows[i]
            recs.append((_str(lib.setae_formulas_label(r.id)), _str(lib.setae_formulas_quantity(r.id)),
                         _str(lib.setae_formulas_unit(r.id)), r.value, r.converged, r.check,
                         r.rel_diff, r.convergence, r.predicted,
                         _str(lib.setae_verdict_name(r.verdict)), _str(r.reason)))
        return np.array(recs, dtype=[("label", "U8"), ("quantity", "U32"), ("unit", "U8"),
                                     ("value", "f8"), ("converged", "f8"), ("check", "f8"),
                                     ("rel_diff", "f8"), ("convergence", "f8"),
                                     ("predicted", "f8"), ("verdict", "U16"), ("reason", "U80")])
    finally:
        lib.setae_formulas_free(pf)


# ---- fits ------------------------------------------------------------------------------------

_WEIGHTS = {"auto": 0, "scale": 1, "sigma": 2, "relative": 3}


def _column(name, a, n=None):
    a = np.asarray(a)
    if a.dtype == object or a.dtype == np.bool_ or not (np.issubdtype(a.dtype, np.floating) or
                                                        np.issubdtype(a.dtype, np.integer)):
        raise TypeError("%s: expected real numbers, got an array of dtype %s" % (name, a.dtype))
    if a.ndim != 1:
        raise ValueError("%s: expected a 1-D array, got shape %s" % (name, a.shape))
    if a.size == 0:
        raise ValueError("%s: no points" % name)
    if n is not None and a.size != n:
        raise ValueError("%s: expected %d values (one per point), got %d" % (name, n, a.size))
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError("%s: every value must be finite" % name)
    return a


def fit(scene, x, Q, start, sigma=None, axis="t", weights="auto", rtol=None):
    """Fits scene keys to a measured force curve, as 'setae fit' (setae_fit_scenes, one curve):
    x the times t (axis="t") or punch displacements delta (axis="delta"), Q the forces, sigma
    their standard deviations (optional), start {key: initial value} (the keys of
    scene[key]; at most 7). Returns a dict: estimate and se ({key: value}), corr (p x p array),
    converged, message, rms, rms_scaled, chi2_dof, iterations, runs, failed_runs, weights,
    misfit. SceneError for bad data or keys (the library's message), SolverError when the run at
    the start or the least squares failed."""
    if not isinstance(scene, Scene):
        raise TypeError("fit: expected a setae.Scene, got %s" % type(scene).__name__)
    if not isinstance(start, dict) or not start:
        raise ValueError("fit: start must be a non-empty dict {key: initial value}")
    if axis not in ("t", "delta"):
        raise ValueError("fit: axis must be 't' or 'delta', got %r" % (axis,))
    if weights not in _WEIGHTS:
        raise ValueError("fit: weights must be one of %s, got %r" % (", ".join(_WEIGHTS), weights))
    xs = _column("fit: x", x)
    qs = _column("fit: Q", Q, len(xs))
    sg = None if sigma is None else _column("fit: sigma", sigma, len(xs))
    keys = list(start)
    for k in keys:
        if not isinstance(k, str):
            raise TypeError("fit: keys are str ('section.key'), got %s" % type(k).__name__)
    vals = [_real(k, start[k]) for k in keys]
    curve = ffi.new("setae_curve *")
    curve.axis = 0 if axis == "t" else 1
    curve.n = len(xs)
    curve.x = ffi.from_buffer("double[]", xs)
    curve.Q = ffi.from_buffer("double[]", qs)
    curve.sigma = ffi.NULL if sg is None else ffi.from_buffer("double[]", sg)
    sets = ffi.new("setae_fit_set[1]")
    sets[0].scene = scene._p
    sets[0].curve = curve
    ckeys = [ffi.new("char[]", _cstr("key", k)) for k in keys]
    kp = ffi.new("const char *[]", ckeys)
    st0 = ffi.new("double[]", vals)
    opt = ffi.new("setae_scene_fit_options *")
    opt.weights = _WEIGHTS[weights]
    if rtol is not None:
        opt.rtol = _real("rtol", rtol)
    res = ffi.new("setae_scene_fit_result *")
    st = lib.setae_fit_scenes(1, sets, len(keys), kp, st0, opt, res)
    msg = _str(res.message)
    if st != 0:
        text = "%s: %s" % (scene.path, msg or _str(lib.setae_strerror(st)))
        if st == _SETAE_ERR_SOLVER:
            raise SolverError(text, "solver")
        raise SceneError(text, _status_name(st), file=scene.path)
    p = res.p
    return {"estimate": {k: res.estimate[i] for i, k in enumerate(keys)},
            "se": {k: res.se[i] for i, k in enumerate(keys)},
            "corr": np.array([[res.corr[i * p + j] for j in range(p)] for i in range(p)]),
            "converged": bool(res.converged), "message": msg, "rms": res.rms,
            "rms_scaled": res.rms_scaled,
            "chi2_dof": res.chi2_dof if res.weights == _WEIGHTS["sigma"] else None,
            "iterations": int(res.iterations), "runs": int(res.runs),
            "failed_runs": int(res.failed_runs),
            "weights": _str(lib.setae_fit_weights_name(res.weights)),
            "misfit": bool(res.misfit), "n": int(res.n)}


def material_fit(x=None, E=None, E_loss=None, path=None, units=None, nu=None, terms=0):
    """A Prony series fitted to measured moduli, as 'setae material fit' (setae_fit_prony):
    either arrays x (t [s] for a relaxation E(t); omega [rad/s] with E_loss for dynamic data
    E'(omega), E''(omega)) and E in Pa, or path= a data file (the CLI's formats; units and nu as
    its --units and --nu). terms: at most this many terms (0: auto). Returns a dict: E_inf,
    E_0, rho, E, tau, g (arrays, tau descending), rms, rms_nnls, iterations, refined, misfit.
    SceneError for bad data (the loader's FILE:LINE message), SolverError when no fit."""
    if isinstance(terms, bool) or not isinstance(terms, numbers.Integral) or not \
            0 <= terms <= 200:
        raise ValueError("material_fit: terms must be an integer from 0 (auto) to 200, got %r"
                         % (terms,))
    opts = ffi.new("setae_fit_options *")
    opts.terms = int(terms)
    err = ffi.new("char[]", _ERRLEN)
    data = ffi.new("setae_fit_data *")
    keep = []
    loaded = False
    if path is not None:
        if x is not None or E is not None or E_loss is not None:
            raise ValueError("material_fit: give either path or the arrays x, E (, E_loss)")
        nuv = math.nan if nu is None else _real("nu", nu)
        st = lib.setae_fit_data_load_nu(_cstr("file name", os.fspath(path)),
                                        ffi.NULL if units is None else _cstr("units", units), nuv,
                                        data,
                                        err, _ERRLEN)
        if st != 0:
            raise SceneError(_str(err) or _str(lib.setae_strerror(st)), _status_name(st),
                             file=os.fspath(path))
        loaded = True
        name = os.fspath(path)
    else:
        if x is None or E is None:
            raise ValueError("material_fit: give the arrays x and E (or path)")
        xs = _column("material_fit: x", x)
        es = _column("material_fit: E", E, len(xs))
        e2 = None if E_loss is None else _column("material_fit: E_loss", E_loss, len(xs))
        keep = [xs, es, e2]
        data.kind = 0 if e2 is None else 1
        data.n = len(xs)
        data.x = ffi.from_buffer("double[]", xs)
        data.E = ffi.from_buffer("double[]", es)
        data.E2 = ffi.NULL if e2 is None else ffi.from_buffer("double[]", e2)
        data.x_scale = 1.0
        data.E_scale = 1.0
        data.nu = math.nan
        name = "<arrays>"
    r = ffi.new("setae_fit_result *")
    try:
        st = lib.setae_fit_prony(data, opts, r, err, _ERRLEN)
        if st != 0:
            text = "%s: %s" % (name, _str(err) or _str(lib.setae_strerror(st)))
            if st == _SETAE_ERR_SOLVER:
                raise SolverError(text, "solver")
            raise SceneError(_str(err) or text, _status_name(st), file=name)
        n = r.n
        out = {"E_inf": r.E_inf, "E_0": r.E_0, "rho": r.E_inf / r.E_0,
               "E": np.array([r.E[i] for i in range(n)]),
               "tau": np.array([r.tau[i] for i in range(n)]),
               "g": np.array([r.g[i] for i in range(n)]),
               "rms": r.rms, "rms_nnls": r.rms_nnls, "iterations": int(r.iterations),
               "refined": bool(r.refined), "misfit": bool(r.misfit),
               "E_inf_se": r.E_inf_se, "rho_se": r.rho_se}
        lib.setae_fit_result_clear(r)
        return out
    finally:
        if loaded:
            lib.setae_fit_data_clear(data)
        del keep
