"""The disk cache: hits, misses, corrupt and foreign files, key sensitivity, the CLI flag."""

from __future__ import annotations

import json

import pytest
import sympy as sp

from orthoglide_cas.cache import FORMAT, Cache, default_directory, elimination_key
from orthoglide_cas.cli import main
from orthoglide_cas.elimination import eliminate

a, b, t = sp.symbols("a b t")
SYSTEM = [a - t**2, b - t**3]


def _only_file(directory):
    files = [p for p in directory.iterdir() if p.suffix == ".json"]
    assert len(files) == 1
    return files[0]


def test_second_call_is_a_hit_with_the_same_basis(tmp_path):
    cache = Cache(tmp_path)
    first = eliminate(SYSTEM, [t], [a, b], cache=cache)
    second = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert not first.cached and second.cached
    assert first.int_polys == second.int_polys and second.generators == (a**3 - b**2,)
    data = json.loads(_only_file(tmp_path).read_text())
    assert data["format"] == FORMAT and len(data["key"]) == 64
    # Integers are stored as decimal strings, monomials as exponent lists: plain JSON.
    assert data["value"]["basis"][0][0] == [[3, 0], "1"]


@pytest.mark.parametrize("payload", [
    "{not json",
    "\x00\x01binary",
    json.dumps({"format": "somebody-else/1", "key": "0", "value": {}}),
    "[1, 2, 3]",
])
def test_corrupt_or_foreign_files_are_recomputed(tmp_path, payload):
    cache = Cache(tmp_path)
    good = eliminate(SYSTEM, [t], [a, b], cache=cache)
    path = _only_file(tmp_path)
    path.write_text(payload)
    again = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert not again.cached and again.int_polys == good.int_polys
    assert json.loads(path.read_text())["format"] == FORMAT  # overwritten with a valid file
    assert eliminate(SYSTEM, [t], [a, b], cache=cache).cached


@pytest.mark.parametrize("mutate", [
    lambda v: v["basis"][0][0].__setitem__(1, "__import__('os').system('false')"),
    lambda v: v["basis"][0][0].__setitem__(0, [3, 0, 0]),       # wrong number of variables
    lambda v: v["basis"][0][0].__setitem__(0, [-1, 0]),         # negative exponent
    lambda v: v.__setitem__("basis", "a**3 - b**2"),            # text instead of terms
    lambda v: v.pop("method"),
])
def test_malformed_values_are_never_evaluated(tmp_path, mutate):
    cache = Cache(tmp_path)
    good = eliminate(SYSTEM, [t], [a, b], cache=cache)
    path = _only_file(tmp_path)
    data = json.loads(path.read_text())
    mutate(data["value"])
    path.write_text(json.dumps(data))
    again = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert not again.cached and again.int_polys == good.int_polys


def test_a_file_under_another_key_is_not_trusted(tmp_path):
    cache = Cache(tmp_path)
    eliminate(SYSTEM, [t], [a, b], cache=cache)
    path = _only_file(tmp_path)
    data = json.loads(path.read_text())
    other = eliminate([a - t**2, b - t**5], [t], [a, b])
    data["value"]["basis"] = [[[list(m), str(c)] for m, c in p.items()] for p in other.int_polys]
    data["key"] = "f" * 64  # copied from elsewhere: the key inside does not match the name
    path.write_text(json.dumps(data))
    again = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert not again.cached and again.generators == (a**3 - b**2,)


def test_key_depends_on_system_order_engine_and_versions():
    base = ([{(1, 0): 1}], ("a", "b"), 1, "flint", None, {"sympy": "1"})
    k = elimination_key(*base)
    variants = [
        ([{(1, 0): 2}], *base[1:]),
        (base[0], ("b", "a"), *base[2:]),
        (*base[:2], 0, *base[3:]),
        (*base[:3], "sympy", *base[4:]),
        (*base[:4], "groebner", base[5]),
        (*base[:5], {"sympy": "2"}),
    ]
    keys = {elimination_key(*v) for v in variants}
    assert k not in keys and len(keys) == len(variants)
    assert elimination_key(*base) == k


def test_engines_do_not_share_entries(tmp_path):
    cache = Cache(tmp_path)
    eliminate(SYSTEM, [t], [a, b], engine="flint", cache=cache)
    res = eliminate(SYSTEM, [t], [a, b], engine="sympy", cache=cache)
    assert not res.cached and res.engine == "sympy"
    assert len(list(tmp_path.glob("*.json"))) == 2


def test_default_directory_env_and_cwd(tmp_path, monkeypatch):
    monkeypatch.delenv("ORTHOGLIDE_CAS_CACHE", raising=False)
    monkeypatch.chdir(tmp_path)
    assert default_directory() == tmp_path / ".orthoglide-cas-cache"
    monkeypatch.setenv("ORTHOGLIDE_CAS_CACHE", str(tmp_path / "elsewhere"))
    assert Cache().directory == tmp_path / "elsewhere"
    eliminate(SYSTEM, [t], [a, b], cache=True)
    assert len(list((tmp_path / "elsewhere").glob("*.json"))) == 1


def test_unwritable_directory_only_costs_time(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    res = eliminate(SYSTEM, [t], [a, b], cache=Cache(blocker / "sub"))
    assert res.generators == (a**3 - b**2,)


def test_cli_caches_unless_told_not_to(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ORTHOGLIDE_CAS_CACHE", str(tmp_path))
    assert main(["eliminate", "epsilon", "--no-cache"]) == 0
    assert not list(tmp_path.glob("*.json"))
    assert main(["eliminate", "epsilon"]) == 0
    assert len(list(tmp_path.glob("*.json"))) == 1
    capsys.readouterr()
    assert main(["eliminate", "epsilon", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["parts"]["epsilon"]["cached"] is True
