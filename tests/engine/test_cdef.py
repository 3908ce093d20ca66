"""The binding declares exactly what the public C header declares, because it reads the header itself: the header
it reads is the repository's, and every function the header declares is exported by the library."""

from __future__ import annotations

import re
from pathlib import Path

import pycparser
import pytest
import scpcore
from scpcore.engine import binding as _ffi

HEADER = Path(__file__).resolve().parents[2] / "cpp" / "include" / "scpcore" / "scpcore.h"
HELPER_TYPES = {"size_t": "unsigned long", "int32_t": "int", "uint8_t": "unsigned char", "uint64_t": "unsigned long",
                "int64_t": "long"}


def test_the_binding_reads_the_repositorys_header() -> None:
    assert _ffi.header_path().read_bytes() == HEADER.read_bytes()


def test_the_declarations_leave_out_the_preprocessor_and_the_cplusplus_lines() -> None:
    text = _ffi.declarations(HEADER.read_text())
    assert "#" not in "".join(line.split("/*")[0] for line in text.splitlines())
    assert 'extern "C"' not in text
    assert _ffi.declarations("#ifdef __cplusplus\nextern \"C\" {\n#endif\nint f(void);\n#ifdef __cplusplus\n}\n"
                             "#endif\n").split() == ["int", "f(void);"]


def test_every_header_function_is_exported_by_the_library() -> None:
    typedefs = "".join(f"typedef {c_type} {name};\n" for name, c_type in HELPER_TYPES.items())
    source = _ffi.declarations(HEADER.read_text())
    tree = pycparser.CParser().parse(typedefs + re.sub(r"/\*.*?\*/", "", source, flags=re.S))  # cffi skips comments
    functions = [node.name for node in tree.ext if isinstance(node.type, pycparser.c_ast.FuncDecl)]
    assert len(functions) > 30
    for name in functions:
        getattr(_ffi.lib, name)



def test_an_option_left_unset_is_the_c_default() -> None:
    import dataclasses

    import scpcore
    from scpcore.engine.options import c_defaults, sampler_options_struct

    c_sampler = c_defaults("scp_sampler_options")
    for field in dataclasses.fields(scpcore.SamplerOptions):
        assert getattr(scpcore.SamplerOptions(), field.name) == getattr(c_sampler, field.name), field.name
    assert sampler_options_struct(scpcore.SamplerOptions(reach=True, min_gap=0.2)).min_gap == 0.2
    model = scpcore.Model("fetch", None)
    c_renderer = c_defaults("scp_renderer_options")
    renderer = scpcore.Renderer(model)
    assert (renderer.width, renderer.height) == (c_renderer.width, c_renderer.height)
    assert scpcore.Renderer(model, width=32).width == 32


def test_the_enumerations_names_are_the_headers_constants() -> None:
    from scpcore.engine import options

    assert options.SOLVERS == {"sequential_impulse": 0, "direct": 1, "generalized": 2}
    assert options.DRIVE_PROFILES == {"urdf": 0, "paper": 1, "real": 2}
    assert options.FRICTION_SHAPES == {"solver_default": 0, "box": 1}
    assert options.ACTION_INTERFACES == {"velocity": 0, "position": 1}
    assert options.SCENE_CONTENTS == {"all": 0, "static": 1, "floor": 2}
    assert options.GL_BACKENDS == {"auto": 0, "egl": 1, "osmesa": 2}
    assert options.AUTORESETS == {"next_step": 0, "same_step": 1}
    assert options.BODY_KINDS == {0: "robot_link", 1: "static", 2: "movable"}
    assert options.JOINT_TYPES == {0: "revolute", 1: "continuous", 2: "prismatic"}
    # Each is the header's: a constant of another prefix is an error, not a silently wrong name.
    assert options.enum_names("scp_status", "SCP_")["err_parse"] == 3
    with pytest.raises(scpcore.InternalError, match="SCP_OK does not start with SCP_ERR_"):
        options.enum_names("scp_status", "SCP_ERR_")
