"""atheris harness for the command parser: any bytes → a DirectiveGraph or a ParseError, nothing else.

Run: make fuzz   (or: python tests/fuzz/fuzz_parser.py -atheris_runs=20000 tests/fuzz/corpus/parser)
"""

from __future__ import annotations

import sys

import atheris

with atheris.instrument_imports():
    from artlang_warp.errors import ParseError
    from artlang_warp.language import parse


def TestOneInput(data: bytes) -> None:  # noqa: N802 - atheris API
    text = atheris.FuzzedDataProvider(data).ConsumeUnicodeNoSurrogates(4096)
    try:
        graph = parse(text)
    except ParseError:
        return
    graph.to_json()


if __name__ == "__main__":
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()
