"""The type stubs: valid Python, in step with the package and with the library's registry."""

import ast
import inspect
import pathlib

import crease
from crease import _crease

PACKAGE = pathlib.Path(crease.__file__).parent


def stub(name):
    return ast.parse((PACKAGE / name).read_text())


def functions(tree):
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, []).append(node)
    return out


def keywords(fn):
    a = fn.args
    return {x.arg for x in a.args + a.kwonlyargs}


def test_the_package_stub_declares_every_public_name():
    tree = stub("__init__.pyi")
    declared = set(functions(tree))
    declared |= {n.name for n in tree.body if isinstance(n, ast.ClassDef)}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    assert set(crease.__all__) <= declared, set(crease.__all__) - declared


def test_the_denoise_overloads_name_every_registry_option():
    overloads = functions(stub("__init__.pyi"))["denoise"]
    by_method = {}
    for fn in overloads:
        method = next(a for a in fn.args.args if a.arg == "method")
        ann = ast.unparse(method.annotation)
        by_method[ann] = keywords(fn)
    assert "str" in by_method, "a catch-all overload for methods registered later"
    assert overloads[-1].args.kwarg is not None, "the catch-all takes **options"
    for name, method in crease.methods().items():
        typed = [kw for ann, kw in by_method.items() if f'"{name}"' in ann]
        if not typed:
            continue  # a method without its own overload: the catch-all covers it
        for option in method["options"]:
            keyword = option + "_" if option == "lambda" else option
            assert keyword in typed[0], (name, option)


def test_the_native_stub_matches_the_native_module():
    declared = set(functions(stub("_crease.pyi")))
    native = {n for n, f in inspect.getmembers(_crease) if callable(f) and not n.startswith("_")}
    assert declared == native
