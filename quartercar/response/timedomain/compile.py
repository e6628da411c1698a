"""Compile CasADi Functions to C once, and cache the shared libraries on disk.

:func:`compiled` turns a CasADi Function into an external Function loaded
from a shared library built with the system C compiler (``$CC``, else
``gcc``) at ``-O3``. The library also holds the first-order forward and
reverse derivatives (``fwd1_<name>``, ``adj1_<name>``), so the external is
differentiable in both modes.

Cache
-----
The libraries live in ``$QUARTERCAR_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/quartercar`` or ``~/.cache/quartercar``. A library's name
holds a hash of the Function's serialisation (the model *structure*: its
expression graph, not its parameter values, which are inputs), the CasADi
version, the compiler and its flags, so a change of any of them compiles
afresh and nothing stale is ever loaded. Each process builds in a private
temporary directory and moves the finished library into place with an atomic
:func:`os.replace`, so concurrent processes sharing the cache never see a
half-written file (at worst both compile, and one identical file wins). A
cache path that is a file, cannot be written, or can be written by other
users (group or others write permission, or another owner) is replaced, with
a :class:`QuartercarWarning`, by a private temporary directory removed at
exit. Each library has its sha256 written beside it (``<library>.sha256``)
when it is built and checked before it is loaded; a library that does not
match (truncated or altered) is rebuilt, with a warning; one without a
checksum (from an older version) is rebuilt quietly.

Fallback
--------
If no compiler is found, or compiling fails, a :class:`NoCompilerWarning` is
issued and the Function runs in CasADi's virtual machine (correct, but
much slower).
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import stat
import subprocess
import tempfile
import warnings
from pathlib import Path

import casadi as ca

from quartercar.errors import NoCompilerWarning, QuartercarWarning
from quartercar.io import notice

#: Environment variable that overrides the cache directory.
CACHE_ENV = "QUARTERCAR_CACHE_DIR"


#: Flags passed to the C compiler (with ``-O3``, or ``-O1`` for reverse mode).
CFLAGS: tuple[str, ...] = ("-fPIC",)


#: Bump when the way artefacts are generated changes.
_FORMAT = "1"


_LOADED: dict[str, ca.Function] = {}


#: The cache directory chosen for each configured one (see :func:`cache_dir`).
_CHOSEN: dict[Path, Path] = {}


def configured_cache_dir() -> Path:
    """The configured cache directory: ``$QUARTERCAR_CACHE_DIR``, else the XDG one."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "quartercar"


def cache_dir() -> Path:
    """The directory of the compiled libraries (created on demand).

    :func:`configured_cache_dir` if it can be used; else (a file, or not
    creatable, or not writable) a private temporary directory for this
    process, with a :class:`QuartercarWarning` naming the reason.
    """
    path = configured_cache_dir()
    if path not in _CHOSEN:
        problem = _unusable(path)
        if problem is None:
            _CHOSEN[path] = path
        else:
            fallback = Path(tempfile.mkdtemp(prefix="quartercar-cache-"))
            atexit.register(shutil.rmtree, fallback, ignore_errors=True)
            warnings.warn(
                f"compile cache {path} {problem}; using the private directory {fallback} "
                f"for this run (set {CACHE_ENV} to a directory of your own)",
                QuartercarWarning,
                stacklevel=3,
            )
            _CHOSEN[path] = fallback
    return _CHOSEN[path]


def _unusable(path: Path) -> str | None:
    """Why ``path`` cannot serve as the cache (None if it can), creating it if needed."""
    if path.exists() and not path.is_dir():
        return "is not a directory"
    try:
        path.mkdir(mode=0o700, parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
        st = path.stat()
    except OSError as exc:
        return f"cannot be written ({exc.strerror})"
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH) or st.st_uid != os.getuid():
        return (
            "can be written by other users (loading a library from it would run their code; "
            f"chmod go-w {path} if it is yours)"
        )
    return None


def find_compiler() -> str | None:
    """Path of the C compiler (``$CC``, else ``gcc``), or None if absent."""
    return shutil.which(os.environ.get("CC") or "gcc")


def _key(fn: ca.Function, cc: str, derivatives: bool) -> str:
    h = hashlib.sha256()
    parts = (_FORMAT, ca.__version__, cc, " ".join(CFLAGS), str(derivatives), fn.serialize())
    for part in parts:
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:20]


