"""The CPU contract and the conventions each target bridges.

The contract is XNA's: the application keeps its Direct3D 9 / XNA habits and
lantern's outputs make every target behave like that.

Matrices and ``mul(v, M)``
    XNA matrices are row-major with row vectors: ``v' = v * M``, the
    translation in the last row, and effects say ``mul(v, M)``.  fxc packs
    effect matrices column-major by default, so the constant registers hold
    the *columns* of M.  glslang reads an HLSL ``float4x4`` as a SPIR-V matrix
    whose columns are the HLSL rows, turns ``mul(v, M)`` into
    ``OpMatrixTimesVector(M, v)`` and marks HLSL ``column_major`` members
    ``RowMajor`` — two transposes that cancel, so the std140 bytes are the
    columns of M, 16 bytes each, exactly as fxc's registers.  SPIRV-Cross keeps
    that (``layout(row_major)`` in GLSL 330/450; the flattened register array
    of GLSL 120 / ES 100 rebuilds ``mat4(c0, c1, c2, c3)`` and multiplies
    ``v * m``).  The upload rule is therefore one for all targets: write
    ``M.T`` as C-order float32 at the member's offset.  ``row_major``
    declared on a parameter flips it (rows contiguous); the manifest records
    each matrix's layout.

Clip-space depth
    D3D's clip-space z runs over [0, w]; OpenGL's over [-w, w].  The GLSL
    dialects for OpenGL (330, 120, ES 100, ES 300) end the vertex shader with
    ``gl_Position.z = 2 * gl_Position.z - gl_Position.w`` (SPIRV-Cross's
    ``--fixup-clipspace``); with the default glDepthRange(0, 1) the window
    depth equals D3D's.  Vulkan's range is D3D's, so the SPIR-V and GLSL 450
    are left alone.

y
    D3D and OpenGL clip space both have +y up; OpenGL's window origin is the
    bottom-left, so a GL read-back is flipped to put row 0 at the top.
    Vulkan's framebuffer y points down: lantern renders Vulkan with a
    negative viewport height (y = height, height = -height; core since
    Vulkan 1.1), so the SPIR-V runs unchanged and row 0 is the top.
    Textures are never flipped: texture row 0 is v = 0 on every target.

The D3D9 half-pixel offset (``[tool.lantern] pixel_offset``)
    Direct3D 9 samples a pixel at integer window coordinates, half a pixel up
    and left of Direct3D 10, OpenGL and Vulkan, which sample at +0.5.  Effects
    written for D3D9 lean on that (the classic ``halfPixel`` added to a
    post-process's texture coordinate lands on texel centres only there).
    With ``pixel_offset = "d3d9"`` (the default) every generated vertex stage
    ends with ``position.xy += lantern_pixel_offset.xy * position.w`` (y
    scaled by 127/128: ``PIXEL_OFFSET_SCALE`` below says why); the
    game sets the parameter ``lantern_pixel_offset`` (the manifest marks it
    ``"builtin": "pixel_offset"``) to ``(1/W, -1/H, 0, 0)`` for a W x H
    viewport before each draw: that moves the geometry half a pixel right and
    down, so every target samples it where D3D9 did.  Left at zero it changes
    nothing.  The reference rasterises such effects with D3D9's rule (pixel
    centres on integers).  XNA's SpriteBatch on D3D9 shifts its own matrix by
    (-0.5, -0.5) pixels to cancel the offset for sprites; lantern's sprite and
    full-screen draws do the same under "d3d9" (``scenes.xna``).  With
    ``"none"`` the stages are untouched and pixels are sampled at +0.5.
    MonoGame's ``posFixup`` and FNA's MojoShader emulate D3D9 the same way.

``const`` globals
    An uninitialised global ``const`` is a parameter the application sets in
    fxc, but a constant zero in glslang; the translator keeps it a uniform.

Numeric parameters
    D3D9 keeps ``bool``, ``int`` and ``half`` effect parameters in its float
    constant registers; so does lantern's uniform block (GLSL 120 / ES 100
    flatten it into one ``vec4`` array, which needs one element type).  The
    application writes float32 for every parameter.
"""

from __future__ import annotations

from typing import Any

from toolchain.translate.semantics import VARYING_LOCATIONS, VERTEX_INPUT_LOCATIONS, folded


