"""Output files: checked first, written atomically."""

import os
import stat

import pytest

from dpra_pin.errors import InputError
from dpra_pin.files import atomic_write, check_output_dir, check_output_file


def test_atomic_write_replaces_and_creates_folders(tmp_path):
    f = tmp_path / "a" / "b" / "out.txt"
    assert atomic_write(f, "one") == f and f.read_text() == "one"
    f.chmod(0o640)
    atomic_write(f, b"two")
    assert f.read_bytes() == b"two" and stat.S_IMODE(f.stat().st_mode) == 0o640
    assert [p.name for p in f.parent.iterdir()] == ["out.txt"]  # no temporary left


def test_a_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    f = tmp_path / "out.txt"
    f.write_text("old")

    def fail(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(InputError, match="No space left"):
        atomic_write(f, "new")
    assert f.read_text() == "old" and len(list(tmp_path.iterdir())) == 1


@pytest.mark.parametrize("make", ["folder", "under_file", "empty", "number"])
def test_bad_output_paths(tmp_path, make):
    target = {
        "folder": tmp_path,
        "under_file": tmp_path / "f" / "x.png",
        "empty": "",
        "number": 5,
    }[make]
    (tmp_path / "f").write_text("a file")
    with pytest.raises(InputError):
        check_output_file(target)
    with pytest.raises(InputError, match="is a file"):
        check_output_dir(tmp_path / "f")
