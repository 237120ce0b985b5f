"""Scripts from Python: params of any type in, variables out, errors with positions,
the standard library, help, and python3 -m felt."""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import felt
from conftest import source_path


def test_variables_come_back_as_python_objects():
    v = felt.run_source("""
        param float r = 1;
        domain d((-2, -2, -2), (4, 4, 4), (0, 0, 0), 0.1, 0.1, 0.1);
        scalarfield ball = sphere((0, 0, 0), r);
        scalarcache c(d);
        cachewrite(c, ball);
        vector v = (1, 2, 3);
        int n = 3;
        float[] xs;
        xs[0] = 1.5;
        xs[1] = 2.5;
    """, params={"r": 1.5})
    assert v["r"] == 1.5 and v["n"] == 3 and v["v"] == (1.0, 2.0, 3.0)
    assert isinstance(v["ball"], felt.Field) and v["ball"]((0, 0, 0)) == 1.5
    assert isinstance(v["d"], felt.Domain) and v["d"].cells == (40, 40, 40)
    assert isinstance(v["c"], felt.Cache) and np.array_equal(v["c"].array(), felt.sample(v["ball"], v["d"]))
    assert np.array_equal(v["xs"], np.float32([1.5, 2.5]))


def test_python_values_go_into_scripts():
    rng = np.random.default_rng(0)
    blob = felt.mask(felt.sphere((0, 0, 0), 1))
    script = """
        param scalarfield density = 0;
        param domain region = domain((0, 0, 0), (1, 1, 1), (0, 0, 0), 1, 1, 1);
        param particles points = scatterparticles(region, 1, 0);
        float mass = integral(density, region);
        int n = count(points);
    """
    d = felt.Domain((-1.5, -1.5, -1.5), (3, 3, 3), cell_size=0.02)
    pts = felt.Particles(rng.uniform(size=(17, 3)))
    v = felt.run_source(script, params={"density": blob, "region": d, "points": pts})
    assert abs(v["mass"] - 4 / 3 * math.pi) < 0.01 and v["n"] == 17
    g = felt.run_source("float y = k * 2;", globals={"k": 21})
    assert g["y"] == 42


def test_run_a_file_with_params(tmp_path):
    (tmp_path / "s.felt").write_text('param int n = 1;\nparam string name = "a";\nprint(name, n * n);\n')
    v = felt.run(str(tmp_path / "s.felt"), params={"n": 7, "name": "seven"})
    assert v["n"] == 7


def test_print_goes_to_python_stdout(capsys):
    felt.run_source("print(1 + 2, (0.1 + 0.2));")
    felt.print(felt.identity(), (1, 2, 3))
    assert capsys.readouterr().out == "3 0.3\n<vectorfield> (1, 2, 3)\n"


def test_errors_carry_their_position():
    with pytest.raises(felt.ScriptError) as e:
        felt.run_source("float a = 1;\nfloat b = a + sphere((0, 0, 0), 1);\n", name="mine.felt")
    assert (e.value.file, e.value.line, e.value.column) == ("mine.felt", 2, 13)
    assert e.value.message == "cannot initialise float 'b' with a scalarfield"
    assert str(e.value).startswith("mine.felt:2:13: error: cannot initialise")
    with pytest.raises(felt.ScriptError) as e:
        felt.run_source('int a = 2;\nerror("stop here");\n')
    assert e.value.line == 2 and "stop here" in e.value.message
    with pytest.raises(felt.ScriptError, match="no param 'radius'"):
        felt.run_source("param float r = 1;", params={"radius": 2.0})
    with pytest.raises(felt.ScriptError, match="'r' is a float param; the value given is a shape"):
        felt.run_source("param float r = 1;", params={"r": felt.ls2shape(felt.sphere((0, 0, 0), 1),
                                                                          felt.Domain((-2, -2, -2), (4, 4, 4), cell_size=0.5))})
    with pytest.raises(felt.ScriptError, match="cannot read script"):
        felt.run("no_such_script.felt")
    assert issubclass(felt.ScriptError, felt.Error) and issubclass(felt.Error, RuntimeError)


