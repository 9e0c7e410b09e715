"""Checks of the output paths of a command, before it reads or writes anything.

No output may overwrite an input of the command or a file icerisk keeps its state in (a
results database, a manifest, a marker file), and an output file may not be a folder (nor an
output folder a file). The messages name the option and the path.
"""

from __future__ import annotations

from pathlib import Path

#: Files icerisk keeps the state of its folders in; never an output of another command.
STATE_FILES = ("results.sqlite", "results.sqlite-wal", "results.sqlite-shm", "manifest.json",
               "study.json", "summary.json", ".icerisk-campaign", ".icerisk-study",
               ".icerisk-flight", ".icerisk-window", ".icerisk-lock")
#: First bytes of every SQLite database file.
SQLITE_HEADER = b"SQLite format 3\x00"


class OutputPathError(ValueError):
    """An output path that would overwrite an input or a stored state, or has the wrong kind."""


def _is_database(path: Path) -> bool:
    try:
        with path.open("rb") as handle:
            return handle.read(len(SQLITE_HEADER)) == SQLITE_HEADER
    except OSError:
        return False


def check_output_file(path: Path, option: str, inputs: tuple[Path, ...] = ()) -> Path:
    """Return ``path`` if the command may write it as a file, else raise ``OutputPathError``.

    Refused: an existing folder; one of ``inputs`` (the same file by any name); a SQLite
    database; an icerisk state file (:data:`STATE_FILES`) anywhere.
    """
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(f"{option} {path}: is a folder; give the name of a file to write")
    resolved = path.resolve()
    for source in inputs:
        source = Path(source).resolve()
        if resolved == source or (source.is_dir() and resolved.parent == source
                                  and path.name in STATE_FILES):
            raise OutputPathError(f"{option} {path}: would overwrite the input {source}; "
                                  "write the output elsewhere")
    if path.name in STATE_FILES:
        raise OutputPathError(f"{option} {path}: {path.name} is a file icerisk keeps its "
                              "state in; choose another name")
    if path.is_file() and _is_database(path):
        raise OutputPathError(f"{option} {path}: is a SQLite database; icerisk does not "
                              "overwrite databases, choose another name")
    return path


def check_output_folder(path: Path, option: str, inputs: tuple[Path, ...] = ()) -> Path:
    """Return ``path`` if the command may write files into it, else raise ``OutputPathError``.

    Refused: an existing file, and an input folder (its state would be mixed with outputs).
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputPathError(f"{option} {path}: exists and is not a folder; give a folder")
    for source in inputs:
        if path.resolve() == Path(source).resolve():
            raise OutputPathError(f"{option} {path}: is the input {source}; write the outputs "
                                  "into another folder")
    return path
