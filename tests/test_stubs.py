"""The stubs `aes/_core.pyi` match the compiled module (`mypy.stubtest`), carry
the runtime's own doc text, and the package re-exports every public name.

The stub is generated (`cargo run -p aes-py --bin stub_gen`, checked by
`stub_gen --check` in `make test`) from the binding's declarations: the
pyo3-stub-gen registrations and the field lists of `py_record!`."""

from __future__ import annotations

import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import aes
import aes._core


def test_package_reexports_the_core():
    public = {name for name in aes._core.__all__}
    assert public <= set(aes.__all__)
    for name in aes.__all__:
        if name in _PYTHON_LAYER:
            continue
        assert getattr(aes, name) is getattr(aes._core, name)


#: Public names of the Python layer (not compiled): where each is defined.
_PYTHON_LAYER = {
    "SimulationResult": "aes.simulation",
    "load_scenario": "aes.simulation",
    "scenarios": "aes.simulation",
    "simulate": "aes.simulation",
    "sweep": "aes.sweeps",
    "sweep_summary": "aes.sweep_stats",
}


def test_python_layer_names_are_defined_where_documented():
    for name, module in _PYTHON_LAYER.items():
        assert name in aes.__all__
        assert getattr(aes, name).__module__ == module
        assert not hasattr(aes._core, name)


def test_classes_live_in_aes_core():
    for name in (
        "Vehicle",
        "Tuning",
        "Path",
        "PathSamples",
        "Capabilities",
        "ScenarioCapability",
        "InputError",
        "Target",
        "DrivableSpace",
        "StageCounts",
        "PathEvaluation",
        "EgoState",
        "StepOutput",
        "Aes",
    ):
        assert getattr(aes, name).__module__ == "aes._core"
    assert issubclass(aes.InputError, ValueError)


_ALLOWLIST = Path(__file__).resolve().parent.parent / ".mypy-stubtest-allowlist"


def test_stubs_match_the_runtime():
    pytest.importorskip("mypy.stubtest", reason="mypy is not installed")
    command = [sys.executable, "-m", "mypy.stubtest", "aes._core"]
    if _ALLOWLIST.exists():
        command += ["--allowlist", str(_ALLOWLIST)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr


def _stub_tree():
    import ast

    stub = Path(aes._core.__file__).with_name("_core.pyi")
    if not stub.exists():  # an installed wheel keeps the stub beside the package
        stub = Path(aes.__file__).with_name("_core.pyi")
    return ast.parse(stub.read_text())


def test_stub_docstrings_are_the_runtime_docstrings():
    """One source of doc text: every property and method documented in the
    stub has exactly the runtime `__doc__` (both come from the Rust docs)."""
    import ast

    checked = 0
    for node in _stub_tree().body:
        if not isinstance(node, ast.ClassDef):
            continue
        cls = getattr(aes._core, node.name)
        for item in node.body:
            if not isinstance(item, ast.FunctionDef) or item.name.startswith("__"):
                continue
            attribute = getattr(cls, item.name)
            if inspect.isfunction(attribute):  # defined by the Python layer (its own docstring)
                continue
            stub_doc = ast.get_docstring(item)
            runtime = inspect.getdoc(attribute)
            if stub_doc is None or item.name == "replace":  # replace's stub is generated per field
                continue
            assert stub_doc.strip() == (runtime or "").strip(), f"{node.name}.{item.name}"
            checked += 1
    assert checked > 100


def test_record_keywords_are_documented_in_the_class_docstring():
    for cls in (aes.Vehicle, aes.Tuning, aes.StateMachineTiming, aes.PlausibilityLimits, aes.TimeGapPolicy):
        doc = cls.__doc__ or ""
        for name in (cls.passenger_car() if cls is aes.Vehicle else cls.standard()).to_dict():
            assert f"- ``{name}``:" in doc, (cls.__name__, name)


def _stub_methods() -> dict[str, dict[str, object]]:
    """{class: {method: ast.FunctionDef}} of the stub file."""
    import ast

    tree = _stub_tree()
    classes: dict[str, dict[str, object]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {f.name: f for f in node.body if isinstance(f, ast.FunctionDef)}
    return classes


@pytest.mark.parametrize(
    ("cls", "instance"),
    [
        ("Vehicle", aes.Vehicle.passenger_car()),
        ("Tuning", aes.Tuning.standard()),
        ("StateMachineTiming", aes.StateMachineTiming.standard()),
        ("PlausibilityLimits", aes.PlausibilityLimits.standard()),
        ("TimeGapPolicy", aes.TimeGapPolicy.standard()),
    ],
)
def test_stub_keywords_are_the_runtime_fields(cls, instance):
    """stubtest cannot see the keywords of `__new__(**fields)`: check them here."""
    methods = _stub_methods()[cls]
    fields = list(instance.to_dict())
    for method in ("__new__", "replace"):
        names = [a.arg for a in methods[method].args.kwonlyargs]  # type: ignore[attr-defined]
        assert names == fields, method


@pytest.mark.parametrize("cls", ["Tuning", "StateMachineTiming", "PlausibilityLimits", "TimeGapPolicy"])
def test_stub_defaults_of_tuning_are_the_standard_calibration(cls):
    import ast

    new = _stub_methods()[cls]["__new__"]
    standard = getattr(aes, cls).standard().to_dict()
    for arg, default in zip(new.args.kwonlyargs, new.args.kw_defaults):  # type: ignore[attr-defined]
        value = ast.literal_eval(default)
        assert value == standard[arg.arg], arg.arg


@pytest.mark.parametrize("cls", ["Target", "EgoState"])
def test_stub_replace_keywords_are_the_constructor_keywords(cls):
    """stubtest cannot see the keywords of `replace(**changes)`: they must be
    the constructor's, which stubtest does check against the runtime."""
    import inspect

    methods = _stub_methods()[cls]
    new = [a.arg for a in methods["__new__"].args.kwonlyargs]  # type: ignore[attr-defined]
    replace = [a.arg for a in methods["replace"].args.kwonlyargs]  # type: ignore[attr-defined]
    assert replace == new
    runtime = [p.name for p in inspect.signature(getattr(aes, cls)).parameters.values() if p.kind is p.KEYWORD_ONLY]
    assert runtime == new


def test_every_step_output_property_is_in_the_stub():
    out_props = {n for n, v in vars(aes.StepOutput).items() if not n.startswith("_")}
    stub_props = {n for n in _stub_methods()["StepOutput"] if not n.startswith("_")}
    assert out_props == stub_props
