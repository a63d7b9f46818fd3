"""``aeroservo init FILE``: write a commented section file to start from."""

from __future__ import annotations

DESCRIPTION = (
    "Write a commented section file: the paper's reference section with the Δp controller "
    "at ε = -0.8 (it runs as written), or one of the shipped examples (--example)."
)


def add_arguments(p):
    """Arguments of ``aeroservo init``."""
    p.add_argument("file", metavar="FILE", nargs="?", help="the file to write (.toml)")
    p.add_argument("--example", metavar="NAME", help="write this shipped example instead")
    p.add_argument("--list", action="store_true", help="list the shipped examples and exit")
    p.add_argument("--force", action="store_true", help="overwrite FILE if it exists")


def run(args) -> int:
    """Run ``aeroservo init``."""
    import os

    from .._io import atomic_write
    from ..files import example_path, examples, template
    from ._common import _check_path

    if args.list:
        for name in examples():
            print(name)
        return 0
    if args.file is None:
        raise ValueError("init needs FILE (the section file to write), or --list")
    path = _check_path("FILE", args.file)
    if os.path.exists(path) and not args.force:
        raise ValueError(f"{path} exists; use --force to overwrite it")
    if args.example is not None:
        with open(example_path(args.example), encoding="utf-8") as fh:
            text = fh.read()
    else:
        text = template()
    atomic_write(path, text)
    print(f"wrote {path}; run: aeroservo stability {path}")
    return 0
