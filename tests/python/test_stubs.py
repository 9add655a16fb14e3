# The type stubs (fido/__init__.pyi, fido/sim.pyi) describe the module as built: the same
# classes, methods and keywords, with the C++ defaults.
import ast
import pathlib

import pytest

import fido
import fido.sim

PACKAGE = pathlib.Path(fido.__file__).parent


def stub_classes(name):
    tree = ast.parse((PACKAGE / name).read_text())
    classes = {node.name: node for node in tree.body if isinstance(node, ast.ClassDef)}
    functions = {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
    return classes, functions


def methods(cls_node):
    return {node.name for node in cls_node.body if isinstance(node, ast.FunctionDef)} - {"__init__"}


def public(obj):
    """The public attributes defined by the class itself; __init__ is left to the keyword test."""
    return {n for n in vars(obj) if not n.startswith("_") or n in ("__copy__", "__deepcopy__")}


def test_the_package_ships_its_stubs():
    assert (PACKAGE / "py.typed").exists()


@pytest.mark.parametrize("stub,module,names", [
    ("__init__.pyi", fido, ["Learner", "LearnerStats", "ControlSystem", "DiscreteQLearner", "KernelQLearner",
                                  "ModelError", "DelayedCredit"]),
    ("sim.pyi", fido.sim, ["Task"]),
])
def test_stub_classes_have_the_runtime_methods(stub, module, names):
    classes, functions = stub_classes(stub)
    for name in names:
        runtime = getattr(module, name)
        assert name in classes, name
        if name == "ModelError":
            continue
        assert methods(classes[name]) == public(runtime), name
    runtime_functions = {n for n in module.__all__ if callable(getattr(module, n)) and not isinstance(getattr(module, n), type)}
    assert runtime_functions == functions


@pytest.mark.parametrize("cls,required", [
    (fido.ControlSystem, dict(state_dims=1, action_min=[0.0], action_max=[1.0])),
    (fido.DiscreteQLearner, dict(state_dims=1, actions=[[0.0], [1.0]])),
    (fido.KernelQLearner, dict(state_dims=1, action_min=[0.0], action_max=[1.0])),
])
def test_stub_keywords_are_the_config_fields_with_their_defaults(cls, required):
    classes, _ = stub_classes("__init__.pyi")
    init = next(n for n in classes[cls.__name__].body if isinstance(n, ast.FunctionDef) and n.name == "__init__")
    keywords = init.args.kwonlyargs
    defaults = init.args.kw_defaults
    runtime = cls(**required).config
    assert [k.arg for k in keywords] == list(runtime)  # same names, same order
    for keyword, default in zip(keywords, defaults):
        if default is None:
            assert keyword.arg in required, f"{keyword.arg} has no default in the stub"
            continue
        value = ast.literal_eval(default)
        # A dict default (trainer) is given in part; the rest are TrainerConfig's defaults.
        built = cls(**required, **{keyword.arg: value}).config[keyword.arg]
        assert built == runtime[keyword.arg], keyword.arg
        if not isinstance(value, dict):
            assert value == runtime[keyword.arg], keyword.arg
