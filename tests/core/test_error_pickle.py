"""Every error class of the project round-trips through pickle (an error raised in a worker process reaches the
user as itself, not as a BrokenProcessPool), and is an ``OmniDexError`` (the CLI prints it as one line). The
classes are found by walking the package, so a new one is covered without a line here."""

from __future__ import annotations

import importlib
import inspect
import pickle
import pkgutil

import pytest

import omnidex_core
from omnidex_core.errors import OmniDexError, UnknownNameError


def _project_errors() -> list[type[BaseException]]:
    found: dict[str, type[BaseException]] = {}
    for mod in pkgutil.walk_packages(omnidex_core.__path__, prefix="omnidex_core."):
        if mod.name.endswith("_worker"):  # run as scripts (python -m), not imported
            continue
        try:
            module = importlib.import_module(mod.name)
        except ImportError:  # an optional dependency missing here: its errors are checked where it is installed
            continue
        for _, obj in inspect.getmembers(module, inspect.isclass):
            if (issubclass(obj, BaseException) and not issubclass(obj, Warning)
                    and obj.__module__.startswith("omnidex_core")):
                found[f"{obj.__module__}.{obj.__qualname__}"] = obj
    return [found[k] for k in sorted(found)]


ERRORS = _project_errors()


def _sample(param: inspect.Parameter):
    ann = str(param.annotation)
    if "dict" in ann or "Mapping" in ann:
        return {"alpha": "why alpha"}
    if any(w in ann for w in ("Iterable", "list", "Sequence", "tuple", "set")):
        return ["alpha", "beta"]
    if "int" in ann:
        return 3
    if "float" in ann:
        return 1.5
    return f"{param.name}-value"


def _instance(cls: type[BaseException]) -> BaseException:
    init = cls.__init__
    if init in (BaseException.__init__, Exception.__init__) or not inspect.isfunction(init):
        return cls("something went wrong: file x.toml, key y")
    sig = inspect.signature(init)
    args = [_sample(p) for name, p in list(sig.parameters.items())[1:]
            if p.default is inspect.Parameter.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    return cls(*args)


def test_the_walk_finds_the_project_errors():
    names = {c.__name__ for c in ERRORS}
    assert {"OmniDexError", "UnknownNameError", "DatasetError", "ObjectNotFoundError", "HandError",
            "UnknownGraspTypeError", "TaxonomyDataError", "GenerateError", "JobCheckError"} <= names


@pytest.mark.parametrize("cls", ERRORS, ids=lambda c: c.__name__)
def test_error_round_trips_through_pickle(cls):
    exc = _instance(cls)
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is cls
    assert str(back) == str(exc) and back.args == exc.args
    assert vars(back) == vars(exc)


@pytest.mark.parametrize("cls", ERRORS, ids=lambda c: c.__name__)
def test_error_is_an_omnidex_error(cls):
    assert issubclass(cls, OmniDexError), f"{cls.__module__}.{cls.__name__} does not derive from OmniDexError"


def test_unknown_name_error_from_a_worker_process_arrives_as_itself():
    from omnidex_core.executors import run_tasks
    from omnidex_core.sim.protocols import get_protocol

    with pytest.raises(UnknownNameError, match="unknown validation protocol 'bogus'; available: fc, gravity6"):
        list(run_tasks([(get_protocol, ("bogus",)), (get_protocol, ("fc",))], "local", workers=2))
