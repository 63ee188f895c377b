"""The disk cache: hits, misses, corrupt and foreign files, key sensitivity, the CLI flag."""

from __future__ import annotations

import json

import pytest
import sympy as sp

from orthoglide_cas.algebra.cache import FORMAT, Cache, default_directory, elimination_key
from orthoglide_cas.algebra.elimination import eliminate
from orthoglide_cas.cli import main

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


# --- Checked entries (issue 11): every poisoning is caught, reported once, recomputed, replaced.

from orthoglide_cas.kinematics import singularity as sg  # noqa: E402

#: Not triangular (neither quadratic in t is monic): the grevlex-membership branch of the check.
CIRCLE = [a * (1 + t**2) - (1 - t**2), b * (1 + t**2) - 2 * t]


def _xi(cache):
    return sg.xi(310, cache=cache)


def _circle(cache):
    return eliminate(CIRCLE, [t], [a, b], cache=cache)


def _terms(poly):
    return [[list(m), str(c)] for m, c in poly.items()]


def _set_first_coefficient(v):
    term = v["basis"][0][1]
    term[1] = str(int(term[1]) + 1)


def _nvars(v):
    return len(v["basis"][0][0][0])


def _x2_minus_1(v):
    n = _nvars(v)
    v["basis"] = [[[[2] + [0] * (n - 1), "1"], [[0] * n, "-1"]]]


#: name → mutation of the stored value.  Each yields a value that is well-formed JSON.
POISONINGS = {
    "one coefficient changed": _set_first_coefficient,
    "x^2 - 1": _x2_minus_1,
    "empty basis": lambda v: v.__setitem__("basis", []),
    "negated": lambda v: v.__setitem__("basis", [[[m, str(-int(c))] for m, c in p]
                                                 for p in v["basis"]]),
    "[1]": lambda v: v.__setitem__("basis", [[[[0] * _nvars(v), "1"]]]),
    "duplicate monomial": lambda v: v["basis"][0].append(list(v["basis"][0][0])),
    "boolean exponent": lambda v: v["basis"][0][-1][0].__setitem__(0, True),
    "non-ASCII digits": lambda v: v["basis"][0][0].__setitem__(1, "\u0661"),
    "exponent 10^12": lambda v: v["basis"][0][0][0].__setitem__(0, 10**12),
}


def _poison(path, mutate, rehash):
    data = json.loads(path.read_text())
    mutate(data["value"])
    if rehash:  # an attacker (or a bug) that recomputes the checksum
        data["sha256"] = Cache.checksum(data["key"], data["value"])
    path.write_text(json.dumps(data, ensure_ascii=False))


@pytest.mark.parametrize("rehash", [False, True], ids=["stale checksum", "checksum recomputed"])
@pytest.mark.parametrize("poison", sorted(POISONINGS))
@pytest.mark.parametrize("compute", [_xi, _circle], ids=["xi", "circle"])
def test_poisoned_entries_are_recomputed_with_one_warning(tmp_path, caplog, compute, poison,
                                                          rehash):
    cache = Cache(tmp_path)
    good = compute(cache)
    path = _only_file(tmp_path)
    _poison(path, POISONINGS[poison], rehash)
    caplog.clear()
    with caplog.at_level("WARNING", logger="orthoglide_cas.algebra.cache"):
        again = compute(cache)
    assert not again.cached and again.int_polys == good.int_polys
    records = [r for r in caplog.records if r.name == "orthoglide_cas.algebra.cache"]
    assert len(records) == 1 and "\n" not in records[0].getMessage()
    assert "discarding entry" in records[0].getMessage()
    if not rehash:
        assert "checksum" in records[0].getMessage()
    caplog.clear()
    third = compute(cache)  # the bad entry was replaced by a good one
    assert third.cached and third.int_polys == good.int_polys and not caplog.records


def test_checksum_covers_the_value_and_a_good_entry_is_silent(tmp_path, caplog):
    cache = Cache(tmp_path)
    _xi(cache)
    data = json.loads(_only_file(tmp_path).read_text())
    assert set(data) == {"format", "key", "value", "sha256"}
    assert data["sha256"] == Cache.checksum(data["key"], data["value"])
    with caplog.at_level("DEBUG"):
        assert _xi(cache).cached
    assert not [r for r in caplog.records if r.levelname == "WARNING"]


def test_an_old_format_file_is_replaced(tmp_path, caplog):
    cache = Cache(tmp_path)
    good = _circle(cache)
    path = _only_file(tmp_path)
    data = json.loads(path.read_text())
    path.write_text(json.dumps({"format": "orthoglide-cas-cache/1", "key": data["key"],
                                "value": data["value"]}))
    again = _circle(cache)
    assert not again.cached and again.int_polys == good.int_polys
    assert json.loads(path.read_text())["format"] == FORMAT


def test_a_strict_multiple_of_xi_is_caught_by_the_mathematical_check(tmp_path):
    # x·ξ is in the ideal and in normal form: only minimality (the norm criterion) rejects it.
    cache = Cache(tmp_path)
    good = _xi(cache)
    times_x = {(m[0] + 1, *m[1:]): c for m, c in good.int_polys[0].items()}
    _poison(_only_file(tmp_path), lambda v: v.__setitem__("basis", [_terms(times_x)]), True)
    again = _xi(cache)
    assert not again.cached and again.int_polys == good.int_polys


def test_big_coefficients_round_trip_beyond_4300_digits(tmp_path):
    # str(int) stops at 4300 digits in Python >= 3.11; the cache must not.
    big = 7**6000 + 2
    c = Cache(tmp_path)
    c.put_elimination("9" * 64, [{(1,): 1, (0,): big}], "m", 0.1)
    assert c.get_elimination("9" * 64, 1) == ([{(1,): 1, (0,): big}], "m", 0.1)


