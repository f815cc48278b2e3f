"""CasADi Function -> C -> shared library, cached on disk, called through ctypes.

Calling a CasADi Function from Python costs ~9 us even when it does nothing; the same function
generated to C (``casadi.CodeGenerator``), compiled once with gcc and called through ctypes on
preallocated numpy buffers costs ~1 us (docs/design.md, "Speed facts"). The library is cached in
the cache folder (``components.cache``, ``$TRIFLAP_CACHE``) by a hash of the function's
serialized form (which fixes its expressions, names and shapes), the CasADi version and the
code-generation options (which with it fix the generated source), the compiler and its flags, so
a warm run loads the library without generating the source again; ``build_sources`` keys any
set of C files (a native FMU's) by their text, the compiler and the flags. Libraries are written
atomically (compiled to a temporary name, then renamed), so parallel processes may share the
cache. Without a compiler (``$TRIFLAP_CC``, default ``gcc``, not found) the same buffers are
evaluated by the CasADi Function itself. A ``CompiledFunction`` pickles as its CasADi Function,
buffers and library path, and reloads that library on unpickling (rebuilds it when the file is
gone).
``ComponentStep`` steps a component through such a function on the component's own arrays, laid
out as its ports are declared (``components.layout.port_layout``).
"""
from __future__ import annotations

import copy
import ctypes
import functools
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import casadi as ca
import numpy as np

from components.cache import cache_dir, cache_key, write_atomically
from components.layout import port_layout

COMPILER_ENV = "TRIFLAP_CC"
DEFAULT_COMPILER = "gcc"
CFLAGS = ("-O2", "-shared", "-fPIC")
CODEGEN_OPTIONS = {"casadi_real": "double", "casadi_int": "long long int"}
_INT = ctypes.c_longlong  # matches casadi_int above
_LIBRARIES: dict[tuple[ca.Function, str, Path], Path] = {}  # built this process: build_library


def find_compiler() -> str | None:
    """Path of the C compiler, or None when it is not installed."""
    return shutil.which(os.environ.get(COMPILER_ENV) or DEFAULT_COMPILER)


def generate_source(*functions: ca.Function) -> str:
    """C source of CasADi Functions (with their dependencies), in one file."""
    generator = ca.CodeGenerator(f"{functions[0].name()}.c", CODEGEN_OPTIONS)
    for function in functions:
        generator.add(function)
    return generator.dump()


def _compile(compiler: str, sources: Sequence[Path], library: Path,
             flags: Sequence[str] = ()) -> None:
    """Compile C files into a shared library; RuntimeError with the compiler's message."""
    command = [compiler, *CFLAGS, *flags, *map(str, sources), "-o", str(library), "-lm"]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode:
        raise RuntimeError(f"compiling {', '.join(map(str, sources))} failed:\n{run.stderr}")


def build_library(function: ca.Function, compiler: str) -> Path:
    """The cached shared library of a function, compiled first when it is not in the cache.

    The key is the function's serialized form with what turns it into C (the module
    docstring); the source is generated only to compile it. The path found is remembered for the
    function object in this process (the functions are built once, ``functools.lru_cache``), so
    a later run in it does not serialize the function again.
    """
    directory = cache_dir()
    known = _LIBRARIES.get((function, compiler, directory))
    if known is not None and known.exists():
        return known
    name = function.name()
    key = cache_key(["casadi function", function.serialize(), ca.__version__,
                repr(sorted(CODEGEN_OPTIONS.items())), compiler, *CFLAGS])
    library = _cached_library(name, key, lambda: {f"{name}.c": generate_source(function)},
                              compiler)
    _LIBRARIES[(function, compiler, directory)] = library
    return library


def build_sources(name: str, files: Mapping[str, str], compiler: str,
                  flags: Sequence[str] = ()) -> Path:
    """The cached shared library ``name-<key>.so`` of C sources and headers (file name -> text),
    compiled with ``flags`` first when it is not in the cache.

    The key hashes every file, the compiler and the flags. The files are kept beside the library
    in the folder ``name-<key>/``, which the compiler searches for headers.
    """
    texts = [f"{file}\n{text}" for file, text in sorted(files.items())]
    return _cached_library(name, cache_key([*texts, compiler, *CFLAGS, *flags]), lambda: files,
                           compiler, flags)