def _locations(table: dict[str, int]) -> str:
    return ", ".join(f"{names} {locs}" for names, locs in folded(table))


# How much of the half pixel the vertex stages move the geometry in x and y.  An
# edge that D3D9 puts exactly on a row of sample points is a tie, which D3D9's
# top-left rule gives to the top edge.  GL breaks ties in its own window space,
# y up on the default framebuffer, so exactly half a pixel would give that row to
# the other edge there (llvmpipe loses a full-screen quad's top row).  127/128 of
# it leaves such an edge 1/256 px (one subpixel step) above the row: covered by
# the top edge and not by the bottom one, as in D3D9, on every target; a bilinear
# read moves by 1/256 texel, under one 8-bit step.  x needs no such care: x is
# never mirrored, and every API's rule gives a vertical tie to the left edge.
# The reference moves its geometry by the same amounts (engines/ref/engine.py).
PIXEL_OFFSET_SCALE = (1.0, 0.9921875)

# The GL dialects' pixel stages turn ddy's sign by this uniform (compile.pipeline).
UPPER_LEFT_UNIFORM = "lantern_upper_left"

CONVENTIONS: dict[str, Any] = {
    "matrix_upload": "HLSL column_major (default): std140 bytes are the columns of M (write M.T "
    "C-order float32, 16-byte stride); row_major parameters: the rows of M",
    "mul": "mul(v, M) with row vectors as XNA: v' = v * M",
    "clip_depth": {
        "hlsl": "[0, w]",
        "gl": "remapped to [-w, w] in the vertex shader (gl_Position.z = 2z - w)",
        "vulkan": "[0, w], unchanged",
    },
    "y": {
        "hlsl": "+y up in clip space",
        "gl": "+y up; read-back flipped so row 0 is the top",
        "vulkan": "negative viewport height (y = H, height = -H); SPIR-V unchanged",
    },
    "pixel_centres": "an effect built with pixel_offset 'd3d9' samples pixels where D3D9 does "
    "(integer window coordinates) once the game sets its parameter lantern_pixel_offset to "
    "(1/W, -1/H, 0, 0) for a W x H viewport before each draw (the vertex stages add "
    "lantern_pixel_offset.xy * (1, 127/128) * w to the position; zero leaves them as D3D10/GL/Vulkan, "
    "centres at +0.5); SpriteBatch-style sprite matrices then include XNA's (-0.5, -0.5) "
    "pixel shift. 'none': centres at +0.5, no parameter",
    "texture_rows": "row 0 of an image is v = 0 on every target; nothing is flipped",
    "ddy": "HLSL ddy is along D3D's window y (down the picture); the GL dialects' pixel "
    "stages compute it from dFdy and a plain uniform float lantern_upper_left: leave it 0 "
    "when drawing with GL's default lower-left origin, set 1.0 when drawing with "
    "glClipControl(GL_UPPER_LEFT); SPIR-V and GLSL 450 need nothing",
    "uniform_block": "one std140 block 'Globals' (instance 'globals'): at set 0 binding 0 in "
    "SPIR-V and GLSL 450; GLSL 330 and ES 300 declare it without a binding (the application "
    "binds it with glUniformBlockBinding); GLSL 120 and ES 100 get the same bytes as "
    "the register array 'uniform vec4 Globals[N]' (N = size / 16, like D3D9's c0..cN)",
    "sampler_binding": "1 + the D3D9 s-register, set 0; in GLSL the texture unit",
    # From translate.semantics' tables, so the manifest says what the wrapper does.
    "vertex_input_locations": f"by semantic: {_locations(VERTEX_INPUT_LOCATIONS)}",
    "varying_locations": f"by semantic: {_locations(VARYING_LOCATIONS)}; names v_<SEMANTIC>",
    "vertex_color_clamp": "COLORn outputs of vs_1_1..vs_2_x are saturated, as D3D9 does",
    "numeric_parameters": "bool, int, uint, half and double parameters are stored as float32 "
    "of the same shape (D3D9's float constant registers): write 1.0 / 0.0 for a bool, "
    "float(n) for an int; a bool or int scalar or vector is the block member "
    "lantern_<name> (the shader code reads it converted to its HLSL type)",
}
