"""The cffi declarations in scpcore._ffi and the public C header declare exactly the same API."""

from __future__ import annotations

import re
from pathlib import Path

import pycparser
from pycparser import c_generator

from scpcore import _ffi

HEADER = Path(__file__).resolve().parent.parent / "cpp" / "include" / "scpcore" / "scpcore.h"
HELPER_TYPES = {"size_t": "unsigned long", "int32_t": "int", "uint8_t": "unsigned char", "uint64_t": "unsigned long",
                "int64_t": "long"}
TYPEDEFS = "".join(f"typedef {c_type} {name};\n" for name, c_type in HELPER_TYPES.items())


def header_declarations() -> str:
    text = re.sub(r"/\*.*?\*/", "", HEADER.read_text(), flags=re.S)
    kept = [line for line in text.splitlines()
            if not line.strip().startswith("#") and line.strip() not in ('extern "C" {', "}")]
    return "\n".join(kept)


def canonical(declarations: str) -> dict[str, str]:
    tree = pycparser.CParser().parse(TYPEDEFS + declarations)
    generator = c_generator.CGenerator()
    result: dict[str, str] = {}
    for node in tree.ext:
        if node.name in HELPER_TYPES:
            continue
        name = node.name if node.name else generator.visit(node.type)
        result[name] = generator.visit(node)
    return result


def test_cdef_and_header_agree() -> None:
    header, cdef = canonical(header_declarations()), canonical(_ffi.CDEF)
    assert sorted(header) == sorted(cdef)
    for name in header:
        assert header[name] == cdef[name], name


def test_every_header_function_is_exported_by_the_library() -> None:
    functions = [name for name, text in canonical(header_declarations()).items() if "(" in text and "typedef" not in text]
    assert len(functions) > 30
    for name in functions:
        getattr(_ffi.lib, name)