def _cached_library(name: str, key: str, files: Callable[[], Mapping[str, str]], compiler: str,
                    flags: Sequence[str] = ()) -> Path:
    """The library ``name-<key>.so`` in the cache, compiled first from ``files()`` (kept in the
    folder ``name-<key>/``) when it is not there."""
    directory = cache_dir() / f"{name}-{key}"
    library = directory.with_suffix(".so")
    if not library.exists():
        written = files()
        for file, text in written.items():
            write_atomically(directory / file, lambda path, text=text: path.write_text(text))
        sources = [directory / file for file in written if file.endswith(".c")]
        write_atomically(library, lambda path: _compile(
            compiler, sources, path, ("-I", str(directory), *flags)))
    return library


def _dense_sizes(function: ca.Function, count: int, sparsity: Any, kind: str) -> list[int]:
    sizes = []
    for i in range(count):
        pattern = sparsity(i)
        if not pattern.is_dense():
            raise ValueError(f"{function.name()}: {kind} {i} is sparse; densify it first")
        sizes.append(pattern.numel())
    return sizes


class CompiledFunction:
    """A CasADi Function evaluated on preallocated float buffers, through C when possible.

    ``inputs`` and ``outputs`` are lists of flat float64 arrays (column-major for matrices);
    ``call()`` evaluates the function from ``inputs`` into ``outputs`` in place. ``bind`` swaps
    in the caller's own arrays so that nothing is copied. ``compiled`` says which path runs.
    """

    def __init__(self, function: ca.Function, use_compiler: bool = True,
                 library: Path | None = None) -> None:
        self.function = function
        self.input_sizes = _dense_sizes(function, function.n_in(), function.sparsity_in, "input")
        self.output_sizes = _dense_sizes(function, function.n_out(), function.sparsity_out,
                                         "output")
        self.inputs = [np.zeros(n) for n in self.input_sizes]
        self.outputs = [np.zeros(n) for n in self.output_sizes]
        compiler = find_compiler() if use_compiler else None
        self.compiled = compiler is not None
        self.library = None
        if compiler:  # a library already built for this function (a copy's) is loaded as it is
            self.library = (library if library is not None and library.exists()
                            else build_library(function, compiler))
        self.call = self._call_library if compiler else self._call_casadi
        if compiler:
            self._load()
        self.bind(self.inputs, self.outputs)

    # ----- C path ------------------------------------------------------------------------------
    def _load(self, library: ctypes.CDLL | None = None) -> None:
        """Attach the shared library (loaded here unless given) with work buffers of our own."""
        library = library or ctypes.CDLL(str(self.library))
        name = self.function.name()
        sizes = [_INT() for _ in range(4)]
        getattr(library, f"{name}_work")(*(ctypes.byref(s) for s in sizes))
        n_arg, n_res, n_iw, n_w = (s.value for s in sizes)
        self._arg = (ctypes.c_void_p * max(n_arg, 1))()
        self._res = (ctypes.c_void_p * max(n_res, 1))()
        self._iw = np.zeros(max(n_iw, 1), dtype=np.int64)
        self._w = np.zeros(max(n_w, 1))
        self._entry = getattr(library, name)
        self._entry.restype = ctypes.c_int
        self._entry.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._pointers = (ctypes.addressof(self._arg), ctypes.addressof(self._res),
                          self._iw.ctypes.data, self._w.ctypes.data, 0)
        self._handle = library

    def _call_library(self) -> None:
        """Evaluate through the shared library (about a microsecond of overhead)."""
        if self._entry(*self._pointers):
            raise RuntimeError(f"{self.function.name()} returned an error")

    # ----- fallback ----------------------------------------------------------------------------
    def _call_casadi(self) -> None:
        """Evaluate through the CasADi Function (no compiler)."""
        for buffer, value in zip(self.outputs, self.function.call(self._shaped_inputs)):
            buffer[:] = value.full().ravel(order="F")

    # ----- buffers -----------------------------------------------------------------------------
    def bind(self, inputs: Sequence[np.ndarray] | None = None,
             outputs: Sequence[np.ndarray] | None = None) -> None:
        """Evaluate from/into these arrays (float64, contiguous, of the right sizes) from now on."""
        if inputs is not None:
            self.inputs = _checked(inputs, self.input_sizes, "input")
        if outputs is not None:
            self.outputs = _checked(outputs, self.output_sizes, "output")
        self._shaped_inputs = [buffer.reshape(self.function.size_in(i), order="F")
                               for i, buffer in enumerate(self.inputs)]  # views, for CasADi
        if self.compiled:
            for i, buffer in enumerate(self.inputs):
                self._arg[i] = buffer.ctypes.data
            for i, buffer in enumerate(self.outputs):
                self._res[i] = buffer.ctypes.data

    def __call__(self, *args: Any) -> list[np.ndarray]:
        """Convenience: copy the arguments in, evaluate, return copies of the outputs."""
        for buffer, value in zip(self.inputs, args):
            buffer[:] = np.asarray(value, dtype=float).ravel(order="F")
        self.call()
        return [buffer.copy() for buffer in self.outputs]

    # ----- pickling ----------------------------------------------------------------------------
    def __getstate__(self) -> dict[str, Any]:
        return {"function": self.function, "compiled": self.compiled, "library": self.library,
                "inputs": self.inputs, "outputs": self.outputs}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["function"], use_compiler=state["compiled"],
                      library=state.get("library"))
        self.bind(state["inputs"], state["outputs"])

    def __deepcopy__(self, memo: dict[int, Any]) -> "CompiledFunction":
        """A copy on copied buffers (aliases kept through ``memo``) that shares the immutable
        CasADi Function and its loaded library, so a state snapshot costs no rebuild."""
        copied = copy.copy(self)  # the Function, sizes, library path and chosen call path
        memo[id(self)] = copied
        if self.compiled:
            copied._load(self._handle)
        copied.call = copied._call_library if self.compiled else copied._call_casadi
        copied.bind(copy.deepcopy(self.inputs, memo), copy.deepcopy(self.outputs, memo))
        return copied


