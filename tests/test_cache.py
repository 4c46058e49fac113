"""The store, with the symbolic models in it: hits for the same arm, new keys for new inputs
and new code, and never a crash."""
import json

import pytest
import sympy as sp

from derivations import store
from derivations.symbolic import codec, model
from derivations.spec.assignment import Link, Robot, load
from derivations.symbolic.derivation import derivation
from derivations.symbolic.derivation import model as stored_model
from derivations.notation import latex
from tests.conftest import HOMEWORK, ROOT

l, m, g = sp.symbols("l m g", positive=True)


def arm(mass=m) -> Robot:
    return Robot(links=(Link(l, mass, l / 2, mass * l**2 / 12),) * 3, gravity=(0, -g))


MODEL_CODE = ("derivations.symbolic.model", "derivations.symbolic.codec")


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv(store.ENV_DIRECTORY, str(tmp_path))
    monkeypatch.delenv(store.ENV_BYPASS, raising=False)
    return tmp_path / "models"


def key(robot: Robot) -> str:
    return store.digest(codec.robot_material(robot), code=MODEL_CODE)


def entry_of(robot: Robot):
    return store.path("models", key(robot))


@pytest.fixture
def derive_calls(monkeypatch):
    """Count the derivations actually run."""
    calls = []
    real = model.derive

    def counting(robot, **kwargs):
        calls.append(robot)
        return real(robot, **kwargs)
    monkeypatch.setattr(model, "derive", counting)
    return calls


def no_derive(monkeypatch):
    def fail(robot, **kwargs):
        raise AssertionError("derive() was called: the cache missed")
    monkeypatch.setattr(model, "derive", fail)


def test_second_derivation_of_the_same_arm_is_read_from_the_cache(folder, monkeypatch):
    first = stored_model(arm())
    entry = entry_of(arm())
    assert entry.parent == folder and entry.is_file()
    no_derive(monkeypatch)
    assert stored_model(arm()) == first


def test_an_assignment_with_the_same_arm_does_not_re_derive(folder, monkeypatch):
    """homework_moving has the homework's arm (its last link's com and inertia spelt out)."""
    d = derivation(load(HOMEWORK))
    no_derive(monkeypatch)
    moving = derivation(load(ROOT / "data" / "homework_moving.yaml"))
    assert moving.model == d.model
    assert len(list(folder.glob("*.json"))) == 1


# The planar assignments: a spatial arm's model is not stored (symbolic.chain derives it each
# time, faster than the store reads a planar one back).
PLANAR = [p for p in sorted((ROOT / "data").glob("*.yaml"))
          if not p.stem.endswith("_claims") and "\n  links:" in p.read_text()]


@pytest.mark.parametrize("path", PLANAR, ids=lambda p: p.stem)
def test_a_cached_model_is_the_derived_one_exactly(folder, path):
    robot = load(path).robot
    derived = model.derive(robot)
    stored_model(robot)
    read = codec.load_model(entry_of(robot).read_text())
    assert read == derived
    for name in ("p", "J", "Jdot_qd", "M", "C", "g"):  # the same tree, so the same printing
        assert latex(getattr(read, name)) == latex(getattr(derived, name)), name


def test_a_different_mass_is_a_new_key_and_a_new_derivation(folder, derive_calls):
    stored_model(arm())
    heavier = arm(mass=2 * m)
    assert key(heavier) != key(arm())
    M = stored_model(heavier).M
    assert len(derive_calls) == 2 and M == model.derive(heavier).M
    assert len(list(folder.glob("*.json"))) == 2


def test_the_key_covers_assumptions_and_code(monkeypatch):
    real_l = sp.Symbol("l", real=True)
    other = Robot(links=(Link(real_l, m, real_l / 2, m * real_l**2 / 12),) * 3, gravity=(0, -g))
    assert key(other) != key(arm())
    assert key(Robot(arm().links, (0, -2 * g))) != key(arm())
    before = key(arm())
    monkeypatch.setattr(store, "code_digest", lambda *modules: "another version of model.py")
    assert key(arm()) != before


def test_the_code_of_a_model_is_every_module_it_imports():
    """Found from the import statements: the deriving code, and nothing of the report."""
    code = store.sources(*MODEL_CODE)
    assert {"derivations.symbolic.model", "derivations.symbolic.kinematics",
            "derivations.symbolic.dynamics", "derivations.symbolic.trig",
            "derivations.spec.assignment", "derivations.symbolic.codec"} <= set(code)
    assert "derivations.symbolic.solutions" not in code
    assert not [c for c in code if c.startswith(("derivations.report", "derivations.checks"))]


@pytest.mark.parametrize("garbage", ["", "not json {", json.dumps({"format": 1}),
                                     "\x00\xff binary"])
def test_a_garbled_entry_is_re_derived_and_rewritten(folder, derive_calls, garbage):
    first = stored_model(arm())
    entry = entry_of(arm())
    entry.write_text(garbage, encoding="latin-1")
    assert stored_model(arm()) == first
    assert len(derive_calls) == 2
    codec.load_model(entry.read_text())  # whole again


