"""Compile the generated C into a shared library and call it from numpy through ctypes."""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from orthoglide_cas.base.exceptions import OrthoglideError
from orthoglide_cas.codegen._program import Program

__all__ = ["CompilerError", "c_compiler", "DEFAULT_CFLAGS", "STRICT_CFLAGS", "build_shared",
           "CFunction", "CLibrary"]

#: Flags of the shared library: vectorisable sqrt without -ffast-math (NaN/inf stay IEEE).
DEFAULT_CFLAGS: tuple[str, ...] = ("-std=c99", "-O3", "-fno-math-errno")
#: The warning gate the generated code must pass.
STRICT_CFLAGS: tuple[str, ...] = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-O2")


class CompilerError(OrthoglideError):
    """No C compiler, or the compiler rejected the code."""


def c_compiler() -> str | None:
    """Path of the C compiler (``$CC`` or ``cc``), or None.

    Returns
    -------
    str or None
        The compiler's path, or None when it is not on ``PATH``.

    Examples
    --------
    >>> c_compiler() is None or Path(c_compiler()).exists()
    True
    """
    return shutil.which(os.environ.get("CC", "cc"))


def build_shared(files: dict[str, str], directory: str | Path, name: str = "orthoglide",
                 cflags: tuple[str, ...] = DEFAULT_CFLAGS) -> Path:
    """Write ``files`` into ``directory`` and compile ``{name}.c`` to ``lib{name}.so``.

    Raises
    ------
    CompilerError
        If there is no compiler or it fails (its first error line is in the message).
    """
    cc = c_compiler()
    if cc is None:
        raise CompilerError("no C compiler found (set CC or install cc)")
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    for fname, text in files.items():
        (directory / fname).write_text(text)
    lib = directory / f"lib{name}.so"
    cmd = [cc, *cflags, "-fPIC", "-shared", "-o", str(lib), str(directory / f"{name}.c"), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        first = next((ln for ln in proc.stderr.splitlines() if "error" in ln), proc.stderr[:200])
        raise CompilerError(f"{Path(cc).name} failed: {first.strip()}")
    return lib


_DP = ctypes.POINTER(ctypes.c_double)


class CFunction:
    """One generated C function, callable on numpy arrays (the batch entry point).

    ``f(*params, *inputs)`` broadcasts the inputs, calls ``{prefix}_{name}_batch`` and returns
    ``(*outputs, status)``: float arrays of the broadcast shape and the OR of the return codes.
    :meth:`scalar` calls the scalar entry point on floats.
    """

    def __init__(self, lib: ctypes.CDLL, prog: Program, prefix: str):
        spec = prog.spec
        self.name = spec.name
        self.params = spec.param_names
        self.inputs = spec.input_names
        self.outputs = spec.outputs
        self.__doc__ = f"{spec.summary} (compiled C)."
        self._batch = getattr(lib, f"{prefix}_{spec.name}_batch")
        self._batch.restype = ctypes.c_int
        npar, nin, nout = len(self.params), len(self.inputs), len(self.outputs)
        self._batch.argtypes = ([ctypes.c_size_t] + [ctypes.c_double] * npar
                                + [_DP] * (nin + nout))
        self._scalar = getattr(lib, f"{prefix}_{spec.name}")
        self._scalar.restype = ctypes.c_int
        self._scalar.argtypes = [ctypes.c_double] * (npar + nin) + [_DP] * nout

    def _split(self, args):
        npar, nin = len(self.params), len(self.inputs)
        if len(args) != npar + nin:
            raise OrthoglideError(f"{self.name} takes {npar + nin} arguments "
                                  f"({', '.join(self.params + self.inputs)}), got {len(args)}")
        return [float(p) for p in args[:npar]], args[npar:]

    def __call__(self, *args):
        params, inputs = self._split(args)
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in inputs))
        shape = arrays[0].shape
        ins = [np.ascontiguousarray(a, dtype=np.float64).reshape(-1) for a in arrays]
        outs = [np.empty(ins[0].size) for _ in self.outputs]
        status = self._batch(ins[0].size, *params,
                             *(a.ctypes.data_as(_DP) for a in ins + outs))
        return (*(o.reshape(shape) for o in outs), int(status))

    def scalar(self, *args):
        """The scalar entry point: floats in, ``(*outputs, status)`` out."""
        params, inputs = self._split(args)
        outs = [ctypes.c_double() for _ in self.outputs]
        status = self._scalar(*params, *(float(v) for v in inputs),
                              *(ctypes.byref(o) for o in outs))
        return (*(o.value for o in outs), int(status))


class CLibrary:
    """A compiled, loaded library of generated functions, one :class:`CFunction` attribute each.

    The shared object is built in a temporary folder that is removed once it is loaded
    (unless ``directory`` is given).
    """

    def __init__(self, files: dict[str, str], programs: list[Program], prefix: str,
                 cflags: tuple[str, ...] = DEFAULT_CFLAGS, directory=None):
        if directory is None:
            with tempfile.TemporaryDirectory(prefix="orthoglide-codegen-") as tmp:
                path = build_shared(files, tmp, prefix, cflags)
                self._lib = ctypes.CDLL(str(path))
        else:
            path = build_shared(files, directory, prefix, cflags)
            self._lib = ctypes.CDLL(str(path))
        self.path = path
        self.cflags = tuple(cflags)
        self.functions: dict[str, CFunction] = {}
        for prog in programs:
            fn = CFunction(self._lib, prog, prefix)
            self.functions[prog.spec.name] = fn
            setattr(self, prog.spec.name, fn)

    def __repr__(self) -> str:
        return f"CLibrary({', '.join(self.functions)})"