class ComponentStep:
    """A component stepped by a compiled ``(state, inputs, *constants) -> (state, outputs)``.

    Each call reads the component's input array and writes its output array, given to it, in
    place (binding them again when the master or ``set_state`` has replaced them), updates
    ``state`` in place and reads the constant arrays where they lie, so a component changes a
    constant (a tuned gain, the step h) by writing its array.
    """

    def __init__(self, function: ca.Function, state: np.ndarray, *constants: np.ndarray) -> None:
        self.function = CompiledFunction(function)
        self.state, self.constants = state, constants
        self._next_state = np.zeros_like(state)

    @property
    def compiled(self) -> bool:
        """True when the step runs through the compiled library (not the fallback)."""
        return self.function.compiled

    def __call__(self, inputs: np.ndarray, outputs: np.ndarray) -> None:
        """One step: the state and ``outputs`` from the state, ``inputs`` and the constants."""
        self.bind(inputs, outputs)
        self.function.call()
        self.state[:] = self._next_state

    def bind(self, inputs: np.ndarray, outputs: np.ndarray) -> None:
        """Read ``inputs`` and write ``outputs`` from now on (nothing to do when they are bound)."""
        function = self.function
        if function.inputs[1] is not inputs or function.outputs[1] is not outputs:
            function.bind([self.state, inputs, *self.constants], [self._next_state, outputs])

    def addresses(self, inputs: np.ndarray, outputs: np.ndarray) -> tuple[int, ...]:
        """Bound to these arrays, what a C caller needs to take one step as ``__call__`` does:
        the function, its argument, result, integer and real work arrays, the state, the next
        state (to copy into the state after the call) and the state's length."""
        self.bind(inputs, outputs)
        function = self.function
        if not function.compiled:
            raise ValueError(f"{function.function.name()} is not compiled")
        entry = ctypes.cast(function._entry, ctypes.c_void_p).value
        return (entry, *function._pointers[:4], self.state.ctypes.data,
                self._next_state.ctypes.data, self.state.size)


@functools.lru_cache(maxsize=None)
def law_feedthrough(function: ca.Function, component: type, argument: int = 1,
                    result: int = 1) -> dict[str, tuple[str, ...]]:
    """Each output's direct feedthrough from a law's Jacobian sparsity: output port ``o``
    depends on input port ``i`` when d result / d argument has a structural non-zero between
    their elements. ``argument`` and ``result`` are the law's flat input and output arrays,
    laid out as the component class declares its ports (``port_layout``)."""
    owner_in = [n for n, width in port_layout(component, "input") for _ in range(width)]
    owner_out = [n for n, width in port_layout(component, "output") for _ in range(width)]
    rows, cols = function.sparsity_jac(argument, result).get_triplet()
    found: dict[str, set[str]] = {name: set() for name, _ in port_layout(component, "output")}
    for row, col in zip(rows, cols):
        found[owner_out[row]].add(owner_in[col])
    return {name: tuple(n for n in dict.fromkeys(owner_in) if n in inputs)
            for name, inputs in found.items()}


def _checked(arrays: Sequence[np.ndarray], sizes: list[int], kind: str) -> list[np.ndarray]:
    if len(arrays) != len(sizes):
        raise ValueError(f"expected {len(sizes)} {kind} arrays, got {len(arrays)}")
    for i, (array, n) in enumerate(zip(arrays, sizes)):
        if array.dtype != np.float64 or array.size != n or not array.flags.c_contiguous:
            raise ValueError(f"{kind} {i} must be a contiguous float64 array of {n} values")
    return list(arrays)
