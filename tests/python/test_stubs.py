"""The type stubs (flexring/__init__.pyi) say what the runtime does: every function, class
constructor and method in the stubs has the runtime's parameters, in order, of the same kinds
and with the same defaults (those the native signature shows as ``...`` are flexring::config's,
in ``flexring._flexring.DEFAULTS``), and every public name of the package is in the stubs."""

import ast
import inspect
import pathlib

import flexring

STUB = pathlib.Path(flexring.__file__).with_name("__init__.pyi")

# Deprecated keyword aliases the runtime still takes (with a DeprecationWarning) and the stubs
# do not show.
DEPRECATED = {"fz", "patch", "phi", "sensor_offset", "patch_length", "sample_rate", "mount_angle"}

# Required in effect: the native signature gives None (a deprecated alias may stand in, or a
# later keyword has a default) and the call refuses its absence with a TypeError.
REQUIRED_AT_RUNTIME = {
    ("Model.simulate", "fz_n"),
    ("signal", "fz_n"),
    ("signal", "speed_kmh"),
    ("signal", "sample_rate_hz"),
    ("Estimator.estimate", "sample_rate_hz"),
    ("Estimator.baseline", "sample_rate_hz"),
    ("Estimator.baseline", "speed_kmh"),
}

KINDS = {
    "posonlyargs": inspect.Parameter.POSITIONAL_ONLY,
    "args": inspect.Parameter.POSITIONAL_OR_KEYWORD,
    "kwonlyargs": inspect.Parameter.KEYWORD_ONLY,
}


def stub_parameters(fn):
    """(name, kind, default) of a stub's def; the default is `inspect.Parameter.empty` where
    none is given."""
    a = fn.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(a.defaults)) + list(a.defaults)
    for arg, d in zip(positional, defaults):
        kind = KINDS["posonlyargs"] if arg in a.posonlyargs else KINDS["args"]
        out.append((arg.arg, kind, d))
    if a.vararg:
        out.append((a.vararg.arg, inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.empty))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, KINDS["kwonlyargs"], inspect.Parameter.empty if d is None else d))
    if a.kwarg:
        out.append((a.kwarg.arg, inspect.Parameter.VAR_KEYWORD, inspect.Parameter.empty))
    return [(n, k, d if d is inspect.Parameter.empty else ast.literal_eval(d)) for n, k, d in out]


def runtime_parameters(name, obj, drop_self):
    params = [p for p in inspect.signature(obj).parameters.values() if p.name not in DEPRECATED]
    if drop_self and params and params[0].name == "self":
        params = params[1:]
    out = []
    for p in params:
        d = p.default
        if d is Ellipsis:
            d = flexring._flexring.DEFAULTS[p.name]
        elif d is None and (name, p.name) in REQUIRED_AT_RUNTIME:
            d = inspect.Parameter.empty
        out.append((p.name, p.kind, d))
    return out


def stub_items():
    tree = ast.parse(STUB.read_text())
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            yield node.name, getattr(flexring, node.name), node, False
        elif isinstance(node, ast.ClassDef):
            cls = getattr(flexring, node.name)
            for item in node.body:
                if not isinstance(item, ast.FunctionDef) or item.name.startswith("__") and item.name != "__init__":
                    continue
                decorators = {d.id for d in item.decorator_list if isinstance(d, ast.Name)}
                if "property" in decorators:
                    continue
                target = cls if item.name == "__init__" else getattr(cls, item.name)
                yield f"{node.name}.{item.name}", target, item, "staticmethod" not in decorators


def test_every_stub_signature_equals_the_runtimes():
    checked = 0
    for name, obj, node, method in stub_items():
        stub = stub_parameters(node)
        if method and stub and stub[0][0] == "self":
            stub = stub[1:]
        runtime = runtime_parameters(name, obj, drop_self=method)
        # The stubs may write self's positional-only slash implicitly.
        assert [(n, d) for n, _, d in stub] == [(n, d) for n, _, d in runtime], name
        for (n, ks, _), (_, kr, _) in zip(stub, runtime):
            if kr == inspect.Parameter.POSITIONAL_ONLY:
                continue
            assert ks == kr, f"{name}({n}): {ks} vs {kr}"
        checked += 1
    assert checked >= 15, checked


def test_every_public_name_is_in_the_stubs():
    tree = ast.parse(STUB.read_text())
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    names |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    names |= {t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets}
    missing = [n for n in flexring.__all__ if n not in names and n != "__version__"]
    assert not missing, missing
