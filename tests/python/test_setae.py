"""The Python binding (python/setae) against the CLI and its own rules (issue 23).

Environment (tests/CMakeLists.txt sets it): SETAE_LIBRARY (the build's libsetae.so), SETAE_CLI
(the build's setae program), SETAE_SRC (the source tree), SETAE_EXPECT_VERSION (the project
version), SETAE_SANITIZED=1 in the sanitizer build (the RSS test is skipped there)."""
import csv
import glob
import json
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import setae

SRC = os.environ.get("SETAE_SRC", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("SETAE_CLI")
MODELS = sorted(glob.glob(os.path.join(SRC, "models", "*.ini")))
SLP = os.path.join(SRC, "models", "winkler_slp.ini")
need_cli = pytest.mark.skipif(not CLI, reason="SETAE_CLI (the setae program) not given")


def cli(*args, cwd=None):
    return subprocess.run([CLI] + list(args), cwd=cwd, capture_output=True, text=True)


def test_version():
    want = os.environ.get("SETAE_EXPECT_VERSION")
    if want:
        assert setae.LIBRARY_VERSION == want
        assert setae.ABI_MAJOR == int(want.split(".")[0])


# ---- results equal to the CLI's, to the last digit, on every shipped scene ----

def read_csv(path):
    with open(path, newline="") as f:
        r = list(csv.reader(f))
    head = [h.split("[")[0].strip() for h in r[0]]
    return head, r[1:]


@need_cli
@pytest.mark.parametrize("path", MODELS, ids=[os.path.basename(p) for p in MODELS])
def test_run_equals_cli(path, tmp_path):
    out = tmp_path / "rows.csv"
    p = cli("run", path, "--format", "json", "-o", str(out), cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    want = json.loads(p.stdout)
    assert want.pop("scene") == path and want.pop("csv") == str(out)
    res = setae.Scene.load(path).run()
    assert list(res.summary.items()) == list(want.items())
    head, body = read_csv(out)
    rows = res.rows
    assert head == list(rows.dtype.names)
    assert len(body) == len(rows)
    for j, name in enumerate(head):
        col = [line[j] for line in body]
        if rows.dtype[name].kind == "U":
            assert col == list(rows[name])
        else:
            want_col = np.array([float(x) for x in col])
            assert np.array_equal(want_col, rows[name].astype(float), equal_nan=True), name
    assert not np.isnan(rows["t"]).any() and not np.isnan(rows["Q"]).any()


@need_cli
def test_pressure_equals_cli(tmp_path):
    out, pout = tmp_path / "r.csv", tmp_path / "p.csv"
    p = cli("run", SLP, "-o", str(out), "--pressure-at", "5,12.5", "--pressure-out", str(pout),
            "--pressure-points", "11")
    assert p.returncode == 0, p.stderr
    _, body = read_csv(pout)
    want = np.array([[float(x) for x in line] for line in body])
    res = setae.Scene.load(SLP).run(pressure_times=[5, 12.5], pressure_points=11)
    got = res.pressure()
    assert np.array_equal(np.stack([got["t"], got["r"], got["p"]], axis=1), want)
    # asked for afterwards: a run with those times gives the same profile
    again = setae.Scene.load(SLP).run().pressure(12.5, points=11)
    assert np.array_equal(again, got[got["t"] == 12.5])


@need_cli
def test_pillars_equal_cli(tmp_path):
    scene = os.path.join(SRC, "models", "discrete_sphere_halfspace.ini")
    out, pout = tmp_path / "r.csv", tmp_path / "p.csv"
    p = cli("run", scene, "-o", str(out), "--pillars-at", "1", "--pillars-out", str(pout))
    assert p.returncode == 0, p.stderr
    head, body = read_csv(pout)
    got = setae.Scene.load(scene).run().pillars(1.0)
    assert head == list(got.dtype.names) and len(body) == len(got) > 0
    for j, name in enumerate(head):
        col = [line[j] for line in body]
        if got.dtype[name].kind == "U":
            assert col == list(got[name])
        else:
            assert np.array_equal(np.array([float(x) for x in col]), got[name], equal_nan=True)


# ---- keys and errors ----

def test_keys_read_and_set():
    s = setae.Scene.load(SLP)
    assert s["protocol.V"] == 0.02
    s["protocol.V"] = 0.1
    assert s["protocol.V"] == 0.1
    assert s.run().summary["V"] == 0.1


@need_cli
def test_reader_message_is_the_clis(tmp_path):
    bad = tmp_path / "bad.ini"
    bad.write_text(open(SLP).read().replace("dl_max = 0.06666666667", "dl_max = -1"))
    p = cli("run", str(bad))
    assert p.returncode == 2
    with pytest.raises(setae.SceneError) as e:
        setae.Scene.load(str(bad))
    assert p.stderr.strip() == "setae: " + str(e.value)
    assert e.value.file == str(bad) and e.value.key == "adhesion.dl_max"
    assert e.value.line == bad.read_text().splitlines().index("dl_max = -1") + 1
    with pytest.raises(setae.SceneError) as e2:
        setae.Scene.from_text(bad.read_text(), name=str(bad))
    assert str(e2.value) == str(e.value)


def test_bad_keys_and_values():
    s = setae.Scene.load(SLP)
    with pytest.raises(setae.SceneError) as e:
        s["protocol.nope"] = 1
    assert e.value.key == "protocol.nope" and "protocol.nope" in str(e.value)
    with pytest.raises(setae.SceneError) as e:
        s["foundation.spacing"]  # a discrete array's key on a Winkler scene
    assert "foundation.spacing" in str(e.value)
    with pytest.raises(setae.SceneError) as e:
        s["protocol.V"] = -1
    assert e.value.file == SLP and e.value.line == 22 and e.value.key == "protocol.V"
    assert "refused" in str(e.value)
    assert s["protocol.V"] == 0.02  # a refused call changes nothing
    with pytest.raises(setae.SceneError):
        s["protocol.V"] = float("nan")
    with pytest.raises(TypeError):
        s["protocol.V"] = "0.1"
    with pytest.raises(TypeError):
        s["protocol.V"] = True
    with pytest.raises(TypeError):
        s[3] = 1.0
    for k in ("protocol.V\0x", "\udcff"):  # not cut at the NUL, no encoding error
        with pytest.raises(setae.SceneError):
            s[k] = 0.1
    with pytest.raises(setae.SceneError):
        setae.Scene.load(SLP + "\0x")
    with pytest.raises(setae.SceneError) as e:
        setae.Scene.from_text("[material]\n\0")
    assert e.value.line == 2
    with pytest.raises(setae.SceneError):
        setae.Scene.load(os.path.join(SRC, "no such file.ini"))
    with pytest.raises(TypeError):
        setae.Scene.from_text(b"[material]")
    with pytest.raises(setae.SceneError):
        setae.Scene.from_text("[material\n")
    with pytest.raises(ValueError):
        s.run(rtol=1.0)


@need_cli
def test_solver_error_names_the_flag(tmp_path):
    """p_c = 1e20: an incubation beyond what IDA can follow (tests/cli_test.sh): the CLI exits 3
    with IDA's flag; the binding raises SolverError with the same line, and no result."""
    bad = tmp_path / "huge_pc.ini"
    text = open(os.path.join(SRC, "models", "schapery_winkler.ini")).read()
    text = "\n".join("p_c = 1e20" if line.startswith("p_c =") else line
                     for line in text.splitlines()) + "\n"
    bad.write_text(text)
    p = cli("run", str(bad), "-o", str(tmp_path / "x.csv"))
    assert p.returncode == 3 and "IDA_" in p.stderr
    with pytest.raises(setae.SolverError) as e:
        setae.Scene.load(str(bad)).run()
    assert "IDA_" in str(e.value) and e.value.status == "solver"
    assert p.stderr.strip() == "setae: " + str(e.value)
    # in a sweep the point fails with the solver's message and shows no number
    out = setae.sweep(setae.Scene.load(str(bad)), {"adhesion.p_c": [1e20]}, threads=1)
    assert out["status"][0] == "solver" and "IDA_" in out["message"][0]
    assert out.dtype.names == ("adhesion.p_c", "status", "message")  # no cell has a number
    m = tmp_path / "map.csv"
    p = cli("sweep", str(bad), "--vary", "adhesion.p_c=1e20", "--out", str(m))
    head, body = read_csv(m)
    assert head == list(out.dtype.names) and body[0][1:] == ["solver", out["message"][0]]


def test_bad_arrays():
    s = setae.Scene.load(SLP)
    with pytest.raises(ValueError):
        s.run(output_times=[[0, 1], [2, 3]])
    with pytest.raises(TypeError):
        s.run(output_times=["a", "b"])
    with pytest.raises(TypeError):
        s.run(output_times=[True, False])
    with pytest.raises(ValueError):
        s.run(output_times=[0, float("nan"), 2])
    with pytest.raises(ValueError):
        s.run(output_times=[0, float("inf")])
    with pytest.raises(ValueError):
        s.run(output_times=[2, 1])
    with pytest.raises(ValueError):
        s.run(output_times=[-1, 1])
    with pytest.raises(ValueError):
        s.run(output_times=[])
    with pytest.raises(ValueError):
        s.run(pillar_times=[1])  # not a discrete scene
    with pytest.raises(ValueError):
        s.run(pressure_times=[1], pressure_points=1)
    with pytest.raises(ValueError):
        setae.sweep(s, {})
    with pytest.raises(ValueError):
        setae.sweep(s, {"protocol.V": []})
    with pytest.raises(ValueError):
        setae.sweep(s, {"protocol.V": np.ones((2, 2))})
    with pytest.raises(ValueError):
        setae.sweep(s, {"protocol.V": [0.1, np.nan]})
    with pytest.raises(TypeError):
        setae.sweep(s, {"protocol.V": ["0.1"]})
    with pytest.raises(TypeError):
        setae.sweep(s, [("protocol.V", [0.1])])
    with pytest.raises(setae.SceneError):
        setae.sweep(s, {"protocol.nope": [0.1]})
    with pytest.raises(ValueError):
        setae.sweep(s, {"protocol.V": [0.1]}, threads=0)


def test_output_times():
    t = np.linspace(0, 20, 11)
    r = setae.Scene.load(SLP).run(output_times=t)
    assert set(t) <= set(r.rows["t"])


# ---- threads ----

def gil_trial(scene):
    """(the run's seconds, the longest pause of the main thread's loop meanwhile)"""
    done = threading.Event()
    took = []

    def work():
        t0 = time.monotonic()
        scene.run()
        took.append(time.monotonic() - t0)
        done.set()

    th = threading.Thread(target=work)
    gaps, last = [0.0], time.monotonic()
    th.start()
    while not done.is_set():
        now = time.monotonic()
        gaps.append(now - last)
        last = now
    th.join()
    return took[0], max(gaps)


def test_gil_released():
    """While one thread is inside a long library call, the main thread keeps running: with the
    GIL held through the call its loop would pause for the whole run. (Up to 3 trials, against
    a loaded machine's scheduling.)"""
    s = setae.Scene.load(os.path.join(SRC, "models", "array_rect_361.ini"))
    for _ in range(3):
        took, gap = gil_trial(s)
        assert took > 10 * sys.getswitchinterval()
        if gap < 0.5 * took:
            break
    assert gap < 0.5 * took, (gap, took)


def test_threaded_sweep_equals_serial():
    s = setae.Scene.load(os.path.join(SRC, "models", "sweep_slp.ini"))
    vary = {"protocol.V": np.logspace(-3, -1, 6), "adhesion.dl_max": [0.02, 0.05, 0.08]}
    serial = setae.sweep(s, vary, threads=1)
    threaded = setae.sweep(s, vary, threads=4)
    assert serial.dtype == threaded.dtype and len(serial) == 18
    assert serial.tobytes() == threaded.tobytes()
    assert (serial["status"] == "ok").all()
    # grid order: the first key slowest
    assert serial["protocol.V"][0] == serial["protocol.V"][2] == 1e-3
    # threads running whole scenes at once give the serial results too
    scenes = [os.path.join(SRC, "models", m) for m in ("winkler_slp.ini", "fibrillar_step.ini",
                                                       "discrete_sphere_halfspace.ini",
                                                       "schapery_winkler.ini")] * 3
    one = [setae.Scene.load(p).run() for p in scenes]
    out = [None] * len(scenes)

    def job(i):
        out[i] = setae.Scene.load(scenes[i]).run()
    ths = [threading.Thread(target=job, args=(i,)) for i in range(len(scenes))]
    for th in ths:
        th.start()
    for th in ths:
        th.join()
    for a, b in zip(one, out):
        assert a.summary == b.summary and a.rows.tobytes() == b.rows.tobytes()


@need_cli
@pytest.mark.parametrize("model,key,vals", [
    ("sweep_slp.ini", "protocol.V", [0.001, 0.005, 0.02, 0.1, -1.0]),  # -1: refused
    ("discrete_sphere_halfspace.ini", "foundation.spacing", [2.5, 4.0, 6.0, 1.0])])  # 1 < 2b
def test_sweep_equals_cli_sweep(tmp_path, model, key, vals):
    scene = os.path.join(SRC, "models", model)
    m = tmp_path / "map.csv"
    p = cli("sweep", scene, "--vary", key + "=" + ",".join(map(repr, vals)), "--out", str(m),
            "--threads", "2")
    assert p.returncode == 0, p.stderr
    head, body = read_csv(m)
    got = setae.sweep(setae.Scene.load(scene), {key: vals}, threads=2)
    assert list(got["status"][:-1]) == ["ok"] * (len(vals) - 1) and got["status"][-1] != "ok"
    assert len(body) == len(got)
    for j, name in enumerate(head):
        for i, line in enumerate(body):
            v = got[name][i]
            if got.dtype[name].kind == "U":
                assert line[j] == v, name
            elif line[j] in ("", "nan"):
                assert np.isnan(v), name
            else:
                assert float(line[j]) == v, name


def test_sweep_failed_point_has_no_number():
    s = setae.Scene.load(SLP)
    out = setae.sweep(s, {"protocol.V": [0.02, -1.0]}, threads=1)
    assert out["status"][0] == "ok" and out["status"][1] == "invalid"
    assert "protocol.V" in out["message"][1]
    assert np.isnan(out["Q_pulloff"][1]) and np.isfinite(out["Q_pulloff"][0])


def test_formulas():
    rows = setae.formulas(setae.Scene.load(os.path.join(SRC, "models", "schapery_winkler.ini")))
    assert len(rows) > 0 and "61" in list(rows["label"])
    with pytest.raises(setae.SceneError):
        setae.formulas(setae.Scene.load(os.path.join(SRC, "models", "winkler_none.ini")))


# ---- memory ----

@pytest.mark.skipif(os.environ.get("SETAE_SANITIZED") == "1",
                    reason="RSS under AddressSanitizer is not the program's")
def test_no_leak_over_1e4_runs():
    s = setae.Scene.from_text(open(SLP).read().replace("n = 401", "n = 2"), name=SLP)

    def rss():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    for _ in range(1000):
        s.run()
    r0 = rss()
    for _ in range(9000):
        s.run()
    grown = rss() - r0
    # 9000 runs that each leaked even one 200-byte row would grow it by 1.8 MB
    assert grown < 1 << 20, grown


# ---- the library not found, or another one ----

def import_with(lib):
    env = dict(os.environ, SETAE_LIBRARY=lib,
               PYTHONPATH=os.pathsep.join([os.path.join(SRC, "python")] +
                                          os.environ.get("PYTHONPATH", "").split(os.pathsep)))
    return subprocess.run([sys.executable, "-c", "import setae"], env=env, capture_output=True,
                          text=True)


def test_import_errors(tmp_path):
    p = import_with(str(tmp_path / "libsetae.so.0"))
    assert p.returncode != 0 and "ImportError: setae: libsetae.so.0 not found" in p.stderr
    assert str(tmp_path) in p.stderr
    p = import_with("libm.so.6")
    assert p.returncode != 0 and "is not a libsetae of ABI 0" in p.stderr
    fake = os.environ.get("SETAE_FAKE_LIBRARY")  # a libsetae.so.1 stand-in (tests/CMakeLists.txt)
    if fake:
        p = import_with(fake)
        assert p.returncode != 0 and "found libsetae 1.0.0 (soname major 1)" in p.stderr, p.stderr


# ---- fits ----

def test_fit_recovers_the_scene_value():
    """A curve of the scene with dl_max = 1/15 (the shipped value), fitted from 0.1."""
    s = setae.Scene.load(SLP)
    r = s.run(output_times=np.linspace(0, 30, 61))
    start = s.copy()
    start["adhesion.dl_max"] = 0.1
    f = setae.fit(start, r.rows["t"], r.rows["Q"], {"adhesion.dl_max": 0.1})
    assert f["converged"], f["message"]
    assert abs(f["estimate"]["adhesion.dl_max"] / 0.06666666667 - 1) < 1e-8
    with pytest.raises(ValueError):
        setae.fit(start, r.rows["t"], r.rows["Q"][:-1], {"adhesion.dl_max": 0.1})
    with pytest.raises(ValueError):
        setae.fit(start, r.rows["t"], r.rows["Q"], {})
    with pytest.raises(setae.SceneError):
        setae.fit(start, r.rows["t"], r.rows["Q"], {"protocol.nope": 0.1})
    with pytest.raises(TypeError):
        setae.fit(start, r.rows["t"].astype(str), r.rows["Q"], {"adhesion.dl_max": 0.1})


def test_material_fit_one_term():
    """E(t) = E_inf (1 + 9 exp(-t/tau)), E_inf = 1 MPa, tau = 1 s: one term, E_0 = 10 MPa."""
    t = np.logspace(-2, 2, 30)
    m = setae.material_fit(t, 1e6 * (1 + 9 * np.exp(-t)))
    assert abs(m["E_inf"] / 1e6 - 1) < 1e-9 and abs(m["E_0"] / 1e7 - 1) < 1e-9
    assert len(m["tau"]) == 1 and abs(m["tau"][0] - 1) < 1e-9
    with pytest.raises(ValueError):
        setae.material_fit(t, np.ones(3))
    with pytest.raises(setae.SceneError):
        setae.material_fit(t[::-1], 1e6 * (1 + 9 * np.exp(-t[::-1])))  # x not increasing


# ---- the cdef's struct layouts are the compiler's ----

def test_abi_layout():
    exe = os.environ.get("SETAE_ABI_LAYOUT")
    if not exe:
        pytest.skip("SETAE_ABI_LAYOUT (tests/python/abi_layout.c) not given")
    from setae._lib import ffi
    out = subprocess.run([exe], capture_output=True, text=True, check=True).stdout
    n = 0
    for line in out.splitlines():
        struct, field, value = line.split()
        got = ffi.sizeof(struct) if field == "sizeof" else ffi.offsetof(struct, field)
        assert got == int(value), line
        n += 1
    assert n > 50