@pytest.mark.parametrize("coeff", ["+1", "01", "1_0", " 1", "-0", "0", "1e3", "١"])
def test_non_canonical_integers_are_refused(tmp_path, coeff):
    c = Cache(tmp_path)
    c.put_elimination("8" * 64, [{(1,): 1}], "m", 0.1)
    data = json.loads(c.path("8" * 64).read_text())
    data["value"]["basis"][0][0][1] = coeff
    data["sha256"] = Cache.checksum(data["key"], data["value"])
    c.path("8" * 64).write_text(json.dumps(data))
    assert c.get_elimination("8" * 64, 1) is None


def test_degree_bound_follows_the_input(tmp_path):
    c = Cache(tmp_path)
    c.put_elimination("7" * 64, [{(6,): 1, (0,): -1}], "m", 0.1)
    assert c.get_elimination("7" * 64, 1, max_degree=6) is not None
    assert c.get_elimination("7" * 64, 1, max_degree=5) is None


# --- issue 20: the check establishes what the entry claims; files that are not plain files -----

#: Not triangular (no norm criterion), two kept variables: before issue 20 only membership
#: was checked here, so a strict multiple of the generator passed.
NON_TRIANGULAR = [t**2 * a - b, t**3 + t - a]


def _mul(p: dict, q: dict) -> dict:
    out: dict = {}
    for m1, c1 in p.items():
        for m2, c2 in q.items():
            m = tuple(x + y for x, y in zip(m1, m2, strict=True))
            out[m] = out.get(m, 0) + c1 * c2
    return {m: c for m, c in out.items() if c}


@pytest.mark.parametrize("factor", [{(1, 0): 1, (0, 0): 1}, {(0, 1): 1}, {(2, 0): 1, (0, 1): 3}],
                         ids=["(a+1)", "b", "a^2+3b"])
def test_a_strict_multiple_fails_the_cache_check_without_the_norm_criterion(tmp_path, factor):
    cache = Cache(tmp_path)
    good = eliminate(NON_TRIANGULAR, [t], [a, b], cache=cache)
    assert len(good.int_polys) == 1
    # independent reference: sympy's lex basis
    assert good.int_polys == eliminate(NON_TRIANGULAR, [t], [a, b], engine="sympy").int_polys
    times = _mul(good.int_polys[0], factor)
    _poison(_only_file(tmp_path), lambda v: v.__setitem__("basis", [_terms(times)]), True)
    again = eliminate(NON_TRIANGULAR, [t], [a, b], cache=cache)
    assert not again.cached and again.int_polys == good.int_polys


def test_twice_the_generator_fails_the_cache_check(tmp_path):
    cache = Cache(tmp_path)
    good = eliminate(NON_TRIANGULAR, [t], [a, b], cache=cache)
    twice = {m: 2 * c for m, c in good.int_polys[0].items()}
    _poison(_only_file(tmp_path), lambda v: v.__setitem__("basis", [_terms(twice)]), True)
    again = eliminate(NON_TRIANGULAR, [t], [a, b], cache=cache)
    assert not again.cached and again.int_polys == good.int_polys


def test_a_cache_hit_reports_what_was_checked(tmp_path):
    cache = Cache(tmp_path)
    eliminate(NON_TRIANGULAR, [t], [a, b], cache=cache)
    hit = eliminate(NON_TRIANGULAR, [t], [a, b], cache=cache)
    assert hit.cached and hit.checked in ("proven", "members")


def _replace_entry(tmp_path, make):
    cache = Cache(tmp_path)
    good = eliminate(SYSTEM, [t], [a, b], cache=cache)
    path = _only_file(tmp_path)
    path.unlink()
    make(path)
    return cache, good


@pytest.mark.parametrize("kind", ["symlink to /dev/zero", "FIFO", "250 MiB", "directory"])
def test_an_entry_that_is_not_a_small_regular_file_is_refused_unread(tmp_path, caplog, kind):
    import os

    makers = {
        "symlink to /dev/zero": lambda p: p.symlink_to("/dev/zero"),
        "FIFO": lambda p: os.mkfifo(p),
        "250 MiB": lambda p: os.truncate(p.open("wb").name, 250 * 2**20 + 1) or None,
        "directory": lambda p: p.mkdir(),
    }
    cache, good = _replace_entry(tmp_path, makers[kind])
    path = next(tmp_path.glob("*.json"))
    with caplog.at_level("WARNING", logger="orthoglide_cas.algebra.cache"):
        key = path.stem
        assert cache.get(key) is None
    assert len(caplog.records) == 1 and "\n" not in caplog.records[0].getMessage()
    if kind != "directory":  # a directory cannot be replaced by the new entry
        again = eliminate(SYSTEM, [t], [a, b], cache=cache)
        assert again.int_polys == good.int_polys and not again.cached


@pytest.mark.parametrize("seconds", [1e300, 1e8, -1.0])
def test_an_absurd_recorded_time_is_refused(tmp_path, caplog, seconds):
    cache = Cache(tmp_path)
    good = eliminate(SYSTEM, [t], [a, b], cache=cache)
    _poison(_only_file(tmp_path), lambda v: v.__setitem__("seconds", seconds), True)
    with caplog.at_level("WARNING", logger="orthoglide_cas.algebra.cache"):
        again = eliminate(SYSTEM, [t], [a, b], cache=cache)
    assert not again.cached and again.int_polys == good.int_polys
    assert any("seconds" in r.getMessage() for r in caplog.records)