def test_a_wrong_shape_in_an_entry_is_re_derived(folder, derive_calls):
    stored_model(arm())
    entry = entry_of(arm())
    data = json.loads(entry.read_text())
    data["fields"]["M"] = "ImmutableDenseMatrix([[Integer(1)]])"
    entry.write_text(json.dumps(data))
    assert stored_model(arm()).M.shape == (3, 3)
    assert len(derive_calls) == 2


@pytest.mark.parametrize("text", [
    "__import__('os').system('echo owned')",
    "eval('1')",
    "Function('f')(Symbol('x'))",
    "Float('0.5', precision=53)",
    "sympy.Add(Integer(1), Integer(2))",
    "Symbol('x', evil=True)",
    "Symbol('x', positive='yes')",
    "(lambda: 1)()",
    "Integer(1) + Integer(2)",
    "ImmutableDenseMatrix([[Integer(1)], [Integer(1), Integer(2)]])",
    "Rational(1, 0)",
    "Symbol('x', commutative=False)",  # valid sympy, but no symbol of a model
    "Symbol('x', positive=False)",
    "Pow(Integer(10), Integer(1000000000))",  # reads fast, hangs whatever computes with it
    "Pow(Symbol('l', positive=True), Rational(1, 1000))",
    f"Integer({2 ** 5000})",
])
def test_the_reader_accepts_only_whitelisted_constructors(text):
    with pytest.raises(store.StoreError):
        codec.loads(text)


def test_an_entry_with_a_foreign_call_is_never_evaluated(folder, derive_calls, tmp_path):
    stored_model(arm())
    entry = entry_of(arm())
    marker = tmp_path / "owned"
    data = json.loads(entry.read_text())
    data["fields"]["g"] = f"__import__('pathlib').Path({str(marker)!r}).touch()"
    entry.write_text(json.dumps(data))
    assert stored_model(arm()).g.shape == (3, 1)
    assert not marker.exists() and len(derive_calls) == 2


def test_the_reader_reads_what_the_writer_writes():
    x = sp.Symbol("x", positive=True)
    for e in (sp.Rational(-3, 7) * sp.cos(x) + sp.sqrt(2) * x**2, sp.pi / 4 - sp.E,
              sp.atan(x) * sp.exp(x) * sp.log(x) + sp.tan(x) + sp.asin(x) - sp.acos(x),
              sp.Matrix([[1, x], [sp.sin(x), 0]])):
        assert codec.loads(codec.dumps(e)) == (sp.ImmutableMatrix(e) if e.is_Matrix else e)
    assert codec.loads("Add(Half(), One(), NegativeOne(), Zero())").doit() == sp.S.Half
    with pytest.raises(store.StoreError):
        codec.dumps(sp.Float(0.5) * x)


def test_no_cache_bypasses_it(folder, derive_calls, monkeypatch):
    monkeypatch.setenv(store.ENV_BYPASS, "1")
    stored_model(arm())
    stored_model(arm())
    assert len(derive_calls) == 2 and not folder.exists()


def test_an_unwritable_folder_only_loses_the_cache(tmp_path, monkeypatch, derive_calls):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv(store.ENV_DIRECTORY, str(blocker / "cache"))  # a folder under a file
    assert stored_model(arm()) == model.derive(arm())


def test_a_fifo_in_place_of_an_entry_is_replaced_not_read(folder, derive_calls):
    import os
    first = stored_model(arm())
    entry = entry_of(arm())
    entry.unlink()
    os.mkfifo(entry)  # reading it would block for ever
    assert stored_model(arm()) == first and len(derive_calls) == 2
    assert entry.is_file()


def test_the_tests_use_a_store_of_their_own(write_yaml, tmp_path):
    """conftest points DERIVATIONS_CACHE at a folder of this test process: what a derivation
    stores goes there, also from a command the tests start, and the project's .cache/ stays as
    it was."""
    import subprocess
    import sys
    from tests.conftest import REPOSITORY_CACHE, REPOSITORY_CACHE_AT_START, STORE, _snapshot
    assert store.directory() == STORE and not STORE.is_relative_to(ROOT)
    # arms of their own (no other test derives them), so that each has a model to store
    two_link = (ROOT / "data" / "two_link.yaml").read_text()
    before = _snapshot(STORE)
    derivation(load(write_yaml(two_link.replace("- {length: l1, mass: m1}",
                                                "- {length: l1, mass: m2, com: l1/4}"))))
    assert [p.split("/")[0] for p in set(_snapshot(STORE)) - set(before)] == ["models"]
    before = _snapshot(STORE)
    text = two_link.replace("- {length: l1, mass: m1}", "- {length: l1, mass: m2, com: l1/3}")
    done = subprocess.run([sys.executable, "-m", "derivations", "results", str(write_yaml(text)),
                           "--out", str(tmp_path / "out"), "--random-cases", "-1",
                           "--no-motion"], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert [p.split("/")[0] for p in set(_snapshot(STORE)) - set(before)] == ["models"]
    assert _snapshot(REPOSITORY_CACHE) == REPOSITORY_CACHE_AT_START
