"""Mechanism files a user writes (issue 20): what the loader cannot handle is refused at load
time with one line naming the limit (orthoglide_cas.base.limits), and what it accepts loads fast."""

from __future__ import annotations

import pytest
import sympy as sp

from orthoglide_cas.base import limits
from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.mechanism import Mechanism
from orthoglide_cas.mechanisms import load, reads_toml


def _toml(name='"m"', joints=("r",), pose=("x",), constraints=("x - r",), home=None,
          params=None) -> str:
    def q(items):
        return "[" + ", ".join(f'"{s}"' for s in items) + "]"

    home = home or {v: "0" for v in (*joints, *pose)}
    text = (f"name = {name}\njoints = {q(joints)}\npose = {q(pose)}\n"
            f"constraints = {q(constraints)}\n")
    if params:
        text += "[params]\n" + "".join(f'{k} = "{v}"\n' for k, v in params.items())
    return text + "[home]\n" + "".join(f'{k} = "{v}"\n' for k, v in home.items())


def _cli_error(tmp_path, capsys, text: str, argv=("ikp", "1")) -> str:
    path = tmp_path / "m.toml"
    path.write_text(text, encoding="utf-8")
    assert main([*argv, "--robot", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


@pytest.mark.parametrize("name", ['"a\\nb"', '"red \\u001b[31m"', '"bidi \\u202e"',
                                  '"tab\\there"', '"' + "n" * 101 + '"'])
def test_name_must_be_printable(tmp_path, capsys, name):
    # a name with a newline or an ANSI escape was printed raw
    err = _cli_error(tmp_path, capsys, _toml(name=name))
    assert "name" in err and "\x1b" not in err and "\u202e" not in err


def test_printable_names_load():
    assert reads_toml(_toml(name='"Bi-glide 2 (é)"')).name == "Bi-glide 2 (é)"


def test_control_character_in_a_table_key(tmp_path, capsys):
    text = _toml(params={"l": "1"}).replace('l = "1"', '"l\\u001b" = "1"')
    err = _cli_error(tmp_path, capsys, text)
    assert "control character" in err and "\x1b" not in err


def test_many_variables_refused_fast(tmp_path, capsys):
    # a 500-joint linear file took 54 s to load (n² differentiations); now one line
    n = 500
    joints, pose = [f"r{i}" for i in range(n)], [f"x{i}" for i in range(n)]
    text = _toml(joints=joints, pose=pose, constraints=[f"x{i} - r{i}" for i in range(n)])
    err = _cli_error(tmp_path, capsys, text, argv=("ikp", *["1"] * n))
    assert f"above the limit of {limits.MAX_VARIABLES}" in err


def test_sparse_jacobian_matches_sympy():
    # the Jacobians differentiate only where a variable occurs: same matrices as sympy's
    n = limits.MAX_VARIABLES // 2
    joints, pose = [f"r{i}" for i in range(n)], [f"x{i}" for i in range(n)]
    cons = [f"x{i} - r{i} + x{(i + 1) % n}*r{i} - x{i}*x{(i + 1) % n}" for i in range(n)]
    mech = reads_toml(_toml(joints=joints, pose=pose, constraints=cons))
    F = sp.Matrix(mech.constraints)
    assert (mech.A_symbolic - F.jacobian(mech.pose)).expand() == sp.zeros(n, n)
    assert (mech.B_symbolic - F.jacobian(mech.joints)).expand() == sp.zeros(n, n)
    assert mech.A_symbolic[0, 1] != 0 and mech.A_symbolic[0, 2] == 0


@pytest.mark.parametrize("constraint, limit", [
    ("x - " + "-" * 1000 + "r", None),  # 1000 unary minus signs: a RecursionError before
    ("x - r + ((10^999)^999)^999", f"{limits.MAX_COEFFICIENT_BITS} bits"),
    ("x - r + (x + r)^64", f"limit of {limits.MAX_DEGREE}"),
])
def test_hostile_constraints(tmp_path, capsys, constraint, limit):
    path = tmp_path / "m.toml"
    path.write_text(_toml(constraints=[constraint]), encoding="utf-8")
    if limit is None:
        mech = load(path)
        assert sp.expand(mech.F[0] - (sp.Symbol("x", real=True) - sp.Symbol("r", real=True))) \
            == 0
        return
    err = _cli_error(tmp_path, capsys, _toml(constraints=[constraint]))
    assert limit in err and "constraints[0]" in err


def test_dense_constraint_refused_by_terms(tmp_path, capsys):
    # the degree-64 file's shape at the degree limit: more monomials than MAX_TERMS
    cons = ["(x + y + z - r1 + 1)^16 - 1 + x - r1", "y - r2", "z - r3"]
    text = _toml(joints=("r1", "r2", "r3"), pose=("x", "y", "z"), constraints=cons)
    err = _cli_error(tmp_path, capsys, text, argv=("ikp", "1", "1", "1"))
    assert f"above the limit of {limits.MAX_TERMS}" in err


def test_api_mechanism_shares_the_parser_limits():
    with pytest.raises(InputError, match=r"constraints\[0\]: .*bits"):
        Mechanism(name="m", joints=["r"], pose=["x"], constraints=["x - r + (10^999)^999"],
                  home={"x": 0, "r": 0})


def test_api_mechanism_name_must_be_printable_too():
    """The API refuses what the file reader refuses: a name printed raw would reach the
    terminal with its escape sequences."""
    import sympy as sp

    from orthoglide_cas.base.exceptions import InputError
    from orthoglide_cas.mechanism import Mechanism

    r, x = sp.symbols("r x")
    kwargs = dict(joints=[r], pose=[x], constraints=[r - x], home={"r": 1, "x": 1})
    assert Mechanism(name="line", **kwargs).name == "line"
    for bad in ("two\nlines", "red\x1b[31m", "x" * 101, "rtl\u202eoverride"):
        with pytest.raises(InputError, match="name"):
            Mechanism(name=bad, **kwargs)