def compiled(fn: ca.Function, derivatives: bool = False) -> ca.Function:
    """``fn`` as a compiled external Function (cached), or ``fn`` itself as a fallback.

    Parameters
    ----------
    fn : casadi.Function
        Any CasADi Function; its name names the library's symbols.
    derivatives : bool
        Also compile the forward and reverse derivatives (``fwd1_<name>`` at
        ``-O3``, ``adj1_<name>`` at ``-O1``, which is rarely used and costs
        most of the compile time), so that the external is differentiable.

    Returns
    -------
    casadi.Function
        Same inputs and outputs as ``fn``.
    """
    cc = find_compiler()
    if cc is None:
        warnings.warn(
            f"no C compiler found (looked for {os.environ.get('CC') or 'gcc'!r}); "
            f"{fn.name()!r} runs in CasADi's virtual machine, much slower. "
            "Install gcc or set CC.",
            NoCompilerWarning,
            stacklevel=2,
        )
        return fn
    key = _key(fn, cc, derivatives)
    if key in _LOADED:
        return _LOADED[key]
    name = fn.name()
    lib = cache_dir() / f"{name}{'-ad' if derivatives else ''}-{key}.so"
    if lib.exists() and not _checksum_file(lib).exists():
        lib.unlink(missing_ok=True)  # built before checksums were written: rebuild
    elif lib.exists() and not _verified(lib):
        warnings.warn(
            f"the cached library {lib.name} does not match its sha256 (truncated or altered?); "
            "rebuilding it",
            QuartercarWarning,
            stacklevel=2,
        )
        lib.unlink(missing_ok=True)
    if not lib.exists():
        notice(
            f"compiling {name}{' and its derivatives' if derivatives else ''} to C "
            f"(once: cached in {lib.parent}) ..."
        )
        try:
            _build(fn, cc, lib, derivatives)
        except (OSError, subprocess.CalledProcessError) as exc:
            detail = getattr(exc, "stderr", None) or str(exc)
            warnings.warn(
                f"compiling {name!r} with {cc!r} failed ({str(detail).strip()[:300]}); "
                "it runs in CasADi's virtual machine, much slower",
                NoCompilerWarning,
                stacklevel=2,
            )
            return fn
    ext = ca.external(name, str(lib))
    _LOADED[key] = ext
    return ext


def _digest(path: Path) -> str:
    """sha256 of a file, hex."""
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _checksum_file(lib: Path) -> Path:
    """``<library>.sha256`` beside the library."""
    return lib.with_name(lib.name + ".sha256")


def _verified(lib: Path) -> bool:
    """Whether ``lib`` matches the sha256 written beside it when it was built."""
    try:
        expected = _checksum_file(lib).read_text().split()[0]
        return _digest(lib) == expected
    except (OSError, IndexError):
        return False


def _build(fn: ca.Function, cc: str, lib: Path, derivatives: bool) -> None:
    """Generate one C file per Function, compile them in parallel, link one library."""
    name = fn.name()
    parts = [(fn, "-O3")]
    if derivatives:
        parts += [(fn.forward(1), "-O3"), (fn.reverse(1), "-O1")]
    with tempfile.TemporaryDirectory(dir=lib.parent, prefix=f".build-{name}-") as tmp:
        procs = []
        objects = []
        for i, (f, opt) in enumerate(parts):
            gen = ca.CodeGenerator(f"part{i}.c", {"with_header": False})
            gen.add(f)
            source = gen.generate(tmp + os.sep)
            obj = str(Path(tmp) / f"part{i}.o")
            objects.append(obj)
            cmd = [cc, opt, *CFLAGS, "-c", source, "-o", obj]
            procs.append(
                subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            )
        for proc in procs:
            _, err = proc.communicate()
            if proc.returncode:
                raise subprocess.CalledProcessError(proc.returncode, proc.args, stderr=err)
        out = Path(tmp) / lib.name
        subprocess.run(
            [cc, "-shared", *objects, "-o", str(out), "-lm"],
            check=True,
            capture_output=True,
            text=True,
        )
        install(out, lib)


def install(built: Path, lib: Path) -> None:
    """Move the library ``built`` (in a build directory beside ``lib``) to ``lib``.

    Its sha256 is written and moved first, each by an atomic rename: a
    library in place always has its checksum beside it.
    """
    sha = built.with_name(lib.name + ".sha256")
    sha.write_text(f"{_digest(built)}  {lib.name}\n")
    os.replace(sha, _checksum_file(lib))
    os.replace(built, lib)