def test_standard_library_functions():
    assert felt.cuberoot(27.0)((0, 0, 0)) == pytest.approx(3.0)
    assert felt.cuberoot(-8.0)((0, 0, 0)) == pytest.approx(-2.0)
    m = felt.outer(felt.identity(), felt.identity())
    ev = felt.eigenvalues(m)((1, 2, 2))                                  # outer(p, p): |p|^2, 0, 0
    assert ev == pytest.approx([9, 0, 0], abs=1e-4)
    with pytest.raises(TypeError, match="no function 'cuberoot'"):
        felt.cuberoot(felt.identity())
    assert felt.nacelle.__doc__.startswith("vectorfield nacelle(scalarfield Lo, scalarfield Lr, vectorfield Xn)")
    # An error inside the library names its line there.
    region = felt.Domain((-1, -1, -1), (2, 2, 2), cell_size=0.5)
    with pytest.raises(felt.Error, match=r"selma\.felt:\d+:\d+: error: selma2: scheme must be"):
        felt.selma2(felt.identity(), felt.constant((1, 0, 0)), 0.1, region, "bogus")


def test_help_is_felt_help():
    out = subprocess.run([os.environ.get("FELT_BINARY", "felt"), "help", "grad"], capture_output=True, text=True, check=True)
    assert felt.grad.__doc__ == out.stdout
    assert "ray-march" in felt.render.__doc__ and "shadowres" in felt.render.__doc__


def test_python_dash_m_felt(tmp_path):
    (tmp_path / "s.felt").write_text("param float a = 1;\nprint(a * 3);\n")
    env = dict(os.environ)
    r = subprocess.run([sys.executable, "-m", "felt", "run", "s.felt", "--set", "a=2"], capture_output=True, text=True, env=env)
    assert r.returncode == 0 and r.stdout == "6\n"
    bad = subprocess.run([sys.executable, "-m", "felt", "run", "missing.felt"], capture_output=True, text=True, env=env)
    assert bad.returncode == 2 and "cannot read script" in bad.stderr


def test_the_notes_scripts_run_from_python(capsys):
    v = felt.run(source_path("tests", "notes", "nacelle.felt"))
    printed = capsys.readouterr().out
    warp = v["Xnplus1"]
    for p in [(0.3, 0.2, 0.1), (-0.5, 0.4, 0.3)]:                     # Python's values, FELT's formatting
        felt.print(tuple(float(c) for c in warp(p)))
    assert capsys.readouterr().out == printed


def test_runs_take_the_command_lines_limits(tmp_path):
    with pytest.raises(felt.ScriptError, match="the step limit"):
        felt.run_source("while (true) {\n}\n", max_steps=1000)
    with pytest.raises(felt.ScriptError, match=r"stopped after 0.5 s \(the time limit\)"):
        felt.run_source("while (true) {\n}\n", time_limit=0.5)
    box = tmp_path / "box"
    box.mkdir()
    (tmp_path / "lib.felt").write_text("float shared = 4;\n")
    ball = "shape s = ls2shape(sphere((0, 0, 0), 0.5), domain((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.25));\n"
    with pytest.raises(felt.ScriptError, match="it is outside the sandbox"):
        felt.run_source(ball + f'writeshape(s, "{tmp_path}/out.ply");\n', sandbox=str(box))
    assert not (tmp_path / "out.ply").exists()
    with pytest.raises(felt.ScriptError, match="it is outside the sandbox"):
        felt.run_source(f'include "{tmp_path}/lib.felt";\n', sandbox=str(box))
    v = felt.run_source(f'include "{tmp_path}/lib.felt";\nfloat x = shared;\n', sandbox=str(box),
                        allow_read=[str(tmp_path)])
    assert v["x"] == 4
    # The sandbox ends with the run.
    felt.run_source(ball + f'writeshape(s, "{tmp_path}/out.ply");\n')
    assert (tmp_path / "out.ply").exists()


def test_ctrl_c_stops_a_run_with_keyboard_interrupt():
    import signal
    import threading
    import time
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):  # the time limit ends the test should Ctrl-C fail
        felt.run_source("while (true) {\n}\n", time_limit=60)
    timer.join()
    assert time.monotonic() - start < 60
    # Python's own handler is back: a second Ctrl-C outside FELT interrupts Python.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_script_text_obeys_the_file_size_limit():
    with pytest.raises(felt.ScriptError, match="bytes, more than the 67108864 allowed"):
        felt.run_source(" " * ((64 << 20) + 1))


def test_set_threads_refuses_negative_counts():
    with pytest.raises(ValueError, match="threads must be 0"):
        felt.set_threads(-1)
